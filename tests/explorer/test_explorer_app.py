"""The explorer without a browser: its problem logic and the Panel object driven in-process.

Expected values come from the library called directly with the same parameters, or from
geometry recomputed here by hand; the browser tests (test_explorer_browser.py) repeat the
main claims through a real page.
"""

from __future__ import annotations

import math
import socket

import numpy as np
import pytest

pn = pytest.importorskip("panel")

from cli_helpers import assert_one_line_error, run  # noqa: E402

import rollerracer as rr  # noqa: E402
from rollerracer.analysis.summary import analyze  # noqa: E402
from rollerracer.errors import InvalidParameterError, SingularControlError  # noqa: E402
from rollerracer.explorer import Explorer  # noqa: E402
from rollerracer.explorer import problem as pb  # noqa: E402
from rollerracer.friction import Coulomb  # noqa: E402
from rollerracer.io import PARAM_KEYS, PHYSICAL_KEYS, loads_config  # noqa: E402
from rollerracer.scenario import Scenario  # noqa: E402


def library_run(problem, engine=pb.DEFAULT_ENGINE):
    return rr.simulate(problem.params, problem.control, problem.t_end, engine=engine,
                       samples=pb.DEFAULT_SAMPLES, **problem.initial)


def assert_same_run(a, b):
    assert a.columns == b.columns
    for column in a.columns:
        np.testing.assert_array_equal(getattr(a, column), getattr(b, column), err_msg=column)


@pytest.mark.parametrize("name", rr.preset_names())
def test_inputs_of_a_preset_give_the_preset(name):
    p = rr.preset(name)
    q = pb.build_problem(pb.inputs_from_preset(name))
    assert (q.params, q.control, dict(q.initial), q.t_end) == (
        p.params, p.control, dict(p.initial), p.t_end)


def test_config_text_is_read_back_by_simulate_config():
    """The CLI layers --config on its default preset fig3: the result is the problem."""
    inputs = pb.inputs_from_preset("fig9")
    inputs = pb.Inputs(preset="fig9", params={**inputs.params, "k1": 0.25},
                       control={"kind": "fourier", "Omega": 1.5, "a0": 0.2,
                                "cos": ["0.1"], "sin": ["0.3", "-0.05"]},
                       initial={**inputs.initial, "v1_0": 0.5}, t_end=77.0)
    problem = pb.build_problem(inputs)
    read = rr.preset("fig3").with_config(loads_config(pb.config_text(problem, "ode", 501)))
    assert (read.params, read.control, dict(read.initial), read.t_end) == (
        problem.params, problem.control, dict(problem.initial), problem.t_end)
    assert read.control == rr.Fourier(Omega=1.5, a0=0.2, cos=[0.1], sin=[0.3, -0.05])


def test_vehicle_lines_are_the_racer_drawn_from_its_definition():
    """P-C1 has length c1 along psi, P-C2 length c2 along psi + phi (reversed), and the axles
    are perpendicular to their platforms with half-track b (or a quarter of c when b = 0)."""
    problem = rr.preset("fig9")
    traj = library_run(problem)
    p = problem.params
    for i in (0, 700, len(traj) - 1):
        lines = pb.vehicle_lines(traj, i)
        (px, c1x), (py, c1y) = lines["xs"][0], lines["ys"][0]
        psi, phi = traj.psi[i], traj.phi[i]
        assert (px, py) == (traj.x[i], traj.y[i])
        assert c1x == pytest.approx(px + p.c1 * math.cos(psi), abs=1e-12)
        assert c1y == pytest.approx(py + p.c1 * math.sin(psi), abs=1e-12)
        (_, c2x), (_, c2y) = lines["xs"][1], lines["ys"][1]
        assert c2x == pytest.approx(px - p.c2 * math.cos(psi + phi), abs=1e-12)
        assert c2y == pytest.approx(py - p.c2 * math.sin(psi + phi), abs=1e-12)
        (a, b), (c, d) = lines["xs"][2], lines["ys"][2]
        assert math.hypot(b - a, d - c) == pytest.approx(2 * p.b1, rel=1e-12)
        assert (b - a) * math.cos(psi) + (d - c) * math.sin(psi) == pytest.approx(0, abs=1e-12)
    zero_b = library_run(rr.preset("fig3"))
    (a, b), (c, d) = pb.vehicle_lines(zero_b, 0)["xs"][3], pb.vehicle_lines(zero_b, 0)["ys"][3]
    assert math.hypot(b - a, d - c) == pytest.approx(0.5 * rr.preset("fig3").params.c2)


def test_summary_rows_are_analyze_to_ten_digits():
    problem = rr.preset("fig10a")
    result = analyze(problem.params, problem.control, problem.t_end, **problem.initial)
    rows = dict(pb.summary_rows(result))
    expected = {k: v for k, v in result.to_dict().items()
                if v is not None and k not in pb.ECHO_KEYS}
    assert {"params", "control", "initial"} <= set(pb.ECHO_KEYS)
    assert list(rows) == list(expected)
    assert float(rows["floquet_multiplier"]) == pytest.approx(
        expected["floquet_multiplier"], rel=1e-9)
    assert rows["translation_per_period"] == ", ".join(
        f"{v:.10g}" for v in expected["translation_per_period"])


def test_csv_bytes_are_to_csv(tmp_path):
    traj = library_run(rr.preset("fig3"))
    traj.to_csv(tmp_path / "a.csv")
    assert pb.csv_bytes(traj) == (tmp_path / "a.csv").read_bytes()


# ------------------------------------------------------------------ the Panel object
def test_explorer_follows_its_inputs_and_keeps_the_last_good_run():
    e = Explorer(preset="fig3")
    fig3 = rr.preset("fig3")
    assert_same_run(e.trajectory, library_run(fig3))
    assert e.summary == analyze(fig3.params, fig3.control, fig3.t_end, **fig3.initial)

    e.harmonic_widgets["alpha"].value = 0.5
    e.param_widgets["k1"].value = 0.2
    e.wait()
    changed = fig3.with_overrides({"alpha": 0.5, "k1": 0.2})
    assert_same_run(e.trajectory, library_run(changed))
    assert e.summary.regime == "viscous"
    assert e.summary == analyze(changed.params, changed.control, changed.t_end)
    good = e.trajectory

    e.param_widgets["M"].value = -1.0
    e.wait()
    with pytest.raises(InvalidParameterError) as refused:
        changed.params.replace(M=-1.0)
    assert e.error == str(refused.value) == "M must be > 0, got -1.0"
    assert e.error_pane.visible and e.error_pane.object == e.error
    assert e.trajectory is good  # the last good run stays on the page
    assert np.asarray(e.source.data["v1"]).tolist() == good.v1.tolist()

    e.param_widgets["M"].value = fig3.params.M
    e.param_widgets["c2"].value = -fig3.params.c1  # S1 = c1 (cos phi - 1) vanishes at phi = 0
    e.wait()
    with pytest.raises(SingularControlError) as singular:
        rr.simulate(changed.params.replace(c2=-2.0), changed.control, 1.0)
    assert e.error == str(singular.value)
    assert_same_run(e.trajectory, good)

    e.param_widgets["c2"].value = fig3.params.c2
    e.wait()
    assert e.error == "" and not e.error_pane.visible
    assert_same_run(e.trajectory, library_run(changed))


def test_fourier_kind_starts_from_the_same_phi_and_presets_reload():
    e = Explorer(preset="fig4b")
    harmonic = e.trajectory
    e.kind.value = "fourier"
    e.wait()
    assert isinstance(e.problem.control, rr.Fourier)
    t = np.linspace(0, 20, 101)
    h = rr.preset("fig4b").control
    np.testing.assert_allclose(e.problem.control.phi(t), h.phi(t), rtol=0, atol=1e-15)
    np.testing.assert_allclose(e.trajectory.v1, harmonic.v1, rtol=1e-8, atol=1e-8)
    e.fourier_widgets["cos"].value = "0.1, x"
    e.wait()
    assert e.error == "cos[1] must be a real number, got 'x'"

    e.load_preset("fig9")
    e.wait()
    assert e.error == "" and e.kind.value == "harmonic"
    assert_same_run(e.trajectory, library_run(rr.preset("fig9")))


def test_time_slider_moves_the_vehicle():
    e = Explorer(preset="fig5")
    traj = e.trajectory
    e.player.value = 100
    assert e.marker.data == {"x": [traj.x[100]], "y": [traj.y[100]]}
    assert e.vehicle.data == pb.vehicle_lines(traj, 100)
    assert all(span.location == traj.t[100] for span in e.spans)


def tab_titles(e: Explorer) -> list[str]:
    """The titles of the explorer's tabs, as the page's Bokeh model has them."""
    return [panel.title for panel in e.tabs.get_root().tabs]


def test_optional_columns_get_their_own_plots():
    """Columns beyond the base ones are plotted too, in tabs beside the motion's: the energy
    columns of every run under "hinge"; the wheel angles of a run with known wheel radii
    under "wheels", one figure for the four. All are fed by the same data source."""
    e = Explorer(preset="fig3")
    assert tab_titles(e) == ["motion", "hinge"]
    hinge = {pane.object.title.text: pane.object for pane in e.tabs.objects[1].objects}
    lines = {title: sorted(r.glyph.y for r in fig.renderers) for title, fig in hinge.items()}
    assert sorted(lines.values()) == [["dissipated", "kinetic_energy", "work"], ["power"],
                                      ["torque"]]
    # the hinge tab's own source: empty until the tab is opened, then this run's columns
    (hinge_source,) = {r.data_source for fig in hinge.values() for r in fig.renderers}
    assert hinge_source.name == "trajectory-hinge" and len(hinge_source.data["t"]) == 0
    assert set(e.source.data) == set(pb.BASE_COLUMNS)
    e.tabs.active = 1
    e.wait()  # the tab's columns are computed in a worker thread
    for column in ("t", "torque", "power", "work", "dissipated", "kinetic_energy"):
        np.testing.assert_array_equal(hinge_source.data[column], e.trajectory[column])
    e.tabs.active = 0
    base = len(e.spans)
    physical = rr.PhysicalParams(m1=1.0, m2=2.0, a1=0.5, a2=0.2, c1=2.0, c2=1.0, I1=0.3,
                                 I2=0.4, b1=0.5, b2=0.5, h1=0.2, h2=0.2)
    traj = rr.simulate(physical, rr.Harmonic(alpha=0.3, Omega=1.0), 10.0)
    wheels = ("phi11", "phi12", "phi21", "phi22")
    energy = ("torque", "power", "work", "dissipated", "kinetic_energy")
    assert set(pb.extra_columns(traj)) == {*wheels, *energy}
    from rollerracer.explorer.app import _Run

    e._apply_run(_Run(pb.inputs_from_preset("fig3"), e.problem, traj, 0.0))
    # the energy columns were already there for the preset's run; the wheels are new
    assert tab_titles(e) == ["motion", "hinge", "wheels"]
    (wheel_pane,) = e.tabs.objects[2].objects
    assert sorted(r.glyph.y for r in wheel_pane.object.renderers) == list(wheels)
    assert len(e.spans) == base + 1
    assert set(e.source.data) == set(pb.BASE_COLUMNS)
    e.tabs.active = 2
    e.wait()
    assert set(wheel_pane.object.renderers[0].data_source.data) == {"t", *wheels}


def test_a_tab_filled_late_never_shows_an_older_run():
    """A hidden tab's columns come from a worker thread; if they belong to a run that a newer
    one replaced meanwhile, they are dropped, and opening the tab gives the newer run's."""
    e = Explorer(preset="fig3")
    old = e.trajectory
    e.t_end.value = 20.0
    e.wait()
    assert e.trajectory is not old and e.trajectory.t[-1] == 20.0
    e._apply_fill("hinge", old, pb.plotted_columns(old, "hinge"))  # a late fill of the old
    assert len(e._tab_sources["hinge"].data["t"]) == 0
    e.tabs.active = 1
    e.wait()
    for column in ("t", "torque", "work"):
        np.testing.assert_array_equal(e._tab_sources["hinge"].data[column],
                                      e.trajectory[column])


def test_the_page_shows_the_models_the_explorer_updates():
    """The Bokeh document of the page holds the very table, sources and figures the
    explorer writes to (a copy would keep its first state), with the summary's rows."""
    from bokeh.document import Document
    from bokeh.models import ColumnDataSource, DataTable

    e = Explorer(preset="fig9")
    root = e.__panel__().get_root(Document())
    (table,) = root.select({"type": DataTable})
    assert table is e.summary_grid and table.view is e.summary_view
    shown = len(e.summary_view.filter.indices)
    assert 0 < shown < len(e.summary_source.data["key"]) and table.height == 26 * (shown + 1) + 4
    sources = {s.name: s for s in root.select({"type": ColumnDataSource}) if s.name}
    assert "trajectory-hinge" not in sources  # a dynamic tab: drawn when it is opened
    assert sources["trajectory"] is e.source and sources["summary"] is e.summary_source
    assert e.path_figure in set(root.select({"type": type(e.path_figure)}))


def test_browser_changes_reach_the_explorer_without_panel_s_delay():
    """Panel waits ``_debounce`` ms before it passes a browser change on; the explorer's
    inputs set it to 0. The check that Panel still reads that attribute guards the setting
    against a Panel release that renames it."""
    import inspect

    assert "self._debounce" in inspect.getsource(pn.reactive.Syncable._server_change)
    e = Explorer(preset="fig3")
    for widget in (e.param_widgets["J1"], e.harmonic_widgets["alpha"], e.t_end, e.engine,
                   e.initial_widgets["v1_0"], e.fourier_widgets["cos"]):
        parts = list(widget.select(pn.reactive.Syncable))
        assert parts and all(part._debounce == 0 for part in parts), widget


# ------------------------------------------------------------------------ the command
def test_explore_refuses_bad_options_in_one_line(capsys):
    code, _, err = run(capsys, "explore", "--no-browser", "--preset", "nope", "--port", "0")
    assert_one_line_error(code, err, "unknown preset 'nope'")
    code, _, err = run(capsys, "explore", "--no-browser", "--port", "70000")
    assert_one_line_error(code, err, "70000")
    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        code, _, err = run(capsys, "explore", "--no-browser", "--port", port)
    assert_one_line_error(code, err, f"127.0.0.1:{port}")


def test_explorer_renders_inline_in_a_notebook():
    """What Jupyter displays for the object: an HTML bundle holding the page's Bokeh document
    (the named data sources included), plus Panel's comm bundle for live updates."""
    import panel as pn

    pn.extension()
    bundle, _ = Explorer(preset="fig8")._repr_mimebundle_()
    assert "application/vnd.holoviews_exec.v0+json" in bundle
    html = bundle["text/html"]
    assert all(f'"name":"{name}"' in html.replace(" ", "")
               for name in ("trajectory", "vehicle", "summary"))


# ------------------------------------------------------------- the scenario on the page
def test_a_physical_preset_shows_its_physical_parameters_with_units():
    """Explorer(preset="toy", m1=30): the body inputs are the physical fields with their SI
    units, the run is rr.simulate of the overridden scenario, the axes, the summary's units
    and the title say so, and the download is that scenario."""
    e = Explorer(preset="toy", m1=30)
    scenario = rr.preset("toy").scenario.with_overrides({"m1": 30})
    assert e.scenario == scenario and e.scenario.label == "custom, from toy with m1=30"
    assert list(e.param_widgets) == list(PHYSICAL_KEYS)
    assert e.param_widgets["m1"].value == 30 and e.param_widgets["m1"].name == "m1 [kg]"
    assert e.param_widgets["I1"].name == "I1 [kg m^2]"
    assert all(w.visible for w in e.param_widgets.values())
    assert not any(w.visible for w in e.reduced_widgets.values())
    assert e.t_end.name == "t_end [s]" and e.harmonic_widgets["Omega"].name == "Omega [rad/s]"
    assert_same_run(e.trajectory, rr.simulate(scenario, engine=pb.DEFAULT_ENGINE,
                                              samples=pb.DEFAULT_SAMPLES))
    assert e.trajectory.units == "SI"
    assert [f.yaxis.axis_label for f in e.time_figures.values()] == [
        "v1 [m/s]", "omega [rad/s]", "lambda [N]"]
    assert e.path_figure.xaxis.axis_label == "x [m]"
    assert e.time_figures["v1"].xaxis.axis_label == "t [s]"
    units = dict(zip(e.summary_source.data["key"], e.summary_source.data["unit"], strict=True))
    assert units["period"] == "s" and units["speed_gain_per_period"] == "m/s"
    assert "custom, from toy with m1=30" in e.title_pane.object
    assert "SI units" in e.title_pane.object and "Dimensionless" not in e.title_pane.object
    assert Scenario.loads(e.config_text()) == scenario
    # a slider step changes the provenance by value
    e.param_widgets["I2"].value = 0.03
    e.wait()
    assert e.scenario.label == "custom, from toy with m1=30, I2=0.03"
    assert "I2=0.03" in e.title_pane.object


def test_a_paper_preset_keeps_its_reduced_inputs_without_units():
    e = Explorer(preset="fig9", J1=10)
    assert e.scenario == rr.preset("fig9").scenario.with_overrides({"J1": 10})
    assert e.scenario.label == "custom, from fig9 with J1=10"
    assert list(e.param_widgets) == list(PARAM_KEYS) and e.param_widgets["J1"].value == 10
    assert e.param_widgets["J1"].name == "J1" and e.t_end.name == "t_end"
    assert not any(w.visible for w in e.physical_widgets.values())
    assert [f.yaxis.axis_label for f in e.time_figures.values()] == ["v1", "omega", "lambda"]
    assert set(e.summary_source.data["unit"]) == {""}
    assert "custom, from fig9 with J1=10" in e.title_pane.object
    assert "Dimensionless" in e.title_pane.object
    assert e.mu.disabled and "toy" in e.mu_note.object
    assert "with J1=10" in e.config_text().splitlines()[0]
    # a preset switch swaps the inputs, their units and ranges, and drops the overrides
    e.load_preset("toy")
    e.wait()
    assert e.scenario == rr.preset("toy").scenario and e.scenario.label == "preset toy"
    assert e.param_widgets["m1"].name == "m1 [kg]" and not e.mu.disabled
    m1 = e.param_widgets["m1"]
    assert (m1.start, m1.end) == pb.slider_range("m1", 22.0)[:2]
    e.load_preset("fig3")
    e.wait()
    assert e.scenario == rr.preset("fig3").scenario and e.param_widgets["J1"].visible


def test_keyword_overrides_are_checked_by_the_library():
    from rollerracer.errors import ConfigError

    with pytest.raises(ConfigError, match="unknown key.*'m1'.*allowed keys: J1"):
        Explorer(preset="fig9", m1=3.0)
    with pytest.raises(ConfigError, match="unknown key.*'warp'"):
        Explorer(preset="toy", warp=1)
    with pytest.raises(InvalidParameterError, match="m1 must be > 0, got -1"):
        Explorer(preset="toy", m1=-1)
    with pytest.raises(InvalidParameterError, match="physical racer"):
        Explorer(preset="fig9", mu=0.3)
    e = Explorer(preset="toy", t_end=2.0, mu=0.25, N1=180.0, N2=70.0)
    assert e.scenario.floor == Coulomb(0.25, normal_loads=(180.0, 70.0))
    assert e.trajectory.engine == "skidding"  # the engine follows the floor


def test_mu_switches_the_floor_and_the_engine():
    """mu > 0 puts the toy on a Coulomb floor (weight split with g = 9.81) and selects the
    skidding engine; clearing it gives the knife edges and the default engine back."""
    e = Explorer(preset="toy", t_end=2.0)
    assert e.scenario.floor is None and e.engine.value == pb.DEFAULT_ENGINE
    e.mu.value = 0.3
    e.wait()
    floored = rr.preset("toy").scenario.with_overrides({"t_end": 2.0, "mu": 0.3})
    assert e.error == "" and e.scenario == floored
    assert e.scenario.floor == Coulomb(0.3, gravity=9.81)
    assert e.engine.value == "skidding" and e.trajectory.engine == "skidding"
    assert_same_run(e.trajectory, rr.simulate(floored, engine="skidding",
                                              samples=pb.DEFAULT_SAMPLES))
    assert "slip1" in e.trajectory.columns and "more" in tab_titles(e)
    assert e.summary_source.data["key"][-1] == "floor"
    assert "[floor]" in e.config_text()
    e.mu.value = -0.5
    e.wait()
    assert e.error == "mu must be >= 0, got -0.5" and e.scenario == floored
    e.mu.value = None
    e.wait()
    assert e.error == "" and e.scenario.floor is None
    assert e.engine.value == pb.DEFAULT_ENGINE and e.trajectory.engine == pb.DEFAULT_ENGINE
