"""``rollerracer map``: a regime map (heatmap and contours) of a study store, as PNG or SVG."""

from __future__ import annotations

import argparse

HELP = "draw one quantity of a study store over two of its axes (PNG or SVG)"


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``map`` command."""
    parser = subparsers.add_parser(
        "map",
        help=HELP,
        description="Draw a heatmap with contours of one quantity of a finished sweep over "
        "two of its axes; the points where the control is singular (S1 = 0) are hatched, "
        "other failed points grey, and the boundary <G1> = 0 is dashed where the study has "
        "mean_G1 (or omega_class).",
        epilog="Example: rollerracer map ab.zarr --x alpha --y beta "
        "--quantity speed_gain_per_period --out ab.png",
    )
    parser.add_argument("store", metavar="STORE.zarr", help="a store written by 'sweep'")
    parser.add_argument("--x", required=True, metavar="AXIS", help="the axis along x")
    parser.add_argument("--y", required=True, metavar="AXIS", help="the axis along y")
    parser.add_argument("--quantity", required=True, metavar="NAME", help="what to draw")
    parser.add_argument("--select", metavar="DIM=VALUE", action="append", default=[],
                        help="fix another dim (nearest coordinate value; an index for "
                        "dims without coordinates such as xy)")
    parser.add_argument("--out", metavar="FILE.png|FILE.svg", default=None,
                        help="output image (default: STORE_QUANTITY.png)")
    parser.add_argument("--title", default=None,
                        help="title of the map (matplotlib mathtext between $...$; a literal "
                        "dollar as \\$)")
    parser.add_argument("--style", choices=("default", "paper"), default="default",
                        help="paper: serif fonts, 3.4 x 2.6 in (an article column), no "
                        "default title, tight layout, 300 dpi")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Open the store, draw, write the image atomically."""
    from pathlib import Path

    from ..errors import OutputError
    from ..io import atomic_path, check_writable, parse_set
    from ..studies.store import load_result
    from .common import require_extra

    require_extra("map", "studies")

    out = Path(args.out) if args.out else Path(
        f"{Path(args.store).with_suffix('')}_{args.quantity}.png")
    suffix = out.suffix.lower()
    if suffix not in (".png", ".svg"):
        raise OutputError(f"--out must end in .png or .svg, got {str(out)!r}")
    check_writable(out)
    select = parse_set(args.select)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..plotting.maps import check_title, map_style, plot_map

    if args.title is not None:
        check_title(args.title)  # before the store is read
    ds = load_result(args.store)
    with map_style(args.style):
        ax = plot_map(ds, args.x, args.y, args.quantity, select=select, title=args.title,
                      style=args.style)  # fmt: skip
        try:
            with atomic_path(out) as tmp:
                ax.figure.savefig(tmp, format=suffix[1:],
                                  dpi=300 if args.style == "paper" else 130)  # fmt: skip
        finally:
            plt.close(ax.figure)
    print(f"wrote {out}")
    return 0
