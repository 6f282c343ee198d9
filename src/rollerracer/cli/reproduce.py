"""``rollerracer reproduce``: redraw every figure of the paper, an animation and the report."""

from __future__ import annotations

import argparse
from pathlib import Path

HELP = "redraw every figure of the paper with an animation and a comparison report"


def _formats(text: str) -> tuple[str, ...]:
    from ..reproduce import FORMATS

    items = tuple(f.strip().lower() for f in text.split(",") if f.strip())
    bad = [f for f in items if f not in FORMATS]
    if bad or not items:
        raise argparse.ArgumentTypeError(
            f"unknown format(s) {', '.join(bad) or '(none)'}; allowed: {', '.join(FORMATS)}"
        )
    return items


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``reproduce`` command."""
    parser = subparsers.add_parser(
        "reproduce",
        help=HELP,
        description="Simulate and draw every panel of Figs 3-10 of the paper (fig3a.png ... "
        "fig10c.png) with the paper's parameters, write the animation fig5.gif and the report "
        "report.md / report.html: for each figure the parameters, the time span, key numbers "
        "computed by the library and a point-by-point comparison with the printed figure, "
        "with the alternative readings that fit a disagreeing figure best. Panels whose files "
        "and recorded inputs (manifest.json) are unchanged are not recomputed.",
        epilog="Example: rollerracer reproduce --out paper-figures --format png,svg",
    )
    parser.add_argument(
        "--out", metavar="DIR", type=Path, default=Path("paper-figures"),
        help="output folder, created if missing (default: paper-figures)",
    )  # fmt: skip
    parser.add_argument(
        "--format", metavar="FMT[,FMT]", type=_formats, default=("png",), dest="formats",
        help="image formats of the panels, comma-separated: png, svg, pdf (default: png)",
    )  # fmt: skip
    parser.add_argument(
        "--force", action="store_true",
        help="recompute every panel, the animation and the checks even when unchanged",
    )  # fmt: skip
    parser.add_argument(
        "--no-animation", action="store_false", dest="animation",
        help="do not write the animation fig5.gif",
    )  # fmt: skip
    parser.add_argument(
        "--no-checks", action="store_false", dest="checks",
        help="skip the runs of alternative readings of the disagreeing figures",
    )  # fmt: skip
    parser.add_argument(
        "--quiet", action="store_true", help="no progress messages on stderr",
    )  # fmt: skip
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run :func:`rollerracer.reproduce.reproduce` and print where the results are."""
    from ..reproduce import reproduce

    result = reproduce(
        args.out, formats=args.formats, progress=not args.quiet, force=args.force,
        animation=args.animation, checks=args.checks,
    )  # fmt: skip
    print(
        f"wrote {len(result.files)} files to {result.out_dir} "
        f"({len(result.computed)} panels computed, {len(result.skipped)} unchanged); "
        f"{result.agreed} of {len(result.comparisons)} printed readings agree; "
        f"report: {result.report_md}"
    )
    return 0
