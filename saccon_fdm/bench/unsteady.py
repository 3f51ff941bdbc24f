"""Benchmark: cost per physical step of a SACCON pitch oscillation (``saccon-fdm bench unsteady``).

The thesis's derivative point of Table 5.4 at alpha0 10 deg on the coarse half span (SLE, BSL,
5 deg about the MRP at 1 Hz, M 0.3, Re 1.93e6: k 0.0147): the steady start converged by the
SACCON controller (read from ``restart`` when that file exists, else computed and written
there), then ``steps`` BDF2 steps (``steps_per_period`` per period) with the inner iteration of
:class:`saccon_fdm.oscillation.run.OscillationSettings`; prints per step the inner iterations,
their residual drop, the factorisations, the CPU and the wall time, and the mean.  The CPU
time of one derivative point (3 periods) is extrapolated from the measured mean CPU per step:
an estimate, labelled as such (wall time on a shared machine measures the load, not the code).
"""
from __future__ import annotations

import time
from pathlib import Path

__all__ = ["run_bench", "format_bench", "profile_bench"]


def run_bench(steps=3, steady_iterations=400, steps_per_period=64, level="coarse", restart=None,
              callback=None, frequency_hz=1.0, checkpoint_every=8, **inner) -> dict:
    """Run the benchmark; returns its figures as a dict.

    Parameters
    ----------
    restart : path, optional
        Steady restart of the case: read when it exists, else written after the steady start.
    frequency_hz : float
        Oscillation frequency [Hz] (1 Hz: k 0.0147; 3 Hz: k 0.0442).
    checkpoint_every : int
        Checkpoint steps of the oscillation run (no file is written here): with
        ``inner_refactor_every > 0`` the factors are renewed after each of them.
    **inner
        Inner-iteration fields of :class:`saccon_fdm.oscillation.run.OscillationSettings`
        (``inner_iterations``, ``inner_refactor_every``, ...) replacing their defaults.
    """
    import json
    from dataclasses import asdict

    import numpy as np

    from cfd.io import restart as rst
    from cfd.motion.grid import MovingGrid
    from cfd.solver.dual_time import DualTimeSolver, UnsteadyControl
    from saccon_fdm.oscillation.run import OscillationSettings, build, inner_control

    s = OscillationSettings(mode="pitch", alpha0_deg=10.0, amplitude_deg=5.0, frequency_hz=frequency_hz, mach=0.3,
                            reynolds=1.93e6, level=level, steps_per_period=steps_per_period,
                            steady_iterations=steady_iterations, **inner)
    t0 = time.perf_counter()
    steady, motion = build(s)
    setup = time.perf_counter() - t0
    t1 = time.perf_counter()
    if restart is not None and Path(restart).is_file():
        W = steady.sys.new_state()
        rst.load_into(steady.sys, W, rst.read_restart(restart))
        how, n_steady = f"read from {restart}", 0
    else:
        r = steady.run()
        W, n_steady = steady.W, r.iterations
        how = f"computed: {r.reason} after {r.iterations} iterations, drop {steady.residual_drop:.1e}"
        if restart is not None:
            rst.write_restart(restart, steady.sys, W, json.dumps({"oscillation": asdict(s)}), r.iterations,
                              steady.cfl, steady.history)
    t_steady = time.perf_counter() - t1
    ref = steady.ref.__class__(steady.ref.area, steady.ref.length, steady.ref.span, tuple(motion.pivot))
    ctl = UnsteadyControl.from_settings(s, motion.period / steps_per_period, steps)
    d = DualTimeSolver(steady.sys, ctl, ref, steady.alpha, steady.beta, MovingGrid(steady.grid.grid, motion),
                       inner_control(), forces_hooks=steady.forces_hooks)
    steady.sys.frozen_limiter = None
    d.initialise(W)
    d.run(callback=callback, checkpoint_every=checkpoint_every)
    rec = d.records
    per_step = np.array([r["wall_time"] for r in rec])
    cpu = np.array([r["cpu_time"] for r in rec])
    inner = np.array([r["inner_iterations"] for r in rec])
    return {"cells": steady.grid.ncells, "setup_s": setup, "steady_start": how, "steady_iterations": n_steady,
            "steady_s": t_steady, "steps": len(rec), "inner_iterations": inner.tolist(),
            "inner_drop": [r["inner_drop"] for r in rec], "step_s": per_step.tolist(),
            "step_cpu_s": cpu.tolist(), "factorisations": [r["factorisations"] for r in rec],
            "mean_step_cpu_s": float(cpu.mean()), "cpu_s_per_inner_iteration": float(cpu.sum() / max(inner.sum(), 1)),
            "estimated_point_cpu_s": float(cpu.mean() * 3 * steps_per_period), "frequency_hz": frequency_hz,
            "mean_step_s": float(per_step.mean()), "mean_inner_iterations": float(inner.mean()),
            "s_per_inner_iteration": float(per_step.sum() / max(inner.sum(), 1)),
            "estimated_point_s": float(per_step.mean() * 3 * steps_per_period), "steps_per_period": steps_per_period,
            "k": s.reduced_frequency, "inner": {k: getattr(s, k) for k in ("inner_iterations", "inner_residual_drop",
                                                                          "inner_force_tolerance",
                                                                          "inner_force_after_drop", "inner_cfl",
                                                                          "inner_freeze_limiter",
                                                                          "inner_refactor_every")},
            "checkpoint_every": checkpoint_every,
            "goal_point_s": 1800.0, "goal_inner_iterations": 10}


def format_bench(i: dict) -> str:
    """Text report of an unsteady benchmark result ``i`` (setup, steady start and per-step costs)."""
    lines = [f"SACCON coarse half span ({i['cells']} cells), Table 5.4 point: pitch 5 deg at "
             f"{i.get('frequency_hz', 1.0):g} Hz (k {i['k']:.4f}) "
             f"about the MRP, alpha0 10 deg, M 0.3, {i['steps_per_period']} steps/period; setup {i['setup_s']:.1f} s, "
             f"steady start {i['steady_start']} ({i['steady_s']:.1f} s); inner {i['inner']}"]
    for n, (it, dr, t, c, f) in enumerate(zip(i["inner_iterations"], i["inner_drop"], i["step_s"], i["step_cpu_s"],
                                              i["factorisations"]), start=1):
        lines.append(f"  step {n}: {it} inner iterations, drop {dr:.1e}, {f} factorisations, CPU {c:.1f} s "
                     f"(wall {t:.1f} s)")
    lines.append(f"  mean CPU {i['mean_step_cpu_s']:.1f} s per physical step, {i['mean_inner_iterations']:.1f} inner "
                 f"iterations ({i['cpu_s_per_inner_iteration']:.2f} s CPU each; goal <= {i['goal_inner_iterations']}); "
                 f"estimated derivative point (3 periods): {i['estimated_point_cpu_s'] / 60:.0f} min of CPU "
                 f"(goal < {i['goal_point_s'] / 60:.0f} min); wall {i['mean_step_s']:.1f} s per step")
    return "\n".join(lines)


def profile_bench(path, top=40, **kw) -> dict:
    """:func:`run_bench` under :mod:`cProfile` timed by CPU time (``time.process_time``: the
    load of other jobs does not enter); writes the statistics sorted by cumulative and by own
    time (``top`` rows each) as text to ``path`` and returns the benchmark's figures.
    """
    import cProfile
    import io
    import pstats

    prof = cProfile.Profile(time.process_time)
    prof.enable()
    try:
        info = run_bench(**kw)
    finally:
        prof.disable()
    buf = io.StringIO()
    st = pstats.Stats(prof, stream=buf)
    st.sort_stats("cumulative").print_stats(top)
    st.sort_stats("tottime").print_stats(top)
    Path(path).write_text(buf.getvalue())
    return info
