"""``rollerracer animate``: a top-down animation of a run (GIF or MP4)."""

from __future__ import annotations

import argparse
from pathlib import Path

from .common import (
    add_problem_options,
    is_chain,
    positive_float,
    positive_int,
    require_extra,
    resolve_problem,
)

HELP = "write a top-down animation of the racer (GIF, or MP4 with the 'video' extra)"

#: output samples of the run per frame (the trail and interpolation use them)
SAMPLES_PER_FRAME = 20


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``animate`` command."""
    parser = subparsers.add_parser(
        "animate",
        help=HELP,
        description="Simulate one run and draw it from above: platform 1 (P-C1), platform 2 "
        "(P-C2), the wheel pairs as bars across C1 and C2, the hinge P and its trail, with "
        "the time and v1. The whole run is shown in --duration seconds at --fps frames per "
        "second; the view follows the racer when it leaves the frame. .gif files are "
        "written with Pillow; .mp4 files need the ffmpeg of imageio-ffmpeg "
        "(pip install 'rollerracer[video]').",
        epilog="Example: rollerracer animate --preset fig5 --t-end 150 --out fig5.gif",
    )
    add_problem_options(parser)
    group = parser.add_argument_group("animation")
    group.add_argument(
        "--out", metavar="FILE", type=Path, required=True,
        help="output file, FILE.gif or FILE.mp4",
    )  # fmt: skip
    group.add_argument(
        "--fps", metavar="N", type=positive_int(1), default=15,
        help="frames per second (default: 15)",
    )  # fmt: skip
    group.add_argument(
        "--duration", metavar="SECONDS", type=positive_float, default=10.0,
        help="length of the animation in seconds; frames = fps x duration (default: 10)",
    )  # fmt: skip
    group.add_argument(
        "--size", metavar="PIXELS", type=positive_int(64), default=480,
        help="width and height of a frame in pixels (default: 480)",
    )  # fmt: skip
    group.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Resolve the problem, check the output, simulate and animate."""
    from ..plotting.animate import animate, check_request
    from ..plotting.figures import parameter_line
    from ..presets import provenance
    from ..simulation import simulate

    problem = resolve_problem(args)
    if args.out.suffix.lower() == ".mp4":
        require_extra("animate", "video", "to write MP4 (a .gif needs none)")
    # unknown type, unwritable folder, missing ffmpeg, a budget: fail before the run
    check_request(args.out, args.fps, args.duration, args.size)
    frames = max(2, round(args.fps * args.duration))
    if is_chain(problem):
        from ..plotting.animate import animate_chain

        run = simulate(problem.scenario, samples=max(2001, SAMPLES_PER_FRAME * frames))
        chain = problem.scenario.chain
        result = animate_chain(run, args.out, fps=args.fps, duration=args.duration,
                               progress=not args.quiet, size_px=args.size,
                               title=f"{provenance(problem)}, t in [0, {problem.t_end:g}]: "
                                     f"{chain.n_platforms} platforms, joints "
                                     f"{', '.join(j.kind for j in chain.joints)}")
        print(f"wrote {result.frames} frames ({result.fps} fps) to {result.path}")
        return 0
    traj = simulate(problem.params, problem.control, problem.t_end, **problem.initial,
                    samples=max(2001, SAMPLES_PER_FRAME * frames))  # fmt: skip
    result = animate(traj, args.out, fps=args.fps, duration=args.duration,
                     progress=not args.quiet, size_px=args.size,
                     title=f"{provenance(problem)}, t in [0, {problem.t_end:g}]: "
                           f"{parameter_line(problem)}")  # fmt: skip
    print(f"wrote {result.frames} frames ({result.fps} fps) to {result.path}")
    return 0
