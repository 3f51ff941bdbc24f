"""Checkpoints of a time-accurate run: everything needed to continue it exactly.

A checkpoint is a numpy ``.npz`` archive (written to a temporary file and renamed, so a
run killed while writing leaves the previous checkpoint intact) with, per block, the
interior primitive states ``Wn_b{k}`` = W^n and ``Wo_b{k}`` = W^{n-1} (absent before the
first step), ``time``, ``step``, ``dt``, ``order``, the motion's parameters
``motion_json`` (its ``state()``), the per-step records ``records_json`` (the force
history so far), ``provenance`` (free text: settings, code version) and, with the per-cell
CFL reduction of the inner iteration, its factors ``cfl_factor`` (they carry over from step
to step, so a resumed run needs them to repeat the uninterrupted one).

:func:`resume` refuses a checkpoint whose time step, BDF order or motion differ from the
solver's, naming the field; :func:`branch` starts another run from a checkpoint with its own
time step and inner settings (the same motion).
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

FORMAT_VERSION = 1


def _motion_state(solver):
    m = None if solver.moving is None else solver.moving.motion
    return {} if m is None or not hasattr(m, "state") else m.state()


def write_checkpoint(path, solver, provenance=""):
    """Write the solver's state after its last completed step (see the module docstring)."""
    s = solver.sys
    data = {f"Wn_b{b}": np.asarray(s.interior(solver.W, b)) for b in range(len(solver.W))}
    if solver.W_old is not None:
        data.update({f"Wo_b{b}": np.asarray(s.interior(solver.W_old, b)) for b in range(len(solver.W_old))})
    data.update(time=np.float64(solver.time), step=np.int64(solver.step), dt=np.float64(solver.ctl.dt),
                order=np.int64(solver.ctl.order), nblocks=np.int64(len(solver.W)),
                format_version=np.int64(FORMAT_VERSION), motion_json=np.str_(json.dumps(_motion_state(solver))),
                records_json=np.str_(json.dumps(solver.records)), provenance=np.str_(provenance))
    cf = solver.inner.cfl_factor
    if cf is not None:
        data["cfl_factor"] = np.asarray(cf)
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp.npz")
    np.savez(tmp, **data)
    tmp.replace(path)
    return path


def read_checkpoint(path):
    """The checkpoint as a dict (``Wn``, ``Wo`` lists or None, ``time``, ``step``, ``dt``,
    ``order``, ``motion``, ``records``, ``provenance``, ``cfl_factor`` or None).
    """
    with np.load(path, allow_pickle=False) as f:
        nb = int(f["nblocks"])
        wo = [f[f"Wo_b{b}"] for b in range(nb)] if "Wo_b0" in f.files else None
        return {"Wn": [f[f"Wn_b{b}"] for b in range(nb)], "Wo": wo, "time": float(f["time"]),
                "step": int(f["step"]), "dt": float(f["dt"]), "order": int(f["order"]),
                "motion": json.loads(str(f["motion_json"])), "records": json.loads(str(f["records_json"])),
                "provenance": str(f["provenance"]),
                "cfl_factor": np.array(f["cfl_factor"]) if "cfl_factor" in f.files else None}


def resume(solver, path):
    """Continue ``solver`` (a :class:`cfd.solver.dual_time.DualTimeSolver`) from a checkpoint."""
    c = read_checkpoint(path)
    if c["dt"] != solver.ctl.dt:
        raise ValueError(f"checkpoint {path}: dt = {c['dt']!r}, the run has unsteady.dt = {solver.ctl.dt!r}")
    if c["order"] != solver.ctl.order:
        raise ValueError(f"checkpoint {path}: order = {c['order']}, the run has unsteady.order = {solver.ctl.order}")
    return _load(solver, c, path, c["dt"])


def branch(solver, path):
    """Start ``solver`` from another run's checkpoint (its W^n, W^{n-1}, time, step, records and
    per-cell CFL factors) with the solver's own time step and inner settings: a branched run.

    The motion must be the checkpoint's.  With another time step the first step is a
    variable-step BDF2 step over the checkpoint's last step (:func:`cfd.motion.grid.bdf_weights`);
    with the same settings the branched run repeats the parent's continuation to round-off.
    """
    c = read_checkpoint(path)
    return _load(solver, c, path, c["dt"])


def _load(solver, c, path, dt_old):
    ms = json.loads(json.dumps(_motion_state(solver)))
    if c["motion"] != ms:
        raise ValueError(f"checkpoint {path}: motion {c['motion']} differs from the run's motion {ms}")
    s = solver.sys
    if len(c["Wn"]) != len(s.cell_shapes):
        raise ValueError(f"checkpoint {path}: {len(c['Wn'])} blocks, the grid has {len(s.cell_shapes)}")

    def pad(ws):
        W = s.new_state()
        for b, w in enumerate(ws):
            if w.shape != (s.nvar,) + tuple(s.cell_shapes[b]):
                raise ValueError(f"checkpoint {path}: block {b} state {w.shape}, the case has "
                                 f"{(s.nvar,) + tuple(s.cell_shapes[b])}")
            s.interior(W, b)[...] = w
        return W
    solver.initialise(pad(c["Wn"]), c["time"], c["step"], None if c["Wo"] is None else pad(c["Wo"]), dt_old)
    solver.records = list(c["records"])
    cf = solver.inner.cfl_factor
    if cf is not None and c["cfl_factor"] is not None:
        if c["cfl_factor"].shape != cf.shape:
            raise ValueError(f"checkpoint {path}: cfl_factor of {c['cfl_factor'].shape[0]} cells, the case has "
                             f"{cf.shape[0]}")
        cf[:] = c["cfl_factor"]
    return c
