"""Scenario: one problem value; exact TOML round trip, true provenance, units that travel,
a run that continues another."""

from __future__ import annotations

import math

import numpy as np
import pytest

import rollerracer as rr
from rollerracer.controls import Harmonic, Hold, Schedule, Segment, Servo
from rollerracer.friction import Coulomb
from rollerracer.scenario import Scenario


def _all_presets():
    return [*rr.preset_names(), *rr.presets.hinge_preset_names()]


@pytest.mark.parametrize("name", _all_presets())
def test_every_preset_round_trips_through_toml_exactly(name):
    scenario = rr.preset(name).scenario
    again = Scenario.loads(scenario.dumps())
    assert again == scenario and again.units == scenario.units
    assert again.dumps() == scenario.dumps()


def test_floor_schedule_servo_and_t0_round_trip():
    toy = rr.preset("toy").scenario
    schedule = Schedule((Segment(Harmonic(0.4, 2 * math.pi), periods=3),
                         Segment(Hold(0.0), duration=1.5, blend=0.25)))  # fmt: skip
    servo = Servo(schedule, kp=40.0, kd=2.0)  # torque_limit = inf is written as TOML's inf
    for scenario in (
        toy.replace(floor=Coulomb(0.3, gravity=9.81)),
        toy.replace(floor=Coulomb(0.5, normal_loads=(150.0, 95.0)), control=schedule),
        toy.replace(control=servo, t0=2.0, t_end=7.5),
    ):
        assert Scenario.loads(scenario.dumps()) == scenario


def test_a_physical_config_with_a_floor_runs_as_written(tmp_path):
    """What `optimize` writes for toy must run with a floor: [physical] survives the trip."""
    path = tmp_path / "best.toml"
    toy = rr.preset("toy").scenario.with_overrides({"mu": 0.3, "t_end": 3.0})
    toy.save(path)
    again = Scenario.load(path)
    assert again.physical == toy.physical and again.floor == Coulomb(0.3, gravity=9.81)
    run = rr.simulate(again, samples=31)
    assert run.engine == "skidding" and run.units == "SI"


def test_provenance_lists_every_change_and_forgets_a_change_back():
    fig3 = rr.preset("fig3").scenario
    assert fig3.label == "preset fig3"
    changed = fig3.with_overrides({"k1": 0.1, "alpha": 0.5, "v1_0": 0.25, "t_end": 30})
    assert changed.label == "custom, from fig3 with k1=0.1, alpha=0.5, v1_0=0.25, t_end=30"
    back = changed.with_overrides({"k1": 0.0, "alpha": 1 / 3, "v1_0": 0.0, "t_end": 50.0})
    assert back.label == "preset fig3"
    floored = fig3.with_overrides({"mu": 0.2, "N1": 1.0, "N2": 2.0})
    assert floored.label == "custom, from fig3 with mu=0.2, normal_loads=[1, 2]"


def test_a_config_that_gives_the_whole_vehicle_is_custom():
    full = {"params": rr.preset("fig9").params.as_dict(),
            "control": {"kind": "harmonic", "alpha": 0.2, "Omega": 1.0}}  # fmt: skip
    layered = rr.preset("fig3").scenario.with_config(full, "mine.toml")
    assert layered.label == "custom (mine.toml)"
    assert layered.params == rr.preset("fig9").params
    partial = rr.preset("fig3").scenario.with_config({"params": {"k1": 0.5}})
    assert partial.label == "custom, from fig3 with k1=0.5"


def test_units_travel_with_the_scenario():
    toy = rr.preset("toy").scenario
    assert toy.units == "SI" and rr.preset("fig3").scenario.units == "dimensionless"
    run = rr.simulate(toy.with_overrides({"t_end": 2.0}), samples=21)
    assert run.units == "SI" and run.column_units("v1") == "m/s"
    assert run.column_units("torque") == "N m" and run.column_units("power") == "W"
    assert run.column_units("lambda1") == "N" and run.column_units("omega") == "rad/s"
    meta = run.metadata()
    assert meta["unit_system"] == "SI" and meta["provenance"] == "custom, from toy with t_end=2"
    units = run.metadata_units()
    assert units["M"] == "kg" and units["J1"] == "kg m^2" and units["control_Omega"] == "rad/s"
    assert units["k1"] == "N s/m" and units["delta"] == "kg m" and units["x_0"] == "m"
    paper = rr.simulate(rr.preset("fig3").scenario.with_overrides({"t_end": 2.0}), samples=5)
    assert paper.column_units("v1") == "1" and paper.column_units("omega") == "rad/1"
    text = toy.dumps()
    formal = Scenario.loads(text.replace("[physical]", '[physical]\nunits = "dimensionless"'))
    assert formal.units == "dimensionless"
    with pytest.raises(rr.ConfigError, match="'furlongs'"):
        Scenario.loads(toy.dumps().replace("[physical]", '[physical]\nunits = "furlongs"'))


def test_a_continued_run_is_the_run_over_the_whole_horizon():
    """Run fig9 to 20, continue to 40: the same as one run to 40 (the control is shifted by
    t0 exactly, so the two differ only by the solver's error)."""
    whole = rr.preset("fig9").scenario.with_overrides({"t_end": 40.0})
    first = whole.with_overrides({"t_end": 20.0})
    options = {"engine": "ode", "rtol": 1e-12, "atol": 1e-13}
    a = rr.simulate(first, samples=201, **options)
    b = rr.simulate(first.continued_from(a), samples=201, **options)
    ref = rr.simulate(whole, samples=401, **options)
    assert b.t[0] == 20.0 and b.t[-1] == 40.0
    for name in ("v1", "psi", "x", "y", "phi", "lambda1"):
        assert np.allclose(b[name], ref[name][200:], rtol=1e-9, atol=1e-9), name
    periodic = rr.simulate(first.continued_from(a), samples=201, engine="periodic")
    assert np.allclose(periodic.x, ref.x[200:], atol=1e-8)


def test_simulate_takes_the_problem_from_the_scenario_only():
    fig3 = rr.preset("fig3").scenario
    with pytest.raises(rr.InvalidParameterError, match="got also t_end, v1_0"):
        rr.simulate(fig3, t_end=3.0, v1_0=1.0)
    old = rr.simulate(fig3.params, fig3.control, 5.0, samples=11)  # the older call still runs
    new = rr.simulate(fig3.with_overrides({"t_end": 5.0}), samples=11)
    assert np.array_equal(old.x, new.x)


@pytest.mark.parametrize("name", ["toy", "fig5", "servo_fig3"])
def test_a_written_run_carries_its_whole_scenario(tmp_path, name):
    """The CSV and NetCDF files of a run hold the scenario's TOML (physical table, floor and
    all): loaded back it is the scenario that was run, so the file can be run again."""
    import xarray as xr

    from rollerracer.trajectory import csv_metadata

    scenario = rr.preset(name).scenario
    traj = rr.simulate(scenario.replace(t_end=min(scenario.t_end, 3.0)), samples=11)
    csv, nc = traj.save(tmp_path / "run.csv"), traj.save(tmp_path / "run.nc")
    from_csv = Scenario.loads(csv_metadata(csv)["scenario"])
    with xr.open_dataset(nc, engine="scipy") as data:
        from_nc = Scenario.loads(data.attrs["scenario"])
    assert from_csv == from_nc == scenario.replace(t_end=min(scenario.t_end, 3.0))
    assert (from_csv.physical is None) == (scenario.physical is None)
