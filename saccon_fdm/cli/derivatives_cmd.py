"""``saccon-fdm derivatives build --from DIR... --out TABLES [--tables BASE] [--method M] [--json]``.

Writes a table set whose dynamic terms are the CFD derivatives of forced-oscillation runs
(:mod:`saccon_fdm.oscillation.tables`) where they exist and the base set's elsewhere, so
``saccon-fdm export jsbsim --tables TABLES`` flies them.
"""

from __future__ import annotations

from saccon_fdm.cli.common import emit, load_tables

__all__ = ["add_parser"]


def add_parser(sub) -> None:
    """Register the ``derivatives`` command (build) on the sub-parser collection ``sub``."""
    p = sub.add_parser("derivatives", help="dynamic derivatives of CFD forced oscillations into a table set")
    s = p.add_subparsers(dest="action", metavar="ACTION")
    s.required = True
    b = s.add_parser("build", help="table set with the CFD dynamic derivatives (low fidelity where none)")
    b.add_argument("--from", dest="runs", nargs="+", required=True, metavar="DIR",
                   help="oscillation run directories ('saccon-fdm cfd oscillate --out DIR')")
    b.add_argument("--out", required=True, help="output table directory")
    b.add_argument("--tables", default=None, help="base table set (default: embedded SLE vlm)")
    b.add_argument("--method", default="fourier", help="fourier (default), lrm or single_point")
    b.add_argument("--json", action="store_true")
    b.set_defaults(func=_build)


def _build(args) -> int:
    from saccon_fdm.oscillation.tables import build_from_runs

    info = build_from_runs(args.runs, args.out, load_tables(args.tables), args.method)
    lines = [f"table set written to {info['out']} (dynamic terms by {info['method']} from {len(info['runs'])} "
             f"run(s); {info['low_fidelity_source']} elsewhere):"]
    for term, pts in sorted(info["terms"].items()):
        lines.append(f"  {term}: " + ", ".join(f"alpha {a:g} deg {v:.4f}" for a, v in pts))
    emit(info, args.json, "\n".join(lines))
    return 0
