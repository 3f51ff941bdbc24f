"""Benchmark: one steady RANS case of the SACCON.

Run ``python -m saccon_fdm.bench.rans [--alpha 10] [--level coarse] [--model bsl] [--threads N]`` (or
``saccon-fdm bench rans``); prints the set-up time (grid, metrics, exact wall distance), the
iterations, the wall time, the time per iteration, whether it converged (residual drop or CL,
CD, Cm steady over the window of :func:`saccon_fdm.rans.saccon_control`) and the full-aircraft
coefficients.  Goal: BSL at alpha 10 deg on the coarse half-span grid in under 2
minutes on the 2-core development machine.  The last line printed is one line of JSON
(:mod:`cfd.bench.summary`; with ``--json`` the whole figures dict, which holds the same keys).
SACCON thesis anchors (Sec. 6.6): CL(12.5 deg) = 0.541,
CD(12.5 deg) = 0.063 (SLE, M about 0.17).
"""
from __future__ import annotations

import argparse
import time

__all__ = ["run_bench", "main"]


def run_bench(alpha_deg=10.0, level="coarse", model="bsl", config="sle", mach=0.17, reynolds=1.6e6,
              max_iterations=400, callback=None, threads=1) -> dict:
    """Build and run one case; returns the figures as a dict (see the module docstring)."""
    import numpy as np

    from cfd.bench.summary import summary
    from saccon_fdm.rans.case import saccon_control, saccon_solver

    t0 = time.perf_counter()
    sol = saccon_solver(config, level, "half", alpha_deg, 0.0, mach, reynolds, model,
                        control=saccon_control(max_iterations=max_iterations), threads=threads)
    setup = time.perf_counter() - t0
    c0 = time.process_time()
    res = sol.run(callback)
    cpu = time.process_time() - c0
    n = max(res.iterations, 1)
    res0 = np.asarray(sol.history.residuals[0])
    info = {"case": sol.settings.as_dict(), "cells": sol.grid.ncells, "setup_s": setup, "iterations": res.iterations,
            "wall_s": res.wall_time, "s_per_iteration": res.wall_time / n, "converged": res.converged,
            "reason": res.reason, "residual_drop": sol.residual_drop,
            "residual_start": res0.tolist(), "residual_end": np.asarray(sol.history.residuals[-1]).tolist(),
            "forces": dict(res.forces), "goal_s": 120.0,
            "summary": summary(f"saccon-{config}-{level}-half-{model}-alpha{alpha_deg:g}", sol.grid.ncells,
                               res.iterations, res.wall_time, cpu, res.forces, res.converged, sol.residual_drop)}
    info.update({k: v for k, v in info["summary"].items() if k not in info})
    return info


def format_bench(info: dict) -> str:
    """The figures as text, the JSON summary line (:mod:`cfd.bench.summary`) last."""
    from cfd.bench.summary import summary_line

    c, f = info["case"], info["forces"]
    return (
        f"SACCON {c['config']} {c['level']} half span ({info['cells']} cells) {c['model']} alpha {c['alpha_deg']:g} "
        "deg "
        f"M {c['mach']:g} Re {c['reynolds']:.3g}: {info['reason']} after {info['iterations']} iterations, "
        f"{info['wall_s']:.1f} s ({info['s_per_iteration']:.2f} s/iteration, +{info['setup_s']:.1f} s setup incl. "
        f"wall distance), residual drop {info['residual_drop']:.2e}, converged {info['converged']} "
        f"(goal < {info['goal_s']:.0f} s)\n"
        f"  CL {f['CL']:.5f} (pressure {f['CL_p']:.5f}, friction {f['CL_v']:.6f})  CD {f['CD']:.5f} "
        f"(pressure {f['CD_p']:.5f}, friction {f['CD_v']:.5f})  Cm {f['Cm']:.5f}  "
        f"[thesis SLE: CL(12.5) 0.541, CD(12.5) 0.063]\n"
        f"{summary_line(info['summary'])}"
    )


def main(argv=None):
    """Command line of ``python -m saccon_fdm.bench.rans``: time one SACCON RANS case and print its figures."""
    p = argparse.ArgumentParser(prog="python -m saccon_fdm.bench.rans", description=__doc__.splitlines()[0])
    p.add_argument("--alpha", type=float, default=10.0, help="angle of attack [deg]")
    p.add_argument("--level", default="coarse")
    p.add_argument("--model", default="bsl")
    p.add_argument("--config", default="sle")
    p.add_argument("--max-iterations", type=int, default=400)
    p.add_argument("--threads", type=int, default=1, help="worker threads (residual, plane LUs); 0 = one per core")
    a = p.parse_args(argv)
    print(format_bench(run_bench(a.alpha, a.level, a.model, a.config, max_iterations=a.max_iterations,
                                 threads=a.threads)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
