"""From the full-scale manoeuvre to the CFD model: the similarity of a replay.

The planned manoeuvre flies the full-scale SACCON (the model scaled by
:data:`~saccon_fdm.conventions.reference.SCALE_FACTOR`, 13 m span); the CFD grid is the
wind-tunnel model in metres and its velocity unit is the free-stream speed, so its time
unit is ``1 m / V_inf``.  A replay keeps

- the Mach number of the initial state, ``M0 = V0 / a(h0)`` (the CFD free stream); the
  speed changes of the manoeuvre are changes of the relative speed ``V / V0`` (the CFD
  Mach number of an instant is ``M0 V / V0``, which differs from the flight Mach number
  ``V / a(h)`` by ``a(h0) / a(h)``: 0.2 % for 150 m of height change);
- the reduced rates ``p b / 2V``, ``q c / 2V``, ``r b / 2V`` and the reduced time ``t V / c``:
  lengths scale by ``lam = c_model / c_full`` and a full-scale time ``t`` [s] becomes the
  non-dimensional CFD time ``tau = lam V0 t / (1 m)``; displacements become
  ``lam x / (1 m)`` and velocities ``v / V0``; angles are unchanged and angular rates become
  ``omega / (lam V0)`` [rad per CFD time unit];
- the Reynolds number of the tables (the RANS tables hold it at the wind-tunnel value,
  ``Re_cref`` on c_ref = 0.479 m, not the full-scale flight value, which is about 8.5 V0/V_tunnel
  times larger).

References
----------
Ghoreyshi, thesis (SACCON: CFD tables and manoeuvre replay), App. B (non-dimensional time
of the replay input file) and Sec. 5.4; thesis Eq. 5.1 (reduced rates).
"""
from __future__ import annotations

from dataclasses import dataclass

from cfd.fields import check_fields, setting
from saccon_fdm.conventions.atmosphere import speed_of_sound
from saccon_fdm.conventions.reference import FULL_SCALE, MODEL_SCALE

__all__ = ["ModelScale"]


@dataclass(frozen=True)
class ModelScale:
    """The similarity of a replay (see the module docstring).

    Parameters
    ----------
    v0 : float
        Full-scale airspeed of the initial state [m/s].
    h0 : float
        Altitude of the initial state [m] (speed of sound of the ISA).
    reynolds : float
        Reynolds number on the model c_ref of the CFD (the tables') [-].
    length_ratio : float
        Model over full-scale length [-] (default c_model / c_full).
    """

    v0: float = setting(lo=1.0, hi=400.0, doc="full-scale airspeed of the initial state [m/s]")
    h0: float = setting(0.0, lo=-500.0, hi=11000.0, doc="altitude of the initial state [m]")
    reynolds: float = setting(1.6e6, lo=1e4, hi=1e9, doc="on the model c_ref")
    length_ratio: float = setting(MODEL_SCALE.chord / FULL_SCALE.chord, lo=1e-3, hi=1e3, doc="model over full scale")

    def __post_init__(self):
        check_fields(self, "ModelScale")

    @property
    def mach(self) -> float:
        """Mach number of the CFD free stream (the initial state's) [-]."""
        return self.v0 / float(speed_of_sound(self.h0))

    @property
    def time_unit_s(self) -> float:
        """Full-scale seconds per CFD time unit: ``1 / (lam V0)`` [s]."""
        return 1.0 / (self.length_ratio * self.v0)

    def cfd_time(self, t_s):
        """Non-dimensional CFD time of full-scale times ``t_s`` [s]."""
        return t_s / self.time_unit_s

    def full_time(self, tau):
        """Full-scale time [s] of non-dimensional CFD times ``tau``."""
        return tau * self.time_unit_s

    def cfd_length(self, x_m):
        """CFD length (model metres) of full-scale lengths ``x_m`` [m]."""
        return self.length_ratio * x_m

    def cfd_velocity(self, v_mps):
        """CFD velocity (units of the free stream) of full-scale velocities [m/s]."""
        return v_mps / self.v0

    def cfd_rate(self, omega_rad_s):
        """CFD angular rate [rad per CFD time unit] of full-scale rates [rad/s]."""
        return omega_rad_s * self.time_unit_s

    def as_dict(self) -> dict:
        """The similarity parameters and the derived figures (provenance)."""
        return {"v0_mps": self.v0, "h0_m": self.h0, "reynolds": self.reynolds, "length_ratio": self.length_ratio,
                "mach": self.mach, "time_unit_s": self.time_unit_s}
