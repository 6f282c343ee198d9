"""Panels of the hinge as a motor: torque, power and the energy balance of a run.

Each function takes a :class:`~rollerracer.trajectory.Trajectory` with the energy columns and
an optional Axes and returns the Axes (matplotlib is imported lazily); nothing here simulates.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .figures import unit_label

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from ..trajectory import Trajectory

__all__ = ["plot_torque", "plot_power", "plot_energy", "HINGE_QUANTITIES"]

#: the hinge quantities of ``rollerracer plot --quantity``
HINGE_QUANTITIES = ("torque", "power", "energy")


def _axes(ax):
    if ax is None:
        from matplotlib.figure import Figure

        ax = Figure(figsize=(6.4, 3.2), layout="constrained").subplots()
    return ax


def _window(traj, t_range):
    t = np.asarray(traj.t)
    lo, hi = (float(t[0]), float(t[-1])) if t_range is None else map(float, t_range)
    return (t >= lo) & (t <= hi), lo, hi


def _finish(ax, ylabel, title, lo, hi, traj=None):
    ax.set_xlim(lo, hi)
    ax.set_xlabel(unit_label(r"$t$", traj, "t") if traj is not None else r"$t$")
    ax.set_ylabel(ylabel)
    ax.axhline(0.0, color="0.6", lw=0.6)
    if title:
        ax.set_title(title)
    return ax


def plot_torque(traj: Trajectory, ax: Axes | None = None, *, title: str | None = None,
                t_range=None, **line) -> Axes:
    r"""The hinge torque $\tau(t)$."""
    ax = _axes(ax)
    keep, lo, hi = _window(traj, t_range)
    ax.plot(traj.t[keep], traj["torque"][keep], **{"color": "C0", "lw": 1.0, **line})
    return _finish(ax, unit_label(r"$\tau$", traj, "torque"), title, lo, hi, traj)


def plot_power(traj: Trajectory, ax: Axes | None = None, *, title: str | None = None,
               t_range=None, **line) -> Axes:
    r"""The power $P = \tau\varphi'$ delivered by the hinge (negative: energy recovered)."""
    ax = _axes(ax)
    keep, lo, hi = _window(traj, t_range)
    ax.plot(traj.t[keep], traj["power"][keep], **{"color": "C3", "lw": 1.0, **line})
    return _finish(ax, unit_label(r"$P = \tau\varphi'$", traj, "power"), title, lo, hi, traj)


def plot_energy(traj: Trajectory, ax: Axes | None = None, *, title: str | None = None,
                t_range=None) -> Axes:
    """Work of the hinge, energy dissipated and the kinetic-energy change since t[0]:
    the balance work = dissipated + (T - T0) shows as the work curve lying on the sum."""
    ax = _axes(ax)
    keep, lo, hi = _window(traj, t_range)
    t = traj.t[keep]
    work, lost = traj["work"][keep], traj["dissipated"][keep]
    gain = traj["kinetic_energy"][keep] - traj["kinetic_energy"][0]
    ax.plot(t, work, color="C0", lw=2.2, alpha=0.5, label=r"work $\int\tau\varphi'\,dt$")
    ax.plot(t, lost + gain, color="k", lw=0.8, ls="--", label=r"dissipated $+\;(T - T_0)$")
    ax.plot(t, lost, color="C3", lw=1.0, label=r"dissipated $\int 2R\,dt$")
    ax.plot(t, gain, color="C2", lw=1.0, label=r"$T - T_0$")
    ax.legend(fontsize=8, loc="best")
    return _finish(ax, unit_label("energy", traj, "work"), title, lo, hi, traj)


def plot_beyond_the_paper(gaits, servo, ideal, fig=None):
    """The "beyond the paper" figure of the hinge (``reproduce``).

    ``gaits`` is a sequence of (label, trajectory) of kinematic runs (e.g. Fig. 3's and Fig. 9's
    gaits on one period): their torque and power, one column each; ``servo`` and ``ideal`` are
    a servo run and the kinematic run of its reference gait: phi and v1 of both, and the
    tracking error. Returns the Figure.
    """
    if fig is None:
        from matplotlib.figure import Figure

        fig = Figure(figsize=(4.2 * len(gaits), 9.0), layout="constrained")
    axes = fig.subplots(3, len(gaits), squeeze=False)
    for col, (label, traj) in enumerate(gaits):
        plot_torque(traj, axes[0, col], title=f"{label}: hinge torque")
        plot_power(traj, axes[1, col], title=f"{label}: power")
    bottom = axes[2, 0]
    bottom.plot(ideal.t, ideal.v1, color="k", lw=2.0, alpha=0.35, label="ideal gait: $v_1$")
    bottom.plot(servo.t, servo.v1, color="C0", lw=1.0, label="servo: $v_1$")
    bottom.set_xlabel(r"$t$")
    bottom.set_ylabel(r"$v_1$")
    bottom.legend(fontsize=8)
    bottom.set_title("servo against the ideal gait")
    if len(gaits) > 1:
        err = axes[2, 1]
        err.plot(servo.t, ideal.phi - servo.phi, color="C1", lw=1.0,
                 label=r"$\varphi_{ref} - \varphi$")  # fmt: skip
        err.plot(servo.t, servo.v1 - ideal.v1, color="C0", lw=1.0,
                 label=r"$v_1^{servo} - v_1^{ideal}$")  # fmt: skip
        err.set_xlabel(r"$t$")
        err.set_ylabel("error")
        err.set_title("servo tracking error")
        err.legend(fontsize=8)
        err.axhline(0.0, color="0.6", lw=0.6)
        for extra in axes[2, 2:]:
            extra.set_visible(False)
    return fig
