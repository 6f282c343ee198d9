"""Positions of the racer's points from (x, y, psi, phi)."""

from __future__ import annotations

import math

import numpy as np

from rollerracer.geometry import points


def test_straight_configuration():
    # psi = phi = 0: both platforms along +x, C1 ahead of P and C2 behind it.
    p = points(1.0, 2.0, 0.0, 0.0, c1=2.0, c2=3.0, b1=0.5, b2=0.25, a1=0.5, a2=1.0)
    np.testing.assert_allclose(p.P, [[1, 2]])
    np.testing.assert_allclose(p.C1, [[3, 2]])
    np.testing.assert_allclose(p.C2, [[-2, 2]])
    np.testing.assert_allclose(p.R11, [[3, 2.5]])
    np.testing.assert_allclose(p.R12, [[3, 1.5]])
    np.testing.assert_allclose(p.R21, [[-2, 2.25]])
    np.testing.assert_allclose(p.R22, [[-2, 1.75]])
    np.testing.assert_allclose(p.A1, [[3.5, 2]])  # P + (c1 + a1) tau1
    np.testing.assert_allclose(p.A2, [[-1, 2]])  # P - (c2 - a2) tau2


def test_turned_configuration():
    # psi = pi/2 (tau1 = (0, 1)), phi = pi/2 (tau2 = (-1, 0), n2 = (0, -1)).
    p = points(0.0, 0.0, math.pi / 2, math.pi / 2, c1=1.0, c2=2.0, b1=0.5, b2=0.5)
    np.testing.assert_allclose(p.C1, [[0, 1]], atol=1e-15)
    np.testing.assert_allclose(p.C2, [[2, 0]], atol=1e-15)
    np.testing.assert_allclose(p.R11, [[-0.5, 1]], atol=1e-15)  # C1 + b1 n1, n1 = (-1, 0)
    np.testing.assert_allclose(p.R21, [[2, -0.5]], atol=1e-15)
    assert p.A1 is None and p.A2 is None


def test_invariants_along_arrays():
    rng = np.random.default_rng(0)
    n = 50
    x, y, psi, phi = (rng.uniform(-5, 5, n) for _ in range(4))
    c1, c2, b1, b2, a1, a2 = 1.3, 0.7, 0.4, 0.6, 0.2, -0.3
    p = points(x, y, psi, phi, c1, c2, b1, b2, a1, a2)
    assert p.P.shape == p.R22.shape == (n, 2)
    norm = lambda v: np.linalg.norm(v, axis=1)  # noqa: E731
    np.testing.assert_allclose(norm(p.C1 - p.P), c1)
    np.testing.assert_allclose(norm(p.C2 - p.P), c2)
    np.testing.assert_allclose(norm(p.R11 - p.R12), 2 * b1)
    np.testing.assert_allclose(norm(p.R21 - p.R22), 2 * b2)
    np.testing.assert_allclose((p.R11 + p.R12) / 2, p.C1)
    np.testing.assert_allclose(norm(p.A1 - p.C1), abs(a1))
    # the axle of pair 1 is perpendicular to the platform axis P -> C1
    np.testing.assert_allclose(np.sum((p.R11 - p.R12) * (p.C1 - p.P), axis=1), 0, atol=1e-12)
    # the angle between the platform axes is phi: (C1 - P) . (P - C2) = c1 c2 cos(phi)
    np.testing.assert_allclose(np.sum((p.C1 - p.P) * (p.P - p.C2), axis=1), c1 * c2 * np.cos(phi))
