"""Typed, frozen parameters of the SACCON reconstruction.

The published numbers (SACCON thesis Sec. 4.1; the geometry table of docs/conventions.md) are
the defaults of :class:`PlanformParameters` and are reproduced exactly.  Everything else is an assumption of
this reconstruction and has a
field here: the spanwise thickness law, the washout law and its twist axis, the leading-edge
laws of the SLE and RLE models, the thickness form and the ailerons.
:func:`saccon_fdm.geometry.assumptions.list_assumptions` lists them (the table in docs/conventions.md).

All lengths [m], angles [rad] unless a name ends in ``_deg``.  Spanwise positions given as
``eta = y / (b/2)`` [-].
"""

from __future__ import annotations

from dataclasses import dataclass, field

from cfd.fields import SettingsError, check_fields, setting

__all__ = [
    "PlanformParameters",
    "SectionParameters",
    "LeadingEdgeParameters",
    "AileronParameters",
    "SacconParameters",
    "LEADING_EDGES",
]

LEADING_EDGES = ("sle", "rle")
"""The two leading-edge configurations of the SACCON model."""


def _check_range(owner: str, name: str, value: float, lo: float, hi: float) -> None:
    """A range that depends on another field (the declared ranges are checked by ``check_fields``)."""
    if not (isinstance(value, (int, float)) and lo <= value <= hi):
        raise ValueError(f"{owner}.{name} = {value!r}: must lie in [{lo}, {hi}]")


def _check_breakpoints(owner: str, name_eta: str, eta: tuple, name_val: str, val: tuple, lo: float, hi: float) -> None:
    if len(eta) < 2 or len(eta) != len(val):
        raise ValueError(
            f"{owner}.{name_eta}/{name_val}: need two or more breakpoints of equal length, got {len(eta)} and "
            f"{len(val)}"
        )
    if abs(eta[0]) > 1e-12 or abs(eta[-1] - 1.0) > 1e-12 or any(b <= a for a, b in zip(eta, eta[1:])):
        raise ValueError(f"{owner}.{name_eta} = {eta!r}: must increase strictly from 0 to 1")
    for v in val:
        _check_range(owner, name_val, v, lo, hi)


@dataclass(frozen=True)
class PlanformParameters:
    """The lambda planform: published numbers and the trailing-edge reconstruction.

    Parameters
    ----------
    le_sweep_deg : float
        Leading-edge sweep [deg] (published: 53).
    root_chord : float
        Centre-line chord [m] (published: 1.0607).
    span : float
        Tip-to-tip span b [m] (published: 1.5375).
    te_sweep_inboard_deg : float
        Trailing-edge sweep inboard of the kink [deg], negative = swept forward (assumed: -30).
    te_sweep_outboard_deg : float
        Trailing-edge sweep outboard of the kink [deg] (assumed: +30).
    y_kink : float
        Spanwise station of the trailing-edge kink [m] (reconstruction: 0.290).
    """

    le_sweep_deg: float = setting(53.0, lo=0.0, hi=80.0)
    root_chord: float = setting(1.0607, lo=0.0, lo_open=True)
    span: float = setting(1.5375, lo=0.0, lo_open=True)
    te_sweep_inboard_deg: float = setting(-30.0, lo=-80.0, hi=80.0)
    te_sweep_outboard_deg: float = setting(30.0, lo=-80.0, hi=80.0)
    y_kink: float = setting(0.290, lo=0.0, lo_open=True)

    def __post_init__(self) -> None:
        check_fields(self, "PlanformParameters")
        if self.y_kink >= 0.5 * self.span:
            raise SettingsError(f"PlanformParameters.y_kink = {self.y_kink!r}: must be < span/2 = {0.5 * self.span}")


@dataclass(frozen=True)
class SectionParameters:
    """Thickness and twist laws of the sections.

    Parameters
    ----------
    thickness_eta : tuple of float
        Breakpoints eta of the piecewise-linear thickness law [-], 0 ... 1.
    thickness_ratio : tuple of float
        t/c at the breakpoints [-] (assumed: 12 % root, 10 % at the kink, 8 % at the tip).
    washout_deg : float
        Twist decrease from root to tip [deg] (published: 5), linear in eta.
    root_twist_deg : float
        Geometric incidence of the root section [deg] (assumed: 0).
    twist_axis_chord_fraction : float
        Chord fraction of the spanwise twist axis [-] (assumed: 0, the leading edge, so the
        leading edge stays in the plane z = 0).  Twist is applied as a shear: each section is
        displaced vertically along its twisted chord line and its thickness stays vertical, so
        the planform projection is exact (a rigid rotation would shorten the projected chord by
        1 - cos(5 deg) = 0.4 % at the tip).
    close_trailing_edge : bool
        Sharp trailing edge (the 64A010's 0.021 % c trailing-edge thickness ramped out).
    """

    thickness_eta: tuple = (0.0, 0.290 / 0.76875, 1.0)
    thickness_ratio: tuple = (0.12, 0.10, 0.08)
    washout_deg: float = setting(5.0, lo=-15.0, hi=15.0)
    root_twist_deg: float = setting(0.0, lo=-15.0, hi=15.0)
    twist_axis_chord_fraction: float = setting(0.0, lo=0.0, hi=1.0)
    close_trailing_edge: bool = True

    def __post_init__(self) -> None:
        _check_breakpoints(
            "SectionParameters",
            "thickness_eta",
            self.thickness_eta,
            "thickness_ratio",
            self.thickness_ratio,
            0.01,
            0.25,
        )
        check_fields(self, "SectionParameters")


@dataclass(frozen=True)
class LeadingEdgeParameters:
    """Leading-edge law: where the edge is round, and the shape of the sharp edge.

    The roundness r(eta) in [0, 1] mixes the round 64A nose (r = 1) and the sharp nose
    (r = 0); it rises from 0 to 1 with a smoothstep over ``blend_width`` starting at
    ``round_eta_start`` and falls back to 0 likewise ending at ``round_eta_end``.

    Parameters
    ----------
    name : str
        "sle" or "rle".
    round_eta_start, round_eta_end : float
        Spanwise interval of the round edge [-]; equal values: sharp throughout (SLE).
        (Assumed RLE: round from eta = 0.25 to the tip; sharp inboard near the apex.)
    blend_width : float
        Width in eta of each sharp-round transition [-].
    nose_length : float
        Chord fraction where the sharp nose joins the 64A section [-] (assumed 0.10).
    wedge_half_angle_root_deg, wedge_half_angle_tip_deg : float
        Half-angle of the sharp edge at root and tip, linear in eta [deg] (assumed 15 and 10:
        the "varying leading-edge thickness" of the SLE).
    """

    name: str = setting("sle", choices=LEADING_EDGES)
    round_eta_start: float = setting(0.0, lo=0.0, hi=1.0)
    round_eta_end: float = setting(0.0, lo=0.0, hi=1.0)
    blend_width: float = setting(0.1, lo=1e-3, hi=1.0)
    nose_length: float = setting(0.10, lo=0.02, hi=0.35)
    wedge_half_angle_root_deg: float = setting(15.0, lo=1.0, hi=30.0)
    wedge_half_angle_tip_deg: float = setting(10.0, lo=1.0, hi=30.0)

    def __post_init__(self) -> None:
        check_fields(self, "LeadingEdgeParameters")
        _check_range("LeadingEdgeParameters", "round_eta_end", self.round_eta_end, self.round_eta_start, 1.0)

    @classmethod
    def sle(cls) -> "LeadingEdgeParameters":
        """The sharp leading edge: sharp throughout, wedge angle varying along the span."""
        return cls(name="sle", round_eta_start=0.0, round_eta_end=0.0)

    @classmethod
    def rle(cls) -> "LeadingEdgeParameters":
        """The (mainly) round leading edge: sharp near the apex, round from eta 0.25 outboard."""
        return cls(name="rle", round_eta_start=0.25, round_eta_end=1.0)


@dataclass(frozen=True)
class AileronParameters:
    """Plain trailing-edge flaps used as ailerons (thesis Sec. 5.1).

    Parameters
    ----------
    chord_fraction : float
        Flap chord over local chord [-] (thesis: 20 %); the hinge line is at 1 - chord_fraction.
    eta_inboard, eta_outboard : float
        Spanwise extent of each flap [-] (assumed 0.05 ... 0.95: "almost the whole trailing edge").
    transition_width : float
        Width in eta over which a surface deflection fades to zero beyond each flap end [-], so
        the deformed surface stays closed (the thesis deforms the surface the same way).
    """

    chord_fraction: float = setting(0.20, lo=0.01, hi=0.6)
    eta_inboard: float = setting(0.05, lo=0.0, hi=1.0)
    eta_outboard: float = setting(0.95, lo=0.0, hi=1.0)
    transition_width: float = setting(0.02, lo=1e-4, hi=0.2)

    def __post_init__(self) -> None:
        check_fields(self, "AileronParameters")
        _check_range("AileronParameters", "eta_outboard", self.eta_outboard, self.eta_inboard, 1.0)

    @property
    def hinge_fraction(self) -> float:
        """Chord fraction of the hinge line [-]."""
        return 1.0 - self.chord_fraction


@dataclass(frozen=True)
class SacconParameters:
    """All parameters of the SACCON surface.

    Use :meth:`sle` or :meth:`rle` for the two published configurations.
    """

    planform: PlanformParameters = field(default_factory=PlanformParameters)
    sections: SectionParameters = field(default_factory=SectionParameters)
    leading_edge: LeadingEdgeParameters = field(default_factory=LeadingEdgeParameters.sle)
    ailerons: AileronParameters = field(default_factory=AileronParameters)

    def __post_init__(self) -> None:
        for name, cls in (("planform", PlanformParameters), ("sections", SectionParameters),
                          ("leading_edge", LeadingEdgeParameters), ("ailerons", AileronParameters)):
            if not isinstance(getattr(self, name), cls):
                raise TypeError(
                    f"SacconParameters.{name}: expected {cls.__name__}, got {type(getattr(self, name)).__name__}"
                )

    @classmethod
    def sle(cls) -> "SacconParameters":
        """The SLE model (sharp leading edge)."""
        return cls(leading_edge=LeadingEdgeParameters.sle())

    @classmethod
    def rle(cls) -> "SacconParameters":
        """The RLE model (mainly round leading edge)."""
        return cls(leading_edge=LeadingEdgeParameters.rle())

    @classmethod
    def from_name(cls, name: str) -> "SacconParameters":
        """Build the configuration named "sle" or "rle"."""
        key = str(name).lower()
        if key not in LEADING_EDGES:
            raise ValueError(f"leading edge = {name!r}: must be one of {list(LEADING_EDGES)}")
        return cls.sle() if key == "sle" else cls.rle()
