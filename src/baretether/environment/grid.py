"""The (date, UT, altitude, latitude, longitude) grids shared by the ionosphere and atmosphere
tables, and their multilinear look-up (numba)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from numba import njit


@njit(cache=True, inline="always")
def _axis(f: float, n: int) -> tuple[int, float]:
    """Clamped index and weight on a non-periodic axis."""
    if f <= 0.0:
        return 0, 0.0
    if f >= n - 1:
        return max(n - 2, 0), 1.0 if n > 1 else 0.0
    i = int(math.floor(f))
    return i, f - i


@njit(cache=True)
def lookup_log_grid(
    values: np.ndarray,
    t0: float,
    dt_date: float,
    alt0: float,
    dalt: float,
    lat0: float,
    dlat: float,
    lon0: float,
    dlon: float,
    t_s: float,
    lat_rad: float,
    lon_rad: float,
    alt_m: float,
    extrapolate_top: bool,
) -> float:
    """exp of the multilinear interpolation of a logarithmic table ``values[date, UT, altitude,
    latitude, longitude]``: dates from t0 every dt_date seconds (clamped), UT periodic over a
    day, altitude from alt0 every dalt (clamped; or, with ``extrapolate_top``, continued
    linearly above the grid, i.e. with the top scale height), latitude from lat0 (clamped),
    longitude periodic from lon0."""
    n_d, n_u, n_a, n_la, n_lo = values.shape
    i_d, w_d = _axis((t_s - t0) / dt_date, n_d)
    if n_d == 1:
        i_d, w_d = 0, 0.0
    ut = ((t_s + 43200.0) % 86400.0) / 86400.0 * n_u  # J2000 is 12:00 UT
    i_u = int(math.floor(ut)) % n_u
    w_u = ut - math.floor(ut)
    fa = (alt_m - alt0) / dalt
    i_a, w_a = _axis(fa, n_a)
    if extrapolate_top and fa > n_a - 1:
        i_a, w_a = n_a - 2, 1.0 + (fa - (n_a - 1))
    i_la, w_la = _axis((lat_rad - lat0) / dlat, n_la)
    lo = ((lon_rad - lon0) % (2.0 * math.pi)) / dlon
    i_lo = int(math.floor(lo)) % n_lo
    w_lo = lo - math.floor(lo)
    acc = 0.0
    for a in range(2):
        wa = w_d if a else 1.0 - w_d
        if wa == 0.0:
            continue
        d = min(i_d + a, n_d - 1)
        for b in range(2):
            wb = wa * (w_u if b else 1.0 - w_u)
            u = (i_u + b) % n_u
            for c in range(2):
                wc = wb * (w_a if c else 1.0 - w_a)
                al = min(i_a + c, n_a - 1)
                for e in range(2):
                    we = wc * (w_la if e else 1.0 - w_la)
                    la = min(i_la + e, n_la - 1)
                    v0 = values[d, u, al, la, i_lo]
                    v1 = values[d, u, al, la, (i_lo + 1) % n_lo]
                    acc += we * ((1.0 - w_lo) * v0 + w_lo * v1)
    return math.exp(acc)


@njit(cache=True)
def lookup_many(
    values: np.ndarray,
    t0: float,
    dt_date: float,
    alt0: float,
    dalt: float,
    lat0: float,
    dlat: float,
    lon0: float,
    dlon: float,
    extrapolate_top: bool,
    t: np.ndarray,
    lat: np.ndarray,
    lon: np.ndarray,
    alt: np.ndarray,
) -> np.ndarray:
    """:func:`lookup_log_grid` at many points (benchmarks, vectorized use)."""
    out = np.empty(t.size)
    for k in range(t.size):
        out[k] = lookup_log_grid(
            values,
            t0,
            dt_date,
            alt0,
            dalt,
            lat0,
            dlat,
            lon0,
            dlon,
            t[k],
            lat[k],
            lon[k],
            alt[k],
            extrapolate_top,
        )
    return out


@dataclass(frozen=True)
class LogGrid:
    """A logarithmic table on (date, UT, altitude, latitude, longitude) and its axes (SI, rad)."""

    values: np.ndarray  # float32 (n_dates, n_ut, n_alt, n_lat, n_lon)
    t0: float  # s since J2000 of the first date node (00:00 UT)
    dt_date: float  # s between date nodes
    alt0: float  # m
    dalt: float
    lat0: float  # rad
    dlat: float
    lon0: float  # rad; longitude is periodic
    dlon: float

    extrapolate_top: ClassVar[bool] = False
    """Continue ln(value) linearly above the top altitude (a scale height) instead of holding."""

    def kernel_args(self) -> tuple:
        """The arguments of :func:`lookup_log_grid` before (t, lat, lon, alt)."""
        return (
            self.values,
            self.t0,
            self.dt_date,
            self.alt0,
            self.dalt,
            self.lat0,
            self.dlat,
            self.lon0,
            self.dlon,
        )

    def at(self, t_s: float, lat_rad: float, lon_rad: float, alt_m: float) -> float:
        return lookup_log_grid(
            *self.kernel_args(), t_s, lat_rad, lon_rad, alt_m, self.extrapolate_top
        )

    def at_many(
        self, t: np.ndarray, lat: np.ndarray, lon: np.ndarray, alt: np.ndarray
    ) -> np.ndarray:
        return lookup_many(*self.kernel_args(), self.extrapolate_top, t, lat, lon, alt)
