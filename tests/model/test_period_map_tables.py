"""The period map's tables are bounded: filled past the bound, they keep PANEL_TABLES panel
counts, and every value is still that of a fresh map (computed anew after an eviction)."""

from __future__ import annotations

import numpy as np

import rollerracer as rr
from rollerracer.model import Model, period_map
from rollerracer.model.period_map import PANEL_TABLES, TOLERANCE_TABLES

FIG5 = rr.preset("fig5")


def _map():
    return period_map(Model(FIG5.params), FIG5.control)


def test_panel_tables_stay_within_their_bound_and_right():
    pm = _map()
    bound = PANEL_TABLES
    counts = range(1, bound + 21)
    u = np.array([0.3, -2.0])
    first = {p: pm.panel_integrals(u, p) for p in counts}
    assert len(pm._tables.panels) == bound
    assert 1 not in pm._tables.panels and counts[-1] in pm._tables.panels
    # an evicted count is recomputed to the same values, a kept one is reused
    again = pm.panel_integrals(u, 1)
    assert np.array_equal(again, first[1])
    assert len(pm._tables.panels) == bound
    # and all of them agree with a map that never evicted anything (the sum over the panels
    # is W(u; 0, T) whatever the panel count, to the rule's accuracy: an independent check)
    fresh = _map()
    for p in (1, 17, counts[-1]):
        assert np.array_equal(first[p], fresh.panel_integrals(u, p))
    reference = fresh.displacement(u, nodes=400) + FIG5.params.c1 * (
        np.exp(1j * (u * fresh.K1(fresh.period) + fresh.K2(fresh.period))) - 1.0)
    for p in (40, counts[-1]):
        np.testing.assert_allclose(first[p].sum(axis=1), reference, rtol=0, atol=1e-12)


def test_local_series_and_tolerance_tables_are_bounded_too():
    pm = _map()
    for p in range(1, PANEL_TABLES + 5):
        pm._local_series(p)
    assert len(pm._tables.local) == PANEL_TABLES
    for k in range(TOLERANCE_TABLES + 4):
        pm.panel_count(1.0, tol=10.0 ** (-6 - 0.25 * k))
    assert len(pm._tables.min_panels) == TOLERANCE_TABLES
