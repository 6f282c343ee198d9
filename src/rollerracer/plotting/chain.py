"""Drawing a chain's run (issue 19): the paths of the platforms and the joint angles.

Drawing only, never simulating: each function takes a
:class:`~rollerracer.engines.chain.ChainRun` and an ``Axes`` and returns the ``Axes``; the
positions come from :func:`rollerracer.geometry.chain_points`, the units from the run.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..geometry import ChainPoints, chain_points
from ..units import label

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from ..engines.chain import ChainRun

__all__ = ["run_points", "plot_platform_paths", "plot_joint_angles", "plot_shape_field",
           "PLATFORM_COLOURS"]

#: the colour of platform i (cycled), as the racer's animation draws platforms 1 and 2
PLATFORM_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown",
                    "tab:pink", "tab:olive", "tab:cyan")


def run_points(run: ChainRun, times: np.ndarray | None = None) -> ChainPoints:
    """The chain's points along ``run`` (at ``times``, interpolated linearly, if given).

    Parameters
    ----------
    run
        A chain's run.
    times
        Times within the run, or None for its samples.

    Returns
    -------
    ChainPoints
        Per sample and platform (see :func:`rollerracer.geometry.chain_points`).
    """
    n = run.chain.n_platforms
    names = ["x", "y", "psi", *(f"phi{j}" for j in range(1, n))]
    cols = {k: np.asarray(run[k]) for k in names}
    if times is not None:
        cols = {k: np.interp(times, run.t, v) for k, v in cols.items()}
    phi = np.stack([cols[f"phi{j}"] for j in range(1, n)], axis=-1) if n > 1 else \
        np.zeros((cols["x"].size, 0))
    return chain_points(run.chain, cols["x"], cols["y"], cols["psi"], phi)


def plot_platform_paths(run: ChainRun, ax: Axes, *, equal: bool = True) -> Axes:
    """The path of every platform's reference point s = 0 (platform 1's is the run's x, y)
    and of its wheel-pair centre (thin), with the chain drawn at the start and the end.

    Parameters
    ----------
    run
        A chain's run.
    ax
        The axes to draw on.
    equal
        Equal scales on both axes.

    Returns
    -------
    Axes
        ``ax``.
    """
    pts = run_points(run)
    for i in range(run.chain.n_platforms):
        colour = PLATFORM_COLOURS[i % len(PLATFORM_COLOURS)]
        ax.plot(pts.origin[:, i, 0], pts.origin[:, i, 1], color=colour, linewidth=0.9,
                label=f"platform {i + 1} (s = 0)")
        ax.plot(pts.wheel[:, i, 0], pts.wheel[:, i, 1], color=colour, linewidth=0.4,
                alpha=0.6)
    for k, style in ((0, {"color": "0.55"}), (-1, {"color": "black"})):
        _draw_chain(ax, run.chain, pts, k, linewidth=2.0, **style)
    ax.set_xlabel(label("x", "length", run.units))
    ax.set_ylabel(label("y", "length", run.units))
    if equal:
        ax.set_aspect("equal", adjustable="datalim")
    ax.legend(fontsize=7, loc="best")
    ax.grid(True, alpha=0.3)
    return ax


def _draw_chain(ax: Axes, chain, pts: ChainPoints, k: int, **line) -> None:
    """The chain at sample ``k``: each platform from its front point (its joint ahead, or its
    foremost part) to its rear one, the wheel pairs across, the joints as dots."""
    for i, p in enumerate(chain.platforms):
        s = [v for v in (p.front, p.rear, p.wheel, p.com) if v is not None]
        o, th = pts.origin[k, i], pts.heading[k, i]
        tau = np.array([np.cos(th), np.sin(th)])
        ends = np.array([o + min(s) * tau, o + max(s) * tau])
        ax.plot(ends[:, 0], ends[:, 1], solid_capstyle="round", **line)
        wheels = np.array([pts.left[k, i], pts.right[k, i]])
        ax.plot(wheels[:, 0], wheels[:, 1], color=line.get("color", "black"), linewidth=3.0)
    if chain.n_platforms > 1:
        ax.plot(pts.joints[k, :, 0], pts.joints[k, :, 1], "o", color="tab:red", markersize=3)


def plot_joint_angles(run: ChainRun, ax: Axes) -> Axes:
    """Every joint angle phi_i against time.

    Parameters
    ----------
    run
        A chain's run.
    ax
        The axes to draw on.

    Returns
    -------
    Axes
        ``ax``.
    """
    for j, joint in enumerate(run.chain.joints, start=1):
        ax.plot(run.t, run[f"phi{j}"], linewidth=0.9,
                label=f"phi{j} ({joint.kind})")
    ax.set_xlabel(label("t", "time", run.units))
    ax.set_ylabel(label("phi", "angle", run.units))
    if run.chain.joints:
        ax.legend(fontsize=7, loc="best")
    ax.grid(True, alpha=0.3)
    return ax


def plot_shape_field(ax: Axes, phi_a: np.ndarray, phi_b: np.ndarray, values: np.ndarray, *,
                     gait: tuple[np.ndarray, np.ndarray] | None = None,
                     title: str = "", names: tuple[str, str] = ("phi1", "phi2")) -> Axes:
    """A function over the shape plane as a colour map with contours (a height function),
    the gait drawn on it.

    Parameters
    ----------
    ax
        The axes to draw on.
    phi_a, phi_b
        The grid of the two prescribed joints' angles (2-D, ``indexing="ij"``).
    values
        The function on the grid (NaN where undefined: a singular shape).
    gait
        The gait's closed curve (phi_a(t), phi_b(t)), or None.
    title
        The panel's title.
    names
        The axis names.

    Returns
    -------
    Axes
        ``ax``.
    """
    near = np.isfinite(values)
    if gait is not None:  # the colour scale of the region around the gait, not of a pole
        box = [(g.min(), g.max()) for g in gait]
        inside = near & (phi_a >= box[0][0]) & (phi_a <= box[0][1]) & \
            (phi_b >= box[1][0]) & (phi_b <= box[1][1])
        near = inside if inside.any() else near
    finite = values[near]
    bound = 1.5 * float(np.max(np.abs(finite))) if finite.size else 1.0
    bound = bound if bound > 1e-12 else 1.0  # a function that vanishes (to rounding): flat
    mesh = ax.pcolormesh(phi_a, phi_b, np.clip(values, -bound, bound), cmap="RdBu_r",
                         vmin=-bound, vmax=bound, shading="auto")
    ax.contour(phi_a, phi_b, np.clip(values, -bound, bound), levels=9, colors="0.3",
               linewidths=0.4)
    ax.figure.colorbar(mesh, ax=ax, shrink=0.85)
    if gait is not None:
        ax.plot(np.r_[gait[0], gait[0][:1]], np.r_[gait[1], gait[1][:1]], color="black",
                linewidth=1.2)
    ax.set_xlabel(f"{names[0]} [rad]")
    ax.set_ylabel(f"{names[1]} [rad]")
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=8)
    return ax
