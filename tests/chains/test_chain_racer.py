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
from rollerracer.engines.chain import simulate_chain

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

