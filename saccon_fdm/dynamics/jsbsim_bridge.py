"""Put a 12-state of :mod:`saccon_fdm.dynamics.eom` into JSBSim and read its derivatives back.

JSBSim integrates on a rotating, ellipsoidal (WGS84) Earth with J2 gravity.  Our equations use a
flat, non-rotating earth and constant g, so comparisons load a *comparison planet*: a sphere of
the WGS84 equatorial radius R, no rotation, J2 = 0 and GM = g R_h^2 with R_h = R + h_ref, so
that JSBSim's gravity equals ``g`` at the reference altitude (relative change over +-300 m:
1e-4).  Positions map as x = (R + h_ref) latitude, y = (R + h_ref) longitude (starting on the
equator, so the local frames agree to the transport rate V / R ~ 1e-5 rad/s).

Effectors: the command properties take the control values and the FCS kinematic outputs are set
to the same values, so JSBSim's rate limits do not move them at ``run_ic()``; the turbine starts
at the commanded thrust.  The kinematic outputs are written clipped to their travel as JSBSim
reads it from the aircraft file (:func:`kinematic_travel`): a plan sits on its effector bounds
(and IPOPT within its tolerance beyond them), the file writes the stops to 12 digits (15 deg:
0.261799387799 rad, 4.9e-13 below ``radians(15)``), and JSBSim's ``FGKinemat::Run`` (1.3.x),
given an output above its last setting and an input below it, indexes its settings one past
the end: it reads memory outside the vector and moves the effector by whatever it finds there
(measured: the thrust-vector pitch angle at 1 deg instead of 15 deg, depending on what the
process had allocated before).  Units: JSBSim's feet and pounds are converted with
:data:`saccon_fdm.sim.jsbsim_session.FT` only here and in that module.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from lxml import etree

from saccon_fdm.conventions.atmosphere import G0
from saccon_fdm.sim.jsbsim_session import FT, LBF, captured_stdout, new_fdm

__all__ = ["PLANET_FILE", "R_EARTH", "write_planet", "kinematic_travel", "ComparisonFDM"]

PLANET_FILE = "comparison_planet.xml"
R_EARTH = 6378137.0
"""WGS84 equatorial radius [m]."""

_TV = ("propulsion/engine[0]/pitch-angle-rad", "propulsion/engine[0]/yaw-angle-rad", "fcs/aileron-pos-deg")


def write_planet(root, gravity: float = G0, h_ref: float = 305.0) -> Path:
    """Write the comparison planet (see the module docstring) into the JSBSim root."""
    gm = gravity * (R_EARTH + h_ref) ** 2
    path = Path(root) / PLANET_FILE
    path.write_text(
        '<?xml version="1.0"?>\n<planet name="saccon-comparison">\n'
        f'  <radius unit="M"> {R_EARTH!r} </radius>\n'
        '  <rotation_rate unit="RAD/SEC"> 0.0 </rotation_rate>\n'
        f'  <GM unit="M3/SEC2"> {gm!r} </GM>\n  <J2> 0.0 </J2>\n</planet>\n')
    return path


def kinematic_travel(root, aircraft: str = "SACCON") -> dict:
    """The travel of every FCS ``kinematic`` of the aircraft file, as JSBSim parses it.

    Parameters
    ----------
    root : path
        JSBSim root holding ``aircraft/<aircraft>/<aircraft>.xml``.
    aircraft : str
        Aircraft name.

    Returns
    -------
    dict
        Property that JSBSim reads back as the kinematic's current position (its first
        ``<output>``, else its name) -> (first setting, last setting) [the property's unit].
    """
    tree = etree.parse(str(Path(root) / "aircraft" / aircraft / f"{aircraft}.xml"))
    travel = {}
    for k in tree.iter("kinematic"):
        positions = [float(p.text) for p in k.iterfind("traverse/setting/position")]
        outputs = k.findall("output")
        travel[(outputs[0].text if outputs else k.get("name")).strip()] = (positions[0], positions[-1])
    return travel


class ComparisonFDM:
    """JSBSim on the root's SACCON with the comparison planet, in the 12-state language.

    Parameters
    ----------
    root : path
        JSBSim root holding ``aircraft/SACCON`` and :data:`PLANET_FILE` (:func:`write_planet`).
    limits : ControlLimits
        The exported aircraft's effector limits (command normalisation).
    h_ref : float
        Reference altitude of the planet and the position mapping [m].
    dt : float
        JSBSim time step [s].
    """

    def __init__(self, root, limits, h_ref: float = 305.0, dt: float = 1.0 / 120.0):
        self.fdm = new_fdm(root)
        with captured_stdout():
            if not self.fdm.load_planet(str(Path(root) / PLANET_FILE), False):
                raise RuntimeError(f"JSBSim could not load {Path(root) / PLANET_FILE}")
            self.fdm["simulation/gravity-model"] = 0
        self.fdm.set_dt(dt)
        self.limits = limits
        self.travel = kinematic_travel(root)
        self.radius = R_EARTH + h_ref
        self.dt = dt

    def command(self, controls) -> None:
        """Set the command properties for controls (eta_theta, delta_ail, eta_psi, eta_T)."""
        fdm, lim = self.fdm, self.limits
        eta_th, d_ail, eta_ps, eta_t = (float(c) for c in controls)
        fdm["fcs/tv-pitch-cmd-norm"] = eta_th / math.radians(lim.tv_pitch_deg)
        fdm["fcs/tv-yaw-cmd-norm"] = eta_ps / math.radians(lim.tv_yaw_deg)
        fdm["fcs/aileron-cmd-norm"] = d_ail / math.radians(lim.aileron_deg)
        fdm["fcs/throttle-cmd-norm[0]"] = eta_t

    def set_state(self, state, controls) -> None:
        """Initialise at a 12-state (SI, z down) with the effectors at ``controls``."""
        fdm = self.fdm
        x, y, z, V, alpha, beta, p, q, r, phi, theta, psi = (float(s) for s in state)
        fdm["ic/lat-gc-rad"] = x / self.radius
        fdm["ic/long-gc-rad"] = y / self.radius
        fdm["ic/h-sl-ft"] = -z / FT
        fdm["ic/vt-fps"] = V / FT
        fdm["ic/alpha-rad"] = alpha
        fdm["ic/beta-rad"] = beta
        fdm["ic/phi-rad"] = phi
        fdm["ic/theta-rad"] = theta
        fdm["ic/psi-true-rad"] = psi
        fdm["ic/p-rad_sec"], fdm["ic/q-rad_sec"], fdm["ic/r-rad_sec"] = p, q, r
        fdm["propulsion/set-running"] = -1
        self.command(controls)
        eta_th, d_ail, eta_ps, _ = (float(c) for c in controls)
        for prop, value in zip(_TV, (eta_th, eta_ps, math.degrees(d_ail))):
            lo, hi = self.travel[prop]
            fdm[prop] = min(max(value, lo), hi)
        fdm.run_ic()

    def step(self) -> None:
        """One JSBSim time step."""
        self.fdm.run()

    @property
    def time(self) -> float:
        """JSBSim's simulation time [s]."""
        return self.fdm.get_sim_time()

    def state(self) -> np.ndarray:
        """The current 12-state (SI, z down), shape (12,)."""
        fdm = self.fdm
        return np.array([
            fdm["position/lat-gc-rad"] * self.radius, fdm["position/long-gc-rad"] * self.radius,
            -fdm["position/h-sl-ft"] * FT, fdm["velocities/vt-fps"] * FT, fdm["aero/alpha-rad"], fdm["aero/beta-rad"],
            fdm["velocities/p-rad_sec"], fdm["velocities/q-rad_sec"], fdm["velocities/r-rad_sec"],
            fdm["attitude/phi-rad"], fdm["attitude/theta-rad"], fdm["attitude/psi-rad"],
        ])

    def effectors(self, thrust_max: float) -> np.ndarray:
        """What JSBSim flies: (eta_theta [rad], delta_ail [rad], eta_psi [rad], thrust / thrust_max)."""
        fdm = self.fdm
        return np.array([fdm["propulsion/engine[0]/pitch-angle-rad"], math.radians(fdm["fcs/aileron-pos-deg"]),
                         fdm["propulsion/engine[0]/yaw-angle-rad"],
                         fdm["propulsion/engine[0]/thrust-lbs"] * LBF / thrust_max])

    def derivatives(self) -> np.ndarray:
        """JSBSim's derivatives of the 12 states at its current state, shape (12,) (SI).

        Position rates from the NED velocity; V' = (u u' + v v' + w w') / V from the body
        accelerations; alpha', beta' are ``aero/alphadot-rad_sec`` / ``aero/betadot-rad_sec``;
        p', q', r' and the Euler rates are JSBSim's own.
        """
        fdm = self.fdm
        u, v, w = fdm["velocities/u-fps"], fdm["velocities/v-fps"], fdm["velocities/w-fps"]
        ud, vd, wd = (
            fdm["accelerations/udot-ft_sec2"],
            fdm["accelerations/vdot-ft_sec2"],
            fdm["accelerations/wdot-ft_sec2"],
        )
        vt = math.sqrt(u * u + v * v + w * w)
        return np.array([
            fdm["velocities/v-north-fps"] * FT, fdm["velocities/v-east-fps"] * FT, fdm["velocities/v-down-fps"] * FT,
            (u * ud + v * vd + w * wd) / vt * FT, fdm["aero/alphadot-rad_sec"], fdm["aero/betadot-rad_sec"],
            fdm["accelerations/pdot-rad_sec2"], fdm["accelerations/qdot-rad_sec2"], fdm["accelerations/rdot-rad_sec2"],
            fdm["velocities/phidot-rad_sec"], fdm["velocities/thetadot-rad_sec"], fdm["velocities/psidot-rad_sec"],
        ])
