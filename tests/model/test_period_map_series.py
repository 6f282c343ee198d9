"""The shortcuts of the period map's series evaluation against the plain routes they replace.

The periodic engine evaluates its Chebyshev series several at once (numerics.series_values), builds
several interpolants from shared evaluations (chebyshev_many_on_period, the windows of the
steepest-descent rule) and, at the output samples, uses re-expansions of Ia, Ib, K2 on the
panels of the composite rule (panel_segment_integrals). Each is checked here against numpy's
own one-series route, or against a Gauss-Legendre rule with many more nodes.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.polynomial import Chebyshev

import rollerracer as rr
from rollerracer.engines.oscillatory import _interpolate_many
from rollerracer.model import Model, period_map
from rollerracer.model.period_map import (
    chebyshev_many_on_period,
    chebyshev_on_period,
    phase_limit,
)
from rollerracer.numerics import interpolant as chebyshev_interpolant
from rollerracer.numerics import series_values as chebyshev_values


def _map(name):
    preset = rr.preset(name)
    return period_map(Model(preset.params), preset.control)


@pytest.fixture(scope="module")
def fig5():
    return _map("fig5")


def test_stacked_values_are_those_of_each_series_bitwise(fig5):
    series = (fig5.Ia, fig5.Ib, fig5.K1, fig5.K2, fig5.a, Chebyshev([0.5], [0.0, fig5.period]))
    rng = np.random.default_rng(3)
    for x in (rng.uniform(0.0, fig5.period, (7, 5)),
              rng.uniform(0.0, fig5.period, 40) + 1j * rng.uniform(-0.3, 0.3, 40), 1.25):
        values = chebyshev_values(series, x)
        assert values.shape == (len(series), *np.shape(x))
        for f, v in zip(series, values, strict=True):
            assert np.array_equal(v, f(x))  # numpy's Chebyshev.__call__


def test_shared_interpolation_gives_each_function_its_own_series():
    period = 2 * np.pi

    def funcs(t):
        return (np.sin(t), np.exp(np.cos(3 * t)), 1.0 / (1.3 + np.cos(t)))

    together = chebyshev_many_on_period(funcs, 3, period)
    for k, series in enumerate(together):
        alone = chebyshev_on_period(lambda t, k=k: funcs(t)[k], period)
        assert np.array_equal(series.coef, alone.coef)
    assert len({s.degree() for s in together}) > 1  # the degrees differ: each converged alone


def test_windows_built_together_are_the_windows_built_alone(fig5):
    funcs = (fig5.K1, fig5.K1.deriv(), fig5.Ia)
    domains = np.array([[0.0, 1.5], [1.0, 3.2], [2.5, 6.0]])
    rows = _interpolate_many(lambda t: np.stack([f(t) for f in funcs]), domains, trim=1e-15,
                             degree=16)
    for (lo, hi), row in zip(domains, rows, strict=True):
        for f, series in zip(funcs, row, strict=True):
            alone = chebyshev_interpolant(f, lo, hi, trim=1e-15, degree=16,
                                          max_degree=512, tail_terms=6)
            assert np.array_equal(series.coef, alone.coef)


@pytest.mark.parametrize("name", ["fig5", "fig7", "fig10c"])
@pytest.mark.parametrize("panels", [2, 3, 6, 17])
def test_segments_on_the_panels_agree_with_a_finer_rule(name, panels):
    """Re-expanded Ia, Ib, K2 (or the plain series where that does not pay) against 64 nodes.

    Segments of up to half a panel inside the panels, at speeds whose phase over a panel the
    composite rule allows, with the node counts the engine would give them (the fewest of 8
    ... 24 whose phase limit covers the segment, and at least the panel rule's density); the
    error is relative to int |integrand| over the segment.
    """
    pm = _map(name)
    panels = max(panels, int(pm.panel_count(0.0, 1e-13)))  # the fewest the rule ever uses
    rng = np.random.default_rng(panels)
    n = 400
    h = pm.period / panels
    panel = rng.integers(0, panels, n)
    a = rng.uniform(0.0, 1.0, n)
    b = np.clip(a + rng.uniform(0.0, 0.5, n), 0.0, 1.0)
    lo, hi = h * (panel + a), h * (panel + b)
    r1, r2 = pm.phase_rates()
    u = rng.uniform(-1.0, 1.0, n) * 2 * 15.0 / (h * r1)  # phase of a panel up to 15 rad
    kappa = 0.5 * (np.abs(u) * r1 + r2) * (hi - lo)
    nodes = np.full(n, 24)
    for k in (20, 16, 12, 8):
        fits = (kappa <= phase_limit(1e-13, k)) & (k >= 24 * (hi - lo) / h + 4)
        nodes = np.where(fits, k, nodes)
    fast = pm.panel_segment_integrals(u, lo, hi, panel, panels, nodes)
    fine = pm.segment_integrals(u, lo, hi, nodes=64)
    scale = (np.abs(u) + 1.0) * (hi - lo) * float(np.exp(np.max(np.abs(pm.Ia.coef))))
    assert np.all(np.abs(fast - fine) <= 1e-13 * scale)
    # and with the plain series on the same nodes: the re-expansion changes the values by no
    # more than the tolerance the series were interpolated to (2e-14)
    for k in np.unique(nodes):
        idx = np.flatnonzero(nodes == k)
        plain = pm.segment_integrals(u[idx], lo[idx], hi[idx], nodes=int(k))
        assert np.all(np.abs(fast[idx] - plain) <= 2e-14 * scale[idx])
