"""The ``turn`` events of a run and the shift of every event by t0."""

from __future__ import annotations

import numpy as np
import pytest

import rollerracer as rr
from rollerracer.analysis.planar import turn_times
from rollerracer.model import Model, period_map


def test_turn_events_agree_with_the_exact_per_period_displacements():
    """The events come from the sampled run (P interpolated at the period starts); the
    reference is the independent route of the period map: the exact displacement of each
    period by quadrature (analysis.planar.turn_times), no integration of the run."""
    scenario = rr.preset("fig4b").scenario
    T = float(scenario.control.period)
    times = np.arange(0.0, scenario.t_end + 1e-9, T / 64)  # the samples hold the period starts
    traj = rr.simulate(scenario, t_eval=times, rtol=1e-11, atol=1e-12)
    recorded = np.array([e.t for e in traj.events if e.kind == "turn"])
    exact = turn_times(period_map(Model(scenario.params), scenario.control), float(times[-1]))
    assert recorded.size == exact.size >= 5
    np.testing.assert_allclose(recorded, exact, rtol=0, atol=1e-6)
    axis = {e.detail["axis"] for e in traj.events if e.kind == "turn"}
    assert len(axis) == 1  # one axis for the whole run


@pytest.mark.parametrize("name", ["fig9", "fig3"])
def test_no_turn_events_where_the_motion_does_not_reverse(name):
    """fig9 has friction (the motion settles on the attractor: no turns are recorded);
    fig3 speeds up along a line without reversing (the recorded list is empty)."""
    traj = rr.simulate(rr.preset(name).scenario)
    assert not [e for e in traj.events if e.kind == "turn"]


def test_events_of_a_run_started_at_t0_are_in_absolute_time():
    """A continued skidding run: its switches lie in its own horizon [t0, t_end], and equal
    the events of the same run started at 0 with the shifted control, plus t0."""
    from rollerracer.controls import shift_control
    from rollerracer.friction import Coulomb

    toy = rr.preset("toy").scenario.replace(floor=Coulomb(0.1, gravity=9.81), t_end=12.0)
    later = toy.replace(t0=3.0, t_end=15.0)
    traj = rr.simulate(later)
    assert traj.events and all(3.0 <= e.t <= 15.0 for e in traj.events)
    local = rr.simulate(toy.replace(control=shift_control(toy.control, 3.0)))
    assert [e.kind for e in traj.events] == [e.kind for e in local.events]
    np.testing.assert_allclose([e.t for e in traj.events], [e.t + 3.0 for e in local.events],
                               rtol=1e-12)


def test_a_horizon_of_more_periods_than_samples_records_no_turns():
    """Found by the thorough CLI fuzz: t_end = 1e300 on a still gait (the ODE engine runs it)
    made the period starts an array of 1.6e299 entries (ValueError). Positions a period or
    more apart say nothing of a period's displacement: no turns are recorded."""
    from rollerracer.controls import Harmonic

    p = rr.ReducedParams(J1=1.0, J2=1.0, M=1.0, c1=1.0, c2=0.0, delta=0.0, eps=0.0, k1=0.0,
                         k2=0.0, b1=0.0, b2=0.0)
    traj = rr.simulate(p, Harmonic(alpha=0.0, Omega=1.0, beta=0.0), 1e300, samples=51,
                       engine="ode")
    assert traj.events == ()
    coarse = rr.simulate(rr.preset("fig4b").scenario, samples=11)  # 11 samples, ~70 periods
    assert not [e for e in coarse.events if e.kind == "turn"]
