"""Figures of the skidding continuation: drawing only (the runs are made by the caller).

* :func:`draw_skidding`: the path of the hinge with the skidding stretches highlighted beside
  the ideal path, and v1(t) of both runs;
* :func:`draw_terminal_speed_map`: the terminal speed over a (mu, alpha) grid (the dict of
  :func:`rollerracer.analysis.skidding.terminal_speed_map`).

matplotlib is imported inside the functions; with ``fig=None`` a new
:class:`matplotlib.figure.Figure` is made without pyplot (ready for ``savefig``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from .figures import unit_label

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from ..trajectory import Trajectory

__all__ = ["draw_skidding", "draw_terminal_speed_map", "slip_mask"]


def _figure(fig: Figure | None, size: tuple[float, float]) -> Figure:
    if fig is not None:
        return fig
    from matplotlib.figure import Figure

    return Figure(figsize=size, dpi=110, layout="constrained")


def slip_mask(traj: Trajectory) -> np.ndarray:
    """True at the samples where either wheel pair slips."""
    return (np.asarray(traj.slip1) > 0) | (np.asarray(traj.slip2) > 0)


def _path(ax, traj: Trajectory, window: np.ndarray, shift: tuple[float, float], label: bool):
    x, y = traj.x[window] - shift[0], traj.y[window] - shift[1]
    slipping = slip_mask(traj)[window] if traj.slip1 is not None else np.zeros(x.size, bool)
    ax.plot(x, y, color="tab:blue", lw=1.2, label="sticking" if label else None)
    # a sample-to-sample segment is red when it starts at a slipping sample
    red = np.where(slipping, y, np.nan)
    red[1:] = np.where(slipping[:-1], y[1:], red[1:])
    ax.plot(x, red, color="tab:red", lw=2.0, label="skidding" if label else None)


def draw_skidding(
    ideal: Trajectory,
    skid: Trajectory,
    fig: Figure | None = None,
    *,
    title: str | None = None,
    zoom_periods: float = 2.0,
) -> Figure:
    """Paths of P and v1(t), ideal and with skidding (stretches where a pair skids in red).

    Left, top: both whole paths, the skidding one beside the ideal one (shifted down by a
    fixed offset, said in the legend). Left, bottom: the last ``zoom_periods`` periods of
    both, each from its own position then (y exaggerated). Right: v1(t) of both runs.
    """
    fig = _figure(fig, (12.0, 6.2))
    grid = fig.add_gridspec(2, 2, width_ratios=(1.2, 1.0))
    ax_full, ax_zoom = fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[1, 0])
    ax_v = fig.add_subplot(grid[:, 1])
    everything = np.ones(skid.t.size, bool)
    extent = float(np.ptp(np.concatenate([ideal.x, skid.x, ideal.y, skid.y])))
    offset = 0.15 * extent
    ax_full.plot(ideal.x, ideal.y, color="0.45", lw=1.2, label="ideal (knife edges hold)")
    _path(ax_full, skid, everything, (0.0, offset), label=True)
    ax_full.plot([ideal.x[0], skid.x[0]], [ideal.y[0], skid.y[0] - offset], "ko", ms=3)
    ax_full.set_title(f"whole paths (Coulomb run drawn {offset:.3g} lower)", fontsize=9)
    ax_full.set_aspect("equal", adjustable="datalim")
    ax_full.legend(loc="best", fontsize=8)
    period = float(skid.control.period)
    t0 = float(skid.t[-1]) - zoom_periods * period
    window = skid.t >= t0
    start_i = int(np.argmax(window))
    ax_zoom.plot(ideal.x[window] - ideal.x[start_i], ideal.y[window] - ideal.y[start_i],
                 color="0.45", lw=1.2, label="ideal")  # fmt: skip
    _path(ax_zoom, skid, window, (float(skid.x[start_i]), float(skid.y[start_i])), label=True)
    ax_zoom.set_title(f"the last {zoom_periods:g} periods, each from where it is at "
                      f"t = {t0:.4g} (y exaggerated)", fontsize=9)  # fmt: skip
    ax_zoom.legend(loc="best", fontsize=8)
    for ax in (ax_full, ax_zoom):
        ax.set_xlabel(unit_label("x of the hinge P", skid, "x"))
        ax.set_ylabel(unit_label("y of the hinge P", skid, "y"))
        ax.grid(True, alpha=0.3)
    slipping = slip_mask(skid)
    ax_v.plot(ideal.t, ideal.v1, color="0.45", lw=1.0, label="ideal")
    ax_v.plot(skid.t, skid.v1, color="tab:blue", lw=1.0, label="with skidding")
    ax_v.plot(skid.t, np.where(slipping, skid.v1, np.nan), color="tab:red", lw=1.4,
              label="while a pair skids")  # fmt: skip
    first = skid.info.get("first_slip_t")
    if first is not None and np.isfinite(first):
        ax_v.axvline(first, color="k", lw=0.8, ls=":",
                     label=unit_label(f"slip onset t = {first:.4g}", skid, "t"))
    ax_v.set_xlabel(unit_label("t", skid, "t"))
    ax_v.set_ylabel(unit_label(r"$v_1$", skid, "v1"))
    ax_v.set_xlim(float(skid.t[0]), float(skid.t[-1]))
    ax_v.grid(True, alpha=0.3)
    ax_v.legend(loc="upper left", fontsize=8)
    if title:
        fig.suptitle(title, fontsize=10)
    return fig


def draw_terminal_speed_map(data: dict[str, Any], fig: Figure | None = None, *,
                            title: str | None = None, speed_unit: str = "1") -> Figure:
    """The terminal speed over (alpha, mu) as a coloured grid, each cell labelled (the speed
    in ``speed_unit``: "m/s" for a physical racer, "1" for the paper's numbers)."""
    fig = _figure(fig, (6.4, 4.8))
    ax = fig.subplots()
    speed = np.array(data["terminal_speed"], dtype=float)
    mus, alphas = np.array(data["mu"]), np.array(data["alpha"])
    mesh = ax.pcolormesh(np.arange(alphas.size + 1), np.arange(mus.size + 1),
                         np.ma.masked_invalid(speed), cmap="viridis", shading="flat")  # fmt: skip
    for i in range(mus.size):
        for j in range(alphas.size):
            value = speed[i, j]
            text = f"{value:.2f}" if np.isfinite(value) else data["kind"][i][j]
            ax.text(j + 0.5, i + 0.5, text, ha="center", va="center", fontsize=8,
                    color="w" if np.isfinite(value) and value < np.nanmax(speed) * 0.6 else "k")
    ax.set_xticks(np.arange(alphas.size) + 0.5, [f"{a:g}" for a in alphas])
    ax.set_yticks(np.arange(mus.size) + 0.5, [f"{m:g}" for m in mus])
    ax.set_xlabel(r"gait amplitude $\alpha$ (rad)")
    ax.set_ylabel(r"friction coefficient $\mu$")
    unit = "" if speed_unit == "1" else f" [{speed_unit}]"
    fig.colorbar(mesh, ax=ax, label=rf"terminal speed: period mean of $v_1${unit}")
    if title:
        ax.set_title(title, fontsize=9)
    return fig
