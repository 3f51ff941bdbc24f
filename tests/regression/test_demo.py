"""Integration: the demo runs the whole pipeline and its trims are JSBSim-consistent.

The demo runs as a user runs it, ``saccon-fdm demo --out DIR``, in a process of its own.  Its
JSBSim check once failed at one node of the pull-up (a derivative of q off by 2 rad/s2),
depending on what the process had run before: JSBSim's kinematic effector, initialised a
round-off above its stop, read memory past its settings (docs/optimal.md, "JSBSim check:
effectors on their stops"; guarded by tests/dynamics/test_jsbsim_stops.py).
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest


def test_demo_end_to_end(tmp_path):
    cmd = [sys.executable, "-c", "import sys; from saccon_fdm.cli.main import main; sys.exit(main(sys.argv[1:]))",
           "demo", "--out", str(tmp_path)]
    run = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr[-3000:]
    assert (tmp_path / "summary.json").is_file()
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["tables"]["label"] == "vlm (low fidelity)"
    t = s["trim"]
    assert t["vectoring"]["converged"] and t["no_vectoring"]["converged"] and t["jsbsim_vectoring"]["converged"]
    # the CG rule: without vectoring the aircraft trims at the thesis speed (0.01 mm CG rounding)
    assert t["no_vectoring"]["speed_mps"] == pytest.approx(79.2, abs=0.05)
    # JSBSim's trimmer agrees with ours (gravity model differences: see the export tests)
    assert t["jsbsim_vectoring"]["alpha_deg"] == pytest.approx(t["vectoring"]["alpha_deg"], abs=0.05)
    assert t["jsbsim_vectoring"]["throttle"] == pytest.approx(t["vectoring"]["throttle"], abs=0.005)
    for kind, r in s["scripts"].items():
        assert r["finite"] and not r["left_envelope"], kind
    assert (tmp_path / "trim_sweep.png").stat().st_size > 0
    m = s["manoeuvre"]
    assert m["plan"]["status"] in ("optimal", "feasible")
    assert m["check"]["passed"], m["check"]["failures"]
    assert (tmp_path / "tables" / "plots" / "table_CL.png").stat().st_size > 0
    assert (tmp_path / "report" / "index.html").is_file() and s["report"] == str(tmp_path / "report" / "index.html")
