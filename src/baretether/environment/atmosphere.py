"""Air density from NRLMSIS 2.1 (``pymsis``) as a function of date, position and the solar and
geomagnetic indices, from one cached representation; and the manual's fit.

pymsis downloads a space-weather file when F10.7, F10.7a or Ap is missing; every call here passes
all three explicitly, so it never touches the network (tested with the network disabled). MSIS
runs in its default daily-Ap mode (switch 9 = 1: only the daily Ap of the 7-element ap array is
used), so the daily Ap is the geomagnetic driver.

:class:`AtmosphereModel` needs no per-mission build: ln ρ is tabulated once as a sum of three
parts, each a multilinear table (numba look-up in :func:`air_density`):

    ln ρ(d, t, λ, φ, h; F, F̄, Ap) ≈ T(d, LST, λ, φ, h; F̄)                  at F = F̄, Ap = 7
                                    + (F − F̄) · S±(season, LST, λ, φ, h; F̄)
                                    + g(Ap; h, F̄) · P(season, LST, λ, φ, h; F̄)

with d the day of year (12 mid-month nodes, periodic), LST the local solar time (1.5 h), λ the
longitude at fixed LST (30°: what remains of MSIS' UT/longitude terms once LST is taken out —
6 % RMS if ignored, measured), φ the latitude (10°), h the altitude (every 10 km to 200 km,
20 km to 600 km, 30 km to 1500 km; above, ln ρ continues with the top scale height), F̄ the
81-day F10.7a (six levels 65–280 sfu, linear in between and beyond), F the previous day's
F10.7 and S± the one-sided sensitivities to it (±25 sfu, four seasons), P the pattern of the
Ap response (ln ρ(Ap = 48) − ln ρ(7), four seasons, three F̄ levels) and g(Ap) its global
mean factor ⟨ln ρ(Ap) − ln ρ(7)⟩/⟨ln ρ(48) − ln ρ(7)⟩ on ten Ap levels (0–300). The split is a
modelling choice: its error against direct pymsis calls with the same indices is measured in
docs/validation.md and the tests. On disk the tables are float16 (ln ρ as departures from its
mean profile: 0.2 % resolution), in use float32.

:func:`fit_density_profile` is the manual's fast option (eq. 40): ρ = exp(p₀ + p₁H + p₂H² + p₃H³),
fitted by least squares to the global, day-averaged MSIS profile for one solar activity level.
"""

from __future__ import annotations

import math
import subprocess
import sys
from collections.abc import Callable
from dataclasses import dataclass
from datetime import UTC, datetime, timedelta
from typing import NamedTuple

import numpy as np

from baretether.cache import shared_arrays, shared_entry_exists
from baretether.constants import JULIAN_YEAR_DAYS
from baretether.environment.solar import SolarDrivers
from baretether.environment.time import seconds_since_j2000
from baretether.jit import njit


def msis_density(
    times: np.ndarray,
    lons_deg: np.ndarray,
    lats_deg: np.ndarray,
    alts_km: np.ndarray,
    f107: float,
    f107a: float,
    ap: float,
) -> np.ndarray:
    """Total mass density [kg/m³] from NRLMSIS 2.1 on the grid (times × lons × lats × alts), with
    explicit indices (never the network)."""
    import pymsis

    times = np.atleast_1d(np.asarray(times, dtype="datetime64[s]"))
    n = times.size
    out = pymsis.calculate(
        times,
        np.atleast_1d(lons_deg),
        np.atleast_1d(lats_deg),
        np.atleast_1d(alts_km),
        f107s=np.full(n, f107),
        f107as=np.full(n, f107a),
        aps=np.full((n, 7), ap),
        version=2.1,
    )
    return np.asarray(out[..., 0], dtype=float)  # index 0: total mass density


DOY_NODES = 15.0 + 365.0 / 12.0 * np.arange(12)
LST_STEP_H = 1.5
LON_STEP_DEG = 30.0
LAT_STEP_DEG = 10.0
ALT_SEGMENTS_KM = ((100.0, 10.0), (200.0, 20.0), (600.0, 30.0))
"""Altitude nodes: from each start, every step, to the next start; the last to ALT_TOP_KM."""
ALT_TOP_KM = 1500.0
FA_LEVELS = np.array([65.0, 90.0, 120.0, 160.0, 210.0, 280.0])
AP_FA_LEVELS = np.array([65.0, 140.0, 250.0])
AP_LEVELS = np.array([0.0, 3.0, 7.0, 15.0, 27.0, 48.0, 80.0, 132.0, 207.0, 300.0])
AP_REF = 7.0
AP_PATTERN = 48.0
DELTA_F = 25.0
SEASON_DOYS = np.array([80.0, 172.0, 266.0, 355.0])
MODEL_VERSION = "atmosphere-model-4"


class AtmosphereKernel(NamedTuple):
    """What :func:`air_density` needs: tables of ln ρ and its corrections (axes in the module
    doc) and the daily indices."""

    base: np.ndarray  # float32 (doy, LST, lon, lat, alt, F̄): ln ρ at F = F̄, Ap = AP_REF
    f_up: np.ndarray  # float32 (season, LST, lon, lat, alt, F̄): ∂ln ρ/∂F for F > F̄ [1/sfu]
    f_down: np.ndarray  # float32 (same): for F < F̄
    ap_pattern: np.ndarray  # float32 (season, LST, lon, lat, alt, F̄ₐ): ln ρ(48) − ln ρ(7)
    ap_shape: np.ndarray  # float64 (Ap level, alt, F̄ₐ): g(Ap), the pattern's global factor
    fa_levels: np.ndarray
    ap_fa_levels: np.ndarray
    ap_levels: np.ndarray
    indices: np.ndarray  # float64 (day, 3): F10.7 of the day before, F10.7a, Ap
    t_first: float  # s since J2000 of 00:00 UT of the first day


def _altitudes_km() -> np.ndarray:
    ends = [start for start, _ in ALT_SEGMENTS_KM[1:]] + [ALT_TOP_KM + 1e-9]
    return np.concatenate(
        [
            np.arange(start, end, step)
            for (start, step), end in zip(ALT_SEGMENTS_KM, ends, strict=True)
        ]
    )


@njit(cache=True, inline="always")
def _altitude_index(h_km: float) -> float:
    """Fractional index of h on the nodes of :func:`_altitudes_km` (10/20/30 km steps)."""
    if h_km < 200.0:
        return (h_km - 100.0) / 10.0
    if h_km < 600.0:
        return 10.0 + (h_km - 200.0) / 20.0
    return 30.0 + (h_km - 600.0) / 30.0


def _axes() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    lst = np.arange(0.0, 24.0 - 1e-9, LST_STEP_H)
    lons = np.arange(0.0, 360.0 - 1e-9, LON_STEP_DEG)
    lats = np.arange(-90.0, 90.0 + 1e-9, LAT_STEP_DEG)
    return lst, lons, lats, _altitudes_km()


def _times(doy: float, uts_h: np.ndarray) -> np.ndarray:
    """Times of 2001 at the UTs of the day nearest ``doy`` (the UT must be exact: the table's
    local times depend on it; half a day of error in the season is negligible)."""
    base = np.datetime64("2001-01-01T00:00:00") + np.timedelta64(int(round(doy - 1)), "D")
    return base + (uts_h * 3600.0).astype("timedelta64[s]")


def _msis_grid(doy: float, f: float, fa: float, ap: float) -> np.ndarray:
    """ln ρ on the LST × lon × lat × alt grid at one day of year (the UT of each point is
    LST − λ/15), one pymsis call."""
    import pymsis

    lst, lons, lats, alts = _axes()
    g_lst, g_lon, g_lat, g_alt = np.meshgrid(lst, lons, lats, alts, indexing="ij")
    times = _times(doy, ((g_lst - g_lon / 15.0) % 24.0).ravel())
    n = times.size
    out = pymsis.calculate(
        times,
        g_lon.ravel(),
        g_lat.ravel(),
        g_alt.ravel(),
        f107s=np.full(n, f),
        f107as=np.full(n, fa),
        aps=np.full((n, 7), ap),
        version=2.1,
    )
    return np.log(np.asarray(out[:, 0], dtype=float)).reshape(g_lst.shape)


def build_density_tables(progress: Callable[[float], None] | None = None) -> dict[str, np.ndarray]:
    """Evaluate MSIS on the tables of the module doc (about half a minute)."""
    lst, lons, lats, alts = _axes()
    grid = (lst.size, lons.size, lats.size, alts.size)
    steps = DOY_NODES.size * FA_LEVELS.size + SEASON_DOYS.size * (
        2 * FA_LEVELS.size + 2 * AP_FA_LEVELS.size
    )
    done = 0

    def tick() -> None:
        nonlocal done
        done += 1
        if progress:
            progress(done / steps)

    base = np.empty((DOY_NODES.size, *grid, FA_LEVELS.size))
    for i, doy in enumerate(DOY_NODES):
        for k, fa in enumerate(FA_LEVELS):
            base[i, ..., k] = _msis_grid(doy, fa, fa, AP_REF)
            tick()
    f_up = np.empty((SEASON_DOYS.size, *grid, FA_LEVELS.size))
    f_down = np.empty_like(f_up)
    pattern = np.empty((SEASON_DOYS.size, *grid, AP_FA_LEVELS.size))
    for i, doy in enumerate(SEASON_DOYS):
        for k, fa in enumerate(FA_LEVELS):
            ref = _msis_grid(doy, fa, fa, AP_REF)
            f_up[i, ..., k] = (_msis_grid(doy, fa + DELTA_F, fa, AP_REF) - ref) / DELTA_F
            tick()
            f_down[i, ..., k] = (ref - _msis_grid(doy, fa - DELTA_F, fa, AP_REF)) / DELTA_F
            tick()
        for k, fa in enumerate(AP_FA_LEVELS):
            ref = _msis_grid(doy, fa, fa, AP_REF)
            tick()
            pattern[i, ..., k] = _msis_grid(doy, fa, fa, AP_PATTERN) - ref
            tick()
    shape = _ap_shape()
    # ln ρ is stored as float16 departures from its mean over everything but (alt, F̄): 0.2 %
    mean = base.mean(axis=(0, 1, 2, 3))
    return {
        "base_mean": mean,
        "base_half": (base - mean).astype(np.float16),
        "f_up": f_up.astype(np.float16),
        "f_down": f_down.astype(np.float16),
        "ap_pattern": pattern.astype(np.float16),
        "ap_shape": shape,
    }


def _ap_shape() -> np.ndarray:
    """g(Ap; h, F̄ₐ) = ⟨ln ρ(Ap) − ln ρ(7)⟩ / ⟨ln ρ(48) − ln ρ(7)⟩, the mean over the globe
    (lat 60°S–60°N, LST, two seasons) at each altitude and F̄ₐ."""
    import pymsis

    lst, lons, _lats, alts = _axes()
    shape = np.empty((AP_LEVELS.size, alts.size, AP_FA_LEVELS.size))
    doys, lsts, lons_s, lats_s = np.meshgrid(
        (80.0, 172.0), lst[::2], lons[::3], np.arange(-60.0, 61.0, 20.0), indexing="ij"
    )
    sample_times = np.concatenate(
        [
            _times(d, np.array([(t - o / 15.0) % 24.0]))
            for d, t, o in zip(doys.ravel(), lsts.ravel(), lons_s.ravel(), strict=True)
        ]
    )
    n = sample_times.size

    def mean_ln(fa: float, ap: float) -> np.ndarray:
        out = pymsis.calculate(
            np.repeat(sample_times, alts.size),
            np.repeat(lons_s.ravel(), alts.size),
            np.repeat(lats_s.ravel(), alts.size),
            np.tile(alts, n),
            f107s=np.full(n * alts.size, fa),
            f107as=np.full(n * alts.size, fa),
            aps=np.full((n * alts.size, 7), ap),
            version=2.1,
        )
        return np.log(np.asarray(out[:, 0], float)).reshape(n, alts.size).mean(axis=0)

    for k, fa in enumerate(AP_FA_LEVELS):
        ref = mean_ln(fa, AP_REF)
        unit = mean_ln(fa, AP_PATTERN) - ref
        for j, ap in enumerate(AP_LEVELS):
            shape[j, :, k] = (mean_ln(fa, ap) - ref) / unit
    return shape


TABLES_KIND = "atmosphere-model"


def density_tables(progress: Callable[[float], None] | None = None) -> dict[str, np.ndarray]:
    """The cached tables (built on first use, about half a minute; never again; loaded once per
    process), float32 (ap_shape float64)."""

    def in_use(stored: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        base = stored["base_half"].astype(np.float32) + stored["base_mean"].astype(np.float32)
        return {
            "base": np.ascontiguousarray(base),
            "f_up": stored["f_up"].astype(np.float32),
            "f_down": stored["f_down"].astype(np.float32),
            "ap_pattern": stored["ap_pattern"].astype(np.float32),
            "ap_shape": stored["ap_shape"].astype(float),
        }

    return shared_arrays(
        TABLES_KIND,
        _table_inputs(),
        lambda: build_density_tables(progress),
        label="atmosphere (NRLMSIS 2.1 density tables)",
        convert=in_use,
    )


_background_build: subprocess.Popen[bytes] | None = None


def build_tables_in_background() -> bool:
    """Start building the density tables in a process of their own, unless they are cached or
    this process already started one; returns whether it started. For a mission that needs them
    only later (a run without drag descending to re-entry turns drag on below its final
    altitude): the tables are then built on the second core while this process compiles its
    kernels and flies, instead of after (issue 40, item 3). The cache's build lock makes a
    process that needs them meanwhile wait for that build, named, and load it."""
    global _background_build
    if _background_build is not None or shared_entry_exists(TABLES_KIND, _table_inputs()):
        return False
    code = f"from {__name__} import density_tables; density_tables()"
    _background_build = subprocess.Popen(
        [sys.executable, "-c", code], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    return True


def _table_inputs() -> dict[str, object]:
    """What the tables are computed from (their cache key)."""
    return {
        "version": MODEL_VERSION,
        "doy": DOY_NODES.tolist(),
        "lst": LST_STEP_H,
        "lon": LON_STEP_DEG,
        "lat": LAT_STEP_DEG,
        "alt": _altitudes_km().tolist(),
        "fa": FA_LEVELS.tolist(),
        "ap_fa": AP_FA_LEVELS.tolist(),
        "ap": AP_LEVELS.tolist(),
        "ap_ref": AP_REF,
        "ap_pattern": AP_PATTERN,
        "delta_f": DELTA_F,
    }


@dataclass(frozen=True)
class AtmosphereModel:
    """ρ at any date, position and indices (module doc): a thin wrapper of the kernel."""

    kernel: AtmosphereKernel

    @classmethod
    def build(
        cls, drivers: SolarDrivers, progress: Callable[[float], None] | None = None
    ) -> AtmosphereModel:
        tables = density_tables(progress)
        first = drivers.first_day
        indices = np.ascontiguousarray(
            np.column_stack([drivers.msis_f107, drivers.msis_f107a, drivers.msis_ap]), float
        )
        kernel = AtmosphereKernel(
            tables["base"],
            tables["f_up"],
            tables["f_down"],
            tables["ap_pattern"],
            tables["ap_shape"],
            FA_LEVELS.copy(),
            AP_FA_LEVELS.copy(),
            AP_LEVELS.copy(),
            indices,
            seconds_since_j2000(datetime(first.year, first.month, first.day, tzinfo=UTC)),
        )
        return cls(kernel)

    @classmethod
    def empty(cls) -> AtmosphereModel:
        """A placeholder with the kernel's types (missions without drag never call it)."""
        six = np.zeros((2, 2, 2, 2, 2, 2), dtype=np.float32)
        kernel = AtmosphereKernel(
            six,
            six,
            six,
            six,
            np.zeros((2, 2, 2)),
            FA_LEVELS.copy(),
            AP_FA_LEVELS.copy(),
            AP_LEVELS.copy(),
            np.zeros((1, 3)),
            0.0,
        )
        return cls(kernel)

    def density(self, t_s: float, lat_rad: float, lon_rad: float, alt_m: float) -> float:
        """ρ [kg/m³] at a time, geocentric latitude, east longitude and altitude."""
        return air_density(self.kernel, t_s, lat_rad, lon_rad, alt_m)

    def at_many(
        self, t: np.ndarray, lat: np.ndarray, lon: np.ndarray, alt: np.ndarray
    ) -> np.ndarray:
        return air_density_many(self.kernel, t, lat, lon, alt)


@njit(cache=True, inline="always")
def _clamped(f: float, n: int) -> tuple[int, float]:
    """Index and weight on a non-periodic axis of n nodes (clamped)."""
    if f <= 0.0:
        return 0, 0.0
    if f >= n - 1:
        return n - 2, 1.0
    i = int(math.floor(f))
    return i, f - i


@njit(cache=True, inline="always")
def _levels(x: float, levels: np.ndarray) -> tuple[int, float]:
    """Index and weight on an irregular axis, linear extrapolation beyond its ends."""
    n = levels.size
    i = 0
    while i < n - 2 and x > levels[i + 1]:
        i += 1
    return i, (x - levels[i]) / (levels[i + 1] - levels[i])


@njit(cache=True, inline="always")
def _periodic(f: float, n: int) -> tuple[int, int, float]:
    i = int(math.floor(f))
    w = f - i
    i %= n
    return i, (i + 1) % n, w


@njit(cache=True, refcount=False)
def _lookup6(
    tab: np.ndarray,
    t0: int,
    t1: int,
    wt: float,
    l0: int,
    l1: int,
    wl: float,
    o0: int,
    o1: int,
    wo: float,
    la: int,
    wla: float,
    h: int,
    wh: float,
    k: int,
    wk: float,
) -> float:
    """Multilinear value of a (time, LST, lon, lat, alt, level) table at prepared indices."""
    acc = 0.0
    for i in range(2):
        w1 = wt if i else 1.0 - wt
        ti = t1 if i else t0
        for j in range(2):
            w2 = w1 * (wl if j else 1.0 - wl)
            lj = l1 if j else l0
            for o in range(2):
                w3 = w2 * (wo if o else 1.0 - wo)
                oo = o1 if o else o0
                for p in range(2):
                    w4 = w3 * (wla if p else 1.0 - wla)
                    for q in range(2):
                        w5 = w4 * (wh if q else 1.0 - wh)
                        row = tab[ti, lj, oo, la + p, h + q]
                        acc += w5 * ((1.0 - wk) * row[k] + wk * row[k + 1])
    return acc


@njit(cache=True, refcount=False)
def air_density(atm: AtmosphereKernel, t: float, lat: float, lon: float, alt_m: float) -> float:
    """ρ [kg/m³] from the tables of the module doc at time t [s since J2000], geocentric
    latitude, east longitude [rad] and altitude [m]."""
    s = t - atm.t_first
    n_days = atm.indices.shape[0]
    day = min(max(int(math.floor(s / 86400.0)), 0), n_days - 1)
    f_prev = atm.indices[day, 0]
    fa = atm.indices[day, 1]
    ap = atm.indices[day, 2]
    seconds = t + 43200.0  # J2000 is 12:00 UT
    ut_h = (seconds - math.floor(seconds / 86400.0) * 86400.0) / 3600.0
    # the day of year from 2000-01-01 (drifts < 1 day in 4 years)
    doy = ((t / 86400.0 + 0.5) % JULIAN_YEAR_DAYS) + 1.0
    lon_deg = math.degrees(lon) % 360.0
    lst = (ut_h + lon_deg / 15.0) % 24.0
    n_doy, n_lst, n_lon, n_lat, n_alt, _ = atm.base.shape
    d0, d1, wd = _periodic((doy - 15.0) / (365.0 / n_doy), n_doy)
    l0, l1, wl = _periodic(lst / (24.0 / n_lst), n_lst)
    o0, o1, wo = _periodic(lon_deg / (360.0 / n_lon), n_lon)
    la, wla = _clamped((math.degrees(lat) + 90.0) / (180.0 / (n_lat - 1)), n_lat)
    fh = _altitude_index(alt_m / 1e3)
    if fh > n_alt - 1:  # continue with the top scale height
        a0, wa = n_alt - 2, 1.0 + (fh - (n_alt - 1))
    else:
        a0, wa = _clamped(fh, n_alt)
    k0, wk = _levels(fa, atm.fa_levels)
    n_season = atm.f_up.shape[0]
    s0, s1, ws = _periodic((doy - 80.0) / (JULIAN_YEAR_DAYS / n_season), n_season)
    ln_rho = _lookup6(atm.base, d0, d1, wd, l0, l1, wl, o0, o1, wo, la, wla, a0, wa, k0, wk)
    slopes = atm.f_up if f_prev >= fa else atm.f_down
    ln_rho += (f_prev - fa) * _lookup6(
        slopes, s0, s1, ws, l0, l1, wl, o0, o1, wo, la, wla, a0, wa, k0, wk
    )
    # daily Ap: the pattern at Ap = 48 times its global factor g(Ap) (clamped to the levels)
    n_ap = atm.ap_levels.size
    apc = min(max(ap, atm.ap_levels[0]), atm.ap_levels[n_ap - 1])
    j0, wj = _levels(apc, atm.ap_levels)
    m0, wm = _levels(fa, atm.ap_fa_levels)
    wm = min(max(wm, 0.0), 1.0)
    ah, wah = _clamped(fh, n_alt)
    g = 0.0
    for i in range(2):
        for q in range(2):
            for r in range(2):
                g += (
                    (wj if i else 1.0 - wj)
                    * (wah if q else 1.0 - wah)
                    * (wm if r else 1.0 - wm)
                    * atm.ap_shape[j0 + i, ah + q, m0 + r]
                )
    pattern = _lookup6(atm.ap_pattern, s0, s1, ws, l0, l1, wl, o0, o1, wo, la, wla, ah, wah, m0, wm)
    return math.exp(ln_rho + g * pattern)


@njit(cache=True)
def air_density_many(
    atm: AtmosphereKernel, t: np.ndarray, lat: np.ndarray, lon: np.ndarray, alt: np.ndarray
) -> np.ndarray:
    """:func:`air_density` at many points."""
    out = np.empty(t.size)
    for k in range(t.size):
        out[k] = air_density(atm, t[k], lat[k], lon[k], alt[k])
    return out


def fit_density_profile(
    f107: float,
    f107a: float,
    ap: float,
    when: datetime,
    alt_min_km: float = 150.0,
    alt_max_km: float = 900.0,
) -> tuple[np.ndarray, float]:
    """(p₀..p₃, RMS error of ln ρ) of the manual's eq. 40, H in km, fitted to the MSIS density
    averaged over latitude (area-weighted), longitude and one day of UT."""
    alts = np.arange(alt_min_km, alt_max_km + 1e-9, 10.0)
    lats = np.arange(-85.0, 86.0, 10.0)
    lons = np.arange(0.0, 360.0, 30.0)
    base = when.replace(tzinfo=None)
    times = np.array([np.datetime64(base + timedelta(hours=h)) for h in range(0, 24, 3)])
    rho = msis_density(times, lons, lats, alts, f107, f107a, ap)  # (t, lon, lat, alt)
    w = np.cos(np.radians(lats))[None, None, :, None]
    mean = (rho * w).sum(axis=(0, 1, 2)) / (w.sum() * times.size * lons.size)
    coef = np.polynomial.polynomial.polyfit(alts, np.log(mean), 3)
    resid = np.polynomial.polynomial.polyval(alts, coef) - np.log(mean)
    return coef, float(np.sqrt(np.mean(resid**2)))


@njit(cache=True)
def fitted_density(coef: np.ndarray, alt_m: float) -> float:
    """ρ = exp(p₀ + p₁H + p₂H² + p₃H³), H in km (manual eq. 40)."""
    h = alt_m / 1e3
    return math.exp(coef[0] + h * (coef[1] + h * (coef[2] + h * coef[3])))
