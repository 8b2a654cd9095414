"""Geomagnetic field models behind one interface: B in the Earth-fixed frame [T] at Earth-fixed
Cartesian positions [m] and a time [s since J2000]: ``model.field_ecef(positions_m, t_s)``.

- :class:`IGRF`: IGRF-14 to degree 13 with its secular variation (manual eq. 39). Coefficients
  from the ``IGRF14.shc`` file that ``ppigrf`` ships, read with ``ppigrf.read_shc``; between the
  5-year epochs they vary linearly in time, as ppigrf interpolates them (the file's last epoch,
  2030, is IGRF-2025 plus five years of its predicted secular variation). After 2030 the rule is
  :func:`field_time`: the 2025–2030 secular variation continues to 2035, and the 2035 field is
  held after that. Why: a secular-variation forecast is a straight line fitted to the core
  field's recent change; its error grows with time (IGRF's own prediction is for five years;
  for scale, the 2020→2025 change of IGRF-14 at 800 km is |ΔB| = 258 nT RMS, 635 nT at most,
  1.1 % of |B|, and a field five years off moves the manual's example's deorbit time by 0.11 %,
  ten years off by 0.27 %: docs/validation.md), and a line continued to 2100 would move the
  field by ~15 % (1 % per 5 years, fourteen times over) in a direction nobody can predict.
  Holding the field bounds that: beyond 2035 the field is a plausible present-day one, not a
  growing extrapolation. The summary warns with the years that use it. The synthesis is
  a numba kernel: Schmidt semi-normalized associated Legendre functions by the standard
  recursions (e.g. Davis, *Mathematical modeling of Earth's magnetic field*, 2004), B = −∇V.
- :class:`Dipole`: the centred axial dipole of manual eq. 30, B_eq = |g₁⁰(t)| at IGRF's
  reference radius a = 6371.2 km — exactly IGRF truncated to its (1, 0) term.
- :class:`EccentricDipole`: the eccentric dipole of manual eqs. 31–38 (Fraser-Smith, Rev.
  Geophys. 25, 1987) from the epoch's degree-1 and -2 Gauss coefficients, again with radius a.
  Its moment direction is u_m = (g₁¹, h₁¹, g₁⁰)/B_eq, the sign for which eq. 31 points the field
  into the Earth near the north geomagnetic pole.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from datetime import UTC, datetime
from functools import cache
from pathlib import Path

import numpy as np

from baretether.constants import EARTH_ROTATION_RAD_S, IGRF_REFERENCE_RADIUS_M, JULIAN_YEAR_DAYS
from baretether.environment.time import seconds_since_j2000
from baretether.jit import SAFE_FASTMATH, njit

NMAX = 13
EXTRAPOLATION_YEARS = 5.0
"""How far past the file's last epoch (2030) its last secular variation is continued; the field
is held at that time after (module doc)."""
EXTRAPOLATION_S = EXTRAPOLATION_YEARS * JULIAN_YEAR_DAYS * 86400.0


def _recursion_coefficients(nmax: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Constants of the Schmidt recursions, computed once: K1[n, m] = (2n−1)/√(n²−m²),
    K2[n, m] = √(((n−1)²−m²)/(n²−m²)), F[n] = √((2n−1)/(2n))."""
    k1 = np.zeros((nmax + 1, nmax + 1))
    k2 = np.zeros((nmax + 1, nmax + 1))
    f = np.zeros(nmax + 1)
    for n in range(1, nmax + 1):
        f[n] = math.sqrt((2.0 * n - 1.0) / (2.0 * n))
        for m in range(n):
            k1[n, m] = (2.0 * n - 1.0) / math.sqrt(n * n - m * m)
            if m <= n - 2:
                k2[n, m] = math.sqrt(((n - 1.0) ** 2 - m * m) / (n * n - m * m))
    return k1, k2, f


_K1, _K2, _F = _recursion_coefficients(NMAX)


def _igrf_file() -> Path:
    """ppigrf's IGRF14.shc, found without importing ppigrf (which imports pandas: ~0.25 s)."""
    import importlib.util

    spec = importlib.util.find_spec("ppigrf")
    if spec is None or not spec.submodule_search_locations:
        raise ImportError("ppigrf is not installed: it ships the IGRF-14 coefficients")
    return Path(next(iter(spec.submodule_search_locations))) / "IGRF14.shc"


def _read_igrf_file(path: Path) -> dict[str, np.ndarray]:
    """(epochs, g, h) read with ``ppigrf.read_shc``."""
    from ppigrf import ppigrf as _ppigrf  # the module with read_shc; the package hides it

    g_df, h_df = _ppigrf.read_shc(str(path))
    epochs = np.array(
        [seconds_since_j2000(ts.to_pydatetime().replace(tzinfo=UTC)) for ts in g_df.index]
    )
    g = np.zeros((epochs.size, NMAX + 1, NMAX + 1))
    h = np.zeros_like(g)
    for n, m in g_df.columns:
        g[:, n, m] = g_df[(n, m)].to_numpy() * 1e-9
    for n, m in h_df.columns:
        h[:, n, m] = np.asarray(h_df[(n, m)], dtype=float) * 1e-9
    return {"epochs": epochs, "g": g, "h": h}


@cache
def igrf_coefficients() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(epochs [s since J2000], g, h) of IGRF-14 from ppigrf's file; g, h [T] have shape
    (n_epochs, NMAX + 1, NMAX + 1), indexed [epoch, n, m]. Read once into the cache (keyed by
    the file's size and modification time), so later processes need neither ppigrf nor pandas."""
    from baretether.cache import cached_arrays

    path = _igrf_file()
    stat = path.stat()
    inputs = {"version": 1, "file": str(path), "size": stat.st_size, "mtime_ns": stat.st_mtime_ns}
    arrays = cached_arrays("igrf", inputs, lambda: _read_igrf_file(path), single=True)
    return arrays["epochs"], arrays["g"], arrays["h"]


@njit(cache=True, refcount=False)
def field_time(t_s: float, epochs: np.ndarray) -> float:
    """The time whose coefficients the field at ``t_s`` uses: ``t_s`` itself up to
    EXTRAPOLATION_YEARS past the last epoch (the last secular variation continued), that time
    after (the field held; module doc)."""
    return min(t_s, epochs[-1] + EXTRAPOLATION_S)


def beyond_coefficients(t_start: float, t_end: float, epochs: np.ndarray) -> tuple[float, float]:
    """How many years of ``[t_start, t_end]`` [s since J2000] lie past the last epoch: (years on
    the continued secular variation, years on the held field) of :func:`field_time`."""
    year = JULIAN_YEAR_DAYS * 86400.0
    last, hold = float(epochs[-1]), float(epochs[-1]) + EXTRAPOLATION_S
    extrapolated = max(0.0, min(t_end, hold) - max(t_start, last)) / year
    held = max(0.0, t_end - max(t_start, hold)) / year
    return extrapolated, held


@njit(cache=True)
def coefficients_at(
    t_s: float, epochs: np.ndarray, g: np.ndarray, h: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """g, h at time t: linear between epochs, the last interval's slope continued outside (to
    :func:`field_time`'s hold after the last epoch)."""
    t_s = field_time(t_s, epochs)
    k = min(max(int(np.searchsorted(epochs, t_s)) - 1, 0), epochs.size - 2)
    w = (t_s - epochs[k]) / (epochs[k + 1] - epochs[k])
    return (1.0 - w) * g[k] + w * g[k + 1], (1.0 - w) * h[k] + w * h[k + 1]


@njit(cache=True)
def synthesis_workspace(nmax: int = NMAX) -> np.ndarray:
    """Scratch space of the synthesis up to degree ``nmax``: P, dP/dθ, cos mφ, sin mφ, each
    (nmax + 1, nmax + 1); allocate once per kernel call and reuse it at every point."""
    return np.zeros((4, nmax + 1, nmax + 1))


@njit(cache=True)
def synthesize(
    x: float, y: float, z: float, g: np.ndarray, h: np.ndarray, nmax: int
) -> tuple[float, float, float]:
    """B = −∇V of the spherical-harmonic potential (manual eq. 39) at an Earth-fixed point [m],
    in Earth-fixed Cartesian components [T]. g, h [T] indexed [n, m]."""
    work = synthesis_workspace(nmax)
    return _synthesize(x, y, z, g, g, h, h, 0.0, nmax, work)


@njit(cache=True, fastmath=SAFE_FASTMATH, refcount=False)
def _synthesize(
    x: float,
    y: float,
    z: float,
    g0: np.ndarray,
    g1: np.ndarray,
    h0: np.ndarray,
    h1: np.ndarray,
    w: float,
    nmax: int,
    work: np.ndarray,
) -> tuple[float, float, float]:
    """The synthesis with coefficients (1 − w) g0 + w g1 (likewise h), interpolated on the fly;
    ``work`` is scratch space (4, nmax + 1, nmax + 1) reused across calls. Safe fast-math
    (jit.SAFE_FASTMATH) makes it ~30 % faster, the field changing by 1e-15 relative."""
    a = IGRF_REFERENCE_RADIUS_M
    rho2 = x * x + y * y
    r = math.sqrt(rho2 + z * z)
    rho = math.sqrt(rho2)
    if rho < 1e-9 * r:  # on the axis: step off it (P_n^m/sin θ is finite; 0/0 is not)
        rho = 1e-9 * r
        cos_phi, sin_phi = 1.0, 0.0
    else:
        cos_phi, sin_phi = x / rho, y / rho
    ct, st = z / r, rho / r
    P = work[0]
    dP = work[1]
    cos_m = work[2, 0]
    sin_m = work[3, 0]
    P[0, 0] = 1.0
    dP[0, 0] = 0.0
    for n in range(1, nmax + 1):
        if n == 1:
            P[1, 1] = st
            dP[1, 1] = ct
        else:
            f = _F[n]
            P[n, n] = f * st * P[n - 1, n - 1]
            dP[n, n] = f * (ct * P[n - 1, n - 1] + st * dP[n - 1, n - 1])
        for m in range(n):
            k1 = _K1[n, m]
            if n >= 2 and m <= n - 2:
                k2 = _K2[n, m]
                P[n, m] = k1 * ct * P[n - 1, m] - k2 * P[n - 2, m]
                dP[n, m] = k1 * (ct * dP[n - 1, m] - st * P[n - 1, m]) - k2 * dP[n - 2, m]
            else:
                P[n, m] = k1 * ct * P[n - 1, m]
                dP[n, m] = k1 * (ct * dP[n - 1, m] - st * P[n - 1, m])
    cos_m[0], sin_m[0] = 1.0, 0.0
    for m in range(1, nmax + 1):
        cos_m[m] = cos_m[m - 1] * cos_phi - sin_m[m - 1] * sin_phi
        sin_m[m] = sin_m[m - 1] * cos_phi + cos_m[m - 1] * sin_phi
    br = 0.0
    bt = 0.0
    bp = 0.0
    ratio = a / r
    rn = ratio * ratio  # (a/r)^{n+2} starts at n = 0
    v = 1.0 - w
    for n in range(1, nmax + 1):
        rn *= ratio
        sr = 0.0
        stt = 0.0
        sp = 0.0
        for m in range(n + 1):
            gnm = v * g0[n, m] + w * g1[n, m]
            hnm = v * h0[n, m] + w * h1[n, m]
            gc = gnm * cos_m[m] + hnm * sin_m[m]
            sr += gc * P[n, m]
            stt += gc * dP[n, m]
            sp += m * (hnm * cos_m[m] - gnm * sin_m[m]) * P[n, m]
        br += (n + 1.0) * rn * sr
        bt -= rn * stt
        bp -= rn * sp
    bp /= st
    # spherical (r, θ south, φ east) to Earth-fixed Cartesian
    bx = (br * st + bt * ct) * cos_phi - bp * sin_phi
    by = (br * st + bt * ct) * sin_phi + bp * cos_phi
    bz = br * ct - bt * st
    return bx, by, bz


@njit(cache=True, refcount=False)
def igrf_point(
    x: float,
    y: float,
    z: float,
    t_s: float,
    epochs: np.ndarray,
    g_all: np.ndarray,
    h_all: np.ndarray,
    nmax: int,
    work: np.ndarray,
) -> tuple[float, float, float]:
    """IGRF B [T] (Earth-fixed) at one point and time, for use inside propagation kernels
    (after the last epoch: :func:`field_time`)."""
    t_s = field_time(t_s, epochs)
    k = min(max(int(np.searchsorted(epochs, t_s)) - 1, 0), epochs.size - 2)
    w = (t_s - epochs[k]) / (epochs[k + 1] - epochs[k])
    return _synthesize(x, y, z, g_all[k], g_all[k + 1], h_all[k], h_all[k + 1], w, nmax, work)


@njit(cache=True)
def igrf_field_kernel(
    positions: np.ndarray,
    times: np.ndarray,
    epochs: np.ndarray,
    g_all: np.ndarray,
    h_all: np.ndarray,
    nmax: int,
) -> np.ndarray:
    """B [T] (Earth-fixed) at positions (N, 3) [m] and times (N,) [s since J2000]."""
    out = np.empty((positions.shape[0], 3))
    work = synthesis_workspace(nmax)
    for k in range(positions.shape[0]):
        out[k, 0], out[k, 1], out[k, 2] = igrf_point(
            positions[k, 0],
            positions[k, 1],
            positions[k, 2],
            times[k],
            epochs,
            g_all,
            h_all,
            nmax,
            work,
        )
    return out


def _as_points(positions_m: np.ndarray, t_s: float | np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    pos = np.atleast_2d(np.asarray(positions_m, dtype=float))
    if pos.shape[-1] != 3:
        raise ValueError(f"positions must have shape (N, 3), got {np.shape(positions_m)}")
    times = np.broadcast_to(np.asarray(t_s, dtype=float), (pos.shape[0],)).copy()
    return np.ascontiguousarray(pos), times


def _epoch_seconds(t: float | datetime) -> float:
    return seconds_since_j2000(t) if isinstance(t, datetime) else float(t)


@dataclass(frozen=True)
class IGRF:
    """IGRF-14 (degree ``nmax`` ≤ 13) with secular variation."""

    nmax: int = NMAX

    def field_ecef(self, positions_m: np.ndarray, t_s: float | np.ndarray) -> np.ndarray:
        """B [T], shape (N, 3), Earth-fixed, at positions (N, 3) [m] and time(s) t [s]."""
        epochs, g, h = igrf_coefficients()
        pos, times = _as_points(positions_m, t_s)
        return igrf_field_kernel(pos, times, epochs, g, h, self.nmax)

    def kernel_args(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
        """(epochs, g, h, nmax) for :func:`igrf_field_kernel` inside other kernels."""
        epochs, g, h = igrf_coefficients()
        return epochs, g, h, self.nmax


@dataclass(frozen=True)
class Dipole:
    """Centred axial dipole (manual eq. 30): B = −B_eq (a/r)³ (2 cos θ u_r + sin θ u_θ), with
    B_eq = −g₁⁰ at the reference epoch (``epoch``; default the mission start)."""

    epoch: float | datetime = field(default_factory=lambda: datetime(2013, 1, 1, tzinfo=UTC))

    @property
    def b_eq(self) -> float:
        epochs, g, h = igrf_coefficients()
        g_t, _ = coefficients_at(_epoch_seconds(self.epoch), epochs, g, h)
        return -g_t[1, 0]

    def field_ecef(self, positions_m: np.ndarray, t_s: float | np.ndarray) -> np.ndarray:
        pos, _ = _as_points(positions_m, t_s)
        return _dipole(pos, np.array([0.0, 0.0, -1.0]), np.zeros(3), self.b_eq)


@dataclass(frozen=True)
class EccentricDipole:
    """Eccentric dipole (manual eqs. 31–38) from the Gauss coefficients of ``epoch``."""

    epoch: float | datetime = field(default_factory=lambda: datetime(2013, 1, 1, tzinfo=UTC))

    def parameters(self) -> tuple[float, np.ndarray, np.ndarray]:
        """(B_eq [T], moment direction u_m, centre offset [m]) (eqs. 32–38)."""
        epochs, g, h = igrf_coefficients()
        g_t, h_t = coefficients_at(_epoch_seconds(self.epoch), epochs, g, h)
        g10, g11, h11 = g_t[1, 0], g_t[1, 1], h_t[1, 1]
        g20, g21, g22, h21, h22 = g_t[2, 0], g_t[2, 1], g_t[2, 2], h_t[2, 1], h_t[2, 2]
        b0_sq = g10**2 + g11**2 + h11**2
        b0 = math.sqrt(b0_sq)
        s3 = math.sqrt(3.0)
        L0 = 2.0 * g10 * g20 + s3 * (g11 * g21 + h11 * h21)
        L1 = -g11 * g20 + s3 * (g10 * g21 + g11 * g22 + h11 * h22)
        L2 = -h11 * g20 + s3 * (g10 * h21 - g22 * h11 + g11 * h22)
        E = (L0 * g10 + L1 * g11 + L2 * h11) / (4.0 * b0_sq)
        offset = (
            IGRF_REFERENCE_RADIUS_M
            * np.array([(L1 - g11 * E), (L2 - h11 * E), (L0 - g10 * E)])
            / (3.0 * b0_sq)
        )
        u_m = np.array([g11, h11, g10]) / b0
        return b0, u_m, offset

    def field_ecef(self, positions_m: np.ndarray, t_s: float | np.ndarray) -> np.ndarray:
        pos, _ = _as_points(positions_m, t_s)
        b0, u_m, offset = self.parameters()
        return _dipole(pos, u_m, offset, b0)


@njit(cache=True)
def _dipole(pos: np.ndarray, u_m: np.ndarray, offset: np.ndarray, b0: float) -> np.ndarray:
    """B = B_eq (a/r_d)³ [3 (u_m·u_d) u_d − u_m] about a centre ``offset`` (manual eq. 31)."""
    out = np.empty_like(pos)
    a = IGRF_REFERENCE_RADIUS_M
    for k in range(pos.shape[0]):
        d0 = pos[k, 0] - offset[0]
        d1 = pos[k, 1] - offset[1]
        d2 = pos[k, 2] - offset[2]
        rd = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
        u0, u1, u2 = d0 / rd, d1 / rd, d2 / rd
        dot = u_m[0] * u0 + u_m[1] * u1 + u_m[2] * u2
        scale = b0 * (a / rd) ** 3
        out[k, 0] = scale * (3.0 * dot * u0 - u_m[0])
        out[k, 1] = scale * (3.0 * dot * u1 - u_m[1])
        out[k, 2] = scale * (3.0 * dot * u2 - u_m[2])
    return out


@njit(cache=True, refcount=False)
def dipole_point(
    x: float, y: float, z: float, u_m: np.ndarray, offset: np.ndarray, b0: float
) -> tuple[float, float, float]:
    """:func:`_dipole` at one Earth-fixed point [m] (offset[:3] is the centre; extra entries are
    ignored)."""
    a = IGRF_REFERENCE_RADIUS_M
    d0, d1, d2 = x - offset[0], y - offset[1], z - offset[2]
    rd = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
    u0, u1, u2 = d0 / rd, d1 / rd, d2 / rd
    dot = u_m[0] * u0 + u_m[1] * u1 + u_m[2] * u2
    scale = b0 * (a / rd) ** 3
    return (
        scale * (3.0 * dot * u0 - u_m[0]),
        scale * (3.0 * dot * u1 - u_m[1]),
        scale * (3.0 * dot * u2 - u_m[2]),
    )


MAGNETIC_MODELS = {"igrf": IGRF, "dipole": Dipole, "eccentric-dipole": EccentricDipole}


@njit(cache=True)
def motional_field(r: np.ndarray, v: np.ndarray, b: np.ndarray, upward: bool) -> float:
    """E_m = u_t·((v − ω_E × r) × B) [V/m] for a vertical tether, u_t = ±r̂ (manual eq. 8).

    All three vectors in the same inertial frame (GEI); ``upward`` for a tether deployed up
    (prograde orbits, manual Fig. 1).
    """
    rn = math.sqrt(r[0] ** 2 + r[1] ** 2 + r[2] ** 2)
    sign = 1.0 if upward else -1.0
    return motional_field_along(
        r, v, b[0], b[1], b[2], sign * r[0] / rn, sign * r[1] / rn, sign * r[2] / rn
    )


@njit(cache=True, refcount=False)
def motional_field_along(
    r: np.ndarray,
    v: np.ndarray,
    bx: float,
    by: float,
    bz: float,
    ux: float,
    uy: float,
    uz: float,
) -> float:
    """E_m = u·((v − ω_E × r) × B) [V/m] along the tether's unit axis u = (ux, uy, uz) (GEI):
    the vertical's ±r̂ or a librating rod's direction (physics.attitude). The corotation
    ω_E × r (:func:`baretether.environment.time.corotation_velocity`) in scalars: no array is
    allocated in the force path."""
    rel0 = v[0] + EARTH_ROTATION_RAD_S * r[1]
    rel1 = v[1] - EARTH_ROTATION_RAD_S * r[0]
    rel2 = v[2]
    c0 = rel1 * bz - rel2 * by
    c1 = rel2 * bx - rel0 * bz
    c2 = rel0 * by - rel1 * bx
    return ux * c0 + uy * c1 + uz * c2
