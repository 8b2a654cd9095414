"""Electron density from PyIRI, with IRI-2016's topside, tabulated and interpolated in numba.

PyIRI (Forsythe et al., Space Weather 2023; package ``pyiri`` 0.1.7) gives the F2, F1 and E layer
parameters and the electron-density profile for one day, many UTs, many points. Two topsides:

- ``nequick2``: PyIRI as it is. Its topside thickness is NeQuick-2's,
  x = (k B2bot − 150)/100, B_top = (100x + 150)/(0.041163x² − 0.183981x + 1.424472).
- ``iri`` (default): IRI-2016's NeQuick topside (``irisub.for``), on PyIRI's own peak:
  H₀ = b2k B2bot, b2k = 3.22 − 0.0538 foF2 − 0.00664 hmF2 + 0.113 hmF2/B2bot + 0.00257 R12,
  smoothly clamped to ≥ 1 as IRI does (ee = e^{2(b2k−1)}, b2k ← (b2k ee + 1)/(ee + 1)), then
  IRI's TOPQ: dh = h − hmF2, g = 0.125 dh, z = dh / (H₀ (1 + 100 g/(100 H₀ + g))),
  N = NmF2 · 4e^z/(1 + e^z)². R12 comes from F10.7 by PyIRI's own F10.7 → IG12 → R12 helpers.

Why ``iri`` is the default: compared with the Fortran IRI-2016 (the ``iri2016`` package) at the
same F10.7, PyIRI's F2 peak agrees within 2 %, but its topside density is 1.9× lower at 500 km
and 2.2–2.5× lower at 700–1000 km (physics-notes §6); the short-tether current is nearly
proportional to n_e, and every reference we compare with (BETsMA used IRI-2012) used IRI's
topside. The ``iri`` option restores IRI-2016's topside within about 15 % (tested).

Grids. PyIRI's cost grows with the number of horizontal points, so :class:`IonosphereGrid` runs it
once per date node (every ``date_step_days`` across the mission) on a latitude × longitude ×
altitude × UT grid (default 5° × 10° × 20 km × 1 h), stores ln n_e (float32) on disk (one cache
entry per date) and interpolates multilinearly in (date, UT, altitude, latitude, longitude) in a
numba kernel. The measured interpolation error along an orbit is in ``benchmarks`` and the tests.

PyIRI has no temperatures: see :mod:`baretether.physics.plasma` for the T_e/T_i defaults.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from datetime import UTC, date, datetime, timedelta

import numpy as np

from baretether.cache import cached_arrays
from baretether.environment.grid import LogGrid
from baretether.environment.time import seconds_since_j2000

TOPSIDE_MODELS = ("iri", "nequick2")
GRID_VERSION = "ionosphere-2"
URSI = 1
"""foF2 from the URSI-88 maps, IRI-2016's default (PyIRI's default is CCIR). With CCIR, NmF2
differed from IRI-2016 by up to 1.8× at our test points; with URSI, by 1–14 %."""


def _pyiri():
    import PyIRI
    import PyIRI.main_library as ml

    return PyIRI.coeff_dir, ml


def iri2016_topside_thickness(
    foF2: np.ndarray, hmF2: np.ndarray, B2bot: np.ndarray, f107: float
) -> np.ndarray:
    """H₀ [km] of IRI-2016's NeQuick topside on the given F2 peak parameters (see module doc)."""
    _, ml = _pyiri()
    r12 = float(ml.IG12_2_R12(ml.F107_2_IG12(f107)))
    b2k = 3.22 - 0.0538 * foF2 - 0.00664 * hmF2 + 0.113 * hmF2 / B2bot + 0.00257 * r12
    ee = np.exp(np.minimum(2.0 * (b2k - 1.0), 700.0))
    b2k = (b2k * ee + 1.0) / (ee + 1.0)
    return b2k * B2bot


def topq_density(
    alt_km: np.ndarray, nmF2: np.ndarray, hmF2: np.ndarray, H0: np.ndarray
) -> np.ndarray:
    """IRI's TOPQ Epstein topside N(h) for h ≥ hmF2 (broadcasting)."""
    dh = alt_km - hmF2
    g = 0.125 * dh
    z = dh / (H0 * (1.0 + 100.0 * g / (100.0 * H0 + g)))
    ez = np.exp(-np.abs(z))  # 4e^z/(1+e^z)² is even in z; this form cannot overflow
    return nmF2 * 4.0 * ez / (1.0 + ez) ** 2


def density_profiles(
    day: date,
    f107: float,
    uts_h: np.ndarray,
    lats_deg: np.ndarray,
    lons_deg: np.ndarray,
    alts_km: np.ndarray,
    topside: str = "iri",
) -> np.ndarray:
    """n_e [m⁻³], shape (n_ut, n_alt, n_points), from PyIRI for one day at the given UTs and
    horizontal points (``lats_deg``, ``lons_deg`` flat, same length), with the chosen topside."""
    if topside not in TOPSIDE_MODELS:
        raise ValueError(f"topside {topside!r}: must be one of {', '.join(TOPSIDE_MODELS)}")
    coeff_dir, ml = _pyiri()
    F2, _F1, _E, _Es, _sun, _mag, edp = ml.IRI_density_1day(
        day.year,
        day.month,
        day.day,
        np.asarray(uts_h, float),
        np.asarray(lons_deg, float),
        np.asarray(lats_deg, float),
        np.asarray(alts_km, float),
        float(f107),
        coeff_dir,
        ccir_or_ursi=URSI,
    )
    edp = np.asarray(edp, dtype=float)
    if topside == "iri":
        nm, hm, fo, bbot = (
            np.asarray(F2[k], float)[:, None, :] for k in ("Nm", "hm", "fo", "B_bot")
        )
        H0 = iri2016_topside_thickness(fo, hm, bbot, f107)
        alt = np.asarray(alts_km, float)[None, :, None]
        top = topq_density(alt, nm, hm, H0)
        edp = np.where(alt >= hm, top, edp)
    return np.maximum(edp, 1.0)


@dataclass(frozen=True)
class IonosphereGrid(LogGrid):
    """ln n_e on (date, UT, altitude, latitude, longitude) grids for a mission (see module doc)."""

    topside: str

    @classmethod
    def build(
        cls,
        start: datetime,
        end: datetime,
        f107: float | Callable[[date], float],
        *,
        topside: str = "iri",
        date_step_days: float = 30.0,
        dlat_deg: float = 5.0,
        dlon_deg: float = 10.0,
        dalt_km: float = 20.0,
        alt_min_km: float = 100.0,
        alt_max_km: float = 2100.0,
    ) -> IonosphereGrid:
        """Grids for every date node from ``start``'s day to past ``end`` (cached per date)."""
        if topside not in TOPSIDE_MODELS:
            raise ValueError(f"topside {topside!r}: must be one of {', '.join(TOPSIDE_MODELS)}")
        day0 = (start.astimezone(UTC) if start.tzinfo else start.replace(tzinfo=UTC)).date()
        span = max((end - start).total_seconds() / 86400.0, 0.0)
        n_dates = int(math.ceil(span / date_step_days)) + 1 if span > 0 else 1
        n_dates = max(n_dates, 2) if span > 0 else 1
        lats = np.arange(-90.0, 90.0 + 1e-9, dlat_deg)
        lons = np.arange(0.0, 360.0 - 1e-9, dlon_deg)
        alts = np.arange(alt_min_km, alt_max_km + 1e-9, dalt_km)
        uts = np.arange(0.0, 24.0 - 1e-9, 1.0)
        lon_grid, lat_grid = np.meshgrid(lons, lats)
        layers = []
        for k in range(n_dates):
            day = day0 + timedelta(days=round(k * date_step_days))
            f107_day = float(f107(day)) if callable(f107) else float(f107)
            inputs = {
                "version": GRID_VERSION,
                "day": day.isoformat(),
                "f107": f107_day,
                "topside": topside,
                "lat": dlat_deg,
                "lon": dlon_deg,
                "alt": [alt_min_km, alt_max_km, dalt_km],
            }

            def build_day(day: date = day, f107_day: float = f107_day) -> dict[str, np.ndarray]:
                ne = density_profiles(
                    day, f107_day, uts, lat_grid.ravel(), lon_grid.ravel(), alts, topside
                )
                ne = ne.reshape(uts.size, alts.size, lats.size, lons.size)
                return {"ln_ne": np.log(ne).astype(np.float32)}

            layers.append(cached_arrays("ionosphere", inputs, build_day)["ln_ne"])
        t0 = seconds_since_j2000(datetime(day0.year, day0.month, day0.day, tzinfo=UTC))
        return cls(
            values=np.ascontiguousarray(np.stack(layers)),
            t0=t0,
            dt_date=round(date_step_days) * 86400.0,
            alt0=alt_min_km * 1e3,
            dalt=dalt_km * 1e3,
            lat0=math.radians(-90.0),
            dlat=math.radians(dlat_deg),
            lon0=0.0,
            dlon=math.radians(dlon_deg),
            topside=topside,
        )

    def electron_density(self, t_s: float, lat_rad: float, lon_rad: float, alt_m: float) -> float:
        """n_e [m⁻³] at a time, geocentric latitude, east longitude and altitude."""
        return self.at(t_s, lat_rad, lon_rad, alt_m)


def direct_density(
    t_s: float, lat_rad: float, lon_rad: float, alt_m: float, f107: float, topside: str = "iri"
) -> float:
    """n_e from one direct PyIRI call at one point (the reference the grid is tested against)."""
    from baretether.environment.time import datetime_from_seconds

    epoch = datetime_from_seconds(t_s)
    ut = epoch.hour + epoch.minute / 60.0 + epoch.second / 3600.0
    ne = density_profiles(
        epoch.date(),
        f107,
        np.array([ut]),
        np.array([math.degrees(lat_rad)]),
        np.array([math.degrees(lon_rad) % 360.0]),
        np.array([alt_m / 1e3]),
        topside,
    )
    return float(ne[0, 0, 0])
