"""``saccon-fdm bench tables|jsbsim|rans|unsteady|replay``: benchmarks that print figures (not timed tests)."""

from __future__ import annotations

import tempfile
import time

from saccon_fdm.cli.common import emit, load_tables

__all__ = ["add_parser"]


def add_parser(sub) -> None:
    """Register the ``bench`` command on the sub-parser collection ``sub``."""
    p = sub.add_parser("bench", help="print performance figures")
    p.add_argument("what", choices=["tables", "jsbsim", "rans", "unsteady", "replay"],
                   help="tables: the low-fidelity table set; jsbsim: real-time factor; rans: one SACCON RANS case; "
                        "unsteady: cost per physical step of a SACCON pitch oscillation; replay: cost per step "
                        "of a manoeuvre replay")
    p.add_argument("--plan", default=None, help="replay: plan folder (default: the committed pull-up plan)")
    p.add_argument("--steps", type=int, default=3, help="unsteady: physical steps")
    p.add_argument("--frequency", type=float, default=1.0, help="unsteady: frequency [Hz] (1 or 3: k 0.015, 0.044)")
    p.add_argument("--steps-per-period", type=int, default=64, help="unsteady: physical steps per period")
    p.add_argument("--config", default="sle")
    p.add_argument("--seconds", type=float, default=300.0, help="simulated time for the jsbsim benchmark [s]")
    p.add_argument("--alpha", type=float, default=10.0, help="rans: angle of attack [deg]")
    p.add_argument("--level", default="coarse", help="rans: grid level")
    p.add_argument("--model", default="bsl", help="rans: turbulence model")
    p.add_argument("--max-iterations", type=int, default=400, help="rans: iteration limit")
    p.add_argument(
        "--threads", type=int, default=1, help="rans: worker threads (residual, plane LUs); 0 = one per core"
    )
    p.add_argument("--steady-restart", default=None, metavar="FILE",
                   help="unsteady: steady start read from FILE when it exists, else computed and written there")
    p.add_argument("--profile", default=None, metavar="FILE",
                   help="unsteady: run under cProfile (CPU time) and write the statistics to FILE")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=_bench)


def _bench(args) -> int:
    if args.what == "replay":
        from saccon_fdm.bench.replay import format_bench as fmt_replay
        from saccon_fdm.bench.replay import run_bench as run_replay
        from saccon_fdm.cli.common import repo_root

        if args.steps < 1:
            raise SystemExit(f"saccon-fdm bench: --steps = {args.steps}: must be >= 1")
        plan = args.plan or repo_root() / "replays" / "pull-up" / "plan_embedded"
        info = run_replay(plan, level=args.level, steps=args.steps, steady_iterations=min(args.max_iterations, 30))
        emit(info, args.json, fmt_replay(info))
        return 0
    if args.what == "unsteady":
        from saccon_fdm.bench.unsteady import format_bench as fmt_unsteady
        from saccon_fdm.bench.unsteady import run_bench as run_unsteady

        if args.steps < 1:
            raise SystemExit(f"saccon-fdm bench: --steps = {args.steps}: must be >= 1")
        if not (args.frequency > 0 and args.steps_per_period >= 8):
            raise SystemExit(f"saccon-fdm bench: --frequency = {args.frequency}, --steps-per-period = "
                             f"{args.steps_per_period}: need a frequency > 0 and at least 8 steps per period")
        kw = dict(steps=args.steps, level=args.level, restart=args.steady_restart, frequency_hz=args.frequency,
                  steps_per_period=args.steps_per_period)
        if args.profile:
            from saccon_fdm.bench.unsteady import profile_bench
            info = profile_bench(args.profile, **kw)
        else:
            info = run_unsteady(**kw)
        emit(info, args.json, fmt_unsteady(info))
        return 0
    if args.what == "rans":
        from saccon_fdm.bench.rans import format_bench, run_bench

        if args.threads < 0:
            raise SystemExit(f"saccon-fdm bench: --threads = {args.threads}: must be >= 0 (0 = one per core)")
        info = run_bench(args.alpha, args.level, args.model, args.config, max_iterations=args.max_iterations,
                         threads=args.threads)
        emit(info, args.json, format_bench(info))
        return 0
    if args.what == "tables":
        from saccon_fdm.sources.registry import make_source
        from saccon_fdm.tables.build import TableBreakpoints, build_tables

        t0 = time.perf_counter()
        source = make_source("vlm", configuration=args.config)
        t1 = time.perf_counter()
        bp = TableBreakpoints()
        model = build_tables(source, bp, configuration=args.config)
        t2 = time.perf_counter()
        n = 2 * len(bp.mach) * len(bp.alpha_deg) * len(bp.beta_deg) + 6 * len(bp.alpha_deg)
        info = {"setup_s": t1 - t0, "build_s": t2 - t1, "total_s": t2 - t0, "conditions": n,
                "ms_per_condition": 1e3 * (t2 - t1) / n, "fidelity": model.fidelity, "goal_s": 30.0}
        emit(
            info,
            args.json,
            f"low-fidelity table set ({n} conditions): setup {t1 - t0:.2f} s, build {t2 - t1:.2f} s, total "
            f"{t2 - t0:.2f} s (goal < 30 s)",
        )
        return 0
    from saccon_fdm.export.jsbsim import export_jsbsim
    from saccon_fdm.flight.placement import resolve_cg
    from saccon_fdm.sim.jsbsim_session import new_fdm, set_flight_state

    tables = load_tables(None)
    with tempfile.TemporaryDirectory(prefix="saccon_bench_") as root:
        export_jsbsim(tables, resolve_cg("auto", tables), root)
        fdm = new_fdm(root)
        set_flight_state(fdm, 80.0, 305.0, 2.0)
        fdm["simulation/do_simple_trim"] = 1
        dt = fdm.get_delta_t()
        steps = int(args.seconds / dt)
        t0 = time.perf_counter()
        for _ in range(steps):
            fdm.run()
        wall = time.perf_counter() - t0
    info = {
        "rate_hz": 1.0 / dt,
        "simulated_s": steps * dt,
        "wall_s": wall,
        "realtime_factor": steps * dt / wall,
        "goal": 1000.0,
    }
    emit(
        info,
        args.json,
        f"JSBSim at {1 / dt:.0f} Hz: {steps * dt:.0f} s simulated in {wall:.3f} s wall = {steps * dt / wall:.0f}x real "
        "time (goal >= 1000x)",
    )
    return 0
