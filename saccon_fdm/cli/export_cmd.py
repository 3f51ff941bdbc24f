"""``saccon-fdm export jsbsim --tables DIR --root ROOT [--cg X|auto]`` and ``export daveml --out FILE.dml``."""

from __future__ import annotations

from saccon_fdm.cli.common import emit, load_tables

__all__ = ["add_parser"]


def add_parser(sub) -> None:
    """Register the ``export`` command (jsbsim, daveml) on the sub-parser collection ``sub``."""
    p = sub.add_parser("export", help="export the aircraft package")
    s = p.add_subparsers(dest="format", metavar="FORMAT")
    s.required = True
    j = s.add_parser("jsbsim", help="JSBSim aircraft, engines, IC files and scripts")
    j.add_argument("--tables", default=None, help="table directory (default: embedded SLE vlm)")
    j.add_argument("--root", required=True, help="JSBSim root to write aircraft/ and scripts/ into")
    j.add_argument(
        "--cg",
        default="auto",
        help="CG aft of the apex, model scale [m], or 'auto' (trims without vectoring at 79.2 m/s)",
    )
    j.add_argument("--name", default="SACCON", help="aircraft name: folder aircraft/NAME, scripts/name_*.xml "
                                                   "(default SACCON)")
    j.add_argument("--json", action="store_true")
    j.set_defaults(func=_jsbsim)
    d = s.add_parser("daveml", help="DAVE-ML (AIAA S-119) aerodynamic model with check cases")
    d.add_argument("--tables", default=None, help="table directory (default: embedded SLE vlm)")
    d.add_argument("--out", required=True, help="DAVE-ML file to write (.dml)")
    d.add_argument("--cg", default="auto", help="CG aft of the apex, model scale [m], or 'auto' (as export jsbsim): "
                                                "the rate derivatives are moved to it, as in the JSBSim aircraft")
    d.add_argument(
        "--shots",
        type=int,
        default=12,
        help="random check cases between breakpoints, besides 4 on breakpoints (default 12)",
    )
    d.add_argument("--seed", type=int, default=2026, help="seed of the random check cases")
    d.add_argument("--json", action="store_true")
    d.set_defaults(func=_daveml)


def _jsbsim(args) -> int:
    from saccon_fdm.export.jsbsim import export_jsbsim
    from saccon_fdm.export.jsbsim.package import ExportSettings
    from saccon_fdm.flight.placement import resolve_cg

    tables = load_tables(args.tables)
    aircraft = resolve_cg(args.cg, tables)
    files = export_jsbsim(tables, aircraft, args.root, ExportSettings(name=args.name))
    info = {
        "root": args.root,
        "files": [str(f) for f in files],
        "cg_x_model_m": aircraft.cg_x_model,
        "tables": tables.provenance.label,
    }
    emit(
        info,
        args.json,
        f"JSBSim package ({tables.provenance.label}, CG {aircraft.cg_x_model:.4f} m model scale) written:\n"
        + "\n".join(f"  {f}" for f in files),
    )
    return 0


def _daveml(args) -> int:
    from saccon_fdm.export.daveml import DavemlSettings, ShotSettings, export_daveml, read
    from saccon_fdm.flight.placement import resolve_cg
    from saccon_fdm.tables.rate_centre import rates_about

    if args.shots < 0:
        raise ValueError(f"--shots = {args.shots}: must be >= 0")
    tables = load_tables(args.tables)
    aircraft = resolve_cg(args.cg, tables)
    tables = rates_about(tables, aircraft.cg_x_model)          # the rate terms of the JSBSim aircraft
    path = export_daveml(tables, args.out, DavemlSettings(shots=ShotSettings(n_random=args.shots, seed=args.seed)))
    model = read(path)
    results = model.check()
    failed = [r for r in results if not r.passed]
    info = {"file": str(path), "tables": tables.provenance.label, "cg_x_model_m": aircraft.cg_x_model,
            "check_cases": model.n_shots, "checked_outputs": len(results), "failed": len(failed)}
    emit(info, args.json, (
        f"DAVE-ML model ({tables.provenance.label}) written to {path}\n"
        f"  {model.n_shots} check cases, {len(results)} outputs re-evaluated from the file: {len(failed)} failed"
    ))
    return 1 if failed else 0
