"""Steady RANS at chosen instants of a replay: the fusion check of thesis Fig. 6.5 onward.

At a plan time t the steady sample is the converged steady flow at the instant's Mach number,
alpha, beta and aileron deflection with zero rates (what a steady table sample, ``cfd sample``,
computes), on the replay's own grid and solver: the grid (deflected by ``delta_ail(t)``) is
posed by the rotation of the thesis's steady set-up, ``attitude_matrix(-beta, alpha, 0)``
against the fixed stream along +x (thesis App. B, Fig. B.1 rotated: the same relative flow), with
zero grid speeds, and the steady solver starts from the replay's flow state at that instant
(``snapshots.npz``, written by the replay for the requested instants) or from the free stream.
The CFD Mach number is the replay's free stream, ``M0``: the instant's ``M0 V / V0`` differs
from it by the speed change (reported as ``V_ratio``).  Coefficients: CL, CD, CY in the wind axes
of the instant's alpha and beta, Cl, Cm, Cn about the CG; the wall Cp goes to
``snapshots.npz`` under ``steady_t<t>`` for the Delta-Cp maps of Eq. 6.10.

References
----------
Ghoreyshi, thesis (SACCON: CFD tables and manoeuvre replay), App. B (steady computations),
Sec. 6.2 (steady calculations at points of the manoeuvre), Eq. 6.10.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

__all__ = ["steady_sample", "write_steady_samples"]


def steady_sample(replay, t_s: float, W_start=None) -> dict:
    """Steady flow at plan time ``t_s`` (module docstring); moves the replay's grid.

    Parameters
    ----------
    replay : saccon_fdm.replay.run.Replay
        Set up with its solvers (:func:`saccon_fdm.replay.run.build_solver`).
    W_start : list of ndarray, optional
        Interior states per block to start from (default the free stream).

    Returns
    -------
    dict
        t_s, alpha_deg, beta_deg, delta_ail_deg, V_ratio, converged, iterations and the six
        coefficients; ``state`` the padded solution (not JSON).
    """
    from cfd.motion.loads import moving_coefficients
    from cfd.motion.rigid import Pose, attitude_matrix
    from cfd.solver.steady import History
    from saccon_fdm.conventions.axes import body_forces_to_wind
    from saccon_fdm.replay.kinematics import relative_wind

    steady, solver = replay.steady, replay.solver
    s = steady.sys
    tau = replay.scale.cfd_time(t_s - replay.interval[0])
    v, a, b = relative_wind(replay.motion.pose(tau))
    pose = Pose(attitude_matrix(-b, a, 0.0), np.zeros(3), np.asarray(replay.motion.pivot, float), np.zeros(3),
                np.zeros(3), np.array([-b, a, 0.0]))
    rest = solver.moving.x0 if solver.moving.deformation is None else solver.moving.deformation(tau)
    zero = [[np.zeros(m.S[d].shape[1:]) for d in range(3)] for m in s.metrics]
    s.move([pose.apply(x) for x in rest], zero)
    steady.volume = s.to_vector([m.volume[None] for m in s.metrics])[:, 0]
    W = s.new_state()
    if W_start is not None:
        for blk, w in enumerate(W_start):
            s.interior(W, blk)[...] = w
    s.frozen_limiter = None
    steady.history = History()
    steady.norm0, steady._prev, steady._retries, steady.cfl = None, None, 0, steady.ctl.cfl_start
    if steady.cfl_factor is not None:
        steady.cfl_factor[:] = 1.0
    steady.initialise(W)
    res = steady.run()
    _, walls = s.residual(steady.W, record=True)
    f = moving_coefficients(s, walls, solver.ref, 0.0, 0.0, pose)
    cl, cd, cy = body_forces_to_wind(f["CX"], f["CY_b"], f["CZ"], a, b)
    half = replay.span == "half"
    return {"t_s": float(t_s), "alpha_deg": math.degrees(a), "beta_deg": math.degrees(b),
            "delta_ail_deg": math.degrees(replay.delta_ail(tau)), "V_ratio": v, "converged": bool(res.converged),
            "iterations": int(res.iterations), "CL": cl, "CD": cd, "CY": 0.0 if half else cy,
            "Cl": 0.0 if half else f["Cl"], "Cm": f["Cm"], "Cn": 0.0 if half else f["Cn"], "state": steady.W,
            "pose": pose}


def write_steady_samples(replay, out_dir, times_s) -> dict:
    """Steady samples at ``times_s`` into ``steady_samples.json`` (columns) and their wall Cp into
    ``snapshots.npz`` (``steady_t<t>``); starts each from the replay snapshot of that time when present.
    """
    from saccon_fdm.replay.snapshots import read_snapshots, wall_cp

    out = Path(out_dir)
    snaps = read_snapshots(out / "snapshots.npz") if (out / "snapshots.npz").exists() else {}
    cols: dict = {}
    for t in times_s:
        snap = snaps.get(f"replay_t{t:g}")
        r = steady_sample(replay, float(t), None if snap is None else snap["W"])
        w = wall_cp(replay.steady.sys, r.pop("state"), r.pop("pose"), 1.0)
        path = out / "snapshots.npz"
        data = dict(np.load(path)) if path.exists() else {}
        data.update({f"steady_t{t:g}/cp": w["cp"], f"steady_t{t:g}/x": w["x"], f"steady_t{t:g}/upper": w["upper"],
                     f"steady_t{t:g}/t_s": np.float64(t)})
        tmp = path.with_name(path.name + ".tmp.npz")
        np.savez_compressed(tmp, **data)
        tmp.replace(path)
        for k, v in r.items():
            cols.setdefault(k, []).append(v)
    (out / "steady_samples.json").write_text(json.dumps(cols, indent=1, default=float))
    return cols
