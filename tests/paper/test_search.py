"""The search for other readings finds optima planted in a known stand-in for the runs."""

from __future__ import annotations

import math

import pytest

from rollerracer.paper import GROUPS, SEARCH_MODES, load_readings, search_group
from rollerracer.paper.search import (
    BODY,
    NEGATE_LAMBDA2,
    SearchResult,
    describe,
    scan_parameter,
    simulate_candidate,
)
from rollerracer.presets import preset

QUICK, FULL = SEARCH_MODES["quick"], SEARCH_MODES["full"]


def _group(name):
    return next(g for g in GROUPS if g.name == name)


def test_scan_finds_the_minimum_of_a_known_function():
    # log range: minimum of (log x - log 2.7)^2 at 2.7; linear: |x - 0.4| at 0.4
    best, value = scan_parameter(lambda x: (math.log(x / 2.7)) ** 2, 1.0, 9.0, log=True,
                                 grid=5, refine=10)  # fmt: skip
    assert best == pytest.approx(2.7, rel=1e-3) and value < 1e-6
    best, _ = scan_parameter(lambda x: abs(x - 0.4), -math.pi, math.pi, log=False, grid=5,
                             refine=10)  # fmt: skip
    assert best == pytest.approx(0.4, abs=1e-3)
    # negative log range: the sign of the parameter is kept
    best, _ = scan_parameter(lambda x: (x + 5.0) ** 2, -2.0, -18.0, log=True, grid=7, refine=10)
    assert best == pytest.approx(-5.0, rel=1e-3)


def _planted(truth):
    """Readings off by 3 tolerances per unit of log-distance from ``truth`` (summed over its
    parameters): the score is known in closed form for every candidate."""

    def measurer(panel, overrides, readings, settings):
        d = sum(abs(math.log(overrides.get(k, default) / v)) for k, (v, default) in truth.items())
        return {r.signature(): r.value + 3.0 * d * r.tolerance
                for r in readings if r.figure == panel}  # fmt: skip

    return measurer


def test_search_recovers_a_planted_parameter_and_its_score():
    group = _group("fig8")
    readings = [r for r in load_readings() if r.figure == "fig8"]
    truth = {"J1": (2.45, 2.0)}  # J1 printed 2, the "true" J1 2.45 (no discrete reading near)
    result = search_group(group, readings, (), FULL, measurer=_planted(truth))
    assert result.printed.score == pytest.approx(3.0 * math.log(2.45 / 2.0))
    scan = next(s for s in result.scans if s.parameter == "J1")
    assert scan.best == pytest.approx(2.45, rel=0.02) and scan.score < 0.1
    assert result.best.kind in ("scan", "pair") and dict(result.best.overrides)["J1"] == \
        pytest.approx(2.45, rel=0.02)  # fmt: skip
    # a fitted parameter is not a misprint the paper suggests
    assert not result.best.discrete and result.identified is None
    # every other scan leaves J1 = 2, so it cannot beat the print
    for s in result.scans:
        if s.parameter != "J1":
            assert s.score >= result.printed.score - 1e-9


def test_pairs_of_the_best_singles_combine_two_planted_parameters():
    group = _group("fig8")
    readings = [r for r in load_readings() if r.figure == "fig8"]
    truth = {"J1": (2.9, 2.0), "M": (1.5, 2.0)}
    result = search_group(group, readings, (), FULL, measurer=_planted(truth))
    pair = next(c for c in result.candidates if c.kind == "pair"
                and {"J1", "M"} <= dict(c.overrides).keys())  # fmt: skip
    singles = [c for c in result.candidates if c.kind == "scan"]
    assert pair.score < min(c.score for c in singles)
    assert result.best.score <= pair.score
    assert dict(pair.overrides)["J1"] == pytest.approx(2.9, rel=0.05)
    assert dict(pair.overrides)["M"] == pytest.approx(1.5, rel=0.05)


def test_a_discrete_reading_is_identified_only_when_it_halves_the_score():
    group = _group("fig3")
    readings = [r for r in load_readings() if r.figure in group.panels]

    def measurer(off_flipped):
        def m(panel, overrides, mine, settings):
            off = off_flipped if overrides == {NEGATE_LAMBDA2: 1.0} else 2.0
            if overrides and overrides != {NEGATE_LAMBDA2: 1.0}:
                off = 2.5
            return {r.signature(): r.value + off * r.tolerance for r in mine if r.figure == panel}

        return m

    good = search_group(group, readings, (), QUICK, measurer=measurer(0.5))
    assert good.identified is not None and dict(good.identified.overrides) == {NEGATE_LAMBDA2: 1.0}
    assert good.identified.agreed == good.identified.total
    weak = search_group(group, readings, (), QUICK, measurer=measurer(1.5))
    # better than the print (1.5 < 2 tolerances) but neither agreeing nor half the score
    assert weak.best.label == "λ2 with the opposite sign" and weak.identified is None
    assert SearchResult.from_dict(weak.to_dict()).candidates == weak.candidates


def test_moving_start_is_the_captions_v2_equal_zero():
    run = simulate_candidate("fig9a", {"moving_start": 1.0}, per_period=20, fine=False)
    # v2 = -c1 omega vanishes at t = 0 with v1(0) = -c2 alpha Omega / sin(beta)
    assert run.traj.v1[0] == pytest.approx(-2.0 / 3.0)
    assert run.traj.v2[0] == pytest.approx(0.0, abs=1e-12)


def test_describe_prints_the_papers_values():
    assert [describe(v) for v in (1 / 3, 1.5, math.pi / 2, -math.pi, 0.0, 2.25, 17.3)] == [
        "1/3", "3/2", "π/2", "-π", "0", "9/4", "17.3"]  # fmt: skip


def _recording(seen):
    """A stand-in run (every reading off by 2 tolerances) that records the overrides asked."""

    def measurer(panel, overrides, readings, settings):
        seen.append(dict(overrides))
        return {r.signature(): r.value + 2.0 * r.tolerance for r in readings if r.figure == panel}

    return measurer


@pytest.mark.parametrize("settings", [QUICK, FULL], ids=["quick", "full"])
def test_one_parameter_scans_span_a_decade_each_way(settings):
    group = _group("fig8")  # printed J1 = 2, M = 2, c2 = 3, alpha = 1/3, Omega = 1 (caption)
    readings = [r for r in load_readings() if r.figure == "fig8"]
    seen = []
    result = search_group(group, readings, (), settings, measurer=_recording(seen))
    printed = {"J1": 2.0, "M": 2.0, "c2": 3.0, "alpha": 1 / 3, "Omega": 1.0}
    for name, value in printed.items():
        scan = next(s for s in result.scans if s.parameter == name)
        assert scan.log and scan.printed == pytest.approx(value)
        assert (scan.lo / value, scan.hi / value) == pytest.approx((0.1, 10.0))
        # the runs asked for reach both ends (only this parameter changed)
        tried = [ov[name] for ov in seen if set(ov) == {name}]
        assert min(tried) / value == pytest.approx(0.1) and max(tried) / value == \
            pytest.approx(10.0)  # fmt: skip
    # the printed value is on the odd grid but costs no second run: one run without overrides
    assert sum(1 for ov in seen if not ov) == 1
    assert all(ov.get("J1") != 2.0 for ov in seen)


def test_other_figures_body_parameters_come_with_this_figures_control():
    group = _group("fig5")
    readings = [r for r in load_readings() if r.figure in group.panels]
    result = search_group(group, readings, (), QUICK, measurer=_recording([]))
    # Fig. 9's caption: J1 = 20, c1 = 1, c2 = 2, delta = 10, k = 0.1, b = 1 (the preset)
    nine = preset("fig9").params.as_dict()
    assert (nine["k1"], nine["b1"], nine["c1"]) == (0.1, 1.0, 1.0)
    figures = [dict(c.overrides) for c in result.candidates if c.kind == "figure"]
    assert {k: nine[k] for k in BODY} in figures
    # the control stays Fig. 5's own: no candidate of another figure's body sets it
    assert all(not {"alpha", "Omega", "beta"} & ov.keys() for ov in figures)
    # Fig. 3's body, Fig. 8's and Fig. 10's: the four other parameter sets of the paper
    assert len(figures) == 4


def test_a_path_figure_refits_the_span_for_every_other_figures_body():
    group = _group("fig8")  # a path figure whose span is not printed
    readings = [r for r in load_readings() if r.figure == "fig8"]
    result = search_group(group, readings, (), QUICK, measurer=_recording([]))
    figures = [dict(c.overrides) for c in result.candidates if c.kind == "figure"]
    refits = [dict(c.overrides) for c in result.candidates if c.kind == "refit"]
    assert len(figures) == 4
    for body in figures:
        match = [r for r in refits if {k: v for k, v in r.items() if k != "t_end"} == body]
        assert len(match) == 1 and "t_end" in match[0]
    assert all(c.discrete for c in result.candidates if c.kind == "refit")
