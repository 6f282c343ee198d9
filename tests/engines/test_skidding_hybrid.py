"""The stick/slip integrator against the ideal model, conservation laws and the energy balance.

The racer is the ``toy`` preset's (a child on a Roller Racer, SI units); the expected values
are physical identities, not numbers produced by the code under test.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from skid_helpers import TOY, centre_of_mass, momentum

from rollerracer.analysis.slip import slip_onset
from rollerracer.control import Fourier, Harmonic
from rollerracer.engines.skidding import hybrid_run, normal_loads
from rollerracer.errors import InvalidParameterError
from rollerracer.friction import Coulomb
from rollerracer.params import PhysicalParams
from rollerracer.simulation import simulate

GAIT = Harmonic(alpha=0.5, Omega=2 * math.pi)
LOADS = normal_loads(Coulomb(0.3, gravity=9.81), TOY)


def _limits(mu, loads=LOADS):
    return (mu * loads[0], mu * loads[1])


def test_large_mu_is_the_ideal_model():
    times = np.linspace(0.0, 10.0, 1001)
    ideal = simulate(TOY, GAIT, 10.0, t_eval=times, rtol=1e-12, atol=1e-12)
    run = hybrid_run(TOY, GAIT, _limits(1e3), times, rtol=1e-12, atol=1e-12)
    assert run.switches == ()
    assert max(np.max(np.abs(ideal.lambda1)), np.max(np.abs(ideal.lambda2))) < 1e3 * min(LOADS)
    for name in ("v1", "v2", "omega", "psi", "x", "y"):
        a, b = getattr(run, name), getattr(ideal, name)
        assert np.max(np.abs(a - b)) <= 1e-9 * max(1.0, np.max(np.abs(b))), name
    scale = np.max(np.abs(ideal.lambda1))
    assert np.max(np.abs(run.F1 - ideal.lambda1)) <= 1e-9 * scale
    assert np.max(np.abs(-run.F2 - ideal.lambda2)) <= 1e-9 * scale
    assert np.all(run.s1 == 0) and np.all(run.s2 == 0)
    # the wheel angles, from the generated rolling rates, are the ODE engine's (2.2)
    for k, name in enumerate(("phi11", "phi12", "phi21", "phi22")):
        b = ideal[name]
        assert np.max(np.abs(run.wheels[k] - b)) <= 1e-9 * np.max(np.abs(b)), name


def test_ice_conserves_momentum_and_the_centre_of_mass_stays():
    times = np.linspace(0.0, 5.0, 501)
    run = hybrid_run(TOY, GAIT, (0.0, 0.0), times, v1_0=0.7, rtol=1e-12, atol=1e-13)
    assert np.all(run.slip1 == 1) and np.all(run.slip2 == 1)
    p = momentum(run, TOY)
    assert np.max(np.abs(p - p[:, :1])) <= 1e-9 * np.max(np.abs(p))
    # from rest (phi' = 0 at t = 0: phi = 0.5 cos(2 pi t)) nothing can move the centre of mass
    rest = Fourier(Omega=2 * math.pi, cos=(0.5,))
    still = hybrid_run(TOY, rest, (0.0, 0.0), times, rtol=1e-12, atol=1e-13)
    com = centre_of_mass(still, TOY)
    assert np.max(np.abs(com - com[:, :1])) <= 1e-9
    assert np.max(np.abs(still.x)) > 1e-3  # while the hinge itself moves (by mm)


def test_momentum_changes_by_the_impulse_of_the_lateral_forces():
    # both pairs slipping with mu N > 0: d/dt (total momentum) = F1 n1 + F2 n2 (no viscosity)
    times = np.linspace(0.0, 3.0, 30001)
    run = hybrid_run(TOY, GAIT, _limits(0.05), times, v1_0=1.0, rtol=1e-12, atol=1e-13)
    assert run.slip1.mean() > 0.2 and run.slip2.mean() > 0.2
    n1 = np.stack([-np.sin(run.psi), np.cos(run.psi)])
    n2 = np.stack([-np.sin(run.psi + run.phi), np.cos(run.psi + run.phi)])
    force = run.F1 * n1 + run.F2 * n2
    from scipy.integrate import cumulative_trapezoid

    # the force jumps at the switches: integrate piecewise-smooth data with the trapezoid rule
    impulse = cumulative_trapezoid(force, run.t, axis=1, initial=0.0)
    p = momentum(run, TOY)
    scale = np.max(np.abs(impulse))
    assert np.max(np.abs(p - p[:, :1] - impulse)) <= 2e-3 * scale


def test_energy_balance_with_viscous_and_skidding_dissipation():
    viscous = PhysicalParams(**{**TOY.as_dict(), "kappa1": 0.002, "kappa2": 0.001})
    times = np.linspace(0.0, 40.0, 4001)
    run = hybrid_run(viscous, GAIT, _limits(0.15), times, rtol=1e-11, atol=1e-12)
    assert run.slip2.mean() > 0.05  # it does skid
    balance = run.hinge_work - (run.kinetic - run.kinetic[0]) - run.viscous - run.skidding
    scale = np.max(np.abs(run.hinge_work))
    assert np.max(np.abs(balance)) <= 1e-8 * scale
    for dissipated in (run.viscous, run.skidding):
        assert dissipated[-1] > 0
        assert np.all(np.diff(dissipated) >= -1e-12 * scale)


def test_first_slip_is_the_onset_found_by_slip():
    mu = 0.3
    onset = slip_onset(TOY, GAIT, 40.0, mu, LOADS)
    run = hybrid_run(TOY, GAIT, _limits(mu), np.linspace(0.0, 40.0, 401))
    first = run.first_slip
    assert first is not None and first.pair == onset.pair
    assert abs(first.t - onset.t) <= 1e-8 * onset.t


def test_smooth_law_converges_to_the_hybrid_run():
    # tanh(s / width) in place of sign(s), both pairs always on the smooth law (Radau)
    mu, t_end = 0.1, 3.0  # the front pair skids from the first stroke on
    times = np.linspace(0.0, t_end, 61)
    hybrid = hybrid_run(TOY, GAIT, _limits(mu), times, rtol=1e-10, atol=1e-12)
    assert len(hybrid.switches) >= 6 and hybrid.slip2.mean() > 0.3
    errors = []
    for width in (1e-2, 1e-3, 1e-4):
        smooth = hybrid_run(TOY, GAIT, _limits(mu), times, width=width, rtol=1e-8, atol=1e-10)
        errors.append(np.max(np.abs(smooth.v1 - hybrid.v1)))
    # first order in the width: a factor ~10 per decade
    assert errors[1] < errors[0] / 4 and errors[2] < errors[1] / 4, errors
    assert errors[2] < 1e-3 * np.max(np.abs(hybrid.v1)), errors


def test_bad_friction_input_is_refused():
    for kwargs, fragment in (
        ({"mu": -0.1, "gravity": 9.81}, "-0.1"),
        ({"mu": 0.3, "normal_loads": (10.0, 0.0)}, "N2 must be > 0"),
        ({"mu": 0.3, "normal_loads": (-1.0, 2.0)}, "N1 must be > 0"),
        ({"mu": 0.3}, "exactly one"),
        ({"mu": 0.3, "normal_loads": (1.0, 2.0), "gravity": 9.81}, "exactly one"),
        ({"mu": float("nan"), "gravity": 9.81}, "nan"),
        ({"mu": 0.3, "gravity": 0.0}, "gravity must be > 0"),
    ):
        with pytest.raises(InvalidParameterError, match=fragment.replace("(", r"\(")):
            Coulomb(**kwargs)
    with pytest.raises(InvalidParameterError, match="reduced only"):
        normal_loads(Coulomb(0.3, gravity=9.81), None)


def test_static_loads_balance_the_weight_and_the_pitch_moment():
    g = 9.81
    n1, n2 = normal_loads(Coulomb(0.3, gravity=g), TOY)
    p = TOY
    assert math.isclose(n1 + n2, (p.m1 + p.m2) * g, rel_tol=1e-14)
    # moments about the hinge along tau1 (phi = 0): the loads at C1, C2, the weights at A1, A2
    moment = n1 * p.c1 - n2 * p.c2 - g * (p.m1 * (p.c1 + p.a1) + p.m2 * (p.a2 - p.c2))
    assert abs(moment) <= 1e-12 * (n1 + n2)


@pytest.mark.slow
def test_no_chattering_over_ten_thousand_periods():
    periods = 10_000
    t_end = periods * GAIT.period
    times = np.linspace(0.0, t_end, periods + 1)
    # about 300,000 steps and switches: beyond the default step budget, raised here
    run = hybrid_run(TOY, GAIT, _limits(0.3), times, rtol=1e-8, atol=1e-10, max_steps=10**7)
    assert run.t[-1] == t_end
    per_period = np.histogram([s.t for s in run.switches], bins=periods, range=(0, t_end))[0]
    print(f"mode switches per period: max {per_period.max()}, mean {per_period.mean():.2f}")
    assert per_period.max() <= 12


def test_the_switches_come_back_as_events_of_the_trajectory():
    """simulate(engine="skidding") reports every switch of the hybrid loop as an event; the
    mode intervals rebuilt from the events alone (analysis.skidding.segments) are the loop's
    own record of them (SkidRun.segments), and the slip onset is the initial slip."""
    from rollerracer.analysis.skidding import segments

    times = np.linspace(0.0, 3.0, 31)
    run = hybrid_run(TOY, GAIT, _limits(0.05), times, v1_0=1.0)
    floor = Coulomb(0.05, normal_loads=LOADS)
    traj = simulate(TOY, GAIT, 3.0, engine="skidding", friction=floor, v1_0=1.0, samples=31)
    kinds = {"slip": "skid_start", "stick": "skid_stop", "reverse": "skid_reverse"}
    switches = [e for e in traj.events_of(*kinds.values()) if not e.detail.get("initial")]
    assert [(e.t, e.kind, e.detail["pair"]) for e in switches] == [
        (s.t, kinds[s.kind], s.pair) for s in run.switches]
    assert segments(traj) == [tuple(s) for s in run.segments]
    assert traj.stats["switches"] == len(run.switches) and traj.stats["steps"] > 0
    # pair 2 slips from the start here (the loop's initial mode): the onset is at t = 0
    assert run.initial_mode == (False, True)
    onset = traj.events_of("slip_onset")
    assert [(e.t, e.detail["pair"]) for e in onset] == [(0.0, 2)]
