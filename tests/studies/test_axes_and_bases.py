"""Study files: tied axes, the size budget, hinge presets as bases; the finished store
(consolidated metadata) and a damaged one (found, reported, repaired)."""

from __future__ import annotations

import math
import tracemalloc
import warnings

import numpy as np
import pytest
from cli_helpers import assert_one_line_error, run

from rollerracer import simulate
from rollerracer.analysis.summary import analyze
from rollerracer.errors import ConfigError
from rollerracer.hinge_control import HarmonicTorque
from rollerracer.presets import preset
from rollerracer.studies import loads_study, open_study, run_study
from rollerracer.studies.compute import compute_chunk
from rollerracer.studies.spec import MAX_STUDY_POINTS, problem_at

TIED = """
base = "fig9"
quantities = ["floquet_multiplier"]
[axes]
"k1,k2" = [0.05, 0.1, 0.3]
alpha = [0.2, 0.4]
"""


# --- tied axes ------------------------------------------------------------------------------
def test_a_tied_axis_sets_each_key_to_the_axis_value_at_every_point():
    study = loads_study(TIED)
    assert study.dims == ("k1,k2", "alpha") and study.axes[0].keys == ("k1", "k2")
    tied = study.axes[0].values
    for index in range(study.n_chunks):
        values = study.chunk_values(index)
        for i in range(len(values["k1"])):
            point, _ = problem_at(study.base, {k: float(v[i]) for k, v in values.items()})
            assert point.params.k1 == point.params.k2 == values["k1"][i]
            assert values["k1"][i] in tied
    # every axis value occurs at some point, with k1 == k2 equal to it
    assert sorted(set(study.chunk_values(0)["k2"])) == sorted(tied)


def test_a_tied_axis_is_computed_as_both_keys_set_and_labelled_in_the_store(tmp_path):
    path = tmp_path / "tied.zarr"
    run_study(loads_study(TIED), path, serial=True, progress=False)
    ds = open_study(path).load()
    coord = ds["k1,k2"]
    assert coord.attrs["keys"] == ["k1", "k2"] and coord.attrs["units"] == "1"
    assert coord.attrs["long_name"].startswith("k1 = k2 (k1, viscous friction")
    # independent route: analyze() with both frictions set by hand
    base = preset("fig9")
    for k in coord.values:
        for a in ds["alpha"].values:
            params = base.params.replace(k1=float(k), k2=float(k))
            control = type(base.control)(**{**_harmonic(base.control), "alpha": float(a)})
            expected = analyze(params, control, base.t_end).floquet_multiplier
            got = float(ds["floquet_multiplier"].sel({"k1,k2": k, "alpha": a}))
            assert got == pytest.approx(expected, rel=1e-9)


def _harmonic(control):
    return {k: v for k, v in control.as_dict().items() if k != "kind"}


@pytest.mark.parametrize(
    ("axes", "fragment"),
    [
        ('"k1,k1" = [0.1]', "names a key twice"),
        ('"k1,alpha" = [0.1]', "same units"),
        ('"k1,gamma" = [0.1]', "'gamma'"),
        ('"k1," = [0.1]', "joined by commas"),
        ('"k1,k2" = [0.1]\nk2 = [0.2]', "'k2'"),
    ],
)
def test_malformed_tied_axes_are_refused(axes, fragment):
    with pytest.raises(ConfigError, match=None) as info:
        loads_study(f'base = "fig9"\nquantities = ["period"]\n[axes]\n{axes}\n')
    assert fragment in str(info.value)


# --- the size budget --------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("axes", "size"),
    [
        ("alpha = { linspace = [0.1, 1.0, 1000000000] }", 10**9),
        ("Omega = { logspace = { start = 0.1, stop = 1.0, num = 1000000000 } }", 10**9),
        # a product whose int64 product would overflow
        ("alpha = { linspace = [0.1, 1.0, 100000] }\nbeta = { linspace = [0.1, 1.0, 100000] }\n"
         "Omega = { logspace = [0.1, 1.0, 1000000000] }", 10**19),
        ("alpha = { linspace = [0.1, 1.0, 10000] }\n[design]\nmethod = 'sobol'\nn = 10000\n"
         "bounds = { J1 = [10.0, 40.0] }", 10**8),
    ],
)
def test_a_study_over_the_point_budget_is_refused_before_allocating(axes, size):
    text = f'base = "fig5"\nquantities = ["mean_G1"]\n[axes]\n{axes}\n'
    tracemalloc.start()
    try:
        with pytest.raises(ConfigError) as info:
            loads_study(text)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    message = str(info.value)
    assert f"{size:,} points" in message and f"{MAX_STUDY_POINTS:,}" in message
    assert "MAX_STUDY_POINTS" in message
    assert peak < 20 * 2**20  # nothing of the size of the study (8 GB for 10^9 floats)


def test_a_study_at_the_budget_is_accepted():
    # two axes whose product is exactly the budget: a valid study (only its axes are built);
    # one more value is refused
    n = MAX_STUDY_POINTS // 1000
    assert 1000 * n == MAX_STUDY_POINTS
    text = ('base = "fig5"\nquantities = ["mean_G1"]\n[axes]\n'
            "alpha = {{ linspace = [0.1, 1.0, {}] }}\nbeta = {{ linspace = [0.1, 1.0, 1000] }}\n")
    assert loads_study(text.format(n)).size == MAX_STUDY_POINTS
    with pytest.raises(ConfigError, match="MAX_STUDY_POINTS"):
        loads_study(text.format(n + 1))


# --- hinge presets as bases ------------------------------------------------------------------
TORQUE = """
base = "torque_fig9"
quantities = ["mean_speed", "v1_final"]
t_end = 12.566370614359172   # two periods
[axes]
amplitude = [0.25, 0.5]
"""


def test_a_torque_preset_is_a_base_of_the_trajectory_quantities(tmp_path):
    study = loads_study(TORQUE)
    assert dict(study.quantities[0].options)["engine"] == "torque"
    path = tmp_path / "torque.zarr"
    run_study(study, path, serial=True, progress=False)
    ds = open_study(path).load()
    assert not ds["error"].values.any()
    base = preset("torque_fig9")
    t_end = 4 * math.pi
    for amplitude in (0.25, 0.5):
        # independent route: simulate() of the torque with the amplitude set by hand
        control = HarmonicTorque(amplitude=amplitude, Omega=1.0, bias=0.0)
        traj = simulate(base.params, control, t_end, engine="torque",
                        t_eval=np.linspace(0.0, t_end, 129), **base.initial)  # fmt: skip
        expected = math.hypot(traj.x[-1] - traj.x[0], traj.y[-1] - traj.y[0]) / t_end
        got = float(ds["mean_speed"].sel(amplitude=amplitude))
        assert got == pytest.approx(expected, rel=1e-6)
        assert float(ds["v1_final"].sel(amplitude=amplitude)) == pytest.approx(
            float(traj.v1[-1]), rel=1e-6, abs=1e-12)


def test_a_chunk_of_a_hinge_base_is_the_same_from_its_payload():
    # the payload is what a Dask worker receives: the base must survive the round trip
    study = loads_study(TORQUE)
    direct = compute_chunk(study, 0)
    shipped = compute_chunk(study.payload(), 0)
    for name, arr in direct.items():
        np.testing.assert_array_equal(arr, shipped[name])


def test_the_servo_preset_is_accepted_as_a_base():
    study = loads_study('base = "servo_fig3"\nquantities = ["mean_speed"]\nt_end = 1.0\n'
                        '[axes]\n"kp,kd" = [100.0, 200.0]\n')  # fmt: skip
    assert dict(study.quantities[0].options)["engine"] == "torque"
    values = study.chunk_values(0)
    point, _ = problem_at(study.base, {k: float(v[1]) for k, v in values.items()})
    assert point.control.kp == point.control.kd == 200.0
    assert point.control.reference == preset("servo_fig3").control.reference


@pytest.mark.parametrize(
    ("text", "fragments"),
    [
        ('quantities = ["mean_G1"]', ("'mean_G1'", "'servo_fig3'", "mean_speed")),
        ('quantities = ["attractor_speed"]', ("'attractor_speed'", "'servo_fig3'")),
        ('quantities = ["mean_speed"]\n[quantity.mean_speed]\nengine = "periodic"',
         ("'periodic'", "'servo_fig3'", "torque, auto")),
    ],
)
def test_quantities_that_need_a_prescribed_angle_are_refused_for_a_servo_base(text, fragments):
    with pytest.raises(ConfigError) as info:
        loads_study(f'base = "servo_fig3"\n{text}\n[axes]\nkp = [100.0]\n')
    for fragment in fragments:
        assert fragment in str(info.value)


def test_cli_sweep_refuses_a_servo_base_quantity_in_one_line(tmp_path, capsys):
    study = tmp_path / "s.toml"
    study.write_text('base = "servo_fig3"\nquantities = ["floquet_multiplier"]\n'
                     "[axes]\nkp = [100.0]\n")  # fmt: skip
    code, _, err = run(capsys, "sweep", study, "--out", tmp_path / "s.zarr", "--serial")
    assert_one_line_error(code, err, "'floquet_multiplier'", "'servo_fig3'")
    assert not (tmp_path / "s.zarr").exists()


# --- the finished store and a damaged one -------------------------------------------------------
SMALL = """
base = "fig5"
quantities = ["mean_G1", "speed_gain_per_period"]
chunk_size = 4
[axes]
alpha = { linspace = [0.1, 1.0, 4] }
beta = { linspace = [-0.5, 0.5, 3] }
"""


@pytest.fixture
def small_store(tmp_path):
    study = tmp_path / "small.toml"
    study.write_text(SMALL)
    path = tmp_path / "small.zarr"
    run_study(loads_study(SMALL), path, serial=True, progress=False)
    return study, path


def test_a_finished_store_opens_with_xarray_without_a_warning(small_store):
    import xarray as xr

    _, path = small_store
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ds = xr.open_zarr(path)  # as docs/studies.md says
        assert set(ds.data_vars) >= {"mean_G1", "speed_gain_per_period", "error"}
        np.testing.assert_array_equal(ds["mean_G1"].values, open_study(path)["mean_G1"].values)


def _damage(path, name):
    files = sorted(p for p in (path / name / "c").rglob("*") if p.is_file())
    assert files, f"no chunk file of {name}"
    files[0].write_bytes(b"not a zstd frame")
    return files[0]


def test_map_of_a_damaged_store_is_one_line_and_the_sweep_repairs_it(small_store, tmp_path,
                                                                     capsys, recwarn):
    study, path = small_store
    intact = open_study(path).load()
    _damage(path, "mean_G1")
    out = tmp_path / "m.png"
    code, _, err = run(capsys, "map", path, "--x", "alpha", "--y", "beta", "--quantity",
                       "mean_G1", "--out", out)  # fmt: skip
    assert_one_line_error(code, err, f"the store {str(path)!r} is damaged at variable "
                          "'mean_G1', chunk (0, 0)", "re-run the same sweep")  # fmt: skip
    assert not out.exists()
    assert not [w for w in recwarn if "zarr" in (w.filename + str(w.message)).lower()]
    code, printed, _ = run(capsys, "sweep", study, "--out", path, "--serial", "--no-progress")
    assert code == 0 and "computed 1," in printed  # only the damaged chunk
    repaired = open_study(path).load()
    for name in ("mean_G1", "speed_gain_per_period", "error"):
        np.testing.assert_array_equal(repaired[name].values, intact[name].values)
    code, _, _ = run(capsys, "map", path, "--x", "alpha", "--y", "beta", "--quantity",
                     "mean_G1", "--out", out)  # fmt: skip
    assert code == 0 and out.exists()
