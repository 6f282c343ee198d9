"""Study files: the axis forms, sampling designs, chunking and one-line errors for bad input."""

from __future__ import annotations

import numpy as np
import pytest
from cli_helpers import assert_one_line_error, run

import rollerracer as rr
from rollerracer.errors import ConfigError
from rollerracer.studies import loads_study, quantity_names
from rollerracer.studies.spec import problem_at

ISSUE_EXAMPLE = """
base = "fig9"
quantities = ["floquet_multiplier", "v1_mean", "mean_speed"]
t_end = 100.0
[axes]
alpha = { linspace = [0.1, 1.0, 10] }
beta = [0.0, 1.5707963267948966]
"""


def test_the_issue_example_parses_with_dims_in_file_order():
    study = loads_study(ISSUE_EXAMPLE)
    assert study.dims == ("alpha", "beta") and study.shape == (10, 2)
    np.testing.assert_array_equal(study.axes[0].values, np.linspace(0.1, 1.0, 10))
    assert study.t_end == 100.0 and study.base.name == "fig9"
    assert [q.name for q in study.quantities] == ["floquet_multiplier", "v1_mean", "mean_speed"]


def test_axis_forms_and_logspace_end_values():
    study = loads_study("""
base = "fig5"
quantities = ["speed_gain_per_period"]
[axes]
alpha = { linspace = { start = 0.0, stop = 1.0, num = 5 } }
Omega = { logspace = [0.5, 2.0, 3] }
""")
    np.testing.assert_allclose(study.axes[1].values, [0.5, 1.0, 2.0], rtol=1e-15)
    assert study.axes[0].values.tolist() == [0.0, 0.25, 0.5, 0.75, 1.0]


def test_chunks_cover_the_grid_exactly_once():
    study = loads_study(ISSUE_EXAMPLE.replace("t_end = 100.0", "t_end = 100.0\nchunk_size = 3"))
    seen = np.zeros(study.shape, dtype=int)
    for i in range(study.n_chunks):
        seen[study.chunk_slices(i)] += 1
        values = study.chunk_values(i)
        region = study.chunk_slices(i)
        alpha = study.axes[0].values[region[0]]
        assert set(values["alpha"]) == set(alpha)
    assert (seen == 1).all()


@pytest.mark.parametrize("method", ["sobol", "lhs"])
def test_designs_are_seeded_and_within_bounds(method):
    text = f"""
base = "fig9"
quantities = ["v1_mean"]
[design]
method = "{method}"
n = 16
seed = 3
bounds = {{ J1 = [10.0, 40.0], delta = [-10.0, 10.0] }}
"""
    a, b = loads_study(text), loads_study(text)
    assert a.dims == ("sample",) and a.shape == (16,)
    np.testing.assert_array_equal(a.design.samples, b.design.samples)
    assert (a.design.samples[:, 0] >= 10).all() and (a.design.samples[:, 0] <= 40).all()
    other = loads_study(text.replace("seed = 3", "seed = 4"))
    assert not np.array_equal(a.design.samples, other.design.samples)


def test_fourier_keys_turn_a_harmonic_base_into_a_series():
    study = loads_study(ISSUE_EXAMPLE.replace("beta = [0.0, 1.5707963267948966]", "cos2 = [0.1]")
                        .replace("alpha = { linspace = [0.1, 1.0, 10] }", "a0 = [0.2]"))
    point, _ = problem_at(study.base, {"a0": 0.2, "cos2": 0.1})
    control = point.control
    assert control.as_dict() == {"kind": "fourier", "Omega": 1.0, "a0": 0.2, "cos": [0.0, 0.1],
                                 "sin": [1 / 3]}  # fmt: skip


def test_every_numeric_analyze_key_is_in_the_catalogue():
    from rollerracer.analysis.summary import RESULT_KEYS

    # echoes of the input, a text and the unit system
    inputs = {"initial", "params", "control", "motion_basis", "unit_system"}
    missing = [k for k in RESULT_KEYS
               if k not in inputs and k != "energy" and k not in quantity_names()]
    assert not missing
    # the energy dict: each numeric entry is a quantity energy_<key> (its text "where" is not)
    from rollerracer.analysis.summary import analyze

    result = analyze(rr.preset("fig9").params, rr.preset("fig9").control, 10.0)
    numeric = [k for k, v in result.energy.items() if not isinstance(v, str)]
    assert numeric and [k for k in numeric if f"energy_{k}" not in quantity_names()] == []


@pytest.mark.parametrize(
    ("change", "quoted"),
    [
        (("quantities = [", 'quantities = ["speed", '), "'speed'"),
        (("[axes]", "[axes]\nJ9 = [1.0]"), "'J9'"),
        (("[axes]", "colour = 1\n[axes]"), "'colour'"),
        (("t_end = 100.0", "t_end = 100.0\n[quantity.mean_speed]\nengin = 'ode'"), "'engin'"),
        (("t_end = 100.0", "t_end = 100.0\n[quantity.mean_speed]\nengine = 'rk4'"), "'rk4'"),
        (("beta = [0.0, 1.5707963267948966]", "beta = { linspace = [0.0, 1.0] }"), "[0.0, 1.0]"),
        (('base = "fig9"', 'base = "fig99"'), "'fig99'"),
        (("beta = [0.0, 1.5707963267948966]", "beta = []"), "empty"),
    ],
)
def test_bad_study_files_are_one_line_errors(tmp_path, capsys, change, quoted):
    text = ISSUE_EXAMPLE.replace(*change)
    with pytest.raises(ConfigError, match=quoted.replace("[", r"\[").replace("]", r"\]")):
        loads_study(text)
    path = tmp_path / "bad.toml"
    path.write_text(text)
    code, _, err = run(capsys, "sweep", path, "--out", tmp_path / "out.zarr", "--serial")
    assert_one_line_error(code, err, quoted)
    assert not (tmp_path / "out.zarr").exists()
