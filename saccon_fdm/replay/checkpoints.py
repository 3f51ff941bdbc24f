"""The checkpoint history of a replay and the freeze run that starts from it.

A replay writes its checkpoint ``DIR/replay.npz`` every ``checkpoint_every`` steps (overwritten:
the file is the run's resumption point).  :func:`run_keeping` also keeps, in
``DIR/checkpoints/step_NNNNN.npz``, the checkpoint of the last step at or before each plan time of
``keep_checkpoints_s``: the solver is run in segments ending at those steps, each segment's last
step is a checkpoint step (:meth:`cfd.solver.dual_time.DualTimeSolver.run`), and its file is copied.

A freeze run (thesis Fig. 6.13, :class:`saccon_fdm.replay.motion.Frozen`) follows the main replay
with the same time step up to the freeze instant; :func:`freeze_start` picks the latest checkpoint of
the main replay (its ``replay.npz`` or a kept one) at or before the freeze instant whose time step and
motion are the run's, and :func:`resume_frozen` continues from it: the frozen motion equals the main
one up to the freeze, so the continuation repeats, to round-off, the freeze run recomputed from the
steady start (each physical step is a deterministic function of the two previous states; the
checkpoint carries both and the per-cell CFL factors).
"""
from __future__ import annotations

import json
import logging
import math
import shutil
from pathlib import Path

__all__ = ["kept_steps", "run_keeping", "freeze_start", "resume_frozen"]

log = logging.getLogger(__name__)


def kept_steps(replay) -> list:
    """Steps whose checkpoints are kept: the last step at or before each ``keep_checkpoints_s`` time."""
    s = replay.settings
    steps = {min(replay.steps, int(math.floor(replay.scale.cfd_time(t - s.start_s) / replay.dt + 1e-9)))
             for t in s.keep_checkpoints_s}
    return sorted(k for k in steps if k > 0)


def run_keeping(replay, out: Path, callback, checkpoint: Path, provenance: str):
    """Run the replay's solver to its last step, keeping the checkpoints of :func:`kept_steps`."""
    solver, s = replay.solver, replay.settings
    stopped, kept = [], kept_steps(replay)

    def step_done(sol, rec):
        stop = bool(callback(sol, rec))
        if stop:
            stopped.append(rec["step"])
        return stop

    for k in [*kept, replay.steps]:
        if k <= solver.step:
            continue
        solver.run(steps=k - solver.step, callback=step_done, checkpoint=checkpoint,
                   checkpoint_every=s.checkpoint_every, provenance=provenance)
        if stopped:
            return
        if k in kept:
            (out / "checkpoints").mkdir(exist_ok=True)
            shutil.copyfile(checkpoint, out / "checkpoints" / f"step_{k:05d}.npz")


def freeze_start(replay, main_dir):
    """The latest checkpoint of the main replay in ``main_dir`` at or before the freeze instant, or None.

    A candidate must have the run's time step and the main motion's parameters (the frozen motion's
    base); others are skipped with a log line naming the reason.
    """
    from cfd.io.checkpoint import read_checkpoint

    main = Path(main_dir)
    if not main.is_dir():
        raise ValueError(f"freeze_from = {str(main_dir)!r}: no such replay folder")
    frozen = replay.motion
    base = json.loads(json.dumps(frozen.base.state()))
    best = None
    for path in [main / "replay.npz", *sorted((main / "checkpoints").glob("step_*.npz"))]:
        if not path.exists():
            continue
        c = read_checkpoint(path)
        if c["dt"] != replay.dt or c["motion"] != base:
            log.info("checkpoint %s skipped: dt %r (run %r) or motion differ", path, c["dt"], replay.dt)
            continue
        if c["time"] <= frozen.t_freeze * (1 + 1e-12) + 1e-12 and (best is None or c["time"] > best[0]):
            best = (c["time"], path)
    return None if best is None else best[1]


def resume_frozen(solver, path):
    """Continue the freeze run's ``solver`` from the main replay's checkpoint ``path``.

    :func:`cfd.io.checkpoint.resume` checks the motion against the checkpoint's: the main replay's,
    the frozen motion's base (equal to it up to the freeze instant), which the solver carries while
    resuming.
    """
    from cfd.io.checkpoint import resume

    moving = solver.moving
    frozen = moving.motion
    if frozen.t_freeze < read_time(path) - 1e-12:
        raise ValueError(f"checkpoint {path}: time after the freeze instant {frozen.t_freeze!r}")
    moving.motion = frozen.base
    try:
        c = resume(solver, path)
    finally:
        moving.motion = frozen
    return c


def read_time(path) -> float:
    """CFD time of a checkpoint."""
    import numpy as np
    with np.load(path, allow_pickle=False) as f:
        return float(f["time"])
