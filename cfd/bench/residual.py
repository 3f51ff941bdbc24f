"""Benchmark: residual throughput, memory per cell, NACA 0012 convergence.

Run ``python -m cfd.bench`` (or ``python -m cfd.bench.residual``); prints measured figures
(they go in docs/performance.md).

1. Residual evaluations on a 3D distorted 48x48x44 (~101k cells) block with far
   field boundaries: inviscid, inviscid + viscous and viscous + SST model, in cells per second, with
   1 thread and with 2 threads over the face chunks (``--threads 1,2``; the
   figures depend on what else the machine is running).
2. Memory per cell: the peak of the memory traced by ``tracemalloc`` (numpy
   reports its arrays to it) while building the system and state for that grid
   and evaluating one residual, divided by the number of cells; and the
   implicit operator's storage for the 2D NACA case.
3. Iterations and wall time to converge the inviscid NACA 0012 at M 0.15,
   alpha 2 deg, on the TMR 113x33 grid (``--fine`` adds 225x65); the last of them is
   printed last as one line of JSON (:mod:`cfd.bench.summary`).
"""
from __future__ import annotations

import argparse
import time
import tracemalloc
from pathlib import Path

import numpy as np

GOAL_CELLS_PER_S = 2e6  # the SST residual's throughput goal on one thread [cells/s]


def residual_throughput(n=(48, 48, 44), repeats=5, *, threads=1, cases=("inviscid", "viscous", "sst")):
    """{case: (cells, mean s, best s, cells/s at the mean, peak bytes/cell, mean CPU s)} for the cases
    "inviscid", "viscous" (Navier-Stokes, laminar) and "sst" (Navier-Stokes with the SST model:
    its gradients, sources, diffusion and eddy viscosity, with ``mu_t`` ghosts; the far field on
    every face, so the wall distance is the no-wall default).

    ``threads``: worker threads of the residual (:attr:`cfd.solver.system.Numerics.threads`).
    """
    from ..grid.block import Block, MultiBlockGrid, cartesian_block
    from ..physics.gas import PerfectGas, freestream_primitive
    from ..solver.system import BoundarySpec, FlowSystem, Numerics
    from ..turbulence import make_model
    rng = np.random.default_rng(0)
    b = cartesian_block(*(np.linspace(0, 1, k + 1) for k in n))
    h = 1.0 / max(n)
    g = MultiBlockGrid((Block(b.xyz + 0.1 * h * rng.standard_normal(b.xyz.shape)),))
    out = {}
    for case in cases:
        visc = case != "inviscid"
        gas = PerfectGas(mach=0.2, reynolds=1e6)
        bcs = [BoundarySpec(0, f, "farfield") for f in ("imin", "imax", "jmin", "jmax", "kmin", "kmax")]
        tracemalloc.start()
        s = FlowSystem(g, bcs, gas, freestream_primitive(gas, 0.1, 0.0), Numerics(viscous=visc, threads=threads),
                       turbulence=make_model(case) if case == "sst" else None)
        W = s.new_state()
        c = s.metrics[0].centre
        s.interior(W, 0)[1] += 0.05 * np.sin(6 * c[0]) * np.cos(5 * c[1])
        if s.nvar > 5:                                  # non-uniform turbulence fields
            s.interior(W, 0)[5:] *= 1.0 + 0.5 * np.sin(4 * c[2])
        s.fill_ghosts(W)
        s.residual(W)
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        times = []
        c0 = time.process_time()
        for _ in range(repeats):
            t = time.perf_counter()
            s.fill_ghosts(W)
            s.residual(W)
            times.append(time.perf_counter() - t)
        cpu = (time.process_time() - c0) / repeats
        dt = sum(times) / repeats
        out[case] = (s.ncells, dt, min(times), s.ncells / dt, peak / s.ncells, cpu)
    return out


def thread_consistency(threads=(1, 2), n=(24, 20, 18)):
    """Largest |R(threads) - R(threads[0])| over a viscous residual on a distorted block with
    many small chunks (so every thread gets work): 0.0 when the thread count changes nothing.
    """
    from ..grid.block import Block, MultiBlockGrid, cartesian_block
    from ..physics.gas import PerfectGas, freestream_primitive
    from ..solver import system
    rng = np.random.default_rng(1)
    b = cartesian_block(*(np.linspace(0, 1, k + 1) for k in n))
    g = MultiBlockGrid((Block(b.xyz + 0.1 / max(n) * rng.standard_normal(b.xyz.shape)),))
    gas = PerfectGas(mach=0.2, reynolds=1e3)
    bcs = [system.BoundarySpec(0, f, "farfield") for f in ("imin", "imax", "jmin", "jmax", "kmin", "kmax")]
    chunk, system.CHUNK_FACES = system.CHUNK_FACES, 256
    try:
        res = []
        for nt in threads:
            s = system.FlowSystem(g, bcs, gas, freestream_primitive(gas, 0.1, 0.05),
                                  system.Numerics(viscous=True, threads=nt))
            W = s.new_state()
            c = s.metrics[0].centre
            for v in range(5):
                s.interior(W, 0)[v] *= 1 + 0.1 * np.sin(3 * c[0] + v) * np.cos(2 * c[1] - v)
            s.fill_ghosts(W)
            res.append(s.residual(W)[0])
    finally:
        system.CHUNK_FACES = chunk
    return max(float(np.abs(r - res[0]).max()) for r in res)


def naca(name="n0012_113-33.p2dfmt"):
    """Converge the NACA 0012 (M 0.15, alpha 2 deg) on the TMR PLOT3D grid ``name``; returns (cells, result, solver)."""
    from ..forces import Reference
    from ..grid.plot3d import read_plot3d
    from ..physics.gas import PerfectGas, freestream_primitive
    from ..solver.steady import SteadyControl, SteadySolver
    from ..solver.system import BoundarySpec, FlowSystem, Numerics
    root = Path(__file__).resolve().parents[2]
    path = root / "tests" / "data" / "grids" / name
    g = read_plot3d(path)
    bcs = [BoundarySpec(0, "jmin", "slip_wall"), BoundarySpec(0, "jmax", "farfield"),
           BoundarySpec(0, "imin", "farfield"), BoundarySpec(0, "imax", "farfield"),
           BoundarySpec(0, "kmin", "symmetry"), BoundarySpec(0, "kmax", "symmetry")]
    gas = PerfectGas(mach=0.15)
    a = np.radians(2.0)
    s = FlowSystem(g, bcs, gas, freestream_primitive(gas, a, 0.0), Numerics(limiter="none"))
    ctl = SteadyControl(max_iterations=300, residual_drop=1e-6, cfl_max=1e4, force_tolerance=1e-4,
                        force_window=20, stop_on="either")
    sol = SteadySolver(s, ctl, Reference(), a, 0.0)
    c0 = time.process_time()
    r = sol.run()
    sol.cpu_time = time.process_time() - c0
    return s.ncells, r, sol


def main(argv=None):
    """Command line of ``python -m cfd.bench``: residual evaluation timings per thread count."""
    p = argparse.ArgumentParser(prog="python -m cfd.bench")
    p.add_argument("--fine", action="store_true", help="also converge the 225x65 NACA grid")
    p.add_argument("--skip-naca", action="store_true")
    p.add_argument("--threads", default="1,2", help="comma-separated residual thread counts (default 1,2)")
    args = p.parse_args(argv)
    from .summary import summary, summary_line
    for nt in (int(x) for x in args.threads.split(",")):
        for k, (n, dt, best, rate, mem, cpu) in residual_throughput(threads=nt).items():
            print(f"residual ({k:9s}, {nt} thread{'s' if nt > 1 else ''}): {n} cells, {dt * 1e3:.1f} ms per "
                  f"evaluation (best {best * 1e3:.1f}, CPU {cpu * 1e3:.1f}), {rate:.3e} cells/s, "
                  f"peak memory {mem:.0f} B/cell")
            if k == "sst":
                cpu_rate = n / cpu
                print(f"goal: residual with viscous fluxes and a turbulence model >= {GOAL_CELLS_PER_S:.1e} cells/s "
                      f"per thread; measured {cpu_rate:.2e} cells/s of CPU time with {nt} thread(s): "
                      f"{'met' if cpu_rate >= GOAL_CELLS_PER_S else 'not met'}")
    nts = tuple(int(x) for x in args.threads.split(","))
    if len(nts) > 1:
        print(f"residual with threads {nts}: largest difference from {nts[0]} thread(s) "
              f"{thread_consistency(nts):.1e} (bit for bit when 0)")
    if args.skip_naca:
        return 0
    for name in ["n0012_113-33.p2dfmt"] + (["n0012_225-65.p2dfmt"] if args.fine else []):
        n, r, sol = naca(name)
        print(f"NACA 0012 {name}: {n} cells, {r.reason} after {r.iterations} iterations, {r.wall_time:.1f} s, "
              f"residual drop {sol.residual_drop:.2e}, CL {r.forces['CL']:.5f}, CD {r.forces['CD']:.6f}, "
              f"LU factorisations {sol.op.stats['factorisations']}, Krylov iterations "
              f"{sol.op.stats['krylov_iterations']}, matrix non-zeros {sol.op.nnz}")
    # the last convergence case as the JSON line (cfd.bench.summary)
    case = f"naca0012-{Path(name).stem.split('_')[-1]}-euler-alpha2"
    print(summary_line(summary(case, n, r.iterations, r.wall_time, sol.cpu_time, r.forces, r.converged,
                               sol.residual_drop)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
