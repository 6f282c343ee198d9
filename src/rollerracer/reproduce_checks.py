"""Other readings of the figures that disagree: run them and see which fits the print.

A printed figure can disagree with a run of its caption's parameters because a parameter was
misprinted (c1 and c2 swapped, a value of a neighbouring figure), because the panel and its
caption differ, or because the time span, which the paper does not print, was another one.
Each :class:`CheckGroup` lists such candidate readings of one figure as ``--set``-style
overrides of its preset (or ``negate_lambda2``: the same run read with the opposite sign
convention for λ2); :func:`run_checks` measures the printed readings
(``data/paper_readings.toml``) on every candidate and :func:`score_checks` ranks them by the
root mean square of (computed - printed) / tolerance (smaller is better; a reading the run
cannot provide, e.g. a missing turn, counts as 10 tolerances).
"""

from __future__ import annotations

import math
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from .errors import RollerRacerError

__all__ = ["CheckGroup", "Candidate", "CheckResult", "CHECKS", "run_checks", "score_checks"]

#: penalty, in tolerances, of a reading that a candidate run cannot provide
MISSING_PENALTY = 10.0
#: samples per period of the runs of a check (numbers only, no picture)
CHECK_PER_PERIOD = 40


@dataclass(frozen=True)
class CheckGroup:
    """Candidate readings of one figure: ``variants`` maps a label to preset overrides."""

    name: str
    panels: tuple[str, ...]
    question: str
    variants: tuple[tuple[str, tuple[tuple[str, float], ...]], ...]


def _v(label: str, **overrides: float) -> tuple[str, tuple[tuple[str, float], ...]]:
    return label, tuple(sorted(overrides.items()))


AS_PRINTED = "as printed"
PI = math.pi
#: the parameters of Fig. 9 (besides friction, alpha and beta, which Fig. 10 shares)
FIG9 = {"J1": 20.0, "J2": 3.0, "M": 3.0, "c1": 1.0, "c2": 2.0, "delta": 10.0}
#: an override that is no parameter: the reading's lambda2 has the opposite sign convention
NEGATE_LAMBDA2 = "negate_lambda2"

#: The figures checked, with their candidate readings (the first is always the print).
CHECKS: tuple[CheckGroup, ...] = (
    CheckGroup(
        "fig3", ("fig3a", "fig3b", "fig4a"),
        "v1 grows about 7 % faster than printed: a misprinted parameter?",
        (
            _v(AS_PRINTED), _v("lambda2 with the opposite sign", **{NEGATE_LAMBDA2: 1}),
            _v("c1, c2 swapped", c1=1, c2=2), _v("J1 = 20", J1=20),
            _v("J1 = 40", J1=40), _v("J2 = 2", J2=2), _v("M = 4", M=4),
            _v("delta = 1", delta=1), _v("eps = 2", eps=2), _v("alpha = 0.3", alpha=0.3),
        ),
    ),
    CheckGroup(
        "fig5", ("fig5", "fig6"),
        "the racer turns much farther away than printed: a misprinted parameter?",
        (
            _v(AS_PRINTED), _v("c1 = 1 (as in Fig. 9)", c1=1), _v("c2 = 1", c2=1),
            _v("J1 = 30 (as in Fig. 3)", J1=30), _v("delta = 2 (as in Fig. 3)", delta=2),
            _v("eps = 10 (eps, delta swapped)", eps=10, delta=1), _v("M = 2", M=2),
            _v("alpha = 1/2", alpha=0.5), _v("J2 = 30", J2=30),
        ),
    ),
    CheckGroup(
        "fig7", ("fig7",),
        "the time span is not printed: which one gives the printed extent?",
        (
            _v(AS_PRINTED), _v("t_end = 25", t_end=25), _v("t_end = 35", t_end=35),
            _v("t_end = 100", t_end=100), _v("t_end = 300", t_end=300),
            _v("c1 = 1, t_end = 50", c1=1),
        ),
    ),
    CheckGroup(
        "fig8", ("fig8",),
        "the rosette is elsewhere: another M (Fig. 10 has M = 3), another span?",
        (
            _v(AS_PRINTED), _v("t_end = 100", t_end=100), _v("M = 3 (as in Fig. 10)", M=3),
            _v("M = 3, t_end = 100", M=3, t_end=100), _v("J1 = 3, J2 = 2 (swapped)", J1=3, J2=2),
            _v("beta = -pi/2", beta=-PI / 2), _v("delta = -2", delta=-2),
        ),
    ),
    CheckGroup(
        "fig9", ("fig9a", "fig9b"),
        "v1 oscillates far more than the printed thin band, lambda1 is one-sided: "
        "another beta, friction or geometry?",
        (
            _v(AS_PRINTED), _v("beta = 0", beta=0), _v("c1, c2 swapped", c1=2, c2=1),
            _v("c1, c2 swapped, beta = 0", c1=2, c2=1, beta=0), _v("b1 = b2 = 0", b1=0, b2=0),
            _v("k1 = k2 = 0.01", k1=0.01, k2=0.01), _v("k1 = k2 = 1", k1=1, k2=1),
            _v("J1 = 2", J1=2), _v("delta = 1", delta=1), _v("Omega = 2", Omega=2),
        ),
    ),
    CheckGroup(
        "fig10a", ("fig10a",),
        "the racer advances far less than printed: another parameter or span?",
        (
            _v(AS_PRINTED), _v("t_end = 250 (40 periods)", t_end=250),
            _v("parameters of Fig. 9", **FIG9),
            _v("parameters of Fig. 9, t_end = 250", **FIG9, t_end=250),
            _v("M = 2 (as in Fig. 8)", M=2), _v("c1, c2 swapped", c1=3, c2=1),
            _v("J1 = 20 (as in Fig. 9)", J1=20), _v("delta = 10 (as in Fig. 9)", delta=10),
            _v("beta = pi/2 (caption)", beta=PI / 2), _v("k1 = k2 = 0.01", k1=0.01, k2=0.01),
        ),
    ),
    CheckGroup(
        "fig10b", ("fig10b",),
        "the loops drift farther than printed: another parameter or span?",
        (
            _v(AS_PRINTED), _v("t_end = 150", t_end=150), _v("t_end = 250", t_end=250),
            _v("parameters of Fig. 9", **FIG9), _v("parameters of Fig. 9, t_end = 60", **FIG9,
                                                 t_end=60),
            _v("M = 2 (as in Fig. 8)", M=2), _v("J1 = 20 (as in Fig. 9)", J1=20),
            _v("delta = 10", delta=10), _v("k1 = k2 = 1", k1=1, k2=1),
        ),
    ),
    CheckGroup(
        "fig10c", ("fig10c",),
        "the annulus is larger than printed: the caption's alpha, another parameter?",
        (
            _v(AS_PRINTED), _v("alpha = 1/3 (caption)", alpha=1 / 3), _v("M = 2", M=2),
            _v("parameters of Fig. 9", **FIG9),
            _v("parameters of Fig. 9, alpha = 1/3 (= the run of Fig. 9)", **FIG9, alpha=1 / 3),
            _v("J1 = 20", J1=20), _v("k1 = k2 = 1", k1=1, k2=1), _v("t_end = 100", t_end=100),
        ),
    ),
)  # fmt: skip


@dataclass(frozen=True)
class Candidate:
    """One candidate reading of a figure, scored against the print."""

    label: str
    overrides: Mapping[str, float]
    score: float
    agreed: int
    total: int
    values: Mapping[str, float]
    error: str | None = None


@dataclass(frozen=True)
class CheckResult:
    """The candidates of one :class:`CheckGroup`, best first; ``printed`` is the print's."""

    group: CheckGroup
    candidates: tuple[Candidate, ...]

    @property
    def best(self) -> Candidate:
        return self.candidates[0]

    @property
    def printed(self) -> Candidate:
        return next(c for c in self.candidates if c.label == AS_PRINTED)


def run_checks(
    groups: Sequence[CheckGroup], readings: Sequence, progress: bool = True
) -> dict[str, dict[str, dict]]:
    """Measure the readings of each group on each candidate run.

    Returns a JSON-ready ``{group: {label: {"values": {signature: value}, "error": str|None}}}``.
    """
    import dataclasses

    from tqdm import tqdm

    from .plotting.figures import simulate_panel
    from .reproduce import measure

    jobs = [(g, label, dict(ov)) for g in groups for label, ov in g.variants]
    out: dict[str, dict[str, dict]] = {g.name: {} for g in groups}
    bar = tqdm(jobs, desc="checks", unit="run", file=sys.stderr, disable=not progress)
    for group, label, overrides in bar:
        bar.set_postfix_str(f"{group.name}: {label}"[:40])
        values: dict[str, float] = {}
        error = None
        negate = bool(overrides.pop(NEGATE_LAMBDA2, 0))
        try:
            for panel in group.panels:
                run = simulate_panel(panel, overrides, rtol=1e-9, atol=1e-11, fine=False,
                                     per_period=CHECK_PER_PERIOD)  # fmt: skip
                if negate:
                    traj = run.traj.replace(lambda2=-run.traj.lambda2)
                    run = dataclasses.replace(run, traj=traj)
                for r in readings:
                    if r.figure == panel:
                        values[r.signature()] = measure(r, run)
        except RollerRacerError as exc:
            error = " ".join(str(exc).split())
        out[group.name][label] = {"values": values, "error": error}
    bar.close()
    return out


def score_checks(
    groups: Sequence[CheckGroup], raw: Mapping[str, Mapping[str, Mapping]], readings: Sequence
) -> list[CheckResult]:
    """Rank the candidates of each group by RMS of (computed - printed) / tolerance."""
    results = []
    for group in groups:
        mine = [r for r in readings if r.figure in group.panels]
        candidates = []
        for label, overrides in group.variants:
            entry = raw.get(group.name, {}).get(label, {"values": {}, "error": "not run"})
            values = entry["values"]
            errors, agreed = [], 0
            for r in mine:
                value = values.get(r.signature(), math.nan)
                if value is None or not math.isfinite(value):
                    errors.append(MISSING_PENALTY)
                    continue
                e = abs(value - r.value) / r.tolerance
                errors.append(e)
                agreed += e <= 1.0
            score = math.sqrt(sum(e * e for e in errors) / len(errors)) if errors else math.inf
            if entry.get("error"):
                score = math.inf
            candidates.append(Candidate(label, dict(overrides), score, agreed, len(mine),
                                        dict(values), entry.get("error")))  # fmt: skip
        candidates.sort(key=lambda c: (c.score, c.label != AS_PRINTED))
        results.append(CheckResult(group, tuple(candidates)))
    return results
