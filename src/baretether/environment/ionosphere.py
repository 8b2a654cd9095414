"""Electron density from PyIRI, with IRI-2016's topside, from one cached representation (numba).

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

The representation (:class:`IonosphereModel`), built once and cached, never per mission.
PyIRI itself makes a day's profile from *monthly mean layer parameters at two solar levels*
(IG12 = 0 and 100): it interpolates each parameter linearly between the two mid-months around
the day (``day_of_the_month_corr``) and linearly in IG12 (``solar_interpolation_of_dictionary``),
squares the critical frequencies into peak densities (N = 1.24e10 f², f in MHz) and assembles
the profile from Epstein layers (``EDP_builder``). We store exactly those inputs — for each
month, each solar level, each UT hour, on a 5° × 10° latitude × longitude grid — and do the same
interpolations and the same profile assembly (bottomside E, F1 and F2 with PyIRI's drop
functions; the chosen topside above hmF2) inside the numba kernel :func:`electron_density`. The
only dependence on the year that PyIRI has (its modip, from the geomagnetic field) is carried by
epoch nodes every 10 years, 1960–2030, interpolated linearly (clamped outside; IGRF-13, which
PyIRI uses, is not defined beyond 2030). Why this design: the result is a function of date,
position and the solar driver that needs no per-mission build, its error is only the
interpolation in UT, latitude, longitude and epoch (measured in docs/validation.md against
direct PyIRI calls), and a 100-year mission costs no more memory than a day's. The F2 peak and
topside parameters (foF2, hmF2, B_top, B_bot), which set n_e above the peak, are stored per
epoch; the F1 and E parameters, which matter only below hmF2, at the 2000 epoch. Each epoch is
its own cache entry, built the first time a mission's dates need it (:func:`epochs_for`: the
nodes around the days the mission can fly, three for a 25-year mission; ~2.5 s each), so a
first run builds the years it flies, not all eight (issue 40, item 3).

Per day, the kernel reads a small table built from the mission's solar drivers: the month pair
and its weight, the epoch pair and its weight, the IG12 weight and R12 (from the 13-month
smoothed F10.7 by PyIRI's own F10.7 → IG12 → R12 helpers).

PyIRI has no temperatures: see :mod:`baretether.physics.plasma` for the T_e/T_i defaults.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from datetime import UTC, date, datetime
from functools import lru_cache
from typing import NamedTuple

import numpy as np

from baretether.cache import shared_arrays
from baretether.constants import JULIAN_YEAR_DAYS
from baretether.environment.solar import SolarDrivers
from baretether.environment.time import seconds_since_j2000
from baretether.jit import SAFE_FASTMATH, njit
from baretether.names import TOPSIDE_MODELS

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
    """H₀ [km] of IRI-2016's NeQuick topside on the given F2 peak parameters (see module doc);
    the numba kernel :func:`electron_density` computes the same."""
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


EPOCHS = np.arange(1960.0, 2030.0 + 1e-9, 10.0)
"""Epoch nodes (decimal years) of the F2 parameters (PyIRI's modip moves with the field)."""
LOWER_EPOCH = 2000
DLAT_DEG, DLON_DEG = 5.0, 10.0
F2_KEYS = ("fo", "hm", "B_top", "B_bot")
LOWER_KEYS = (
    ("F1", "fo"),
    ("F1", "hm"),
    ("F1", "B_bot"),
    ("E", "fo"),
    ("E", "hm"),
    ("E", "B_bot"),
    ("E", "B_top"),
)
TOPSIDE_CODES = {name: code for code, name in enumerate(TOPSIDE_MODELS)}
MODEL_VERSION = "ionosphere-model-4"
F107_GRID = np.arange(30.0, 500.0 + 1e-9, 0.05)
"""F10.7 nodes of the tabulated IG12 and R12 (smooth quadratic roots: interpolation error
below 1e-6)."""


class IonosphereKernel(NamedTuple):
    """What :func:`electron_density` needs (SI, radians; times in s since J2000)."""

    f2: np.ndarray  # float32 (epoch, month, level, UT, lat, lon, 4): foF2 MHz, hmF2, Btop, Bbot km
    lower: np.ndarray  # float32 (month, level, UT, lat, lon, 7): foF1, hmF1, BF1bot, foE, hmE,...
    day_table: np.ndarray  # float64 (day, 4): month coordinate, epoch position, w_solar, R12
    first_epoch: int  # the index in EPOCHS of f2's first epoch (f2 holds the nodes a mission needs)
    t_first: float  # s since J2000 of 00:00 UT of the table's first day
    lat0: float
    dlat: float
    dlon: float
    topside: int  # TOPSIDE_CODES


def _grid_points() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    lats = np.arange(-90.0, 90.0 + 1e-9, DLAT_DEG)
    lons = np.arange(0.0, 360.0 - 1e-9, DLON_DEG)
    lon_grid, lat_grid = np.meshgrid(lons, lats)
    return lats, lons, lat_grid.ravel(), lon_grid.ravel()


def _monthly(year: int, month: int) -> dict[str, dict[str, np.ndarray]]:
    """PyIRI's monthly mean F2, F1 and E parameters of ``year``, ``month`` on the grid, at the
    24 hours of UT and both solar levels (module doc)."""
    coeff_dir, ml = _pyiri()
    _, _, lat_flat, lon_flat = _grid_points()
    F2, F1, E, *_ = ml.IRI_monthly_mean_par(
        year, month, np.arange(24.0), lon_flat, lat_flat, coeff_dir, ccir_or_ursi=URSI
    )
    return {"F2": F2, "F1": F1, "E": E}


def _arrange(x: np.ndarray) -> np.ndarray:
    """(UT, grid, level) → (level, UT, lat, lon)."""
    lats, lons, _, _ = _grid_points()
    return np.asarray(x, float).transpose(2, 0, 1).reshape(2, 24, lats.size, lons.size)


def build_f2_epoch(
    year: float, progress: Callable[[float], None] | None = None
) -> dict[str, np.ndarray]:
    """The F2 parameters (F2_KEYS) of one epoch node, 12 months: (month, level, UT, lat, lon,
    4), float16 on disk (relative precision 5e-4: 0.1 % in N_m, 0.15 km in hmF2)."""
    lats, lons, _, _ = _grid_points()
    f2 = np.empty((12, 2, 24, lats.size, lons.size, len(F2_KEYS)), dtype=np.float32)
    for month in range(1, 13):
        layers = _monthly(int(year), month)
        for j, key in enumerate(F2_KEYS):
            f2[month - 1, ..., j] = _arrange(layers["F2"][key])
        if progress:
            progress(month / 12)
    return {"f2": f2.astype(np.float16)}


def build_layer_parameters(
    progress: Callable[[float], None] | None = None,
) -> dict[str, np.ndarray]:
    """The E and F1 parameters of LOWER_EPOCH (month, level, UT, lat, lon, 7) and PyIRI's
    F10.7 → IG12 → R12 conversions, tabulated so that runs never import PyIRI (1 s)."""
    _, ml = _pyiri()
    lats, lons, _, _ = _grid_points()
    lower = np.empty((12, 2, 24, lats.size, lons.size, len(LOWER_KEYS)), dtype=np.float32)
    for month in range(1, 13):
        layers = _monthly(LOWER_EPOCH, month)
        for j, (layer, key) in enumerate(LOWER_KEYS):
            lower[month - 1, ..., j] = _arrange(layers[layer][key])
        if progress:
            progress(month / 12)
    ig12 = np.asarray(ml.F107_2_IG12(F107_GRID), float)
    r12 = np.asarray(ml.IG12_2_R12(ig12), float)
    return {"lower": lower.astype(np.float16), "ig12": ig12, "r12": r12}


def layer_parameters(progress: Callable[[float], None] | None = None) -> dict[str, np.ndarray]:
    """The cached E and F1 parameters and the solar conversions (built on first use, ~3 s;
    never again; loaded once per process), float32."""
    inputs = {"version": MODEL_VERSION, "lower_epoch": LOWER_EPOCH, "grid": [DLAT_DEG, DLON_DEG],
              "ursi": URSI}  # fmt: skip

    def in_use(stored: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        out = {"lower": np.ascontiguousarray(stored["lower"], dtype=np.float32)}
        out.update(ig12=stored["ig12"], r12=stored["r12"])
        return out

    return shared_arrays(
        "ionosphere-model",
        inputs,
        lambda: build_layer_parameters(progress),
        label=f"ionosphere (PyIRI E and F1 layers, {LOWER_EPOCH})",
        convert=in_use,
    )


def f2_epoch(index: int, progress: Callable[[float], None] | None = None) -> np.ndarray:
    """The cached F2 parameters of epoch node ``EPOCHS[index]`` (built on first use, ~2.5 s,
    never again; loaded once per process), float32 (month, level, UT, lat, lon, 4)."""
    year = float(EPOCHS[index])
    inputs = {"version": MODEL_VERSION, "epoch": year, "grid": [DLAT_DEG, DLON_DEG], "ursi": URSI}
    arrays = shared_arrays(
        f"ionosphere-f2-{int(year)}",
        inputs,
        lambda: build_f2_epoch(year, progress),
        label=f"ionosphere (PyIRI F2 layer, epoch {int(year)})",
        convert=lambda stored: {"f2": np.ascontiguousarray(stored["f2"], dtype=np.float32)},
    )
    return arrays["f2"]


def epochs_for(first: date, last: date) -> tuple[int, int]:
    """(first, last) index of the epoch nodes a span of days interpolates between: the node
    at or before ``first`` to the node at or after ``last`` (clamped to the nodes; at least
    two, the kernel's pair)."""

    def position(day: date) -> float:
        return (day.year + (day.timetuple().tm_yday - 1) / JULIAN_YEAR_DAYS - EPOCHS[0]) / (
            EPOCHS[1] - EPOCHS[0]
        )

    n = EPOCHS.size
    lo = min(max(math.floor(position(first)), 0), n - 2)
    hi = max(min(math.ceil(position(last)), n - 1), lo + 1)
    return lo, hi


@lru_cache(maxsize=4)
def f2_epochs(lo: int, hi: int) -> np.ndarray:
    """The F2 parameters of epoch nodes lo…hi stacked (epoch, month, level, UT, lat, lon, 4):
    what the kernel of a mission needs (tables are built, and cached, by epoch on demand). The
    stack is a copy in this process (12 MB a node; the cached nodes themselves are memory-mapped
    and shared between processes), so only the last four spans are kept."""
    return np.ascontiguousarray(np.stack([f2_epoch(k) for k in range(lo, hi + 1)]))


@lru_cache(maxsize=32)
def day_table(drivers: SolarDrivers) -> np.ndarray:
    """Per day of the drivers (at 00:00 UT): PyIRI's month pair and weight
    (``day_of_the_month_corr``) as one coordinate, months since 1970-01 of the month before plus
    the weight of the month after; the epoch position; the IG12 weight IG12/100 and R12 of the
    13-month smoothed F10.7. The kernel interpolates them linearly through the day, so n_e is
    continuous in time (PyIRI's own values are met at 00:00 UT; a jump at every midnight would
    cost adaptive integrators their accuracy)."""
    first = drivers.first_day
    n = drivers.kind.size
    days = np.datetime64(first.isoformat(), "D") + np.arange(n)
    year = days.astype("datetime64[Y]").astype(int) + 1970
    month_abs = days.astype("datetime64[M]").astype(int)  # months since 1970-01
    dom = (days - days.astype("datetime64[M]")).astype(int) + 1
    this15 = days.astype("datetime64[M]").astype("datetime64[D]") + 14
    before_month = np.where(dom >= 15, month_abs, month_abs - 1)
    before = np.where(
        dom >= 15, this15, (days.astype("datetime64[M]") - 1).astype("datetime64[D]") + 14
    )
    after = np.where(
        dom >= 15, (days.astype("datetime64[M]") + 1).astype("datetime64[D]") + 14, this15
    )
    w_month = (days - before).astype(float) / (after - before).astype(float)
    start_of_year = days.astype("datetime64[Y]").astype("datetime64[D]")
    decimal = year + (days - start_of_year).astype(float) / JULIAN_YEAR_DAYS
    pos = np.clip((decimal - EPOCHS[0]) / (EPOCHS[1] - EPOCHS[0]), 0.0, EPOCHS.size - 1.0)
    params = layer_parameters()
    ig12 = np.interp(drivers.iri_f107, F107_GRID, params["ig12"])
    r12 = np.interp(drivers.iri_f107, F107_GRID, params["r12"])
    table = np.column_stack([before_month + w_month, pos, ig12 / 100.0, r12])
    return np.ascontiguousarray(table, dtype=float)


@dataclass(frozen=True)
class IonosphereModel:
    """n_e at any date, position and solar driver (module doc): a thin wrapper of the kernel."""

    kernel: IonosphereKernel

    @classmethod
    def build(
        cls,
        drivers: SolarDrivers,
        topside: str = "iri",
        progress: Callable[[float], None] | None = None,
        span: tuple[date, date] | None = None,
    ) -> IonosphereModel:
        """The model over the drivers' days, its F2 epochs those ``span`` (the first and last
        day a mission can fly) needs (default: every day of the drivers)."""
        if topside not in TOPSIDE_MODELS:
            raise ValueError(f"topside {topside!r}: must be one of {', '.join(TOPSIDE_MODELS)}")
        params = layer_parameters(progress)
        first = drivers.first_day
        lo, hi = epochs_for(*(span or (first, drivers.last_day)))
        t_first = seconds_since_j2000(datetime(first.year, first.month, first.day, tzinfo=UTC))
        kernel = IonosphereKernel(
            f2_epochs(lo, hi),
            params["lower"],
            day_table(drivers),
            lo,
            t_first,
            math.radians(-90.0),
            math.radians(DLAT_DEG),
            math.radians(DLON_DEG),
            TOPSIDE_CODES[topside],
        )
        return cls(kernel)

    def electron_density(self, t_s: float, lat_rad: float, lon_rad: float, alt_m: float) -> float:
        """n_e [m⁻³] at a time, geocentric latitude, east longitude and altitude."""
        return electron_density(self.kernel, t_s, lat_rad, lon_rad, alt_m)

    def at_many(
        self, t: np.ndarray, lat: np.ndarray, lon: np.ndarray, alt: np.ndarray
    ) -> np.ndarray:
        return electron_density_many(self.kernel, t, lat, lon, alt)


@njit(cache=True, inline="always")
def _epstein(peak4: float, hm: float, thickness: float, alt_km: float) -> float:
    """PyIRI's ``epstein_function_array``: 4N e^α/(1 + e^α)², α = (h − hm)/B, 0 for α > 25."""
    alpha = (alt_km - hm) / thickness if thickness != 0.0 else 30.0
    if alpha > 25.0:
        return 0.0
    e = math.exp(max(min(alpha, 80.0), -80.0))
    return peak4 * e / (1.0 + e) ** 2


@njit(cache=True, fastmath=SAFE_FASTMATH, refcount=False)
def electron_density(  # noqa: C901  (one numba kernel: a call per branch costs in the hot loop)
    ion: IonosphereKernel, t: float, lat: float, lon: float, alt_m: float
) -> float:
    """n_e [m⁻³] from the layer parameters (module doc; PyIRI's EDP_builder on the interpolated
    parameters, with the topside of ``ion.topside``)."""
    s = t - ion.t_first
    n_days = ion.day_table.shape[0]
    fday = min(max(s / 86400.0, 0.0), n_days - 1.0)
    day = min(int(fday), n_days - 2)
    wday = fday - day
    a_row = ion.day_table[day]
    b_row = ion.day_table[day + 1]
    month = (1.0 - wday) * a_row[0] + wday * b_row[0]
    m0 = int(math.floor(month)) % 12
    m1 = (m0 + 1) % 12
    wm = month - math.floor(month)
    epoch = (1.0 - wday) * a_row[1] + wday * b_row[1]
    # the epoch position is counted from EPOCHS[0]; f2 holds the nodes from ion.first_epoch
    e0 = max(min(int(epoch), ion.first_epoch + ion.f2.shape[0] - 2), ion.first_epoch)
    we = epoch - e0
    e0 -= ion.first_epoch
    ws = (1.0 - wday) * a_row[2] + wday * b_row[2]
    r12 = (1.0 - wday) * a_row[3] + wday * b_row[3]
    n_ut = ion.f2.shape[3]
    n_la = ion.f2.shape[4]
    n_lo = ion.f2.shape[5]
    ut = (s - math.floor(s / 86400.0) * 86400.0) / 3600.0
    u0 = int(math.floor(ut)) % n_ut
    wu = ut - math.floor(ut)
    u1 = (u0 + 1) % n_ut
    fla = (lat - ion.lat0) / ion.dlat
    if fla <= 0.0:
        la0, wla = 0, 0.0
    elif fla >= n_la - 1:
        la0, wla = n_la - 2, 1.0
    else:
        la0 = int(math.floor(fla))
        wla = fla - la0
    flo = (lon % (2.0 * math.pi)) / ion.dlon
    lo0 = int(math.floor(flo)) % n_lo
    wlo = flo - math.floor(flo)
    lo1 = (lo0 + 1) % n_lo
    fo = 0.0
    hm = 0.0
    btop = 0.0
    bbot = 0.0
    for a in range(2):
        wa = we if a else 1.0 - we
        if wa == 0.0:
            continue
        e = e0 + a
        for b in range(2):
            wb = wa * (wm if b else 1.0 - wm)
            mo = m1 if b else m0
            for c in range(2):
                wc = wb * (ws if c else 1.0 - ws)
                for d in range(2):
                    wd = wc * (wu if d else 1.0 - wu)
                    u = u1 if d else u0
                    for f in range(2):
                        wf = wd * (wla if f else 1.0 - wla)
                        la = la0 + f
                        for g in range(2):
                            w = wf * (wlo if g else 1.0 - wlo)
                            lo = lo1 if g else lo0
                            fo += w * ion.f2[e, mo, c, u, la, lo, 0]
                            hm += w * ion.f2[e, mo, c, u, la, lo, 1]
                            btop += w * ion.f2[e, mo, c, u, la, lo, 2]
                            bbot += w * ion.f2[e, mo, c, u, la, lo, 3]
    nm = max(1.24e10 * fo * fo, 1e6)  # PyIRI's freq2den and limit_Nm
    alt = alt_m / 1e3
    if alt >= hm:
        if ion.topside == 0:  # IRI-2016's NeQuick thickness on PyIRI's peak (module doc)
            b2k = 3.22 - 0.0538 * fo - 0.00664 * hm + 0.113 * hm / bbot + 0.00257 * r12
            ee = math.exp(min(2.0 * (b2k - 1.0), 700.0))
            h0 = (b2k * ee + 1.0) / (ee + 1.0) * bbot
        else:
            h0 = btop if btop > 0.0 else 30.0
        dh = alt - hm
        gg = 0.125 * dh
        z = dh / (h0 * (1.0 + 100.0 * gg / (100.0 * h0 + gg)))
        ez = math.exp(-abs(z))
        return max(nm * 4.0 * ez / (1.0 + ez) ** 2, 1.0)
    # bottomside: F1 and E parameters (one epoch), F1 present where its corners are finite;
    # seven scalar sums (foF1, hmF1, BF1bot, foE, hmE, BEbot, BEtop): nothing is allocated
    a0 = a1 = a2 = a3 = a4 = a5 = a6 = 0.0
    w_f1 = 0.0
    w_all = 0.0
    for b in range(2):
        wb = wm if b else 1.0 - wm
        mo = m1 if b else m0
        for c in range(2):
            wc = wb * (ws if c else 1.0 - ws)
            for d in range(2):
                wd = wc * (wu if d else 1.0 - wu)
                u = u1 if d else u0
                for f in range(2):
                    wf = wd * (wla if f else 1.0 - wla)
                    la = la0 + f
                    for g in range(2):
                        w = wf * (wlo if g else 1.0 - wlo)
                        lo = lo1 if g else lo0
                        p = ion.lower[mo, c, u, la, lo]
                        w_all += abs(w)
                        if math.isfinite(p[0]) and math.isfinite(p[1]) and math.isfinite(p[2]):
                            w_f1 += abs(w)
                            a0 += w * p[0]
                            a1 += w * p[1]
                            a2 += w * p[2]
                        a3 += w * p[3]
                        a4 += w * p[4]
                        a5 += w * p[5]
                        a6 += w * p[6]
    has_f1 = w_f1 >= 0.5 * w_all
    nmE = max(1.24e10 * a3 * a3, 1e6)
    hmE, beb, bet = a4, a5, a6
    density = 0.0
    if has_f1:
        scale = w_all / w_f1
        nmF1 = 1.24e10 * (a0 * scale) ** 2
        hmF1 = a1 * scale
        bf1 = a2 * scale
        if bf1 <= 0.0:
            bf1 = 10.0
        top = hmF1
    else:
        top = hm
    if alt <= hmE:
        density += _epstein(4.0 * nmE, hmE, beb, alt)
    elif alt < top:
        drop1 = 1.0 - ((alt - hmE) / (top - hmE)) ** 4
        drop2 = 1.0 - ((top - alt) / (top - hmE)) ** 4
        density += _epstein(4.0 * nmE, hmE, bet, alt) * drop1
        if has_f1:
            density += _epstein(4.0 * nmF1, hmF1, bf1, alt) * drop2
        else:
            density += _epstein(4.0 * nm, hm, bbot, alt) * drop2
    if has_f1 and alt >= hmF1:
        density += _epstein(4.0 * nm, hm, bbot, alt)
    return max(density, 1.0)


@njit(cache=True)
def electron_density_many(
    ion: IonosphereKernel, t: np.ndarray, lat: np.ndarray, lon: np.ndarray, alt: np.ndarray
) -> np.ndarray:
    """:func:`electron_density` at many points."""
    out = np.empty(t.size)
    for k in range(t.size):
        out[k] = electron_density(ion, t[k], lat[k], lon[k], alt[k])
    return out
