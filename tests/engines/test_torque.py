"""The torque-driven racer: round trip with the kinematic model, servo convergence, energy."""

from __future__ import annotations

import math

import numpy as np
import pytest

import rollerracer as rr
from rollerracer.errors import InvalidParameterError, RollerRacerError
from rollerracer.hinge_control import FourierTorque, HarmonicTorque, Servo, TabulatedTorque


def balance(traj) -> float:
    """max |work - dissipated - (T - T0)| relative to the largest energy of the run."""
    w, d, ke = traj["work"], traj["dissipated"], traj["kinetic_energy"]
    scale = max(np.max(np.abs(w)), np.max(np.abs(d)), np.max(np.abs(ke)))
    return float(np.max(np.abs(w - d - (ke - ke[0]))) / scale)


@pytest.fixture(scope="module")
def fig3():
    return rr.preset("fig3")


def test_round_trip_kinematic_torque_reproduces_the_gait(fig3):
    """tau(t) of a kinematic run, fed as a prescribed torque (quintic spline through dense
    samples) from the same initial state, gives back phi(t) and v1(t) over three periods."""
    t_end = 3 * fig3.control.period
    kin = rr.simulate(fig3.params, fig3.control, t_end, samples=4001, engine="ode",
                      rtol=1e-12, atol=1e-14)  # fmt: skip
    torque = TabulatedTorque(kin.t, kin["torque"])
    driven = rr.simulate(fig3.params, torque, t_end, t_eval=kin.t, phi_0=kin.phi[0],
                         dphi_0=kin.dphi[0], rtol=1e-12, atol=1e-14)  # fmt: skip
    assert driven.engine == "torque"
    assert np.max(np.abs(driven.phi - kin.phi)) < 1e-6
    assert np.max(np.abs(driven.v1 - kin.v1)) < 1e-6
    # a wrong torque (5 % less) does not reproduce it: the check can fail
    weaker = TabulatedTorque(kin.t, 0.95 * kin["torque"])
    off = rr.simulate(fig3.params, weaker, t_end, t_eval=kin.t, phi_0=kin.phi[0],
                      dphi_0=kin.dphi[0])  # fmt: skip
    assert np.max(np.abs(off.phi - kin.phi)) > 1e-3


def test_servo_error_falls_like_one_over_kp(fig3):
    """PD servo without feed-forward: e = phi_ref - phi ~ tau_needed / kp; log-log slope -1
    for the tracking error of phi and for the error of v1 (kd = 2 sqrt(kp m0), critical)."""
    t_end = 3 * fig3.control.period
    kin = rr.simulate(fig3.params, fig3.control, t_end, samples=1201, engine="ode")
    gains = np.array([1e2, 1e3, 1e4])
    phi_err, v1_err = [], []
    for kp in gains:
        servo = Servo(reference=fig3.control, kp=kp, kd=2 * math.sqrt(kp * 4.3))
        run = rr.simulate(fig3.params, servo, t_end, t_eval=kin.t)
        phi_err.append(np.max(np.abs(run.phi - kin.phi)))
        v1_err.append(np.max(np.abs(run.v1 - kin.v1)))
    for errors in (phi_err, v1_err):
        slope = np.polyfit(np.log(gains), np.log(errors), 1)[0]
        assert -1.1 < slope < -0.9, slope
    assert v1_err[-1] < 1e-3


def test_zero_torque_without_friction_conserves_kinetic_energy(fig3):
    run = rr.simulate(fig3.params, HarmonicTorque(amplitude=0.0, Omega=1.0), 20.0,
                      v1_0=1.0, dphi_0=0.1)  # fmt: skip
    ke = run["kinetic_energy"]
    assert np.ptp(ke) < 1e-9 * ke[0]
    assert np.ptp(run.phi) > 0.1  # the hinge does move freely
    assert np.all(run["work"] == 0.0) and np.all(run["dissipated"] == 0.0)


@pytest.mark.parametrize(
    "control",
    [
        HarmonicTorque(amplitude=0.5, Omega=1.0),
        FourierTorque(Omega=1.0, a0=0.01, cos=(0.3,), sin=(0.2, 0.1)),
        Servo(reference=rr.Harmonic(alpha=1 / 3, Omega=1.0), kp=50.0, kd=5.0, torque_limit=3.0),
    ],
    ids=["harmonic", "fourier", "servo-saturated"],
)
def test_energy_balance_of_the_new_controls(control):
    """work - dissipated = T - T0 to 1e-9 of the run's energies (the saturated servo has
    kinks in its torque, hence the tight tolerance)."""
    params = rr.preset("fig9").params
    dphi_0 = -0.06 if isinstance(control, HarmonicTorque) else None  # no drift of phi
    run = rr.simulate(params, control, 60.0, dphi_0=dphi_0, rtol=1e-12, atol=1e-14)
    assert balance(run) < 1e-9
    assert run["dissipated"][-1] > 0


def test_saturation_is_respected(fig3):
    servo = Servo(reference=fig3.control, kp=1e3, kd=50.0, torque_limit=0.5)
    run = rr.simulate(fig3.params, servo, 10.0)
    assert np.max(np.abs(run["torque"])) <= 0.5
    assert np.isclose(np.max(np.abs(run["torque"])), 0.5)


def test_servo_starts_on_its_reference(fig3):
    run = rr.simulate(fig3.params, Servo(reference=fig3.control, kp=10.0), 1.0)
    assert run.phi[0] == pytest.approx(fig3.control.phi(0.0))
    assert run.dphi[0] == pytest.approx(fig3.control.dphi(0.0))


@pytest.mark.parametrize(
    ("make", "text"),
    [
        (lambda c: Servo(reference=c, kp=-1.0), "kp must be > 0, got -1.0"),
        (lambda c: Servo(reference=c, kp=1.0, kd=-2.0), "kd must be >= 0, got -2.0"),
        (lambda c: Servo(reference=c, kp=1.0, torque_limit=0.0), "torque_limit must be > 0"),
        (lambda c: Servo(reference=HarmonicTorque(1.0, 1.0), kp=1.0), "must be an angle control"),
    ],
)
def test_bad_servo_input(fig3, make, text):
    with pytest.raises(InvalidParameterError, match=text):
        make(fig3.control)


def test_torque_control_where_an_angle_is_needed(fig3):
    with pytest.raises(RollerRacerError, match="needs a prescribed hinge angle"):
        rr.simulate(fig3.params, HarmonicTorque(1.0, 1.0), 10.0, engine="ode")
    with pytest.raises(RollerRacerError, match="needs a hinge torque control"):
        rr.simulate(fig3.params, fig3.control, 10.0, engine="torque")


def test_a_folding_torque_ends_the_run_at_the_singular_angle():
    """An open-loop torque folds the free hinge of toy until S1 = c1 cos phi + c2 = 0: the
    run ends there with a singular_stop event (not an error, not a wrong motion). Reference:
    the singular angle arccos(-c2/c1) of toy's lengths, in closed form."""
    toy = rr.preset("toy")
    p = toy.params
    traj = rr.simulate(toy.physical, HarmonicTorque(amplitude=5.0, Omega=2 * math.pi), 5.0)
    (stop,) = [e for e in traj.events if e.kind == "singular_stop"]
    assert stop.detail["why"].startswith("S1")
    assert stop.detail["phi"] == pytest.approx(math.acos(-p.c2 / p.c1), abs=1e-8)
    assert traj.t[-1] < stop.t < 5.0  # the last sample lies before the stop
    assert np.all(np.isfinite(traj.v1)) and np.all(np.abs(traj.phi) < stop.detail["phi"])
