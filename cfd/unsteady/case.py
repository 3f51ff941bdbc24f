"""A time-accurate case from settings: steady start, dual-time run, checkpoints, history.

``UnsteadyCase(settings)`` builds the steady :class:`cfd.case.Case` (grid, system, solver
settings of ``[solver]`` for the inner iteration), the motion of ``[motion]`` and the
:class:`cfd.solver.dual_time.DualTimeSolver` of ``[unsteady]``.  :meth:`run`:

1. if the output directory holds the run's checkpoint, continue from it (a killed run is
   rerun with the same command);
2. else start from the steady restart ``unsteady.steady_restart`` or, without one, compute
   the steady solution on the grid at its pose of t = 0 first (and write its restart);
3. advance, writing the checkpoint every ``checkpoint_every`` steps and the force history
   CSV (with the settings as provenance) at the end, on Ctrl-C and on divergence.

Control-surface deformation: pass ``deformation(t) -> [node arrays per block]`` (body
frame at rest); ``cfd`` itself has no geometry knowledge.
"""
from __future__ import annotations

import logging
from pathlib import Path

import numpy as np

from ..case import Case, __version__
from ..io.checkpoint import resume
from ..motion.grid import MovingGrid
from ..motion.settings import make_motion_from_settings
from ..settings import SettingsError
from ..solver.dual_time import DualTimeSolver, UnsteadyControl
from .history import write_history

log = logging.getLogger(__name__)


class UnsteadyCase:
    """Parameters: settings (with ``[unsteady]`` and ``[motion]``), grid (optional grid
    object), deformation (optional callable, see the module docstring).
    """

    def __init__(self, settings, grid=None, deformation=None):
        if settings.unsteady is None or settings.motion is None:
            raise SettingsError("an unsteady case needs the [unsteady] and [motion] sections")
        self.case = Case(settings, grid=grid)
        self.settings = settings
        u = settings.unsteady
        self.motion = make_motion_from_settings(settings.motion, settings.base_dir)
        dt = u.dt
        if dt == 0.0:
            if not hasattr(self.motion, "period"):
                raise SettingsError(f"unsteady.dt = 0 needs a periodic motion (motion.type = "
                                    f"{settings.motion.type!r} has no period): give unsteady.dt")
            dt = self.motion.period / u.steps_per_period
        steps = u.steps or int(round(u.periods * u.steps_per_period))
        self.control = UnsteadyControl.from_settings(u, dt, steps)
        c = self.case
        self.moving = MovingGrid(c.grid, self.motion, deformation)
        self.solver = DualTimeSolver(c.system, self.control, c.reference, c.alpha, c.beta, self.moving, c.control)
        self.solver.inner.op.refactor_every = settings.solver.refactor_every
        out = c.output_dir()
        name = settings.output.name
        self.checkpoint = out / f"{name}_unsteady.npz"
        self.history_file = out / f"{name}_history.csv"

    @property
    def provenance(self):
        """Provenance text stored with checkpoints: the ``cfd`` version and the case settings as TOML."""
        return f"cfd {__version__}\n" + self.case.settings_toml

    def start(self):
        """Continue from the checkpoint, or start from the steady solution; returns how."""
        s = self.solver
        if self.checkpoint.exists():
            resume(s, self.checkpoint)
            return f"continued from {self.checkpoint} at step {s.step}"
        r = self.settings.unsteady.steady_restart
        s.place_grid(0.0)
        if r:
            self.case.restart_from(Path(self.settings.base_dir) / r)
            how = f"steady start from {r}"
        else:
            res = self.case.run()
            self.case.write_restart()
            how = f"steady start computed ({res.reason}, {res.iterations} iterations)"
        s.initialise(self.case.solver.W)
        return how

    def run(self, callback=None):
        """Run to ``control.steps``; the history CSV is written however the run ends."""
        s = self.solver
        try:
            s.run(
                callback=callback,
                checkpoint=self.checkpoint,
                checkpoint_every=self.settings.unsteady.checkpoint_every,
                provenance=self.provenance,
            )
        finally:
            if s.records:
                write_history(self.history_file, s.records, self.provenance)
        return s.records

    def summary(self):
        """Figures of the run: steps, mean inner iterations, converged fraction."""
        r = self.solver.records
        it = np.array([x["inner_iterations"] for x in r]) if r else np.zeros(0)
        return {"steps": self.solver.step, "time": self.solver.time, "dt": self.control.dt,
                "mean_inner_iterations": float(it.mean()) if it.size else 0.0,
                "inner_converged_fraction": float(np.mean([x["inner_converged"] for x in r])) if r else 0.0,
                "wall_time_s": float(sum(x["wall_time"] for x in r))}
