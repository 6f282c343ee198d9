"""The geometry of a kinematic chain (issue 19): the connection, its curvature and the
displacement per cycle, and the ``geometry`` command.

References: the model's local connection (its own solve of the wheel constraints) at single
points; the se(2) bracket against the commutator of the matrices written here; the exact
displacement per cycle from the chain's run, which the curvature's area integral must
approach as a second-order estimate (its relative error halving with the gait's radius); the
area of a circle, pi r^2.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from cli_helpers import assert_one_line_error, run

import rollerracer as rr
from rollerracer.analysis import chain_geometry as geo
from rollerracer.chain import Chain, Joint, Platform
from rollerracer.controls import Fourier, Harmonic
from rollerracer.errors import InvalidParameterError
from rollerracer.model.chain import ChainModel


def snake(radius: float) -> Chain:
    """snake3's links with a circular gait of ``radius`` about (0.8, -0.8)."""
    half = 0.15
    links = [Platform(0.5, 0.00375, wheel=0.0, com=0.0, rear=-half),
             Platform(0.5, 0.00375, front=half, wheel=0.0, com=0.0, rear=-half),
             Platform(0.5, 0.00375, front=half, wheel=0.0, com=0.0)]
    return Chain(links, [Joint("prescribed", Fourier(Omega=1.0, a0=0.8, cos=(radius,))),
                         Joint("prescribed", Harmonic(alpha=radius, Omega=1.0, beta=-0.8))])


def _matrix(v):
    return np.array([[0.0, -v[2], v[0]], [v[2], 0.0, v[1]], [0.0, 0.0, 0.0]])


def test_the_connection_grid_is_the_models_local_connection():
    chain = rr.preset("snake3").scenario.chain
    model = ChainModel(chain)
    a, b = np.meshgrid([0.4, 0.9, 1.2], [-1.1, -0.6], indexing="ij")
    grid = geo.connection(chain, a, b)
    for index in np.ndindex(a.shape):
        np.testing.assert_array_equal(grid[index],
                                      model.local_connection([a[index], b[index]]))
    # on the singular line phi1 = phi2 the constraints degenerate: NaN, not a number
    assert np.all(np.isnan(geo.connection(chain, 0.3, 0.3)))


def test_the_bracket_is_the_commutator_of_se2():
    rng = np.random.default_rng(7)
    for _ in range(5):
        u, w = rng.normal(size=3), rng.normal(size=3)
        m = _matrix(u) @ _matrix(w) - _matrix(w) @ _matrix(u)
        np.testing.assert_allclose(geo._bracket(u, w), [m[0, 2], m[1, 2], m[1, 0]],
                                   atol=1e-15)


def test_the_area_integral_is_the_second_order_displacement_per_cycle():
    errors = []
    for radius in (0.1, 0.05, 0.025):
        result = geo.gait_displacement(snake(radius), samples=64, radial=12)
        assert math.isclose(result.area, math.pi * radius**2, rel_tol=1e-10)
        exact, estimate = np.array(result.exact), np.array(result.area_integral)
        errors.append(np.max(np.abs(exact - estimate)) / np.max(np.abs(exact)))
    # the error of a second-order estimate is third order: relative error ~ radius
    assert errors[-1] < 0.03
    for coarse, fine in zip(errors, errors[1:], strict=False):
        assert 1.7 < coarse / fine < 2.3, errors


def test_geometry_refuses_a_chain_that_is_not_kinematic():
    with pytest.raises(InvalidParameterError, match="kinematic chain"):
        geo.connection(rr.preset("trailer3").scenario.chain, 0.1, 0.2)


def test_the_geometry_command(capsys, tmp_path):
    out = tmp_path / "geo"
    code, stdout, _ = run(capsys, "geometry", "--preset", "snake3", "--grid", 9, "--out", out)
    assert code == 0 and "area integral" in stdout
    for name in ("connection.png", "height_functions.png"):
        assert (out / name).read_bytes()[:4] == b"\x89PNG"
    data = json.loads((out / "displacement.json").read_text(encoding="utf-8"))
    again = geo.gait_displacement(rr.preset("snake3").scenario.chain)
    assert data["exact"] == list(again.exact) and data["joints"] == [1, 2]
    code, _, err = run(capsys, "geometry", "--preset", "fig3", "--out", out)
    assert_one_line_error(code, err, "needs a kinematic chain")
    code, _, err = run(capsys, "geometry", "--preset", "trailer3", "--out", out)
    assert_one_line_error(code, err, "kinematic chain")
