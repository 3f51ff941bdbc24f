r"""``saccon-fdm cfd oscillate``: one SACCON forced oscillation by time-accurate RANS.

::

    saccon-fdm cfd oscillate --mode pitch|roll|yaw --alpha0 DEG --amplitude DEG (--frequency HZ | --k K) \
        --mach M [--pivot X] [--cg X] [--level coarse] [--periods N] [--steps-per-period N] \
        [--inner-iterations N] [--inner-residual-drop D] [--inner-force-tolerance F] [--inner-force-after-drop D] \
        [--inner-refactor-every N] [--checkpoint-every N] [--branch-from DIR] --out DIR [--json]

Prints one line per physical step and, last, the summary (JSON with ``--json``): mode,
alpha0_deg, k, periodic, periods, steps, wall_time_s and the combined derivatives by the
three methods (:mod:`saccon_fdm.oscillation.run`).  A rerun with the same DIR continues
from its checkpoint.  Exit status 0 periodic, 1 not periodic, 2 bad input, 3 diverged.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

__all__ = ["oscillate_parser", "oscillate", "oscillate_plot"]

STORE = "campaigns/sle_coarse_rans.sqlite"
"""The repository's coarse steady RANS campaign store (the steady polar of the loop figures)."""


def oscillate_parser() -> argparse.ArgumentParser:
    """The argument parser of ``saccon-fdm cfd oscillate``."""
    p = argparse.ArgumentParser(prog="saccon-fdm cfd oscillate",
                                description="SACCON forced oscillation (BDF2 dual time, rigid grid motion) and its "
                                            "dynamic derivatives (single point, LRM, Fourier)")
    p.add_argument("--mode", required=True, help="pitch (half span), roll or yaw (full span)")
    p.add_argument("--alpha0", type=float, required=True, help="mean angle of attack [deg]")
    p.add_argument("--amplitude", type=float, required=True, help="amplitude [deg]")
    f = p.add_mutually_exclusive_group(required=True)
    f.add_argument("--frequency", type=float, help="frequency [Hz] (model scale, V from M at 288.15 K)")
    f.add_argument("--k", type=float, help="reduced frequency omega l_ref / 2V (l_ref = c_ref or b_ref)")
    p.add_argument("--mach", type=float, required=True)
    p.add_argument("--reynolds", type=float, default=1.6e6, help="Reynolds number on c_ref (default 1.6e6)")
    p.add_argument("--pivot", type=float, default=None, help="x of the rotation axis [m] (default the MRP)")
    p.add_argument("--cg", type=float, default=None,
                   help="x of the CG [m]: the summary also gives the derivatives about it (about_cg)")
    p.add_argument("--level", default="coarse")
    p.add_argument("--config", default="sle")
    p.add_argument("--periods", type=int, default=3)
    p.add_argument("--steps-per-period", type=int, default=64)
    p.add_argument("--inner-iterations", type=int, default=None,
                   help="cap of inner iterations per step (default: that of the settings)")
    p.add_argument("--inner-residual-drop", type=float, default=None,
                   help="inner residual drop of a converged step (default: that of the settings)")
    p.add_argument("--inner-force-tolerance", type=float, default=None,
                   help="change of CL, CD, Cm between inner iterations of a converged step (default: the settings')")
    p.add_argument("--inner-force-after-drop", type=float, default=None,
                   help="the force-change test counts only once the step's residual drop is at most this "
                        "(default: the settings', 0.5)")
    p.add_argument("--inner-refactor-every", type=int, default=None,
                   help="inner iterations one set of linear-solver factors serves across steps (0 = fresh every "
                        "step; default: the settings')")
    p.add_argument("--checkpoint-every", type=int, default=None,
                   help="steps between checkpoints (default: the settings'); a rerun must keep it")
    p.add_argument("--branch-from", default=None, metavar="DIR",
                   help="start from the checkpoint of run DIR at the end of a period (new steps per period or inner "
                        "settings; --periods counts from DIR's start); a rerun continues the branched run")
    p.add_argument("--store", default=STORE,
                   help=f"campaign store of the steady polar drawn over the loops (default {STORE}; read-only)")
    p.add_argument("--out", required=True, help="run directory (checkpoint, history.csv, derivatives.json, "
                                                "loops.png, derivatives.png)")
    p.add_argument("--json", action="store_true")
    return p


def _given(args, *names) -> dict:
    """The options among ``names`` given on the command line (the others keep the settings' defaults)."""
    return {n: getattr(args, n) for n in names if getattr(args, n) is not None}


def oscillate(argv) -> int:
    """Run ``saccon-fdm cfd oscillate`` with the arguments ``argv``; returns the exit status."""
    from cfd.solver.steady import DivergenceError
    from saccon_fdm.cli.common import emit
    from saccon_fdm.oscillation.run import OscillationSettings, run_oscillation

    a = oscillate_parser().parse_args(argv)
    try:
        s = OscillationSettings(mode=a.mode, alpha0_deg=a.alpha0, amplitude_deg=a.amplitude, k=a.k or 0.0,
                                frequency_hz=a.frequency or 0.0, mach=a.mach, reynolds=a.reynolds, pivot_x=a.pivot,
                                cg_x=a.cg, config=a.config, level=a.level, periods=a.periods,
                                steps_per_period=a.steps_per_period,
                                **_given(a, "inner_iterations", "inner_residual_drop", "inner_force_tolerance",
                                         "inner_force_after_drop", "inner_refactor_every", "branch_from",
                                         "checkpoint_every"))
    except ValueError as e:
        print(f"saccon-fdm cfd oscillate: {e}", file=sys.stderr)
        return 2

    def show(solver, rec):
        if not a.json:
            print(f"step {rec['step']:5d} t {rec['time']:.4f} inner {rec['inner_iterations']:3d} drop "
                  f"{rec['inner_drop']:.1e} CL {rec['CL']: .5f} Cm {rec['Cm']: .5f} Cl {rec['Cl']: .5f} "
                  f"Cn {rec['Cn']: .5f} dCF {rec['force_change']:.1e} cpu {rec.get('cpu_time', 0.0):.1f} s "
                  f"factorisations {rec.get('factorisations', 0)}", flush=True)
        return False
    try:
        out = run_oscillation(s, a.out, show)
    except DivergenceError as e:
        print(f"diverged: {e}; the checkpoint in {a.out} keeps the last good step", file=sys.stderr)
        return 3
    from saccon_fdm.plots.oscillation import plot_run
    figures = plot_run(a.out, a.store)
    text = "\n".join([f"{k}: {v}" for k, v in out.items() if k != "settings"] + [f"figure: {f}" for f in figures])
    emit(out, a.json, text)
    return 0 if out["periodic"] else 1


def oscillate_plot(argv) -> int:
    """``saccon-fdm cfd oscillate-plot DIR [DIR ...] [--store STORE] [--about mrp|cg|pivot] [--out DIR]``:
    redraw the figures of finished oscillation run directories (each one's loops into ``--out`` or
    the run directory; with several runs, their derivatives against alpha0 into ``--out``).
    """
    from saccon_fdm.plots.oscillation import plot_derivatives, plot_loops, steady_polar

    p = argparse.ArgumentParser(prog="saccon-fdm cfd oscillate-plot",
                                description="hysteresis loops and derivative figures of finished oscillation runs")
    p.add_argument("runs", nargs="+", help="run directories ('saccon-fdm cfd oscillate --out DIR')")
    p.add_argument("--store", default=STORE, help=f"campaign store of the steady polar (default {STORE})")
    p.add_argument("--about", default="mrp", choices=("mrp", "cg", "pivot"),
                   help="rotation centre and moment point of the derivative figure (default mrp)")
    p.add_argument("--out", default=None, help="directory of the figures (default: each run directory)")
    a = p.parse_args(argv)
    missing = [d for d in a.runs if not (Path(d) / "derivatives.json").is_file()]
    if missing:
        print(f"saccon-fdm cfd oscillate-plot: runs = {missing}: no derivatives.json (not a finished run)",
              file=sys.stderr)
        return 2
    for d in a.runs:
        summ = json.loads((Path(d) / "derivatives.json").read_text())
        polar = steady_polar(a.store, summ["settings"]["mach"], summ["settings"].get("config", "sle"))
        out = Path(a.out) if a.out else Path(d)
        out.mkdir(parents=True, exist_ok=True)
        name = "loops.png" if a.out is None or len(a.runs) == 1 else f"loops_{Path(d).name}.png"
        print(f"figure: {plot_loops(d, out / name, polar)}")
    out = Path(a.out) if a.out else Path(a.runs[0])
    print(f"figure: {plot_derivatives(a.runs, out / 'derivatives.png', a.about)}")
    return 0
