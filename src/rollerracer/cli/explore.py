"""``rollerracer explore``: serve the interactive explorer on this computer."""

from __future__ import annotations

import argparse

from ..engines import engine_names
from ..presets import preset_names
from .common import positive_int, require_extra

HELP = "serve the interactive explorer (sliders, plots, downloads) on 127.0.0.1"


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``explore`` command."""
    parser = subparsers.add_parser(
        "explore",
        help=HELP,
        description="Serve a local web page (Panel on a Bokeh server, loopback address only) "
        "with a preset picker, inputs for every parameter (the physical ones, in SI, for toy), "
        "the Coulomb floor (mu), the control, the initial state, "
        "t_end and the engine, plots of the path of P with the vehicle at a chosen time, "
        "v1, omega, lambda1, lambda2 and any further column of the run, the 'analyze' "
        "summary, and downloads of the configuration (TOML) and the trajectory (CSV). "
        "Needs the 'explorer' extra (Panel, Bokeh). Stop it with Ctrl-C.",
        epilog="Example: rollerracer explore --preset fig9 --port 5007",
    )
    parser.add_argument(
        "--port", metavar="N", type=positive_int(0), default=5006,
        help="port on 127.0.0.1 (default: 5006; 0 picks a free one)",
    )  # fmt: skip
    parser.add_argument(
        "--preset", metavar="NAME", default="fig3",
        help=f"preset shown first (default: fig3); one of {', '.join(preset_names())}",
    )  # fmt: skip
    parser.add_argument(
        "--engine", choices=(*engine_names(), "auto"), default="periodic",
        help="engine selected first (default: periodic, the fastest; changeable on the page)",
    )  # fmt: skip
    parser.add_argument(
        "--no-browser", action="store_true", help="only print the URL, do not open a browser",
    )  # fmt: skip
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Serve until Ctrl-C, after printing the URL."""
    require_extra("explore", "explorer")
    from ..explorer import serve

    serve(args.preset, args.port, args.engine, open_browser=not args.no_browser,
          announce=lambda line: print(line, flush=True))
    return 0
