"""The ``"periodic"`` engine: the whole motion from one period's spectral solution.

The reduced equation (2.6) is linear with T-periodic coefficients, so
:func:`rollerracer.model.period_map` gives v1, psi and omega at any time in closed form
(Chebyshev interpolants over one period and the geometric sum of the one-period map). What is
left is the planar motion. The wheel-pair centre C1 = P + c1 tau1 moves along its knife edge,

    w = z + c1 exp(i psi),   w' = exp(i psi) v1,   z = x + i y,

so over period n (started with v1 = u_n, psi = psi_n)

    w_{n+1} = w_n + exp(i psi_n) W(u_n),   W(u) = int_0^T exp(i (u K1 + K2)) E (u + Ib) ds,

and inside a period w(nT + s) = w_n + exp(i psi_n) W(u_n; 0, s). Each period's integrals are
computed by one of two rules, chosen per period by :class:`.oscillatory.SpeedSplit`:

* the composite Gauss-Legendre rule of :meth:`PeriodMap.c1_displacement`, whose panel count
  grows with the phase rate |u| max|K1'| + max|K2'| and with the requested accuracy (small
  speeds);
* numerical steepest descent (:mod:`.oscillatory`) at |u| >= u_min, where W(u) is a sum of
  one exponential times a tabulated smooth function per critical point of the phase: its cost
  per period does not depend on u. It is used only after its checks pass (interpolation
  tails, agreement with the composite rule at the ends of the run's speed range); the
  Trajectory's ``info`` says how many periods each rule did.

The periods are processed in batches (all periods of a batch at once in numpy), carrying the
running sums of psi, w and sum(u_m) from batch to batch with compensated summation, so the
memory is bounded by the output size plus a fixed work budget, not by the number of periods.

The wheel angles of (2.2) are integrals of functions linear in v1 (and of omega = psi' and
phi'): each is u P(s) + Q(s) over a period with Chebyshev antiderivatives P, Q
(:meth:`PeriodMap.primitive`), summed over the periods in closed form through sum(u_m).

Work budget.  Before it starts, the engine refuses a run of more than ``max_periods`` periods,
and one whose planar quadratures would take more than ``max_work`` work units (integrand
values and Chebyshev terms of the node tables: :func:`check_periodic_budget`).  The estimate
follows the start speed u_n over the run (sampled at a few dozen periods, linearly and
geometrically spaced, and integrated over n): the composite rule's nodes at u_n, or the
steepest-descent rule's fixed cost per period where it takes over, plus the samples.  The
Trajectory's ``stats`` gives the estimate and the work done (``estimate``, ``work``).

Cost: without friction u_n grows linearly with n; the composite rule's nodes per period grow
with it up to u_min (about 620 for fig5), and from there the cost per period is constant.
With friction u_n tends to the periodic attractor and the cost per period is bounded anyway.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..errors import BudgetError
from ..model import PANEL_NODES, PeriodMap, period_map
from ..model.period_map import phase_limit
from ..numerics import series_values as chebyshev_values
from .base import Engine, Problem, register_engine
from .columns import kinematic_trajectory
from .ode import AUTO_PERIODIC_AFTER, check_budget, check_tolerances
from .oscillatory import SpeedSplit

__all__ = ["Periodic", "quadrature_tolerance", "METHOD", "DEFAULT_MAX_PERIODS",
           "DEFAULT_MAX_WORK", "check_periodic_budget"]

#: default budgets of the periodic engine: periods of the control, and work units of the
#: planar quadratures (:func:`check_periodic_budget`; about 1e8 units a second)
DEFAULT_MAX_PERIODS = 10_000_000
DEFAULT_MAX_WORK = 2_000_000_000

METHOD = "spectral-period-map"
#: complex integrand values per batch (bounds the work memory: 16 bytes each, a few copies)
_BATCH_BUDGET = 1 << 19
#: work of one steepest-descent period in the batch budget (log-u tables: about 32 values)
_RULE_COST = 64


def quadrature_tolerance(rtol: float) -> float:
    """Per-period quadrature tolerance for a requested ``rtol``: rtol / 1000 in [1e-14, 1e-8]."""
    return float(np.clip(rtol * 1e-3, 1e-14, 1e-8))


class _Compensated:
    """Running sum with Neumaier compensation (real or complex)."""

    def __init__(self, start=0.0):
        self.total = start
        self.error = 0.0 * start

    def add(self, value) -> None:
        total = self.total + value
        if abs(self.total) >= abs(value):
            self.error += (self.total - total) + value
        else:
            self.error += (value - total) + self.total
        self.total = total

    @property
    def value(self):
        return self.total + self.error


def _exclusive_cumsum(values: np.ndarray, start) -> np.ndarray:
    """start + cumulative sums before each element (the running sum entering each period)."""
    out = np.empty_like(values)
    out[0] = 0.0
    np.cumsum(values[:-1], out=out[1:])
    return out + start


@register_engine
@dataclass(frozen=True)
class Periodic(Engine):
    """The whole motion from one period's spectral solution (see the module docstring).

    Parameters
    ----------
    rtol
        accuracy asked of the planar quadratures (see ``rtol_meaning``).
    max_periods
        the most periods of the control a run may span (default
        :data:`DEFAULT_MAX_PERIODS`).
    max_work
        the most work units of the planar quadratures (default
        :data:`DEFAULT_MAX_WORK`, about 20 s); both are checked before the run starts.
    """

    rtol: float = 1e-10
    max_periods: int = DEFAULT_MAX_PERIODS
    max_work: int = DEFAULT_MAX_WORK

    name: ClassVar[str] = "periodic"
    summary: ClassVar[str] = "period map of the linear equation (fast for long horizons)"
    rtol_meaning: ClassVar[str] = (
        "accuracy asked of the planar quadratures: each period's integrals are computed to "
        "rtol/1000 (clamped to [1e-14, 1e-8]) relative to the integral of the modulus of the "
        "integrand, by the composite rule or, at large speed, by steepest descent where its "
        "checks meet that tolerance; v1 and psi are spectrally exact"
    )

    def __post_init__(self) -> None:
        object.__setattr__(self, "rtol", check_tolerances(self.rtol)[0])
        for name in ("max_periods", "max_work"):
            object.__setattr__(self, name, check_budget(name, getattr(self, name)))

    @classmethod
    def auto_preference(cls, problem: Problem, t_end: float) -> float | None:
        if not problem.is_kinematic:
            return None
        return 2.0 if t_end > AUTO_PERIODIC_AFTER * problem.control.period else 0.5

    def run(self, problem: Problem, times: np.ndarray, pmap: PeriodMap | None = None):
        """The trajectory at ``times``; ``pmap`` may pass a period map already built.

        The result has ``method="spectral-period-map"`` and ``nfev`` = the number of integrand
        evaluations of the planar quadratures (atol does not apply: NaN).
        """
        model, control, state = problem.model, problem.control, problem.state
        times = np.asarray(times, dtype=float)
        periods = float(times[-1]) / float(control.period)
        check_periodic_budget(periods, self.max_periods)
        pm = period_map(model, control) if pmap is None else pmap
        tol = quadrature_tolerance(self.rtol)
        n_last = int(pm.split_time(times[-1:])[0][0])
        with np.errstate(all="ignore"):  # a speed beyond floating point: refused below
            split = SpeedSplit(pm, tol, _speed_range(pm, state.v1, n_last))
        estimate = check_periodic_budget(float(times[-1]) / pm.period, self.max_periods, pm,
                                         state.v1, tol, self.max_work, split=split,
                                         samples=times.size)
        info: dict = {}
        work: dict = {}
        states, nfev = _states(pm, times, problem.physical, tol, v1_0=state.v1,
                               psi_0=state.psi, x_0=state.x, y_0=state.y, info=info,
                               split=split, work=work)
        stats = {"engine": self.name, "method": METHOD, "rtol": self.rtol,
                 "atol": float("nan"), "nfev": nfev, "periods": n_last + 1,
                 "estimate": estimate, "estimate_of": "work", "work": nfev + work["tables"],
                 "budget": {"max_periods": self.max_periods, "max_work": self.max_work},
                 "samples": int(times.size)}
        return kinematic_trajectory(model, control, times, states, stats=stats, info=info)


def check_periodic_budget(periods: float, max_periods: int, pm: PeriodMap | None = None,
                          v1_0: float = 0.0, tol: float = 1e-13,
                          max_work: int | None = None, *, split: SpeedSplit | None = None,
                          samples: int = 0) -> float:
    """Refuse (BudgetError) more than ``max_periods`` periods, or (given the period map)
    an estimated work above ``max_work``; return the estimate (0 without the period map).

    The work counts one unit per integrand value of the planar quadratures and one per
    Chebyshev term evaluated for the tables of quadrature nodes.  The start speed u_n of
    period n is evaluated at a few dozen periods (linearly and geometrically spaced), the cost
    of a period there is N(u_n) nodes of the composite rule (or, given ``split``, the fixed
    cost of steepest descent where it takes over), and the costs are integrated over n; each
    batch of composite periods adds its table, N 4 (d + 1) terms for Chebyshev degree d; each
    of the ``samples`` output samples adds a partial panel (at most 24 nodes).
    """
    if not periods <= max_periods:
        raise BudgetError(
            f"the run spans {periods:.3g} periods of the control, more than max_periods="
            f"{max_periods}: raise max_periods or shorten t_end",
            "max_periods",
        )
    if pm is None or max_work is None:
        return 0.0
    count = int(periods) + 1
    n = np.unique(np.concatenate([
        np.linspace(0.0, count - 1, 33), np.geomspace(1.0, count, 33) - 1.0,
    ]).round())  # fmt: skip
    with np.errstate(all="ignore"):
        u = np.asarray(pm.v1_at_period_starts(v1_0, n.astype(np.int64)), dtype=float)
        finite = bool(np.all(np.isfinite(u)))
        panels = (np.asarray(pm.panel_count(np.abs(u), tol), dtype=float) if finite
                  else np.array([np.inf]))  # fmt: skip
        rule = (np.asarray(split.uses_rule(u), bool) if split is not None and finite
                else np.zeros(n.size, bool))  # fmt: skip
    nodes = panels * PANEL_NODES if finite and np.all(panels > 0) else np.full(n.size, np.inf)
    cost = np.where(rule, split.period_evaluations if split is not None else 0, nodes)
    composite = np.where(rule, 0.0, nodes)
    top = float(np.max(np.abs(u))) if finite else np.inf

    def over_periods(values):
        return float(np.trapezoid(values, n) + values[-1]) if n.size > 1 else float(values[0])

    degree = max(getattr(pm, name).degree() for name in ("Ia", "Ib", "K1", "K2"))
    composite_work = over_periods(composite)
    composite_periods = over_periods((~rule).astype(float))
    batches = min(composite_periods, composite_work / _BATCH_BUDGET + 1)
    work = (over_periods(cost) + batches * float(np.max(composite, initial=0.0)) * 4
            * (degree + 1) + 24.0 * samples
            + (split.setup_evaluations() if split is not None else 0))
    if not work <= max_work:
        raise BudgetError(
            f"the planar quadratures of the run would take about {work:.3g} work units "
            f"({count} periods, start speeds up to |v1| = {top:.3g}, up to "
            f"{float(np.max(composite, initial=0.0)):.3g} nodes per composite period), more "
            f"than max_work={max_work}: raise max_work, shorten t_end or use the ODE engine",
            "max_work",
        )
    return work


def _states(pm: PeriodMap, times, physical, tol, *, v1_0, psi_0, x_0, y_0, info=None,
            split=None, work=None):
    """States (v1, psi, x, y[, wheel angles]) at ``times`` and the integrand evaluations.

    ``info`` (a dict) receives how many periods each quadrature did and the switch speeds;
    ``work`` (a dict) the Chebyshev terms of the node tables (``"tables"``).  ``split`` is
    the :class:`SpeedSplit` of the run (built here when None).
    """
    T = pm.period
    c1 = pm.model.params.c1
    n_of, s_of = pm.split_time(times)
    u_of = pm.v1_at_period_starts(v1_0, n_of)
    Ia_s, Ib_s, K1_s, K2_s = chebyshev_values((pm.Ia, pm.Ib, pm.K1, pm.K2), s_of)
    v1 = np.exp(Ia_s) * (u_of + Ib_s)
    K1T, K2T = float(pm.K1(T)), float(pm.K2(T))
    n_last = int(n_of[-1])
    if split is None:
        split = SpeedSplit(pm, tol, _speed_range(pm, v1_0, n_last))
    degree = max(getattr(pm, name).degree() for name in ("Ia", "Ib", "K1", "K2"))
    tables = 0

    n_samples = times.size
    psi_start = np.empty(n_samples)  # psi(n_k T)
    u_sum = np.empty(n_samples)  # sum_{m < n_k} u_m
    w_in = np.empty(n_samples, dtype=complex)  # w(t_k) - w(n_k T), before the turn exp(i psi)
    w_start = np.empty(n_samples, dtype=complex)  # w(n_k T)

    psi_sum = _Compensated(float(psi_0))
    w_sum = _Compensated(complex(x_0, y_0) + c1 * np.exp(1j * psi_0))
    u_total = _Compensated(0.0)
    nfev = split.setup_evaluations()
    counts = {"steepest_descent": 0, "composite": 0}
    n0 = 0
    k0 = 0  # first sample not yet assigned
    while n0 <= n_last:
        # batch of periods [n0, n1): size from the cost of its first period
        u0 = pm.v1_at_period_starts(v1_0, n0)
        by_rule0 = bool(split.uses_rule(np.array([u0]))[0])
        p0 = int(pm.panel_count(u0, tol))
        cost = _RULE_COST if by_rule0 else PANEL_NODES * p0
        n1 = min(n_last + 1, n0 + max(1, _BATCH_BUDGET // cost))
        if not by_rule0:
            # composite periods share the batch's largest panel count: keep it within 25 %
            while n1 - n0 > 1 and pm.panel_count(
                    pm.v1_at_period_starts(v1_0, n1 - 1), tol) > 1.25 * p0 + 2:
                n1 = n0 + (n1 - n0) // 2
        n = np.arange(n0, n1)
        u = pm.v1_at_period_starts(v1_0, n)
        rule = split.uses_rule(u)
        composite = np.flatnonzero(~rule)
        panels = int(pm.panel_count(np.max(np.abs(u[composite])), tol)) if composite.size else 1
        if panels * PANEL_NODES * composite.size > 2 * _BATCH_BUDGET and n.size > 1:
            n1 = n0 + max(1, _BATCH_BUDGET // (PANEL_NODES * panels))
            n, u, rule = n[: n1 - n0], u[: n1 - n0], rule[: n1 - n0]
            composite = np.flatnonzero(~rule)
        W = np.empty(n.size, complex)
        row = np.full(n.size, -1)  # row of each composite period in per_panel
        if composite.size:
            per_panel = pm.panel_integrals(u[composite], panels)  # (periods, panels)
            tables += panels * PANEL_NODES * 4 * (degree + 1)
            nfev += per_panel.size * PANEL_NODES
            W[composite] = per_panel.sum(axis=1)
            row[composite] = np.arange(composite.size)
        if rule.any():
            W[rule] = split.full(u[rule])
            nfev += int(rule.sum()) * split.period_evaluations
        counts["composite"] += int(composite.size)
        counts["steepest_descent"] += int(n.size - composite.size)

        psi_n = _exclusive_cumsum(u * K1T + K2T, psi_sum.value)
        steps = np.exp(1j * psi_n) * W
        w_n = _exclusive_cumsum(steps, w_sum.value)
        usum_n = _exclusive_cumsum(u, u_total.value)

        # samples inside this batch of periods
        k1 = int(np.searchsorted(n_of, n1, side="left"))
        if k1 > k0:
            ks = np.arange(k0, k1)
            local = n_of[ks] - n0
            inside = np.empty(ks.size, complex)
            by_rule = rule[local]
            if by_rule.any():
                j = ks[by_rule]
                inside[by_rule] = split.partial(u_of[j], s_of[j])
                nfev += int(by_rule.sum()) * split.sample_evaluations
            cp = np.flatnonzero(~by_rule)
            # samples in chunks: (samples, panels) rows stay within the batch budget
            for c in np.array_split(cp, max(1, -(-cp.size * panels // _BATCH_BUDGET))):
                if c.size:
                    inside[c], evaluations = _composite_samples(
                        pm, u_of[ks[c]], s_of[ks[c]], per_panel[row[local[c]]], tol)
                    nfev += evaluations
            psi_start[ks] = psi_n[local]
            u_sum[ks] = usum_n[local]
            w_in[ks] = inside
            w_start[ks] = w_n[local]
            k0 = k1

        psi_sum.add(float(np.sum(u * K1T + K2T)))
        w_sum.add(complex(np.sum(steps)))
        u_total.add(float(np.sum(u)))
        n0 = int(n[-1]) + 1

    if work is not None:
        work["tables"] = tables
    if info is not None:
        info["steepest_descent_periods"] = counts["steepest_descent"]
        info["composite_periods"] = counts["composite"]
        info["steepest_descent_from_speed"] = float(split.u_switch[+1])
    psi = psi_start + u_of * K1_s + K2_s
    w = w_start + np.exp(1j * psi_start) * w_in
    z = w - c1 * np.exp(1j * psi)
    rows = [v1, psi, z.real, z.imag]
    if physical is not None and physical.h1 is not None and physical.h2 is not None:
        rows += _wheel_angles(pm, physical, times, n_of, s_of, u_of, u_sum, psi - psi_0)
    return np.vstack(rows), nfev


#: Gauss-Legendre node counts for the partial panel of a sample (see phase_limit)
_SAMPLE_NODES = (8, 12, 16, 20, 24)


def _composite_samples(pm: PeriodMap, u, s, per_panel, tol):
    """W(u; 0, s) for samples in composite periods, from their period's panel integrals.

    The full panels come from ``per_panel`` (one row per sample); the partial panel is done
    from its nearer end, with the fewest nodes of _SAMPLE_NODES whose phase limit covers its
    phase and that keep at least the panel rule's density of nodes (plus four).
    Returns the integrals and the integrand evaluations spent.
    """
    panels = per_panel.shape[1]
    h = pm.period / panels
    cum = np.concatenate([np.zeros((u.size, 1), complex), np.cumsum(per_panel, axis=1)], axis=1)
    full = np.minimum(np.floor(s / h), panels - 1).astype(np.int64)
    lam = s / h - full  # position in the partial panel, in [0, 1]
    back = lam > 0.5  # from the panel's right end
    rows = np.arange(u.size)
    out = np.where(back, cum[rows, full + 1], cum[rows, full])
    r1, r2 = pm.phase_rates()
    short = np.minimum(lam, 1.0 - lam)
    kappa = 0.5 * h * (np.abs(u) * r1 + r2) * short
    need = np.full(u.size, PANEL_NODES)
    for nodes in reversed(_SAMPLE_NODES):
        fits = (kappa <= phase_limit(tol, nodes)) & (nodes >= PANEL_NODES * short + 4)
        need = np.where(fits, nodes, need)
    k = np.flatnonzero(short > 0)
    if not k.size:
        return out, 0
    lo = np.where(back[k], s[k], full[k] * h)
    hi = np.where(back[k], (full[k] + 1) * h, s[k])
    seg = pm.panel_segment_integrals(u[k], lo, hi, full[k], panels, need[k])
    out[k] += np.where(back[k], -seg, seg)
    return out, int(np.sum(need[k]))


def _speed_range(pm: PeriodMap, v1_0: float, n_last: int) -> np.ndarray:
    """The extreme period-start speeds of each sign up to period n_last (u_n is monotone in
    n, a geometric approach to the attractor or a linear growth, so the ends suffice; the
    attractor is included for a start across it)."""
    ends = pm.v1_at_period_starts(v1_0, np.array([0, n_last]))
    return np.concatenate([ends, [float(np.clip(0.0, *np.sort(ends)))]])


def _wheel_angles(pm: PeriodMap, physical, times, n_of, s_of, u_of, u_sum, turned):
    """phi11, phi12, phi21, phi22 of (2.2), from zero, in closed form over the periods."""
    T = pm.period
    control = pm.control
    c1 = pm.model.params.c1

    def integral(p, q=None):
        """int_0^t (p v1 + q) at the sample times."""
        P, Q = pm.primitive(p, q)
        return P(T) * u_sum + n_of * Q(T) + u_of * P(s_of) + Q(s_of)

    def one(t):
        return np.ones_like(np.asarray(t, dtype=float))

    def cos_phi(t):
        return np.cos(control.phi(t))

    def g_sin(t):
        return pm.g(t) * np.sin(control.phi(t))

    def h_sin(t):
        return pm.h(t) * np.sin(control.phi(t))

    int_v1 = integral(one)
    # u2 = v1 cos(phi) + v2 sin(phi) with v2 = -c1 omega, omega = g v1 + h (model.kinematics)
    int_u2 = integral(cos_phi) - c1 * integral(g_sin, h_sin)
    turned2 = turned + (control.phi(times) - control.phi(0.0))
    h1, h2, b1, b2 = physical.h1, physical.h2, physical.b1, physical.b2
    return [(b1 * turned - int_v1) / h1, (-b1 * turned - int_v1) / h1,
            (b2 * turned2 - int_u2) / h2, (-b2 * turned2 - int_u2) / h2]
