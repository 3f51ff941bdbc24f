"""JSBSim initialised with its effectors on their stops gives the same derivatives whatever came before.

Guards the intermittent failure of the pull-up's JSBSim check ("derivative of q at node 28:
relative error 208"): the plan's thrust-vector pitch angle sits on its +15 deg bound, 4.9e-13 rad
above the stop that the aircraft file states to 12 digits; JSBSim's ``FGKinemat::Run`` (1.3.x),
given a current position above its last setting and an input below it, reads its settings one
past the end of the vector and moved the nozzle to 1 deg, depending on what the process had
allocated before.  :class:`~saccon_fdm.dynamics.jsbsim_bridge.ComparisonFDM` writes the positions
clipped to the travel that JSBSim reads (:func:`~saccon_fdm.dynamics.jsbsim_bridge.kinematic_travel`).

Reference: the same state evaluated in a fresh ``FGFDMExec``; tolerance: derivatives equal to
1e-12 relative (JSBSim's initial-condition conversions start from the previous attitude: 6e-14
measured; the failure was O(1)), and the effector position equal to the aircraft file's stop to
1e-15.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from saccon_fdm.dynamics.eom import flight_state
from saccon_fdm.dynamics.jsbsim_bridge import ComparisonFDM, kinematic_travel

_STATE = flight_state(80.0, math.radians(4.0), rates=(0.0, math.radians(3.0), 0.0))


def _on_stops(limits):
    """Controls with one effector on (and 1e-9 beyond, as IPOPT leaves it) its upper stop."""
    tv, yaw, ail = (math.radians(v) for v in (limits.tv_pitch_deg, limits.tv_yaw_deg, limits.aileron_deg))
    return [(tv, 0.0, 0.0, 0.9), (tv + 1e-9, 0.0, 0.0, 1.0), (0.0, ail, 0.0, 0.5), (0.0, ail + 1e-9, 0.0, 0.5),
            (0.0, 0.0, yaw, 0.5), (0.0, 0.0, yaw + 1e-9, 0.5)]


def _histories(limits):
    """Controls evaluated before the one under test: none, interior, the opposite stops, the same stops."""
    inner = [(0.05, 0.02, -0.03, 0.4), (-0.1, -0.05, 0.08, 0.7)]
    lower = [tuple(-c if i < 3 else c for i, c in enumerate(u)) for u in _on_stops(limits)]
    return [[], inner, lower, _on_stops(limits) * 3, (inner + lower) * 4]


@pytest.mark.parametrize("k", range(6))
def test_derivatives_on_a_stop_do_not_depend_on_what_came_before(aircraft, jsbsim_root, k):
    u = _on_stops(aircraft.limits)[k]
    travel = kinematic_travel(jsbsim_root)
    stops = (travel["propulsion/engine[0]/pitch-angle-rad"][1], math.radians(travel["fcs/aileron-pos-deg"][1]),
             travel["propulsion/engine[0]/yaw-angle-rad"][1])
    expected = np.array([min(c, s) if c > 0 else 0.0 for c, s in zip(u[:3], stops)])
    reference = None
    for history in _histories(aircraft.limits):
        cmp = ComparisonFDM(jsbsim_root, aircraft.limits, h_ref=305.0)
        for before in history:
            cmp.set_state(_STATE, before)
        cmp.set_state(_STATE, u)
        np.testing.assert_allclose(cmp.effectors(aircraft.thrust_max)[:3], expected, rtol=0.0, atol=1e-15)
        f = cmp.derivatives()
        if reference is None:
            reference = f
        np.testing.assert_allclose(f, reference, rtol=1e-12, atol=1e-12)


def test_kinematic_travel_reads_the_exported_stops(aircraft, jsbsim_root):
    """The travel is the aircraft file's, to the 12 digits it is written with."""
    travel = kinematic_travel(jsbsim_root)
    assert set(travel) == {"propulsion/engine[0]/pitch-angle-rad", "propulsion/engine[0]/yaw-angle-rad",
                           "fcs/aileron-pos-deg"}
    lo, hi = travel["propulsion/engine[0]/pitch-angle-rad"]
    assert lo == -hi and hi == pytest.approx(math.radians(aircraft.limits.tv_pitch_deg), rel=1e-11)
    assert travel["fcs/aileron-pos-deg"] == (-aircraft.limits.aileron_deg, aircraft.limits.aileron_deg)
