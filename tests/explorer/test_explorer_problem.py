"""The explorer's problem layer on the Scenario (no widget, no browser).

Expected values come from the library called directly (``Preset.with_overrides``,
``rr.simulate(scenario)``, ``Scenario.loads``), from the units table written out by hand
(kg, m, kg m^2, ...: the SI units of those quantities), or from the field rules of
``PhysicalParams`` checked by constructing it.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import rollerracer as rr
from rollerracer.errors import ConfigError, InvalidParameterError
from rollerracer.explorer import problem as pb
from rollerracer.friction import Coulomb
from rollerracer.io import PARAM_KEYS, PHYSICAL_KEYS
from rollerracer.scenario import Scenario

TOY = rr.preset("toy")


def inputs(name: str, **changes):
    """The inputs of preset ``name`` with some fields replaced (``params`` merged)."""
    base = pb.inputs_from_preset(name)
    if "params" in changes:
        changes["params"] = {**base.params, **changes["params"]}
    return dataclasses.replace(base, **changes)


@pytest.mark.parametrize("name", rr.preset_names())
def test_the_inputs_of_a_preset_are_its_scenario(name):
    problem = pb.build_problem(pb.inputs_from_preset(name))
    assert problem.scenario == rr.preset(name).scenario
    assert problem.scenario.label == f"preset {name}"


def test_a_physical_preset_is_edited_in_its_physical_parameters():
    assert TOY.physical is not None and TOY.physical.h1 is not None
    assert tuple(pb.inputs_from_preset("toy").params) == PHYSICAL_KEYS
    assert tuple(pb.inputs_from_preset("fig9").params) == PARAM_KEYS
    problem = pb.build_problem(inputs("toy", params={"m1": 30.0}))
    assert problem.scenario == TOY.scenario.with_overrides({"m1": 30.0})
    assert problem.physical.m1 == 30.0 and problem.units == "SI"
    assert problem.scenario.label == "custom, from toy with m1=30"


def test_the_label_says_what_was_run_and_the_download_is_the_scenario():
    problem = pb.build_problem(inputs("fig9", params={"J1": 10.0}))
    assert problem.scenario.label == "custom, from fig9 with J1=10"
    text = pb.config_text(problem, "periodic", 2001)
    assert text.startswith("# Written by 'rollerracer explore': custom, from fig9 with J1=10.")
    assert Scenario.loads(text) == problem.scenario
    assert text.endswith(problem.scenario.dumps())
    floored = pb.build_problem(inputs("toy", params={"I1": 0.7}, mu=0.4))
    text = pb.config_text(floored, "skidding", 101)
    assert "[physical]" in text and "[floor]" in text and "[params]" not in text
    read = Scenario.loads(text)
    assert read == floored.scenario and read.floor == Coulomb(0.4, gravity=9.81)


@pytest.mark.parametrize("empty", [None, "", "  ", 0, 0.0, "0"])
def test_an_empty_or_zero_mu_is_the_ideal_knife_edges(empty):
    assert pb.build_problem(inputs("toy", mu=empty)).floor is None
    assert pb.build_problem(inputs("fig9", mu=empty)).floor is None
    assert not pb.floor_given(empty)


def test_mu_sets_a_coulomb_floor_on_a_physical_preset_only():
    problem = pb.build_problem(inputs("toy", mu=0.3))
    assert problem.floor == Coulomb(0.3, gravity=pb.GRAVITY) and pb.GRAVITY == 9.81
    assert problem.scenario.label == "custom, from toy with mu=0.3, gravity=9.81"
    with pytest.raises(InvalidParameterError, match=r"mu must be >= 0, got -0\.1"):
        pb.build_problem(inputs("toy", mu=-0.1))
    with pytest.raises(InvalidParameterError, match="mu must be a real number, got 'x'"):
        pb.build_problem(inputs("toy", mu="x"))
    with pytest.raises(InvalidParameterError) as refused:
        pb.build_problem(inputs("fig9", mu=0.3))
    assert "mu = 0.3" in str(refused.value) and "physical racer" in str(refused.value)
    # normal loads given as extra keys replace the weight's split
    loaded = pb.build_problem(inputs("toy", mu=0.3, extra={"N1": 200.0, "N2": 40.0}))
    assert loaded.floor == Coulomb(0.3, normal_loads=(200.0, 40.0))


def test_the_engine_follows_the_floor():
    assert pb.FLOOR_ENGINE == "skidding" and "skidding" in pb.ENGINES
    assert pb.engine_for_floor("periodic", True) == "skidding"
    assert pb.engine_for_floor("ode", True) == "skidding"
    assert pb.engine_for_floor("auto", True) == "auto"
    assert pb.engine_for_floor("skidding", False) == pb.DEFAULT_ENGINE
    assert pb.engine_for_floor("ode", False) == "ode"


def test_the_run_is_simulate_of_the_scenario_with_its_units_and_provenance():
    problem = pb.build_problem(inputs("toy", params={"m2": 4.0}, t_end=5.0))
    traj = pb.run(problem, engine="periodic", samples=201)
    expected = rr.simulate(problem.scenario, engine="periodic", samples=201)
    assert traj.columns == expected.columns
    for column in expected.columns:
        np.testing.assert_array_equal(traj[column], expected[column], err_msg=column)
    assert traj.units == "SI" and traj.info["provenance"] == "custom, from toy with m2=4, t_end=5"
    # with a floor, "auto" picks the skidding engine (rr.simulate does)
    skid = pb.run(pb.build_problem(inputs("toy", mu=0.3, t_end=1.0)), engine="auto", samples=21)
    assert skid.engine == "skidding"


def test_physical_slider_ranges_reach_a_factor_4_and_stay_allowed():
    """Each range is [v/4, 4v] for a positive field, [0, 4v] for one that may be 0 and
    [-4|v|, 4|v|] for a signed one; both ends are values PhysicalParams accepts."""
    values = TOY.physical.as_dict()
    for name in PHYSICAL_KEYS:
        value = values[name]
        start, end, step = pb.slider_range(name, value)
        assert start <= value <= end and 0 < step <= (end - start) / 50, name  # >= 50 steps
        for end_value in (start, end):
            dataclasses.replace(TOY.physical, **{name: end_value})  # raises if refused
    assert pb.slider_range("m1", 22.0)[:2] == (5.5, 88.0)
    assert pb.slider_range("b1", 0.18)[:2] == (0.0, pytest.approx(0.72))
    assert pb.slider_range("a1", -0.15)[:2] == (pytest.approx(-0.6), pytest.approx(0.6))
    assert pb.slider_range("kappa1", 0.0)[:2] == (0.0, 1.0)
    with pytest.raises(InvalidParameterError):
        dataclasses.replace(TOY.physical, m1=0.0)  # so a positive field's range excludes 0


def test_labels_carry_the_units_of_the_scenario():
    assert pb.input_label("m1", "SI") == "m1 [kg]"
    assert pb.input_label("I1", "SI") == "I1 [kg m^2]"
    assert pb.input_label("kappa2", "SI") == "kappa2 [N m s]"
    assert pb.input_label("t_end", "SI") == "t_end [s]"
    assert pb.input_label("Omega", "SI") == "Omega [rad/s]"
    assert pb.input_label("J1", "dimensionless") == "J1"
    assert pb.input_label("alpha", "dimensionless") == "alpha"
    toy = pb.run(TOY.with_overrides({"t_end": 2.0}), samples=11)
    fig3 = pb.run(rr.preset("fig3"), samples=11)
    assert pb.column_label(toy, "v1") == "v1 [m/s]"
    assert pb.column_label(toy, "lambda1", "lambda") == "lambda [N]"
    assert pb.column_label(toy, "work", "") == "[J]"
    assert pb.column_label(fig3, "v1") == "v1" and pb.column_label(fig3, "omega") == "omega"
    assert pb.summary_unit("period", "SI") == "s"
    assert pb.summary_unit("mean_acceleration", "SI") == "m/s^2"
    assert pb.summary_unit("motion", "SI") == ""
    assert pb.summary_unit("period", "dimensionless") == ""


def test_summary_rows_give_energy_units_and_a_floor_note():
    problem = pb.build_problem(inputs("toy", mu=0.3))
    result = pb.summarize(problem)
    assert result == rr.analysis.summary.analyze(TOY.params, TOY.control, TOY.t_end)
    rows = dict(pb.summary_rows(result, "SI", problem.floor))
    assert f"work={result.energy['work']:.10g} J" in rows["energy"]
    assert "Coulomb mu=0.3 gravity=9.81" in rows["floor"] and "knife edges" in rows["floor"]
    assert "floor" not in dict(pb.summary_rows(result, "SI"))


def test_keyword_overrides_are_validated_and_kept():
    toy = pb.inputs_from_overrides("toy", {"m1": 30, "mu": 0.2, "N1": 150.0, "N2": 60.0})
    assert toy.params["m1"] == 30 and toy.mu == 0.2 and toy.extra == {"N1": 150.0, "N2": 60.0}
    expected = TOY.scenario.with_overrides({"m1": 30, "mu": 0.2, "N1": 150.0, "N2": 60.0})
    assert pb.build_problem(toy).scenario == expected
    assert pb.build_problem(pb.inputs_from_overrides("fig9", {"J1": 10})).scenario == \
        rr.preset("fig9").scenario.with_overrides({"J1": 10})
    with pytest.raises(ConfigError, match="unknown key.*'m1'"):
        pb.inputs_from_overrides("fig9", {"m1": 3.0})
    with pytest.raises(ConfigError, match="unknown key.*'J1'"):
        pb.inputs_from_overrides("toy", {"J1": 3.0})
    with pytest.raises(InvalidParameterError, match="m1 must be > 0, got -1"):
        pb.inputs_from_overrides("toy", {"m1": -1.0})
    with pytest.raises(InvalidParameterError, match="engine must be one of"):
        pb.inputs_from_overrides("toy", {}, engine="warp")
