"""The racer as a chain of two platforms: the same motion as the racer's own model.

References: ``rr.simulate`` on the racer's own equations (the generated (2.6) of
``symbolic/quasi_velocity.py``, the ``ode`` engine), on the same output times, both at tight
tolerances.  The chain's equations are built by a different route (absolute headings, the
KKT system solved numerically at each step, no reduction to (2.6)), so the agreement checks
both.  For a paper preset the reference runs on the preset's *reduced* parameters, the chain on
a formal physical realisation of them (``analysis.newton.physical_realisation``), so the test
also checks that the chain's physical equations reduce to the paper's.
"""

from __future__ import annotations

import numpy as np
import pytest

import rollerracer as rr
from rollerracer.analysis.newton import physical_realisation
from rollerracer.chain import Chain
from rollerracer.controls import Harmonic
from rollerracer.engines.chain import simulate_chain
from rollerracer.errors import SingularControlError
from rollerracer.model.chain import ChainModel
from rollerracer.model.hinge import Hinge
from rollerracer.model.model import Model

TIGHT = dict(rtol=1e-12, atol=1e-12)

#: chain column, racer column, sign (the chain's lambda_i is the force along n_i; the racer's
#: lambda2 is the force along -n2)
PAIRS = (("v1", "v1", 1), ("omega", "omega", 1), ("x", "x", 1), ("y", "y", 1),
         ("psi", "psi", 1), ("lambda1", "lambda1", 1), ("lambda2", "lambda2", -1))


def _worst(run, ref, pairs=PAIRS):
    return {name: float(np.max(np.abs(run[name] - sign * ref[other]))
                        / np.max(np.abs(ref[other])))
            for name, other, sign in pairs}


def test_toy_as_a_chain_is_the_racer():
    s = rr.preset("toy").scenario.replace(t_end=6.0)
    t = np.linspace(0.0, 6.0, 121)
    chain = Chain.from_physical(s.vehicle, s.control)
    run = simulate_chain(chain, 6.0, t_eval=t, **TIGHT)
    ref = rr.simulate(s, engine="ode", t_eval=t, **TIGHT)
    worst = _worst(run, ref, PAIRS + (("torque1", "torque", 1),
                                      ("kinetic_energy", "kinetic_energy", 1)))
    assert max(worst.values()) < 1e-10, worst
    assert np.max(np.abs(run["phi1"] - s.control.phi(t))) == 0.0  # prescribed, not integrated


@pytest.mark.parametrize("name", ["fig3", "fig10a"])
def test_a_formal_realisation_of_a_paper_preset_is_the_racer(name):
    # fig3: frictionless; fig10a: viscous friction k1 = k2 = 0.1 with half-tracks, so the
    # chain's Rayleigh function (kappa / h^2 per pair) is checked against (2.2)
    s = rr.preset(name).scenario
    t_end = 3 * float(s.control.period)
    s = s.replace(t_end=t_end, state=s.state.replace(v1=0.4))
    t = np.linspace(0.0, t_end, 91)
    physical = physical_realisation(s.params, allow_formal=True)
    run = simulate_chain(Chain.from_physical(physical, s.control), t_end, v1=0.4, t_eval=t,
                         **TIGHT)
    ref = rr.simulate(s, engine="ode", t_eval=t, **TIGHT)
    worst = _worst(run, ref)
    assert max(worst.values()) < 1e-10, worst
    # with friction the balance holds with the dissipation: T - T0 = work - dissipated
    assert np.max(np.abs(run.energy_residual)) < 1e-9 * np.max(run["kinetic_energy"])
    if name == "fig10a":
        assert run["dissipated"][-1] > 1e-3



@pytest.mark.parametrize("name", ["toy", "fig10a"])
def test_pointwise_the_chain_equations_are_the_reduced_equation(name):
    # at random states (phi, phi', phi'', v1, psi) the chain's v1', lambda1, lambda2 and hinge
    # torque equal the racer's generated (2.6), its multipliers and Hinge.torque, evaluated on
    # the reduced parameters: the N = 2 equations reduce to (2.6), friction included
    s = rr.preset(name).scenario
    physical = s.vehicle if name == "toy" else physical_realisation(s.params,
                                                                    allow_formal=True)
    if name == "toy":  # give toy viscous friction too
        physical = rr.PhysicalParams(**{**physical.as_dict(), "kappa1": 0.02, "kappa2": 0.01})
    racer = Model(physical.reduced())
    model = ChainModel(Chain.from_physical(physical, s.control))
    rng = np.random.default_rng(2)
    for _ in range(20):
        phi, dphi, ddphi, v1, psi = rng.uniform(-1, 1, 5) * (1.0, 2.0, 3.0, 1.5, 3.0)
        q = np.array([0.3, -0.2, psi, phi])
        dq = model.velocity(0.0, q, np.array([v1]), rates=np.array([dphi]))
        e = model.accelerations(0.0, q, dq, ddprescribed=np.array([ddphi]))
        dv1 = model.free_accelerations(q, dq, e.ddq)[0]
        lam1, lam2 = racer.multipliers(phi, dphi, ddphi, v1)
        scale = 1.0 + abs(lam1) + abs(lam2)
        assert dv1 == pytest.approx(float(racer.dv1(phi, dphi, ddphi, v1)), rel=1e-11, abs=1e-12)
        assert e.lambdas[0] == pytest.approx(float(lam1), abs=1e-11 * scale)
        assert e.lambdas[1] == pytest.approx(-float(lam2), abs=1e-11 * scale)
        torque = float(Hinge(racer).torque(phi, dphi, ddphi, v1))
        assert e.mu[0] == pytest.approx(torque, abs=1e-11 * (1.0 + abs(torque)))


def test_the_racers_singular_angle_is_the_chains_singular_shape():
    # S1 = c1 cos(phi) + c2 vanishes at cos(phi) = -c2/c1 (toy: phi = 1.9106...): the racer
    # refuses a gait through it, and the chain's velocity system is singular exactly there
    s = rr.preset("toy").scenario
    p = s.vehicle
    through = Harmonic(alpha=2.0, Omega=1.0)
    with pytest.raises(SingularControlError):
        rr.simulate(s.replace(control=through, t_end=5.0), engine="ode")
    with pytest.raises(SingularControlError, match="singular shape"):
        simulate_chain(Chain.from_physical(p, through), 5.0)
    model = ChainModel(Chain.from_physical(p, s.control))
    root = np.arccos(-p.c2 / p.c1)
    assert model.singularity_ratio(np.array([0.0, 0.0, 0.7, root])) < 1e-15
    assert model.singularity_ratio(np.array([0.0, 0.0, 0.7, root - 0.05])) > 1e-3
