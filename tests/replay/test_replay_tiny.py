"""The replay pipeline end to end on the ``tiny`` SACCON grid: the first second of the pull-up.

Tiny grid (1664 half-span cells: the topology of the real grids, none of their resolution), a
steady start of 6 iterations and 4 physical steps of 2 inner iterations: a test of the
machinery (motion, steady start on the posed grid, checkpoints, outputs, comparison), not of
the aerodynamics.  References and tolerances:

- resumption (issue: "a resumed replay gives the same history as an uninterrupted one"): a run
  stopped after step 2 and rerun reproduces every coefficient of every step of the
  uninterrupted run to 1e-12 (each step is a deterministic function of the two previous
  states; the checkpoint carries both);
- the replay's relative wind follows the plan: alpha within 1e-3 deg and V / V0 within 1e-5 of
  the plan's spline at each step (the kinematics of :mod:`saccon_fdm.replay.kinematics`);
- the comparison files exist with one row per step and a rating of the thesis's three.
"""
from __future__ import annotations

import json
import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from cfd.unsteady.history import read_history
from saccon_fdm.replay.run import ReplaySettings, build_replay, run_replay

PLAN = Path(__file__).resolve().parents[1] / "data" / "replay" / "pull_up"
SETTINGS = ReplaySettings(level="tiny", end_s=1.0, min_steps=4, inner_iterations=2, steady_iterations=6,
                          checkpoint_every=1, snapshots_s=(0.5,), keep_checkpoints_s=(0.6,))


@pytest.fixture(scope="module")
def replay():
    return build_replay(SETTINGS, PLAN)


@pytest.fixture(scope="module")
def uninterrupted(replay, tmp_path_factory):
    out = tmp_path_factory.mktemp("replay_a")
    summary = run_replay(SETTINGS, PLAN, out, replay=replay)
    return out, summary


def test_replay_follows_the_plan_and_writes_its_outputs(replay, uninterrupted):
    out, summary = uninterrupted
    assert summary["complete"] and summary["steps_done"] == 4 and summary["span"] == "half"
    assert summary["max_rate_per_step_deg"] <= 1.0
    h = read_history(out / "replay.csv")
    sp = replay.plan.spline()
    assert np.abs(h["alpha_deg"] - np.degrees(sp.value("alpha", h["t_s"]))).max() < 1e-3
    assert np.abs(h["V_ratio"] - sp.value("V", h["t_s"]) / 80.0).max() < 1e-5
    assert h["t_s"][-1] == pytest.approx(1.0, abs=1e-12)
    assert np.all(h["CY"] == 0.0) and np.all(np.isfinite(h["CL"]))
    from saccon_fdm.replay.snapshots import read_snapshots
    snap = read_snapshots(out / "snapshots.npz")["replay_t0.5"]
    assert snap["cp"].shape == snap["upper"].shape and snap["t_s"] == pytest.approx(0.5, abs=1e-12)
    assert len(snap["W"]) == len(replay.steady.sys.cell_shapes)


def test_comparison_and_figures(replay, uninterrupted):
    from saccon_fdm.plots.replay import plot_histories, plot_hysteresis
    from saccon_fdm.replay.report import read_comparison, write_comparison

    out, _ = uninterrupted
    rec = write_comparison(out, replay.plan)
    assert rec["static"]["rating"] in ("Good", "Adequate", "Poor") and rec["thesis"]["rating"] == "Good"
    assert rec["cm_reference"] > 0 and rec["steps"] == 4
    cmp = read_comparison(out)
    assert cmp["t_s"].shape == (4,) and np.allclose(cmp["CL_replay"], read_history(out / "replay.csv")["CL"])
    # the static tables at the start: trimmed flight, so Cm about the CG is 0 to the trim's accuracy
    assert abs(cmp["Cm_static"][0]) < 5e-3
    assert json.loads((out / "comparison.json").read_text())["manoeuvre"] == "pull-up"
    from saccon_fdm.replay.report import format_table_6_2
    table = format_table_6_2([rec]).splitlines()
    assert len(table) == 4 and table[3].startswith("| pull-up | thesis | 4 | 0.011 (2.0 %)") and "Good" in table[3]
    assert plot_histories(cmp, out / "h.png", rec).stat().st_size > 0
    assert plot_hysteresis(cmp, out / "y.png", rec).stat().st_size > 0


def test_a_stopped_replay_resumes_to_the_same_history(replay, uninterrupted, tmp_path):
    out_a, _ = uninterrupted
    out = tmp_path / "replay_b"
    out.mkdir()
    shutil.copy(out_a / "steady_restart.npz", out / "steady_restart.npz")      # the same steady start
    first = run_replay(SETTINGS, PLAN, out, replay=replay, callback=lambda s, r: r["step"] == 2)
    assert first["steps_done"] == 2 and not first["complete"]
    second = run_replay(SETTINGS, PLAN, out, replay=replay)
    assert second["complete"] and second["steps_done"] == 4
    a, b = read_history(out_a / "history.csv"), read_history(out / "history.csv")
    for k in ("CL", "CD", "Cm", "CX", "CZ", "theta_deg", "x", "z"):
        assert np.abs(a[k] - b[k]).max() <= 1e-12, k
    assert math.isclose(a["time"][-1], b["time"][-1], rel_tol=0, abs_tol=1e-14)


def test_freeze_run_holds_the_state_after_the_freeze(replay, uninterrupted, tmp_path):
    """Thesis Fig. 6.13 set-up: frozen at 0.5 s, 0.5 s more; after the freeze the attitude and the
    relative wind are those of the freeze instant (1e-12), before it the replay's (1e-12).
    """
    from saccon_fdm.replay.compare import freeze_split

    out_a, _ = uninterrupted
    s = ReplaySettings(level="tiny", end_s=1.0, min_steps=4, inner_iterations=2, steady_iterations=6,
                       freeze_at_s=0.5, settle_s=0.5)
    shutil.copy(out_a / "steady_restart.npz", tmp_path / "steady_restart.npz")
    summary = run_replay(s, PLAN, tmp_path, replay=build_replay(s, PLAN, plan=replay.plan))
    assert summary["complete"] and summary["steps"] == 4
    h = read_history(tmp_path / "replay.csv")
    raw = read_history(tmp_path / "history.csv")
    after = h["t_s"] > 0.5 + 1e-9
    assert after.sum() == 2 and h["t_s"][-1] == pytest.approx(1.0, abs=1e-12)
    i0 = int(np.argmin(np.abs(h["t_s"] - 0.5)))
    for k in ("alpha_deg", "V_ratio"):
        assert np.abs(h[k][after] - h[k][i0]).max() < 1e-12, k
    assert np.abs(raw["theta_deg"][after] - raw["theta_deg"][i0]).max() < 1e-12
    assert np.all(h["q_hat"][after] == 0.0) and h["q_hat"][i0] > 0
    sp = replay.plan.spline()
    assert abs(h["alpha_deg"][0] - math.degrees(sp.value("alpha", h["t_s"][0]))) < 1e-3
    split = freeze_split(h["t_s"], h["CL"], 0.5, static=0.1, dynamic=0.1, steady=0.1, settled_window=0.25)
    assert np.isfinite(split["transient"]) and np.isfinite(split["settled"])


def test_freeze_run_from_the_main_replays_checkpoint_repeats_the_one_from_the_steady_start(
        replay, uninterrupted, tmp_path):
    """The freeze run started from the main replay's kept checkpoint (step 2 at 0.5 s, the last at or
    before 0.6 s) reproduces the freeze run recomputed from the steady start: every coefficient and
    pose of every step within 1e-12 (round-off; each step is a deterministic function of the two
    previous states, which the checkpoint carries), and its steps before the freeze are the main
    replay's (1e-12).  A folder without a usable checkpoint (another time step) falls back to the
    steady start.
    """
    out_a, _ = uninterrupted
    assert (out_a / "checkpoints" / "step_00002.npz").exists()
    s = ReplaySettings(level="tiny", end_s=1.0, min_steps=4, inner_iterations=2, steady_iterations=6,
                       checkpoint_every=1, freeze_at_s=0.6, settle_s=0.4)
    scratch, resumed = tmp_path / "scratch", tmp_path / "resumed"
    scratch.mkdir()
    shutil.copy(out_a / "steady_restart.npz", scratch / "steady_restart.npz")
    a = run_replay(s, PLAN, scratch, replay=build_replay(s, PLAN, plan=replay.plan))
    (out_a / "replay.npz").rename(out_a / "replay_end.npz")        # only the kept checkpoint is usable
    try:
        sf = ReplaySettings(**{**s.__dict__, "freeze_from": str(out_a)})
        b = run_replay(sf, PLAN, resumed, replay=build_replay(sf, PLAN, plan=replay.plan))
    finally:
        (out_a / "replay_end.npz").rename(out_a / "replay.npz")
    assert a["complete"] and b["complete"] and a["steps"] == b["steps"] == 5
    assert b["freeze_start_checkpoint"].endswith("step_00002.npz") and not (resumed / "steady_restart.npz").exists()
    ha, hb = read_history(scratch / "history.csv"), read_history(resumed / "history.csv")
    main = read_history(out_a / "history.csv")
    for k in ("CL", "CD", "Cm", "CX", "CZ", "theta_deg", "x", "z", "time"):
        assert np.abs(ha[k] - hb[k]).max() <= 1e-12, k
        assert np.abs(hb[k][:2] - main[k][:2]).max() <= 1e-12, k          # steps 1, 2 end before the freeze
    other = ReplaySettings(**{**sf.__dict__, "min_steps": 8})
    from saccon_fdm.replay.checkpoints import freeze_start
    assert freeze_start(build_replay(other, PLAN, plan=replay.plan), out_a) is None


def test_steady_sample_at_an_instant_and_delta_cp(replay, uninterrupted, tmp_path):
    """A steady sample at the snapshot instant (0.5 s) on the grid posed at the instant's alpha:
    alpha of the sample = the replay's relative wind (1e-9 deg); Delta-Cp (Eq. 6.10) face by face
    has the replay's number of faces and is zero for a surface against itself.
    """
    from saccon_fdm.replay.snapshots import delta_cp, read_snapshots
    from saccon_fdm.replay.steady_samples import write_steady_samples

    out_a, _ = uninterrupted
    shutil.copy(out_a / "snapshots.npz", tmp_path / "snapshots.npz")
    s = ReplaySettings(level="tiny", end_s=1.0, min_steps=4, steady_iterations=3)
    r = build_replay(s, PLAN, plan=replay.plan)
    from saccon_fdm.replay.run import build_solver
    build_solver(r)
    cols = write_steady_samples(r, tmp_path, [0.5])
    h = read_history(out_a / "replay.csv")
    i = int(np.argmin(np.abs(h["t_s"] - 0.5)))
    assert abs(cols["alpha_deg"][0] - h["alpha_deg"][i]) < 1e-9 and np.isfinite(cols["CL"][0])
    snaps = read_snapshots(tmp_path / "snapshots.npz")
    d = delta_cp(snaps["steady_t0.5"]["cp"], snaps["replay_t0.5"]["cp"])
    assert d.shape == snaps["replay_t0.5"]["cp"].shape and np.all(np.isfinite(d))
    assert np.abs(snaps["steady_t0.5"]["x"] - snaps["replay_t0.5"]["x"]).max() < 1e-9      # same faces, body frame
    assert np.all(delta_cp(d, d) == 0.0)


@pytest.mark.slow
def test_full_span_replay_with_the_aileron_deflecting(tmp_path):
    """An edited pull-up with the aileron ramped to 5 deg over the first second: 'auto' takes the full
    span (the plan is not symmetric), the grid deforms each step and the replay reports a rolling
    moment; relative wind = plan as on the half span (1e-3 deg).
    """
    rec = json.loads((PLAN / "pull_up_plan.json").read_text())
    sol = rec["solution"]
    from saccon_fdm.optimal import LGLGrid
    t = LGLGrid(tuple(sol["breakpoints"]), tuple(sol["nodes_per_segment"])).times(sol["t0"], sol["tf"])
    for i, ti in enumerate(t):
        sol["states"][i][13] = math.radians(5.0) * min(ti, 1.0)
    d = tmp_path / "plan"
    d.mkdir()
    (d / "pull_up_plan.json").write_text(json.dumps(rec))
    s = ReplaySettings(level="tiny", end_s=0.5, min_steps=2, inner_iterations=2, steady_iterations=3)
    out = tmp_path / "out"
    summary = run_replay(s, d, out)
    assert summary["span"] == "full" and summary["complete"]
    h = read_history(out / "replay.csv")
    from saccon_fdm.replay.plan_input import read_plan
    sp = read_plan(d, "pull-up").spline()
    assert np.abs(h["delta_ail_deg"] - np.degrees(sp.value("delta_ail", h["t_s"]))).max() < 1e-9
    assert h["delta_ail_deg"][-1] > 2.0
    assert np.all(np.abs(h["Cl"]) > 0) and np.all(np.isfinite(h["Cl"]))
