"""The averaged model (issue 15): against DROMO, J2's secular and short-period terms, drag alone
against an independent integration, and elements that stay fixed without perturbations.

Sources: DROMO (the non-averaged propagation, itself checked against Cowell, Kepler and J2 in
tests/mission/test_dromo.py); the J2 problem integrated numerically here with scipy's DOP853
(nobody's formula); the classical secular rates of the manual's eqs. 66–67; scipy's solve_ivp
for the averaged equations themselves.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from baretether.config import mission_from_toml
from baretether.constants import EARTH_RADIUS_M, J2_EARTH, MU_EARTH_M3_S2, SECONDS_PER_DAY
from baretether.environment.magnetic import synthesis_workspace
from baretether.environment.time import elements_to_state
from baretether.examples import example_text
from baretether.mission import averaged as av
from baretether.mission import averaged_kernels as avk
from baretether.mission import diagnostics as dg
from baretether.mission import perturbations as pt
from baretether.mission import status as st
from baretether.mission.context import MissionContext
from baretether.mission.deorbit import run_deorbit
from baretether.physics.forces import j2_acceleration
from baretether.studies.comparison import CASES, compare

NEAR_CIRCULAR = 0.01


@pytest.mark.slow
@pytest.mark.parametrize("name", list(CASES))
def test_averaged_matches_dromo(name: str) -> None:
    """Issue 15's tolerances: deorbit time within 3 % (near-circular) or 5 % (e ≤ 0.05), the
    inclination change within 0.2°; the cut probability follows the deorbit time (5 %). The
    measured differences are in docs/validation.md ('Averaged model against DROMO'). DROMO runs
    at Δσ = 0.2 here (half the cost of the manual's 0.1; its deorbit time moves by 5e-7, issue
    19's error per cost in docs/validation.md)."""
    from baretether.studies.comparison import case_mission

    e = case_mission(name, "dromo").orbit.e
    c = compare(name, dromo_step=0.2)
    assert abs(c.time_difference) <= (0.03 if e < NEAR_CIRCULAR else 0.05), c
    assert c.averaged_delta_i_deg == pytest.approx(c.dromo_delta_i_deg, abs=0.2), c
    assert c.averaged_cut == pytest.approx(c.dromo_cut, rel=0.05), c
    # issue 38: to re-entry (120 km), the averaged run handing over to DROMO at 200 km, within
    # 1 % of DROMO's all-the-way time or one orbit at re-entry (88 minutes); measured: ≤ 0.49 %
    assert c.dromo_reentry_days is not None and c.averaged_reentry_days is not None, c
    orbit_days = 2 * math.pi * math.sqrt((EARTH_RADIUS_M + 120e3) ** 3 / MU_EARTH_M3_S2) / 86400
    allowed = max(0.01 * c.dromo_reentry_days, orbit_days)
    assert abs(c.reentry_difference_days) <= allowed, c


def _j2_orbit(a: float, incl_deg: float, orbits: float = 3.0, samples: int = 3000):
    """The J2 problem (point mass + manual eq. 13) integrated with DOP853 from a circular
    osculating state at the ascending node: (r, v) rows at uniform times."""
    r0, v0 = elements_to_state(a, 0.0, math.radians(incl_deg), 0.0, 0.0, 0.0)

    def rhs(_t, s):
        r = s[:3]
        return np.concatenate(
            [s[3:], -MU_EARTH_M3_S2 * r / np.linalg.norm(r) ** 3 + np.array(j2_acceleration(r))]
        )

    period = 2 * math.pi * math.sqrt(a**3 / MU_EARTH_M3_S2)
    times = np.linspace(0.0, orbits * period, samples, endpoint=False)
    sol = solve_ivp(rhs, (0.0, times[-1]), np.concatenate([r0, v0]), method="DOP853",
                    rtol=1e-11, atol=1e-6, t_eval=times)  # fmt: skip
    return sol.y[:3].T, sol.y[3:].T


@pytest.mark.parametrize("incl_deg", [30.0, 63.4, 92.0])
def test_j2_short_period_radius_against_a_numerical_orbit(incl_deg: float) -> None:
    """j2_radius_offset's mean and cos 2u terms against the J2 problem integrated numerically:
    the radius fitted as c₀ + c₁ cos u + s₁ sin u + c₂ cos 2u + s₂ sin 2u over three orbits, with
    the mean semi-major axis the time average of the osculating one (the start at the node is
    a = ā + (3/2)(J2 R_E²/a) sin² i, Kozai's short-period term, checked too)."""
    a0 = EARTH_RADIUS_M + 720e3
    r, v = _j2_orbit(a0, incl_deg)
    rn = np.linalg.norm(r, axis=1)
    a_osc = 1.0 / (2.0 / rn - np.einsum("ij,ij->i", v, v) / MU_EARTH_M3_S2)
    a_mean = a_osc.mean()
    unit = J2_EARTH * EARTH_RADIUS_M**2 / a0
    s2 = math.sin(math.radians(incl_deg)) ** 2
    assert a0 - a_mean == pytest.approx(1.5 * unit * s2, abs=0.02 * unit)
    h = np.cross(r, v)
    w = h / np.linalg.norm(h, axis=1)[:, None]
    node = np.cross([0.0, 0.0, 1.0], w)
    node /= np.linalg.norm(node, axis=1)[:, None]
    u = np.arctan2(np.einsum("ij,ij->i", np.cross(node, r), w), np.einsum("ij,ij->i", node, r))
    basis = np.column_stack([np.ones_like(u), np.cos(u), np.sin(u), np.cos(2 * u), np.sin(2 * u)])
    c = np.linalg.lstsq(basis, rn, rcond=None)[0]
    cos_i = math.cos(math.radians(incl_deg))
    model = np.array([avk.j2_radius_offset(a_mean, cos_i, x) for x in (0.0, math.sqrt(s2))])
    # at u = 0 (sin φ = 0) and u = 90° (sin φ = sin i): mean ± the cos 2u amplitude
    assert (model[0] + model[1]) / 2 == pytest.approx(c[0] - a_mean, abs=0.02 * unit)
    assert (model[0] - model[1]) / 2 == pytest.approx(c[3], abs=0.02 * unit)


@pytest.mark.parametrize("incl_deg, ecc", [(30.0, 0.01), (71.0, 0.04), (98.0, 0.001)])
def test_j2_secular_rates_against_the_averaged_force(incl_deg: float, ecc: float) -> None:
    """Manual eqs. 66–67 (j2_secular_rates, and their vector form in averaged_rates) against
    the orbit average of the J2 force itself through Gauss's vector equations (720 nodes in E):
    dΩ/dt and dω/dt to 1e-3 of their size (J2²-order terms aside), |h|, e and i not changing."""
    a = EARTH_RADIUS_M + 700e3
    r0, v0 = elements_to_state(a, ecc, math.radians(incl_deg), 0.4, 1.1, 0.0)
    y = np.array([*np.cross(r0, v0), *av._laplace(r0, v0), 0.0])
    orbit = avk.mean_orbit(y)
    h = y[:3]
    dh, de = np.zeros(3), np.zeros(3)
    r, v = np.empty(3), np.empty(3)
    n = 720
    for k in range(n):
        weight = avk.orbit_point(orbit, 2 * math.pi * k / n, False, r, v) / n
        f = np.array(j2_acceleration(r))
        dh += weight * np.cross(r, f)
        de += weight * (np.cross(f, h) + np.cross(v, np.cross(r, f))) / MU_EARTH_M3_S2
    hn = np.linalg.norm(h)
    w = h / hn
    raan_rate, argp_rate = avk.j2_secular_rates(orbit.a, orbit.e, w[2])
    # the numerical averages against the analytic vector form Ω̇ ẑ × h, Ω̇ ẑ × e + ω̇ ĥ × e
    z = np.array([0.0, 0.0, 1.0])
    e = y[3:6]
    assert np.allclose(dh, raan_rate * np.cross(z, h), atol=1e-3 * abs(raan_rate) * hn)
    expected_de = raan_rate * np.cross(z, e) + argp_rate * np.cross(w, e)
    assert np.allclose(de, expected_de, atol=1e-3 * np.linalg.norm(expected_de))
    # and the kernel adds exactly that (Lorentz, drag and J2 in the samples all off)
    ctx = MissionContext.build(mission_from_toml(example_text("betsma_manual")), window_days=2.0)
    p = ctx.params._replace(lorentz=False, drag=False, j2=False)
    fields = np.zeros(avk.N_FIELDS)
    work, diag = synthesis_workspace(), np.zeros(dg.N_DIAG)
    rates = avk.averaged_rates(ctx.t0, y, p, True, ctx.env, work, diag, fields, False)
    assert np.allclose(rates[:3], raan_rate * np.cross(z, h), rtol=1e-12, atol=0.0)
    assert np.allclose(rates[3:6], expected_de, rtol=1e-12, atol=1e-30)


def _context(*overrides: str) -> MissionContext:
    text = example_text("betsma_manual")
    return MissionContext.build(mission_from_toml(text, overrides=list(overrides)), 40.0)


def test_no_perturbations_keep_the_elements_fixed() -> None:
    """With the tether's force, drag and J2 all off the averaged rates vanish and a 30-day
    integration returns the initial h and e exactly."""
    ctx = _context('numerics.integrator="averaged"')
    p = ctx.params._replace(lorentz=False, drag=False, j2=False)
    y0 = av.initial_state(ctx, circular=False)
    y = y0.copy()
    rows = np.zeros((100, avk.N_ROW))
    t_end = ctx.t0 + 30 * SECONDS_PER_DAY
    control = avk.AveragedControl(1e-7, 5 * SECONDS_PER_DAY, 1, False)
    stop = avk.AveragedStops(t_end, ctx.window_end, ctx.final_radius_m, ctx.cut_inclination_rad)
    t, _, status, steps, _ = avk.integrate(
        ctx.t0, y, SECONDS_PER_DAY, 0, control, p, ctx.env, stop, rows
    )
    assert status == st.CHUNK and t == pytest.approx(t_end) and steps >= 6
    assert np.array_equal(y[:6], y0[:6])


DRAG_ONLY = (
    'numerics.integrator="averaged"',
    "models.drag=true",
    'models.solar_activity="mean"',  # a constant level: the averaged rates are smooth in time
    "orbit.apogee_altitude_km=330.0",
    "orbit.eccentricity=0.002",
    "orbit.final_altitude_km=250.0",
)


def _drag_only(*overrides: str) -> tuple[MissionContext, float]:
    """The deorbit time [days] with drag alone (the tether's force off in the kernel)."""
    ctx = _context(*DRAG_ONLY, *overrides)
    ctx.params = ctx.params._replace(lorentz=False)
    return ctx, run_deorbit(ctx.mission, context=ctx).deorbit_time_days


def test_drag_only_decay_against_solve_ivp_and_dromo() -> None:
    """Drag alone from 330 km: the averaged model against scipy's solve_ivp (RK45, rtol 1e-8)
    integrating the same averaged equations with the environment's time running continuously
    and the stop as a terminal event (0.5 %: the averaged model holds the environment's time
    within each step), and against DROMO with drag alone (issue 15: 3 %)."""
    ctx, averaged_days = _drag_only()
    p = ctx.params
    env = ctx.env._replace(schedule=pt.EmitterSchedule(1.0, 1.0, False, True, math.inf))
    work, diag, fields = synthesis_workspace(), np.zeros(dg.N_DIAG), np.zeros(avk.N_FIELDS)

    def rhs(t, y):
        return avk.averaged_rates(ctx.t0 + t, y, p, False, env, work, diag, fields, False)

    def arrived(_t, y):
        return avk.stop_gap(y, ctx.final_radius_m, False)

    arrived.terminal = True
    y0 = av.initial_state(ctx, circular=False)
    sol = solve_ivp(rhs, (0.0, 400 * SECONDS_PER_DAY), y0, rtol=1e-8, atol=1e-12, events=arrived)
    reference_days = sol.t_events[0][0] / SECONDS_PER_DAY
    assert averaged_days == pytest.approx(reference_days, rel=0.005)
    dromo = _context(*DRAG_ONLY, 'numerics.integrator="dromo"')
    dromo.params = dromo.params._replace(lorentz=False)
    dromo_days = run_deorbit(dromo.mission, context=dromo).deorbit_time_days
    assert averaged_days == pytest.approx(dromo_days, rel=0.03)


def test_mean_elements_of_a_j2_start() -> None:
    """With J2 the initial state is the mean of one J2-only orbit: for the Cryosat start
    (circular at 720 km osculating, at the node, 92°) ā = a − (3/2)(J2 R_E²/a) sin² i
    (Kozai's short-period term of a; 9.3 km) to 2 %."""
    ctx = MissionContext.build(mission_from_toml(example_text("cryosat")), window_days=2.0)
    y = av.initial_state(ctx, circular=False)
    a0 = EARTH_RADIUS_M + 720e3
    drop = a0 - avk.mean_orbit(y).a
    unit = J2_EARTH * EARTH_RADIUS_M**2 / a0
    assert drop == pytest.approx(1.5 * unit * math.sin(math.radians(92.0)) ** 2, rel=0.02)
