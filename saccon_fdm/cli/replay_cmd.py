"""``saccon-fdm replay NAME [--plan DIR] [--level coarse] [--kinematics full|thesis] --out DIR [--json]``.

Replays a planned manoeuvre through the time-accurate RANS solver
(:func:`saccon_fdm.replay.run.run_replay`; planning it first into ``OUT/plan`` when no
``--plan`` is given), then writes the comparison with the tables
(:func:`saccon_fdm.replay.report.write_comparison`) and, unless ``--no-plots``, the history and
hysteresis figures.  A rerun with the same OUT continues from the checkpoint.  Prints one line per
physical step and, last, the summary (one JSON object with ``--json``).  Exit status 0 complete,
1 stopped before the end, 2 bad input, 3 diverged.
"""
from __future__ import annotations

import sys
from pathlib import Path

from saccon_fdm.cli.common import emit, load_tables

__all__ = ["add_parser"]


def add_parser(sub) -> None:
    """Register the ``replay`` command on the sub-parser collection ``sub``."""
    p = sub.add_parser("replay", help="replay a planned manoeuvre by time-accurate RANS and compare with the tables")
    p.add_argument("name", help="manoeuvre name (see 'saccon-fdm plan --list')")
    p.add_argument("--plan", default=None, help="plan folder written by 'saccon-fdm plan NAME --out DIR' "
                                                "(default: plan it into OUT/plan)")
    p.add_argument("--tables", default=None, help="table directory of the plan (default: embedded)")
    p.add_argument("--out", required=True, help="replay folder (checkpoint, histories, comparison)")
    p.add_argument("--level", default="coarse", help="grid level (tiny, coarse, medium, fine)")
    p.add_argument("--kinematics", default="full", help="full (6-DoF rigid motion) or thesis (App. B)")
    p.add_argument("--span", default="auto", help="auto (half for a symmetric plan), half or full")
    p.add_argument("--start", type=float, default=0.0, help="first plan time replayed [s]")
    p.add_argument("--end", type=float, default=0.0, help="last plan time replayed [s] (0: the plan's end)")
    p.add_argument("--max-attitude-step", type=float, default=1.0, help="largest attitude change per step [deg]")
    p.add_argument("--min-steps", type=int, default=1, help="at least this many physical steps")
    p.add_argument("--inner-iterations", type=int, default=None,
                   help="inner iterations per step (cap; default that of the unsteady settings)")
    p.add_argument("--steady-iterations", type=int, default=400, help="cap of the steady start")
    p.add_argument("--checkpoint-every", type=int, default=5, help="steps between checkpoints")
    p.add_argument("--reynolds", type=float, default=1.6e6, help="Reynolds number on c_ref (the tables')")
    p.add_argument("--freeze-at", type=float, default=None, help="freeze the state at this plan time [s]")
    p.add_argument("--settle", type=float, default=1.0, help="time replayed after the freeze [s]")
    p.add_argument("--snapshot", type=float, action="append", default=[], help="plan time whose wall Cp is kept")
    p.add_argument("--steady-at", type=float, action="append", default=[],
                   help="plan time of a steady RANS sample (the fusion check; also a snapshot)")
    p.add_argument("--keep-checkpoint-at", type=float, action="append", default=[],
                   help="plan time whose last checkpoint at or before it is kept in OUT/checkpoints (freeze starts)")
    p.add_argument("--from-replay", default="",
                   help="freeze run: the main replay's folder (starts from its latest checkpoint before --freeze-at)")
    p.add_argument("--dry-run", action="store_true",
                   help="print the set-up (span, steps, time step, estimated CPU cost) and stop")
    p.add_argument("--no-plots", action="store_true", help="skip the PNG figures")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=_replay)


def _plan_dir(args, tables) -> Path:
    if args.plan:
        return Path(args.plan)
    from saccon_fdm.manoeuvres import LIBRARY, plan, write_outputs

    if args.name not in LIBRARY:
        raise ValueError(f"name = {args.name!r}: not in the library; known: {list(LIBRARY)}")
    d = Path(args.out) / "plan"
    if not list(d.glob("*_plan.json")):
        result = plan(args.name, tables)
        if not result.solution.success:
            raise ValueError(f"name = {args.name!r}: the plan ended {result.solution.status}; nothing to replay")
        write_outputs(result, d, draw=None, jsbsim=False)
    return d


def _delta_cp_figures(out: Path) -> list:
    """Delta-Cp maps: steady minus replay at each steady instant (Eq. 6.10) and consecutive replay
    snapshots (Eq. 6.11).
    """
    from saccon_fdm.plots.replay import plot_delta_cp
    from saccon_fdm.replay.snapshots import delta_cp, read_snapshots

    if not (out / "snapshots.npz").exists():
        return []
    snaps = read_snapshots(out / "snapshots.npz")
    replay = sorted((v["t_s"], k) for k, v in snaps.items() if k.startswith("replay_t"))
    paths = []
    for t, k in replay:
        st = snaps.get(f"steady_t{t:g}")
        if st is not None:
            d = delta_cp(st["cp"], snaps[k]["cp"])
            paths.append(str(plot_delta_cp(st["x"], st["upper"], d, out / f"delta_cp_steady_t{t:g}.png",
                                           f"Delta Cp = Cp steady - Cp replay at t = {t:g} s (Eq. 6.10)")))
    for (t1, k1), (t2, k2) in zip(replay[:-1], replay[1:]):
        d = delta_cp(snaps[k1]["cp"], snaps[k2]["cp"])
        paths.append(str(plot_delta_cp(snaps[k1]["x"], snaps[k1]["upper"], d, out / f"delta_cp_t{t1:g}_t{t2:g}.png",
                                       f"Delta Cp = Cp(t = {t1:g} s) - Cp(t = {t2:g} s) (Eq. 6.11)")))
    return paths


def _replay(args) -> int:
    from cfd.solver.steady import DivergenceError
    from saccon_fdm.replay.report import format_table_6_2, read_comparison, write_comparison
    from saccon_fdm.replay.run import ReplaySettings, build_replay, run_replay

    tables = load_tables(args.tables)
    s = ReplaySettings(name=args.name, level=args.level, kinematics=args.kinematics, span=args.span,
                       start_s=args.start, end_s=args.end, max_attitude_step_deg=args.max_attitude_step,
                       min_steps=args.min_steps,
                       **({} if args.inner_iterations is None else {"inner_iterations": args.inner_iterations}),
                       steady_iterations=args.steady_iterations, checkpoint_every=args.checkpoint_every,
                       reynolds=args.reynolds, freeze_at_s=args.freeze_at, settle_s=args.settle,
                       snapshots_s=tuple(sorted(set(args.snapshot) | set(args.steady_at))),
                       keep_checkpoints_s=tuple(sorted(set(args.keep_checkpoint_at))), freeze_from=args.from_replay)
    plan_dir = _plan_dir(args, tables)
    if args.dry_run:
        from saccon_fdm.replay.setup import replay_setup

        i = replay_setup(build_replay(s, plan_dir, tables))
        emit(i, args.json, f"{i['name']}: {i['span']} span (symmetric: {i['symmetric']}), {i['steps']} steps of dt "
             f"{i['dt_cfd']:.4g} CFD units = {i['dt_s']:.4g} s ({i['attitude_step_deg']:.3f} deg per step), "
             f"M {i['mach']:.4f}, CG {i['cg_x_model_m']:.4g} m; estimated {i['estimated_cpu_s'] / 3600:.1f} h CPU "
             "on the coarse grid")
        return 0

    def show(solver, rec):
        if not args.json:
            print(f"step {rec['step']:5d} t {rec['time']:.4f} inner {rec['inner_iterations']:3d} drop "
                  f"{rec['inner_drop']:.1e} CX {rec['CX']: .5f} CZ {rec['CZ']: .5f} Cm {rec['Cm']: .5f} "
                  f"({rec['wall_time']:.1f} s)", flush=True)
        return False
    replay = build_replay(s, plan_dir, tables)
    try:
        summary = run_replay(s, plan_dir, args.out, tables, show, replay)
    except DivergenceError as e:
        print(f"diverged: {e}; the checkpoint in {args.out} keeps the last good step", file=sys.stderr)
        return 3
    if args.steady_at and summary["complete"]:
        from saccon_fdm.replay.steady_samples import write_steady_samples

        write_steady_samples(replay, args.out, sorted(set(args.steady_at)))
    rec = write_comparison(args.out, replay.plan)
    summary["comparison"] = {k: rec[k] for k in ("static", "dynamic", "cm_reference", "thesis")}
    if not args.no_plots:
        from saccon_fdm.plots.replay import plot_histories, plot_hysteresis

        cmp = read_comparison(args.out)
        title = f"{args.name}: {args.kinematics} kinematics, {args.level} grid, {summary['span']} span"
        summary["figures"] = [str(plot_histories(cmp, Path(args.out) / "histories.png", rec, title)),
                              str(plot_hysteresis(cmp, Path(args.out) / "hysteresis.png", rec, title)),
                              *_delta_cp_figures(Path(args.out))]
    text = (f"{args.name}: {summary['steps_done']} / {summary['steps']} steps (dt {summary['dt']:.4g}, "
            f"{summary['mean_inner_iterations']:.1f} inner iterations, {summary['mean_step_wall_s']:.1f} s per step)\n"
            + format_table_6_2([rec]) + f"\n  outputs in {args.out}")
    emit(summary, args.json, text)
    return 0 if summary["complete"] else 1
