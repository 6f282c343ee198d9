"""A systematic search for other readings of the figures that disagree with the print.

A printed figure can disagree with a run of its caption's parameters because a parameter was
misprinted, because the panel and its caption differ, because the paper plots another sign
convention, or because the time span, which the paper does not print, was another one. For one
figure (a :class:`SearchGroup`: the panels that share its parameters) :func:`search_group`
scores candidate readings against every printed reading of those panels (the RMS of
(computed - printed) / tolerance, :func:`rollerracer.paper.comparison.score`):

1. *discrete* readings the paper or its notes suggest: the model-level variants of
   ``docs/paper-notes.md`` (λ2 with the opposite sign; the captions' "v2 = 0" start), the
   caption's values where a panel's label differs (``[[variant]]`` in
   ``data/paper_readings.toml``), the body parameters of every other figure (J1, J2, M, c1,
   c2, δ, ε, k1, k2, b1, b2) with this figure's own control -- for a path figure whose span
   is not printed, each also with a refitted time span --, swapped pairs (c1 and c2, J1 and
   J2, ε and δ) and sign flips of δ and ε;
2. a continuous 1-D search over each parameter (a grid on a log range from a tenth to ten
   times the printed value, or a linear one for β and for parameters printed as 0, refined
   by :func:`scipy.optimize.minimize_scalar` on the bracket of the best grid point), and over
   the time span for path figures whose span is not printed; the optima of α and β are also
   tried at the nearest simple value (1/3, π/2, ...);
3. pairs of the best singles (each scanned member refined again in the pair), and the best
   discrete readings with a free time span.

A discrete candidate (only values the paper suggests, with at most a free time span) that
agrees with more readings than the print and at least halves its score is an *identified
misprint* (:attr:`SearchResult.identified`). Everything here runs at the reduced accuracy
of :class:`SearchSettings` (numbers only, no picture); :data:`SEARCH_MODES` has the default
``quick`` search and the heavier ``full`` one.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.optimize import minimize_scalar

from ..errors import InvalidParameterError, RollerRacerError
from ..presets import preset
from .comparison import score
from .metrics import measure
from .panels import PANELS, PanelRun, panel_problem, simulate_panel
from .readings import Reading, Variant

__all__ = [
    "SearchGroup",
    "GROUPS",
    "SearchSettings",
    "SEARCH_MODES",
    "Candidate",
    "Scan",
    "SearchResult",
    "NEGATE_LAMBDA2",
    "MOVING_START",
    "simulate_candidate",
    "measure_candidate",
    "scan_parameter",
    "search_group",
    "describe",
]

#: a transform of the run, not a preset key: the printed λ2 has the opposite sign convention
NEGATE_LAMBDA2 = "negate_lambda2"
#: a transform of the start: the captions' v2(0) = 0, i.e. v1(0) = -c2 α Ω / sin β
MOVING_START = "moving_start"
TRANSFORMS = (NEGATE_LAMBDA2, MOVING_START)
#: a discrete candidate is an identified misprint when it agrees with more readings than the
#: print and its score is at most this fraction of the print's
IDENTIFY_SCORE_RATIO = 0.5
#: the score given to a candidate whose run fails (a singular control, ...)
FAILED = 1e6
#: a 1-D search over a nonzero parameter spans this factor each way around the printed value
SCAN_FACTOR = 10.0


@dataclass(frozen=True)
class SearchGroup:
    """The panels that share one figure's parameters (a change applies to all of them)."""

    name: str
    panels: tuple[str, ...]


#: The figures, each with the panels that share its parameters.
GROUPS: tuple[SearchGroup, ...] = (
    SearchGroup("fig3", ("fig3a", "fig3b", "fig4a")),
    SearchGroup("fig4b", ("fig4b",)),
    SearchGroup("fig5", ("fig5", "fig6")),
    SearchGroup("fig7", ("fig7",)),
    SearchGroup("fig8", ("fig8",)),
    SearchGroup("fig9", ("fig9a", "fig9b")),
    SearchGroup("fig10a", ("fig10a",)),
    SearchGroup("fig10b", ("fig10b",)),
    SearchGroup("fig10c", ("fig10c",)),
)


@dataclass(frozen=True)
class SearchSettings:
    """How much a search does: grid points and refinement steps of each 1-D search, how many
    best singles are paired, how many discrete readings get a free span, and the accuracy of
    its runs (``engine``, None for each panel's own; ``per_period`` samples per period).

    The quick search runs the ``periodic`` engine (the period map and a quadrature of the
    path per period: cheaper than the panels' ODE runs over the long viscous spans of Fig. 10
    at equal accuracy; ``benchmarks/bench_reproduce.py`` measures the whole search); the
    figures themselves stay the panels' own runs.
    """

    grid: int
    refine: int
    pairs: int
    pair_refine: int
    span_refits: int
    rtol: float = 1e-6
    per_period: int = 40
    engine: str | None = None

    def to_dict(self) -> dict[str, Any]:
        return dict(self.__dict__)


SEARCH_MODES: dict[str, SearchSettings] = {
    "quick": SearchSettings(grid=5, refine=2, pairs=3, pair_refine=0, span_refits=2,
                            rtol=1e-5, engine="periodic"),
    "full": SearchSettings(grid=13, refine=10, pairs=5, pair_refine=4, span_refits=4),
}


@dataclass(frozen=True)
class Candidate:
    """One candidate reading of a figure, scored against the print.

    ``kind`` is ``printed``, ``model`` (a model-level variant), ``caption``, ``figure`` (another
    figure's parameters), ``swap``, ``sign``, ``simple`` (a scanned optimum at a simple value),
    ``span`` (the time span), ``scan`` (a scanned optimum), ``pair`` or ``refit`` (a discrete
    reading with a free span). ``discrete``: no fitted parameter but the unprinted span.
    """

    label: str
    kind: str
    overrides: tuple[tuple[str, float], ...]
    score: float
    agreed: int
    total: int
    values: Mapping[str, float] = field(default_factory=dict)
    error: str | None = None
    discrete: bool = True

    def to_dict(self) -> dict[str, Any]:
        return {"label": self.label, "kind": self.kind,
                "overrides": [list(o) for o in self.overrides], "score": self.score,
                "agreed": self.agreed, "total": self.total, "values": dict(self.values),
                "error": self.error, "discrete": self.discrete}  # fmt: skip

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Candidate:
        values = {k: (math.nan if v is None else float(v)) for k, v in data["values"].items()}
        return cls(data["label"], data["kind"], tuple((k, float(v)) for k, v in
                   data["overrides"]), float(data["score"]), int(data["agreed"]),
                   int(data["total"]), values, data["error"], bool(data["discrete"]))  # fmt: skip


@dataclass(frozen=True)
class Scan:
    """The 1-D search over one parameter: its range, optimum, score there, evaluations."""

    parameter: str
    printed: float
    lo: float
    hi: float
    log: bool
    best: float
    score: float
    agreed: int
    evaluations: int

    def to_dict(self) -> dict[str, Any]:
        return dict(self.__dict__)


@dataclass(frozen=True)
class SearchResult:
    """The candidates of one :class:`SearchGroup`, best first, and its 1-D scans."""

    group: SearchGroup
    candidates: tuple[Candidate, ...]
    scans: tuple[Scan, ...]
    evaluations: int

    @property
    def best(self) -> Candidate:
        return self.candidates[0]

    @property
    def printed(self) -> Candidate:
        return next(c for c in self.candidates if c.kind == "printed")

    @property
    def identified(self) -> Candidate | None:
        """The best discrete candidate if it is an identified misprint (see the module)."""
        printed = self.printed
        for c in self.candidates:
            if c.kind != "printed" and c.discrete and c.error is None:
                if c.agreed > printed.agreed and c.score <= IDENTIFY_SCORE_RATIO * printed.score:
                    return c
                return None
        return None

    def to_dict(self) -> dict[str, Any]:
        return {"group": [self.group.name, list(self.group.panels)],
                "candidates": [c.to_dict() for c in self.candidates],
                "scans": [s.to_dict() for s in self.scans],
                "evaluations": self.evaluations}  # fmt: skip

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> SearchResult:
        name, panels = data["group"]
        return cls(SearchGroup(name, tuple(panels)),
                   tuple(Candidate.from_dict(c) for c in data["candidates"]),
                   tuple(Scan(**s) for s in data["scans"]), int(data["evaluations"]))  # fmt: skip


# --- running one candidate ---------------------------------------------------------------


def _split(overrides: Mapping[str, float]) -> tuple[dict[str, float], set[str]]:
    plain = {k: float(v) for k, v in overrides.items() if k not in TRANSFORMS}
    return plain, {k for k in TRANSFORMS if overrides.get(k)}


def simulate_candidate(panel: str, overrides: Mapping[str, float], **kwargs: Any) -> PanelRun:
    """Run panel ``panel`` under a candidate's overrides: preset keys as in
    :meth:`~rollerracer.presets.Preset.with_overrides`, plus the transforms
    :data:`NEGATE_LAMBDA2` (λ2 read with the opposite sign) and :data:`MOVING_START` (the
    captions' v2(0) = 0: v1(0) = -c2 α Ω / sin β). ``kwargs`` go to
    :func:`~rollerracer.paper.panels.simulate_panel`.

    Raises:
        InvalidParameterError: a moving start with sin β = 0 or a non-harmonic control.
    """
    plain, transforms = _split(overrides)
    if MOVING_START in transforms:
        problem = panel_problem(panel, plain)
        c = problem.control.as_dict()
        sin_beta = math.sin(c.get("beta", 0.0))
        if c.get("kind") != "harmonic" or abs(sin_beta) < 1e-12:
            raise InvalidParameterError(
                f"v2(0) = 0 needs a harmonic control with sin(beta) != 0, got {c}"
            )
        plain["v1_0"] = -problem.params.c2 * c["alpha"] * c["Omega"] / sin_beta
    run = simulate_panel(panel, plain, **kwargs)
    if NEGATE_LAMBDA2 in transforms:
        run = PanelRun(run.spec, run.problem, run.traj.replace(lambda2=-run.traj.lambda2),
                       run.turns)  # fmt: skip
    return run


def measure_candidate(panel: str, overrides: Mapping[str, float], readings: Sequence[Reading],
                      settings: SearchSettings) -> dict[str, float]:  # fmt: skip
    """The readings of ``panel`` measured on its run under ``overrides``, at the accuracy of
    ``settings`` (keyed by :meth:`Reading.signature`)."""
    run = simulate_candidate(panel, overrides, rtol=settings.rtol, atol=settings.rtol * 1e-2,
                             fine=False, per_period=settings.per_period, engine=settings.engine)
    return {r.signature(): measure(r, run) for r in readings if r.figure == panel}


Measurer = Callable[[str, Mapping[str, float], Sequence[Reading], SearchSettings],
                    Mapping[str, float]]  # fmt: skip


def _printed_values(group: SearchGroup) -> dict[str, float]:
    """The values every panel of ``group`` prints (parameters, harmonic control, span), keyed
    as overrides: an override to one of them changes no run."""
    common: dict[str, float] | None = None
    for panel in group.panels:
        problem = panel_problem(panel)
        c = problem.control.as_dict()
        mine = {**problem.params.as_dict(), "t_end": problem.t_end}
        if c.get("kind") == "harmonic":
            mine.update(alpha=c["alpha"], Omega=c["Omega"], beta=c["beta"])
        mine = {k: float(f"{v:.10g}") for k, v in mine.items()}
        common = mine if common is None else {k: v for k, v in common.items()
                                               if mine.get(k) == v}  # fmt: skip
    return common or {}


class _Evaluator:
    """Scores overrides on a group's panels, once per distinct run: overrides to the printed
    values are dropped from the key, so a scan's grid point at the printed value is free."""

    def __init__(self, group: SearchGroup, readings: Sequence[Reading], settings: SearchSettings,
                 measurer: Measurer) -> None:  # fmt: skip
        self.group, self.settings, self.measurer = group, settings, measurer
        self.readings = [r for r in readings if r.figure in group.panels]
        self.memo: dict[tuple, tuple[dict[str, float], str | None, float, int]] = {}
        self.printed = _printed_values(group)

    def __call__(self, overrides: Mapping[str, float]):
        rounded = ((k, float(f"{v:.10g}")) for k, v in overrides.items())
        key = tuple(sorted((k, v) for k, v in rounded if self.printed.get(k) != v))
        if key not in self.memo:
            values: dict[str, float] = {}
            error = None
            try:
                for panel in self.group.panels:
                    values.update(self.measurer(panel, dict(key), self.readings, self.settings))
            except RollerRacerError as exc:
                error = " ".join(str(exc).split())
            sc, agreed = score(self.readings, values)
            if error is not None or not math.isfinite(sc):
                sc = FAILED
            self.memo[key] = (values, error, sc, agreed)
        return self.memo[key]

    def candidate(self, label: str, kind: str, overrides: Mapping[str, float],
                  discrete: bool = True) -> Candidate:  # fmt: skip
        values, error, sc, agreed = self(overrides)
        return Candidate(label, kind, tuple(sorted(overrides.items())), sc, agreed,
                         len(self.readings), values, error, discrete)  # fmt: skip


# --- the 1-D search ----------------------------------------------------------------------


def scan_parameter(
    f: Callable[[float], float], lo: float, hi: float, *, log: bool, grid: int, refine: int
) -> tuple[float, float]:
    """Minimise ``f`` over [lo, hi]: a grid of ``grid`` points (geometric when ``log``, for
    one sign of the parameter; on a linear range an odd number, so that its centre is on the
    grid), then bounded Brent (:func:`scipy.optimize.minimize_scalar`, at most ``refine``
    iterations) on the bracket of the best grid point.

    Returns:
        (the best argument found, its value).
    """
    to_x = (lambda u: math.copysign(math.exp(u), lo)) if log else (lambda u: u)
    a, b = (math.log(abs(lo)), math.log(abs(hi))) if log else (lo, hi)
    if not log and grid % 2 == 0:
        grid += 1
    us = np.linspace(a, b, grid)
    seen = [(f(to_x(float(u))), float(u)) for u in us]
    best_val, best_u = min(seen)
    i = int(np.argmin([v for v, _ in seen]))
    if refine > 0 and grid > 1:
        lo_u, hi_u = float(us[max(i - 1, 0)]), float(us[min(i + 1, grid - 1)])
        res = minimize_scalar(lambda u: f(to_x(u)), bounds=(lo_u, hi_u), method="bounded",
                              options={"maxiter": refine, "xatol": 1e-4 * (b - a)})  # fmt: skip
        if res.fun < best_val:
            best_val, best_u = float(res.fun), float(res.x)
    return to_x(best_u), best_val


@dataclass(frozen=True)
class _Axis:
    """One parameter the 1-D search varies: its override keys (tied keys move together)."""

    name: str
    keys: tuple[str, ...]
    printed: float
    lo: float
    hi: float
    log: bool

    def overrides(self, value: float) -> dict[str, float]:
        return {k: value for k in self.keys}


def _axes(group: SearchGroup) -> list[_Axis]:
    problem = panel_problem(group.panels[0])
    p = problem.params.as_dict()
    c = problem.control.as_dict()
    axes = []
    f = SCAN_FACTOR
    for name in ("J1", "J2", "M", "c1", "c2", "delta", "eps"):
        v = p[name]
        if v == 0:
            axes.append(_Axis(name, (name,), v, -1.0, 1.0, False))
        else:
            axes.append(_Axis(name, (name,), v, v / f, f * v, True))
    for a, b in (("k1", "k2"), ("b1", "b2")):
        if p[a] or p[b]:
            if p[a] == p[b]:
                axes.append(_Axis(f"{a} = {b}", (a, b), p[a], p[a] / f, f * p[a], True))
            else:
                axes += [_Axis(k, (k,), p[k], p[k] / f, f * p[k], True) for k in (a, b) if p[k]]
    if c.get("kind") == "harmonic":
        axes.append(_Axis("alpha", ("alpha",), c["alpha"], c["alpha"] / f, f * c["alpha"], True))
        axes.append(_Axis("Omega", ("Omega",), c["Omega"], c["Omega"] / f, f * c["Omega"], True))
        axes.append(_Axis("beta", ("beta",), c["beta"], -math.pi, math.pi, False))
    span = _span_axis(group)
    if span is not None:
        axes.append(span)
    return axes


def _span_axis(group: SearchGroup) -> _Axis | None:
    """The time span, free for a path figure whose span follows no printed axis or turn."""
    spec = PANELS[group.panels[0]]
    if len(group.panels) != 1 or not spec.is_path or spec.turns:
        return None
    problem = panel_problem(group.panels[0])
    t_end, T = problem.t_end, problem.control.period
    return _Axis("t_end", ("t_end",), t_end, max(3 * T, t_end / 10), 2 * t_end, True)


def _simple_value(name: str, x: float) -> float | None:
    """The simplest value near ``x`` for an angle parameter: β a multiple of π/4, α a fraction
    n/d with d <= 3 within 5 %; None for other parameters or when none is close."""
    if name == "beta":
        return round(x / (math.pi / 4)) * (math.pi / 4)
    if name == "alpha":
        for d in (1, 2, 3):
            n = round(x * d)
            if n and abs(n / d - x) <= 0.05 * abs(x):
                return n / d
    return None


def describe(value: float) -> str:
    """A number as the paper prints it: 1/3, 3/2, π/2, ... or ``%.4g``."""
    for mult, text in ((0.25, "π/4"), (0.5, "π/2"), (0.75, "3π/4"), (1.0, "π"), (1.5, "3π/2")):
        for sign, s in ((1, ""), (-1, "-")):
            if value and math.isclose(value, sign * mult * math.pi, rel_tol=1e-9):
                return s + text
    for d in (2, 3, 4):
        n = round(value * d)
        if n % d and math.isclose(value, n / d, rel_tol=1e-9):
            return f"{n}/{d}"
    return f"{value:.4g}"


def _label(overrides: Mapping[str, float]) -> str:
    parts = []
    for k, v in sorted(overrides.items()):
        if k == NEGATE_LAMBDA2:
            parts.append("λ2 with the opposite sign")
        elif k == MOVING_START:
            parts.append("v2(0) = 0 (v1(0) = -c2 α Ω / sin β)")
        else:
            parts.append(f"{k} = {describe(v)}")
    return ", ".join(parts)


# --- discrete candidates -----------------------------------------------------------------

#: the body parameters: what another figure's parameter set replaces (the control stays)
BODY = ("J1", "J2", "M", "c1", "c2", "delta", "eps", "k1", "k2", "b1", "b2")


def _other_figures(group: SearchGroup) -> list[tuple[str, dict[str, float]]]:
    """The distinct body parameter sets (:data:`BODY`) of the other figures, labelled by
    figure."""
    own = panel_problem(group.panels[0]).params.as_dict()
    seen: dict[tuple, str] = {}
    for spec in PANELS.values():
        p = preset(spec.preset)
        values = tuple(p.params.as_dict()[k] for k in BODY)
        seen.setdefault(values, p.figure)
    out = []
    for values, figure in seen.items():
        mine = dict(zip(BODY, values, strict=True))
        if any(mine[k] != own[k] for k in BODY):
            out.append((f"parameters of {figure}", mine))
    return out


def _discrete(group: SearchGroup, variants: Iterable[Variant],
              readings: Sequence[Reading]) -> list[tuple[str, str, dict[str, float]]]:  # fmt: skip
    problem = panel_problem(group.panels[0])
    p = problem.params.as_dict()
    c = problem.control.as_dict()
    out: list[tuple[str, str, dict[str, float]]] = []
    if any(r.quantity == "lambda2" for r in readings if r.figure in group.panels):
        out.append(("λ2 with the opposite sign", "model", {NEGATE_LAMBDA2: 1.0}))
    if c.get("kind") == "harmonic" and abs(math.sin(c["beta"])) > 1e-12:
        out.append(("v2(0) = 0 as the caption says", "model", {MOVING_START: 1.0}))
    for v in variants:
        if v.figure in group.panels:
            out.append((f"{v.label} ({v.source})", "caption", dict(v.overrides)))
    out += [(label, "figure", ov) for label, ov in _other_figures(group)]
    for a, b in (("c1", "c2"), ("J1", "J2"), ("eps", "delta")):
        if p[a] != p[b]:
            out.append((f"{a}, {b} swapped", "swap", {a: p[b], b: p[a]}))
    for k in ("delta", "eps"):
        if p[k]:
            out.append((f"{k} = {describe(-p[k])} (sign)", "sign", {k: -p[k]}))
    return out


# --- the search ----------------------------------------------------------------------------


def search_group(
    group: SearchGroup,
    readings: Sequence[Reading],
    variants: Iterable[Variant] = (),
    settings: SearchSettings = SEARCH_MODES["quick"],
    *,
    measurer: Measurer = measure_candidate,
) -> SearchResult:
    """Search other readings of one figure (see the module). ``measurer(panel, overrides,
    readings, settings)`` gives the readings of a panel under overrides
    (:func:`measure_candidate`: a run; replaceable, e.g. by a known function in a test)."""
    ev = _Evaluator(group, readings, settings, measurer)
    printed = ev.candidate("as printed", "printed", {})
    singles: list[tuple[Candidate, _Axis | None]] = []
    for label, kind, ov in _discrete(group, variants, readings):
        singles.append((ev.candidate(label, kind, ov), None))
    scans = []
    for axis in _axes(group):
        before = len(ev.memo)
        best, _ = scan_parameter(lambda x, a=axis: ev(a.overrides(x))[2], axis.lo, axis.hi,
                                 log=axis.log, grid=settings.grid,
                                 refine=settings.refine)  # fmt: skip
        cand = ev.candidate(_label(axis.overrides(best)),
                            "span" if axis.name == "t_end" else "scan", axis.overrides(best),
                            discrete=axis.name == "t_end")  # fmt: skip
        scans.append(Scan(axis.name, axis.printed, axis.lo, axis.hi, axis.log, best, cand.score,
                          cand.agreed, len(ev.memo) - before))  # fmt: skip
        singles.append((cand, axis))
        simple = _simple_value(axis.name, best)
        if simple is not None and not math.isclose(simple, axis.printed, abs_tol=1e-12):
            singles.append((ev.candidate(_label(axis.overrides(simple)) + " (simple value)",
                                         "simple", axis.overrides(simple)), None))  # fmt: skip
    pool = singles + _pairs(ev, singles, printed, settings)
    figures = [c for c, _ in singles if c.kind == "figure"]
    refits = _span_refits(ev, group, figures, len(figures), settings)
    pool += refits + _span_refits(ev, group, [c for c, _ in pool], settings.span_refits,
                                  settings, done={c.overrides for c in figures})  # fmt: skip
    everything = {c.overrides: c for c, _ in pool}
    everything.setdefault(printed.overrides, printed)
    everything[printed.overrides] = printed
    ranked = sorted(everything.values(), key=lambda c: (c.score, c.kind != "printed", c.label))
    return SearchResult(group, tuple(ranked), tuple(scans), len(ev.memo))


def _refine_axis(ev: _Evaluator, axis: _Axis, base: Mapping[str, float], value: float,
                 refine: int) -> float:  # fmt: skip
    """Re-optimise one scanned parameter within ±30 % (β: ±π/6) with the others fixed."""
    if refine <= 0:
        return value
    if axis.log:
        lo, hi = value / 1.3, value * 1.3
    else:
        lo, hi = value - math.pi / 6, value + math.pi / 6
    best, _ = scan_parameter(lambda x: ev({**base, **axis.overrides(x)})[2], lo, hi,
                             log=axis.log, grid=3, refine=refine)  # fmt: skip
    return best


def _best_singles(singles, printed: Candidate, count: int):
    ranked = sorted((s for s in singles if s[0].error is None and s[0].score < printed.score),
                    key=lambda s: s[0].score)  # fmt: skip
    chosen: list[tuple[Candidate, _Axis | None]] = []
    for cand, axis in ranked:
        keys = {k for k, _ in cand.overrides}
        if all(keys.isdisjoint(k for k, _ in c.overrides) for c, _ in chosen):
            chosen.append((cand, axis))
        if len(chosen) == count:
            break
    return chosen


def _pairs(ev: _Evaluator, singles, printed: Candidate, settings: SearchSettings):
    """Pairs of the best singles, and pairs of the best discrete singles (distinct keys,
    each better than the print)."""
    pairs: dict[tuple, tuple] = {}
    for pool in (singles, [s for s in singles if s[0].discrete]):
        chosen = _best_singles(pool, printed, settings.pairs)
        for i in range(len(chosen)):
            for j in range(i + 1, len(chosen)):
                pairs.setdefault((chosen[i][0].overrides, chosen[j][0].overrides),
                                 (chosen[i], chosen[j]))  # fmt: skip
    out = []
    for (a, ax_a), (b, ax_b) in pairs.values():
        ov = {**dict(a.overrides), **dict(b.overrides)}
        for axis in (ax_a, ax_b):
            if axis is not None:
                base = {k: v for k, v in ov.items() if k not in axis.keys}
                ov = {**base, **axis.overrides(_refine_axis(ev, axis, base, ov[axis.keys[0]],
                                                            settings.pair_refine))}  # fmt: skip
        label = "; ".join(
            c.label if ax is None else _label(ax.overrides(ov[ax.keys[0]]))
            for c, ax in ((a, ax_a), (b, ax_b))
        )
        discrete = a.discrete and b.discrete
        out.append((ev.candidate(label, "pair", ov, discrete=discrete), None))
    return out


def _span_refits(ev: _Evaluator, group: SearchGroup, candidates: Sequence[Candidate],
                 count: int, settings: SearchSettings, done: Iterable[tuple] = ()):  # fmt: skip
    """The ``count`` best of the discrete ``candidates`` again with a free time span (path
    figures only; not those whose overrides are among ``done``, refitted already)."""
    axis = _span_axis(group)
    if axis is None:
        return []
    done = set(done)
    ranked = sorted((c for c in candidates if c.discrete and c.error is None
                     and "t_end" not in dict(c.overrides) and c.overrides not in done),
                    key=lambda c: c.score)  # fmt: skip
    out = []
    for cand in ranked[:count]:
        base = dict(cand.overrides)
        best, _ = scan_parameter(lambda x, b=base: ev({**b, **axis.overrides(x)})[2], axis.lo,
                                 axis.hi, log=True, grid=settings.grid,
                                 refine=settings.refine)  # fmt: skip
        ov = {**base, **axis.overrides(best)}
        out.append((ev.candidate(f"{cand.label}, t_end = {describe(best)}", "refit", ov), None))
    return out
