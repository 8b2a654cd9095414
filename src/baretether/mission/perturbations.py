"""The perturbing acceleration of a tethered satellite and its diagnostics, in one numba kernel.

:func:`evaluate` composes the force models of :mod:`baretether.physics.forces` with the
environment look-ups (magnetic field, ionosphere, atmosphere) and the tether current (fast OML
table, beyond-OML G, short circuit, or the insulated Parker–Murphy circuit), at one time and GEI
state. Everything it needs arrives as plain arrays: ``params`` (indices ``P_*`` below) and the
:class:`KernelEnvironment` built by :class:`baretether.mission.context.MissionContext`.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from baretether.constants import (
    BOLTZMANN_J_K,
    EARTH_RADIUS_M,
    ELECTRON_MASS_KG,
    ELEMENTARY_CHARGE_C,
    SECONDS_PER_YEAR,
    VACUUM_PERMITTIVITY_F_M,
)
from baretether.environment.atmosphere import AtmosphereKernel, air_density
from baretether.environment.ionosphere import IonosphereKernel, electron_density
from baretether.environment.magnetic import _dipole_point, igrf_point, motional_field
from baretether.environment.time import ecef_to_gei, gei_to_ecef
from baretether.physics.current import _L_STAR_FACTOR
from baretether.physics.forces import drag_acceleration, j2_acceleration, lorentz_acceleration
from baretether.physics.oml_table import lookup_oml
from baretether.physics.survival import cut_rate_kernel


class KernelEnvironment(NamedTuple):
    """The environment and tables of :func:`evaluate`, by name."""

    mag_epochs: np.ndarray  # IGRF epochs [s since J2000]
    mag_g: np.ndarray  # IGRF g, h [T], (epoch, n, m)
    mag_h: np.ndarray
    dip_um: np.ndarray  # dipole axis (ECEF unit vector)
    dip_offset: np.ndarray  # dipole centre offset [m] (3) and B_eq [T]
    ion: IonosphereKernel
    atm: AtmosphereKernel
    oml_anodic: np.ndarray  # the fast OML table (physics.oml_table)
    oml_root: np.ndarray
    oml_f: np.ndarray  # its x0, dx, z0, dz
    cut_alts: np.ndarray  # cut-rate table: altitudes [m], years, ln ṅ_c
    cut_years: np.ndarray
    cut_log: np.ndarray
    g_radius: np.ndarray  # beyond-OML G against radius/Debye length
    g_values: np.ndarray


# indices into the float parameter vector
(
    P_LENGTH,
    P_H_EFF,
    P_AREA,
    P_SIGMA,
    P_HC_DROP,
    P_N_HC,
    P_MASS,
    P_DRAG_AREA_OVER_MASS,
    P_UPWARD,
    P_MAGNETIC,
    P_CURRENT,
    P_DRAG,
    P_J2,
    P_TE,
    P_ANODE_RADIUS,
    P_WIDTH,
    P_T0,
    P_YEAR0,
    P_NMAX,
    P_LORENTZ,
) = range(20)
N_PARAMS = 20
MAGNETIC_IGRF, MAGNETIC_DIPOLE = 0, 1
CURRENT_SHORT, CURRENT_OML, CURRENT_BEYOND, CURRENT_INSULATED = 0, 1, 2, 3

# indices into the diagnostics vector
(
    D_EM,
    D_NE,
    D_BX,
    D_BY,
    D_BZ,
    D_IAV_NORM,
    D_IAV,
    D_IMAX,
    D_VMAX,
    D_LSTAR,
    D_LAB,
    D_FE,
    D_RHO,
    D_CUT_RATE,
    D_ALT,
    D_LAT,
    D_LON,
    D_G,
) = range(18)
N_DIAG = 18
DIAGNOSTIC_NAMES = (
    "E_m_V_m",
    "n_e_m3",
    "B_x_nT",
    "B_y_nT",
    "B_z_nT",
    "i_av",
    "I_av_A",
    "I_max_A",
    "V_max_V",
    "L_star_m",
    "anodic_length_m",
    "f_e",
    "air_density_kg_m3",
    "cut_rate_per_m_yr",
    "altitude_km",
    "latitude_deg",
    "longitude_deg",
    "oml_efficiency",
)


@njit(cache=True)
def _parker_murphy(E: float, n_e: float, b: float, p: np.ndarray) -> tuple[float, float]:
    """(current, anode bias) of the insulated tether (see physics.current), by bisection."""
    T = p[P_TE]
    radius = p[P_ANODE_RADIUS]
    half = (
        2.0
        * math.pi
        * radius**2
        * ELEMENTARY_CHARGE_C
        * n_e
        * math.sqrt(BOLTZMANN_J_K * T / (2.0 * math.pi * ELECTRON_MASS_KG))
    )
    phi_0 = ELEMENTARY_CHARGE_C * b * b * radius * radius / (8.0 * ELECTRON_MASS_KG)
    kT = BOLTZMANN_J_K * T / ELEMENTARY_CHARGE_C
    resistance = p[P_LENGTH] / (p[P_SIGMA] * p[P_AREA])
    emf = E * p[P_LENGTH] - p[P_HC_DROP]
    lo, hi = math.log(half) - 80.0, math.log(max(half, abs(emf) / resistance, 1e-30)) + 1.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        current = math.exp(mid)
        ratio = current / half
        bias = phi_0 * (ratio - 1.0) ** 2 if ratio >= 1.0 else kT * math.log(ratio)
        if emf - current * resistance - bias > 0.0:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-13:
            break
    current = math.exp(0.5 * (lo + hi))
    ratio = current / half
    bias = phi_0 * (ratio - 1.0) ** 2 if ratio >= 1.0 else kT * math.log(ratio)
    return current, bias


@njit(cache=True)
def evaluate(
    t: float,
    r: np.ndarray,
    v: np.ndarray,
    p: np.ndarray,
    work: np.ndarray,
    env: KernelEnvironment,
    diag: np.ndarray,
) -> np.ndarray:
    """Total perturbing acceleration [m/s²] (GEI) at time t [s since J2000], filling ``diag``."""
    r_ecef = gei_to_ecef(r, t)
    if p[P_MAGNETIC] == MAGNETIC_IGRF:
        bx, by, bz = igrf_point(
            r_ecef[0],
            r_ecef[1],
            r_ecef[2],
            t,
            env.mag_epochs,
            env.mag_g,
            env.mag_h,
            int(p[P_NMAX]),
            work,
        )
    else:
        bx, by, bz = _dipole_point(r_ecef, env.dip_um, env.dip_offset, env.dip_offset[3])
    b_ecef = np.empty(3)
    b_ecef[0], b_ecef[1], b_ecef[2] = bx, by, bz
    b = ecef_to_gei(b_ecef, t)
    rn = math.sqrt(r_ecef[0] ** 2 + r_ecef[1] ** 2 + r_ecef[2] ** 2)
    lat = math.asin(r_ecef[2] / rn)
    lon = math.atan2(r_ecef[1], r_ecef[0])
    alt = rn - EARTH_RADIUS_M
    n_e = electron_density(env.ion, t, lat, lon, alt)
    upward = p[P_UPWARD] > 0.5
    E_m = motional_field(r, v, b, upward)
    # --- tether current
    model = int(p[P_CURRENT])
    current = 0.0
    i_av = 0.0
    i_max = 0.0
    v_max = 0.0
    l_ab = 0.0
    f_e = 0.5
    G = 1.0
    E = abs(E_m)
    L_star = math.inf
    flows = E > 0.0 and n_e > 0.0 and (E_m > 0.0 or p[P_N_HC] > 1.5)
    sign = 1.0 if E_m > 0.0 else -1.0
    I_star = p[P_SIGMA] * E * p[P_AREA]
    if model == CURRENT_BEYOND and n_e > 0.0:
        debye = math.sqrt(
            VACUUM_PERMITTIVITY_F_M * BOLTZMANN_J_K * p[P_TE] / (n_e * ELEMENTARY_CHARGE_C**2)
        )
        G = np.interp(p[P_WIDTH] / 4.0 / debye, env.g_radius, env.g_values)
    if n_e > 0.0 and E > 0.0:
        L_star = (_L_STAR_FACTOR * p[P_SIGMA] ** 2 * E * p[P_H_EFF] ** 2 / (n_e * n_e * G * G)) ** (
            1.0 / 3.0
        )
    if flows:
        if model == CURRENT_SHORT:
            i_av, current, i_max, l_ab = 1.0, I_star, I_star, p[P_LENGTH]
        elif model == CURRENT_INSULATED:
            bmag = math.sqrt(bx * bx + by * by + bz * bz)
            current, v_max = _parker_murphy(E, n_e, bmag, p)
            i_max = current
            i_av = current / I_star
        else:
            ia, ib, pa, xb, fe = lookup_oml(
                env.oml_anodic,
                env.oml_root,
                env.oml_f[0],
                env.oml_f[1],
                env.oml_f[2],
                env.oml_f[3],
                p[P_LENGTH] / L_star,
                p[P_HC_DROP] / (E * L_star),
            )
            i_av, current, i_max = ia, ia * I_star, ib * I_star
            v_max, l_ab, f_e = pa * E * L_star, xb * L_star, fe
    signed = sign * current if flows else 0.0
    acc = np.zeros(3)
    if p[P_LORENTZ] > 0.5:
        acc += lorentz_acceleration(r, b, signed, p[P_LENGTH], p[P_MASS], upward)
    rho = 0.0
    if p[P_DRAG] > 0.5:
        rho = air_density(env.atm, t, lat, lon, alt)
        acc += drag_acceleration(r, v, rho, p[P_DRAG_AREA_OVER_MASS])
    if p[P_J2] > 0.5:
        acc += j2_acceleration(r)
    year = p[P_YEAR0] + (t - p[P_T0]) / SECONDS_PER_YEAR
    diag[D_EM] = E_m
    diag[D_NE] = n_e
    diag[D_BX] = b[0] * 1e9
    diag[D_BY] = b[1] * 1e9
    diag[D_BZ] = b[2] * 1e9
    diag[D_IAV_NORM] = i_av
    diag[D_IAV] = signed
    diag[D_IMAX] = i_max
    diag[D_VMAX] = v_max
    diag[D_LSTAR] = L_star
    diag[D_LAB] = l_ab
    diag[D_FE] = f_e
    diag[D_RHO] = rho
    diag[D_CUT_RATE] = cut_rate_kernel(env.cut_alts, env.cut_years, env.cut_log, alt, year)
    diag[D_ALT] = alt / 1e3
    diag[D_LAT] = math.degrees(lat)
    diag[D_LON] = math.degrees(lon)
    diag[D_G] = G
    return acc


@njit(cache=True)
def evaluate_batch(
    ts: np.ndarray,
    rs: np.ndarray,
    vs: np.ndarray,
    p: np.ndarray,
    env: KernelEnvironment,
    acc_out: np.ndarray,
    diag_out: np.ndarray,
) -> None:
    """:func:`evaluate` at many states (rows of rs, vs)."""
    work = np.zeros((4, 14, 14))
    diag = np.zeros(N_DIAG)
    for k in range(ts.size):
        a = evaluate(ts[k], rs[k], vs[k], p, work, env, diag)
        acc_out[k, :] = a
        diag_out[k, :] = diag
