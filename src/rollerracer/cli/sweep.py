"""``rollerracer sweep``: run a study file on Dask into a Zarr store (resumable)."""

from __future__ import annotations

import argparse

from .common import positive_int, require_extra

HELP = "run a parameter study (a TOML study file) on Dask into a Zarr store; resumable"


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``sweep`` command."""
    parser = subparsers.add_parser(
        "sweep",
        help=HELP,
        description="Compute the quantities of a study file over its axes (lists, linspace, "
        "logspace) or sampling design (sobol, lhs) on a dask.distributed cluster: a "
        "LocalCluster with one worker per core by default, or the scheduler given with "
        "--scheduler. The grid is cut into chunks, one task each; every finished chunk is "
        "committed to the Zarr store, so the same command after a crash or kill computes "
        "only the missing chunks. A point that fails gets NaN and an error code (variable "
        "'error'). See docs/studies.md for the file format and the quantities.",
        epilog="Example: rollerracer sweep studies/alpha_beta_frictionless.toml "
        "--out ab.zarr --netcdf ab.nc",
    )
    parser.add_argument("study", metavar="STUDY.toml", help="the study file")
    parser.add_argument("--out", metavar="STORE.zarr", required=True,
                        help="the Zarr store (created, or resumed if it holds the same study)")
    parser.add_argument("--netcdf", metavar="FILE.nc",
                        help="also write the finished result as NetCDF")
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--scheduler", metavar="ADDRESS",
                       help="address of a running dask scheduler, e.g. tcp://host:8786")
    where.add_argument("--workers", metavar="N", type=positive_int(1), default=None,
                       help="workers of the LocalCluster (default: the number of cores)")
    where.add_argument("--serial", action="store_true",
                       help="no Dask: compute the chunks one after the other in this process")
    parser.add_argument("--in-process", action="store_true",
                        help="LocalCluster workers as threads of this process, not processes")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.add_argument("--list-quantities", action="store_true",
                        help="print the catalogue of quantities and exit (STUDY is ignored)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Load the study, run the missing chunks, print a summary."""
    from ..studies import load_study, open_study, run_study, to_netcdf
    from ..studies.catalogue import group, quantity, quantity_names

    if args.list_quantities:
        for name in quantity_names():
            q = quantity(name)
            print(f"{name:28s} [{q.group}{', grid' if q.grid else ''}] {q.long_name}")
        for g in sorted({quantity(n).group for n in quantity_names()}):
            opts = ", ".join(f"{k}={o.default!r}" for k, o in group(g).options.items())
            print(f"options of {g}: {opts}")
        return 0
    require_extra("sweep", "studies")
    study = load_study(args.study)
    if args.netcdf:
        from ..io import check_writable

        check_writable(args.netcdf)
    report = run_study(study, args.out, scheduler=args.scheduler, workers=args.workers,
                       processes=not args.in_process, serial=args.serial,
                       progress=not args.no_progress)  # a bar, or one line per chunk in a log
    errors = ", ".join(f"{k}: {v}" for k, v in report.errors.items()) or "none"
    print(f"{report.path}: {report.points} points in {report.chunks} chunks; computed "
          f"{report.computed}, already done {report.already_done}; {report.seconds:.1f} s; "
          f"points with errors: {errors}")
    if args.netcdf:
        to_netcdf(open_study(args.out), args.netcdf)
        print(f"wrote {args.netcdf}")
    return 0
