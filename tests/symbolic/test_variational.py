"""The committed variational equations are exactly what the derivation produces today."""

from __future__ import annotations

import numpy as np
import pytest

from rollerracer.model import _generated_sens as gen
from rollerracer.symbolic import variational


@pytest.mark.slow
def test_generated_sens_module_is_up_to_date():
    # regenerated from the derivation (about a minute): the drift test of _generated_sens.py
    assert variational.generated_path().read_text() == variational.generate_source()


def test_reduced_jacobian_against_differences_of_reduced():
    # d(reduced)/d(physical) against central differences of PhysicalParams.reduced() (the
    # hand-written formulas, an independent route), toy with kappa > 0
    import dataclasses

    import rollerracer as rr

    p = dataclasses.replace(rr.preset("toy").scenario.vehicle, kappa1=0.02, kappa2=0.01)
    jac = np.array(gen.reduced_jacobian(*(getattr(p, n) for n in gen.PHYSICAL_NAMES)))
    jac = jac.reshape(len(gen.REDUCED_NAMES), -1)
    for j, name in enumerate(gen.PHYSICAL_NAMES):
        h = 1e-6 * max(abs(getattr(p, name)), 1e-2)
        plus = dataclasses.replace(p, **{name: getattr(p, name) + h}).reduced().as_dict()
        minus = dataclasses.replace(p, **{name: getattr(p, name) - h}).reduced().as_dict()
        fd = [(plus[r] - minus[r]) / (2 * h) for r in gen.REDUCED_NAMES]
        np.testing.assert_allclose(jac[:, j], fd, rtol=1e-6, atol=1e-6, err_msg=name)
