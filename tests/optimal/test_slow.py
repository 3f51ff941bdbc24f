"""Longer checks (pytest -m slow): a 12-state rigid body and fine single-segment grids."""

import math

import numpy as np
import pytest

from saccon_fdm.optimal import LGLTranscription, problems, segment_errors
from saccon_fdm.optimal.bench import rigid_body_phase

pytestmark = pytest.mark.slow


def test_rigid_body_twelve_states_solves_and_meets_its_constraints():
    phase = rigid_body_phase()
    sol = LGLTranscription(8, 12).solve(phase)
    assert sol.status == "optimal"
    final = {"x": 100.0, "y": 50.0, "z": -20.0, "psi": math.pi / 2}
    for name in phase.state_names:
        assert sol.state(name)[-1] == pytest.approx(final.get(name, 0.0), abs=1e-6)
    rates = sol.states[:, 9:12]
    assert np.max(np.abs(rates)) <= 0.5 + 1e-6
    coarse = LGLTranscription(4, 10).solve(phase)
    # refinement lowers the error estimate (measured 4.9e-4 -> 2.4e-5)
    assert segment_errors(phase, sol).max() < 0.2 * segment_errors(phase, coarse).max()


@pytest.mark.parametrize("segments, nodes", [(1, 80), (16, 10)])
def test_brachistochrone_on_fine_grids(segments, nodes):
    ref = problems.brachistochrone_solution()
    sol = LGLTranscription(segments, nodes).solve(problems.brachistochrone())
    assert sol.status == "optimal" and abs(sol.tf - ref["tf"]) < 1e-10
    err = np.abs(sol.costates - ref["costates"](sol.time)).max(axis=1)
    # near t = 0 (v = 0) theta and lambda_v are weakly determined: in the first segment the
    # lambda_v error reaches 1.7e-5 (16 x 10), elsewhere it stays below 1e-8 (measured 2e-9)
    first = sol.grid.offsets[1] if sol.grid.num_segments > 1 else 1
    assert err[:first].max() < 1e-4 and err[first:].max() < 1e-6
