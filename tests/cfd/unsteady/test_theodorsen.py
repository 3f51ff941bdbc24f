"""Pitching NACA 0012 (inviscid, M 0.1) against Theodorsen's theory; periodicity; temporal order.

Reference: T. Theodorsen, NACA Report 496 (1935).  Pitch about the quarter chord (a = -1/2),
alpha = A sin(omega t), k = omega c / (2 V):

    CL / alpha = pi (i k - k^2 / 2) / beta + CL_alpha C(k) (1 + i k),

C(k) = H1(k) / (H1(k) + i H0(k)) (Hankel functions of the second kind); the circulatory
part uses the lift slope CL_alpha of the same grid and scheme (steady solutions at +-1 deg,
which include the compressibility), the non-circulatory part Prandtl-Glauert's
1 / beta.  Tolerances (issue): first harmonic of CL (Fourier integral over the last period)
within 5 % in magnitude and 3 deg in phase; the last two periods differ by less than 1 % of
the CL amplitude.  Grid: the TMR 113x33 C-grid coarsened to 57x17, 32 steps per period,
BDF2.  Temporal order: see :func:`test_temporal_order` (RMS of the CL differences over
T/2 <= t <= T; measured 1.93 and 1.95; the single value CL(T/2) gives 1.97 and 1.77, CL(T)
1.95 and 2.03, CL(3T/4), where the differences are smallest, 1.12 and 1.39).  Theodorsen at
k = 0.5 fails the magnitude (xfail strict; docs/unsteady.md lists what was ruled out).
"""
import numpy as np
import pytest
from scipy.special import hankel2

from ._airfoil import airfoil_system, pitching, steady_state


def theodorsen(k):
    return hankel2(1, k) / (hankel2(1, k) + 1j * hankel2(0, k))


def lift_slope(mach):
    """dCL/dalpha [1/rad] of the coarse grid from steady solutions at +-1 deg."""
    cl = []
    for a in (-1.0, 1.0):
        g, s, ar = airfoil_system(mach, a)
        cl.append(steady_state(s, ar, iterations=80)[1].forces["CL"])
    return (cl[1] - cl[0]) / np.radians(2.0)


def first_harmonic(t, y, omega):
    """Complex amplitude (2/T) int y e^{-i omega t} dt over the samples of one period
    (trapezoidal over a closed period = the discrete Fourier coefficient).
    """
    return 2.0 * np.mean(y * np.exp(-1j * omega * t))


@pytest.mark.slow
@pytest.mark.parametrize("k,periods", [(0.1, 3), pytest.param(0.5, 4, marks=pytest.mark.xfail(
    strict=True, reason="57x17 grid: magnitude -10.3 % (-10.4 % with 64 steps per period, so not the time step), "
                        "phase -1.8 deg; docs/unsteady.md"))])
def test_theodorsen_pitch(k, periods):
    mach, n = 0.1, 32
    cla = lift_slope(mach)
    d, m = pitching(mach=mach, k=k, steps_per_period=n, inner_iterations=10, inner_residual_drop=1e-4,
                    inner_force_tolerance=1e-7, matrix_free=False)
    d.run(steps=periods * n)
    h = d.history_arrays()
    t, cl, th = h["time"], h["CL"], np.radians(h["theta_deg"])
    last = slice(-n, None)
    H = first_harmonic(t[last], cl[last], m.omega) / first_harmonic(t[last], th[last], m.omega)
    beta = np.sqrt(1 - mach ** 2)
    Href = np.pi * (1j * k - 0.5 * k * k) / beta + cla * theodorsen(k) * (1 + 1j * k)
    mag_err = abs(abs(H) / abs(Href) - 1.0)
    ph_err = np.degrees(np.angle(H / Href))
    amp = 0.5 * (cl[last].max() - cl[last].min())
    per = np.abs(cl[-n:] - cl[-2 * n:-n]).max() / amp
    print(f"k {k}: CLa {cla:.4f}, |H| {abs(H):.4f} ref {abs(Href):.4f} ({100 * mag_err:.2f} %), phase "
          f"{np.degrees(np.angle(H)):.2f} ref {np.degrees(np.angle(Href)):.2f} deg ({ph_err:.2f}), periodicity "
          f"{100 * per:.3f} %, inner {h['inner_iterations'].mean():.1f}")
    assert mag_err < 0.05
    assert abs(ph_err) < 3.0
    assert per < 0.01


@pytest.mark.slow
def test_temporal_order():
    """Observed temporal order of the CL history after the start-up half period.

    Pitching k = 0.5 (M 0.15, 1 deg about c/4) from the steady state with 12, 24, 48 and 96
    steps per period, each run to t = T, inner iterations Newton-Krylov to a drop of 1e-10
    (cap 30).  Error measure: the RMS of the CL differences of successive time steps at the
    coarsest run's sample times in T/2 <= t <= T (the start-up of the sine motion from rest,
    BDF1 first step, is half a period old).  Reference: BDF2 is second order; tolerance
    (issue): observed order >= 1.8 for both finer pairs.
    """
    hist = []
    for n in (12, 24, 48, 96):
        d, m = pitching(mach=0.15, k=0.5, steps_per_period=n, inner_iterations=30, inner_residual_drop=1e-10,
                        inner_force_tolerance=0.0, matrix_free=True)
        d.run(steps=n)
        cl = np.array([r["CL"] for r in d.records])
        hist.append(cl[n // 12 - 1::n // 12][5:])          # t = 6T/12 ... 12T/12
        print(n, "max drop", max(r["inner_drop"] for r in d.records), flush=True)
    e = np.array([np.sqrt(np.mean((b - a) ** 2)) for a, b in zip(hist[:-1], hist[1:])])
    p = np.log2(e[:-1] / e[1:])
    print(f"RMS differences {e}, observed orders {p}")
    assert np.all(p >= 1.8)
