"""Chains of N = 2 .. 8 platforms: energy balance, constraints, Newton-Euler, two routes.

The checks use a deliberately independent copy of the kinematics (written here from the
positions O_(i+1) = O_i + rear_i tau_i - front_(i+1) tau_(i+1), not read from the package):

* the energy balance T + V - (T + V)(0) = work - dissipated (springs V = k phi^2 / 2; work of
  the motors; dissipation of the wheels' viscous friction and of the joint dampers);
* the knife-edge constraint of every wheel pair, n_i . v_Ci = 0, from the run's columns;
* Newton-Euler for every platform with the computed reactions and joint torques, solved
  from the back of the chain (the joint forces are eliminated one platform at a time);
* the derived structure (M, h, the constraint rows and their bias, the Rayleigh matrix)
  against complex-step derivatives of the positions alone.
"""

from __future__ import annotations

import functools

import numpy as np
import pytest

from rollerracer.chain import Chain, Joint, Platform, Rotor
from rollerracer.controls import Harmonic, HarmonicTorque
from rollerracer.engines.chain import simulate_chain
from rollerracer.errors import SingularControlError
from rollerracer.model.chain import ChainModel, parameter_vector

TIGHT = dict(rtol=1e-11, atol=1e-12)


def _chain(n: int, kinds: tuple[str, ...], rotor: bool = False) -> Chain:
    """A chain of n platforms of unequal sizes with friction; joint kinds as given."""
    platforms = []
    for i in range(n):
        platforms.append(Platform(
            mass=2.0 + 0.5 * i, inertia=0.15 + 0.05 * i, wheel=0.3 - 0.05 * i,
            com=0.1 + 0.07 * i, front=None if i == 0 else 0.35 + 0.02 * i,
            rear=None if i == n - 1 else -0.25 - 0.03 * i, half_track=0.1 + 0.01 * i,
            wheel_radius=0.05, kappa=2e-4 * (i + 1)))
    controls = {"prescribed": Harmonic(alpha=0.5, Omega=2.0),
                "torque": HarmonicTorque(amplitude=0.1, Omega=1.3),
                "passive": None}
    joints = [Joint(k, controls[k], **({} if k == "prescribed" else
                                       dict(stiffness=1.5, damping=0.2))) for k in kinds]
    rotors = [Rotor(1, 0.03, HarmonicTorque(amplitude=0.05, Omega=3.0))] if rotor else []
    return Chain(platforms, joints, rotors)


CASES = {
    "N2 prescribed": (2, ("prescribed",), False),
    "N3 prescribed+passive": (3, ("prescribed", "passive"), False),
    "N3 passive+prescribed+rotor": (3, ("passive", "prescribed"), True),
    "N4 torque+prescribed+passive": (4, ("torque", "prescribed", "passive"), False),
    "N2 free hinge + rotor": (2, ("passive",), True),
    "N5 prescribed+3 passive": (5, ("prescribed", "passive", "passive", "passive"), False),
    "N8 torque+prescribed+5 passive": (8, ("torque", "prescribed") + ("passive",) * 5, False),
}


@functools.cache  # each run is read by several tests
def _run(case, t_end=3.0, samples=61):
    n, kinds, rotor = CASES[case]
    chain = _chain(n, kinds, rotor)
    phi = {j: 0.2 * (-1) ** j for j in range(1, n) if kinds[j - 1] != "prescribed"}
    free = 2 - sum(k == "prescribed" for k in kinds)
    options = dict(v1=0.5, phi=phi, **({"omega": 0.3} if free == 2 else {}))
    return chain, simulate_chain(chain, t_end, samples=samples, **options, **TIGHT)


def test_a_run_through_a_singular_configuration_is_refused():
    # the case N4 swings its joints until det [A; E; G] changes sign near t = 3.72 (found by
    # sampling the singularity ratio along the run): the step across it is refused
    with pytest.raises(SingularControlError, match="passes through a singular configuration"):
        _run("N4 torque+prescribed+passive", t_end=4.0)


# --- an independent copy of the kinematics -------------------------------------------------
def _frames(theta):
    return (np.stack([np.cos(theta), np.sin(theta)], -1),
            np.stack([-np.sin(theta), np.cos(theta)], -1))


def _cross(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def _kinematics(chain, run):
    """Headings, rates, origins and the velocity of the origins of every platform."""
    n = chain.n_platforms
    theta = [run["psi"]]
    rate = [run["omega"]]
    for j in range(1, n):
        theta.append(theta[-1] + run[f"phi{j}"])
        rate.append(rate[-1] + run[f"dphi{j}"])
    tau1, n1 = _frames(run["psi"])
    origin = [np.stack([run["x"], run["y"]], -1)]
    velocity = [run["v1"][:, None] * tau1 + run["v2"][:, None] * n1]
    for i in range(1, n):
        ahead, behind = chain.platforms[i - 1], chain.platforms[i]
        ta, na = _frames(theta[i - 1])
        tb, nb = _frames(theta[i])
        origin.append(origin[-1] + ahead.rear * ta - behind.front * tb)
        velocity.append(velocity[-1] + ahead.rear * rate[i - 1][:, None] * na
                        - behind.front * rate[i][:, None] * nb)
    return theta, rate, origin, velocity


@pytest.mark.parametrize("case", list(CASES))
def test_energy_balance(case):
    chain, run = _run(case)
    scale = np.max(run["kinetic_energy"] + run["potential_energy"])
    assert np.max(np.abs(run.energy_residual)) < 1e-8 * scale
    # the balance is not trivially zero: energy flows in and out
    assert np.ptp(run["work"]) > 1e-3 * scale and run["dissipated"][-1] > 1e-4 * scale


@pytest.mark.parametrize("case", list(CASES))
def test_every_wheel_pair_rolls_without_sliding_sideways(case):
    chain, run = _run(case)
    theta, rate, origin, velocity = _kinematics(chain, run)
    speed = np.max(np.abs(run["v1"])) + np.max(np.abs(run["omega"]))
    for i, p in enumerate(chain.platforms):
        tau, normal = _frames(theta[i])
        vC = velocity[i] + p.wheel * rate[i][:, None] * normal
        assert np.max(np.abs(np.einsum("ij,ij->i", vC, normal))) < 1e-12 * speed
        assert np.max(np.abs(np.einsum("ij,ij->i", vC, tau))) > 1e-3 * speed


def test_the_positions_integrate_the_velocities():
    # finite differences of x, y (fourth order, dense samples) against v1, v2 rotated by psi
    chain, run = _run("N3 prescribed+passive", t_end=2.0, samples=2001)
    t = run["t"]
    h = t[1] - t[0]
    tau1, n1 = _frames(run["psi"])
    v = run["v1"][:, None] * tau1 + run["v2"][:, None] * n1
    xy = np.stack([run["x"], run["y"]], -1)
    dxy = (-xy[4:] + 8 * xy[3:-1] - 8 * xy[1:-3] + xy[:-4]) / (12 * h)
    assert np.max(np.abs(dxy - v[2:-2])) < 1e-9 * np.max(np.abs(v))


@pytest.mark.parametrize("case", ["N3 prescribed+passive", "N4 torque+prescribed+passive",
                                  "N3 passive+prescribed+rotor", "N5 prescribed+3 passive"])
def test_newton_euler_for_every_platform(case):
    chain, run = _run(case, t_end=2.0, samples=21)
    n = chain.n_platforms
    model = ChainModel(chain)
    # accelerations at the run's states (the model's, the only thing taken from it)
    free = model.free_index
    ddq = []
    for k, t in enumerate(run["t"]):
        q = np.array([run["x"][k], run["y"][k], run["psi"][k]]
                     + [run[f"phi{j}"][k] for j in range(1, n)]
                     + [run[f"chi{r}"][k] for r in range(1, len(chain.rotors) + 1)])
        u = [run["v1"][k], run["omega"][k]][:model.vehicle_free] + \
            [run[f"dchi{r}"][k] for r in range(1, len(chain.rotors) + 1)
             if not chain.rotors[r - 1].prescribed]
        ddq.append(model.state(float(t), q[free], np.array(u)).ddq)
    ddq = np.array(ddq)
    theta, rate, origin, velocity = _kinematics(chain, run)
    # angular accelerations of the platforms, and the acceleration of each origin
    alpha = [ddq[:, 2]]
    for j in range(1, n):
        alpha.append(alpha[-1] + ddq[:, 2 + j])
    acc = [ddq[:, 0:2]]
    for i in range(1, n):
        ahead, behind = chain.platforms[i - 1], chain.platforms[i]
        ta, na = _frames(theta[i - 1])
        tb, nb = _frames(theta[i])
        acc.append(acc[-1]
                   + ahead.rear * (alpha[i - 1][:, None] * na - rate[i - 1][:, None] ** 2 * ta)
                   - behind.front * (alpha[i][:, None] * nb - rate[i][:, None] ** 2 * tb))
    F_behind = np.zeros_like(acc[0])  # force of platform i on platform i + 1
    torque_behind = np.zeros(len(run["t"]))
    worst = 0.0
    for i in reversed(range(n)):
        p = chain.platforms[i]
        tau, normal = _frames(theta[i])
        A = origin[i] + p.com * tau
        C = origin[i] + p.wheel * tau
        aA = acc[i] + p.com * (alpha[i][:, None] * normal - rate[i][:, None] ** 2 * tau)
        vC = velocity[i] + p.wheel * rate[i][:, None] * normal
        k = p.kappa / p.wheel_radius**2
        wheel = run[f"lambda{i + 1}"][:, None] * normal \
            - 2 * k * np.einsum("ij,ij->i", vC, tau)[:, None] * tau
        F_ahead = p.mass * aA - wheel + F_behind  # force of platform i - 1 on platform i
        torque_ahead = run[f"torque{i}"] if i > 0 else np.zeros_like(torque_behind)
        spin = p.inertia * alpha[i]
        for r, rotor in enumerate(chain.rotors, start=1):
            if rotor.platform == i + 1:
                spin = spin + rotor.inertia * ddq[:, 2 + n + r - 1]  # J_r chi''
        moment = _cross(C - A, wheel) - 2 * k * p.track**2 * rate[i] + torque_ahead \
            - torque_behind - _cross(origin[i] + p.rear * tau - A, F_behind) \
            if i < n - 1 else _cross(C - A, wheel) - 2 * k * p.track**2 * rate[i] + torque_ahead
        if i > 0:
            moment = moment + _cross(origin[i] + p.front * tau - A, F_ahead)
        scale = np.max(np.abs(spin)) + np.max(np.abs(_cross(C - A, wheel)))
        worst = max(worst, float(np.max(np.abs(spin - moment)) / scale))
        F_behind, torque_behind = F_ahead, run[f"torque{i}"] if i > 0 else None
    # platform 1 has no joint ahead: the force left over must vanish
    force_scale = max(p.mass for p in chain.platforms) * np.max(np.abs(np.concatenate(acc)))
    assert np.max(np.abs(F_behind)) < 1e-9 * force_scale
    assert worst < 1e-9


def test_the_derived_structure_matches_complex_step_derivatives_of_the_positions():
    # T, the constraints and R are evaluated from the positions alone, differentiated by
    # complex steps (exact to rounding); M by polarisation of T, h by central differences
    chain = _chain(3, ("prescribed", "passive"), rotor=True)
    model = ChainModel(chain)
    rng = np.random.default_rng(19)
    n = model.size
    q, dq = rng.normal(size=n), rng.normal(size=n)

    def points(qq):
        theta = qq[2] + np.concatenate([[0.0], np.cumsum(qq[3:2 + chain.n_platforms])])
        tau = np.stack([np.cos(theta), np.sin(theta)], -1)
        origin = [qq[0:2]]
        for i in range(1, chain.n_platforms):
            origin.append(origin[-1] + chain.platforms[i - 1].rear * tau[i - 1]
                          - chain.platforms[i].front * tau[i])
        return theta, tau, origin

    def velocities(qq, vv):
        eps = 1e-30
        theta, tau, origin = points(qq + 1j * eps * vv)
        return theta, tau, origin, eps

    def kinetic(qq, vv):
        theta, tau, origin, eps = velocities(qq, vv)
        total = 0.0
        for i, p in enumerate(chain.platforms):
            vA = np.imag(origin[i] + p.com * tau[i]) / eps
            w = np.imag(theta[i]) / eps
            total += 0.5 * p.mass * vA @ vA + 0.5 * p.inertia * w**2
        w = np.imag(theta[0]) / eps
        J, dchi = chain.rotors[0].inertia, vv[n - 1]
        return total + J * w * dchi + 0.5 * J * dchi**2

    def constraint_values(qq, vv):
        theta, tau, origin, eps = velocities(qq, vv)
        real_theta = np.real(theta)
        out = []
        for i, p in enumerate(chain.platforms):
            vC = np.imag(origin[i] + p.wheel * tau[i]) / eps
            out.append(-np.sin(real_theta[i]) * vC[0] + np.cos(real_theta[i]) * vC[1])
        return np.array(out)

    eye = np.eye(n)
    M = np.array([[kinetic(q, eye[a] + eye[b]) - kinetic(q, eye[a]) - kinetic(q, eye[b])
                   for b in range(n)] for a in range(n)])
    A = np.array([constraint_values(q, eye[b]) for b in range(n)]).T
    step = 1e-5

    def momentum(qq):
        return np.array([kinetic(qq, dq + eye[a]) - kinetic(qq, dq) - kinetic(qq, eye[a])
                         for a in range(n)])

    dT_dq = np.array([(kinetic(q + step * eye[a], dq) - kinetic(q - step * eye[a], dq))
                      / (2 * step) for a in range(n)])
    dp = (momentum(q + step * dq) - momentum(q - step * dq)) / (2 * step)
    h = dp - dT_dq
    a_bias = (constraint_values(q + step * dq, dq) - constraint_values(q - step * dq, dq)) \
        / (2 * step)
    M_code, h_code, a_code, D_code = model._dynamics(q, dq)
    assert np.allclose(M_code, M, rtol=1e-12, atol=1e-12)
    assert np.allclose(model.constraint_rows(q), A, rtol=1e-12, atol=1e-12)
    assert np.allclose(h_code, h, rtol=1e-7, atol=1e-7)
    assert np.allclose(a_code, a_bias, rtol=1e-7, atol=1e-7)
    # the Rayleigh function: sum k ((tau . v_C)^2 + b^2 theta'^2) = dq^T D dq / 2
    theta, tau, origin, eps = velocities(q, dq)
    R = 0.0
    for i, p in enumerate(chain.platforms):
        vC = np.imag(origin[i] + p.wheel * tau[i]) / eps
        w = np.imag(theta[i]) / eps
        R += p.friction * ((np.real(tau[i]) @ vC) ** 2 + p.track**2 * w**2)
    assert dq @ D_code @ dq / 2 == pytest.approx(R, rel=1e-12)
    assert parameter_vector(chain).size == 8 * 3 + 1
