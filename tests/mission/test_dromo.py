"""DROMO propagator (baretether.mission.dromo) against independent references.

Sources: Kepler's problem (exact period 2π√(a³/μ)); an independent Cowell integration with scipy's
DOP853 of the same perturbed problem (same acceleration function); the J2 secular rates of the
manual's eqs. 66–67 (first-order perturbation theory), at e = 0.04 and 1000 km apogee as in the
manual's Fig. 10; Gauss's energy equation dε/dt = a·v for the Lorentz force.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from baretether.config import mission_from_toml
from baretether.constants import EARTH_RADIUS_M, J2_EARTH, MU_EARTH_M3_S2
from baretether.environment.magnetic import synthesis_workspace
from baretether.environment.time import elements_of_states, elements_to_state
from baretether.mission import diagnostics as dg
from baretether.mission import dromo as dr
from baretether.mission import dromo_state as ds
from baretether.mission import perturbations as pt
from baretether.mission import status as st
from baretether.mission.context import MissionContext

MISSION = """
[satellite]
mass_kg = 500.0
[tether]
length_km = 3.0
width_cm = 2.0
thickness_um = 50.0
hollow_cathodes = 2
[orbit]
apogee_altitude_km = 1000.0
eccentricity = 0.04
final_altitude_km = 350.0
inclination_deg = 30.0
[epoch]
start = 2013-01-01T00:00:00Z
[models]
drag = false
j2 = true
"""


NO_STOP = dr.StopRules(False, 0.0, False, 1e30, 1e30, 0.0, 10.0)
"""No stop but the number of steps (no altitude, time or window limit; inclination free)."""


@pytest.fixture(scope="module")
def ctx() -> MissionContext:
    return MissionContext.build(mission_from_toml(MISSION), window_days=8.0)


def _run(ctx, r0, v0, sigma_span, *, step=0.1, lorentz=False, j2=False, save_every=1):
    """Fixed-step RK4 over exactly ``sigma_span`` of σ; rows saved every ``save_every`` steps."""
    p = ctx.params._replace(lorentz=lorentz, j2=j2)
    sigma, y, L_c, V_c = ds.state_to_dromo(r0, v0)
    n_steps = math.ceil(sigma_span / step - 1e-9)
    step = sigma_span / n_steps  # land exactly on the end of the span
    hist = np.zeros((n_steps // save_every + 2, ds.N_HIST))
    sigma, _, _, _, n = dr.propagate(
        sigma,
        y,
        step,
        0,
        dr.StepControl(0.0, n_steps, save_every, True),
        dr.DromoUnits(L_c, V_c, ctx.t0),
        p,
        ctx.env,
        NO_STOP,
        hist,
        ds.new_watch(),
    )
    return hist[:n], sigma, y, L_c, V_c


def _run_adaptive(ctx, r0, v0, duration_s, tol):
    p = ctx.params._replace(lorentz=False, j2=False)
    sigma, y, L_c, V_c = ds.state_to_dromo(r0, v0)
    hist = np.zeros((200_000, ds.N_HIST))
    sigma, _, status, _, n = dr.propagate(
        sigma,
        y,
        0.05,
        0,
        dr.StepControl(tol, 10**6, 1, True),
        dr.DromoUnits(L_c, V_c, ctx.t0),
        p,
        ctx.env,
        NO_STOP._replace(t_stop=ctx.t0 + duration_s),
        hist,
        ds.new_watch(),
    )
    assert status == st.TIME
    return hist[:n], sigma, y, L_c, V_c


def _initial(i_deg: float, e: float = 0.04, raan: float = 0.3, argp: float = 0.5):
    a = (EARTH_RADIUS_M + 1000e3) / (1.0 + e)
    return a, elements_to_state(a, e, math.radians(i_deg), raan, argp, 0.0)


def _elements_drift(hist, r0, v0, a):
    el = elements_of_states(np.ascontiguousarray(hist[:, 2:5]), np.ascontiguousarray(hist[:, 5:8]))
    ref = elements_of_states(r0[None, :], v0[None, :])[0]
    return [np.max(np.abs(el[:, k] - ref[k])) / (a if k == 0 else 1.0) for k in range(5)]


def test_kepler_rk4_elements_and_period(ctx: MissionContext) -> None:
    """100 orbits unperturbed: a, e, i, Ω, ω constant to 1e-10; 100 periods of σ take 100 T."""
    a, (r0, v0) = _initial(30.0)
    hist, _, y, L_c, V_c = _run(ctx, r0, v0, 200.0 * math.pi, save_every=50)
    assert max(_elements_drift(hist, r0, v0, a)) < 1e-10
    period = 2.0 * math.pi * math.sqrt(a**3 / MU_EARTH_M3_S2)
    assert y[0] * L_c / V_c == pytest.approx(100.0 * period, rel=1e-10)


def test_kepler_adaptive(ctx: MissionContext) -> None:
    a, (r0, v0) = _initial(30.0)
    period = 2.0 * math.pi * math.sqrt(a**3 / MU_EARTH_M3_S2)
    hist, sigma, y, L_c, V_c = _run_adaptive(ctx, r0, v0, 100.0 * period, 1e-12)
    assert max(_elements_drift(hist, r0, v0, a)) < 1e-10
    # the position after the final step is the Kepler orbit's at that time
    t_end = y[0] * L_c / V_c
    from baretether.environment.time import state_to_elements

    e = 0.04
    n = 2.0 * math.pi / period
    M = (n * t_end) % (2 * math.pi)
    E = M
    for _ in range(50):
        E = E - (E - e * math.sin(E) - M) / (1 - e * math.cos(E))
    nu = 2 * math.atan2(math.sqrt(1 + e) * math.sin(E / 2), math.sqrt(1 - e) * math.cos(E / 2))
    r_end, v_end = ds.dromo_to_state(sigma, y, L_c, V_c)
    nu_end = state_to_elements(r_end, v_end)[5]
    assert math.remainder(nu_end - nu, 2 * math.pi) == pytest.approx(0.0, abs=1e-9)


def test_against_cowell_over_a_day(ctx: MissionContext) -> None:
    """J2 + Lorentz (two cathodes, IGRF, PyIRI representation): DROMO (adaptive, 1e-12) and a
    Cowell DOP853 integration of the same acceleration agree to metres after one day (measured
    2026-12-14: 1.3 m). The reference must be the tighter of the two: at rtol 1e-12, atol 1e-6
    (the velocity tolerance then dominates) DOP853 itself scatters by 1–10 m with the tolerance,
    so it runs at rtol 1e-13, atol 1e-9."""
    _, (r0, v0) = _initial(30.0)
    p = ctx.params._replace(j2=True, lorentz=True)
    work = synthesis_workspace()
    diag = np.zeros(dg.N_DIAG)

    def cowell(t, s):
        r, v = s[:3], s[3:]
        a = np.array(pt.evaluate(ctx.t0 + t, r, v, p, work, ctx.env, diag))
        return np.concatenate([v, -MU_EARTH_M3_S2 * r / np.linalg.norm(r) ** 3 + a])

    day = 86400.0
    sigma, y, L_c, V_c = ds.state_to_dromo(r0, v0)
    hist = np.zeros((4, ds.N_HIST))
    h = 0.05
    # integrate until just before one day, then finish with steps sized to land on it
    for _ in range(10):
        sigma, h, status, _, _ = dr.propagate(
            sigma,
            y,
            h,
            0,
            dr.StepControl(1e-12, 10**6, 10**9, True),
            dr.DromoUnits(L_c, V_c, ctx.t0),
            p,
            ctx.env,
            NO_STOP._replace(t_stop=ctx.t0 + day),
            hist,
            ds.new_watch(),
        )
        if status == st.TIME:
            break
    t_end = y[0] * L_c / V_c
    r_dromo, _ = ds.dromo_to_state(sigma, y, L_c, V_c)
    ref = solve_ivp(
        cowell, (0.0, t_end), np.concatenate([r0, v0]), method="DOP853", rtol=1e-13, atol=1e-9
    )
    assert ref.success
    assert np.linalg.norm(r_dromo - ref.y[:3, -1]) < 5.0


@pytest.mark.parametrize("i_deg", [10.0, 30.0, 50.0, 70.0, 90.0, 110.0, 140.0, 170.0])
def test_j2_secular_rates(ctx: MissionContext, i_deg: float) -> None:
    """dΩ/dt = −3/2 J2 (R_E/p)² n cos i, dω/dt = 3/4 J2 (R_E/p)² n (5 cos² i − 1) (manual eqs.
    66–67), fitted over 5 days; within 0.5 % (plus 0.5 % of the largest rate, for zero rates)."""
    a, (r0, v0) = _initial(i_deg)
    e = 0.04
    n = math.sqrt(MU_EARTH_M3_S2 / a**3)
    k = J2_EARTH * (EARTH_RADIUS_M / (a * (1 - e * e))) ** 2 * n
    hist, *_ = _run(ctx, r0, v0, 75 * 2 * math.pi, j2=True, save_every=7)
    el = elements_of_states(np.ascontiguousarray(hist[:, 2:5]), np.ascontiguousarray(hist[:, 5:8]))
    t = hist[:, 0]
    raan_rate = np.polyfit(t, np.unwrap(el[:, 3]), 1)[0]
    argp_rate = np.polyfit(t, np.unwrap(el[:, 4]), 1)[0]
    c = math.cos(math.radians(i_deg))
    assert raan_rate == pytest.approx(-1.5 * k * c, rel=5e-3, abs=5e-3 * 1.5 * k)
    assert argp_rate == pytest.approx(0.75 * k * (5 * c * c - 1), rel=5e-3, abs=5e-3 * 3.0 * k)
    # a, e, i have no secular change
    assert abs(np.polyfit(t, el[:, 2], 1)[0]) * 5 * 86400 < 1e-4


def test_energy_decay_with_lorentz_only(ctx: MissionContext) -> None:
    """dε/dt = a_L·v (Gauss): the energy change over 3 orbits equals the integrated power of the
    saved diagnostics to integration accuracy. The manual's eq. 15 writes this power as
    −σ E_m² w h L i_av/M; it differs from a·v by the corotation term u_t·((ω_E × r) × B) in E_m
    (E_m is measured in the plasma frame): measured here, 0.93."""
    _, (r0, v0) = _initial(30.0)
    hist, *_ = _run(ctx, r0, v0, 6 * math.pi, step=0.01, lorentz=True)
    r, v = hist[:, 2:5], hist[:, 5:8]
    eps = 0.5 * np.sum(v * v, axis=1) - MU_EARTH_M3_S2 / np.linalg.norm(r, axis=1)
    b = hist[:, ds.HIST_DIAG + dg.DIAG.B_x_nT : ds.HIST_DIAG + dg.DIAG.B_z_nT + 1] * 1e-9
    current = hist[:, ds.HIST_DIAG + dg.DIAG.I_av_A]
    m = ctx.mission
    u_t = r / np.linalg.norm(r, axis=1)[:, None]
    power = (
        current
        * m.tether.length_m
        / m.satellite.mass_kg
        * np.einsum("ij,ij->i", np.cross(u_t, b), v)
    )
    t = hist[:, 0]
    integrated = np.concatenate([[0.0], np.cumsum(0.5 * (power[1:] + power[:-1]) * np.diff(t))])
    assert eps - eps[0] == pytest.approx(integrated, rel=1e-4, abs=1e-6 * abs(eps[0]) * 1e-3)
    assert eps[-1] < eps[0]
    E_m = hist[:, ds.HIST_DIAG + dg.DIAG.E_m_V_m]
    manual = -np.abs(current) * E_m * np.sign(current) * m.tether.length_m / m.satellite.mass_kg
    ratio = np.trapezoid(manual, t) / np.trapezoid(power, t)
    assert 0.85 < ratio < 1.15
