"""An extreme control frequency is refused by the grid engine with the period rule of
Model.check_control, before any overflow (it printed RuntimeWarnings from numpy and the FFT,
e.g. through `rollerracer optimize --preset fig9 --set Omega=1e300`)."""

from __future__ import annotations

import warnings

import pytest

import rollerracer as rr
from rollerracer.analysis.grid import grid_quantities
from rollerracer.control import Fourier, Harmonic
from rollerracer.errors import InvalidParameterError

FIG9 = rr.preset("fig9")


@pytest.mark.parametrize("Omega", [1e300, 1e-300])
def test_per_point_fourier_controls_refuse_the_frequency_without_a_warning(Omega):
    base = FIG9.params.replace(k1=0.0, k2=0.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(InvalidParameterError, match="period of the control must lie in"):
            grid_quantities({"a0": [0.0, 0.1], "sin1": [0.5, 0.5]}, Fourier(Omega=Omega),
                            ("gain",), base=base)


def test_a_shared_control_refuses_the_frequency_without_a_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(InvalidParameterError, match=r"got 6\.28.*e-300"):
            grid_quantities({"J1": [10.0, 20.0]}, Harmonic(alpha=0.3, Omega=1e300, beta=0.2),
                            ("gain",), base=FIG9.params)


def test_the_largest_admitted_frequency_still_computes():
    # T = 2 pi / Omega = 1e-99 is inside [1e-100, 1e100]: computed, finite or flagged
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        res = grid_quantities({"J1": [10.0]}, Harmonic(alpha=0.3, Omega=6.28e99, beta=0.2),
                              ("gain",), base=FIG9.params)
    assert res.gain.shape == (1,)
