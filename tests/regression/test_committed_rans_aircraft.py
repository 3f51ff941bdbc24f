"""The committed RANS-built aircraft stays what the code makes of the committed fused tables,
and it trims.

- ``aircraft/SACCON_RANS`` and ``scripts/saccon_rans_*.xml`` are exactly what ``export jsbsim
  --name SACCON_RANS`` writes from ``saccon_fdm/data/tables/sle_fused`` with the automatic CG
  (guards against a hand edit or a stale export).
- The table set's provenance files agree with its manifest: the RANS samples listed as
  fitted in ``samples.csv`` are the manifest's sample ids of each fused space.
- Our trim without vectoring at 305 m on these tables (automatic CG: 79.2 m/s, thesis Table
  6.1) and JSBSim's trim of the committed aircraft agree: speed within 0.01 m/s, alpha within
  0.02 deg (the JSBSim check of ``saccon-fdm trim``; measured 0.0002 m/s and 0.0065 deg).
"""
from __future__ import annotations

import json

import pandas as pd
import pytest

from saccon_fdm.cli.common import repo_root
from saccon_fdm.export.jsbsim import ExportSettings, export_jsbsim
from saccon_fdm.flight.placement import resolve_cg
from saccon_fdm.tables.io import read_tables

ROOT = repo_root()
TABLES = ROOT / "saccon_fdm" / "data" / "tables" / "sle_fused"
NAME = "SACCON_RANS"
REGENERATE = f"saccon-fdm export jsbsim --tables {TABLES.relative_to(ROOT)} --root . --name {NAME}"


def test_committed_rans_aircraft_is_the_export_of_the_fused_tables(tmp_path):
    tables = read_tables(TABLES)
    written = export_jsbsim(tables, resolve_cg("auto", tables), tmp_path, ExportSettings(name=NAME))
    for path in written:
        rel = path.relative_to(tmp_path)
        committed = ROOT / rel
        assert committed.is_file(), f"{rel} is not committed; run '{REGENERATE}'"
        assert committed.read_bytes() == path.read_bytes(), f"{rel} differs from the export; run '{REGENERATE}'"
    xml = (ROOT / "aircraft" / NAME / f"{NAME}.xml").read_text()
    assert "baseline tables: rans (fused fidelity with vlm" in xml and "aero/validity/outside" in xml


def test_fused_table_provenance_files_agree():
    tables = read_tables(TABLES)
    report = json.loads((TABLES / "report.json").read_text())
    samples = pd.read_csv(TABLES / "samples.csv")
    src = tables.provenance.settings["source"]
    assert tables.provenance.fidelity == "fused" and tables.provenance.settings["validity"] == report["validity"]
    for space, entry in report["spaces"].items():
        fitted = sorted(samples[(samples.space == space) & (samples.role == "fit")].id.astype(int))
        assert fitted == sorted(src[space]["sample_ids"]) and len(fitted) == entry["n_fit"]
        assert src[space]["method"] == entry["method"]


def test_rans_aircraft_trims_in_our_model_and_in_jsbsim():
    pytest.importorskip("jsbsim")
    from saccon_fdm.flight.trim import trim_level_flight
    from saccon_fdm.sim.jsbsim_session import jsbsim_trim

    tables = read_tables(TABLES)
    aircraft = resolve_cg("auto", tables)
    ours = trim_level_flight(aircraft, tables, 80.0, 305.0, vectoring=False)
    assert ours.converged and ours.speed_mps == pytest.approx(79.2, abs=0.01)
    jsb = jsbsim_trim(ROOT, ours.speed_mps, 305.0, aircraft=NAME, alpha_guess_deg=ours.alpha_deg)
    assert jsb.converged
    assert jsb.speed_mps == pytest.approx(ours.speed_mps, abs=0.01)
    assert jsb.alpha_deg == pytest.approx(ours.alpha_deg, abs=0.02)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["pull-up", "immelmann"])
def test_manoeuvres_plan_on_the_rans_tables_and_pass_the_jsbsim_check(name):
    """The manoeuvre library on the committed RANS tables (slow, about 1-3 min each): the plan
    solves (optimal or feasible) and passes its JSBSim check with the check's default
    tolerances (saccon_fdm.manoeuvres.check).
    """
    from saccon_fdm.manoeuvres import check_plan, plan

    result = plan(name, read_tables(TABLES))
    assert result.status in ("optimal", "feasible"), result.summary()
    chk = check_plan(result)
    assert chk.passed, chk.failures
