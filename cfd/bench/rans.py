"""Benchmark: convergence of the NACA 0012 RANS case.

Run ``python -m cfd.bench.rans [--model sst] [--alpha 10] [--grid PATH]``; prints
the iterations, the wall time, whether it converged (residual drop of 5 orders or
forces steady to 1e-5 over 30 iterations) and the forces, split into pressure and
friction parts, then one line of JSON (:mod:`cfd.bench.summary`).  ``--residual-drop 1e-8
--force-tolerance 0`` runs to a residual drop of 1e-8 instead; ``--profile N`` prints the N
functions of largest cumulative CPU time.  Goal: SST at alpha 10 deg on
225x65 in under 270 s on the 2-core development machine.
"""
from __future__ import annotations

import argparse
import cProfile
import pstats
import time
from pathlib import Path

GRID = Path(__file__).resolve().parents[2] / "tests" / "data" / "grids" / "n0012_225-65.p2dfmt"


def main(argv=None):
    """Command line of ``python -m cfd.bench.rans``: time one RANS case of the NACA 0012 and print its figures."""
    from ..verification.tmr import naca0012, rans_control
    from .summary import summary, summary_line
    p = argparse.ArgumentParser(prog="python -m cfd.bench.rans")
    p.add_argument("--model", default="sst")
    p.add_argument("--alpha", type=float, default=10.0)
    p.add_argument("--grid", default=str(GRID))
    p.add_argument("--max-iterations", type=int, default=400)
    p.add_argument("--residual-drop", type=float, default=1e-5)
    p.add_argument("--force-tolerance", type=float, default=1e-5, help="0: stop on the residual drop only")
    p.add_argument("--profile", type=int, default=0, metavar="N",
                   help="print the N functions of largest cumulative CPU time (cProfile, process time)")
    a = p.parse_args(argv)
    t0 = time.perf_counter()
    sol = naca0012(a.grid, a.model, a.alpha, rans_control(max_iterations=a.max_iterations,
                                                           residual_drop=a.residual_drop,
                                                           force_tolerance=a.force_tolerance))
    t_setup = time.perf_counter() - t0
    prof = cProfile.Profile(time.process_time) if a.profile else None
    c0 = time.process_time()
    res = sol.run() if prof is None else prof.runcall(sol.run)
    cpu = time.process_time() - c0
    if prof is not None:
        pstats.Stats(prof).sort_stats("cumulative").print_stats(a.profile)
    f = res.forces
    print(f"NACA 0012 {Path(a.grid).name} {a.model} alpha {a.alpha:g} deg: {res.reason} after {res.iterations} "
          f"iterations, {res.wall_time:.1f} s (+{t_setup:.1f} s setup incl. wall distance), "
          f"residual drop {sol.residual_drop:.2e}, converged {res.converged}")
    print(f"  CL {f['CL']:.5f} (pressure {f['CL_p']:.5f}, friction {f['CL_v']:.6f})  "
          f"CD {f['CD']:.6f} (pressure {f['CD_p']:.6f}, friction {f['CD_v']:.6f})  Cm {f['Cm']:.5f}")
    case = f"naca0012-{Path(a.grid).stem.split('_')[-1]}-{a.model}-alpha{a.alpha:g}"
    print(summary_line(summary(case, sol.sys.ncells, res.iterations, res.wall_time, cpu, f, res.converged,
                               sol.residual_drop)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
