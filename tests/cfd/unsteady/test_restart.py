"""A time-accurate run interrupted (Ctrl-C: KeyboardInterrupt; SIGKILL: the process dies
after a checkpoint) and resumed from its checkpoint repeats the uninterrupted run.

Reference: the uninterrupted run itself.  Tolerance: the force histories (CL, CD, Cm of
every step) agree to round-off, 1e-13 absolute (each step is a deterministic function of
W^n, W^{n-1} and t^n: the linear-solver factors are renewed at the start of every step).
"""
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from cfd.io.checkpoint import read_checkpoint, resume

from ._airfoil import pitching, resumed_after_ctrl_c

KW = dict(k=0.5, steps_per_period=24, inner_iterations=4, inner_residual_drop=1e-8, inner_force_tolerance=0.0,
          matrix_free=False)
STEPS = 6


def _forces(records):
    return np.array([[r["CL"], r["CD"], r["Cm"], r["time"]] for r in records])


def test_interrupted_run_continues_identically(tmp_path):
    d, _ = pitching(**KW)
    full = _forces(d.run(steps=STEPS))
    ck = tmp_path / "run.npz"
    d3 = resumed_after_ctrl_c(KW, ck, STEPS, checkpoint_every=1)
    c = read_checkpoint(ck)
    assert c["step"] == 2 and c["Wo"] is not None           # the step-3 checkpoint was not reached
    d3.run(steps=STEPS - d3.step)
    assert np.abs(_forces(d3.records) - full).max() <= 1e-13


def test_checkpoint_refuses_another_time_step(tmp_path):
    d, _ = pitching(**KW)
    d.run(steps=1, checkpoint=tmp_path / "a.npz")
    d2, _ = pitching(**{**KW, "steps_per_period": 25})
    with pytest.raises(ValueError, match="dt"):
        resume(d2, tmp_path / "a.npz")


SCRIPT = """
import os, signal, sys
sys.path.insert(0, {root!r})
from tests.cfd.unsteady._airfoil import pitching
from tests.cfd.unsteady.test_restart import KW
d, _ = pitching(**KW)
def kill(solver, rec):
    if solver.step == 3:
        os.kill(os.getpid(), signal.SIGKILL)
d.run(steps=6, callback=kill, checkpoint={ck!r})
"""


@pytest.mark.slow
def test_sigkill_then_resume(tmp_path):
    """The process is killed by SIGKILL after step 3 (before its checkpoint): the rerun
    continues from step 2 and matches the uninterrupted history.
    """
    root = str(Path(__file__).resolve().parents[3])
    ck = str(tmp_path / "run.npz")
    p = subprocess.run([sys.executable, "-c", SCRIPT.format(root=root, ck=ck)], cwd=root)
    assert p.returncode == -signal.SIGKILL
    d, _ = pitching(**KW)
    full = _forces(d.run(steps=STEPS))
    d3, _ = pitching(**KW)
    resume(d3, ck)
    assert d3.step == 2
    d3.run(steps=STEPS - d3.step)
    assert np.abs(_forces(d3.records) - full).max() <= 1e-13
