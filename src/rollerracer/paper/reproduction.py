"""Redraw every figure of the paper and compare it, number by number, with the printed one.

``reproduce(out_dir)`` writes one file per panel (``fig3a.png`` ... ``fig10c.png``, see
:data:`rollerracer.paper.panels.PANELS`), an animation ``fig5.gif``, the two figures of the
"beyond the paper" section (``hinge.png``, ``skidding.png``, :mod:`rollerracer.paper.beyond`)
and a report (``report.md`` and ``report.html`` with the figures embedded,
:mod:`rollerracer.paper.report`).
Where a figure disagrees with its readings, :mod:`rollerracer.paper.search` searches other
readings of its parameters; the identified misprints are run again at the accuracy of the
panels, and the report gives both counts: readings that agree as printed, and once the
identified misprints are applied.

Resumable: ``out_dir/manifest.json`` records the inputs of every panel (preset, span, sampling,
tolerances, formats, the readings measured on it, the library version) and the numbers
measured, the inputs and results of the search, and the inputs and numbers of the "beyond the
paper" figures; what is unchanged is not recomputed unless
``force=True``. Every file is written atomically.

Progress goes to stderr (:class:`rollerracer.progress.Progress`): the jobs are planned before
the first one ends -- every panel, the animation and the figures beyond the paper that are not
up to date, and one job per figure whose search may be needed (its search and the runs of its
identified misprint; a figure found to agree with the print counts as done at once) -- so the
total is known from the start: a bar on a terminal, one line per finished job elsewhere.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import time
from collections.abc import Mapping, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Self

import numpy as np

from .._validate import integer_at_least
from .._version import __version__
from ..analysis import analyze
from ..errors import InvalidParameterError, OutputError
from ..io import atomic_open, atomic_path
from ..plotting.animate import animate
from ..plotting.figures import paper_panel
from ..presets import preset
from ..progress import Progress
from ..simulation import simulate
from .beyond import FIGURES as BEYOND_FIGURES
from .beyond import beyond_blocks, beyond_files, beyond_inputs, beyond_job
from .comparison import Comparison, compare
from .metrics import measure
from .panels import ATOL, PANELS, RTOL, PanelRun, simulate_panel
from .readings import Reading, Variant, load_readings, load_variants
from .report import write_report
from .search import GROUPS, SEARCH_MODES, SearchResult, search_group, simulate_candidate

__all__ = ["FORMATS", "SEARCH_CHOICES", "ReproductionResult", "key_numbers", "reproduce"]

#: Output formats of the panels.
FORMATS = ("png", "svg", "pdf")
#: ``search`` arguments of :func:`reproduce`: a mode of :data:`SEARCH_MODES` or none
SEARCH_CHOICES = (*SEARCH_MODES, "none")
#: Tolerances of the runs behind the figures.
MANIFEST = "manifest.json"
#: The animation written by reproduce: preset, time span, seconds, frames per second.
ANIMATION = {"preset": "fig5", "t_end": 150.0, "duration": 8.0, "fps": 15, "samples": 6001}


@dataclass(frozen=True)
class ReproductionResult:
    """What :func:`reproduce` wrote and found.

    ``comparisons``: every reading against its panel as printed; ``corrected``: the readings
    of the figures with an identified misprint, against the run with it applied;
    ``checks``: the searches of the disagreeing figures; ``beyond``: the numbers of the
    "beyond the paper" figures, by figure (``"hinge"``, ``"skidding"``; empty when not drawn).
    """

    out_dir: Path
    files: tuple[Path, ...]
    comparisons: tuple[Comparison, ...]
    checks: tuple[SearchResult, ...]
    computed: tuple[str, ...]
    skipped: tuple[str, ...]
    report_md: Path
    report_html: Path
    panels: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)
    corrected: tuple[Comparison, ...] = ()
    beyond: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)

    @property
    def agreed(self) -> int:
        return sum(c.agrees for c in self.comparisons)

    @property
    def agreed_corrected(self) -> int:
        """Readings that agree once the identified misprints are applied."""
        fixed = {c.reading.signature(): c for c in self.corrected}
        return sum(fixed.get(c.reading.signature(), c).agrees for c in self.comparisons)


def key_numbers(run: PanelRun) -> dict[str, Any]:
    """The numbers of a panel the report lists besides the readings (from the run)."""
    traj = run.traj
    kind = run.spec.kind
    out: dict[str, Any] = {"t_end": run.t_end, "samples": len(traj), "engine": traj.engine,
                           "v2_start": traj.v2[0]}
    if kind == "v1":
        out.update(v1_end=traj.v1[-1], v1_max=traj.v1.max(), v1_min=traj.v1.min())
    elif kind == "multipliers":
        out.update(lambda1_max=traj.lambda1.max(), lambda1_min=traj.lambda1.min(),
                   lambda2_max=traj.lambda2.max(), lambda2_min=traj.lambda2.min(),
                   v1_end=traj.v1[-1])  # fmt: skip
    elif kind == "omega":
        out.update(omega_max=traj.omega.max(), omega_min=traj.omega.min(), v1_end=traj.v1[-1])
    else:
        out.update(x_min=traj.x.min(), x_max=traj.x.max(), y_min=traj.y.min(),
                   y_max=traj.y.max(), v1_end=traj.v1[-1], v1_max=np.abs(traj.v1).max(),
                   lambda1_absmax=np.abs(traj.lambda1).max(),
                   turn_times=[float(v) for v in run.turns[:6]],
                   turn_x=[float(np.interp(v, traj.t, traj.x)) for v in run.turns[:6]],
                   turns_total=len(run.turns))  # fmt: skip
    return {k: (float(v) if isinstance(v, (np.floating, float)) else v) for k, v in out.items()}


def _analysis(problem) -> dict[str, Any]:
    """The asymptotic numbers of :func:`rollerracer.analysis.analyze` that the report lists."""

    result = analyze(problem.params, problem.control, problem.t_end, **problem.initial).to_dict()
    keep = ("regime", "speed_gain_per_period", "mean_acceleration", "mean_G1", "omega_class",
            "v1_mean", "v1_min", "v1_max", "convergence_time", "circle_radius",
            "circle_centre")  # fmt: skip
    return {k: result[k] for k in keep if result.get(k) is not None}


def _hash(data: Any) -> str:
    return hashlib.sha256(json.dumps(data, sort_keys=True, default=str).encode()).hexdigest()[:16]


def _version() -> str:

    return __version__


def _panel_inputs(name: str, formats: Sequence[str], readings: Sequence[Reading]) -> dict:
    spec = PANELS[name]
    return {
        "version": _version(),
        "spec": dataclasses.asdict(spec),
        "preset": preset(spec.preset).as_config(),
        "rtol": RTOL,
        "atol": ATOL,
        "formats": list(formats),
        "readings": sorted(r.signature() for r in readings if r.figure == name),
    }


def _load_manifest(out_dir: Path) -> dict:
    try:
        data = json.loads((out_dir / MANIFEST).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    return data if isinstance(data, dict) else {}


def _save_manifest(out_dir: Path, manifest: dict) -> None:
    with atomic_open(out_dir / MANIFEST) as fh:
        json.dump(manifest, fh, indent=1, sort_keys=True, default=float)


def _save_figure(fig, path: Path, fmt: str) -> None:
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format=fmt)


def _check_choices(formats: Sequence[str], panels: Sequence[str] | None, search: str,
                   jobs: int | None) -> tuple[tuple[str, ...], tuple[str, ...]]:  # fmt: skip
    formats = tuple(dict.fromkeys(f.lower().lstrip(".") for f in formats))
    bad = [f for f in formats if f not in FORMATS]
    if bad or not formats:
        raise InvalidParameterError(
            f"unknown format(s) {', '.join(map(repr, bad)) or '(none)'}; "
            f"allowed: {', '.join(FORMATS)}"
        )
    names = tuple(PANELS) if panels is None else tuple(panels)
    unknown = [n for n in names if n not in PANELS]
    if unknown:
        raise InvalidParameterError(
            f"unknown panel(s) {', '.join(map(repr, unknown))}; available: {', '.join(PANELS)}"
        )
    if search not in SEARCH_CHOICES:
        raise InvalidParameterError(
            f"unknown search {search!r}; allowed: {', '.join(SEARCH_CHOICES)}"
        )
    if jobs is not None:
        integer_at_least("jobs", jobs, 1)
    return formats, names


def reproduce(
    out_dir: str | Path = "paper-figures",
    formats: Sequence[str] = ("png",),
    progress: bool = True,
    *,
    force: bool = False,
    animation: bool = True,
    beyond: bool = True,
    checks: bool = True,
    search: str = "quick",
    jobs: int | None = None,
    panels: Sequence[str] | None = None,
    readings: Sequence[Reading] | None = None,
) -> ReproductionResult:
    """Write every panel of the paper, one animation and the report into ``out_dir``.

    Parameters
    ----------
    out_dir
        the folder (created if missing).
    formats
        image formats of the panels, from :data:`FORMATS` (the report embeds PNG when
        written, else the first format).
    progress
        progress messages and bars on stderr.
    force
        recompute every panel, the animation and the search even when unchanged.
    animation
        write ``fig5.gif``.
    beyond
        draw the "beyond the paper" figures (``hinge``, ``skidding``: the hinge
        torque, power and a servo; the toy racer skidding) and add their section to the
        report.
    checks
        search other readings of the disagreeing figures (``False``: as
        ``search="none"``).
    search
        how much to search (a key of :data:`rollerracer.paper.search.SEARCH_MODES`:
        ``"quick"``, the default, or ``"full"``; or ``"none"``).
    jobs
        worker processes for the panels, the animation and the search (default: up
        to 2, one per CPU; 1 runs everything in this process).
    panels
        only these panels (default: all).
    readings
        the printed readings to compare with (default: the shipped file).

    Raises
    ------
    InvalidParameterError
        an unknown format, panel or search mode.
    OutputError
        ``out_dir`` cannot be created or written.
    """
    formats, names = _check_choices(formats, panels, search, jobs)
    out_dir = Path(out_dir)
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"cannot create folder {str(out_dir)!r}: {exc.strerror}") from None
    readings = load_readings() if readings is None else tuple(readings)
    mode = "none" if not checks else search
    jobs = min(2, os.cpu_count() or 1) if jobs is None else jobs
    with _Tasks(jobs) as tasks:
        run = _Run(out_dir, names, formats, readings, mode, force, tasks)
        run.start(animation, beyond)
        with Progress("reproduce", run.planned(), enabled=progress) as run.bar:
            while tasks.pending:
                run.finish(*tasks.next_done())
    comparisons = tuple(compare([r for r in readings if r.figure in names], run.values()))
    results = tuple(run.results[g.name] for g in GROUPS if g.name in run.results)
    corrected = run.corrected(results)


    numbers = {n: run.manifest["beyond"][n]["numbers"] for n in BEYOND_FIGURES} if beyond else {}
    image_fmt = "png" if "png" in formats else formats[0]
    extra = beyond_blocks(numbers, image_fmt) if beyond else []
    md, html_path = write_report(out_dir, names, formats, run.manifest, comparisons, results,
                                 corrected, extra)  # fmt: skip
    files = [out_dir / f"{n}.{fmt}" for n in names for fmt in formats]
    files += [out_dir / "fig5.gif"] if animation else []
    files += beyond_files(out_dir, formats) if beyond else []
    files += [md, html_path]
    return ReproductionResult(
        out_dir=out_dir, files=tuple(files), comparisons=comparisons, checks=results,
        computed=tuple(run.computed), skipped=tuple(run.skipped), report_md=md,
        report_html=html_path, panels={n: run.manifest["panels"][n] for n in names},
        corrected=corrected, beyond=numbers,
    )  # fmt: skip


def _timed(func: Any, *args: Any) -> tuple[Any, float]:
    """``func(*args)`` and the seconds it took (in the worker)."""
    start = time.perf_counter()
    value = func(*args)
    return value, time.perf_counter() - start


class _Tasks:
    """Jobs on ``jobs`` worker processes (or in this process for one, each run when its
    result is asked for), collected as they end with the seconds each took."""

    def __init__(self, jobs: int) -> None:
        self.pool = ProcessPoolExecutor(max_workers=jobs) if jobs > 1 else None
        self.pending: dict[Any, tuple] = {}
        self.serial: list[tuple[tuple, Any, tuple]] = []

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        if self.pool is not None:
            self.pool.shutdown(cancel_futures=True)

    def submit(self, key: tuple, func: Any, *args: Any) -> None:
        """Start ``func(*args)``; its result comes back from :meth:`next_done` with ``key``."""
        if self.pool is None:  # run when asked for, in order
            self.serial.append((key, func, args))
            self.pending[key] = key
        else:
            self.pending[self.pool.submit(_timed, func, *args)] = key

    def next_done(self) -> tuple[tuple, Any, float]:
        """The key, result and seconds of a finished job (an error of the job is raised
        here)."""
        if self.pool is None:
            key, func, args = self.serial.pop(0)
            del self.pending[key]
            value, seconds = _timed(func, *args)
        else:
            finished, _ = wait(self.pending, return_when=FIRST_COMPLETED)
            future = next(iter(finished))
            key = self.pending.pop(future)
            value, seconds = future.result()
        return key, value, seconds


def _panel_job(name: str, formats: Sequence[str], readings: Sequence[Reading],
               out_dir: str) -> dict:  # fmt: skip
    """Simulate, draw, save and measure one panel (in a worker)."""

    run = simulate_panel(name, rtol=RTOL, atol=ATOL)
    fig = paper_panel(name, run)
    for fmt in formats:
        _save_figure(fig, Path(out_dir) / f"{name}.{fmt}", fmt)
    return {
        "values": {r.signature(): measure(r, run) for r in readings if r.figure == name},
        "key": key_numbers(run),
        "analysis": _analysis(run.problem),
        "parameters": run.problem.as_config(),
    }


def _animation_job(out_dir: str) -> None:
    """Render ``fig5.gif`` (in a worker; no progress bar)."""

    p = preset(ANIMATION["preset"])
    traj = simulate(p.params, p.control, ANIMATION["t_end"], **p.initial,
                    samples=ANIMATION["samples"], rtol=RTOL, atol=ATOL)  # fmt: skip
    animate(traj, Path(out_dir) / "fig5.gif", fps=ANIMATION["fps"],
            duration=ANIMATION["duration"], progress=False,
            title=f"{p.figure}: {p.description}")  # fmt: skip


def _search_job(group, readings, variants, mode) -> dict:
    """Search one figure (in a worker)."""
    return search_group(group, readings, variants, SEARCH_MODES[mode]).to_dict()


def _corrected_job(panel: str, overrides: Mapping[str, float],
                   readings: Sequence[Reading]) -> dict[str, float]:  # fmt: skip
    """The readings of ``panel`` under an identified misprint, at the panels' accuracy."""
    run = simulate_candidate(panel, overrides, rtol=RTOL, atol=ATOL)
    return {r.signature(): measure(r, run) for r in readings if r.figure == panel}


class _Run:
    """The state of one :func:`reproduce`: what is cached, what is submitted, what came back.

    Every panel that is not up to date is submitted first (and the animation); a figure's
    search is submitted as soon as its panels are measured and one of its readings disagrees;
    the identified misprint of a search is run again as soon as the search ends. The manifest
    is saved after every finished job, so an interrupted run resumes where it stopped.

    Progress counts one job per submitted panel, animation and beyond figure, and one per
    figure whose search may be needed (:meth:`planned`); the search and misprint runs of a
    figure are one job, done when the last of them ends.
    """

    def __init__(self, out_dir, names, formats, readings, mode, force, tasks) -> None:
        self.out_dir, self.names, self.formats, self.readings = out_dir, names, formats, readings
        self.mode, self.force, self.tasks = mode, force, tasks
        self.bar: Progress | None = None
        #: the figure each search or misprint task belongs to
        self.owner: dict[tuple, str] = {}
        #: figures with tasks running: tasks still out, seconds of those done
        self.open: dict[str, list] = {}
        self.alone = 0
        self.manifest = _load_manifest(out_dir)
        for section in ("panels", "search", "corrected", "beyond"):
            self.manifest.setdefault(section, {})
        self.computed: list[str] = []
        self.skipped: list[str] = []
        self.measured: set[str] = set()
        self.results: dict[str, SearchResult] = {}
        self.waiting = [g for g in GROUPS if any(p in names for p in g.panels)]
        self.variants: tuple[Variant, ...] = load_variants()

    def start(self, animation: bool, beyond: bool = True) -> None:
        for name in self.names:
            inputs_hash = _hash(_panel_inputs(name, self.formats, self.readings))
            paths = [self.out_dir / f"{name}.{fmt}" for fmt in self.formats]
            entry = self.manifest["panels"].get(name, {})
            if (not self.force and entry.get("inputs_hash") == inputs_hash
                    and all(p.exists() for p in paths)):  # fmt: skip
                self.skipped.append(name)
                self.measured.add(name)
            else:
                self._submit(("panel", name, inputs_hash), _panel_job, name, self.formats,
                             self.readings, str(self.out_dir))  # fmt: skip
        if animation:
            gif = self.out_dir / "fig5.gif"
            key = _hash({"animation": ANIMATION,
                         "preset": preset(ANIMATION["preset"]).as_config()})  # fmt: skip
            if self.force or self.manifest.get("animation_hash") != key or not gif.exists():
                self._submit(("animation", key), _animation_job, str(self.out_dir))
        if beyond:
            self._start_beyond()
        self._start_searches()

    def _start_beyond(self) -> None:
        for name in BEYOND_FIGURES:
            key = _hash(beyond_inputs(name, self.formats))
            paths = [self.out_dir / f"{name}.{fmt}" for fmt in self.formats]
            entry = self.manifest["beyond"].get(name, {})
            if (self.force or entry.get("inputs_hash") != key
                    or not all(p.exists() for p in paths)):  # fmt: skip
                self._submit(("beyond", name, key), beyond_job, name, self.formats,
                             str(self.out_dir))  # fmt: skip

    def _submit(self, key: tuple, func: Any, *args: Any, group: str | None = None) -> None:
        """Submit a task: a job of its own, or one of the tasks of ``group``'s search job."""
        if group is None:
            self.alone += 1
        else:
            self.owner[key] = group
            self.open.setdefault(group, [0, 0.0])[0] += 1
        self.tasks.submit(key, func, *args)

    def planned(self) -> int:
        """The jobs of the run, once :meth:`start` has submitted what it can: the tasks of
        their own, the figures with search tasks out and the figures still waiting for their
        panels (each of which may need a search)."""
        waiting = len(self.waiting) if self.mode != "none" else 0
        return self.alone + len(self.open) + waiting

    def finish(self, key: tuple, value: Any, seconds: float) -> None:
        """Handle a finished task and report the job it ends."""
        self.handle(key, value)
        group = self.owner.pop(key, None)
        if group is None:
            label = "fig5.gif" if key[0] == "animation" else key[1]
            self._report(label, seconds)
            return
        state = self.open[group]
        state[0] -= 1
        state[1] += seconds
        if state[0] == 0:
            del self.open[group]
            self._report(f"{group} search", state[1])

    def _report(self, label: str, seconds: float | None = None) -> None:
        if self.bar is not None:
            self.bar.done(label, seconds)

    def handle(self, key: tuple, value: Any) -> None:
        """Record the result of a finished job and start what it makes ready."""
        kind = key[0]
        if kind == "panel":
            _, name, inputs_hash = key
            self.manifest["panels"][name] = {"inputs_hash": inputs_hash, **value}
            self.computed.append(name)
            self.measured.add(name)
            self._start_searches()
        elif kind == "animation":
            self.manifest["animation_hash"] = key[1]
        elif kind == "search":
            _, name, search_hash = key
            self.manifest["search"][name] = {"hash": search_hash, "result": value}
            self.results[name] = SearchResult.from_dict(value)
            self._start_corrected(self.results[name])
        elif kind == "beyond":
            _, name, inputs_hash = key
            self.manifest["beyond"][name] = {"inputs_hash": inputs_hash, "numbers": value}
        elif kind == "corrected":
            _, panel, corrected_hash, label = key
            self.manifest["corrected"][panel] = {"hash": corrected_hash, "label": label,
                                                 "values": value}  # fmt: skip
        _save_manifest(self.out_dir, self.manifest)

    def values(self) -> dict[str, float]:
        """The measured readings of every panel of the run."""
        out: dict[str, float] = {}
        for name in self.names:
            out.update(self.manifest["panels"][name]["values"])
        return out

    def _start_searches(self) -> None:
        if self.mode == "none":
            return
        for g in list(self.waiting):
            mine = [p for p in g.panels if p in self.names]
            if not all(p in self.measured for p in mine):
                continue
            self.waiting.remove(g)
            values = {k: v for p in mine for k, v in self.manifest["panels"][p]["values"].items()}
            if all(c.agrees for c in compare([r for r in self.readings if r.figure in mine],
                                              values)):  # fmt: skip
                self._report(f"{g.name} agrees, no search")
                continue
            key = self._search_hash(g)
            cached = self.manifest["search"].get(g.name, {})
            if not self.force and cached.get("hash") == key:
                self.results[g.name] = SearchResult.from_dict(cached["result"])
                self._start_corrected(self.results[g.name])
                if g.name not in self.open:
                    self._report(f"{g.name} search unchanged")
            else:
                self._submit(("search", g.name, key), _search_job, g, self.readings,
                             self.variants, self.mode, group=g.name)  # fmt: skip

    def _search_hash(self, g) -> str:
        mine = [r for r in self.readings if r.figure in g.panels]
        return _hash({"version": _version(), "group": dataclasses.asdict(g),
                      "settings": SEARCH_MODES[self.mode].to_dict(),
                      "readings": [dataclasses.asdict(r) for r in mine],
                      "variants": [dataclasses.asdict(v) for v in self.variants
                                   if v.figure in g.panels],
                      "presets": [preset(PANELS[p].preset).as_config()
                                  for p in g.panels]})  # fmt: skip

    def _corrected_hash(self, panel: str, overrides: Mapping[str, float]) -> str:
        return _hash({"version": _version(), "panel": panel, "overrides": dict(overrides),
                      "preset": preset(PANELS[panel].preset).as_config(), "rtol": RTOL,
                      "readings": sorted(r.signature() for r in self.readings
                                         if r.figure == panel)})  # fmt: skip

    def _start_corrected(self, result: SearchResult) -> None:
        cand = result.identified
        if cand is None:
            return
        for panel in result.group.panels:
            key = self._corrected_hash(panel, dict(cand.overrides))
            if self.force or self.manifest["corrected"].get(panel, {}).get("hash") != key:
                self._submit(("corrected", panel, key, cand.label), _corrected_job, panel,
                             dict(cand.overrides), self.readings,
                             group=result.group.name)  # fmt: skip

    def corrected(self, results: Sequence[SearchResult]) -> tuple[Comparison, ...]:
        """The readings of every figure with an identified misprint, against the run with it
        applied at the accuracy of the panels."""
        out: list[Comparison] = []
        for res in results:
            if res.identified is None:
                continue
            for panel in res.group.panels:
                values = self.manifest["corrected"][panel]["values"]
                out += compare([r for r in self.readings if r.figure == panel], values)
        return tuple(out)
