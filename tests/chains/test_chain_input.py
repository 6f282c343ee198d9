"""The chain as an input value: TOML layout, the racer's mapping, freedom, bad input."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import rollerracer as rr
from rollerracer.analysis.newton import physical_realisation
from rollerracer.chain import Chain, Joint, Platform, Rotor
from rollerracer.controls import Harmonic, HarmonicTorque, Servo
from rollerracer.engines.chain import simulate_chain
from rollerracer.errors import ConfigError, InvalidParameterError, RollerRacerError

SNAKE = """
[[platform]]
mass = 1.0
inertia = 0.1
wheel = 0.5
com = 0.5
rear = 0.0
[[platform]]
mass = 1.0
inertia = 0.1
front = 0.5
wheel = 0.0
com = 0.0
rear = -0.5
[[platform]]
mass = 1.0
inertia = 0.1
front = 0.0
wheel = -0.5
com = -0.5
[[joint]]
kind = "prescribed"
[joint.control]
kind = "harmonic"
alpha = 0.5
Omega = 1.0
[[joint]]
kind = "passive"
stiffness = 2.0
damping = 0.1
[[rotor]]
platform = 1
inertia = 0.05
[rotor.control]
kind = "harmonic"
alpha = 1.0
Omega = 2.0
"""


def _platform(**changes):
    values = dict(mass=1.0, inertia=0.1, wheel=0.5, com=0.6, rear=0.0)
    values.update(changes)
    return Platform(**values)


def test_the_toml_layout_of_the_issue_reads_and_round_trips(tmp_path):
    path = tmp_path / "snake.toml"
    path.write_text(SNAKE)
    chain = Chain.from_toml(path)
    assert chain.n_platforms == 3
    assert chain.joints[0].control == Harmonic(alpha=0.5, Omega=1.0)
    assert chain.joints[1].kind == "passive" and chain.joints[1].stiffness == 2.0
    assert chain.rotors == (Rotor(1, 0.05, Harmonic(alpha=1.0, Omega=2.0)),)
    assert chain.platforms[1].front == 0.5 and chain.platforms[1].rear == -0.5
    assert Chain.from_mapping(chain.as_dict()) == chain


def test_the_racer_maps_to_the_chain_of_the_issue():
    # the mapping of issue 19: wheel = c1, com = c1 + a1, rear = 0; front = 0, wheel = -c2,
    # com = -(c2 - a2), read off the toy preset's own numbers
    s = rr.preset("toy").scenario
    p = s.vehicle
    chain = Chain.from_physical(p, s.control)
    one, two = chain.platforms
    assert (one.mass, one.inertia, one.wheel, one.com, one.rear) == \
        (22.0, 0.5, 0.45, 0.45 - 0.15, 0.0)
    assert (two.mass, two.inertia, two.front, two.wheel, two.com) == \
        (3.0, 0.02, 0.0, -0.15, -(0.15 - 0.05))
    assert (one.half_track, one.wheel_radius, two.half_track) == (0.18, 0.05, 0.12)
    assert chain.joints == (Joint("prescribed", s.control),)
    servo = Servo(reference=s.control, kp=5.0)
    assert Chain.from_physical(p, servo).joints[0].kind == "servo"
    torque = HarmonicTorque(amplitude=1.0, Omega=2.0)
    assert Chain.from_physical(p, torque).joints[0].kind == "torque"


@pytest.mark.parametrize(("kinds", "rotors", "free"), [
    (("prescribed",), (), 1),                      # the racer: v1
    (("passive",), (), 2),                         # a free hinge: two velocities
    (("prescribed", "prescribed"), (), 0),         # the kinematic snake
    (("prescribed", "passive", "torque"), (), 1),  # N = 4, one prescribed joint
    (("passive",), ("torque",), 3),                # a free hinge and a torque-driven rotor
    (("passive",), ("angle",), 2),                 # a prescribed rotor adds no freedom
])
def test_the_degrees_of_freedom_are_2_minus_p(kinds, rotors, free):
    # the count of the issue: 3 per platform, -2 per joint, -1 per wheel pair, -1 per
    # prescribed joint or rotor; a rotor adds its angle
    controls = {"prescribed": Harmonic(alpha=0.3, Omega=1.0), "passive": None,
                "torque": HarmonicTorque(amplitude=1.0, Omega=1.0)}
    n = len(kinds) + 1
    platforms = [_platform(front=None if i == 0 else -0.5, rear=None if i == n - 1 else 0.0)
                 for i in range(n)]
    joints = [Joint(k, controls[k]) for k in kinds]
    rotor_list = [Rotor(1, 0.01, controls["prescribed"] if r == "angle" else controls["torque"])
                  for r in rotors]
    freedom = Chain(platforms, joints, rotor_list).freedom
    assert freedom.free_velocities == free
    assert freedom.coordinates == n + 2 + len(rotors)
    assert freedom.constraints == n
    assert freedom.kinematic == (free == 0)


def _three(kind="prescribed"):
    h = Harmonic(alpha=0.3, Omega=1.0)
    return [_platform(rear=0.0), _platform(front=-0.5, rear=0.0), _platform(front=-0.5)], \
        [Joint(kind, h if kind == "prescribed" else None)] * 2


def test_over_constrained_chains_are_refused_naming_the_joints():
    h = Harmonic(alpha=0.3, Omega=1.0)
    platforms = [_platform(front=None if i == 0 else -0.5, rear=None if i == 3 else 0.0)
                 for i in range(4)]
    with pytest.raises(InvalidParameterError, match=r"3 prescribed joints \(1, 2, 3\).*make 1 "
                       r"of joints 1, 2, 3 passive"):
        Chain(platforms, [Joint("prescribed", h)] * 3)


@pytest.mark.parametrize(("build", "message"), [
    (lambda: Chain([_platform(rear=None)], [Joint("passive")]),
     r"1 platforms has 0 joint\(s\), got 1"),
    (lambda: Chain([_platform(), _platform(front=0.0, rear=None)], [Joint("passive")],
                   [Rotor(3, 0.01, Harmonic(alpha=1.0, Omega=1.0))]),
     "rotor is on platform 3, but the chain has 2"),
    (lambda: _platform(mass=0.0), "mass must be > 0, got 0.0"),
    (lambda: _platform(mass=-2.0), "mass must be > 0, got -2.0"),
    (lambda: _platform(inertia=-0.1), "inertia must be > 0, got -0.1"),
    (lambda: Chain([_platform(wheel=0.0, rear=0.0), _platform(front=0.2, wheel=0.2, rear=None)],
                   [Joint("passive")]), "wheel pairs of platforms 1 and 2 coincide"),
    (lambda: Chain([_platform(), _platform(front=None, rear=None)], [Joint("passive")]),
     "platform 2 needs its front position"),
    (lambda: Chain([_platform(front=1.0), _platform(front=0.0, rear=None)], [Joint("passive")]),
     "platform 1 has front = 1.0, but there is no platform ahead"),
    (lambda: Chain([_platform(inertia=0.1), _platform(front=0.0, rear=None)],
                   [Joint("passive")], [Rotor(1, 0.2, Harmonic(alpha=1.0, Omega=1.0))]),
     "rotor's inertia 0.2 must be below that of platform 1"),
    (lambda: Joint("sliding"), "joint kind must be one of .*got 'sliding'"),
    (lambda: Joint("prescribed"), "prescribed joint needs an angle control.*got None"),
    (lambda: Joint("passive", Harmonic(alpha=1.0, Omega=1.0)), "passive joint takes no control"),
    (lambda: Joint("passive", stiffness=-1.0), "stiffness must be >= 0, got -1.0"),
    (lambda: _platform(kappa=0.1), "kappa = 0.1 > 0 needs the wheel_radius"),
    (lambda: _platform(wheel=float("nan")), "wheel must be finite, got nan"),
])
def test_bad_input_is_refused_quoting_the_value(build, message):
    with pytest.raises(RollerRacerError, match=message):
        build()


@pytest.mark.parametrize(("edit", "error", "message"), [
    (lambda t: t.replace('kind = "passive"', 'kind = "passive"\nspring = 1.0'), ConfigError,
     "unknown joint key.*'spring'"),
    (lambda t: t.replace("mass = 1.0\ninertia = 0.1\nfront = 0.5", "inertia = 0.1\nfront = 0.5"),
     ConfigError, r"\[\[platform\]\] 2: missing key\(s\) 'mass'"),
    (lambda t: t.replace("mass = 1.0\ninertia = 0.1\nfront = 0.0", "mass = -1.0\ninertia = 0.1"
                         "\nfront = 0.0"), InvalidParameterError,
     r"\[\[platform\]\] 3: mass must be > 0, got -1.0"),
    (lambda t: t.replace("platform = 1", "platform = 4"), InvalidParameterError,
     "rotor is on platform 4, but the chain has 3"),
    (lambda t: t.replace('damping = 0.1\n', 'damping = 0.1\n[joint.control]\n'
                         'kind = "harmonic"\nalpha = 1.0\nOmega = 1.0\n'),
     InvalidParameterError, r"\[\[joint\]\] 2: a passive joint takes no control"),
    (lambda t: t + "[[joint]]\nkind = \"passive\"\n", InvalidParameterError,
     r"3 platforms has 2 joint\(s\), got 3"),
    (lambda t: t.replace("alpha = 0.5", "alpha = 0.5\nOmegaa = 1.0"), ConfigError,
     "unknown key.*'Omegaa'"),
    (lambda t: t + "[extra]\n", ConfigError, "unknown vehicle key.*'extra'"),
    (lambda t: t + "[[", ConfigError, "malformed TOML"),
])
def test_bad_vehicle_files_are_refused_naming_the_table(tmp_path, edit, error, message):
    path = tmp_path / "bad.toml"
    path.write_text(edit(SNAKE))
    with pytest.raises(error, match=message):
        Chain.from_toml(path)


def test_a_missing_file_is_a_config_error(tmp_path):
    with pytest.raises(ConfigError, match="cannot read vehicle file"):
        Chain.from_toml(tmp_path / "none.toml")


def test_the_vehicle_file_of_the_docs_reads_and_runs(tmp_path):
    # docs/chains.md shows a vehicle file: it must stay a valid one
    page = (Path(__file__).resolve().parents[2] / "docs" / "chains.md").read_text()
    block = re.search(r"```toml\n(.*?)```", page, re.S).group(1)
    path = tmp_path / "trailer.toml"
    path.write_text(block)
    chain = Chain.from_toml(path)
    assert chain.n_platforms == 3 and chain.freedom.free_velocities == 1
    run = simulate_chain(chain, 0.5, samples=5)
    assert abs(run.energy_residual[-1]) < 1e-8 * max(run["kinetic_energy"].max(), 1e-12)


def test_a_formal_chain_round_trips():
    # the paper's formal realisations have a negative central moment: kept through the table
    s = rr.preset("fig3").scenario
    chain = Chain.from_physical(physical_realisation(s.params, allow_formal=True), s.control)
    assert min(p.inertia for p in chain.platforms) < 0
    assert Chain.from_mapping(chain.as_dict()) == chain
    assert "formal" not in Chain.from_physical(rr.preset("toy").scenario.vehicle,
                                               s.control).as_dict()["platform"][0]


def test_a_single_platform_is_the_chaplygin_sleigh():
    # one platform, no joint: two free velocities.  Reference: the classical equations of the
    # Chaplygin sleigh (e.g. Bloch, Nonholonomic Mechanics and Control, sec. 1.7), with v the
    # speed of the knife-edge contact along the sleigh and the centre of mass a ahead of it:
    # v' = a omega^2, (I + m a^2) omega' = -m a v omega; integrated here by solve_ivp
    m, inertia, a = 1.0, 0.1, 0.3
    sleigh = Chain([Platform(mass=m, inertia=inertia, wheel=0.0, com=a)], [])
    assert sleigh.freedom.free_velocities == 2
    t = np.linspace(0.0, 5.0, 51)
    run = simulate_chain(sleigh, 5.0, v1=0.2, omega=1.0, t_eval=t, rtol=1e-12, atol=1e-13)
    reference = solve_ivp(
        lambda _, y: [a * y[1] ** 2, -m * a * y[0] * y[1] / (inertia + m * a * a)],
        (0.0, 5.0), [0.2, 1.0], t_eval=t, method="DOP853", rtol=1e-12, atol=1e-13)
    assert np.max(np.abs(run["v1"] - reference.y[0])) < 1e-10
    assert np.max(np.abs(run["omega"] - reference.y[1])) < 1e-10
    T = run["kinetic_energy"]
    assert np.max(np.abs(T - T[0])) < 1e-10 * T[0]


@pytest.mark.parametrize(("options", "message"), [
    (dict(omega=0.5), r"omega_0 = 0.5 is not free: with 1 prescribed joint"),
    (dict(phi={1: 0.1}), "phi_0 of joint 1 = 0.1: a prescribed joint starts where"),
    (dict(phi={3: 0.1}), "phi_0 is given for joint 3; the joints are 1 to 1"),
    (dict(v1=float("inf")), "v1_0 must be finite, got inf"),
    (dict(method="Euler"), "method must be one of .*got 'Euler'"),
    (dict(rtol=2.0), r"rtol must lie in \(0, 1\), got 2.0"),
    (dict(samples=1), "samples must be an integer >= 2, got 1"),
    (dict(chi={1: 0.3}), r"chi_0 is given for rotor 1; torque-driven rotors: \[\]"),
])
def test_bad_initial_values_and_options_are_refused(options, message):
    s = rr.preset("toy").scenario
    with pytest.raises(InvalidParameterError, match=message):
        simulate_chain(Chain.from_physical(s.vehicle, s.control), 1.0, **options)
    with pytest.raises(InvalidParameterError, match="t_end must be > 0, got 0.0"):
        simulate_chain(Chain.from_physical(s.vehicle, s.control), 0.0)
