"""A new study quantity, registered in this file alone, is computed by a sweep.

The group ``end_of_run_test`` runs the point's problem once; its quantity ``v1_end_test`` is
the speed at the end of that run. A sweep over alpha stores it beside the shipped quantities,
and each stored value is the run ``simulate`` gives at that point.
"""

from __future__ import annotations

import numpy as np
import pytest

import rollerracer as rr

pytest.importorskip("dask")
pytest.importorskip("zarr")

from rollerracer.studies import loads_study, open_study, run_study  # noqa: E402
from rollerracer.studies.catalogue import (  # noqa: E402
    Group,
    Quantity,
    register_group,
    register_quantity,
)


def _end_of_run(point, options):
    run = rr.simulate(point.params, point.control, point.t_end, samples=2,
                      **{k[:-2] + "_0": v for k, v in point.initial.items()
                         if k in ("v1_0", "psi_0", "x_0", "y_0")})  # fmt: skip
    return float(run.v1[-1])


register_group(Group(name="end_of_run_test", compute=_end_of_run,
                     description="one run of the point's problem (a test group)"))
register_quantity(Quantity(name="v1_end_test", group="end_of_run_test",
                           long_name="v1 at t_end", units="1", extract=lambda v: v))


def test_a_sweep_computes_the_new_quantity(tmp_path):
    study = loads_study('base = "fig9"\nt_end = 20.0\nquantities = ["v1_end_test", "v1_mean"]\n'
                        "[axes]\nalpha = [0.2, 0.4]\n")  # fmt: skip
    run_study(study, tmp_path / "q.zarr", serial=True, progress=False)
    ds = open_study(tmp_path / "q.zarr")
    assert ds["error"].values.tolist() == [0, 0]
    assert ds["v1_end_test"].attrs["long_name"] == "v1 at t_end"
    for alpha, value in zip((0.2, 0.4), ds["v1_end_test"].values, strict=True):
        scenario = rr.preset("fig9").scenario.with_overrides({"alpha": alpha, "t_end": 20.0})
        assert value == rr.simulate(scenario, samples=2).v1[-1]
    assert np.all(np.isfinite(ds["v1_mean"].values))
