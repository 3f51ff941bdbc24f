"""Benchmark: cost per physical step of a manoeuvre replay (``saccon-fdm bench replay``).

Sets up the replay of a written plan (default the committed pull-up plan on the embedded tables,
``replays/pull-up/plan_embedded``) with the thesis's time-step rule (at most 1 deg of attitude
change per step) on the chosen grid level, runs a partly converged steady start of ``steady_iterations``
iterations (the figure of interest is the cost per physical step, not the start), then ``steps``
physical steps with ``inner_iterations`` as the cap, in a temporary folder, and reports per step the
inner iterations, their residual drop and the wall time, and the mean.  The wall time of the whole
replay is extrapolated from the mean cost per step times the number of steps the rule gives: an
estimate, labelled as such.  The issue's goals on the 2-core machine: the pull-up (15 s) in under 2
hours, the 90 deg turn (20 s, full span) in under 6 hours.
"""
from __future__ import annotations

import tempfile
import time

__all__ = ["run_bench", "format_bench", "GOALS_S"]

GOALS_S = {"pull-up": 7200.0, "turn-90": 21600.0}
"""Wall-time goals of whole replays on the development machine [s]."""


def run_bench(plan_dir, name="pull-up", level="tiny", steps=3, steady_iterations=30, inner_iterations=10,
              kinematics="full", callback=None) -> dict:
    """Run the benchmark; returns its figures as a dict."""
    import numpy as np

    from saccon_fdm.replay.run import ReplaySettings, build_replay, run_replay

    s = ReplaySettings(name=name, level=level, kinematics=kinematics, inner_iterations=inner_iterations,
                       steady_iterations=steady_iterations, checkpoint_every=10 ** 6)
    t0 = time.perf_counter()
    replay = build_replay(s, plan_dir)
    t_plan = time.perf_counter() - t0

    def stop(solver, rec):
        if callback is not None:
            callback(solver, rec)
        return rec["step"] >= steps

    with tempfile.TemporaryDirectory() as out:
        t1, c1 = time.perf_counter(), time.process_time()
        summary = run_replay(s, plan_dir, out, replay=replay, callback=stop)
        total, cpu = time.perf_counter() - t1, time.process_time() - c1
    rec = replay.solver.records
    per_step = np.array([r["wall_time"] for r in rec])
    inner = np.array([r["inner_iterations"] for r in rec])
    return {"name": name, "level": level, "span": replay.span, "kinematics": kinematics,
            "cells": int(replay.solver.sys.ncells), "plan_read_s": t_plan, "steady_iterations": steady_iterations,
            "setup_and_steady_s": total - float(per_step.sum()), "cpu_s": cpu, "wall_s": total, "steps": len(rec),
            "replay_steps": replay.steps,
            "dt": replay.dt, "inner_iterations": inner.tolist(), "inner_drop": [r["inner_drop"] for r in rec],
            "step_s": per_step.tolist(), "mean_step_s": float(per_step.mean()),
            "mean_inner_iterations": float(inner.mean()),
            "s_per_inner_iteration": float(per_step.sum() / max(inner.sum(), 1)),
            "estimated_replay_s": float(per_step.mean() * replay.steps), "goal_s": GOALS_S.get(name),
            "summary_steps_done": summary["steps_done"]}


def format_bench(i: dict) -> str:
    """Text report of a replay benchmark result ``i``."""
    lines = [f"replay {i['name']} ({i['kinematics']} kinematics) on the {i['level']} {i['span']}-span grid "
             f"({i['cells']} cells): {i['replay_steps']} steps of dt {i['dt']:.4g} by the 1 deg rule; plan read "
             f"{i['plan_read_s']:.1f} s, set-up and {i['steady_iterations']} steady iterations "
             f"{i['setup_and_steady_s']:.1f} s"]
    for n, (it, dr, t) in enumerate(zip(i["inner_iterations"], i["inner_drop"], i["step_s"]), start=1):
        lines.append(f"  step {n}: {it} inner iterations, drop {dr:.1e}, {t:.1f} s")
    goal = "" if i["goal_s"] is None else f" (goal < {i['goal_s'] / 3600:.0f} h)"
    lines.append(f"  process CPU time {i['cpu_s']:.0f} s over {i['wall_s']:.0f} s of wall time (set-up, steady start, "
                 f"steps): a CPU share of {i['cpu_s'] / max(i['wall_s'], 1e-9):.2f}")
    lines.append(f"  mean {i['mean_step_s']:.2f} s per physical step, {i['mean_inner_iterations']:.1f} inner "
                 f"iterations ({i['s_per_inner_iteration']:.2f} s each); estimated whole replay "
                 f"{i['estimated_replay_s'] / 60:.1f} min{goal}")
    return "\n".join(lines)
