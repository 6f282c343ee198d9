"""``rollerracer presets``: list the named parameter sets."""

from __future__ import annotations

import argparse
import json

from ..presets import chain_preset_names, hinge_preset_names, preset, preset_names

HELP = "list the presets: one per figure panel of the paper, and those beyond it"


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``presets`` command."""
    parser = subparsers.add_parser(
        "presets",
        help=HELP,
        description="List the presets: parameter sets, controls, initial states and time "
        "spans of the paper's figures, the physical racer 'toy' (skidding, docs/skidding.md) "
        "and the torque- and servo-driven hinge presets (docs/hinge.md). Use a name with "
        "'--preset NAME' in other commands.",
    )
    parser.add_argument(
        "--json", action="store_true",
        help="print every preset in full (parameters, control, initial state, source) as JSON",
    )  # fmt: skip
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Print the table (or JSON) of presets: those of presets/, the hinge presets, the chains."""
    presets = [preset(name) for name in (*preset_names(), *hinge_preset_names(),
                                         *chain_preset_names())]
    if args.json:
        print(json.dumps([p.as_config() for p in presets], indent=2, ensure_ascii=False))
        return 0
    rows = [("name", "figure", "t_end", "description")]
    rows += [(p.name, p.figure, f"{p.t_end:g}", p.description) for p in presets]
    widths = [max(len(row[i]) for row in rows) for i in range(3)]
    for row in rows:
        print("  ".join(cell.ljust(w) for cell, w in zip(row[:3], widths, strict=True)), row[3])
    return 0
