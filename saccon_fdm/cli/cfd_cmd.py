r"""``saccon-fdm cfd``: steady RANS of the SACCON, and the solver's own command line.

::

    saccon-fdm cfd polar --config sle --mach 0.17 --alpha 0:20:2.5 --level coarse --out out/polar.csv \
        [--model bsl] [--reynolds 1.6e6] [--max-iterations N] [--plots/--no-plots] \
        [--fields DIR [--fields-alpha 10,15] [--stations 0.3,0.6,0.9]]
    saccon-fdm cfd sample --mach 0.17 --alpha 10 [--beta 0] [--delta-ail 0] [--level coarse] [--store PATH] [--json]
    saccon-fdm cfd fields DIR/STEM_restart.npz [--out DIR] [--stations 0.3,0.6,0.9]
    saccon-fdm cfd compare out/polar.csv [--cg 0.50,0.55]  # beside the thesis and low-fidelity figures
    saccon-fdm cfd run CASE.toml [--restart FILE]       # forwarded to 'cfd' (cfd.cli)

``sample`` runs one direct RANS sample (:mod:`saccon_fdm.campaign.direct`, into a sample store
when ``--store`` is given; a rerun returns the stored row, a killed one continues from its
checkpoint); ``polar`` and ``fields`` are handled here (:mod:`saccon_fdm.rans.polar`,
:mod:`saccon_fdm.plots.fields`); every other subcommand goes to the ``cfd`` command line.  The
polar prints one line per angle and resumes from its sample store when rerun.  Exit status: 0 every
angle converged, 1 some did not, 2 bad input.
"""
from __future__ import annotations

import argparse
import math
import sys

__all__ = ["add_parser", "sample_parser", "polar_parser", "fields_parser", "compare_parser", "LOCAL_COMMANDS"]


def add_parser(sub) -> None:
    """Register the ``cfd`` command on the sub-parser collection ``sub``."""
    p = sub.add_parser("cfd", help="SACCON steady RANS (polar, fields) and the solver's command line (run, quality)",
                       add_help=False)
    p.add_argument("-h", "--help", action="store_true", dest="cfd_help", help="list the subcommands")
    p.add_argument(
        "rest", nargs=argparse.REMAINDER, help="polar ..., fields ..., or arguments of 'cfd' (run CASE.toml)"
    )
    p.set_defaults(func=_cfd)


def _floats(text: str, name: str) -> tuple:
    try:
        out = tuple(float(s) for s in text.split(",") if s.strip())
    except ValueError:
        raise ValueError(f"{name} = {text!r}: give a comma list of numbers") from None
    if not out:
        raise ValueError(f"{name} = {text!r}: give a comma list of numbers")
    return out


def polar_parser() -> argparse.ArgumentParser:
    """The argument parser of ``saccon-fdm cfd polar``."""
    p = argparse.ArgumentParser(prog="saccon-fdm cfd polar", description="steady RANS polar of the SACCON over alpha "
                                "(CSV written angle by angle; rerun to resume)")
    p.add_argument("--config", default="sle", help="sle or rle (default sle)")
    p.add_argument("--level", default="coarse", help="grid level: coarse, medium, fine (default coarse)")
    p.add_argument("--span", default="half", help="half (symmetry plane) or full (default half)")
    p.add_argument("--model", default="bsl", help="turbulence model (default bsl)")
    p.add_argument("--mach", type=float, default=0.17, help="free-stream Mach number (default 0.17)")
    p.add_argument("--reynolds", type=float, default=1.6e6, help="Reynolds number on c_ref (default 1.6e6)")
    p.add_argument("--alpha", required=True, help="angles [deg]: start:stop:step (end included) and/or a comma list")
    p.add_argument("--beta", type=float, default=0.0, help="sideslip [deg] (default 0)")
    p.add_argument("--delta-ail", type=float, default=0.0, help="aileron deflection [deg] (default 0)")
    p.add_argument("--out", default=None, help="polar CSV file, a view of the store's rows (the plot goes next to it)")
    p.add_argument("--store", default=None, help="sample store holding the polar (default: the --out path with "
                   "suffix .sqlite); rerun to resume")
    p.add_argument("--max-iterations", type=int, default=None, help="iteration limit per angle (default the solver's)")
    p.add_argument("--plots", action=argparse.BooleanOptionalAction, default=True, help="write the CL/CD/Cm plot")
    p.add_argument("--warm-start", action="store_true", help="start each angle from the last converged state")
    p.add_argument("--retry-unconverged", action="store_true", help="rerun angles stored as not converged")
    p.add_argument("--fields", metavar="DIR", help="write surface-Cp and x-vorticity pictures (and restarts) here")
    p.add_argument("--fields-alpha", help="angles [deg] to draw (comma list; default every angle)")
    p.add_argument("--stations", default="0.3,0.6,0.9", help="slice positions, fractions of the root chord")
    return p


def fields_parser() -> argparse.ArgumentParser:
    """The argument parser of ``saccon-fdm cfd fields``."""
    p = argparse.ArgumentParser(prog="saccon-fdm cfd fields", description="surface-Cp and x-vorticity pictures of a "
                                "polar restart file (written by 'polar --fields')")
    p.add_argument("restart", help="STEM_restart.npz")
    p.add_argument("--out", help="output directory (default: the restart's)")
    p.add_argument("--stations", default="0.3,0.6,0.9", help="slice positions, fractions of the root chord")
    return p


def _polar(argv) -> int:
    from pathlib import Path

    from saccon_fdm.rans.polar import FieldsRequest, PolarSettings, parse_alpha_list

    args = polar_parser().parse_args(argv)
    alphas = parse_alpha_list(args.alpha)
    if args.out is None and args.store is None:
        raise ValueError("--out and --store: give at least one (the polar CSV and/or the sample store)")
    if args.out is not None and not args.out.lower().endswith(".csv"):
        raise ValueError(f"--out = {args.out!r}: must end in .csv")
    settings = PolarSettings(config=args.config, level=args.level, span=args.span, model=args.model, mach=args.mach,
                             reynolds=args.reynolds, beta_deg=args.beta, delta_ail_deg=args.delta_ail,
                             max_iterations=args.max_iterations, warm_start=args.warm_start)
    fields = None
    if args.fields_alpha and not args.fields:
        raise ValueError("--fields-alpha needs --fields DIR")
    if args.fields:
        pick = parse_alpha_list(args.fields_alpha) if args.fields_alpha else None
        missing = [a for a in pick or () if not any(abs(a - b) < 1e-9 for b in alphas)]
        if missing:
            raise ValueError(
                f"--fields-alpha = {args.fields_alpha!r}: {missing} not in the polar's angles {list(alphas)}"
            )
        from saccon_fdm.plots.fields import write_fields

        fields = FieldsRequest(args.fields, write_fields, pick, _floats(args.stations, "--stations"))

    bar = _ProgressBar()

    def show(row, resumed, where="CSV"):
        bar.close()
        tag = f"in {where} " if resumed else ""
        print(f"alpha {float(row['alpha_deg']):7.3f} deg: {tag}CL {float(row['CL'] or 'nan'): .5f} "
              f"CD {float(row['CD'] or 'nan'): .5f} Cm {float(row['Cm'] or 'nan'): .5f}  {row['reason']}, "
              f"{row['iterations']} it, {float(row['wall_time_s'] or 'nan'):.1f} s", flush=True)

    plot = None
    if args.plots:
        from saccon_fdm.plots.polar import plot_polar as plot
    from saccon_fdm.campaign.polar_store import import_polar_csv, polar_rows, run_store_polar, write_polar_csv

    store = Path(args.store) if args.store else Path(args.out).with_suffix(".sqlite")
    if args.out and Path(args.out).is_file() and not store.exists():
        ids = import_polar_csv(args.out, store)         # an earlier CSV-ledger polar: its rows resume
        print(f"imported {len(ids)} rows of {args.out} into {store}")
    counts = {"run": 0, "stored": 0}

    def show_store(row, resumed):
        counts["stored" if resumed else "run"] += 1
        show(row, resumed, "store")
        if args.out:
            write_polar_csv(_group(polar_rows(store), row), args.out)

    def show_fields(a, paths):
        print(f"alpha {a:g} deg: wrote " + ", ".join(str(paths[k]) for k in ("cp", "vorticity", "restart")
                                                     if paths.get(k)))

    rows = run_store_polar(settings, alphas, store, retry_unconverged=args.retry_unconverged, on_row=show_store,
                           iteration_callback=bar, fields=fields, on_fields=show_fields)
    print(f"store {store}: {counts['run']} run, {counts['stored']} from the store")
    if args.out:
        print(f"wrote {args.out}")
    if plot is not None:
        png = Path(args.out or store).with_suffix(".png")
        print(f"wrote {plot(_group(polar_rows(store), rows[0]), png)}")
    return 0 if all(r["converged"] == "True" for r in rows) else 1


def _group(rows, like) -> list:
    """The rows of the same polar (settings but the angle) as ``like``."""
    keys = ("config", "level", "span", "model", "mach", "reynolds", "beta_deg", "delta_ail_deg")
    return [r for r in rows if all(str(r[k]) == str(like[k]) for k in keys)]


class _ProgressBar:
    """A tqdm bar (stderr) over one angle's iterations: residual drop, CFL, CL, CD."""

    def __init__(self):
        self.bar = None

    def __call__(self, solver) -> bool:
        if self.bar is None:
            from tqdm import tqdm

            total = getattr(getattr(solver, "ctl", None), "max_iterations", None)
            total = None if total is None else total + 1         # iterations 0 .. max_iterations
            self.bar = tqdm(total=total, unit="it", leave=False, dynamic_ncols=True,
                            desc=f"alpha {math.degrees(getattr(solver, 'alpha', 0.0)):g}")
        f = solver.history.forces[-1]
        self.bar.set_postfix_str(f"drop {solver.residual_drop:.2e} CFL {solver.cfl:.3g} CL {f['CL']:.5f} "
                                 f"CD {f['CD']:.5f}")
        self.bar.update(1)
        return False

    def close(self):
        if self.bar is not None:
            self.bar.close()
            self.bar = None


def sample_parser() -> argparse.ArgumentParser:
    """The argument parser of ``saccon-fdm cfd sample``."""
    p = argparse.ArgumentParser(prog="saccon-fdm cfd sample", description="one steady RANS sample of the SACCON "
                                "(half span when beta = delta_ail = 0, full span otherwise)")
    p.add_argument("--mach", type=float, required=True, help="free-stream Mach number (0.05 to 0.6)")
    p.add_argument("--alpha", type=float, required=True, help="angle of attack [deg] (-15 to 30)")
    p.add_argument("--beta", type=float, default=0.0, help="sideslip [deg] (-15 to 15, default 0)")
    p.add_argument("--delta-ail", type=float, default=0.0, help="antisymmetric aileron deflection [deg] (-15 to 15)")
    p.add_argument("--level", default="coarse", help="grid level: tiny, coarse, medium, fine (default coarse)")
    p.add_argument("--config", default="sle", help="sle or rle (default sle)")
    p.add_argument("--model", default="bsl", help="turbulence model (default bsl)")
    p.add_argument("--reynolds", type=float, default=1.6e6, help="Reynolds number on c_ref (default 1.6e6, the tunnel)")
    p.add_argument("--max-iterations", type=int, default=400, help="iteration limit (default 400)")
    p.add_argument("--store", default=None, help="SQLite sample store to record the sample in (and resume from)")
    p.add_argument("--retry-unconverged", action="store_true",
                   help="compute again a stored sample that failed or did not converge")
    p.add_argument("--json", action="store_true", help="print the result as one JSON line")
    return p


_SAMPLE_RANGES = {"mach": (0.05, 0.6), "alpha": (-15.0, 30.0), "beta": (-15.0, 15.0), "delta_ail": (-15.0, 15.0)}


def _sample(argv) -> int:
    import json

    from saccon_fdm.campaign.direct import direct_sample
    from saccon_fdm.rans.source import LEVEL_INDEX, RansSource, RansSourceSettings
    from saccon_fdm.sources.base import AeroConditions

    args = sample_parser().parse_args(argv)
    for name, (lo, hi) in _SAMPLE_RANGES.items():
        v = getattr(args, name)
        if not (math.isfinite(v) and lo <= v <= hi):
            raise ValueError(f"--{name.replace('_', '-')} = {v!r}: allowed [{lo:g}, {hi:g}]")
    if args.level not in LEVEL_INDEX:
        raise ValueError(f"--level = {args.level!r}: allowed {sorted(LEVEL_INDEX)}")
    settings = RansSourceSettings(configuration=args.config, level=args.level, model=args.model,
                                  reynolds=args.reynolds, max_iterations=args.max_iterations)
    bar = None if args.json else _ProgressBar()
    try:
        out = direct_sample(RansSource(settings), AeroConditions.from_degrees(args.mach, args.alpha, args.beta,
                                                                              args.delta_ail),
                            store=args.store, configuration=args.config, level=settings.level_index, callback=bar,
                            retry_unconverged=args.retry_unconverged)
    finally:
        if bar is not None:
            bar.close()
    out["level_name"] = args.level
    if args.json:
        print(json.dumps(out, sort_keys=True, default=float))
    else:
        tag = " (from the store)" if out["resumed"] else ""
        coeffs = " ".join(f"{c} {out[c]: .5f}" if out[c] is not None else f"{c} nan"
                          for c in ("CL", "CD", "CY", "Cl", "Cm", "Cn"))
        print(f"M {args.mach:g} alpha {args.alpha:g} beta {args.beta:g} delta_ail {args.delta_ail:g}{tag}: {coeffs}; "
              f"{'converged' if out['converged'] else 'NOT converged'} ({out['reason']}), {out['iterations']} it, "
              f"{out['wall_time_s']:.1f} s")
    return 0 if out["converged"] else 1


def _import_polar(argv) -> int:
    from saccon_fdm.campaign.polar_store import import_polar_csv

    p = argparse.ArgumentParser(prog="saccon-fdm cfd import-polar", description="put the rows of a polar CSV into a "
                                "sample store (the store then holds the polar; 'cfd polar --store' resumes it)")
    p.add_argument("csv", help="polar CSV")
    p.add_argument("--store", required=True, help="sample store (created if missing)")
    args = p.parse_args(argv)
    from pathlib import Path

    if not Path(args.csv).is_file():
        raise ValueError(f"csv = {args.csv!r}: no such file")
    ids = import_polar_csv(args.csv, args.store)
    print(f"{args.store}: {len(ids)} polar rows of {args.csv}")
    return 0


def _fields(argv) -> int:
    from pathlib import Path

    from saccon_fdm.plots.fields import write_fields
    from saccon_fdm.rans.polar import fields_from_restart

    args = fields_parser().parse_args(argv)
    out = args.out or str(Path(args.restart).parent)
    paths = fields_from_restart(args.restart, out, write_fields, stations=_floats(args.stations, "--stations"))
    print(f"wrote {paths['cp']}, {paths['vorticity']}")
    return 0


def compare_parser() -> argparse.ArgumentParser:
    """The argument parser of ``saccon-fdm cfd compare``."""
    p = argparse.ArgumentParser(prog="saccon-fdm cfd compare", description="a polar CSV beside the thesis numbers "
                                "and the low-fidelity tables: CL, CD at 12.5 deg, the Cm dip, trim angles (markdown)")
    p.add_argument(
        "polars", nargs="+", help="polar CSV files or sample stores (.sqlite; each settings group is one column)"
    )
    p.add_argument("--cg", default="0.50,0.55", help="CG positions for trim angles [m aft of apex] (default 0.50,0.55)")
    p.add_argument("--no-lowfi", action="store_true", help="leave out the low-fidelity column")
    p.add_argument("--include-unconverged", action="store_true",
                   help="keep angles that did not converge (their column is marked 'NOT CONVERGED')")
    return p


def _compare(argv) -> int:
    from pathlib import Path

    from saccon_fdm.rans.compare import comparison_table, figures_from_rows, lowfi_figures, row_converged
    from saccon_fdm.rans.polar import read_polar

    args = compare_parser().parse_args(argv)
    cgs = _floats(args.cg, "--cg")
    cols, first = {}, None
    for path in args.polars:
        if not Path(path).is_file():
            raise ValueError(f"polar = {path!r}: no such file")
        groups = {}
        if path.endswith((".sqlite", ".db")):
            from saccon_fdm.campaign.polar_store import polar_rows

            source_rows = [
                r for r in polar_rows(path) if r["beta_deg"] in ("0.0", "0") and r["delta_ail_deg"] in ("0.0", "0")
            ]
        else:
            source_rows = read_polar(path)
        for r in source_rows:
            groups.setdefault((r["config"], r["level"], r["model"], r["mach"]), []).append(r)
        for (config, level, model, mach), rows in groups.items():
            first = first or (config, float(mach))
            name = f"RANS {config} {level} {model} M{float(mach):g}"
            if args.include_unconverged and not all(row_converged(r) for r in rows):
                name += " (NOT CONVERGED)"
            cols[name] = figures_from_rows(rows, cgs, args.include_unconverged)
    if not cols:
        raise ValueError(f"polars = {args.polars!r}: no rows")
    if not args.no_lowfi:
        lf = lowfi_figures(first[0], first[1], cg_positions=cgs)
        if lf is not None:
            cols["low-fidelity tables"] = lf
    print(comparison_table(cols))
    return 0


_USAGE = ("usage: saccon-fdm cfd {sample,polar,import-polar,fields,compare,oscillate,oscillate-plot,run,\n"
          "                        quality} ...\n\n"
          "  sample         one steady RANS sample (saccon-fdm cfd sample -h)\n"
          "  polar          steady RANS polar of the SACCON over alpha (saccon-fdm cfd polar -h)\n"
          "  import-polar   put a polar CSV into a sample store\n"
          "  fields         surface-Cp and x-vorticity pictures of a polar restart file\n"
          "  compare        polar CSVs beside the thesis numbers and the low-fidelity tables\n"
          "  oscillate      forced oscillation by time-accurate RANS, dynamic derivatives\n"
          "  oscillate-plot hysteresis loops and derivative figures of finished oscillation runs\n"
          "  run, quality   the solver's own command line (cfd run CASE.toml; cfd -h)\n")

def _oscillate(argv) -> int:
    from saccon_fdm.cli.oscillate_cmd import oscillate
    return oscillate(argv)


def _oscillate_plot(argv) -> int:
    from saccon_fdm.cli.oscillate_cmd import oscillate_plot
    return oscillate_plot(argv)


LOCAL_COMMANDS = {"sample": _sample, "import-polar": _import_polar, "polar": _polar, "fields": _fields,
                  "compare": _compare, "oscillate": _oscillate,
                  "oscillate-plot": _oscillate_plot}
"""Subcommands of ``saccon-fdm cfd`` handled in this package; the others go to ``cfd``."""


def _cfd(args) -> int:
    rest = list(args.rest)
    if args.cfd_help:
        rest = ["--help"]
    if rest and rest[0] in LOCAL_COMMANDS:
        return LOCAL_COMMANDS[rest[0]](rest[1:])
    if not rest or rest[0] in ("-h", "--help"):
        (sys.stdout if rest else sys.stderr).write(_USAGE)
        return 0 if rest else 2
    from cfd.cli import main as cfd_main

    return int(cfd_main(rest) or 0)
