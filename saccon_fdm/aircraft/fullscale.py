"""The full-scale aircraft (SACCON thesis Table 5.1, made consistent with the geometry).

The model is scaled geometrically by 13 / 1.5375 (13 m span): S = 55.05 m2, c_ref = 4.05 m.
Table 5.1's chord 5.01 m, aspect ratio 2.6 and "CG 2.00 m" do not fit the model geometry and are
not used.  Mass 2000 kg; Ix 8015, Iy 6565, Iz 8937 kg m2, Ixz 0 (YB-49 values divided by the mass
factor, thesis Sec. 5.1); maximum thrust 0.71 m g; thrust applied 1.0 m (model scale) aft of the
apex on the centre line and vectored in pitch and yaw within +-15 deg; ailerons +-15 deg.
Positions are given at model scale (distance aft of the apex [m]) and scaled here.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from cfd.fields import SettingsError, check_fields, setting

from saccon_fdm.conventions.atmosphere import G0
from saccon_fdm.conventions.reference import FULL_SCALE, MODEL_SCALE, SCALE_FACTOR, ReferenceGeometry

__all__ = ["ControlLimits", "Controls", "FullScaleAircraft"]

_ROOT_CHORD_MODEL = 1.0607
"""Model-scale root chord [m]: the CG and the thrust point lie within 1.25 of it aft of the apex."""


@dataclass(frozen=True)
class ControlLimits:
    """Deflection and rate limits of the effectors.

    Attributes
    ----------
    tv_pitch_deg, tv_yaw_deg, aileron_deg : float
        Symmetric deflection limits [deg] (thesis Sec. 5.1: +-15 deg).
    tv_rate_deg_s, aileron_rate_deg_s : float
        Actuator rate limits [deg/s] (assumed; the thesis gives none).
    """

    tv_pitch_deg: float = setting(15.0, lo=0.0, lo_open=True)
    tv_yaw_deg: float = setting(15.0, lo=0.0, lo_open=True)
    aileron_deg: float = setting(15.0, lo=0.0, lo_open=True)
    tv_rate_deg_s: float = setting(60.0, lo=0.0, lo_open=True)
    aileron_rate_deg_s: float = setting(80.0, lo=0.0, lo_open=True)

    def __post_init__(self) -> None:
        check_fields(self, "ControlLimits")


@dataclass(frozen=True)
class Controls:
    """Effector settings.

    Attributes
    ----------
    throttle : float
        eta_T in [0, 1]; thrust = throttle * T_max.
    tv_pitch : float
        Thrust-vector pitch angle eta_theta [rad]; positive tilts the thrust line up (JSBSim
        ``propulsion/engine[0]/pitch-angle-rad``), which pitches the nose down for the aft nozzle.
    tv_yaw : float
        Thrust-vector yaw angle eta_psi [rad]; positive points the thrust to starboard.
    aileron : float
        Antisymmetric aileron deflection [rad]; positive gives positive Cl (starboard wing down).
    """

    throttle: float = 0.0
    tv_pitch: float = 0.0
    tv_yaw: float = 0.0
    aileron: float = 0.0


@dataclass(frozen=True)
class FullScaleAircraft:
    """The full-scale SACCON flight-dynamics model parameters.

    Attributes
    ----------
    mass : float
        [kg].
    inertia : tuple of float
        (Ix, Iy, Iz, Ixz) about the CG in body axes [kg m2]; Ixz = integral of x z dm.
    thrust_weight_ratio : float
        T_max / (m g) [-].
    cg_x_model : float
        CG distance aft of the apex at model scale [m] (default 0.55; 0.40 and 0.50 also used).
    thrust_x_model : float
        Thrust application point aft of the apex at model scale [m].
    limits : ControlLimits
    reference : ReferenceGeometry
        Full-scale reference geometry (the model's scaled by :data:`SCALE_FACTOR`).
    """

    mass: float = setting(2000.0, lo=0.0, lo_open=True, doc="[kg]")
    inertia: tuple = (8015.0, 6565.0, 8937.0, 0.0)
    thrust_weight_ratio: float = setting(0.71, lo=0.0, hi=5.0, lo_open=True, hi_open=True)
    cg_x_model: float = setting(0.55, lo=0.0, hi=1.25 * _ROOT_CHORD_MODEL, doc="aft of the apex, model scale [m]")
    thrust_x_model: float = setting(1.0, lo=0.0, hi=1.25 * _ROOT_CHORD_MODEL, doc="aft of the apex, model scale [m]")
    limits: ControlLimits = field(default_factory=ControlLimits)
    reference: ReferenceGeometry = FULL_SCALE

    def __post_init__(self) -> None:
        check_fields(self, "FullScaleAircraft")
        if len(self.inertia) != 4 or not all(i > 0 for i in self.inertia[:3]):
            raise SettingsError(f"FullScaleAircraft.inertia = {self.inertia!r}: need (Ix, Iy, Iz, Ixz) with Ix, Iy, Iz > 0")

    @property
    def scale(self) -> float:
        """Model-to-full-scale length factor [-]."""
        return self.reference.span / MODEL_SCALE.span

    @property
    def weight(self) -> float:
        """[N]."""
        return self.mass * G0

    @property
    def thrust_max(self) -> float:
        """Maximum thrust [N] (0.71 m g = 13.9 kN by default)."""
        return self.thrust_weight_ratio * self.weight

    @property
    def cg_x(self) -> float:
        """CG aft of the apex at full scale [m]."""
        return self.cg_x_model * self.scale

    @property
    def mrp_x(self) -> float:
        """Moment reference point (AERORP) aft of the apex at full scale [m]."""
        return MODEL_SCALE.mrp_x * self.scale

    @property
    def thrust_x(self) -> float:
        """Thrust point aft of the apex at full scale [m]."""
        return self.thrust_x_model * self.scale

    @property
    def inertia_matrix(self) -> np.ndarray:
        """Inertia tensor about the CG in body axes, shape (3, 3) [kg m2] (Ixz = int x z dm)."""
        ix, iy, iz, ixz = self.inertia
        return np.array([[ix, 0.0, -ixz], [0.0, iy, 0.0], [-ixz, 0.0, iz]])

    def with_cg(self, cg_x_model: float) -> "FullScaleAircraft":
        """The same aircraft with another CG (model-scale distance aft of the apex [m])."""
        return replace(self, cg_x_model=float(cg_x_model))

    def check_controls(self, controls: Controls) -> None:
        """Raise ValueError naming the control that lies outside its limits."""
        lim = self.limits
        checks = [
            ("throttle", controls.throttle, 0.0, 1.0),
            ("tv_pitch_deg", np.degrees(controls.tv_pitch), -lim.tv_pitch_deg, lim.tv_pitch_deg),
            ("tv_yaw_deg", np.degrees(controls.tv_yaw), -lim.tv_yaw_deg, lim.tv_yaw_deg),
            ("aileron_deg", np.degrees(controls.aileron), -lim.aileron_deg, lim.aileron_deg),
        ]
        for name, value, lo, hi in checks:
            if not lo - 1e-9 <= value <= hi + 1e-9:
                raise ValueError(f"controls.{name} = {value:g}: allowed [{lo:g}, {hi:g}]")

    def summary(self) -> dict:
        """Key figures for reports."""
        ix, iy, iz, ixz = self.inertia
        return {
            "span_m": self.reference.span,
            "area_m2": self.reference.area,
            "c_ref_m": self.reference.chord,
            "mass_kg": self.mass,
            "Ix_kgm2": ix, "Iy_kgm2": iy, "Iz_kgm2": iz, "Ixz_kgm2": ixz,
            "thrust_max_N": self.thrust_max,
            "cg_x_m": self.cg_x, "cg_x_model_m": self.cg_x_model,
            "mrp_x_m": self.mrp_x, "thrust_x_m": self.thrust_x,
            "scale": SCALE_FACTOR,
        }
