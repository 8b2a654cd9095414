"""The perturbing acceleration of a tethered satellite and its diagnostics, in one numba kernel.

:func:`evaluate` composes the force models of :mod:`baretether.physics.forces` with the
environment look-ups (magnetic field, ionosphere, atmosphere, Sun) and the tether current (the one
current kernel, :func:`baretether.physics.current.tether_current_kernel`), at one time and GEI
state. Everything it needs arrives by name: :class:`ForceParameters` and the
:class:`KernelEnvironment` built by :class:`baretether.mission.context.MissionContext`.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from baretether.constants import EARTH_RADIUS_M, MU_EARTH_M3_S2, SECONDS_PER_YEAR
from baretether.environment.atmosphere import AtmosphereKernel, air_density
from baretether.environment.ionosphere import IonosphereKernel, electron_density
from baretether.environment.magnetic import (
    dipole_point,
    igrf_point,
    motional_field_along,
    synthesis_workspace,
)
from baretether.environment.sun import in_sunlight, sun_direction
from baretether.environment.time import gmst_rad
from baretether.jit import njit
from baretether.mission.diagnostics import DIAG, N_DIAG
from baretether.physics.current import (
    MODEL_LWT,
    CurrentTables,
    TetherCircuit,
    no_current,
    tether_current_kernel,
)
from baretether.physics.emission import emission_per_length, tape_temperature
from baretether.physics.forces import drag_acceleration, j2_acceleration, lorentz_acceleration
from baretether.physics.survival import cut_rate_kernel


class EmitterSchedule(NamedTuple):
    """When the emitter runs: a duty cycle (fraction on at the start of every period) and/or
    only in sunlight, and for altitude keeping only while the semi-major axis is below
    ``keep_radius_m``. ``averaged``: use the duty fraction itself (orbit-averaged models)."""

    duty_cycle: float
    period_s: float
    sunlight_only: bool
    averaged: bool
    keep_radius_m: float  # altitude keeping: on only while a < this (inf: always)


class KernelEnvironment(NamedTuple):
    """The environment, the tether and the tables of :func:`evaluate`, by name."""

    mag_epochs: np.ndarray  # IGRF epochs [s since J2000]
    mag_g: np.ndarray  # IGRF g, h [T], (epoch, n, m)
    mag_h: np.ndarray
    dip_um: np.ndarray  # dipole axis (ECEF unit vector)
    dip_offset: np.ndarray  # dipole centre offset [m] (3) and B_eq [T]
    ion: IonosphereKernel
    atm: AtmosphereKernel
    circuit: TetherCircuit  # the tether and its circuit (physics.current)
    current_tables: CurrentTables
    schedule: EmitterSchedule
    cut_alts: np.ndarray  # cut-rate table: altitudes [m], years, ln ṅ_c
    cut_years: np.ndarray
    cut_log: np.ndarray


class AttitudeParameters(NamedTuple):
    """The tether's attitude model and mass geometry (physics.attitude), by name: ``rigid``
    (the rod librates; else it stays on the deployment's vertical), its moment of inertia I_G
    and centre of mass s_G (from the satellite, along the tether), and the switch control's
    libration energies: the contactor opens above ``switch_off_J`` and closes below
    ``switch_on_J`` (``switch`` False: no control)."""

    rigid: bool
    inertia_kg_m2: float
    centre_of_mass_m: float
    switch: bool
    switch_off_J: float
    switch_on_J: float


class ForceParameters(NamedTuple):
    """The satellite, the tether's mechanics and the force switches of :func:`evaluate`, by
    name (built by :class:`baretether.mission.context.MissionContext`; change one with
    ``params._replace(j2=False)``)."""

    length_m: float  # conductive length L (Lorentz force, cut rate)
    mass_kg: float  # satellite mass M_s
    drag_area_over_mass: float  # (A_s + tether frontal area)/M_s [m²/kg]
    upward: bool  # tether deployed upward (prograde orbits, manual Fig. 1)
    magnetic: int  # MAGNETIC_IGRF or MAGNETIC_DIPOLE (the dipole tables of KernelEnvironment)
    igrf_degree: int  # degree of the IGRF synthesis (13: all of IGRF-14)
    lorentz: bool  # the tether's Lorentz force
    drag: bool  # air drag
    j2: bool  # the J2 acceleration
    t0: float  # mission start [s since J2000] (emitter schedule phase)
    year0: float  # decimal year at t0 (cut-rate table)
    attitude: AttitudeParameters  # the rod's model, mass geometry and current control
    electron_density_scale: float = 1.0  # on the ionosphere model's n_e (models.*_scale)
    air_density_scale: float = 1.0  # on the thermosphere model's ρ


MAGNETIC_IGRF, MAGNETIC_DIPOLE = 0, 1


@njit(cache=True, refcount=False)
def emitter_fraction(schedule: EmitterSchedule, t: float, t0: float, sunlit: bool) -> float:
    """Fraction of full current the emitter allows at t: 0 or 1 on the duty schedule (on for the
    first ``duty_cycle`` of each period from t₀), the duty fraction itself when averaged."""
    if schedule.sunlight_only and not sunlit:
        return 0.0
    duty = schedule.duty_cycle
    if duty >= 1.0:
        return 1.0
    if schedule.averaged:
        return duty
    phase = ((t - t0) / schedule.period_s) % 1.0
    return 1.0 if phase < duty else 0.0


@njit(cache=True, refcount=False)
def coating_illumination(
    circuit: TetherCircuit, r: np.ndarray, t: float, sunlit: bool
) -> tuple[float, float, float]:
    """(tape temperature [K], lit fraction (2/π) sin ψ, Sun distance [AU]) of the LWT coating
    of a vertical tether at r, t: the Sun at angle ψ from the tether (physics.emission)."""
    sx, sy, sz, au = sun_direction(t)
    rn = math.sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2])
    cos_psi = (r[0] * sx + r[1] * sy + r[2] * sz) / rn  # also the Sun's zenith angle below
    lit = 2.0 / math.pi * math.sqrt(max(1.0 - cos_psi * cos_psi, 0.0)) if sunlit else 0.0
    return tape_temperature(circuit.coating, lit, cos_psi, rn, au), lit, au


@njit(cache=True, refcount=False)
def _coating_emission(
    circuit: TetherCircuit, r: np.ndarray, t: float, sunlit: bool
) -> tuple[float, float]:
    """(tape temperature [K], emitted current per length [A/m]) of the LWT coating at r, t: the
    lit width (2/π) w sin ψ emits (:func:`coating_illumination`, physics.emission)."""
    temperature, lit, au = coating_illumination(circuit, r, t, sunlit)
    emission = emission_per_length(
        circuit.coating, circuit.tape.width_m, circuit.tape.perimeter_m, temperature, lit, au
    )
    return temperature, emission


@njit(cache=True, refcount=False)
def evaluate(
    t: float,
    r: np.ndarray,
    v: np.ndarray,
    p: ForceParameters,
    work: np.ndarray,
    env: KernelEnvironment,
    diag: np.ndarray,
) -> tuple[float, float, float]:
    """:func:`evaluate_along` for the tether on the deployment's vertical, u = ±r̂, with the
    contactor closed (BETsMA's tether; the averaged model's)."""
    rn = math.sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2])
    sign = 1.0 if p.upward else -1.0
    return evaluate_along(
        t, r, v, sign * r[0] / rn, sign * r[1] / rn, sign * r[2] / rn, 1.0, p, work, env, diag
    )


@njit(cache=True, inline="always", refcount=False)
def evaluate_along(
    t: float,
    r: np.ndarray,
    v: np.ndarray,
    ux: float,
    uy: float,
    uz: float,
    contactor: float,
    p: ForceParameters,
    work: np.ndarray,
    env: KernelEnvironment,
    diag: np.ndarray,
) -> tuple[float, float, float]:
    """Total perturbing acceleration [m/s²] (GEI) at time t [s since J2000], filling ``diag``,
    for the tether along the unit axis u = (ux, uy, uz) (from the satellite to the far end:
    E_m = u·(v_rel × B), force I_av L u × B) with the contactor's state ``contactor`` (1
    closed, 0 open: the attitude control's switch).

    Nothing is allocated and no reference is counted (``refcount=False``, jit module doc):
    the field, the forces and the result are scalars, and every look-up it calls is
    compiled alike, so the environment's arrays are borrowed, never counted (issue 40: with
    the step's own counting, ~20 % of DROMO's propagation)."""
    theta = gmst_rad(t)  # GEI → Earth-fixed is R₃(θ_GMST) (environment.time.gei_to_ecef)
    cos_th, sin_th = math.cos(theta), math.sin(theta)
    xe = cos_th * r[0] + sin_th * r[1]
    ye = -sin_th * r[0] + cos_th * r[1]
    ze = r[2]
    if not p.lorentz:  # no tether (a natural decay): the field and the plasma are not needed
        bx = by = bz = math.nan
    elif p.magnetic == MAGNETIC_IGRF:
        bx, by, bz = igrf_point(
            xe, ye, ze, t, env.mag_epochs, env.mag_g, env.mag_h, p.igrf_degree, work
        )
    else:
        bx, by, bz = dipole_point(xe, ye, ze, env.dip_um, env.dip_offset, env.dip_offset[3])
    gx = cos_th * bx - sin_th * by  # B back to GEI: R₃(−θ_GMST)
    gy = sin_th * bx + cos_th * by
    gz = bz
    rn = math.sqrt(xe * xe + ye * ye + ze * ze)
    lat = math.asin(ze / rn)
    lon = math.atan2(ye, xe)
    alt = rn - EARTH_RADIUS_M
    n_e = (
        electron_density(env.ion, t, lat, lon, alt) * p.electron_density_scale
        if p.lorentz
        else math.nan
    )
    E_m = motional_field_along(r, v, gx, gy, gz, ux, uy, uz) if p.lorentz else 0.0
    # the Sun only where it matters: it costs ~40 % of a force evaluation here (the history's
    # sunlit column is computed afterwards from the saved states, environment.sun.sunlit_many)
    needs_sun = env.schedule.sunlight_only or env.circuit.model == MODEL_LWT
    sunlit = in_sunlight(r, t) if needs_sun else True
    on = emitter_fraction(env.schedule, t, p.t0, sunlit) * contactor
    if math.isfinite(env.schedule.keep_radius_m):
        # vis-viva: 1/a = 2/r − v²/μ; the supply rests once the orbit is high enough
        inv_a = 2.0 / rn - (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) / MU_EARTH_M3_S2
        if inv_a * env.schedule.keep_radius_m <= 1.0:
            on = 0.0
    bmag = math.sqrt(bx * bx + by * by + bz * bz)
    emission = 0.0
    temperature = 0.0
    if env.circuit.model == MODEL_LWT:
        temperature, emission = _coating_emission(env.circuit, r, t, sunlit)
    if p.lorentz:
        state = tether_current_kernel(E_m, n_e, bmag, env.circuit, env.current_tables, on, emission)
    else:
        state = no_current(0.0, 0.0)
    ax = ay = az = 0.0
    if p.lorentz:
        fx, fy, fz = lorentz_acceleration(
            ux, uy, uz, gx, gy, gz, state.current_A, p.length_m, p.mass_kg
        )
        ax, ay, az = ax + fx, ay + fy, az + fz
    rho = 0.0
    if p.drag:
        rho = air_density(env.atm, t, lat, lon, alt) * p.air_density_scale
        fx, fy, fz = drag_acceleration(r, v, rho, p.drag_area_over_mass)
        ax, ay, az = ax + fx, ay + fy, az + fz
    if p.j2:
        fx, fy, fz = j2_acceleration(r)
        ax, ay, az = ax + fx, ay + fy, az + fz
    year = p.year0 + (t - p.t0) / SECONDS_PER_YEAR
    d = DIAG
    diag[d.E_m_V_m] = E_m
    diag[d.n_e_m3] = n_e
    diag[d.B_x_nT] = gx * 1e9
    diag[d.B_y_nT] = gy * 1e9
    diag[d.B_z_nT] = gz * 1e9
    diag[d.B_nT] = bmag * 1e9
    diag[d.i_av] = state.i_av
    diag[d.I_av_A] = state.current_A
    diag[d.abs_I_av_A] = abs(state.current_A)
    diag[d.I_max_A] = state.max_current_A
    diag[d.V_max_V] = state.max_bias_V
    diag[d.L_star_m] = state.L_star_m
    diag[d.anodic_length_m] = state.anodic_length_m
    diag[d.f_e] = state.f_e
    # ∫ (s − s_G) I ds: the charge I_av L about the centre of mass (physics.attitude)
    diag[d.current_moment_A_m2] = (
        state.current_A * p.length_m * (state.centroid_m - p.attitude.centre_of_mass_m)
    )
    diag[d.air_density_kg_m3] = rho
    diag[d.cut_rate_per_m_yr] = cut_rate_kernel(env.cut_alts, env.cut_years, env.cut_log, alt, year)
    diag[d.altitude_km] = alt / 1e3
    diag[d.latitude_deg] = math.degrees(lat)
    diag[d.longitude_deg] = math.degrees(lon)
    diag[d.oml_efficiency] = state.oml_efficiency
    diag[d.emitter_current_A] = state.emitter_current_A
    diag[d.supply_power_W] = state.supply_power_W
    diag[d.harvested_power_W] = state.harvested_power_W
    diag[d.sunlit] = (1.0 if sunlit else 0.0) if needs_sun else math.nan
    diag[d.emitter_on] = on
    diag[d.current_on_fraction] = on if state.current_A != 0.0 else 0.0
    diag[d.tape_temperature_K] = temperature
    diag[d.emitted_fraction] = state.emitted_fraction
    return ax, ay, az


@njit(cache=True)
def evaluate_batch(
    ts: np.ndarray,
    rs: np.ndarray,
    vs: np.ndarray,
    p: ForceParameters,
    env: KernelEnvironment,
    acc_out: np.ndarray,
    diag_out: np.ndarray,
) -> None:
    """:func:`evaluate` at many states (rows of rs, vs)."""
    work = synthesis_workspace()
    diag = np.zeros(N_DIAG)
    for k in range(ts.size):
        acc_out[k, 0], acc_out[k, 1], acc_out[k, 2] = evaluate(
            ts[k], rs[k], vs[k], p, work, env, diag
        )
        diag_out[k, :] = diag
