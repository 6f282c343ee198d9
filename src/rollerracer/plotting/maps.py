"""Regime maps: one quantity of a study Dataset over two of its axes.

:func:`plot_map` draws a heatmap with labelled contours, marks the points where the control is
singular (S1 = 0 somewhere: hatched grey) and those that failed otherwise (grey), and, for the
frictionless quantities, the boundary <G1> = 0 between the oscillating and growing classes of
omega (from ``mean_G1``, or ``omega_class``, when the Dataset has it). Coded quantities (with
``flag_meanings``, such as ``omega_class``) get one colour per class and a legend. An axis
that the study spaced geometrically (``spacing = "log"`` on its coordinate: a logspace axis or
a list with a constant ratio) is drawn on a log scale. ``style="paper"`` draws for an article
column (serif fonts, :data:`PAPER_SIZE`, no default title, tight layout). It only draws: the
Dataset comes from a sweep (``rollerracer.studies.open_study``).
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterator, Mapping
from typing import Any

import numpy as np

from .._validate import finite_float
from ..errors import InvalidParameterError
from ..studies.spec import is_geometric

__all__ = ["plot_map", "map_slice", "map_style", "axis_is_log", "check_title", "STYLES",
           "PAPER_SIZE"]  # fmt: skip

#: error code of a singular control in a study's ``error`` variable
SINGULAR_CODE = 2
#: the styles of :func:`plot_map`
STYLES = ("default", "paper")
#: figure size (inches) of the paper style: one column of a two-column article
PAPER_SIZE = (3.4, 2.6)
#: the default style's figure size (inches)
DEFAULT_SIZE = (7.0, 5.4)
_PAPER_RC = {
    "font.family": "serif",
    "font.serif": ["DejaVu Serif"],
    "mathtext.fontset": "dejavuserif",
    "font.size": 8.0,
    "axes.labelsize": 8.0,
    "xtick.labelsize": 7.0,
    "ytick.labelsize": 7.0,
    "legend.fontsize": 6.0,
    "axes.linewidth": 0.6,
    "xtick.major.width": 0.6,
    "ytick.major.width": 0.6,
}
_SYMBOLS = {"alpha": r"\alpha", "beta": r"\beta", "Omega": r"\Omega", "mu": r"\mu",
            "delta": r"\delta", "eps": r"\varepsilon", "psi_0": r"\psi_0"}  # fmt: skip


@contextlib.contextmanager
def map_style(style: str = "default") -> Iterator[None]:
    """The matplotlib settings of ``style`` (draw and save the figure inside it)."""
    import matplotlib

    if style not in STYLES:
        raise InvalidParameterError(f"style must be one of {', '.join(STYLES)}, got {style!r}")
    with matplotlib.rc_context(_PAPER_RC if style == "paper" else {}):
        yield


def check_title(title: str) -> str:
    """``title`` if matplotlib can draw it (its ``$...$`` parts are valid mathtext).

    Raises:
        InvalidParameterError: quoting the title and the parser's complaint.
    """
    from matplotlib import cbook
    from matplotlib.mathtext import MathTextParser

    if cbook.is_math_text(title):
        try:
            MathTextParser("path").parse(title, dpi=72)
        except ValueError as exc:
            reason = " ".join(str(exc).split())
            raise InvalidParameterError(
                f"title {title!r} is not valid mathtext ({reason}); write a literal $ as \\$"
            ) from None
    return title


def axis_is_log(ds, dim: str) -> bool:
    """Whether the study spaced ``dim`` geometrically: the coordinate's ``spacing``
    attribute, else (a store written before it) a list of values with a constant ratio."""
    if dim not in ds.coords:
        return False
    spacing = ds[dim].attrs.get("spacing")
    if spacing is not None:
        return spacing == "log"
    return is_geometric(ds[dim].values)


def _edges(values: np.ndarray, log: bool) -> np.ndarray:
    """Cell edges around the centres ``values``: midpoints (geometric ones on a log axis)."""
    v = np.log(values) if log else np.asarray(values, dtype=float)
    if v.size == 1:
        half = 0.5 if not log else 0.5 * math.log(2.0)
        e = np.array([v[0] - half, v[0] + half])
    else:
        mid = 0.5 * (v[1:] + v[:-1])
        e = np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])
    return np.exp(e) if log else e


def map_slice(ds, x: str, y: str, name: str, select: Mapping[str, Any] | None = None):
    """The 2-D DataArray ``ds[name]`` over (x, y), other dims fixed by ``select`` (nearest).

    Raises:
        InvalidParameterError: unknown variable or dims, or another dim left free.
    """
    if name not in ds.data_vars or name in ("error", "chunk_done"):
        known = [v for v in ds.data_vars if v not in ("error", "chunk_done")]
        raise InvalidParameterError(f"unknown quantity {name!r}; the study has: "
                                    f"{', '.join(known)}")  # fmt: skip
    for axis in (x, y):
        if axis not in ds[name].dims:
            raise InvalidParameterError(f"{axis!r} is not an axis of {name!r}; its dims: "
                                        f"{', '.join(ds[name].dims)}")  # fmt: skip
    if x == y:
        raise InvalidParameterError(f"--x and --y must differ, got {x!r} twice")
    select = dict(select or {})
    da = ds[name]
    err = ds["error"]
    for dim in list(da.dims):
        if dim in (x, y):
            continue
        if dim in select:
            value = finite_float(f"--select {dim}", select.pop(dim))
            if dim in ds.coords and ds[dim].dtype.kind == "f":
                da, err = da.sel({dim: value}, method="nearest"), \
                    (err.sel({dim: value}, method="nearest") if dim in err.dims else err)
            else:
                size = da.sizes[dim]
                if value != int(value) or not 0 <= value < size:
                    raise InvalidParameterError(
                        f"--select {dim}: {dim!r} has no coordinates, so give an index 0 to "
                        f"{size - 1}, got {value!r}")  # fmt: skip
                da = da.isel({dim: int(value)})
                err = err.isel({dim: int(value)}) if dim in err.dims else err
        elif da.sizes[dim] == 1:
            da = da.isel({dim: 0})
            err = err.isel({dim: 0}) if dim in err.dims else err
        else:
            raise InvalidParameterError(
                f"{name!r} also varies over {dim!r} ({da.sizes[dim]} values): fix it with "
                f"--select {dim}=VALUE")  # fmt: skip
    if select:
        raise InvalidParameterError(f"--select: unknown dim(s) {', '.join(map(repr, select))}")
    return da.transpose(y, x), err.transpose(y, x)


def _cells(ax, xe, ye, mask: np.ndarray, color: str, hatch: str | None = None) -> None:
    """Fill the cells where ``mask`` holds (whole cells, up to the edges of the map)."""
    from matplotlib.colors import ListedColormap

    cells = ax.pcolor(xe, ye, np.ma.masked_where(~mask, np.ones(mask.shape)),
                      cmap=ListedColormap([color]), edgecolors="none")  # fmt: skip
    if hatch:
        cells.set_hatch(hatch)


def _log_axis(ax, axis) -> None:
    """A log scale with plain numbers (0.5, 1, 2), minor ticks labelled at 2 and 5 times a
    power of ten (instead of 3 x 10^0)."""
    from matplotlib import ticker

    (ax.set_xscale if axis is ax.xaxis else ax.set_yscale)("log")

    def minor(v, _pos):
        lead = round(v / 10 ** math.floor(math.log10(v)), 6)
        return f"{v:g}" if lead in (2.0, 5.0) else ""

    axis.set_major_formatter(ticker.FuncFormatter(lambda v, _pos: f"{v:g}"))
    axis.set_minor_formatter(ticker.FuncFormatter(minor))


def _own(ds, name: str, select: Mapping[str, Any] | None) -> dict[str, Any]:
    """The part of ``select`` over the dims of ``ds[name]`` (the boundary of a vector
    quantity's map: ``turn`` is not a dim of mean_G1)."""
    return {k: v for k, v in (select or {}).items() if k in ds[name].dims}


def _label(da, short: bool = False) -> str:
    """``long_name [units]``; ``short`` (paper style): the symbol of an axis ("$\\alpha$",
    "k1 = k2") or the long name up to its first parenthesis."""
    units = da.attrs.get("units", "")
    name = str(da.attrs.get("long_name", da.name))
    if short:
        keys = da.attrs.get("keys", [str(da.name)] if "spacing" in da.attrs else None)
        # an axis: its symbol(s); a quantity: the long name up to its first parenthesis
        name = " = ".join(map(_symbol, keys)) if keys is not None else name.split(" (")[0]
    return f"{name} [{units}]" if units and units != "1" else name


def _symbol(key: str) -> str:
    return f"${_SYMBOLS[key]}$" if key in _SYMBOLS else key


def plot_map(ds, x: str, y: str, quantity: str, ax=None, *,
             select: Mapping[str, Any] | None = None, levels: int = 8,
             boundary: bool = True, title: str | None = None,
             style: str = "default"):  # fmt: skip
    """Heatmap of ``quantity`` over (``x``, ``y``) with contours and the special regions.

    ``style``: "default", or "paper" (serif fonts, :data:`PAPER_SIZE`, short axis labels, no
    title unless ``title`` is given, tight layout; save the figure inside
    ``map_style("paper")``). Returns the matplotlib ``Axes``.

    Raises:
        InvalidParameterError: unknown quantity, axes or style, a bad ``select`` value, a
            title that is not valid mathtext.
    """
    if title is not None:
        check_title(title)
    with map_style(style):
        return _plot_map(ds, x, y, quantity, ax, select, levels, boundary, title,
                         style == "paper")  # fmt: skip


def _plot_map(ds, x, y, quantity, ax, select, levels, boundary, title, paper):
    import matplotlib.pyplot as plt
    from matplotlib import colors
    from matplotlib.patches import Patch

    da, err = map_slice(ds, x, y, quantity, select)
    z = np.asarray(da.values, dtype=float)
    codes = np.asarray(err.values)
    xs = np.asarray(ds[x].values, dtype=float)
    ys = np.asarray(ds[y].values, dtype=float)
    xlog, ylog = axis_is_log(ds, x), axis_is_log(ds, y)
    xe, ye = _edges(xs, xlog), _edges(ys, ylog)
    if ax is None:
        if paper:
            _, ax = plt.subplots(figsize=PAPER_SIZE, layout="tight")
        else:
            _, ax = plt.subplots(figsize=DEFAULT_SIZE, constrained_layout=True)
    handles = []
    flags = da.attrs.get("flag_meanings")
    finite = z[np.isfinite(z)]
    if flags:
        meanings = str(flags).split()
        cmap = plt.get_cmap("Set2", len(meanings))
        norm = colors.BoundaryNorm(np.arange(len(meanings) + 1) - 0.5, len(meanings))
        ax.pcolormesh(xe, ye, np.ma.masked_invalid(z), cmap=cmap, norm=norm, shading="flat")
        handles += [Patch(color=cmap(i), label=m) for i, m in enumerate(meanings)]
    else:
        if finite.size and finite.min() < 0 < finite.max():
            bound = float(np.max(np.abs(finite)))
            norm = colors.TwoSlopeNorm(0.0, -bound, bound)
            cmap = "RdBu_r"
        else:
            norm, cmap = None, "viridis"
        mesh = ax.pcolormesh(xe, ye, np.ma.masked_invalid(z), cmap=cmap, norm=norm,
                             shading="flat")  # fmt: skip
        ax.figure.colorbar(mesh, ax=ax, label=_label(da, short=paper))
        if finite.size and finite.min() < finite.max() and min(z.shape) >= 2:
            cs = ax.contour(xs, ys, np.ma.masked_invalid(z), levels=levels, colors="k",
                            linewidths=0.5 if paper else 0.6, alpha=0.7)  # fmt: skip
            ax.clabel(cs, fontsize=5 if paper else 7, fmt="%.3g")
    singular = codes == SINGULAR_CODE
    failed = (codes != 0) & ~singular
    if singular.any():
        _cells(ax, xe, ye, singular, "0.55", hatch="////")
        handles.append(Patch(facecolor="0.55", hatch="////",
                             label=f"singular: S1 = 0 ({int(singular.sum())} points)"))
    if failed.any():
        _cells(ax, xe, ye, failed, "0.3")
        handles.append(Patch(facecolor="0.3", label=f"failed ({int(failed.sum())} points)"))
    if boundary and min(z.shape) >= 2:
        line = None
        if "mean_G1" in ds.data_vars:
            g1, _ = map_slice(ds, x, y, "mean_G1", _own(ds, "mean_G1", select))
            g = np.asarray(g1.values, dtype=float)
            if np.isfinite(g).any() and np.nanmin(g) < 0 < np.nanmax(g):
                line = ax.contour(xs, ys, np.ma.masked_invalid(g), levels=[0.0], colors="m",
                                  linewidths=1.0 if paper else 1.6, linestyles="--")  # fmt: skip
        elif "omega_class" in ds.data_vars and quantity != "omega_class":
            oc, _ = map_slice(ds, x, y, "omega_class", _own(ds, "omega_class", select))
            o = np.asarray(oc.values, dtype=float)
            if np.nanmin(o) < 0.5 < np.nanmax(o):
                line = ax.contour(xs, ys, np.ma.masked_invalid(o), levels=[0.5], colors="m",
                                  linewidths=1.0 if paper else 1.6, linestyles="--")  # fmt: skip
        if line is not None and line.allsegs and any(len(s) for s in line.allsegs[0]):
            from matplotlib.lines import Line2D

            handles.append(Line2D([], [], color="m", ls="--", lw=1.0 if paper else 1.6,
                                  label="<G1> = 0"))  # fmt: skip
    for log, axis in ((xlog, ax.xaxis), (ylog, ax.yaxis)):
        if log:
            _log_axis(ax, axis)
    ax.set_xlim(xe[0], xe[-1])
    ax.set_ylim(ye[0], ye[-1])
    ax.set_xlabel(_label(ds[x], short=paper))
    ax.set_ylabel(_label(ds[y], short=paper))
    base = ds.attrs.get("base", "")
    if title is not None:
        ax.set_title(title, fontsize=9 if paper else 10)
    elif not paper:
        ax.set_title(f"{da.attrs.get('long_name', quantity)}\n(base {base})", fontsize=10)
    if handles:
        ax.legend(handles=handles, loc="upper right", fontsize=None if paper else 7,
                  framealpha=0.85)  # fmt: skip
    return ax
