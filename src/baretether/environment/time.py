"""Time and frames: epochs, GMST, GEI ↔ Earth-fixed, geocentric coordinates, orbital elements.

Time inside the code is seconds since J2000 in UTC, t = (epoch − 2000-01-01T12:00:00Z) in SI
seconds, leap seconds ignored (≤ 37 s: far below anything these models resolve); UT1 = UTC.

GMST is the IAU-1982 expression (Aoki et al. 1982; Vallado, *Fundamentals of Astrodynamics and
Applications*, 4th ed., eq. 3-47):

    θ_GMST = 67310.54841 s + (876600 h + 8640184.812866 s) T + 0.093104 s T² − 6.2e-6 s T³,
    T = (JD_UT1 − 2451545.0) / 36525,

in seconds of time (×15/3600 for degrees). GEI (the manual's inertial frame [IJK], here the
true-of-date equator without precession/nutation, as BETsMA) and the Earth-fixed frame (ITRF,
polar motion ignored) differ by the rotation R₃(θ_GMST) (manual eq. 4).

Orbital elements ↔ position and velocity follow the manual's eqs. 1–3 (perifocal frame rotated by
Ω, i, ω). Undefined angles of circular or equatorial orbits are returned as 0 and the in-plane angle
is carried by the true anomaly (argument of latitude or true longitude).
"""

from __future__ import annotations

import math
from datetime import UTC, datetime

import numpy as np

from baretether.constants import EARTH_ROTATION_RAD_S, MU_EARTH_M3_S2
from baretether.jit import njit

J2000 = datetime(2000, 1, 1, 12, 0, 0, tzinfo=UTC)
"""The time origin: J2000.0 (UTC, JD 2451545.0)."""
SECONDS_PER_JULIAN_CENTURY = 36525.0 * 86400.0


def seconds_since_j2000(epoch: datetime) -> float:
    """UTC seconds from J2000 (naive datetimes are taken as UTC)."""
    if epoch.tzinfo is None:
        epoch = epoch.replace(tzinfo=UTC)
    return (epoch - J2000).total_seconds()


def datetime_from_seconds(t_s: float) -> datetime:
    """The UTC datetime of t seconds since J2000."""
    from datetime import timedelta

    return J2000 + timedelta(seconds=float(t_s))


def julian_date(t_s: float | np.ndarray) -> float | np.ndarray:
    """Julian date (UTC) of t seconds since J2000."""
    return 2451545.0 + np.asarray(t_s) / 86400.0


def decimal_year(t_s: float) -> float:
    """Calendar year with its fraction (e.g. 2013.5), for slowly varying models (debris, IGRF)."""
    epoch = datetime_from_seconds(t_s)
    start = datetime(epoch.year, 1, 1, tzinfo=UTC)
    end = datetime(epoch.year + 1, 1, 1, tzinfo=UTC)
    return epoch.year + (epoch - start).total_seconds() / (end - start).total_seconds()


@njit(cache=True, refcount=False)
def gmst_rad(t_s: float) -> float:
    """Greenwich mean sidereal time [rad] at t seconds since J2000 (IAU-1982)."""
    T = t_s / SECONDS_PER_JULIAN_CENTURY
    seconds = (
        67310.54841
        + (876600.0 * 3600.0 + 8640184.812866) * T
        + 0.093104 * T * T
        - 6.2e-6 * T * T * T
    )
    return (seconds % 86400.0) / 86400.0 * 2.0 * math.pi


@njit(cache=True)
def gei_to_ecef(vec: np.ndarray, t_s: float) -> np.ndarray:
    """Rotate a GEI vector into the Earth-fixed frame: R₃(θ_GMST)."""
    th = gmst_rad(t_s)
    c, s = math.cos(th), math.sin(th)
    out = np.empty(3)
    out[0] = c * vec[0] + s * vec[1]
    out[1] = -s * vec[0] + c * vec[1]
    out[2] = vec[2]
    return out


@njit(cache=True)
def ecef_to_gei(vec: np.ndarray, t_s: float) -> np.ndarray:
    """Rotate an Earth-fixed vector into GEI: R₃(−θ_GMST)."""
    th = gmst_rad(t_s)
    c, s = math.cos(th), math.sin(th)
    out = np.empty(3)
    out[0] = c * vec[0] - s * vec[1]
    out[1] = s * vec[0] + c * vec[1]
    out[2] = vec[2]
    return out


@njit(cache=True)
def geocentric(ecef: np.ndarray) -> tuple[float, float, float]:
    """(radius [m], geocentric latitude [rad], east longitude [rad] in (−π, π]) (manual eq. 4)."""
    r = math.sqrt(ecef[0] ** 2 + ecef[1] ** 2 + ecef[2] ** 2)
    return r, math.asin(ecef[2] / r), math.atan2(ecef[1], ecef[0])


def local_solar_time_h(t_s: float, longitude_rad: float) -> float:
    """Mean local solar time [h]: UT + longitude/15°."""
    ut_h = ((t_s + 43200.0) % 86400.0) / 3600.0  # J2000 is at 12:00 UT
    return (ut_h + math.degrees(longitude_rad) / 15.0) % 24.0


@njit(cache=True)
def corotation_velocity(r: np.ndarray) -> np.ndarray:
    """ω_E × r (GEI): the velocity of the corotating plasma and atmosphere (manual eq. 11)."""
    out = np.empty(3)
    out[0] = -EARTH_ROTATION_RAD_S * r[1]
    out[1] = EARTH_ROTATION_RAD_S * r[0]
    out[2] = 0.0
    return out


def elements_to_state(
    a_m: float,
    e: float,
    i_rad: float,
    raan_rad: float,
    argp_rad: float,
    nu_rad: float,
    mu: float = MU_EARTH_M3_S2,
) -> tuple[np.ndarray, np.ndarray]:
    """(r, v) in GEI [m, m/s] from classical elements (manual eqs. 1–3)."""
    p = a_m * (1.0 - e * e)
    r_pqw = np.array([p * math.cos(nu_rad), p * math.sin(nu_rad), 0.0]) / (
        1.0 + e * math.cos(nu_rad)
    )
    v_pqw = math.sqrt(mu / p) * np.array([-math.sin(nu_rad), e + math.cos(nu_rad), 0.0])
    R = _perifocal_to_gei(i_rad, raan_rad, argp_rad)
    return R @ r_pqw, R @ v_pqw


def _perifocal_to_gei(i: float, raan: float, argp: float) -> np.ndarray:
    """The matrix R of manual eq. 3."""
    cO, sO, cw, sw, ci, si = (
        math.cos(raan),
        math.sin(raan),
        math.cos(argp),
        math.sin(argp),
        math.cos(i),
        math.sin(i),
    )
    return np.array(
        [
            [cO * cw - sO * sw * ci, -cO * sw - sO * cw * ci, sO * si],
            [sO * cw + cO * sw * ci, -sO * sw + cO * cw * ci, -cO * si],
            [sw * si, cw * si, ci],
        ]
    )


def state_to_elements(
    r: np.ndarray, v: np.ndarray, mu: float = MU_EARTH_M3_S2
) -> tuple[float, float, float, float, float, float]:
    """(a, e, i, Ω, ω, ν) from GEI position and velocity; angles in [0, 2π).

    Circular orbits (e < 1e-11): ω = 0 and ν is the argument of latitude; equatorial orbits
    (sin i < 1e-11): Ω = 0 and ω is measured from the x axis (the manual's DROMO convention,
    §0.7.3: 'DROMO sets Ω = 0 for equatorial orbits').
    """
    return _elements(np.asarray(r, dtype=float), np.asarray(v, dtype=float), mu)


@njit(cache=True, refcount=False)
def inclination_of(normal_z: float) -> float:
    """The inclination i = arccos(ĥ_z) [rad] from the orbit normal's z component (GEI; clipped
    to [−1, 1] against rounding): the one formula every propagator, driver and element set
    uses."""
    return math.acos(min(1.0, max(-1.0, normal_z)))


@njit(cache=True)
def elements_of_states(r: np.ndarray, v: np.ndarray, mu: float = MU_EARTH_M3_S2) -> np.ndarray:
    """:func:`state_to_elements` for many states: rows (a, e, i, Ω, ω, ν)."""
    out = np.empty((r.shape[0], 6))
    for k in range(r.shape[0]):
        out[k, 0], out[k, 1], out[k, 2], out[k, 3], out[k, 4], out[k, 5] = _elements(r[k], v[k], mu)
    return out


@njit(cache=True)
def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    out = np.empty(3)
    out[0] = a[1] * b[2] - a[2] * b[1]
    out[1] = a[2] * b[0] - a[0] * b[2]
    out[2] = a[0] * b[1] - a[1] * b[0]
    return out


@njit(cache=True)
def _elements(
    r: np.ndarray, v: np.ndarray, mu: float
) -> tuple[float, float, float, float, float, float]:
    rn = math.sqrt(r[0] ** 2 + r[1] ** 2 + r[2] ** 2)
    vn = math.sqrt(v[0] ** 2 + v[1] ** 2 + v[2] ** 2)
    h = _cross(r, v)
    hn = math.sqrt(h[0] ** 2 + h[1] ** 2 + h[2] ** 2)
    e_vec = _cross(v, h) / mu - r / rn
    e = math.sqrt(e_vec[0] ** 2 + e_vec[1] ** 2 + e_vec[2] ** 2)
    a = -mu / (2.0 * (vn * vn / 2.0 - mu / rn))
    i = inclination_of(h[2] / hn)
    node = np.array([-h[1], h[0], 0.0])
    nn = math.sqrt(node[0] ** 2 + node[1] ** 2)
    tiny = 1e-11
    if nn / hn < tiny:
        raan = 0.0
        node_dir = np.array([1.0, 0.0, 0.0])
    else:
        node_dir = node / nn
        raan = math.atan2(node_dir[1], node_dir[0])
    k = h / hn
    q = _cross(k, node_dir)
    if e < tiny:
        argp = 0.0
        nu = math.atan2(np.dot(r, q), np.dot(r, node_dir))
    else:
        argp = math.atan2(np.dot(e_vec, q), np.dot(e_vec, node_dir))
        nu = math.atan2(np.dot(_cross(e_vec, r), k) / e, np.dot(e_vec, r) / e)
    two_pi = 2.0 * math.pi
    return a, e, i, raan % two_pi, argp % two_pi, nu % two_pi
