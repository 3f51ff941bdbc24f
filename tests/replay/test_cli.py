"""``saccon-fdm replay``: bad input exits 2 naming the field; a tiny replay writes every output (slow)."""
from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from saccon_fdm.cli.main import main

PLAN = Path(__file__).resolve().parents[1] / "data" / "replay" / "pull_up"


@pytest.mark.parametrize("extra, message", [
    (["--kinematics", "quaternion"], "kinematics = 'quaternion'"),
    (["--span", "quarter"], "span = 'quarter'"),
    (["--start", "5", "--end", "2"], "end_s = 2.0"),
    (["--max-attitude-step", "0"], "max_attitude_step_deg = 0.0"),
])
def test_bad_settings_exit_2(tmp_path, capsys, extra, message):
    rc = main(["replay", "pull-up", "--plan", str(PLAN), "--out", str(tmp_path), "--level", "tiny", *extra])
    assert rc == 2
    assert message in capsys.readouterr().err


def test_missing_plan_exits_2(tmp_path, capsys):
    rc = main(["replay", "pull-up", "--plan", str(tmp_path / "none"), "--out", str(tmp_path), "--level", "tiny"])
    assert rc == 2 and "no such directory" in capsys.readouterr().err


def test_freeze_from_without_a_freeze_exits_2(tmp_path, capsys):
    rc = main(["replay", "pull-up", "--plan", str(PLAN), "--out", str(tmp_path), "--level", "tiny",
               "--from-replay", str(tmp_path)])
    assert rc == 2 and "freeze_from" in capsys.readouterr().err


def test_dry_run_prints_the_set_up(tmp_path, capsys):
    """The pull-up plan of tests/data: half span (symmetric), 82 steps of dt 1.731 by the 1 deg rule
    (docs/replay.md, Time step), estimated cost = the stated per-step model (exact arithmetic).
    """
    from saccon_fdm.replay.setup import STEADY_CPU_S, STEP_CPU_S

    rc = main(["replay", "pull-up", "--plan", str(PLAN), "--out", str(tmp_path), "--dry-run", "--json"])
    assert rc == 0
    i = json.loads(capsys.readouterr().out)
    assert i["span"] == "half" and i["symmetric"] and i["steps"] == 82 and i["attitude_step_deg"] <= 1.0
    assert i["dt_cfd"] == pytest.approx(1.731, abs=5e-4)
    assert i["estimated_cpu_s"] == pytest.approx(STEADY_CPU_S + 82 * STEP_CPU_S, rel=1e-12)
    assert not (tmp_path / "replay.npz").exists()


REPO = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("name, span", [("pull-up", "half"), ("immelmann", "full"), ("turn-90", "full"),
                                        ("lazy-eight-slow", "full"), ("lazy-eight-fast", "full")])
def test_committed_replay_plans_pass_the_checks_and_auto_picks_the_span(name, span):
    """The plans under replays/NAME/plan (on the fused RANS tables) pass the plan checks (aircraft,
    tables, envelope on the spline) and ``span auto`` takes the half span only for the symmetric
    pull-up (lateral tolerances of plan_input.SYMMETRY_TOLERANCES).
    """
    from saccon_fdm.cli.common import load_tables
    from saccon_fdm.replay.run import ReplaySettings, build_replay

    r = build_replay(ReplaySettings(name=name), REPO / "replays" / name / "plan",
                     load_tables(str(REPO / "saccon_fdm" / "data" / "tables" / "sle_fused")))
    assert r.span == span and r.symmetry["symmetric"] == (span == "half")
    assert math.degrees(r.max_rate * r.dt) <= 1.0 + 1e-12


@pytest.mark.slow
def test_tiny_replay_command_writes_the_outputs(tmp_path, capsys):
    """Half a second of the pull-up on the tiny grid through the command line, then a rerun that
    finds the replay complete (resumes with no step left) and rewrites the comparison.
    """
    args = ["replay", "pull-up", "--plan", str(PLAN), "--out", str(tmp_path), "--level", "tiny", "--end", "0.5",
            "--min-steps", "2", "--inner-iterations", "2", "--steady-iterations", "5", "--snapshot", "0.25",
            "--steady-at", "0.5", "--json"]
    assert main(args) == 0
    out = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert out["steps_done"] == 2 and out["comparison"]["static"]["rating"] in ("Good", "Adequate", "Poor")
    for f in ("replay.csv", "history.csv", "comparison.csv", "comparison.json", "histories.png", "hysteresis.png",
              "replay.npz", "steady_restart.npz", "replay.json", "steady_samples.json", "delta_cp_steady_t0.5.png",
              "delta_cp_t0.25_t0.5.png"):
        assert (tmp_path / f).exists(), f
    assert main(args) == 0
    assert json.loads(capsys.readouterr().out.strip().splitlines()[-1])["steps_done"] == 2


def test_bench_report_names_the_figures():
    """The benchmark's text report (``saccon-fdm bench replay``) from a result dict of its own keys."""
    from saccon_fdm.bench.replay import GOALS_S, format_bench

    info = {"name": "pull-up", "kinematics": "full", "level": "tiny", "span": "half", "cells": 1664,
            "replay_steps": 82, "dt": 1.73, "plan_read_s": 10.0, "steady_iterations": 30,
            "setup_and_steady_s": 50.0, "inner_iterations": [10, 10], "inner_drop": [1.8, 0.9], "step_s": [22.0, 8.0],
            "mean_step_s": 15.0, "mean_inner_iterations": 10.0, "s_per_inner_iteration": 1.5,
            "estimated_replay_s": 1230.0, "goal_s": GOALS_S["pull-up"], "cpu_s": 60.0, "wall_s": 120.0}
    text = format_bench(info)
    assert "82 steps of dt 1.73" in text and "estimated whole replay 20.5 min (goal < 2 h)" in text
    assert "CPU share of 0.50" in text and "step 2: 10 inner iterations" in text
