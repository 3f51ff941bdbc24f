"""The same tiny SACCON pitch oscillation about the MRP and about a pivot 0.15 c_ref ahead of it.

Reference: the run about the MRP (direct derivatives).  The run about the pivot, its
derivatives moved to the MRP by :func:`saccon_fdm.oscillation.pivot.derivatives_about`
(moments moved exactly, the rotation centre quasi-steadily), must agree with it:

- Cm_q: within 5 % of the difference between the two runs' own values (the moment transfer,
  ``(dx / c) C_bar_Lq``, is most of that difference and is exact; measured 0.9-1.0 % by LRM
  and Fourier);
- CL_q: within 30 % of the rate-centre shift ``(2 dx / c_ref) C_bar_Lalpha``.  The budget: the
  quasi-steady step's own error at k 0.05 is O(k |G/F|), about 1 % of the shift (Theodorsen's
  C(k); see the module notes); the run's time step is not: at 8 steps per period BDF2 sees a
  harmonic motion's rate as ``omega D(2 pi / 8)``, ``Re D - 1 = 16 %`` (the discrete transfer
  function of docs/unsteady.md), so the plunge of the MRP that the transfer removes is 16 %
  stronger in the run than in the formula; 4 inner iterations per step add a lag (measured
  total 19 % by LRM and Fourier; the single point method, 27 %, is not held to it).
- Control (no transfer): the pivot run's own values differ from the MRP's by more than the
  tolerances.

Case: SLE tiny level, BSL, M 0.1743, alpha0 0 (the committed steady start), pitch 2 deg,
k 0.05, 2 periods of 8 steps, 4 inner iterations; about 20 s of CPU per run.
"""
from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from saccon_fdm.oscillation.run import OscillationSettings, run_oscillation
from saccon_fdm.oscillation.tables import cfd_points
from saccon_fdm.rans.case import C_REF, MRP

START = Path(__file__).resolve().parents[1] / "data" / "unsteady" / "saccon_tiny_sle_a0_steady.npz"
DX = 0.15 * C_REF


def _run(root, pivot_x):
    out = root / ("mrp" if pivot_x is None else "forward")
    out.mkdir()
    shutil.copy(START, out / "steady_restart.npz")
    s = OscillationSettings(mode="pitch", alpha0_deg=0.0, amplitude_deg=2.0, k=0.05, mach=0.1743, level="tiny",
                            periods=2, steps_per_period=8, inner_iterations=4, pivot_x=pivot_x)
    return run_oscillation(s, out)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    root = tmp_path_factory.mktemp("pivot")
    return _run(root, None), _run(root, MRP[0] - DX)


def test_derivatives_moved_to_the_mrp_agree_with_the_run_about_it(runs):
    mrp, fwd = runs
    assert "about_mrp" not in mrp and fwd["about_mrp"]["dx_from_pivot"] == pytest.approx(DX)
    moved = fwd["about_mrp"]
    for method in ("lrm", "fourier"):
        shift_l = 2 * DX / C_REF * mrp["CLa_bar"]["fourier"]
        d_cl = moved["CLq_bar"][method] - mrp["CLq_bar"][method]
        assert abs(d_cl) <= 0.3 * abs(shift_l), (method, d_cl, shift_l)
        own = fwd["Cmq_bar"][method] - mrp["Cmq_bar"][method]
        d_cm = moved["Cmq_bar"][method] - mrp["Cmq_bar"][method]
        assert abs(d_cm) <= 0.05 * abs(own), (method, d_cm, own)
        # the control: without the transfer both are off by more than the tolerances
        assert abs(fwd["CLq_bar"][method] - mrp["CLq_bar"][method]) > 0.3 * abs(shift_l)
        assert abs(own) > 0.5
    assert moved["Cma_bar"]["fourier"] == pytest.approx(mrp["Cma_bar"]["fourier"], abs=0.05 * abs(
        fwd["Cma_bar"]["fourier"] - mrp["Cma_bar"]["fourier"]))


def test_derivatives_build_takes_the_moved_values_with_provenance(runs):
    _, fwd = runs
    pts = cfd_points({"forward": fwd}, "fourier")
    p = pts["Cm_q"][0]
    assert p["value"] == fwd["about_mrp"]["Cmq_bar"]["fourier"]
    assert p["pivot_x"] == pytest.approx(MRP[0] - DX) and "quasi-steady" in p["rate_centre"]
