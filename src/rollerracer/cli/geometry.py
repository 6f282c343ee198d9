"""``rollerracer geometry``: the local connection of a kinematic chain over its shape plane,
its curvature (height functions) and the displacement of the gait per cycle."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from ..errors import InvalidParameterError
from .common import add_problem_options, is_chain, positive_float, positive_int, resolve_problem

HELP = ("draw the local connection and its curvature (height functions) of a kinematic chain "
        "and compare its gait's displacement per cycle with the curvature's area integral")


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``geometry`` command."""
    parser = subparsers.add_parser(
        "geometry", help=HELP,
        description="For a chain with two prescribed joints (kinematic: body velocity = "
        "-A(phi) phi'), write to DIR connection.png (the six components of A over the plane "
        "of the two prescribed angles), height_functions.png (the curvature d(-A) + [A_a, "
        "A_b], x, y and theta components) with the gait's closed curve on both, and "
        "displacement.json (the net motion of one cycle from the run against the area "
        "integral of the curvature over the region the gait encloses: close for small "
        "gaits). See docs/chains.md.",
        epilog="Example: rollerracer geometry --preset snake3 --out snake-geometry",
    )
    add_problem_options(parser)
    group = parser.add_argument_group("geometry")
    group.add_argument("--out", metavar="DIR", type=Path, required=True,
                       help="output folder (created if missing)")
    group.add_argument("--grid", metavar="N", type=positive_int(8), default=61,
                       help="grid points per axis of the shape plane (default: 61)")
    group.add_argument("--half-width", metavar="RAD", type=positive_float, default=None,
                       help="half-width of the drawn square around the gait's centre "
                       "(default: twice the gait's extent, at least 0.5 rad)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Resolve the chain, compute the fields and the displacement, draw and write."""
    problem = resolve_problem(args)
    if not is_chain(problem):
        raise InvalidParameterError(
            f"geometry needs a kinematic chain (--vehicle FILE or --preset snake3), got the "
            f"racer preset {problem.name!r}")
    if args.out.exists() and not args.out.is_dir():
        raise InvalidParameterError(f"--out {str(args.out)!r} exists and is not a folder")
    import numpy as np
    from matplotlib.figure import Figure

    from ..analysis import chain_geometry as geo
    from ..io import atomic_path, atomic_write
    from ..plotting.chain import plot_shape_field
    from ..plotting.figures import STYLE

    chain = problem.scenario.chain
    pa, pb, _ = geo.gait_curve(chain)
    result = geo.gait_displacement(chain)
    centre = np.array([pa.mean(), pb.mean()])
    extent = max(np.ptp(pa), np.ptp(pb)) / 2
    half = args.half_width or max(2 * extent, 0.5)
    axis_a = np.linspace(centre[0] - half, centre[0] + half, args.grid)
    axis_b = np.linspace(centre[1] - half, centre[1] + half, args.grid)
    grid_a, grid_b = np.meshgrid(axis_a, axis_b, indexing="ij")
    A = geo.connection(chain, grid_a, grid_b)
    F = geo.curvature(chain, grid_a, grid_b)
    a, b = chain.prescribed_joints
    names = (f"phi{a}", f"phi{b}")
    args.out.mkdir(parents=True, exist_ok=True)
    rows = ("v1", "v2", "omega")
    fig = Figure(figsize=(8.0, 10.0), dpi=STYLE["dpi"], layout="constrained")
    axes = fig.subplots(3, 2)
    for i, row in enumerate(rows):
        for j, name in enumerate(names):
            plot_shape_field(axes[i, j], grid_a, grid_b, A[..., i, j], gait=(pa, pb),
                             names=names, title=f"A: {row} per d{name}")
    fig.suptitle(f"{problem.name}: the local connection, body velocity = -A(phi) phi'",
                 fontsize=STYLE["title_size"])
    with atomic_path(args.out / "connection.png") as tmp:
        fig.savefig(tmp, format="png")
    fig = Figure(figsize=(6.0, 12.0), dpi=STYLE["dpi"], layout="constrained")
    for ax, k, label in zip(fig.subplots(3, 1), range(3), ("x", "y", "theta"), strict=True):
        plot_shape_field(ax, grid_a, grid_b, F[..., k], gait=(pa, pb), names=names,
                         title=f"curvature, {label}: exact {result.exact[k]:.4g}, "
                               f"area integral {result.area_integral[k]:.4g} per cycle")
    fig.suptitle(f"{problem.name}: height functions d(-A) + [A_a, A_b]",
                 fontsize=STYLE["title_size"])
    with atomic_path(args.out / "height_functions.png") as tmp:
        fig.savefig(tmp, format="png")
    text = json.dumps({"provenance": problem.scenario.label, "joints": [a, b],
                       **result.as_dict()}, indent=2)
    atomic_write(args.out / "displacement.json",
                 lambda tmp: Path(tmp).write_text(text + "\n", encoding="utf-8"))
    print(f"wrote connection.png, height_functions.png, displacement.json to {args.out}")
    print("per cycle: exact (x, y, theta) = (" + ", ".join(f"{v:.6g}" for v in result.exact)
          + "), area integral = (" + ", ".join(f"{v:.6g}" for v in result.area_integral) + ")")
    return 0
