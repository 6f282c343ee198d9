"""The racer with a rotor: frozen hinge (an exact solution) and a free hinge (energy).

Exact solution (worked out by hand): with the hinge held at phi0 the racer is one rigid body
on two knife edges; the point Z where the two axle lines meet has zero velocity, so the body
only turns about Z, fixed in the plane.  The wheel reactions act along the axles, through Z,
so the angular momentum about Z, L = I_Z theta' + J chi' (I_Z the whole body's moment about
Z, rotor included), is conserved: starting with the body at rest and the rotor at the rate
chi'(0), theta(t) - theta(0) = J (chi'(0) t - chi(t) + chi(0)) / I_Z.
"""

from __future__ import annotations

import numpy as np

import rollerracer as rr
from rollerracer.chain import Chain, Joint, Rotor
from rollerracer.controls import Harmonic, HarmonicTorque, Hold
from rollerracer.engines.chain import simulate_chain

TIGHT = dict(rtol=1e-12, atol=1e-13)


def _racer(hinge: Joint, rotor: Rotor) -> Chain:
    s = rr.preset("toy").scenario
    base = Chain.from_physical(s.vehicle, Hold(0.0))
    return Chain(base.platforms, (hinge,), (rotor,))


def test_with_the_hinge_frozen_the_racer_turns_about_a_fixed_centre():
    phi0 = 0.4
    chi = Harmonic(alpha=2.0, Omega=3.0)
    chain = _racer(Joint("prescribed", Hold(phi0)), Rotor(1, 0.1, chi))
    run = simulate_chain(chain, 4.0, samples=81, **TIGHT)
    one, two = chain.platforms
    # Z in the frame of platform 1 (hinge P at the origin): on the axle of pair 1, x = c1;
    # on the axle of pair 2, through C2 = -c2 tau2 along n2
    c1, c2 = one.wheel, -two.wheel
    tau2 = np.array([np.cos(phi0), np.sin(phi0)])
    n2 = np.array([-np.sin(phi0), np.cos(phi0)])
    s = (c1 + c2 * tau2[0]) / n2[0]
    Z = -c2 * tau2 + s * n2
    assert abs(Z[0] - c1) < 1e-15
    # Z in the plane along the run
    psi = run["psi"]
    Zx = run["x"] + Z[0] * np.cos(psi) - Z[1] * np.sin(psi)
    Zy = run["y"] + Z[0] * np.sin(psi) + Z[1] * np.cos(psi)
    assert np.ptp(psi) > 0.01  # it does turn
    assert np.max(np.abs(Zx - Zx[0])) < 1e-11 and np.max(np.abs(Zy - Zy[0])) < 1e-11
    # the moment of inertia about Z of both platforms (rotor included in platform 1)
    A1 = np.array([one.com, 0.0])
    A2 = two.com * tau2
    I_Z = one.inertia + one.mass * np.sum((A1 - Z) ** 2) + two.inertia \
        + two.mass * np.sum((A2 - Z) ** 2)
    t = run["t"]
    expected = 0.1 * (chi.dphi(0.0) * t - chi.phi(t) + chi.phi(0.0)) / I_Z
    assert np.max(np.abs(psi - expected)) < 1e-10 * np.max(np.abs(expected))


def test_the_free_hinge_racer_driven_by_the_rotor_balances_its_energy():
    chain = _racer(Joint("passive", stiffness=4.0, damping=0.3),
                   Rotor(2, 0.01, HarmonicTorque(amplitude=0.2, Omega=4.0)))
    run = simulate_chain(chain, 5.0, samples=101, phi={1: 0.1}, **TIGHT)
    scale = np.max(run["kinetic_energy"] + run["potential_energy"])
    assert np.max(np.abs(run.energy_residual)) < 1e-9 * scale
    assert run["work"][-1] > 0 and run["dissipated"][-1] > 0
    assert np.max(np.abs(run["x"])) + np.max(np.abs(run["y"])) > 1e-4  # it moves
