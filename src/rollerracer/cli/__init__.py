"""Command-line interface: ``rollerracer <command> [options]``.

The CLI is thin: it parses arguments, calls the library and prints. Each command lives in its
own module ``rollerracer.cli.<name>`` exposing ``register(subparsers)``, which adds a
subparser and sets ``func`` (called with the parsed arguments, returning an exit status). To add
a command, write its module and add its name to :data:`COMMANDS`.

Every :class:`~rollerracer.errors.RollerRacerError` and every usage error becomes one line
``rollerracer: error: <message>`` on stderr and exit status 2, without a traceback (a
:class:`~rollerracer.errors.BudgetError` also names the command's option that raises the
budget, when the command has one); Ctrl-C exits with status 130. A command that needs an
optional extra (``sweep``, ``map``: studies; ``explore``: explorer; ``animate`` to MP4: video)
and runs without it prints one such line naming the extra to install
(:func:`~rollerracer.cli.common.require_extra` checks first; an import of an extra's module
deeper in a command is caught here too).
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence
from typing import NoReturn

from .._version import __version__
from ..errors import BudgetError, RollerRacerError

__all__ = ["main", "build_parser", "COMMANDS", "UsageError"]

#: Command modules, in the order ``--help`` lists them. One line per command.
COMMANDS: tuple[str, ...] = (
    "presets",
    "simulate",
    "analyze",
    "slip",
    "equations",
    "reproduce",
    "animate",
    "plot",
    "explore",
    "sweep",
    "map",
    "optimize",
    "plan",
    "export",
    "geometry",
)

PROG = "rollerracer"


class UsageError(Exception):
    """A command-line usage error (bad option, missing argument)."""


class ArgumentParser(argparse.ArgumentParser):
    """An ArgumentParser that raises :class:`UsageError` instead of printing and exiting."""

    def error(self, message: str) -> NoReturn:
        raise UsageError(f"{message} (see '{self.prog} --help')")


def build_parser() -> ArgumentParser:
    """The top-level parser with one subparser per module in :data:`COMMANDS`."""
    parser = ArgumentParser(
        prog=PROG,
        description=(
            "Dynamics of the nonholonomic Roller Racer with a prescribed periodic hinge angle "
            "phi(t) (Bizyaev, Borisov, Mamaev, Regular and Chaotic Dynamics 23 (2018) 983-994). "
            "All quantities are dimensionless; angles are in radians."
        ),
        epilog=f"Run '{PROG} COMMAND --help' for the options of a command.",
    )
    parser.add_argument(
        "--version", action="version", version=f"{PROG} {__version__}",
        help="print the version and exit",
    )  # fmt: skip
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", title="commands")
    for name in COMMANDS:
        importlib.import_module(f"{__name__}.{name}").register(subparsers)
    for sub in subparsers.choices.values():  # --version works after any command too
        sub.add_argument(
            "--version", action="version", version=f"{PROG} {__version__}",
            help="print the version and exit",
        )  # fmt: skip
    return parser


def _error(message: str) -> int:
    print(f"{PROG}: error: {' '.join(str(message).split())}", file=sys.stderr)
    return 2


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line ``argv`` (default ``sys.argv[1:]``) and return the exit status."""
    args = None
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
        if args.command is None:
            raise UsageError(f"a command is required, one of: {', '.join(COMMANDS)} "
                             f"(see '{PROG} --help')")  # fmt: skip
        return int(args.func(args) or 0)
    except BudgetError as exc:  # name the option of this command that raises the budget
        from .common import budget_hint

        return _error(str(exc) + budget_hint(exc.option, args))
    except (RollerRacerError, UsageError) as exc:
        return _error(str(exc))
    except ImportError as exc:  # a module of an optional extra, imported deep in a command
        from .common import extra_of, missing_extra_message

        extra = extra_of(exc)
        if extra is None or args is None:
            raise
        return _error(f"{missing_extra_message(args.command, extra)} ({exc})")
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130
    except SystemExit as exc:  # --help and --version exit through argparse
        code = exc.code
        return code if isinstance(code, int) else (0 if code is None else _error(str(code)))
