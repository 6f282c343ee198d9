"""A Scenario holding a chain (issue 19): its TOML, ``rr.simulate`` of it, its files, presets.

References: the racer's own model (``rr.simulate`` of ``toy``, the generated (2.6) on the
``ode`` engine) for the chain made of toy's physical parameters; the energy balance
(T + V - start = work - dissipated) for every preset; the values the scenario was built from
for the round trips.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import rollerracer as rr
from rollerracer.chain import Chain, Joint, Platform, Rotor
from rollerracer.controls import Fourier, Harmonic, HarmonicTorque, Hold, Schedule, Segment
from rollerracer.errors import ConfigError, InvalidParameterError
from rollerracer.friction import Coulomb
from rollerracer.presets import chain_preset_names
from rollerracer.scenario import DEFAULT_CHAIN_PERIODS, Scenario
from rollerracer.state import State
from rollerracer.trajectory import csv_metadata, load_csv

TIGHT = dict(rtol=1e-12, atol=1e-12)


def _toy_chain_scenario(t_end=6.0):
    toy = rr.preset("toy").scenario.replace(t_end=t_end)
    chain = Chain.from_physical(toy.vehicle, toy.control)
    return toy, Scenario(vehicle=chain, control=None, t_end=t_end)


def _busy_chain():
    """Every kind of joint and rotor control, a schedule and a Fourier series among them."""
    gait = Schedule((Segment(Harmonic(alpha=0.4, Omega=3.0), periods=2),
                     Segment(Hold(0.1), duration=1.5)))
    platforms = (Platform(10.0, 0.4, wheel=0.5, com=0.3, rear=0.0, half_track=0.2,
                          wheel_radius=0.05, kappa=0.01),
                 Platform(2.0, 0.05, front=0.1, wheel=-0.2, com=-0.1, rear=-0.3),
                 Platform(3.0, 0.1, front=0.2, wheel=0.0, com=0.05, rear=-0.1),
                 Platform(1.0, 0.02, front=0.1, wheel=-0.1, com=-0.05))
    joints = (Joint("prescribed", gait), Joint("passive", stiffness=2.0, damping=0.3),
              Joint("torque", HarmonicTorque(amplitude=0.2, Omega=2.0)))
    rotors = (Rotor(3, 0.05, Fourier(Omega=2.0, a0=0.1, cos=(0.3,), sin=(0.0, 0.2))),)
    return Chain(platforms, joints, rotors)


def test_the_toml_round_trip_is_exact():
    chain = _busy_chain()
    s = Scenario(vehicle=chain, control=None, t_end=7.5, state=State(v1=0.3, psi=0.2,
                                                                     x=1.0, y=-2.0))
    text = s.dumps()
    back = Scenario.loads(text)
    assert back == s and back.chain == chain and back.state == s.state
    assert back.dumps() == text
    assert back.units == "SI" and back.control is None
    assert "[[platform]]" in text and "[[rotor]]" in text and "[control]" not in text
    for name in chain_preset_names():
        preset = rr.preset(name).scenario
        assert Scenario.loads(preset.dumps()) == preset


def test_equality_sees_every_value_of_the_chain():
    _, s = _toy_chain_scenario()
    chain = s.chain
    heavier = Chain((chain.platforms[0], Platform(3.5, 0.02, front=0.0, wheel=-0.15,
                                                   com=-0.1, half_track=0.12,
                                                   wheel_radius=0.05)), chain.joints)
    assert s.replace(vehicle=heavier) != s
    faster = Chain(chain.platforms, (Joint("prescribed", Harmonic(alpha=0.5, Omega=7.0)),))
    assert s.replace(vehicle=faster) != s
    assert s.replace(t_end=5.0) != s


def test_the_racer_as_a_chain_scenario_runs_as_the_racer():
    # independent route: the racer's own generated (2.6) on the ode engine
    toy, s = _toy_chain_scenario()
    t = np.linspace(0.0, 6.0, 121)
    run = rr.simulate(s, t_eval=t, **TIGHT)
    ref = rr.simulate(toy, engine="ode", t_eval=t, **TIGHT)
    assert isinstance(run, rr.engines.chain.ChainRun)
    # the chain's lambda2 is the force along n2, the racer's along -n2 (docs/chains.md)
    for name, sign in (("v1", 1), ("omega", 1), ("x", 1), ("y", 1), ("psi", 1),
                       ("lambda1", 1), ("lambda2", -1)):
        scale = np.max(np.abs(ref[name]))
        assert np.max(np.abs(run[name] - sign * ref[name])) < 1e-10 * scale, name
    np.testing.assert_array_equal(run.t, t)
    assert run.info["provenance"] == "custom" and run.units == "SI"
    assert Scenario.loads(run.info["scenario"]) == s


def test_simulate_uses_the_scenarios_initial_state():
    # a moving start: v1_0 = 0.4 of the chain against the racer's own run from v1_0 = 0.4
    toy, s = _toy_chain_scenario(3.0)
    start = State(v1=0.4, psi=0.3, x=1.0, y=2.0)
    t = np.linspace(0.0, 3.0, 31)
    run = rr.simulate(s.replace(state=start), t_eval=t, **TIGHT)
    ref = rr.simulate(toy.replace(state=start), engine="ode", t_eval=t, **TIGHT)
    for name in ("v1", "x", "y", "psi"):
        assert np.max(np.abs(run[name] - ref[name])) < 1e-10 * np.max(np.abs(ref[name]))


def test_a_chain_scenario_refuses_what_a_chain_does_not_take():
    _, s = _toy_chain_scenario()
    chain = s.chain
    with pytest.raises(InvalidParameterError, match="give control=None"):
        Scenario(vehicle=chain, control=Harmonic(alpha=0.5, Omega=1.0), t_end=1.0)
    with pytest.raises(InvalidParameterError, match="starts at t0 = 0, got 1.0"):
        Scenario(vehicle=chain, control=None, t_end=2.0, t0=1.0)
    with pytest.raises(InvalidParameterError, match="no floor"):
        Scenario(vehicle=chain, control=None, t_end=2.0, floor=Coulomb(0.3, gravity=9.81))
    with pytest.raises(InvalidParameterError, match="phi_0, dphi_0"):
        Scenario(vehicle=chain, control=None, t_end=2.0, state=State(phi=0.1, dphi=0.0))
    with pytest.raises(InvalidParameterError, match="'SI' units .* got 'dimensionless'"):
        Scenario(vehicle=chain, control=None, t_end=2.0, units="dimensionless")
    with pytest.raises(InvalidParameterError, match="no reduced parameters"):
        s.params  # noqa: B018
    with pytest.raises(InvalidParameterError, match="engine='ode'"):
        rr.simulate(s, engine="ode")
    with pytest.raises(InvalidParameterError, match="got also scan"):
        rr.simulate(s, scan=3)
    with pytest.raises(ConfigError, match="unknown key"):
        s.with_overrides({"alpha": 0.3})


def test_the_config_refuses_a_mixed_vehicle():
    text = rr.preset("trailer3").scenario.dumps()
    with pytest.raises(ConfigError, match="not both"):
        Scenario.loads(text + "\n[physical]\nm1 = 1.0\n")
    with pytest.raises(ConfigError, match=r"no \[control\] table"):
        Scenario.loads("[control]\nkind = 'hold'\nangle = 0.0\n" + text)
    with pytest.raises(ConfigError, match="missing key 't_end'"):
        Scenario.loads(text.replace("t_end = 20.0\n", ""))


def test_overrides_and_provenance_of_a_chain_preset():
    s = rr.preset("trailer3").scenario
    changed = s.with_overrides({"t_end": 5.0, "v1_0": 0.2})
    assert changed.t_end == 5.0 and changed.state.v1 == 0.2
    assert changed.label == "custom, from trailer3 with v1_0=0.2, t_end=5"
    assert changed.with_overrides({"t_end": 20.0, "v1_0": 0.0}).label == "preset trailer3"


def test_a_vehicle_file_alone_runs_ten_periods_from_rest(tmp_path):
    _, s = _toy_chain_scenario()
    path = tmp_path / "racer.toml"
    path.write_text(rr.io.dumps_config(s.chain.as_dict()), encoding="utf-8")
    loaded = Scenario.load_vehicle(path)
    assert loaded.chain == s.chain and loaded.state == State()
    assert loaded.t_end == DEFAULT_CHAIN_PERIODS * 1.0  # toy's gait: 1 Hz
    assert loaded.label == "custom (racer.toml)"
    assert Scenario.load_vehicle(path, t_end=2.5).t_end == 2.5


def test_a_saved_run_carries_the_vehicle_its_units_and_its_columns(tmp_path):
    s = rr.preset("trailer3").scenario.replace(t_end=2.0)
    run = rr.simulate(s, samples=41)
    path = run.save(tmp_path / "run.csv")
    meta = csv_metadata(path)
    assert Chain.from_mapping(rr.io.loads_config(meta["vehicle"])) == s.chain
    assert Scenario.loads(meta["scenario"]) == s
    assert meta["provenance"] == "custom, from trailer3 with t_end=2"
    assert meta["unit_system"] == "SI"
    units = meta["units"]
    assert (units["x"], units["phi2"], units["lambda3"], units["torque1"],
            units["energy_residual"]) == ("m", "rad", "N", "N m", "J")
    table = load_csv(path)
    for name in run.names:  # written with %.17g: read back exactly
        np.testing.assert_array_equal(table[name], run[name])
    np.testing.assert_array_equal(table["energy_residual"], run.energy_residual)
    with pytest.raises(rr.errors.OutputError, match="unknown file type '.txt'"):
        run.save(tmp_path / "run.txt")


def test_a_saved_run_as_netcdf(tmp_path):
    xr = pytest.importorskip("xarray")
    run = rr.simulate(rr.preset("snake3").scenario.replace(t_end=1.0), samples=11)
    path = run.save(tmp_path / "run.nc")
    with xr.open_dataset(path, engine="scipy") as data:
        assert data["phi1"].attrs["units"] == "rad"
        np.testing.assert_array_equal(data["x"].values, run["x"])
        assert "[[platform]]" in data.attrs["vehicle"]


def test_trailer3_is_toy_pulling_a_trailer():
    toy = rr.preset("toy").scenario
    racer = Chain.from_physical(toy.vehicle, toy.control)
    trailer = rr.preset("trailer3").scenario.chain
    assert trailer.n_platforms == 3 and trailer.joints[1].kind == "passive"
    assert trailer.joints[0].control == toy.control
    for mine, toys in zip(trailer.platforms[:2], racer.platforms, strict=True):
        for name in ("mass", "inertia", "wheel", "com", "front", "half_track",
                     "wheel_radius", "kappa"):
            a, b = getattr(mine, name), getattr(toys, name)
            assert (a is None and b is None) or math.isclose(a, b, rel_tol=1e-15,
                                                              abs_tol=1e-15), name
    # the cart's moment: a uniform 0.40 m x 0.30 m plate of 4 kg, to the digits written
    assert math.isclose(trailer.platforms[2].inertia, 4.0 * (0.4**2 + 0.3**2) / 12,
                        rel_tol=5e-3)


def test_snake3_stays_off_its_singular_line_and_is_kinematic():
    chain = rr.preset("snake3").scenario.chain
    assert chain.freedom.kinematic
    # phi1 - phi2 = 1.6 + 0.5 (cos wt - sin wt) >= 1.6 - 0.5 sqrt(2) (closed form)
    t = np.linspace(0.0, chain.period, 2001)
    gap = chain.joints[0].control.phi(t) - chain.joints[1].control.phi(t)
    assert gap.min() >= 1.6 - 0.5 * math.sqrt(2) - 1e-12 > 0


def test_rotor_racer_is_driven_by_its_rotor_alone():
    chain = rr.preset("rotor_racer").scenario.chain
    assert [j.kind for j in chain.joints] == ["passive"] and len(chain.rotors) == 1
    assert chain.freedom.free_velocities == 2
    assert chain.rotors[0].inertia < chain.platforms[0].inertia


@pytest.mark.parametrize("name", ["trailer3", "snake3", "rotor_racer"])
def test_each_chain_preset_runs_with_its_energy_balance(name):
    s = rr.preset(name).scenario
    s = s.replace(t_end=3 * s.chain.period)
    run = rr.simulate(s, samples=301)
    # the scale of the energies of the run: the largest of T, the work and the dissipation
    scale = max(np.max(np.abs(run[k])) for k in ("kinetic_energy", "work", "dissipated"))
    assert scale > 0
    assert np.max(np.abs(run.energy_residual)) < 1e-7 * scale
    assert np.all(np.isfinite(run["x"])) and run.t[-1] == s.t_end
