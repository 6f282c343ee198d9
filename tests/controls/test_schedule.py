"""Schedules: the segments run as given, the blends keep φ, φ', φ'' continuous, bounds hold."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rollerracer import InvalidParameterError
from rollerracer.controls import Fourier, Harmonic, Hold, Schedule, Segment, control_from_mapping

GAIT = Harmonic(alpha=0.3, Omega=1.0)
SCHEDULE = Schedule((
    Segment(GAIT, periods=2),
    Segment(Hold(0.1), duration=3.0),
    Segment(Fourier(Omega=2.0, a0=-0.1, cos=(0.1,), sin=(0.2, 0.05)), periods=3),
))  # fmt: skip


def test_each_segment_runs_its_own_gait_from_its_own_phase_zero():
    starts = SCHEDULE.starts
    assert starts.tolist() == pytest.approx([0.0, 4 * math.pi, 4 * math.pi + 3.0])
    # away from the blends (the first half period of each later segment) the gait is exact
    t = np.linspace(0.0, starts[1], 50)
    assert np.array_equal(SCHEDULE.phi(t), GAIT.phi(t))
    # the blend into the hold lasts half its nominal period (0.5), shorter than its duration
    hold = np.linspace(starts[1] + 0.5, starts[2], 20)
    assert np.allclose(SCHEDULE.phi(hold), 0.1)
    last = SCHEDULE.segments[2].control
    late = np.linspace(starts[2] + last.period / 2, starts[2] + 10 * last.period, 40)
    assert np.allclose(SCHEDULE.phi(late), last.phi(late - starts[2]), atol=1e-14)


@pytest.mark.parametrize("k", [1, 2])
def test_phi_and_its_first_two_derivatives_are_continuous_across_a_blend(k):
    """At both ends of a blend the one-sided values agree to rounding: C² joins."""
    tk = SCHEDULE.starts[k]
    tau = SCHEDULE._blend_of(k)
    for edge in (tk, tk + tau):
        for f in (SCHEDULE.phi, SCHEDULE.dphi, SCHEDULE.ddphi):
            left, right = f(np.array([edge - 1e-9, edge + 1e-9]))
            assert abs(left - right) < 1e-6


def test_derivatives_are_the_derivatives_of_phi():
    """dphi, ddphi against a fourth-order central difference of phi and dphi everywhere
    (blends included): an independent check of the blend's product rule."""
    t = np.linspace(0.05, SCHEDULE.duration + 5, 4001)
    h = 1e-3

    def diff(f):
        return (-f(t + 2 * h) + 8 * f(t + h) - 8 * f(t - h) + f(t - 2 * h)) / (12 * h)

    # the joins are C2 (the third derivative jumps at the ends of a blend): there the stencil
    # is only first order; elsewhere it is fourth order, its error ~ h^4 f^(5) / 30
    edges = np.concatenate([[SCHEDULE.starts[k], SCHEDULE.starts[k] + SCHEDULE._blend_of(k)]
                            for k in (1, 2)])  # fmt: skip
    smooth = np.min(np.abs(t[:, None] - edges[None, :]), axis=1) > 3 * h
    err1 = np.abs(diff(SCHEDULE.phi) - SCHEDULE.dphi(t))
    err2 = np.abs(diff(SCHEDULE.dphi) - SCHEDULE.ddphi(t))
    assert err1[smooth].max() < 1e-8 and err2[smooth].max() < 1e-7
    assert err1.max() < 1e-5 and err2.max() < 1e-2


def test_bounds_enclose_the_values():
    t = np.linspace(0.0, SCHEDULE.duration + 10, 200_001)
    lo, hi = SCHEDULE.phi_bounds()
    phi = SCHEDULE.phi(t)
    assert lo <= phi.min() and phi.max() <= hi
    assert np.abs(SCHEDULE.dphi(t)).max() <= SCHEDULE.dphi_bound()
    assert np.abs(SCHEDULE.ddphi(t)).max() <= SCHEDULE.ddphi_bound()


def test_table_round_trip_and_errors():
    assert control_from_mapping(SCHEDULE.as_dict()) == SCHEDULE
    with pytest.raises(InvalidParameterError, match="exactly one"):
        Segment(GAIT, periods=1, duration=2.0)
    with pytest.raises(InvalidParameterError, match="longer than segment 2"):
        Schedule((Segment(GAIT, periods=1), Segment(Hold(), duration=0.1)), blend=0.5)
    with pytest.raises(InvalidParameterError, match="non-empty"):
        Schedule(())
