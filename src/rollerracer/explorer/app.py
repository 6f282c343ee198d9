"""The explorer page: Panel widgets and Bokeh figures around :mod:`.problem`.

:class:`Explorer` is one page (one per browser session on the server, one per notebook cell).
Every input change asks for a recomputation; the run and the ``analyze`` summary are computed
in two background threads (:class:`_Latest`), each working on the newest request only, so a
dragged slider never queues stale runs and the page stays responsive. Results are handed back
to the Bokeh document on its own event loop. A value the library refuses shows the library's
one-line message and keeps the last good result on the page.

The plotted data live in Bokeh ``ColumnDataSource`` s named ``trajectory`` (the base columns of
the run: the path and the "motion" tab), ``trajectory-hinge`` and the like (t and the columns of
another tab, filled while that tab is shown), ``vehicle`` (the segments drawn at the chosen
time), ``hinge`` (the marker at P) and ``summary`` (key, value rows), so a browser test can read
exactly what is drawn.

The page edits a paper preset in the reduced parameters of (2.6), dimensionless, and a physical
preset (``toy``) in its physical parameters, in its units (SI): every input label, axis and
summary row carries the unit of the scenario's unit system, and the title says what was run
(the scenario's provenance, "custom, from fig9 with J1=10").
"""

from __future__ import annotations

import io
import re
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from typing import Any

import numpy as np
import panel as pn
from bokeh.models import CDSView, ColumnDataSource, DataTable, IndexFilter, Span, TableColumn
from bokeh.plotting import figure

from ..errors import RollerRacerError
from ..io import PHYSICAL_KEYS
from ..presets import Preset, preset, preset_names
from ..scenario import Scenario
from ..trajectory import Trajectory
from . import problem as pb

__all__ = ["Explorer", "PARAM_SLIDERS", "CONTROL_SLIDERS"]

#: (start, end, step) of the slider of each reduced body parameter (the paper's presets; a
#: physical preset's sliders reach a factor 4 around its values: problem.slider_range); the
#: box beside a slider takes any value, even outside the range (the library decides what is
#: allowed).
PARAM_SLIDERS: dict[str, tuple[float, float, float]] = {
    "J1": (0.1, 100.0, 0.1), "J2": (-50.0, 50.0, 0.1), "M": (0.1, 20.0, 0.1),
    "c1": (-10.0, 10.0, 0.05), "c2": (-10.0, 10.0, 0.05), "delta": (-50.0, 50.0, 0.1),
    "eps": (-20.0, 20.0, 0.1), "k1": (0.0, 2.0, 0.01), "k2": (0.0, 2.0, 0.01),
    "b1": (0.0, 5.0, 0.05), "b2": (0.0, 5.0, 0.05),
}  # fmt: skip
#: The same for the scalars of the two kinds of control.
CONTROL_SLIDERS: dict[str, tuple[float, float, float]] = {
    "alpha": (-3.0, 3.0, 0.01), "Omega": (0.05, 10.0, 0.05), "beta": (-3.15, 3.15, 0.01),
    "a0": (-3.15, 3.15, 0.01),
}  # fmt: skip
T_END_SLIDER = (1.0, 5000.0, 1.0)
#: the time figures of the motion tab: (axis name, column whose unit the axis has)
TIME_AXES: dict[str, tuple[str, str]] = {
    "v1": ("v1", "v1"), "omega": ("omega", "omega"), "lambda": ("lambda", "lambda1"),
}
#: frames a play-through of a run takes
PLAY_FRAMES = 200
#: values longer than this many characters are shown below the summary table, not in it
LONG_TEXT = 40
#: Panel waits 50 ms after a change from the browser before it tells the watchers, to merge a
#: burst of changes; the explorer keeps only the newest request anyway (:class:`_Latest`), so
#: its inputs pass changes on at once (the wait was a sixth of a slider's latency in
#: benchmarks/bench_explorer.py).
INPUT_DEBOUNCE_MS = 0
#: A run that is on the page within this many milliseconds shows no busy indicator: showing and
#: hiding it costs the browser two re-renders while it waits for the plots. Longer runs show it.
BUSY_DELAY_MS = 250
PALETTE = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b")
#: The busy indicator: a ring turned by CSS inside a fixed-size HTML pane, in 8 steps a turn
#: (a smooth turn makes a browser without GPU redraw 60 times a second, which took about a
#: sixth of a core from the page it waits for).
SPINNER_CSS = """
.rr-spin { width: 20px; height: 20px; margin: 2px; box-sizing: border-box; border-radius: 50%;
           border: 3px solid #d8d8d8; border-top-color: #1f77b4;
           animation: rr-spin 1s steps(8) infinite; }
@keyframes rr-spin { to { transform: rotate(360deg); } }
"""


class _Spinner(pn.pane.HTML):
    """A busy indicator whose state is its HTML content, not its CSS classes.

    Panel's LoadingSpinner switches CSS classes, and a class change of any Bokeh layout
    element makes the browser lay out the whole page again (about a third of the browser's
    work per update, measured in benchmarks/bench_explorer.py); a new content does not.
    """

    def __init__(self) -> None:
        super().__init__("", width=24, height=24, margin=(5, 5), stylesheets=[SPINNER_CSS],
                         css_classes=["rr-spinner"])

    @property
    def busy(self) -> bool:
        """Whether the ring turns."""
        return bool(self.object)

    @busy.setter
    def busy(self, value: bool) -> None:
        self.object = '<div class="rr-spin"></div>' if value else ""


@dataclass(frozen=True)
class _Run:
    """A finished run: the inputs it came from, the problem, the trajectory, how long it took,
    and the plotted columns by tab (computed in the worker: the deferred energy columns are a
    second integration that must not block the page's event loop; None: computed when drawn)."""

    inputs: pb.Inputs
    problem: Preset
    traj: Trajectory
    seconds: float
    data: dict[str, dict[str, np.ndarray]] | None = None


class _Latest:
    """One background thread that runs ``work`` on the newest submitted item only.

    ``submit`` never blocks: while ``work`` runs, newer items replace the waiting one, so a
    burst of requests costs at most one extra run. Exceptions of ``work`` are its own business
    (the explorer's workers catch everything and report it on the page).
    """

    def __init__(self, work: Callable[[Any], None], on_idle: Callable[[], None]):
        self._work = work
        self._on_idle = on_idle
        self._lock = threading.Lock()
        self._pending: Any = None
        self._has_pending = False
        self._busy = False

    @property
    def busy(self) -> bool:
        with self._lock:
            return self._busy or self._has_pending

    def submit(self, item: Any) -> None:
        with self._lock:
            self._pending, self._has_pending = item, True
            if self._busy:
                return
            self._busy = True
        threading.Thread(target=self._loop, name="rollerracer-explorer", daemon=True).start()

    def _loop(self) -> None:
        while True:
            with self._lock:
                if not self._has_pending:
                    self._busy = False
                    break
                item, self._pending, self._has_pending = self._pending, None, False
            self._work(item)
        self._on_idle()


def _respond_at_once(widget: pn.widgets.Widget) -> None:
    """Make ``widget`` (and the widgets it is made of) pass browser changes on without delay.

    Panel has no public setting for this; ``_debounce`` is the class attribute its
    ``Syncable`` reads (tests/explorer/test_explorer_app.py checks that it still exists).
    """
    for part in widget.select(pn.reactive.Syncable):
        part._debounce = INPUT_DEBOUNCE_MS


def _slider(name: str, value: float, spec: tuple[float, float, float]) -> pn.widgets.Widget:
    start, end, step = spec
    return pn.widgets.EditableFloatSlider(
        label=name, start=min(start, value), end=max(end, value), step=step, value=value,
        format="0[.]000", width=230, css_classes=[f"rr-{name}"],
    )  # fmt: skip


def _keep_ranges_in_browser(fig: figure) -> figure:
    """The browser fits the axes to the data; the server never reads the fitted ranges, so the
    browser does not send them back (a message per axis and run, each handled by the server)."""
    fig.x_range.syncable = False
    fig.y_range.syncable = False
    fig.toolbar.logo = None
    return fig


def _time_figure(title: str, y_label: str, x_range: Any = None, x_label: str = "t") -> figure:
    shared = {} if x_range is None else {"x_range": x_range}
    return _keep_ranges_in_browser(
        figure(title=title, height=210, sizing_mode="stretch_width", x_axis_label=x_label,
               y_axis_label=y_label, tools="pan,wheel_zoom,box_zoom,reset,save", **shared))


def _split_coefficients(text: str) -> list[str]:
    """``"0.1, 0.2 0.3"`` -> ``["0.1", "0.2", "0.3"]``; the library converts and checks them."""
    return [item for item in re.split(r"[,\s;]+", text or "") if item]


class Explorer(pn.viewable.Viewer):
    """The interactive explorer of one problem, as a Panel object.

    In a notebook, ``Explorer(preset="fig3")`` as the last expression of a cell renders the
    page inline; ``.servable()`` adds it to a ``panel serve`` app; ``rollerracer explore``
    serves one per browser session.

    Parameters
    ----------
    preset
        the preset shown first.
    engine
        the engine selected first (:data:`.problem.ENGINES`).
    **overrides
        flat changes of the preset's scenario, any key of its
        ``Scenario.override_keys()`` (``Explorer(preset="toy", m1=30, mu=0.3)``,
        ``Explorer(preset="fig9", J1=10)``); the keys the page has no input for (t0, N1,
        N2, gravity, phi_0, ...) stay in force until another preset is chosen.

    Raises
    ------
    RollerRacerError
        an unknown preset, engine or key (the message names it and lists
        the allowed keys), or a value the library refuses.

    Attributes
    ----------
    problem
        (read-only, as the attributes below, for scripts and tests)
        the problem of the result on the page (a validated Preset).
    scenario
        its :class:`~rollerracer.scenario.Scenario` (what was run).
    trajectory
        the trajectory on the page.
    summary
        the ``analyze`` result on the page, or None while it is computed.
    error
        the message of the last refused input, or "" after a good one.
    """

    def __init__(self, preset: str = "fig3", engine: str = pb.DEFAULT_ENGINE,
                 **overrides: Any):
        super().__init__()
        initial = pb.inputs_from_overrides(preset, overrides, engine=engine)
        first = pb.build_problem(initial)  # a bad preset or value raises here, before a widget
        self._doc = pn.state.curdoc
        self._loading = False
        self.problem: Preset = first
        self.trajectory: Trajectory | None = None
        self.summary = None
        self.error = ""
        self._extra: tuple[Any, ...] = ()  # the extra figures shown and their unit system
        self._units = ""  # the unit system of the axis labels
        self._shown: float | None = None  # the time at which the vehicle is drawn
        self._first = True
        self._summary_due = False
        self._first_inputs = initial
        self._build_widgets(initial)
        self._build_figures()
        self._layout = self._build_layout()
        self._runs = _Latest(self._compute_run, partial(self._schedule, self._idle))
        self._summaries = _Latest(self._compute_summary, partial(self._schedule, self._idle))
        self._fills = _Latest(self._compute_fill, partial(self._schedule, self._idle))
        # The first result is computed before the page is shown, so it never opens empty.
        started = time.perf_counter()
        traj = pb.run(first, engine=initial.engine, samples=initial.samples)
        self._apply_run(_Run(initial, first, traj, time.perf_counter() - started))
        self._apply_summary(first, pb.summarize(first))

    # ------------------------------------------------------------------ widgets and layout
    def _build_widgets(self, inputs: pb.Inputs) -> None:
        w = pn.widgets
        self.preset_select = w.Select(label="preset", options=list(preset_names()),
                                      value=inputs.preset, width=230,
                                      css_classes=["rr-preset"])
        self.description = pn.pane.Markdown("", width=480)
        # The reduced body inputs exist from the start, the physical ones from the first
        # physical preset on (_physical_inputs: a page of the paper's presets stays as light
        # as before); the preset's kind shows one set, and param_widgets is the set shown
        # (its keys are those of problem.vehicle_keys).
        self.reduced_widgets = {k: _slider(k, 1.0, spec) for k, spec in PARAM_SLIDERS.items()}
        self.physical_widgets: dict[str, Any] = {}
        self.param_widgets: dict[str, Any] = self.reduced_widgets
        self.mu = w.FloatInput(label="mu (Coulomb floor; empty: knife edges)", value=None,
                               width=230, css_classes=["rr-mu"])
        self.mu_note = pn.pane.Markdown("", width=230, css_classes=["rr-mu-note"])
        control = dict(inputs.control)
        self.kind = w.RadioButtonGroup(label="control", options=["harmonic", "fourier"],
                                       value=control["kind"], width=230)
        self.harmonic_widgets = {
            k: _slider(k, float(control.get(k, 0.0 if k != "Omega" else 1.0)),
                       CONTROL_SLIDERS[k]) for k in ("alpha", "Omega", "beta")
        }
        self.fourier_widgets: dict[str, Any] = {
            "Omega": _slider("Omega", float(control.get("Omega", 1.0)), CONTROL_SLIDERS["Omega"]),
            "a0": _slider("a0", float(control.get("a0", 0.0)), CONTROL_SLIDERS["a0"]),
            "cos": w.TextInput(label="cos coefficients (n = 1, 2, ...)", width=230,
                               value=", ".join(repr(c) for c in control.get("cos", []))),
            "sin": w.TextInput(label="sin coefficients (n = 1, 2, ...)", width=230,
                               value=", ".join(repr(c) for c in control.get("sin", []))),
        }
        self.initial_widgets = {k: w.FloatInput(label=k, value=float(inputs.initial.get(k, 0.0)),
                                                width=110, css_classes=[f"rr-{k}"])
                                for k in pb.PAGE_INITIAL_KEYS}
        self.t_end = _slider("t_end", float(inputs.t_end), T_END_SLIDER)
        self.engine = w.Select(label="engine", options=list(pb.ENGINES), value=inputs.engine,
                               width=110, css_classes=["rr-engine"])
        self.samples = w.IntInput(label="samples", value=inputs.samples, start=2, end=100001,
                                  width=110, css_classes=["rr-samples"])
        # value 0 at first: the player's slider is drawn wrongly when created at a value above
        # 100, so the page moves it to the last sample once it is shown (_show_last).
        self.player = w.Player(label="time", start=0, end=max(int(inputs.samples) - 1, 1),
                               value=0, interval=60, css_classes=["rr-player"],
                               loop_policy="once", show_value=False, width=420,
                               visible_buttons=["first", "previous", "pause", "play", "next",
                                                "last"], visible_loop_options=[])
        self.time_label = pn.pane.Markdown("t = 0", width=160)
        self.spinner = _Spinner()
        self.status = pn.pane.Markdown("", css_classes=["rr-status"])
        self.error_pane = pn.pane.Alert("", alert_type="danger", visible=False,
                                        css_classes=["rr-error"])
        self.download_config = w.FileDownload(
            callback=self._config_file, filename="rollerracer-config.toml",
            label="download config (TOML)", color="primary", width=220)
        self.download_csv = w.FileDownload(
            callback=self._csv_file, filename="rollerracer-trajectory.csv",
            label="download trajectory (CSV)", color="primary", width=220)

        watched = [*self.reduced_widgets.values(), *self.harmonic_widgets.values(),
                   *self.fourier_widgets.values(), *self.initial_widgets.values(),
                   self.t_end, self.engine, self.samples]
        for widget in watched:
            _respond_at_once(widget)
            widget.param.watch(self._request, "value")
        _respond_at_once(self.mu)
        self.mu.param.watch(self._on_mu, "value")
        self.kind.param.watch(self._on_kind, "value")
        self.preset_select.param.watch(self._on_preset, "value")
        self.player.param.watch(self._on_time, "value")
        self._show_control_kind()
        self._extra_inputs = dict(inputs.extra)
        self._controls: pn.Column | None = None  # the column of inputs (_build_layout)

    def _build_figures(self) -> None:
        self.source = ColumnDataSource(data={c: [] for c in pb.BASE_COLUMNS}, name="trajectory")
        self.vehicle = ColumnDataSource(data={"xs": [], "ys": []}, name="vehicle")
        self.marker = ColumnDataSource(data={"x": [], "y": []}, name="hinge")
        self.summary_source = ColumnDataSource(data={"key": [], "value": [], "unit": []},
                                               name="summary")

        path = figure(title="path of the hinge P", height=420, sizing_mode="stretch_width",
                      match_aspect=True, x_axis_label="x", y_axis_label="y",
                      tools="pan,wheel_zoom,box_zoom,reset,save")  # fmt: skip
        _keep_ranges_in_browser(path)
        path.line("x", "y", source=self.source, color=PALETTE[0], line_width=1.5)
        path.multi_line("xs", "ys", source=self.vehicle, color="black", line_width=3)
        path.scatter("x", "y", source=self.marker, size=7, color=PALETTE[1])
        self.path_figure = path

        self.time_figures: dict[str, figure] = {}
        self.spans: list[Span] = []
        v1 = _time_figure("v1(t): speed of P along platform 1", "v1")
        shared = v1.x_range
        for key, fig, columns in (
            ("v1", v1, ("v1",)),
            ("omega", _time_figure("omega(t): angular velocity of platform 1", "omega", shared),
             ("omega",)),
            ("lambda", _time_figure("lambda1(t), lambda2(t): constraint reactions", "lambda",
                                    shared), ("lambda1", "lambda2")),
        ):
            self._draw_lines(fig, columns)
            self.time_figures[key] = fig
        self._shared_range = shared
        # The time plots in tabs: the browser draws only the figures of the tab shown, and
        # each drawn figure costs it about 10 ms per update (benchmarks/bench_explorer.py).
        # (Tab titles as (title, object) pairs: a named Column would name its Bokeh model,
        # and "hinge" is the name of the marker's data source.)
        motion = pn.Column(*[pn.pane.Bokeh(f, sizing_mode="stretch_width")
                             for f in self.time_figures.values()], sizing_mode="stretch_width")
        self.tabs = pn.Tabs(("motion", motion), dynamic=True, sizing_mode="stretch_width",
                            css_classes=["rr-tabs"])
        self._tab_names = ["motion"]
        self._tab_sources: dict[str, ColumnDataSource] = {}
        self._filled: set[str] = set()  # tabs whose sources hold the run on the page
        self.tabs.param.watch(self._on_tab, "active")

        # Short values in the table; sentences (e.g. motion_basis) below it, where they wrap.
        self.summary_view = CDSView(filter=IndexFilter(indices=[]))
        self.summary_grid = DataTable(source=self.summary_source, view=self.summary_view,
                                      columns=[TableColumn(field="key", title="quantity",
                                                           width=190),
                                               TableColumn(field="value", title="value",
                                                           width=200),
                                               TableColumn(field="unit", title="unit",
                                                           width=80)],
                                      index_position=None, height=300, width=470,
                                      name="summary-table")  # fmt: skip
        self.summary_table = pn.pane.Bokeh(self.summary_grid)
        self.summary_notes = pn.pane.Markdown("", width=470)

    def _draw_lines(self, fig: figure, columns: tuple[str, ...],
                    source: ColumnDataSource | None = None) -> None:
        """Lines of ``columns`` against t from ``source`` (the trajectory source if None),
        and the time marker."""
        for i, column in enumerate(columns):
            legend = {"legend_label": column} if len(columns) > 1 else {}
            fig.line("t", column, source=source or self.source, color=PALETTE[i % len(PALETTE)],
                     line_width=1.5, **legend)
        if len(columns) > 1:
            fig.legend.location = "top_left"
        self._add_span(fig)

    def _add_span(self, fig: figure) -> None:
        name = "time-marker" if not self.spans else None  # one named: tests read it
        span = Span(location=0.0, dimension="height", line_color="gray", line_dash="dashed",
                    name=name)
        fig.add_layout(span)
        self.spans.append(span)

    def _build_layout(self) -> pn.viewable.Viewable:
        controls = pn.Column(
            pn.pane.Markdown("### Problem"), self.preset_select, self.description,
            pn.pane.Markdown("### Body"), *self.reduced_widgets.values(),
            pn.pane.Markdown("### Floor"), self.mu, self.mu_note,
            pn.pane.Markdown("### Control phi(t)"), self.kind,
            *self.harmonic_widgets.values(), *self.fourier_widgets.values(),
            pn.pane.Markdown("### Initial state and run"),
            pn.Row(*list(self.initial_widgets.values())[:2]),
            pn.Row(*list(self.initial_widgets.values())[2:]),
            self.t_end, pn.Row(self.engine, self.samples),
            width=260,
        )  # fmt: skip
        self._controls = controls
        self._loading = True
        try:
            self._set_inputs(self._first_inputs)
        finally:
            self._loading = False
        panes = pn.Column(
            pn.Row(self.spinner, self.status),
            self.error_pane,
            pn.Row(self.player, self.time_label),
            pn.pane.Bokeh(self.path_figure, sizing_mode="stretch_width"),
            self.tabs,
            sizing_mode="stretch_width",
        )
        side = pn.Column(pn.pane.Markdown("### analyze"), self.summary_table,
                         self.summary_notes, self.download_config, self.download_csv,
                         width=480)
        self.title_pane = pn.pane.Markdown("", sizing_mode="stretch_width",
                                           css_classes=["rr-title"])
        body = pn.Row(controls, panes, side, sizing_mode="stretch_width")
        return pn.Column(self.title_pane, body, sizing_mode="stretch_width")

    def __panel__(self) -> pn.viewable.Viewable:
        if self._doc is None:
            self._doc = pn.state.curdoc
        pn.state.onload(self._show_last)
        return self._layout

    def _show_last(self) -> None:
        self.player.value = self.player.end

    # --------------------------------------------------------------------------- inputs
    def inputs(self) -> pb.Inputs:
        """The current values of the inputs."""
        if self.kind.value == "harmonic":
            control = {"kind": "harmonic",
                       **{k: w.value for k, w in self.harmonic_widgets.items()}}
        else:
            f = self.fourier_widgets
            control = {"kind": "fourier", "Omega": f["Omega"].value, "a0": f["a0"].value,
                       "cos": _split_coefficients(f["cos"].value),
                       "sin": _split_coefficients(f["sin"].value)}
        return pb.Inputs(
            preset=self.preset_select.value,
            params={k: w.value for k, w in self.param_widgets.items()},
            control=control,
            initial={k: w.value for k, w in self.initial_widgets.items()},
            t_end=self.t_end.value,
            engine=self.engine.value,
            samples=self.samples.value,
            mu=self.mu.value,
            extra=dict(self._extra_inputs),
        )

    def _request(self, *events: Any) -> None:
        if self._loading:
            return
        self._runs.submit(self.inputs())
        self._schedule(partial(self._show_busy, self._runs), delay_ms=BUSY_DELAY_MS)

    def _working(self) -> bool:
        return self._runs.busy or self._summaries.busy or self._summary_due or self._fills.busy

    def _show_busy(self, work: _Latest) -> None:
        """Show the busy indicator if ``work``, asked for :data:`BUSY_DELAY_MS` ago, goes on."""
        if work.busy and not self.spinner.busy:
            self.spinner.busy = True
            if work is self._runs:  # the plots wait (a summary alone leaves them current)
                self.status.object = "computing ..."

    def _on_preset(self, event: Any) -> None:
        self.load_preset(event.new)

    def load_preset(self, name: str) -> None:
        """Set every input to the preset ``name`` and recompute once (the keyword overrides
        of the constructor are dropped; the engine switches as the floor asks:
        problem.engine_for_floor)."""
        inputs = pb.inputs_from_preset(name, engine=self.engine.value,
                                       samples=self.samples.value)
        self._extra_inputs = {}
        self._loading = True
        try:
            self._set_inputs(inputs)
            self.engine.value = pb.engine_for_floor(self.engine.value, inputs.mu is not None)
        finally:
            self._loading = False
        self._request()

    def _set_inputs(self, inputs: pb.Inputs) -> None:
        """Set every input to ``inputs``: the body inputs of its preset's kind (physical or
        reduced) with ranges around the preset's values, and every label in its units."""
        base = preset(inputs.preset)
        system = base.units
        if self.preset_select.value != inputs.preset:
            self.preset_select.value = inputs.preset
        physical = base.physical is not None
        keys = pb.vehicle_keys(base)
        if physical:
            self._physical_inputs()
        for group, shown in ((self.reduced_widgets, not physical),
                             (self.physical_widgets, physical)):
            for k, widget in group.items():
                widget.visible = shown and k in keys
        self.param_widgets = {k: (self.physical_widgets if physical else self.reduced_widgets)[k]
                              for k in keys}
        reference = base.scenario.vehicle.as_dict()
        for k, widget in self.param_widgets.items():
            spec = pb.slider_range(k, float(reference[k])) if physical else PARAM_SLIDERS[k]
            widget.name = pb.input_label(k, system)
            self._set(widget, float(inputs.params[k]), spec)
        control = dict(inputs.control)
        self.kind.value = control["kind"]
        group = self.harmonic_widgets if control["kind"] == "harmonic" else {
            k: self.fourier_widgets[k] for k in ("Omega", "a0")}
        for k, widget in group.items():
            self._set(widget, float(control[k]), CONTROL_SLIDERS[k])
        if control["kind"] == "fourier":
            for k in ("cos", "sin"):
                self.fourier_widgets[k].value = ", ".join(repr(c) for c in control[k])
        for k, widget in self.initial_widgets.items():
            widget.value = float(inputs.initial.get(k, 0.0))
        self._set(self.t_end, float(inputs.t_end), T_END_SLIDER)
        labelled = [*self.harmonic_widgets.items(), ("Omega", self.fourier_widgets["Omega"]),
                    ("a0", self.fourier_widgets["a0"]), *self.initial_widgets.items(),
                    ("t_end", self.t_end)]
        for k, widget in labelled:
            widget.name = pb.input_label(k, system)
        self.mu.value = inputs.mu
        self.mu.disabled = not physical
        self.mu_note.object = "" if physical else (
            "A Coulomb floor needs a physical racer (masses and offsets): choose *toy*.")

    def _physical_inputs(self) -> None:
        """Create the physical body inputs (once) and put them below the reduced ones."""
        if self.physical_widgets:
            return
        self.physical_widgets = {k: _slider(k, 1.0, pb.slider_range(k, 1.0))
                                 for k in PHYSICAL_KEYS}
        for widget in self.physical_widgets.values():
            widget.visible = False
            _respond_at_once(widget)
            widget.param.watch(self._request, "value")
        assert self._controls is not None
        at = list(self._controls.objects).index(self.reduced_widgets["b2"]) + 1
        self._controls[at:at] = list(self.physical_widgets.values())

    @staticmethod
    def _set(widget: Any, value: float, spec: tuple[float, float, float]) -> None:
        widget.param.update(start=min(spec[0], value), end=max(spec[1], value), step=spec[2],
                            value=value)

    def _on_kind(self, event: Any) -> None:
        """Switch the control kind, starting the new one from the same phi(t) where possible."""
        self._show_control_kind()
        if self._loading:
            return
        h, f = self.harmonic_widgets, self.fourier_widgets
        self._loading = True
        try:
            if event.new == "fourier":  # alpha sin(Omega t) + beta as a Fourier series
                f["Omega"].value, f["a0"].value = h["Omega"].value, h["beta"].value
                f["cos"].value, f["sin"].value = "", repr(h["alpha"].value)
        finally:
            self._loading = False
        self._request()

    def _show_control_kind(self) -> None:
        harmonic = self.kind.value == "harmonic"
        for widget in self.harmonic_widgets.values():
            widget.visible = harmonic
        for widget in self.fourier_widgets.values():
            widget.visible = not harmonic

    def _on_mu(self, event: Any) -> None:
        """A floor on or off: switch the engine to one that has it (problem.engine_for_floor)
        and recompute once."""
        if self._loading:
            return
        try:
            floor = pb.floor_given(event.new)
        except RollerRacerError:
            return self._request()  # the run shows the library's message
        self._loading = True
        try:
            self.engine.value = pb.engine_for_floor(self.engine.value, floor)
        finally:
            self._loading = False
        self._request()

    def _on_time(self, event: Any) -> None:
        self._draw_time(event.new)

    # ------------------------------------------------------------------ background work
    def _schedule(self, callback: Callable[[], None], delay_ms: int = 0) -> None:
        """Run ``callback`` on the document's event loop (with its lock) when served, after
        ``delay_ms``; at once in a notebook."""
        doc = self._doc
        if doc is None or doc.session_context is None:
            callback()
        elif delay_ms > 0:
            doc.add_timeout_callback(callback, delay_ms)
        else:
            doc.add_next_tick_callback(callback)

    def _compute_run(self, inputs: pb.Inputs) -> None:
        started = time.perf_counter()
        try:
            problem = pb.build_problem(inputs)
            traj = pb.run(problem, engine=inputs.engine, samples=inputs.samples)
            data = {tab: pb.plotted_columns(traj, tab) for tab in {"motion", self._shown_tab}}
        except RollerRacerError as exc:
            self._schedule(partial(self._apply_error, str(exc)))
            return
        except Exception as exc:  # noqa: BLE001 - the page reports it and the server lives on
            self._schedule(partial(self._apply_error, f"unexpected {type(exc).__name__}: {exc}"))
            return
        run = _Run(inputs, problem, traj, time.perf_counter() - started, data)
        self._summary_due = True  # keeps the spinner on until the summary is submitted
        self._schedule(partial(self._show_run, run))

    def _show_run(self, run: _Run) -> None:
        with pn.io.hold(self._doc):  # one message to the browser: one layout and paint there
            self._apply_run(run)
        # The summary starts on the next tick, once the run is written to the browser:
        # started earlier, its thread competes with the sending for the GIL and the cores.
        self._schedule(partial(self._start_summary, run.problem))

    def _start_summary(self, problem: Preset) -> None:
        self._summaries.submit(problem)
        self._summary_due = False
        self._schedule(partial(self._show_busy, self._summaries), delay_ms=BUSY_DELAY_MS)

    def _compute_summary(self, problem: Preset) -> None:
        try:
            result: Any = pb.summarize(problem)
        except Exception as exc:  # noqa: BLE001 - shown in the table, the run stays
            prefix = "" if isinstance(exc, RollerRacerError) else f"{type(exc).__name__}: "
            result = f"{prefix}{exc}"
        self._schedule(partial(self._apply_summary, problem, result))

    def _idle(self) -> None:
        if not self._working():
            self.spinner.busy = False

    # --------------------------------------------------------------------- drawing
    def _apply_error(self, message: str) -> None:
        self.error = message
        self.error_pane.object = message
        self.error_pane.visible = True
        self.status.object = "input refused: the plots show the last good result"

    def _apply_run(self, run: _Run) -> None:
        traj = run.traj
        self.problem, self.trajectory, self.error = run.problem, traj, ""
        self.error_pane.visible = False
        self.error_pane.object = ""
        self._show_units(traj)
        self._show_title(run.problem.scenario)
        data = run.data or {"motion": pb.plotted_columns(traj, "motion")}
        self.source.data = data["motion"]
        self._update_extra(traj)
        # The other tabs' sources get this run's columns if they came with it, else none
        # (filled when the tab is opened: see _fill_shown_tab); never an older run's.
        self._filled = {"motion"}
        for tab, tab_source in self._tab_sources.items():
            if tab in data:
                tab_source.data = data[tab]
                self._filled.add(tab)
            elif len(tab_source.data["t"]):
                tab_source.data = {c: [] for c in tab_source.data}
        self._fill_shown_tab()
        n = len(traj)
        player = self.player
        if player.value >= player.end or self._shown is None:  # follow the end of the run
            index = n - 1
        else:  # stay at the time shown before
            index = int(np.clip(np.searchsorted(traj.t, self._shown), 0, n - 1))
        if self._first:  # see _build_widgets: the player moves once the page is shown
            player.param.update(end=n - 1, step=max(1, n // PLAY_FRAMES))
            self._first = False
        else:
            player.param.update(end=n - 1, step=max(1, n // PLAY_FRAMES), value=index)
        self._draw_time(index)
        self.description.object = (
            f"**{run.problem.figure}**: {preset(run.inputs.preset).description}")
        self.status.object = (
            f"{traj.engine} engine, {n} samples, t_end = {traj.t[-1]:g}: "
            f"computed in {run.seconds * 1e3:.0f} ms")

    def _show_units(self, traj: Trajectory) -> None:
        """Axis labels in the run's units ("v1 [m/s]" in SI, "v1" for the paper's)."""
        if traj.units == self._units:
            return
        self._units = traj.units
        self.path_figure.xaxis.axis_label = pb.column_label(traj, "x")
        self.path_figure.yaxis.axis_label = pb.column_label(traj, "y")
        for key, fig in self.time_figures.items():
            fig.xaxis.axis_label = pb.column_label(traj, "t")
            name, column = TIME_AXES[key]
            fig.yaxis.axis_label = pb.column_label(traj, column, name)

    def _show_title(self, scenario: Scenario) -> None:
        """The title says what was run (the scenario's provenance) and in which units."""
        units = ("SI units (m, kg, s, N)" if scenario.units == "SI" else
                 "Dimensionless (the paper's reduced units)")
        text = (f"## Roller Racer explorer: {scenario.label}\nBizyaev, Borisov, Mamaev, "
                f"*Regular and Chaotic Dynamics* 23 (2018) 983-994. {units}; angles in radians.")
        if text == self.title_pane.object:
            return  # an unchanged pane sends nothing to the browser
        self.title_pane.object = text
        doc = self._doc
        if doc is not None and doc.session_context is not None:
            doc.title = f"Roller Racer explorer: {scenario.label}"

    def _apply_summary(self, problem: Preset, result: Any) -> None:
        if problem is not self.problem:
            return  # a newer run is on the page; its own summary follows
        if isinstance(result, str):
            self.summary = None
            rows = [("error", result)]
        else:
            self.summary = result
            rows = pb.summary_rows(result, problem.units, problem.floor)
        short = [i for i, (_, v) in enumerate(rows) if len(v) <= LONG_TEXT]
        # The table redraws its rows when the indices of its filter change, not when only
        # the data do (Bokeh 3.9: a new summary with as many short rows as the last one stayed
        # on screen with the old values), so the filter is emptied first, in a message of its
        # own. The indices change in place: a new filter model would make Bokeh walk the
        # whole document again (hundreds of milliseconds on the event loop).
        self.summary_view.filter.indices = []
        units = [pb.summary_unit(k, problem.units) if v != "(none)" else "" for k, v in rows]
        self.summary_source.data = {"key": [k for k, _ in rows], "value": [v for _, v in rows],
                                    "unit": units}
        self.summary_view.filter.indices = short
        self.summary_grid.height = 26 * (len(short) + 1) + 4
        self.summary_notes.object = "\n\n".join(
            f"**{k}**: {v}" for i, (k, v) in enumerate(rows) if i not in short)

    def _update_extra(self, traj: Trajectory) -> None:
        """Tabs for the columns beyond the base ones (pb.extra_figures), rebuilt only when the
        set of columns changes."""
        figures = pb.extra_figures(traj)
        if (figures, traj.units) == self._extra:
            return
        self._extra = (figures, traj.units)
        del self.spans[len(self.time_figures):]
        self._tab_sources: dict[str, ColumnDataSource] = {}
        tabs: dict[str, list[pn.pane.Bokeh]] = {}
        for tab, title, columns in figures:
            fig = _time_figure(title, pb.column_label(traj, columns[0],
                                                      columns[0] if len(columns) == 1 else ""),
                               self._shared_range, pb.column_label(traj, "t"))
            if tab not in self._tab_sources:  # the tab's own source: see _fill_shown_tab
                self._tab_sources[tab] = ColumnDataSource(name=f"trajectory-{tab}", data={
                    c: [] for c in ("t", *(c for t, _, cs in figures if t == tab for c in cs))})
            self._draw_lines(fig, columns, self._tab_sources[tab])
            tabs.setdefault(tab, []).append(pn.pane.Bokeh(fig, sizing_mode="stretch_width"))
        active = self.tabs.active
        self._tab_names = ["motion", *tabs]
        self.tabs[:] = [("motion", self.tabs.objects[0]), *[
            (tab, pn.Column(*panes, sizing_mode="stretch_width")) for tab, panes in tabs.items()]]
        self.tabs.active = active if active < len(self.tabs.objects) else 0

    @property
    def scenario(self) -> Scenario:
        """The scenario of the result on the page."""
        return self.problem.scenario

    @property
    def _shown_tab(self) -> str:
        return self._tab_names[min(self.tabs.active, len(self._tab_names) - 1)]

    def _on_tab(self, event: Any) -> None:
        self._fill_shown_tab()

    def _fill_shown_tab(self) -> None:
        """Give the tab shown the columns of the run on the page if its source lacks them.

        A run comes with the columns of the tab shown then; each other tab has a source of its
        own, emptied, and filled when the tab is opened: the hinge tab's energy columns are a
        second integration that most changes never need, and the browser draws a tab's figures
        only while it is shown (``dynamic`` tabs).
        """
        tab, traj = self._shown_tab, self.trajectory
        if traj is None or tab in self._filled:
            return
        self._filled.add(tab)  # asked for: the columns follow from the worker thread
        self._fills.submit((tab, traj))
        self._schedule(partial(self._show_busy, self._fills), delay_ms=BUSY_DELAY_MS)

    def _compute_fill(self, item: tuple[str, Trajectory]) -> None:
        """The columns of a tab opened after its run (worker thread: the energy integrals
        of a stiff run may take seconds, which the page's event loop must not wait for)."""
        tab, traj = item
        try:
            data = pb.plotted_columns(traj, tab)
        except Exception as exc:  # noqa: BLE001 - the page reports it and the server lives on
            kind = "" if isinstance(exc, RollerRacerError) else f"unexpected {type(exc).__name__}: "
            self._schedule(partial(self._apply_error, f"{kind}{exc}"))
            return
        self._schedule(partial(self._apply_fill, tab, traj, data))

    def _apply_fill(self, tab: str, traj: Trajectory, data: dict[str, np.ndarray]) -> None:
        if traj is self.trajectory and tab in self._tab_sources:  # else a newer run is shown
            self._tab_sources[tab].data = data

    def _draw_time(self, index: int) -> None:
        traj = self.trajectory
        if traj is None:
            return
        i = int(np.clip(index, 0, len(traj) - 1))
        self._shown = float(traj.t[i])
        self.vehicle.data = pb.vehicle_lines(traj, i)
        self.marker.data = {"x": [float(traj.x[i])], "y": [float(traj.y[i])]}
        for span in self.spans:
            span.location = float(traj.t[i])
        self.time_label.object = f"t = {traj.t[i]:.4g}"

    # --------------------------------------------------------------------- downloads
    def config_text(self) -> str:
        """The TOML configuration of the result on the page."""
        traj = self.trajectory
        engine = traj.engine if traj is not None else self.engine.value
        samples = len(traj) if traj is not None else self.samples.value
        return pb.config_text(self.problem, engine, samples)

    def _config_file(self) -> io.BytesIO:
        return io.BytesIO(self.config_text().encode("utf-8"))

    def _csv_file(self) -> io.BytesIO:
        assert self.trajectory is not None  # the constructor computes the first run
        return io.BytesIO(pb.csv_bytes(self.trajectory))

    # ------------------------------------------------------------------------ helpers
    def wait(self, timeout: float = 30.0) -> None:
        """Block until the background work is done (for scripts and notebooks)."""
        deadline = time.monotonic() + timeout
        while self._working():
            if time.monotonic() > deadline:
                raise TimeoutError(f"the explorer is still computing after {timeout:g} s")
            time.sleep(0.01)

