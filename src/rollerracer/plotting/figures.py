"""One function per panel of the paper's figures: ``ax`` in, ``Axes`` out.

Quantity plots (Figs 3, 4, 9): :func:`plot_v1`, :func:`plot_multipliers` (λ1 and λ2),
:func:`plot_lambda1`, :func:`plot_lambda2`, :func:`plot_omega`, or :func:`plot_quantity` for
any column. Trajectory plots (Figs 5-8, 10): :func:`plot_trajectory`, coloured as in the paper's
Figs 5 and 6 (blue before the first turn, red after it, black after the second) when the turning
times are given (:func:`rollerracer.paper.find_turns` measures them).

:func:`paper_panel` draws a whole panel of the paper from its run (a
:class:`rollerracer.paper.PanelRun`: the panel's spec, problem, trajectory and turning times,
made by :func:`rollerracer.paper.simulate_panel`). Nothing here simulates or measures. The
styling of every figure is in :data:`STYLE`.

matplotlib is imported inside the functions only. With ``ax=None`` a new figure is made through
``matplotlib.pyplot`` (so notebooks show it); :func:`paper_panel` builds a
:class:`matplotlib.figure.Figure` without pyplot, ready for ``savefig`` (Agg).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import InvalidParameterError

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ..presets import Preset
    from ..trajectory import Trajectory

__all__ = [
    "STYLE",
    "QUANTITIES",
    "trajectory_segments",
    "plot_quantity",
    "plot_v1",
    "plot_omega",
    "plot_lambda1",
    "plot_lambda2",
    "plot_multipliers",
    "plot_trajectory",
    "parameter_line",
    "paper_panel",
    "plot_torque_speed",
]

#: Shared styling of every figure: colours, line widths, sizes, labels.
STYLE: dict[str, Any] = {
    "line": {"color": "black", "linewidth": 0.9},
    "lambda1": {"color": "tab:blue", "linewidth": 0.9},
    "lambda2": {"color": "tab:red", "linewidth": 0.9},
    "path": {"linewidth": 0.6},
    #: colours of the path before the first turn, after it, after the second (Figs 5, 6)
    "turn_colors": ("tab:blue", "tab:red", "black"),
    "start": {"marker": "o", "color": "green", "markersize": 4, "zorder": 5},
    "figsize": (6.4, 4.0),
    "figsize_square": (5.6, 5.2),
    "figsize_fragments": (11.0, 4.4),
    "dpi": 130,
    "title_size": 9,
    "grid": {"color": "0.88", "linewidth": 0.5},
}

#: Columns that :func:`plot_quantity` (and ``rollerracer plot``) can draw, with axis labels.
QUANTITIES: dict[str, str] = {
    "v1": r"$v_1$",
    "v2": r"$v_2$",
    "omega": r"$\omega$",
    "lambda1": r"$\lambda_1$",
    "lambda2": r"$\lambda_2$",
    "phi": r"$\varphi$",
    "psi": r"$\psi$",
    "x": r"$x$",
    "y": r"$y$",
}


def _axes(ax: Axes | None, square: bool = False) -> Axes:
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    size = STYLE["figsize_square"] if square else STYLE["figsize"]
    _, new = plt.subplots(figsize=size, dpi=STYLE["dpi"])
    return new


def unit_label(label: str, traj: Trajectory, column: str) -> str:
    """``label`` with the unit of ``column`` in the run's unit system: "$v_1$ [m/s]" for a
    physical (SI) run, the label alone where the unit is "1" (the paper's numbers)."""
    text = traj.column_units(column) if hasattr(traj, "column_units") else "1"
    return label if text == "1" else f"{label} [{text}]"


def _finish(ax: Axes, xlabel: str, ylabel: str, title: str | None) -> Axes:
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, **STYLE["grid"])
    if title:
        ax.set_title(title, fontsize=STYLE["title_size"])
    return ax


def plot_quantity(
    traj: Trajectory,
    name: str,
    ax: Axes | None = None,
    *,
    title: str | None = None,
    t_range: tuple[float, float] | None = None,
    **line: Any,
) -> Axes:
    """Plot the column ``name`` (one of :data:`QUANTITIES`) against time t.

    The line holds every sample of the trajectory (or those with t in ``t_range``, which is
    then the span of the time axis): x-data ``traj.t``, y-data the column. Extra keywords go
    to ``Axes.plot`` (they override :data:`STYLE`).

    Raises:
        InvalidParameterError: an unknown quantity (the message lists the allowed ones).
    """
    if name not in QUANTITIES:
        raise InvalidParameterError(
            f"unknown quantity {name!r}; allowed: {', '.join(QUANTITIES)}, trajectory"
        )
    ax = _axes(ax)
    style = {**STYLE.get(name, STYLE["line"]), "label": QUANTITIES[name], **line}
    t, values = np.asarray(traj.t), np.asarray(getattr(traj, name))
    lo, hi = (float(t[0]), float(t[-1])) if t_range is None else map(float, t_range)
    keep = (t >= lo) & (t <= hi)
    ax.plot(t[keep], values[keep], **style)
    ax.set_xlim(lo, hi)
    return _finish(ax, unit_label(r"$t$", traj, "t"), unit_label(QUANTITIES[name], traj, name),
                   title)


def plot_v1(traj: Trajectory, ax: Axes | None = None, **kwargs: Any) -> Axes:
    """The speed v1(t) of the hinge along platform 1 (Figs 3a and 9a)."""
    return plot_quantity(traj, "v1", ax, **kwargs)


def plot_omega(traj: Trajectory, ax: Axes | None = None, **kwargs: Any) -> Axes:
    """The angular velocity ω(t) = ψ'(t) of platform 1 (Fig. 4)."""
    ax = plot_quantity(traj, "omega", ax, **kwargs)
    ax.axhline(0.0, color="0.5", linewidth=0.5, zorder=0)
    return ax


def plot_lambda1(traj: Trajectory, ax: Axes | None = None, **kwargs: Any) -> Axes:
    """The multiplier λ1(t): lateral force on wheel pair 1."""
    return plot_quantity(traj, "lambda1", ax, **kwargs)


def plot_lambda2(traj: Trajectory, ax: Axes | None = None, **kwargs: Any) -> Axes:
    """The multiplier λ2(t): the force on wheel pair 2 is -λ2 n2."""
    return plot_quantity(traj, "lambda2", ax, **kwargs)


def plot_multipliers(traj: Trajectory, ax: Axes | None = None, *, title: str | None = None) -> Axes:
    """λ1(t) and λ2(t) on one axes with a legend (Figs 3b and 9b); two lines, λ1 first."""
    ax = _axes(ax)
    ax.plot(traj.t, traj.lambda1, **STYLE["lambda1"], label=QUANTITIES["lambda1"])
    ax.plot(traj.t, traj.lambda2, **STYLE["lambda2"], label=QUANTITIES["lambda2"])
    ax.set_xlim(float(traj.t[0]), float(traj.t[-1]))
    ax.legend(loc="best", fontsize=8, framealpha=0.85, ncols=2)
    return _finish(ax, unit_label(r"$t$", traj, "t"),
                   unit_label(r"$\lambda_1,\ \lambda_2$", traj, "lambda1"), title)


# --- turning ----------------------------------------------------------------------------


def trajectory_segments(
    traj: Trajectory, turns: Sequence[float] = ()
) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Split the path of P at the turning times: a list of (t, x, y) arrays, one per leg.

    Leg k holds the samples with turns[k-1] <= t < turns[k]; the position at each turning
    time (interpolated) ends one leg and starts the next, so the legs join without a gap.
    """
    t, x, y = np.asarray(traj.t), np.asarray(traj.x), np.asarray(traj.y)
    cuts = [float(c) for c in sorted(turns) if t[0] < c < t[-1]]
    bounds = [float(t[0]), *cuts, float(t[-1])]
    legs = []
    for k, (lo, hi) in enumerate(zip(bounds[:-1], bounds[1:], strict=True)):
        last = k == len(bounds) - 2
        inside = (t >= lo) & ((t <= hi) if last else (t < hi))
        tt, xx, yy = t[inside], x[inside], y[inside]
        if k > 0 and (tt.size == 0 or tt[0] > lo):
            tt = np.r_[lo, tt]
            xx = np.r_[np.interp(lo, t, x), xx]
            yy = np.r_[np.interp(lo, t, y), yy]
        if not last:
            tt = np.r_[tt, hi]
            xx = np.r_[xx, np.interp(hi, t, x)]
            yy = np.r_[yy, np.interp(hi, t, y)]
        legs.append((tt, xx, yy))
    return legs


def plot_trajectory(
    traj: Trajectory,
    ax: Axes | None = None,
    turns: Sequence[float] | None = None,
    *,
    title: str | None = None,
    equal: bool = True,
    t_range: tuple[float, float] | None = None,
    legend: bool = True,
    earlier: str | None = None,
) -> Axes:
    """The path of the hinge P in the plane (Figs 5-8, 10).

    Parameters
    ----------
    turns
        turning times (e.g. from :func:`rollerracer.paper.find_turns`); the path is
        drawn in :data:`STYLE` ``turn_colors`` (blue before the first turn, red after it,
        black after the second, then the colours repeat); ``None`` draws one blue line.
    equal
        equal scales on both axes.
    t_range
        draw only the samples with t in this range (a fragment of the path).
    earlier
        with ``t_range``, also draw the path before it in this colour (e.g.
        ``"0.8"``), beneath, so the window is seen in the context of where it came from.
    """
    ax = _axes(ax, square=equal)
    if isinstance(turns, str):
        raise InvalidParameterError(f"turns must be times or None, got {turns!r}")
    turns = [] if turns is None else [float(v) for v in turns]
    colors = STYLE["turn_colors"]
    names = ("before the first turn", "after the first turn", "after the second turn")
    context = earlier is not None and t_range is not None and t_range[0] > traj.t[0]
    for k, (tt, xx, yy) in enumerate(trajectory_segments(traj, turns)):
        if t_range is not None:
            keep = (tt >= t_range[0]) & (tt <= t_range[1])
            tt, xx, yy = tt[keep], xx[keep], yy[keep]
            if tt.size == 0:
                continue
        label = (names[k] if k < len(names) else f"after turn {k}") if turns else "P"
        ax.plot(xx, yy, color=colors[k % len(colors)], label=label, **STYLE["path"])
    if t_range is None or t_range[0] <= traj.t[0]:
        ax.plot([traj.x[0]], [traj.y[0]], linestyle="none", label="_start", **STYLE["start"])
    if context:
        # context only, drawn beneath; the data limits are put back so that the view stays
        # on the window
        window = ax.dataLim.frozen()
        before = np.asarray(traj.t) <= t_range[0]
        ax.plot(np.asarray(traj.x)[before], np.asarray(traj.y)[before], color=earlier,
                label=f"before t = {t_range[0]:g}", zorder=0.5, **STYLE["path"])  # fmt: skip
        ax.dataLim.set_points(window.get_points())
        ax.autoscale_view()
    if equal:
        ax.set_aspect("equal", adjustable="datalim")
    if legend and (turns or context):
        repeat = "colours repeat every third leg" if len(turns) >= len(colors) else None
        ax.legend(loc="best", fontsize=7, frameon=True, framealpha=0.8, title=repeat,
                  title_fontsize=7)  # fmt: skip
    return _finish(ax, unit_label(r"$x$", traj, "x"), unit_label(r"$y$", traj, "y"), title)


# --- the paper's panels -----------------------------------------------------------------


def _fmt(value: float) -> str:
    for num, den, text in ((1, 3, "1/3"), (3, 2, "3/2"), (1, 2, "1/2")):
        if math.isclose(value, num / den):
            return text
    for mult, text in ((0.5, "π/2"), (1.0, "π"), (1.5, "3π/2")):
        if value and math.isclose(value, mult * math.pi):
            return text
    return f"{value:g}"


def parameter_line(problem: Preset) -> str:
    """The parameters of a run in the paper's notation, on one line."""
    p = problem.params
    parts = [f"J1={_fmt(p.J1)}", f"J2={_fmt(p.J2)}", f"M={_fmt(p.M)}", f"c1={_fmt(p.c1)}",
             f"c2={_fmt(p.c2)}", f"ε={_fmt(p.eps)}", f"δ={_fmt(p.delta)}"]  # fmt: skip
    if p.k1 or p.k2 or p.b1 or p.b2:
        parts += [f"k1={_fmt(p.k1)}", f"k2={_fmt(p.k2)}", f"b1={_fmt(p.b1)}", f"b2={_fmt(p.b2)}"]
    c = problem.control.as_dict()
    if c.get("kind") == "harmonic":
        parts += [f"α={_fmt(c['alpha'])}", f"Ω={_fmt(c['Omega'])}", f"β={_fmt(c['beta'])}"]
    return ", ".join(parts)


def _title(run: Any, label: str, width: int = 78) -> str:
    import textwrap

    params = "\n".join(textwrap.wrap(parameter_line(run.problem), width))
    return f"{label}   t ∈ [0, {run.t_end:.4g}]\n{params}"


def _new_figure(size: tuple[float, float], ncols: int = 1) -> tuple[Figure, list[Axes]]:
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, dpi=STYLE["dpi"], layout="constrained")
    axes = fig.subplots(1, ncols, squeeze=False)[0]
    return fig, list(axes)


def square_figure(spec: Any) -> bool:
    """Whether a panel is drawn in a square figure (paths with equal axis scales)."""
    return spec.kind == "trajectory" and spec.equal


def paper_panel(name: str, run: Any, fig: Figure | None = None) -> Figure:
    """Draw panel ``name`` of the paper from its run and return its Figure.

    ``run`` is the simulation from :func:`rollerracer.paper.simulate_panel` (its ``spec`` says
    how the panel is drawn, its ``fragments`` the spans of Fig. 5's fragments). Without
    ``fig`` a new :class:`~matplotlib.figure.Figure` is made (no pyplot; save it with
    ``fig.savefig``). The title gives the panel, the time span and the parameters.
    """
    spec = run.spec
    if spec.name != name:
        raise InvalidParameterError(f"the run is of panel {spec.name!r}, not {name!r}")
    label = f"Fig. {name[3:]}: {spec.what}"
    if spec.kind == "fragments":
        if fig is None:
            fig, axes = _new_figure(STYLE["figsize_fragments"], 2)
        else:
            axes = list(fig.subplots(1, 2))
        (a, b) = run.fragments
        plot_trajectory(run.traj, axes[0], run.turns, t_range=a, equal=False, legend=False,
                        title=f"fragment A: t ∈ [0, {a[1]:.4g}]")  # fmt: skip
        plot_trajectory(
            run.traj,
            axes[1],
            run.turns,
            t_range=b,
            equal=True,
            title=f"fragment B: t ∈ [{b[0]:.4g}, {b[1]:.4g}] around the turn",
        )
        fig.suptitle(_title(run, label), fontsize=STYLE["title_size"])
        return fig
    if fig is None:
        square = square_figure(spec)
        fig, axes = _new_figure(STYLE["figsize_square"] if square else STYLE["figsize"])
    else:
        axes = [fig.subplots()]
    ax = axes[0]
    title = _title(run, label, width=64 if square_figure(spec) else 78)
    if spec.kind == "v1":
        plot_v1(run.traj, ax, title=title)
    elif spec.kind == "multipliers":
        plot_multipliers(run.traj, ax, title=title)
    elif spec.kind == "omega":
        plot_omega(run.traj, ax, title=title)
    elif spec.kind == "trajectory":
        plot_trajectory(run.traj, ax, run.turns if spec.turns else None, title=title,
                        equal=spec.equal)  # fmt: skip
    else:
        raise InvalidParameterError(f"panel {name!r} has an unknown kind {spec.kind!r}")
    return fig


def plot_torque_speed(periods: Any, ax: Axes | None = None, *,
                      units: dict[str, str] | None = None, title: str | None = None) -> Axes:
    r"""The hinge's torque-speed curve of a run: per period, the peak $|\tau|$ (left axis) and
    the mean hinge power (right axis, a twin of ``ax``) against the period mean of $v_1$.

    ``periods`` holds the per-period arrays of
    :func:`rollerracer.analysis.energy.per_period_energy` (``mean_v1``, ``peak_torque``,
    ``mean_power``); ``units`` those of :func:`rollerracer.analysis.energy.energy_units`
    (default: dimensionless "1").  Returns ``ax``; the power axis is its twin
    (``ax.get_shared_x_axes().get_siblings(ax)``).
    """
    units = units or {"torque": "1", "power": "1", "speed": "1"}
    speed = np.asarray(periods["mean_v1"], dtype=float)
    peak = np.asarray(periods["peak_torque"], dtype=float)
    power = np.asarray(periods["mean_power"], dtype=float)
    if not (speed.size and speed.size == peak.size == power.size):
        raise InvalidParameterError(
            f"plot_torque_speed needs per-period arrays of one length >= 1, got "
            f"{speed.size}, {peak.size}, {power.size}")
    ax = _axes(ax)
    # markers show where the periods crowd (at an attractor most of them sit on one point)
    ms = 3.0 if speed.size <= 60 else 1.8
    ax.plot(speed, peak, color="tab:blue", lw=1.0, marker="o", ms=ms,
            label=r"peak $|\tau|$")  # fmt: skip
    ax.tick_params(axis="y", colors="tab:blue")
    twin = ax.twinx()
    twin.plot(speed, power, color="tab:red", lw=1.0, marker="o", ms=ms,
              label=r"mean power $\langle\tau\varphi'\rangle$")  # fmt: skip
    twin.set_ylabel(rf"mean hinge power $\langle\tau\varphi'\rangle$ [{units['power']}]",
                    color="tab:red")  # fmt: skip
    twin.tick_params(axis="y", colors="tab:red")
    twin.axhline(0.0, color="tab:red", lw=0.5, ls=":")
    lines = ax.get_lines() + twin.get_lines()[:1]
    ax.legend(lines, [line.get_label() for line in lines], fontsize=8, loc="best")
    _finish(ax, rf"period mean of $v_1$ [{units['speed']}]",
            rf"peak hinge torque $|\tau|$ [{units['torque']}]", title)
    ax.yaxis.label.set_color("tab:blue")
    return ax
