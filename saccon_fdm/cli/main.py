"""``saccon-fdm``: the command line of the toolchain.

Library code logs; this module and its command modules print.  Bad input exits with status 2
and a message naming the field, the value and what is allowed.
"""

from __future__ import annotations

import argparse
import logging
import sys

from saccon_fdm import __version__
from saccon_fdm.cli import (
    bench_cmd,
    campaign_cmd,
    cfd_cmd,
    check_cmd,
    demo_cmd,
    derivatives_cmd,
    export_cmd,
    geometry_cmd,
    grid_cmd,
    plan_cmd,
    replay_cmd,
    report_cmd,
    tables_cmd,
    trim_cmd,
)

__all__ = ["main", "build_parser"]

COMMANDS = {
    "geometry": geometry_cmd,
    "tables": tables_cmd,
    "export": export_cmd,
    "trim": trim_cmd,
    "demo": demo_cmd,
    "bench": bench_cmd,
    "cfd": cfd_cmd,
    "plan": plan_cmd,
    "replay": replay_cmd,
    "check": check_cmd,
    "campaign": campaign_cmd,
    "grid": grid_cmd,
    "report": report_cmd,
    "derivatives": derivatives_cmd,
}
"""Command name -> module with ``add_parser(subparsers)`` and ``run(args)``."""


def build_parser() -> argparse.ArgumentParser:
    """The ``saccon-fdm`` argument parser with every command registered."""
    parser = argparse.ArgumentParser(prog="saccon-fdm", description="SACCON CFD flight-dynamics toolchain")
    parser.add_argument("--version", action="version", version=f"saccon-fdm {__version__}")
    parser.add_argument("-v", "--verbose", action="store_true", help="log progress to stderr")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for module in COMMANDS.values():
        module.add_parser(sub)
    return parser


def main(argv=None) -> int:
    """Entry point of ``saccon-fdm``: parse ``argv``, run the command, return its exit status (2 on bad input)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(
        level=logging.INFO if args.verbose else logging.WARNING, format="%(levelname)s %(name)s: %(message)s"
    )
    try:
        return int(args.func(args) or 0)
    except (ValueError, FileNotFoundError, KeyError) as exc:
        msg = exc.args[0] if isinstance(exc, KeyError) and exc.args else exc
        sys.stderr.write(f"saccon-fdm {args.command}: error: {msg}\n")
        return 2
    except KeyboardInterrupt:
        sys.stderr.write("interrupted\n")
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
