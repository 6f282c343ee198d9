"""The steepest-descent rule against the composite Gauss-Legendre rule and stationary phase.

The reference everywhere is the period map's composite rule with three times the panels that
its tolerance 1e-14 asks for (another node set than the engine's default); the comparison is
relative to the size of the stationary contributions, sqrt(2 pi |u| / |K1''(c)|) E(c) summed
over the stationary points c (halved at the ends), which W(u) is a sum of: near a speed where
they cancel |W| itself is no scale. The tolerance is 1e-12 plus the round-off of the phase
itself, 2 eps |u| max|K1| (u K1 is known to no better in double precision: at u ~ 1e5 two
composite rules with different panel counts differ by 1e-12 too).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import rollerracer as rr
from rollerracer.control import Fourier
from rollerracer.engines import oscillatory
from rollerracer.engines.oscillatory import (
    SpeedSplit,
    critical_points,
    oscillatory_rule,
    u_min_bound,
    u_min_floor,
)
from rollerracer.model import Model, period_map

FIG5 = rr.preset("fig5")
#: five stationary points a period (phi = 0.1 sin t + 0.3 sin 2t), the ends among them
FOURIER = Fourier(Omega=1.0, a0=0.0, cos=(), sin=(0.1, 0.3))


def _map(control=FIG5.control, **changes):
    return period_map(Model(FIG5.params.replace(**changes)), control)


@pytest.fixture(scope="module")
def fig5():
    pm = _map()
    return pm, oscillatory_rule(pm, +1), oscillatory_rule(pm, -1)


def reference(pm, u, s=None):
    """W(u; 0, s) by composite Gauss-Legendre with 3x the panels asked for tol 1e-14."""
    u = np.atleast_1d(np.asarray(u, dtype=float))
    s = np.full(u.size, pm.period) if s is None else np.atleast_1d(np.asarray(s, float))
    out = np.empty(u.size, complex)
    for i, (ui, si) in enumerate(zip(u, s, strict=True)):
        panels = 3 * int(pm.panel_count(ui, 1e-14))
        h = pm.period / panels
        full = min(int(si // h), panels)
        out[i] = pm.panel_integrals(np.array([ui]), panels)[0, :full].sum()
        if full < panels:
            out[i] += pm.segment_integrals(ui, full * h, si)[0]
    return out


def stationary_scale(pm, u):
    """sum over stationary c of sqrt(2 pi |u| / |K1''(c)|) E(c) (halved at the ends)."""
    c, stationary = critical_points(pm)
    d2 = pm.K1.deriv(2)
    total = 0.0
    for j in np.flatnonzero(stationary):
        weight = 0.5 if j in (0, c.size - 1) else 1.0
        total += weight * math.sqrt(2 * math.pi / abs(float(d2(c[j])))) * float(
            np.exp(pm.Ia(c[j])))
    return total * np.sqrt(np.abs(u))


def tolerance(pm, u):
    """1e-12 plus the round-off of the phase u K1 (see the module docstring)."""
    k1 = float(np.max(np.abs(pm.K1(np.linspace(0.0, pm.period, 257)))))
    return 1e-12 + 2 * np.finfo(float).eps * np.abs(u) * k1


def _speeds(rule, n, seed, top=1e5):
    rng = np.random.default_rng(seed)
    return rule.nu * np.exp(rng.uniform(math.log(rule.u_min), math.log(top), n))


def test_fig5_critical_points_are_the_aligned_instants():
    c, stationary = critical_points(_map())
    np.testing.assert_allclose(c, [0.0, math.pi, 2 * math.pi], atol=1e-12)
    assert stationary.all()


@pytest.mark.parametrize("sign", [+1, -1])
def test_whole_period_agrees_with_the_composite_rule(fig5, sign):
    pm, plus, minus = fig5
    rule = plus if sign > 0 else minus
    assert rule.u_min < 2000.0  # fig5: the rule takes over from u ~ 1400
    u = _speeds(rule, 24, seed=3 + sign)
    err = np.abs(rule.full(u) - reference(pm, u)) / stationary_scale(pm, u)
    assert np.all(err <= tolerance(pm, u)), err


def test_partial_periods_agree_with_the_composite_rule(fig5):
    pm, rule, _ = fig5
    rng = np.random.default_rng(7)
    u = _speeds(rule, 30, seed=8)
    s = rng.uniform(0.0, pm.period, u.size)
    # exact ends and critical points, and samples a little off them (the Gauss-Legendre branch)
    s[:6] = [0.0, math.pi, pm.period, 1e-3, math.pi + 2e-3, pm.period - 1e-2]
    err = np.abs(rule.partial(u, s) - reference(pm, u, s)) / stationary_scale(pm, u)
    assert np.all(err <= tolerance(pm, u)), err


def test_fourier_control_with_five_stationary_points():
    pm = _map(FOURIER)
    c, stationary = critical_points(pm)
    assert c.size == 5 and stationary.all()
    rule = oscillatory_rule(pm, +1)
    u = _speeds(rule, 12, seed=11)
    s = np.random.default_rng(12).uniform(0.0, pm.period, u.size)
    scale = stationary_scale(pm, u)
    tol = tolerance(pm, u)
    assert np.all(np.abs(rule.full(u) - reference(pm, u)) / scale <= tol)
    assert np.all(np.abs(rule.partial(u, s) - reference(pm, u, s)) / scale <= tol)


def test_viscous_friction_at_large_speed():
    """With friction E(T) < 1 and K1(T) != 0; the rule is the same (weak friction, fast run)."""
    pm = _map(k1=0.01, k2=0.02, b1=1.0, b2=0.5)
    assert pm.multiplier < 1.0 and abs(float(pm.K1(pm.period))) > 1e-6
    rule = oscillatory_rule(pm, +1)
    u = _speeds(rule, 12, seed=13, top=3e4)
    err = np.abs(rule.full(u) - reference(pm, u)) / stationary_scale(pm, u)
    assert np.all(err <= tolerance(pm, u)), err


def test_stationary_phase_is_the_leading_term(fig5):
    """M(pi) ~ e^{i sigma pi/4} sqrt(2 pi/(u K1'')) (u A + B): the error falls like 1/u.

    M(pi) is the contribution of the aligned instant t = pi (both paths leaving it), divided
    by exp(i u K1(pi)); the leading term is the stationary-phase term of the turning law.
    """
    pm, rule, _ = fig5
    c = math.pi
    k2 = float(pm.K1.deriv(2)(c))
    Ia, Ib, K2 = (float(f(c)) for f in (pm.Ia, pm.Ib, pm.K2))
    errors = []
    for u in (2e3, 8e3, 3.2e4):
        leading = (np.exp(1j * (math.copysign(math.pi / 4, k2) + K2))
                   * math.sqrt(2 * math.pi / (u * abs(k2))) * math.exp(Ia) * (u + Ib))
        GR, GL = rule._critical_values(np.array([u]))
        errors.append(abs((GR[1, 0] - GL[1, 0]) / leading - 1.0))
    assert errors[0] < 1e-2
    for a, b in zip(errors[:-1], errors[1:], strict=True):
        assert 3.0 < a / b < 5.0  # O(1/u): a factor 4 in u gives a factor 4


def test_error_estimates_are_small(fig5):
    _, rule, _ = fig5
    rule.full(_speeds(rule, 5, seed=1))
    assert 0.0 < rule.table_tail() < 1e-12
    assert all(p.tail < 1e-13 for p in rule.right + rule.left if p is not None)


def test_no_rule_at_a_degenerate_stationary_point():
    """phi = 0.3 (1 - cos t) touches 0 without crossing: K1' = K1'' = 0 at t = 0."""
    pm = _map(Fourier(Omega=1.0, a0=0.3, cos=(-0.3,), sin=()))
    assert oscillatory_rule(pm, +1) is None


# --- the choice the engine makes ---------------------------------------------------------------
def test_the_engine_choice_agrees_with_the_composite_rule_from_1_to_1e5(fig5):
    """Whichever rule SpeedSplit picks (composite below u_min, steepest descent above)."""
    pm = fig5[0]
    rng = np.random.default_rng(21)
    u = np.concatenate([np.exp(rng.uniform(0.0, math.log(1e5), 30)), [1.0, 1e5]])
    u *= np.where(rng.uniform(size=u.size) < 0.3, -1.0, 1.0)
    split = SpeedSplit(pm, 1e-13, u)
    assert split.uses_rule(u).sum() >= 10 and (~split.uses_rule(u)).sum() >= 5
    err = np.abs(split.displacement(u) - reference(pm, u)) / stationary_scale(pm, u)
    assert np.all(err <= tolerance(pm, u)), err


def _without_rule(monkeypatch):
    monkeypatch.setattr(SpeedSplit, "min_panels", 10**9)


@pytest.mark.parametrize("case", ["fig5", "friction"])
def test_periodic_engine_with_and_without_the_rule(case, monkeypatch):
    """Long runs: x, y at every sample agree with the composite-only engine."""
    if case == "fig5":
        params, initial, t_end = FIG5.params, FIG5.initial, 16000.0
    else:  # weak friction, started fast: the speed decays from 3000 and stays above u_min
        params = FIG5.params.replace(k1=2e-5, k2=4e-5, b1=1.0, b2=0.5)
        initial, t_end = dict(v1_0=3000.0, psi_0=0.4), 1500.0
    run = dict(engine="periodic", rtol=1e-12, samples=301)
    fast = rr.simulate(params, FIG5.control, t_end, **initial, **run)
    assert fast.info["steepest_descent_periods"] > 100
    _without_rule(monkeypatch)
    slow = rr.simulate(params, FIG5.control, t_end, **initial, **run)
    assert slow.info["steepest_descent_periods"] == 0
    z_fast, z_slow = fast.x + 1j * fast.y, slow.x + 1j * slow.y
    assert np.max(np.abs(z_fast - z_slow)) <= 1e-11 * np.max(np.abs(z_slow))
    np.testing.assert_allclose(fast.psi, slow.psi, rtol=0, atol=1e-9)


@pytest.mark.parametrize("control", [
    FIG5.control, FOURIER, Fourier(Omega=1.3, a0=0.2, cos=(0.1, 0.05), sin=(0.3, 0.0, 0.02)),
    Fourier(Omega=1.0, a0=0.1, cos=(), sin=(0.3,))],
    ids=["fig5", "five-stationary", "fourier", "offset"])
def test_the_cheap_floor_is_below_the_bound(control):
    """u_min_floor (s = 0 alone) never exceeds u_min_bound (every critical point): the engine
    may skip finding the critical points below it without changing its choice."""
    pm = _map(control)
    assert 0.0 < u_min_floor(pm) <= u_min_bound(pm)


def test_sample_paths_converge_in_the_laguerre_nodes(fig5, monkeypatch):
    """Partial periods with the engine's 12 Gauss-Laguerre nodes on the paths leaving the
    samples against 16 (without the two beyond p = 40, whose weights are below 5e-18)."""
    pm, rule, _ = fig5
    u = _speeds(rule, 200, seed=31)
    s = np.random.default_rng(32).uniform(0.0, pm.period, u.size)
    engine = rule.partial(u, s)
    assert rule.fallbacks == 0
    p, w = np.polynomial.laguerre.laggauss(16)
    monkeypatch.setattr(oscillatory, "gauss_laguerre", lambda n: (p[p <= 40.0], w[p <= 40.0]))
    finer = rule.partial(u, s)
    assert rule.fallbacks == 0
    assert np.all(np.abs(engine - finer) <= 1e-14 * stationary_scale(pm, u))


def test_a_path_of_no_length_gives_no_finite_switch_speed():
    """u_min = P_DECAY / t_max^2 (36 / 6^2 = 1); at t_max = 0 it is inf, not a
    ZeroDivisionError (the old floor 1e-300 squared underflowed to 0)."""
    assert oscillatory._decay_speed(6.0) == 1.0
    assert oscillatory._decay_speed(0.0) == math.inf
    assert oscillatory._decay_speed(1e-200) == math.inf
