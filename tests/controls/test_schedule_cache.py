"""The schedule's cached segment starts, and its evaluation of only the running segments."""

from __future__ import annotations

import numpy as np
import pytest

from rollerracer.controls import Harmonic, Hold, Schedule, Segment


def _schedule() -> Schedule:
    return Schedule((Segment(Harmonic(alpha=0.3, Omega=2.0, beta=0.1), periods=2),
                     Segment(Hold(0.2), duration=3.0),
                     Segment(Harmonic(alpha=0.2, Omega=4.0), periods=3)), blend=0.5)


def test_starts_are_the_cumulative_lengths_and_read_only():
    s = _schedule()
    T1, T3 = 2 * np.pi / 2.0, 2 * np.pi / 4.0
    np.testing.assert_allclose(s.starts, [0.0, 2 * T1, 2 * T1 + 3.0])
    assert s.duration == pytest.approx(2 * T1 + 3.0 + 3 * T3)
    with pytest.raises(ValueError):
        s.starts[0] = 1.0


def test_times_inside_one_segment_past_its_blend_are_that_gait_at_its_local_time():
    """Away from the blends a schedule is its segment's gait at t - start (the definition),
    evaluated here directly on the gaits; scalar and array calls agree."""
    s = _schedule()
    starts = s.starts
    for k, segment in enumerate(s.segments):
        local = np.linspace(0.6 if k else 0.0, segment.length - 0.01, 7)
        t = starts[k] + local
        for name in ("phi", "dphi", "ddphi"):
            expected = getattr(segment.control, name)(local)
            np.testing.assert_allclose(getattr(s, name)(t), expected, atol=1e-14)
            assert float(getattr(s, name)(t[3])) == pytest.approx(float(expected[3]), abs=1e-14)
