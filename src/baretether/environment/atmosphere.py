"""Air density from NRLMSIS 2.1 (``pymsis``), tabulated for propagation, and the manual's fit.

pymsis downloads a space-weather file when F10.7, F10.7a or Ap is missing; every call here passes
all three explicitly (the mission's solar activity), so it never touches the network (tested with
the network disabled).

:class:`AtmosphereTable` evaluates MSIS on (date, UT, altitude, latitude, longitude) grids —
default every 10 days, 2 h, 10 km from 100 to 1000 km, 10° × 20° — caches them on disk and
interpolates ln ρ multilinearly in a numba kernel; above the top level ln ρ continues with the top
scale height, below the bottom level it is held. Air drag is negligible above ~1000 km for these
satellites (BETsMA sets it to zero above 900 km, manual §0.4.2.3).

:func:`fit_density_profile` is the manual's fast option (eq. 40): ρ = exp(p₀ + p₁H + p₂H² + p₃H³),
fitted by least squares to the global, day-averaged MSIS profile for one solar activity level.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from datetime import UTC, date, datetime, timedelta
from typing import ClassVar

import numpy as np
from numba import njit

from baretether.cache import cached_arrays
from baretether.environment.grid import LogGrid
from baretether.environment.solar import SolarActivity
from baretether.environment.time import seconds_since_j2000

GRID_VERSION = "atmosphere-1"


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


@dataclass(frozen=True)
class AtmosphereTable(LogGrid):
    """ln ρ on (date, UT, altitude, latitude, longitude) grids (see module doc)."""

    extrapolate_top: ClassVar[bool] = True

    @classmethod
    def build(
        cls,
        start: datetime,
        f107: float,
        f107a: float,
        ap: float,
        end: datetime | None = None,
        *,
        solar_at: Callable[[date], SolarActivity] | None = None,
        date_step_days: float = 10.0,
        dut_h: float = 2.0,
        dalt_km: float = 10.0,
        alt_min_km: float = 100.0,
        alt_max_km: float = 1000.0,
        dlat_deg: float = 10.0,
        dlon_deg: float = 20.0,
    ) -> AtmosphereTable:
        start = start.astimezone(UTC) if start.tzinfo else start.replace(tzinfo=UTC)
        end = end or start
        day0 = datetime(start.year, start.month, start.day, tzinfo=UTC)
        span = max((end - start).total_seconds() / 86400.0, 0.0)
        n_dates = max(int(math.ceil(span / date_step_days)) + 1, 2 if span > 0 else 1)
        uts = np.arange(0.0, 24.0 - 1e-9, dut_h)
        alts = np.arange(alt_min_km, alt_max_km + 1e-9, dalt_km)
        lats = np.arange(-90.0, 90.0 + 1e-9, dlat_deg)
        lons = np.arange(0.0, 360.0 - 1e-9, dlon_deg)
        layers = []
        for k in range(n_dates):
            day = day0 + timedelta(days=round(k * date_step_days))
            if solar_at is not None:  # daily indices from a space-weather file
                level = solar_at(day.date())
                f107, f107a, ap = level.f107, level.f107a, level.ap
            inputs = {
                "version": GRID_VERSION,
                "day": day.date().isoformat(),
                "f107": f107,
                "f107a": f107a,
                "ap": ap,
                "ut": dut_h,
                "alt": [alt_min_km, alt_max_km, dalt_km],
                "lat": dlat_deg,
                "lon": dlon_deg,
            }

            def build_day(
                day: datetime = day, f107: float = f107, f107a: float = f107a, ap: float = ap
            ) -> dict[str, np.ndarray]:
                times = np.array(
                    [np.datetime64(day.replace(tzinfo=None) + timedelta(hours=u)) for u in uts]
                )
                rho = msis_density(times, lons, lats, alts, f107, f107a, ap)  # (ut, lon, lat, alt)
                return {"ln_rho": np.log(rho).transpose(0, 3, 2, 1).astype(np.float32)}

            layers.append(cached_arrays("atmosphere", inputs, build_day)["ln_rho"])
        return cls(
            values=np.ascontiguousarray(np.stack(layers)),
            t0=seconds_since_j2000(day0),
            dt_date=round(date_step_days) * 86400.0,
            alt0=alt_min_km * 1e3,
            dalt=dalt_km * 1e3,
            lat0=math.radians(-90.0),
            dlat=math.radians(dlat_deg),
            lon0=0.0,
            dlon=math.radians(dlon_deg),
        )

    def density(self, t_s: float, lat_rad: float, lon_rad: float, alt_m: float) -> float:
        """ρ [kg/m³] at a time, geocentric latitude, east longitude and altitude."""
        return self.at(t_s, lat_rad, lon_rad, alt_m)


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
