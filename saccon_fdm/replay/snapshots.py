"""Wall pressure at chosen instants of a replay, and the Delta-Cp maps of thesis Eq. 6.10, 6.11.

:func:`wall_cp` gives, face by face in the order of :func:`cfd.forces.surface_coefficients`,
the pressure coefficient of the moving body normalised by the **instantaneous** dynamic
pressure of the relative wind (``Cp_inf / (V / V_inf)^2``), the face centres carried back
to the body at rest (``R^T (x - c) + pivot``: the same face has the same coordinates at
every instant, so maps of two instants or of a replay and a steady solution subtract face
by face) and whether the face looks up (fluid-side normal with a positive z in the body
frame: the upper surface).  :func:`write_snapshot` appends one such record (and the flow
state, so a steady sample can start from it) to ``snapshots.npz``; :func:`delta_cp` is
Eq. 6.10 (``Cp_SS - Cp_R``, steady minus replay at one instant) and Eq. 6.11
(``Cp_t1 - Cp_t2``, the replay at two instants).

References
----------
Ghoreyshi, thesis (SACCON: CFD tables and manoeuvre replay), Eq. 6.10, 6.11, Figs. 6.14, 6.20, 6.23.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

__all__ = ["wall_cp", "write_snapshot", "read_snapshots", "delta_cp"]


def wall_cp(system, W, pose=None, speed_ratio: float = 1.0) -> dict:
    """Wall Cp of the state W (see the module docstring).

    Returns
    -------
    dict
        ``cp`` (n,), ``x`` (n, 3) face centres of the body at rest [m], ``upper`` (n,) bool.
    """
    from cfd.forces import surface_coefficients

    system.fill_ghosts(W)
    _, walls = system.residual(W, record=True)
    cps, xs, ups = [], [], []
    R = np.eye(3) if pose is None else pose.R
    c = np.zeros(3) if pose is None else pose.pivot + pose.d
    piv = np.zeros(3) if pose is None else pose.pivot
    for s in surface_coefficients(system, walls):
        bc = system.bcs[s["bc"]]
        n_fluid = -np.asarray(bc.normal).reshape(3, -1)
        area = np.asarray(bc.area).reshape(-1)
        ok = area > 0
        x = (R.T @ (np.asarray(s["x"]) - c[:, None])).T + piv
        nz = (R.T @ n_fluid)[2]
        cps.append(np.asarray(s["Cp"])[ok] / speed_ratio ** 2)
        xs.append(x[ok])
        ups.append(nz[ok] >= 0)
    return {"cp": np.concatenate(cps), "x": np.concatenate(xs), "upper": np.concatenate(ups)}


def write_snapshot(path, key: str, system, W, replay, tau: float) -> Path:
    """Append the wall Cp and the flow state at CFD time ``tau`` under ``key`` to an ``.npz``."""
    from saccon_fdm.replay.kinematics import relative_wind

    pose = replay.motion.pose(tau)
    v, a, b = relative_wind(pose)
    w = wall_cp(system, W, pose, v)
    path = Path(path)
    data = dict(np.load(path)) if path.exists() else {}
    data.update({f"{key}/cp": w["cp"], f"{key}/x": w["x"], f"{key}/upper": w["upper"],
                 f"{key}/tau": np.float64(tau), f"{key}/t_s": np.float64(replay.plan_time(tau)),
                 f"{key}/alpha": np.float64(a), f"{key}/beta": np.float64(b), f"{key}/V_ratio": np.float64(v)})
    for blk in range(len(W)):
        data[f"{key}/W_b{blk}"] = np.asarray(system.interior(W, blk))
    tmp = path.with_name(path.name + ".tmp.npz")
    np.savez_compressed(tmp, **data)
    tmp.replace(path)
    return path


def read_snapshots(path) -> dict:
    """``{key: {"cp", "x", "upper", "tau", "t_s", "alpha", "beta", "V_ratio", "W": [per block]}}``."""
    out: dict = {}
    with np.load(path) as f:
        for name in f.files:
            key, field = name.rsplit("/", 1)
            d = out.setdefault(key, {"W": {}})
            if field.startswith("W_b"):
                d["W"][int(field[3:])] = f[name]
            else:
                d[field] = f[name] if f[name].ndim else float(f[name])
    for d in out.values():
        d["W"] = [d["W"][b] for b in sorted(d["W"])]
    return out


def delta_cp(cp_a, cp_b) -> np.ndarray:
    """``cp_a - cp_b`` face by face (Eq. 6.10: steady minus replay; Eq. 6.11: instant 1 minus instant 2)."""
    a, b = np.asarray(cp_a, float), np.asarray(cp_b, float)
    if a.shape != b.shape:
        raise ValueError(f"Delta-Cp: the two surfaces have {a.shape} and {b.shape} faces (same grid and span needed)")
    return a - b
