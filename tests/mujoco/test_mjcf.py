"""The MJCF export (issue 22): the XML without MuJoCo, then the model inside MuJoCo.

The tests that need MuJoCo skip without it (``pytest.importorskip``, the optional extra
``mujoco``); the others check the text, the refusals, the reference and the CLI.
"""

from __future__ import annotations

import csv
import math
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import rollerracer as rr
from rollerracer.cli import main
from rollerracer.controls import Harmonic, Hold, Servo
from rollerracer.errors import InvalidParameterError
from rollerracer.export import mjcf
from rollerracer.friction import Coulomb
from rollerracer.state import State

TOY = rr.preset("toy").scenario


def _mujoco():
    return pytest.importorskip("mujoco")


def _load(scenario, options=None):
    mujoco = _mujoco()
    model = mujoco.MjModel.from_xml_string(mjcf.mjcf(scenario, options or mjcf.Options()))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    return mujoco, model, data


# -- the text, without MuJoCo -------------------------------------------------------------------
def test_the_xml_holds_the_physical_parameters():
    root = ET.fromstring(mjcf.mjcf(TOY))
    v = TOY.physical
    bodies = {b.get("name"): b for b in root.iter("body")}
    assert set(bodies) == {"platform1", "platform2", "wheel11", "wheel12", "wheel21", "wheel22"}
    inertial = bodies["platform1"].find("inertial")
    assert float(inertial.get("mass")) == v.m1
    assert [float(x) for x in inertial.get("pos").split()] == [v.c1 + v.a1, 0.0, 0.0]
    assert bodies["platform2"].find("joint").get("name") == "hinge"
    floor = next(g for g in root.iter("geom") if g.get("name") == "floor")
    assert float(floor.get("friction").split()[0]) == mjcf.DEFAULT_FRICTION
    on_ice = ET.fromstring(mjcf.mjcf(TOY.replace(floor=Coulomb(mu=0.3, gravity=9.0))))
    floor = next(g for g in on_ice.iter("geom") if g.get("name") == "floor")
    assert float(floor.get("friction").split()[0]) == 0.3
    assert on_ice.find("option").get("gravity").split()[-1] == "-9.0"


@pytest.mark.parametrize("name", ["fig3", "servo_fig3"])
def test_a_reduced_scenario_is_refused(name):
    with pytest.raises(InvalidParameterError, match="physical racer in SI units"):
        mjcf.mjcf(rr.preset(name).scenario)


def test_missing_wheel_radii_and_a_line_of_wheels_are_refused():
    with pytest.raises(InvalidParameterError, match="h1 is None"):
        mjcf.mjcf(TOY.with_overrides({"kappa1": 0.0}).replace(
            vehicle=rr.PhysicalParams(**{**TOY.physical.as_dict(), "h1": None})))
    with pytest.raises(InvalidParameterError, match="b1 = b2 = 0"):
        mjcf.mjcf(TOY.with_overrides({"b1": 0.0, "b2": 0.0}))
    with pytest.raises(InvalidParameterError, match="integrator must be one of"):
        mjcf.Options(integrator="Verlet")


def test_the_reference_turns_the_position_actuator_into_the_servo_law():
    # MuJoCo's position actuator applies kp (ctrl - phi) - kd phi'; with ctrl from reference()
    # that must be the servo's own law kp (phi_ref - phi) + kd (phi_ref' - phi') at any state
    servo = Servo(Harmonic(0.5, 2 * math.pi), kp=300.0, kd=7.0)
    t = np.linspace(0.0, 2.0, 9)
    phi, dphi = np.sin(3 * t), np.cos(5 * t)
    actuator = servo.kp * (mjcf.reference(servo, t) - phi) - servo.kd * dphi
    np.testing.assert_allclose(actuator, servo.torque(t, phi, dphi), rtol=1e-13, atol=1e-12)
    # the default servo: critically damped at the chosen frequency, kd / kp = 2 / w
    kp, kd = mjcf.hinge_gains(TOY)
    w = mjcf.DEFAULT_HINGE_FREQUENCY
    assert kd**2 == pytest.approx(4 * kp * kp / w**2) and kd / kp == pytest.approx(2 / w)


def test_the_wheel_mass_is_bounded():
    # 4 wheels of 10 g on a 25 kg racer; the bound stated in docs/mujoco.md: below 0.3 %
    effect = mjcf.wheel_effect(TOY.physical)
    assert effect["mass"] == pytest.approx(0.04 / 25.0)
    assert max(effect.values()) < 3e-3


def test_cli_writes_the_model_and_the_reference(tmp_path, capsys):
    out = tmp_path / "racer.xml"
    assert main(["export", "--preset", "toy", "--format", "mjcf", "--out", str(out),
                 "--t-end", "2", "--rate", "100"]) == 0  # fmt: skip
    assert out.exists() and "wrote" in capsys.readouterr().out
    with open(mjcf.reference_path(out), newline="") as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["t", "phi", "dphi", "ctrl"] and len(rows) == 1 + 201
    t, phi = float(rows[-1][0]), float(rows[-1][1])
    assert t == 2.0 and phi == pytest.approx(0.5 * math.sin(2 * math.pi * 2.0), abs=1e-12)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["racer.reference.csv", "racer.xml"]


def test_cli_refuses_a_reduced_preset_in_one_line(tmp_path, capsys):
    assert main(["export", "--preset", "fig3", "--out", str(tmp_path / "r.xml")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("rollerracer: error: the MJCF export needs a physical racer")
    assert len(err.strip().splitlines()) == 1 and not list(tmp_path.iterdir())


# -- inside MuJoCo -------------------------------------------------------------------------------
def test_the_model_loads_and_steps():
    mujoco, model, data = _load(TOY)
    for _ in range(200):
        data.ctrl[0] = float(mjcf.reference(TOY.control, data.time))
        mujoco.mj_step(model, data)
    assert data.time == pytest.approx(0.2) and np.all(np.isfinite(data.qpos))
    assert data.ncon == 4  # each wheel touches the floor at one point


def test_masses_inertias_and_geometry_read_back_from_mujoco():
    mujoco, model, data = _load(TOY)
    v, mw = TOY.physical, mjcf.WHEEL_MASS

    def body(name):
        return model.body(name)

    assert body("platform1").mass[0] == v.m1 and body("platform2").mass[0] == v.m2
    np.testing.assert_allclose(body("platform1").inertia, [v.I1] * 3, rtol=1e-12)
    np.testing.assert_allclose(body("platform2").inertia, [v.I2] * 3, rtol=1e-12)
    np.testing.assert_allclose(body("platform1").ipos, [v.c1 + v.a1, 0, 0], atol=1e-15)
    np.testing.assert_allclose(body("platform2").ipos, [-(v.c2 - v.a2), 0, 0], atol=1e-15)
    for pair, (c, b, h) in {"1": (v.c1, v.b1, v.h1), "2": (-v.c2, v.b2, v.h2)}.items():
        for side, sign in (("1", 1), ("2", -1)):
            name = f"wheel{pair}{side}"
            np.testing.assert_allclose(body(name).pos, [c, sign * b, 0.0], atol=1e-15)
            assert model.geom(name).size[0] == h and body(name).mass[0] == mw
    assert model.opt.gravity[2] == -mjcf.DEFAULT_GRAVITY
    # MuJoCo's own mass matrix at phi = 0 (its composite rigid bodies, another route): the
    # translational mass is M + 4 m_w, the yaw moment about P (the free body's origin) is the
    # platforms' moments about the hinge plus the wheels' share that wheel_effect states
    data.qpos[model.joint("hinge").qposadr[0]] = 0.0
    mujoco.mj_forward(model, data)
    full = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, full)
    effect = mjcf.wheel_effect(v)
    assert full[0, 0] == pytest.approx((v.m1 + v.m2) * (1 + effect["mass"]), rel=1e-12)
    platforms = v.moment_about_hinge_1 + v.moment_about_hinge_2
    assert full[5, 5] == pytest.approx(platforms * (1 + effect["moment"]), rel=1e-12)


def _lateral_velocity(mujoco, model, data, site, body):
    velocity = np.zeros(6)
    mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_SITE, model.site(site).id,
                             velocity, 0)  # fmt: skip
    normal = data.xmat[model.body(body).id].reshape(3, 3)[:, 1]  # the platform's y axis
    return float(velocity[3:] @ normal)


def test_the_initial_keyframe_is_on_the_constraints():
    # a moving start on a bent hinge: MuJoCo's kinematics of the keyframe give zero lateral
    # velocity at C1 and C2 and the speed v1 of P along tau1 (the package computed qvel)
    scenario = TOY.replace(state=State(v1=0.7, psi=0.4, x=1.0, y=-2.0))
    mujoco, model, data = _load(scenario.replace(control=Harmonic(0.5, 2 * math.pi, 0.2)))
    mujoco.mj_forward(model, data)
    assert abs(_lateral_velocity(mujoco, model, data, "C1", "platform1")) < 1e-12
    assert abs(_lateral_velocity(mujoco, model, data, "C2", "platform2")) < 1e-12
    tau1 = data.xmat[model.body("platform1").id].reshape(3, 3)[:, 0]
    assert data.qvel[:3] @ tau1 == pytest.approx(0.7, rel=1e-12)
    np.testing.assert_allclose(data.qpos[:2], [1.0, -2.0])


def _circle_radius(x, y):
    """Least-squares circle through the points (Kasa's algebraic fit)."""
    a = np.column_stack([x, y, np.ones_like(x)])
    (cx2, cy2, c), *_ = np.linalg.lstsq(a, x**2 + y**2, rcond=None)
    cx, cy = cx2 / 2, cy2 / 2
    return math.sqrt(c + cx**2 + cy**2)


def _icr_radius(c1, c2, phi):
    """The radius of P's circle from the geometry alone: the wheels' axles (the line through C1
    along n1 and the line through C2 along n2) meet at the instantaneous centre, fixed while
    phi is; P, at the origin of platform 1's frame, circles it."""
    c2_point = -c2 * np.array([math.cos(phi), math.sin(phi)])
    n2 = np.array([-math.sin(phi), math.cos(phi)])
    s = (c1 - c2_point[0]) / n2[0]  # C2 + s n2 on the axle x = c1 of pair 1
    return float(np.hypot(c1, c2_point[1] + s * n2[1]))


PHI0, PUSH = 0.3, 0.5  # rad, m/s


def test_the_package_rolls_on_the_circle_of_the_axles():
    v = TOY.physical
    radius = _icr_radius(v.c1, v.c2, PHI0)
    s1 = v.c1 * math.cos(PHI0) + v.c2
    assert radius == pytest.approx(math.hypot(v.c1, s1 / math.sin(PHI0)), rel=1e-14)
    scenario = TOY.replace(control=Hold(PHI0), state=State(v1=PUSH), t_end=10.0)
    run = rr.simulate(scenario, samples=401, engine="ode", rtol=1e-11)
    assert _circle_radius(run.x, run.y) == pytest.approx(radius, rel=1e-8)
    assert np.ptp(run.v1) < 1e-9  # phi held: v1 stays


def test_mujoco_rolls_on_the_same_circle_within_one_percent():
    # the hinge held by the position actuator at phi0, a push v1 = 0.5 m/s in the keyframe,
    # MuJoCo at dt = 1e-4 s; what limits the agreement: the soft lateral friction lets the
    # wheels creep sideways (slip angles), which moves the centre of turning (MuJoCo's circle
    # came out 0.08 % narrower, at dt = 1e-3 s as at 1e-4 s: not a timestep error)
    v = TOY.physical
    scenario = TOY.replace(control=Hold(PHI0), state=State(v1=PUSH), t_end=10.0)
    mujoco, model, data = _load(scenario, mjcf.Options(timestep=1e-4))
    data.ctrl[0] = float(mjcf.reference(scenario.control, 0.0))
    points = []
    for _ in range(80):  # 8 s, a third of the circle
        mujoco.mj_step(model, data, nstep=1000)
        points.append(data.qpos[:2].copy())
    x, y = np.array(points).T
    radius = _icr_radius(v.c1, v.c2, PHI0)
    assert _circle_radius(x, y) == pytest.approx(radius, rel=0.01)
    assert data.qpos[model.joint("hinge").qposadr[0]] == pytest.approx(PHI0, abs=1e-3)


def test_the_velocimeters_read_the_lateral_velocities():
    # the sensors at C1, C2 against MuJoCo's own site velocities along the platforms' normals
    mujoco, model, data = _load(TOY.replace(state=State(v1=0.7)))
    data.qvel[1] += 0.05  # a sideways kick: both pairs slide
    mujoco.mj_forward(model, data)
    for pair in ("1", "2"):
        sensor = data.sensor(f"velocity{pair}").data
        lateral = _lateral_velocity(mujoco, model, data, f"C{pair}", f"platform{pair}")
        assert sensor[1] == pytest.approx(lateral, rel=1e-12) and abs(lateral) > 0.01


def test_the_gait_speeds_mujoco_up_as_it_speeds_up_the_exact_model():
    # the whole export at once (masses, offsets, the hinge's sign, the actuator input): 5
    # periods of the toy gait from rest; the exact model's speed after them is 5 times the
    # gain per period of Proposition 1. MuJoCo creeps and loses a little (under 1 % here,
    # benchmarks/bench_mujoco.py): a wrong sign or offset would change it by far more than 2 %
    scenario = TOY.replace(t_end=5.0)
    options = mjcf.Options(timestep=1e-3, integrator="Euler")
    mujoco, model, data = _load(scenario, options)
    steps = 5000
    ctrl = mjcf.reference(scenario.control, (np.arange(steps) + 0.5) * 1e-3, options)
    for value in ctrl:
        data.ctrl[0] = value
        mujoco.mj_step(model, data)
    exact = rr.simulate(scenario, samples=2, engine="ode", rtol=1e-11)
    psi = 2 * math.atan2(data.qpos[6], data.qpos[3])
    v1 = data.qvel[0] * math.cos(psi) + data.qvel[1] * math.sin(psi)
    assert exact.v1[-1] > 0.25  # the gait does speed the racer up
    assert v1 == pytest.approx(exact.v1[-1], rel=0.02)
    assert math.hypot(data.qpos[0] - exact.x[-1], data.qpos[1] - exact.y[-1]) < 0.02 * exact.x[-1]
