"""The explorer in a real browser: headless Chromium, driven by Playwright, against the server
that ``rollerracer explore`` starts.

Every expected number comes from the library itself, called here in the test process with the
same parameters (``rr.simulate``, ``analyze``), never from the page's own output; the config
downloaded from the page is fed to the real ``rollerracer simulate --config`` command.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
import time

import numpy as np
import pytest

pytest.importorskip("panel")
pytest.importorskip("playwright")

import rollerracer as rr  # noqa: E402
from rollerracer.analysis.summary import analyze  # noqa: E402
from rollerracer.explorer.app import LONG_TEXT  # noqa: E402
from rollerracer.explorer.problem import BASE_COLUMNS, ECHO_KEYS, extra_figures  # noqa: E402
from rollerracer.io import load_config  # noqa: E402
from rollerracer.trajectory import load_csv  # noqa: E402

from .browser_helpers import (  # noqa: E402
    CHROMIUM,
    chromium,
    cli_env,
    explorer_server,
    open_page,
    source,
    table_rows,
    text,
    type_value,
    wait_for_new_run,
    wait_for_new_summary,
)

pytestmark = [
    pytest.mark.browser,
    pytest.mark.slow,  # about 25 s a test on a busy 2-core machine (a server and a browser each)
    pytest.mark.skipif(not os.access(CHROMIUM, os.X_OK),
                       reason=f"no Chromium at {CHROMIUM} (.ci/run installs Debian's chromium)"),
]
SAMPLES = 2001  # the explorer's default number of output times
ENGINE = "periodic"  # the explorer's default engine


def library_run(problem) -> rr.Trajectory:
    return rr.simulate(problem.params, problem.control, problem.t_end, engine=ENGINE,
                       samples=SAMPLES, **problem.initial)


def assert_plotted(data: dict, traj, tab: str = "motion") -> None:
    """The columns plotted in ``tab`` (the base columns for the path and the motion tab, t
    and the tab's own columns for another) are the library's trajectory (float64 sent in
    binary: exact)."""
    expected = ({"t", *(c for shown, _, cs in extra_figures(traj) if shown == tab for c in cs)}
                if tab != "motion" else set(BASE_COLUMNS))
    assert set(data) == expected
    for column in expected:
        np.testing.assert_array_equal(np.asarray(data[column]), getattr(traj, column),
                                      err_msg=column)


def assert_summary(rows: dict, problem) -> None:
    """Every number of the summary table is analyze()'s value to its 10 printed digits."""
    expected = analyze(problem.params, problem.control, problem.t_end, **problem.initial)
    expected = expected.to_dict()
    shown = dict(zip(rows["key"], rows["value"], strict=True))
    assert shown["regime"] == expected["regime"]
    assert set(shown) == {k for k, v in expected.items()
                          if v is not None and k not in ECHO_KEYS}
    for key, value in expected.items():
        if isinstance(value, float):
            assert math.isclose(float(shown[key]), value, rel_tol=1e-9, abs_tol=1e-300), key


def assert_table_shows(page, summary: dict, timeout: float = 10.0) -> None:
    """The table on screen shows the summary's short rows (sentences go below it); the
    third cell of a row is its unit (none for the paper's dimensionless presets)."""
    expected = {k: v for k, v in zip(summary["key"], summary["value"], strict=True)
                if len(v) <= LONG_TEXT}
    deadline = time.monotonic() + timeout
    while ((shown := {row[0]: row[1] for row in table_rows(page)}) != expected
           and time.monotonic() < deadline):
        time.sleep(0.1)  # the grid redraws its rows on the frame after the data arrive
    assert shown == expected
    assert all(row[2] == "" for row in table_rows(page))


def download(page, label: str, path):
    with page.expect_download() as info:
        page.get_by_role("button", name=label).click()
    info.value.save_as(path)
    return path


def problem_from_config(path):
    """The problem ``simulate --config path`` runs (the CLI's default base preset is fig3)."""
    return rr.preset("fig3").with_config(load_config(path))


def test_slider_play_and_numbers(tmp_path):
    """The first page is fig3 as the library computes it; a slider step and play update it."""
    with explorer_server("--preset", "fig3") as (proc, url), chromium(tmp_path / "p") as page:
        open_page(page, url)
        fig3 = rr.preset("fig3")
        first = source(page, "trajectory")
        assert_plotted(first, library_run(fig3))
        first_summary = source(page, "summary")
        assert_summary(first_summary, fig3)
        assert_table_shows(page, first_summary)
        page.screenshot(path=tmp_path / "explorer-fig3.png", full_page=True)

        # The vehicle at the last sample: platforms of lengths c1, c2 from the hinge P.
        vehicle = source(page, "vehicle")
        (px, cx1), (py, cy1) = vehicle["xs"][0], vehicle["ys"][0]
        assert (px, py) == (first["x"][-1], first["y"][-1])
        assert math.isclose(math.hypot(cx1 - px, cy1 - py), fig3.params.c1, rel_tol=1e-12)
        (_, cx2), (_, cy2) = vehicle["xs"][1], vehicle["ys"][1]
        assert math.isclose(math.hypot(cx2 - px, cy2 - py), fig3.params.c2, rel_tol=1e-12)

        # One step of the alpha slider from the keyboard (the handle is a real slider).
        handle = page.locator(".rr-alpha .noUi-handle")
        handle.focus()
        handle.press("ArrowRight")
        changed = wait_for_new_run(page, first)
        config = download(page, "download config (TOML)", tmp_path / "after-slider.toml")
        problem = problem_from_config(config)
        assert problem.control.alpha > fig3.control.alpha  # the slider moved alpha up
        assert problem.params == fig3.params
        assert_plotted(changed, library_run(problem))
        assert_summary(wait_for_new_summary(page, first_summary), problem)

        # Play from the first sample: the vehicle moves along the plotted path.
        page.locator(".rr-player button.first").click()
        page.wait_for_function(
            "() => Bokeh.documents[0].get_model_by_name('hinge').data.x[0] === 0")
        page.locator(".rr-player button.play").click()
        page.wait_for_function(
            "() => Bokeh.documents[0].get_model_by_name('hinge').data.x[0] > 1")
        hinge = source(page, "hinge")
        assert hinge["x"][0] in changed["x"] and hinge["y"][0] in changed["y"]
        page.screenshot(path=tmp_path / "explorer-playing.png", full_page=True)
        assert proc.poll() is None


def test_preset_and_bad_values(tmp_path):
    """A preset switch recomputes; S1 = 0 and M < 0 show the library's message and keep the
    last good plots; the page keeps working afterwards."""
    with explorer_server() as (proc, url), chromium(tmp_path / "p") as page:
        open_page(page, url)
        first = source(page, "trajectory")
        page.locator(".rr-preset select").select_option("fig9")
        fig9 = rr.preset("fig9")
        data = wait_for_new_run(page, first)
        assert_plotted(data, library_run(fig9))
        page.wait_for_function(
            "() => Bokeh.documents[0].get_model_by_name('summary').data.value[1] === 'viscous'")
        assert_summary(source(page, "summary"), fig9)
        page.locator(".rr-player button.first").click()
        page.wait_for_function(
            "() => Bokeh.documents[0].get_model_by_name('time-marker').location === 0")
        page.locator(".rr-player button.play").click()
        page.wait_for_function(  # the vehicle on the rosette, past a few loops
            "() => Bokeh.documents[0].get_model_by_name('time-marker').location > 60")
        page.locator(".rr-player button.pause").click()
        page.screenshot(path=tmp_path / "explorer-fig9.png", full_page=True)  # docs/explorer.png

        for name, value, message in (
            ("M", "-1", "M must be > 0, got -1.0"),
            # fig9 has beta = pi/2: with c2 = 0, S1 = c1 cos(phi) vanishes at phi = pi/2.
            ("c2", "0", "S1 = c1 cos(phi) + c2 vanishes"),
        ):
            type_value(page, name, value)
            page.locator(".rr-error").get_by_text(message).wait_for(state="visible")
            assert message in text(page, ".rr-error")
            assert_plotted(source(page, "trajectory"), library_run(fig9))  # the last good run
            page.screenshot(path=tmp_path / f"explorer-error-{name}.png", full_page=True)
            type_value(page, name, repr(getattr(fig9.params, name)))
            page.locator(".rr-error").wait_for(state="hidden")

        # Still alive and computing: a new t_end gives the library's run for it.
        type_value(page, "t_end", "120")
        data = wait_for_new_run(page, data)
        assert_plotted(data, library_run(fig9.with_overrides({"t_end": 120.0})))
        assert proc.poll() is None


def test_downloads_round_trip_through_simulate(tmp_path):
    """The downloaded TOML, given to 'rollerracer simulate --config', reproduces the
    downloaded CSV: same columns, same numbers."""
    with explorer_server("--preset", "fig6") as (proc, url), chromium(tmp_path / "p") as page:
        open_page(page, url)
        before = source(page, "trajectory")
        type_value(page, "k1", "0.05")
        wait_for_new_run(page, before)
        config = download(page, "download config (TOML)", tmp_path / "explored.toml")
        csv = download(page, "download trajectory (CSV)", tmp_path / "explored.csv")
    problem = problem_from_config(config)
    assert problem.params == rr.preset("fig6").params.replace(k1=0.05)
    assert problem.control == rr.preset("fig6").control
    out = tmp_path / "cli.csv"
    result = subprocess.run(
        [sys.executable, "-m", "rollerracer", "simulate", "--config", str(config),
         "--engine", ENGINE, "--samples", str(SAMPLES), "--out", str(out)],
        capture_output=True, text=True, env=cli_env(), timeout=120,
    )  # fmt: skip
    assert result.returncode == 0, result.stderr
    page_csv, cli_csv = load_csv(csv), load_csv(out)
    assert list(page_csv) == list(cli_csv)
    for column in cli_csv:
        np.testing.assert_array_equal(page_csv[column], cli_csv[column], err_msg=column)


def test_busy_ring_for_a_long_run_and_the_hinge_tab(tmp_path):
    """A run slower than the busy delay turns the busy ring on until its plots and summary
    are on the page; the "hinge" tab, drawn when opened, plots the energy columns of the
    run on the page (the library's, like every plotted column), also after a new run."""
    with explorer_server("--preset", "fig3") as (proc, url), chromium(tmp_path / "p") as page:
        open_page(page, url)
        before = source(page, "trajectory")
        page.locator(".rr-engine select").select_option("ode")
        before = wait_for_new_run(page, before)
        type_value(page, "t_end", "500")  # 0.5-3 s of DOP853 at rtol 1e-10, load permitting
        page.locator(".rr-spin").wait_for(state="attached")
        data = wait_for_new_run(page, before)
        page.locator(".rr-spin").wait_for(state="detached", timeout=120_000)
        problem = rr.preset("fig3").with_overrides({"t_end": 500.0})
        # as many short rows as fig3's to t_end 50: the grid must redraw them all the same
        summary = source(page, "summary")
        assert_summary(summary, problem)
        assert_table_shows(page, summary)
        expected = rr.simulate(problem.params, problem.control, problem.t_end, engine="ode",
                               samples=SAMPLES, **problem.initial)
        assert_plotted(data, expected)

        # The hinge tab is drawn, and gets its columns, when it is opened; a later run
        # empties them until the tab is opened again (never an older run's numbers).
        hinge = """() => { const m = Bokeh.documents[0].get_model_by_name('trajectory-hinge');
                           return m !== null && m.data.t.length > 0; }"""
        assert not page.evaluate(hinge)
        page.locator(".bk-tab", has_text="hinge").click()
        page.wait_for_function(hinge)
        assert_plotted(source(page, "trajectory-hinge"), expected, "hinge")
        page.screenshot(path=tmp_path / "explorer-hinge.png", full_page=True)
        page.locator(".bk-tab", has_text="motion").click()
        type_value(page, "k1", "0.05")
        data = wait_for_new_run(page, data)
        page.locator(".bk-tab", has_text="hinge").click()
        page.wait_for_function(hinge)
        problem = problem.with_overrides({"k1": 0.05})
        expected = rr.simulate(problem.params, problem.control, problem.t_end, engine="ode",
                               samples=SAMPLES, **problem.initial)
        assert_plotted(data, expected)
        assert_plotted(source(page, "trajectory-hinge"), expected, "hinge")
        assert proc.poll() is None
