"""The kinematic three-link snake (two prescribed joints): the motion follows the shape.

References: the same chain integrated by the full equations with multipliers (positions and
velocities as the state, accelerations from the KKT system of M, the wheel constraints and
the prescribed joints: an independent route to the same motion, which uses the dynamics
where the kinematic route uses only the constraints); the singular line phi1 = phi2 of the
equal-link snake with wheels at the link centres (the three axle lines meet or are parallel
there: worked out by hand from the geometry, see the test).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from rollerracer.chain import Chain, Joint, Platform
from rollerracer.controls import Fourier, Harmonic
from rollerracer.engines.chain import simulate_chain
from rollerracer.errors import InvalidParameterError, SingularControlError
from rollerracer.model.chain import ChainModel


def snake(first, second, length=1.0) -> Chain:
    """Three equal links of ``length``, wheels and centres of mass at the link centres; the
    origin of each link at its centre."""
    half = length / 2
    links = [Platform(1.0, 0.1, wheel=0.0, com=0.0, rear=-half),
             Platform(1.0, 0.1, front=half, wheel=0.0, com=0.0, rear=-half),
             Platform(1.0, 0.1, front=half, wheel=0.0, com=0.0)]
    return Chain(links, [Joint("prescribed", first), Joint("prescribed", second)])


#: a gait circling (0.8, -0.8) with radius 0.5 in the shape plane: off the line phi1 = phi2
GAIT = (Fourier(Omega=1.0, a0=0.8, cos=(0.5,)), Harmonic(alpha=0.5, Omega=1.0, beta=-0.8))


def test_the_snake_is_kinematic_and_its_singular_line_is_refused_before_the_run():
    assert snake(*GAIT).freedom.kinematic
    # straight shape on the singular line phi1 = phi2 (the gait crosses it at t = 0)
    crossing = snake(Harmonic(alpha=0.5, Omega=1.0), Harmonic(alpha=0.3, Omega=1.0))
    with pytest.raises(SingularControlError, match="singular shape at t = 0 "):
        simulate_chain(crossing, 2 * math.pi)
    with pytest.raises(InvalidParameterError, match="v1_0 = 1.0 is not free"):
        simulate_chain(snake(*GAIT), 1.0, v1=1.0)


def test_the_singularity_ratio_vanishes_exactly_on_the_line_phi1_equal_phi2():
    # equal links with the wheels at their centres: on phi1 = phi2 = a the axle lines of the
    # outer links meet the middle one's at one point, or are parallel to it (a = 0): the
    # constraints do not fix the motion of the body
    model = ChainModel(snake(*GAIT))
    for a in (0.0, 0.3, -0.7):
        assert model.singularity_ratio(np.array([0, 0, 0.4, a, a])) < 1e-12
    assert model.singularity_ratio(np.array([0, 0, 0.4, 0.3, -0.3])) > 1e-2


def _full_route(chain, period, q0):
    """One period by the full equations: state (x, y, theta1, x', y', theta1')."""
    model = ChainModel(chain)

    def rhs(t, state):
        s, ds, _ = model.prescribed_values(t)
        q = np.concatenate([state[:3], s])
        dq = np.concatenate([state[3:], ds])
        return np.concatenate([state[3:], model.accelerations(t, q, dq).ddq[:3]])

    q = np.concatenate([q0, model.prescribed_values(0.0)[0]])
    dq0 = model.velocity(0.0, q, np.zeros(0))
    solution = solve_ivp(rhs, (0.0, period), np.concatenate([q0, dq0[:3]]), method="DOP853",
                         rtol=1e-12, atol=1e-13)
    return solution.y[:3, -1]


def test_the_displacement_per_cycle_agrees_with_the_full_equations():
    chain = snake(*GAIT)
    period = 2 * math.pi
    run = simulate_chain(chain, period, samples=3, rtol=1e-12, atol=1e-13)
    kinematic = np.array([run["x"][-1], run["y"][-1], run["psi"][-1]])
    full = _full_route(chain, period, np.zeros(3))
    assert np.linalg.norm(kinematic) > 1e-2  # the gait does move the snake
    assert np.max(np.abs(kinematic - full)) < 1e-10 * np.linalg.norm(kinematic)
    # a kinematic chain moves as far per cycle whatever its masses: scale them all
    heavy = Chain([Platform(5.0 * p.mass, 2.0 * p.inertia, wheel=p.wheel, com=p.com,
                            front=p.front, rear=p.rear) for p in chain.platforms], chain.joints)
    again = simulate_chain(heavy, period, samples=3, rtol=1e-12, atol=1e-13)
    assert again["x"][-1] == pytest.approx(run["x"][-1], rel=1e-10)


def test_the_body_velocity_is_minus_the_connection_times_the_shape_rates():
    chain = snake(*GAIT)
    model = ChainModel(chain)
    run = simulate_chain(chain, 2.0, samples=9)
    for k in range(9):
        A = model.local_connection([run["phi1"][k], run["phi2"][k]])
        body = -A @ np.array([run["dphi1"][k], run["dphi2"][k]])
        assert body == pytest.approx([run["v1"][k], run["v2"][k], run["omega"][k]],
                                     rel=1e-10, abs=1e-12)
    with pytest.raises(InvalidParameterError, match="local connection belongs"):
        ChainModel(Chain(chain.platforms, (chain.joints[0], Joint("passive")))
                   ).local_connection([0.1, 0.2])
