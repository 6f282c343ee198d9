"""An rtol below solve_ivp's floor (100 eps) is clamped to it and recorded, without SciPy's
"rtol is too small" warning (it leaked from runs asking for more than double precision)."""

from __future__ import annotations

import warnings

import numpy as np

import rollerracer as rr
from rollerracer.engines.ode import check_tolerances

FLOOR = 100 * np.finfo(float).eps  # scipy.integrate._ivp.common.validate_tol's floor


def test_the_floor_is_applied_and_recorded():
    assert check_tolerances(1e-15)[0] == FLOOR
    assert check_tolerances(1e-9)[0] == 1e-9  # above the floor: unchanged


def test_an_ode_run_below_the_floor_warns_nothing_and_records_the_floor():
    p = rr.preset("fig3")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        traj = rr.simulate(p.params, p.control, 2.0, engine="ode", rtol=1e-15)
    assert traj.rtol == FLOOR
