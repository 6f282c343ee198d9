"""Regime maps: log axes from the study's spacing, the paper style, tied-axis labels, and the
refusals of the map command (a NaN or out-of-range --select, a title that is not mathtext)."""

from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402
from cli_helpers import assert_one_line_error, run  # noqa: E402

from rollerracer.errors import InvalidParameterError  # noqa: E402
from rollerracer.plotting.maps import PAPER_SIZE, axis_is_log, check_title, plot_map  # noqa: E402
from rollerracer.studies import loads_study, open_study, run_study  # noqa: E402

STUDY = """
base = "fig5"
quantities = ["mean_G1", "turn_times"]
t_end = 50.0
[quantity.turn_times]
max_turns = 2
[axes]
alpha = { linspace = [0.2, 1.0, 2] }
Omega = { logspace = [0.5, 2.0, 3] }
beta = [0.1, 0.2, 0.4]
"c1,c2" = [1.0, 1.5]
"""


@pytest.fixture(scope="module")
def store(tmp_path_factory):
    path = tmp_path_factory.mktemp("maps") / "m.zarr"
    run_study(loads_study(STUDY), path, serial=True, progress=False)
    return path


@pytest.fixture(scope="module")
def ds(store):
    return open_study(store).load()


def _draw(ds, x, y, **kw):
    select = {d: ds[d].values[0] for d in ("alpha", "Omega", "beta", "c1,c2") if d not in (x, y)}
    return plot_map(ds, x, y, "mean_G1", select=select, **kw)


def test_logspace_and_geometric_lists_are_log_axes_linspace_is_not(ds):
    assert ds["Omega"].attrs["spacing"] == "log"  # logspace
    assert ds["beta"].attrs["spacing"] == "log"  # a list with the constant ratio 2
    assert ds["alpha"].attrs["spacing"] == "linear"
    assert ds["c1,c2"].attrs["spacing"] == "linear"  # two values: no ratio to trust
    ax = _draw(ds, "alpha", "Omega")
    assert ax.get_xscale() == "linear" and ax.get_yscale() == "log"
    # the cells of a log axis are centred in log: edges at the geometric midpoints, so the
    # first and last edges are Omega_0 / sqrt(r) and Omega_2 * sqrt(r) with r = 2 (hand-made)
    lo, hi = ax.get_ylim()
    assert lo == pytest.approx(0.5 / math.sqrt(2.0)) and hi == pytest.approx(2.0 * math.sqrt(2.0))
    # a linear axis: edges half a step (0.8 / 2) beyond the first and last values
    assert ax.get_xlim() == pytest.approx((-0.2, 1.4))
    plt.close(ax.figure)


def test_a_store_without_the_spacing_attribute_decides_from_the_ratios(ds):
    old = ds.copy()
    for dim in ("Omega", "alpha"):
        old[dim].attrs.pop("spacing")
    assert axis_is_log(old, "Omega") and not axis_is_log(old, "alpha")


def test_paper_style_is_a_column_figure_in_serif_without_a_title(ds):
    ax = _draw(ds, "alpha", "Omega", style="paper")
    fig = ax.figure
    assert tuple(fig.get_size_inches()) == pytest.approx(PAPER_SIZE)
    assert ax.get_title() == ""
    assert ax.xaxis.label.get_fontfamily() == ["serif"]
    assert ax.get_xlabel() == r"$\alpha$ [rad]" and ax.get_ylabel() == r"$\Omega$"
    assert fig.get_layout_engine().__class__.__name__ == "TightLayoutEngine"
    plt.close(fig)
    # the default style is as it was
    ax = _draw(ds, "alpha", "Omega")
    assert tuple(ax.figure.get_size_inches()) == pytest.approx((7.0, 5.4))
    assert ax.get_title().startswith("<G1>, mean growth rate") and "base fig5" in ax.get_title()
    assert ax.xaxis.label.get_fontfamily() == [matplotlib.rcParamsDefault["font.family"][0]]
    plt.close(ax.figure)


def test_a_tied_axis_is_labelled_with_both_keys(ds):
    ax = _draw(ds, "alpha", "c1,c2")
    assert ax.get_ylabel().startswith("c1 = c2 (c1, distance")
    plt.close(ax.figure)
    ax = _draw(ds, "alpha", "c1,c2", style="paper")
    assert ax.get_ylabel() == "c1 = c2"
    plt.close(ax.figure)


def test_cli_paper_style_writes_the_image(store, tmp_path, capsys):
    out = tmp_path / "paper.png"
    code, _, err = run(capsys, "map", store, "--x", "alpha", "--y", "Omega", "--quantity",
                       "mean_G1", "--select", "beta=0.1", "--select", "c1,c2=1",
                       "--style", "paper", "--out", out)  # fmt: skip
    assert code == 0, err
    from PIL import Image

    with Image.open(out) as im:  # 3.4 x 2.6 in at 300 dpi
        assert im.size == (1020, 780)


def _map(capsys, store, tmp_path, *extra):
    return run(capsys, "map", store, "--x", "alpha", "--y", "Omega", "--quantity",
               "turn_times", "--select", "beta=0.1", "--select", "c1,c2=1",
               "--out", tmp_path / "m.png", *extra)  # fmt: skip


@pytest.mark.parametrize(
    ("select", "quoted"),
    [
        ("turn=nan", "nan"),
        ("turn=inf", "inf"),
        ("turn=1.5", "1.5"),
        ("turn=2", "2.0"),  # max_turns = 2: indices 0 and 1
        ("turn=-1", "-1.0"),
    ],
)
def test_cli_select_of_a_bad_value_is_one_line(store, tmp_path, capsys, select, quoted):
    code, _, err = _map(capsys, store, tmp_path, "--select", select)
    assert_one_line_error(code, err, "--select turn", quoted)


def test_cli_select_nan_on_a_coordinate_is_one_line(store, tmp_path, capsys):
    code, _, err = run(capsys, "map", store, "--x", "alpha", "--y", "Omega", "--quantity",
                       "mean_G1", "--select", "beta=nan", "--select", "c1,c2=1",
                       "--out", tmp_path / "m.png")  # fmt: skip
    assert_one_line_error(code, err, "--select beta", "nan")


def test_cli_select_a_valid_index_draws(store, tmp_path, capsys):
    code, _, err = _map(capsys, store, tmp_path, "--select", "turn=1")
    assert code == 0, err


def test_a_title_that_is_not_mathtext_is_refused_before_drawing(store, tmp_path, capsys):
    title = r"$\frac{$"
    code, _, err = _map(capsys, store, tmp_path, "--select", "turn=0", "--title", title)
    assert_one_line_error(code, err, repr(title), "not valid mathtext")
    assert not (tmp_path / "m.png").exists()
    with pytest.raises(InvalidParameterError, match="not valid mathtext"):
        check_title(r"speed $a_$")


def test_good_titles_are_accepted(ds):
    # an odd count of unescaped $ is plain text to matplotlib
    for title in (r"$\alpha$ and $\beta$", r"costs \$5", "plain $ sign", r"$\alpha$ and $\beta",
                  r"$\frac{1}{2}$"):  # fmt: skip
        assert check_title(title) == title
    ax = _draw(ds, "alpha", "Omega", title=r"$\frac{1}{2}$")
    ax.figure.canvas.draw()  # mathtext is parsed at draw time
    plt.close(ax.figure)
