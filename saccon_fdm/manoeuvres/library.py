"""The manoeuvre library of thesis Ch. 6, by name.

Where the thesis gives a number it is used (SACCON thesis Sec. 6.1-6.5); the rest is stated here:

- ``trim``: 10 s of trimmed level flight at 80 m/s (known optimum: zero effector rates).
- ``pull-up`` (Sec. 6.2): +295 m in 15 s, alpha and beta within +-4 deg of trim, |q| <= 10 deg/s,
  level at the end (theta within 2 deg of trim, |p|, |q|, |r| <= 1 deg/s); minimum effort (the
  thesis fixes the 15 s).  Symmetric, in the vertical plane, as the thesis's ("negligible lateral
  activity"): ``lateral_weight`` penalises beta, p, r, phi and psi.  Without it the effort cost
  counts only the effector rates, lateral motion is free, and the plan banks to -31 deg, sideslips
  to the +-4 deg bounds and rolls at +-10 deg/s: the pitch authority is at its limit (the
  thrust-vector pitch angle reaches both +-15 deg stops and the throttle 1.0, in the symmetric plan
  too), so tilting the lift vector replaces some of the pitch-vector travel (33 % less effort,
  0.0147 against 0.0218).  The symmetric pull-up is feasible: no lateral bound binds, alpha stays
  within 2.3-4.6 deg (trim 3.7) and |q| <= 5.5 deg/s.
- ``immelmann`` (Sec. 6.3): heading 0 -> 180 deg, wings level at the end, |p|, |q|, |r| <= 10
  deg/s, minimum time.  An Euler-angle state cannot pass theta = 90 deg, so |theta| <= 75 deg: the
  plan is a climbing half turn with roll-out, not the thesis's half loop.  A true half loop needs
  an attitude state without the singularity (quaternions in the optimiser, the Euler angles as
  outputs; not implemented) and, at |q| <= 10 deg/s from 80 m/s, a loop radius of V / q = 460 m:
  about 900 m of height, which the low-fidelity SACCON (alpha limited to about 5 deg by the
  thrust-vector pitch authority, T/W = 0.71) cannot gain without stalling the manoeuvre's speed.
  Raising the cap towards 89 deg makes the Euler kinematics stiff (psi' ~ 1 / cos theta).
- ``turn-90`` (Sec. 6.4): heading 0 -> 90 deg inside 900 m x 900 m (0 <= x, y <= 900 m), alpha
  up to 20 deg, rates <= 20 deg/s, 65 <= V <= 75 m/s (start trimmed at 70 m/s), minimum time;
  sideslip within the thesis's -5 <= beta <= 8 deg (Sec. 6.4).  Without that bound the
  minimum-time plan skids between the +-14.5 deg envelope margins (11.5 s); with it the turn takes
  13.2 s (the polish on the linear tables, opt-in, does not converge on this one).
- ``lazy-eight-slow`` / ``-fast`` (Sec. 6.5): heading 0 -> 180 deg, back at the start altitude
  and wings level, with the lazy-eight shape as midpoint constraints (at tf / 2: heading 90 +- 5
  deg and at least 30 m above the start, so the turn climbs and then descends), |p|, |q|, |r| <=
  20 deg/s (slow) / 25 deg/s (fast), fixed time, minimum effort.  The thesis times (20 s / 15 s)
  are infeasible on the low-fidelity tables with the cruise CG: the shortest 180 deg reversal
  back at the start altitude takes 21.5 s (minimum time, refined grid) with or without the shape
  constraints and with the rate limits doubled; what limits it is the pitch authority: the
  thrust-vector pitch angle sits at its -15 deg limit and alpha cannot exceed about 5 deg (19 %
  static margin), so the turn rate is lift-limited; dropping the final-altitude condition makes
  20 s feasible (as a climbing turn, +800 m).  A CG nearer the neutral point does not trim at
  80 m/s (0.52 m: eta_theta at its bound).  The first solve is on the spec's 4 x 8 grid, where
  the shortest such turn takes 22.7 s (22 s: not converged), so the slow one flies 24 s and the
  fast one 23 s (the rate limits do not bind: they differ in time only).  Neither can hold |beta| <= 4 deg
  (infeasible at 23 s): the plans turn partly on sideslip (|beta| up to the 14.5 deg envelope
  margin).

The CG of every manoeuvre is ``"auto"``: where the aircraft trims without vectoring at the
manoeuvre's initial speed (80 m/s: 0.4899 m on the embedded low-fidelity tables; 70 m/s for
``turn-90``).  On those tables the moment about the neutral
point (0.583 m) is Cm_ac = +0.019 and the cruise lift coefficient is only 0.096, so a CG that
trims at 80 m/s has a static margin Cm_ac / CL of about 19 % c_ref; a CG nearer the neutral point
(as the thesis moved it, Sec. 6.4) needs a nose-down moment that the thrust vector cannot give at
cruise thrust (authority 0.018 T / T_max).  Edit ``cg`` per spec (a number, ``"auto"`` or
``"margin:F"``) for other tables.
"""

from __future__ import annotations

from saccon_fdm.manoeuvres.spec import ManoeuvreSpec

__all__ = ["LIBRARY", "get_spec", "names"]

_LEVEL_END = {"p_deg_s": (-1.0, 1.0), "q_deg_s": (-1.0, 1.0), "r_deg_s": (-1.0, 1.0)}

LIBRARY = {
    "trim": ManoeuvreSpec(
        name="trim",
        description="10 s of trimmed level flight at 80 m/s, 305 m (holds the trim)",
        reference="thesis Sec. 6.1, Table 6.1",
        duration_s=(10.0, 10.0),
        objective="min_effort",
        final_relative={"h_m": (0.0, 0.0), "V_mps": (0.0, 0.0)},
        segments=2,
        nodes_per_segment=6,
    ),
    "pull-up": ManoeuvreSpec(
        name="pull-up",
        description="slow pull-up: +295 m in 15 s, |alpha - alpha_trim|, |beta| < 4 deg, |q| <= 10 deg/s",
        reference="thesis Sec. 6.2, Figs. 6.3-6.4",
        duration_s=(15.0, 15.0),
        objective="min_effort",
        relative_bounds={"alpha_deg": (-4.0, 4.0), "beta_deg": (-4.0, 4.0)},
        bounds={"q_deg_s": (-10.0, 10.0), "p_deg_s": (-10.0, 10.0), "r_deg_s": (-10.0, 10.0)},
        final_relative={"h_m": (295.0, 295.0), "y_m": (-1.0, 1.0), "psi_deg": (-0.5, 0.5), "theta_deg": (-2.0, 2.0)},
        final={"phi_deg": (-0.5, 0.5), **_LEVEL_END},
        lateral_weight=1e-2,
    ),
    "immelmann": ManoeuvreSpec(
        name="immelmann",
        description="climbing half turn and roll-out: psi 0 -> 180 deg, rates <= 10 deg/s, minimum time",
        reference="thesis Sec. 6.3, Fig. 6.7",
        duration_s=(5.0, 60.0),
        objective="min_time",
        bounds={
            "p_deg_s": (-10.0, 10.0),
            "q_deg_s": (-10.0, 10.0),
            "r_deg_s": (-10.0, 10.0),
            "theta_deg": (-75.0, 75.0),
        },
        final={"psi_deg": (180.0, 180.0), "phi_deg": (-1.0, 1.0)},
        final_relative={"h_m": (0.0, 2000.0)},
    ),
    "turn-90": ManoeuvreSpec(
        name="turn-90",
        description="90 deg turn inside 900 m x 900 m, alpha <= 20 deg, rates <= 20 deg/s, V 65-75 m/s",
        reference="thesis Sec. 6.4, Figs. 6.10-6.11",
        speed_mps=70.0,
        duration_s=(5.0, 40.0),
        objective="min_time",
        bounds={
            "alpha_deg": (-5.0, 20.0),
            "p_deg_s": (-20.0, 20.0),
            "q_deg_s": (-20.0, 20.0),
            "r_deg_s": (-20.0, 20.0),
            "V_mps": (65.0, 75.0),
            "x_m": (0.0, 900.0),
            "y_m": (0.0, 900.0),
            "beta_deg": (-5.0, 8.0),
        },
        final={"psi_deg": (90.0, 90.0), "phi_deg": (-1.0, 1.0)},
        final_relative={"h_m": (-100.0, 150.0)},
    ),
    "lazy-eight-slow": ManoeuvreSpec(
        name="lazy-eight-slow",
        description="lazy eight: 180 deg climbing-then-descending turn in 24 s (thesis: 20 s, infeasible here), rates "
                    "<= 20 deg/s",
        reference="thesis Sec. 6.5, Figs. 6.16-6.17",
        duration_s=(24.0, 24.0),
        objective="min_effort",
        bounds={"p_deg_s": (-20.0, 20.0), "q_deg_s": (-20.0, 20.0), "r_deg_s": (-20.0, 20.0)},
        final={"psi_deg": (180.0, 180.0), "phi_deg": (-1.0, 1.0)},
        final_relative={"h_m": (0.0, 0.0)},
        midpoint={"psi_deg": (85.0, 95.0)},
        midpoint_relative={"h_m": (30.0, 2000.0)},
    ),
    "lazy-eight-fast": ManoeuvreSpec(
        name="lazy-eight-fast",
        description="lazy eight in 23 s (thesis: 15 s, infeasible here), rates <= 25 deg/s",
        reference="thesis Sec. 6.5, Fig. 6.17",
        duration_s=(23.0, 23.0),
        objective="min_effort",
        bounds={"p_deg_s": (-25.0, 25.0), "q_deg_s": (-25.0, 25.0), "r_deg_s": (-25.0, 25.0)},
        final={"psi_deg": (180.0, 180.0), "phi_deg": (-1.0, 1.0)},
        final_relative={"h_m": (0.0, 0.0)},
        midpoint={"psi_deg": (85.0, 95.0)},
        midpoint_relative={"h_m": (30.0, 2000.0)},
    ),
}
"""Library name -> spec."""


def names() -> list[str]:
    """The library's names in thesis order."""
    return list(LIBRARY)


def get_spec(name: str) -> ManoeuvreSpec:
    """The spec called ``name``; unknown names raise with the list of known ones."""
    if name not in LIBRARY:
        raise KeyError(f"manoeuvre {name!r} is not in the library; known: {names()}")
    return LIBRARY[name]
