"""Debris and meteoroid flux models behind one interface.

A flux model gives the cumulative flux F(δ) [impacts m⁻² yr⁻¹] of particles of diameter ≥ δ [m]
at an altitude [m], inclination [rad] and epoch [decimal year], vectorized over δ:
``model.cumulative_flux(diameters_m, altitude_m, inclination_rad, year)``. Models add up
(:class:`CombinedFlux`) because a meteoroid cuts a tape as well as a debris fragment does.

- :class:`NASA91`: Kessler's NASA-91 engineering model in closed form (physics-notes §3).
- :class:`GrunMeteoroids`: Grün et al. (1985) interplanetary flux with Earth shielding and
  gravitational focusing as in ECSS-E-ST-10-04C.
- :class:`PowerLawFlux`: the design paper's two-slope law (n₀, n₁, δ*, F*) against altitude, from a
  user table or fitted to another model.
- :class:`TabulatedFlux`: a user table (CSV, or MASTER-8 cumulative diameter files), log-log
  interpolation in diameter and altitude.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Protocol

import numpy as np

from baretether.constants import EARTH_RADIUS_M, SECONDS_PER_YEAR
from baretether.user_files import UserFileError, read_bytes, read_text


class FluxModel(Protocol):
    """Cumulative flux F(δ) of particles of diameter ≥ δ, impacts per m² per year."""

    def cumulative_flux(
        self, diameters_m: np.ndarray, altitude_m: float, inclination_rad: float, year: float
    ) -> np.ndarray: ...


class FluxTableError(ValueError):
    """A malformed flux table: the message names the file and the line."""


# ------------------------------------------------------------------------------------------------
# NASA-91


NASA91_INCLINATION_DEG = np.array([28.5, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0, 100.0, 120.0])
NASA91_PSI = np.array([0.91, 0.92, 0.96, 1.02, 1.09, 1.26, 1.71, 1.37, 1.78, 1.18])
"""Ψ(i) of NASA-91 (Kessler 1991), as collected in physics-notes §3. Two entries (45° → 0.990,
52° → 1.030, interpolated from this table: 0.99 and 1.034) were seen in public codes; the rest are
recalled and could not be checked against a printed copy here."""


def nasa91_size_factor(d_cm: np.ndarray) -> np.ndarray:
    """NASA-91's H(d) = √(10^{exp(−((log₁₀ d − 0.78)/0.637)²)}), d in cm: 1 for small debris,
    √10 at d = 10^0.78 ≈ 6 cm (the bump of the 1–10 cm population)."""
    return np.sqrt(10.0 ** np.exp(-(((np.log10(d_cm) - 0.78) / 0.637) ** 2)))


NASA91_YEARS = (1988.0, 2100.0)
"""The years NASA-91's growth laws are used for (:class:`NASA91`); held at the ends."""


@dataclass(frozen=True)
class NASA91:
    """NASA-91 orbital debris engineering model (Kessler, NASA TM-100471 (1991); SSP 30425;
    ECSS-E-10-04A), with the coefficients of physics-notes §3:

        F(d, h, i, t, S) = k Φ(h, S) Ψ(i) [H(d) F₁(d) g₁(t) + F₂(d) g₂(t)]

    d in cm, h in km, t in years, S the 13-month smoothed F10.7 of year t − 1 (``solar_flux_sfu``:
    a constant, or a function of the decimal year t that returns S), k = 1 (randomly tumbling
    surface);
    H(d) = √(10^{exp(−((log₁₀ d − 0.78)/0.637)²)}), Φ = Φ₁/(Φ₁ + 1), Φ₁ = 10^{h/200 − S/140 − 1.5},
    F₁ = 1.22e-5 d^{−2.5}, F₂ = 8.1e10 (d + 700)^{−6},
    g₁ = (1 + q)^{t−1988} (t < 2011), (1 + q)^{23} (1 + q′)^{t−2011} (after), q = 0.02, q′ = 0.04,
    g₂ = 1 + p (t − 1988), p = 0.05. H(d) multiplies the F₁ term only (it shapes the 1–10 cm
    population; physics-notes flag this as unchecked: it changes F by < 5 % below 3 cm).
    Ψ(i) is interpolated linearly in the table above and held constant outside 28.5°–120°.
    Valid for 0.001 cm ≤ d, 200 km ≤ h ≤ 2000 km, and in time from 1988 on (:data:`NASA91_YEARS`):
    the growth laws start from the 1988 population the model was fitted to; before it they are
    not a history (g₂ falls to zero in 1968 and below, a negative flux), so an earlier year gets
    1988's flux (an upper bound: the population grew). After 2011, the model's own second growth
    rate, to the mission range's end (2100).
    """

    solar_flux_sfu: float | Callable[[float], float] = 140.0
    k: float = 1.0

    def solar_flux_at(self, year: float) -> float:
        """S for the decimal year t (the smoothed F10.7 of t − 1)."""
        s = self.solar_flux_sfu
        return float(s(year)) if callable(s) else float(s)

    def cumulative_flux(
        self, diameters_m: np.ndarray, altitude_m: float, inclination_rad: float, year: float
    ) -> np.ndarray:
        d = np.asarray(diameters_m, dtype=float) * 100.0
        phi = _nasa91_phi(altitude_m / 1e3, self.solar_flux_at(year))
        psi = float(np.interp(math.degrees(inclination_rad), NASA91_INCLINATION_DEG, NASA91_PSI))
        HF1, F2 = _nasa91_size_terms(d.tobytes(), d.shape)
        g1, g2 = _nasa91_growth(year)
        return self.k * phi * psi * (HF1 * g1 + F2 * g2)

    def weighted_grid(
        self,
        diameters_m: np.ndarray,
        weights: np.ndarray,
        altitudes_m: np.ndarray,
        inclination_rad: float,
        years: np.ndarray,
    ) -> np.ndarray:
        """Σ_k w_k F(δ_k, h, i, t) on the (altitude, year) grid, (n_h, n_t): F factors into
        k Φ(h, S(t)) Ψ(i) [H F₁ g₁(t) + F₂ g₂(t)] (class doc), so the sum over δ is two dot
        products and the grid a few array operations (equal to :meth:`cumulative_flux` point
        by point to rounding)."""
        d = np.asarray(diameters_m, dtype=float) * 100.0
        HF1, F2 = _nasa91_size_terms(d.tobytes(), d.shape)
        w = np.asarray(weights, dtype=float)
        years = np.asarray(years, dtype=float)
        s = np.array([self.solar_flux_at(float(y)) for y in years])
        h_km = np.asarray(altitudes_m, dtype=float)[:, None] / 1e3
        phi = _nasa91_phi(h_km, s[None, :])
        psi = float(np.interp(math.degrees(inclination_rad), NASA91_INCLINATION_DEG, NASA91_PSI))
        g1, g2 = _nasa91_growth(years)
        sizes = float(w @ HF1) * g1 + float(w @ F2) * g2
        return self.k * phi * psi * sizes[None, :]


def _nasa91_phi(h_km, solar_sfu):
    """NASA-91's altitude and solar term Φ = Φ₁/(Φ₁ + 1), Φ₁ = 10^(h/200 − S/140 − 1.5) (class
    doc), of scalars or arrays."""
    phi_1 = 10.0 ** (h_km / 200.0 - solar_sfu / 140.0 - 1.5)
    return phi_1 / (phi_1 + 1.0)


def _nasa91_growth(year):
    """NASA-91's growth laws (g₁, g₂) of the decimal year, held at :data:`NASA91_YEARS`' ends
    (class doc): g₁ = 1.02^(t−1988) to 2011, then 1.02²³ 1.04^(t−2011); g₂ = 1 + 0.05 (t−1988).
    Scalars or arrays."""
    t = np.clip(year, *NASA91_YEARS)
    g1 = np.where(t < 2011.0, 1.02 ** (t - 1988.0), 1.02**23 * 1.04 ** (t - 2011.0))
    return g1, 1.0 + 0.05 * (t - 1988.0)


@lru_cache(maxsize=64)
def _nasa91_size_terms(d_bytes: bytes, shape: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray]:
    """NASA-91's size terms H(d) F₁(d) and F₂(d) of a diameter array [cm] (kept: a cut-rate
    table asks for the same tape's diameters at every altitude and year)."""
    d = np.frombuffer(d_bytes, dtype=float).reshape(shape)
    return nasa91_size_factor(d) * 1.22e-5 * d**-2.5, 8.1e10 * (d + 700.0) ** -6


# ------------------------------------------------------------------------------------------------
# Meteoroids


@dataclass(frozen=True)
class GrunMeteoroids:
    """Grün et al. (1985) interplanetary meteoroid flux at 1 AU (ECSS-E-ST-10-04C §10.2.4.1),
    m in grams, flux of particles of mass ≥ m:

        F₁ = (2.2e3 m^0.306 + 15)^−4.38,  F₂ = 1.3e-9 (m + 1e11 m² + 1e27 m⁴)^−0.36,
        F₃ = 1.3e-16 (m + 1e6 m²)^−0.85,  F = 3.15576e7 (F₁ + F₂ + F₃)  [m⁻² yr⁻¹]

    times the Earth-shielding factor (1 + cos η)/2, sin η = (R_E + 100 km)/(R_E + h), and the
    gravitational focusing factor 1 + R_E/r (ECSS's simplified form; physics-notes mark it
    'check'). Diameter ↔ mass by a sphere of density ``density_kg_m3`` (default 2500 kg/m³, the
    ECSS mean meteoroid density; physics-notes mark it 'check').
    """

    density_kg_m3: float = 2500.0

    def size_flux(self, diameters_m: np.ndarray) -> np.ndarray:
        """3.15576e7 (F₁ + F₂ + F₃) [m⁻² yr⁻¹] at 1 AU of the diameters (class doc)."""
        d = np.asarray(diameters_m, dtype=float)
        m = self.density_kg_m3 * math.pi * d**3 / 6.0 * 1e3  # grams
        f1 = (2.2e3 * m**0.306 + 15.0) ** -4.38
        f2 = 1.3e-9 * (m + 1e11 * m**2 + 1e27 * m**4) ** -0.36
        f3 = 1.3e-16 * (m + 1e6 * m**2) ** -0.85
        return SECONDS_PER_YEAR * (f1 + f2 + f3)

    def cumulative_flux(
        self, diameters_m: np.ndarray, altitude_m: float, inclination_rad: float, year: float
    ) -> np.ndarray:
        return self.size_flux(diameters_m) * _earth_factor(altitude_m)

    def weighted_grid(
        self,
        diameters_m: np.ndarray,
        weights: np.ndarray,
        altitudes_m: np.ndarray,
        inclination_rad: float,
        years: np.ndarray,
    ) -> np.ndarray:
        """Σ_k w_k F(δ_k, h) on the (altitude, year) grid (no inclination or year dependence:
        the sum over δ once, times the Earth's shielding and focusing at each altitude)."""
        at_1_au = float(np.asarray(weights, dtype=float) @ self.size_flux(diameters_m))
        factors = np.array([_earth_factor(float(h)) for h in np.asarray(altitudes_m)])
        return np.repeat((at_1_au * factors)[:, None], np.size(years), axis=1)


def _earth_factor(altitude_m: float) -> float:
    """Grün's flux at altitude h relative to 1 AU: the Earth's shielding (1 + cos η)/2,
    sin η = (R_E + 100 km)/(R_E + h), times the focusing 1 + R_E/r (:class:`GrunMeteoroids`)."""
    r = EARTH_RADIUS_M + altitude_m
    sin_eta = min((EARTH_RADIUS_M + 100e3) / r, 1.0)
    shielding = (1.0 + math.sqrt(1.0 - sin_eta**2)) / 2.0
    focusing = 1.0 + EARTH_RADIUS_M / r
    return shielding * focusing


@dataclass(frozen=True)
class CombinedFlux:
    """The sum of several flux models (e.g. NASA-91 + meteoroids)."""

    models: tuple[FluxModel, ...]

    def cumulative_flux(
        self, diameters_m: np.ndarray, altitude_m: float, inclination_rad: float, year: float
    ) -> np.ndarray:
        total = np.zeros(np.shape(diameters_m))
        for model in self.models:
            total = total + model.cumulative_flux(diameters_m, altitude_m, inclination_rad, year)
        return total

    def weighted_grid(
        self,
        diameters_m: np.ndarray,
        weights: np.ndarray,
        altitudes_m: np.ndarray,
        inclination_rad: float,
        years: np.ndarray,
    ) -> np.ndarray:
        """The sum of the models' :func:`weighted_flux_grid`."""
        total = np.zeros((np.size(altitudes_m), np.size(years)))
        for m in self.models:
            total += weighted_flux_grid(
                m, diameters_m, weights, altitudes_m, inclination_rad, years
            )
        return total


@dataclass(frozen=True)
class ScaledFlux:
    """A flux model times a constant factor (Monte Carlo uncertainty on the debris flux)."""

    model: FluxModel
    factor: float

    def cumulative_flux(
        self, diameters_m: np.ndarray, altitude_m: float, inclination_rad: float, year: float
    ) -> np.ndarray:
        return self.factor * self.model.cumulative_flux(
            diameters_m, altitude_m, inclination_rad, year
        )

    def weighted_grid(
        self,
        diameters_m: np.ndarray,
        weights: np.ndarray,
        altitudes_m: np.ndarray,
        inclination_rad: float,
        years: np.ndarray,
    ) -> np.ndarray:
        """The factor times the model's :func:`weighted_flux_grid`."""
        return self.factor * weighted_flux_grid(
            self.model, diameters_m, weights, altitudes_m, inclination_rad, years
        )


def weighted_flux_grid(
    flux: FluxModel,
    diameters_m: np.ndarray,
    weights: np.ndarray,
    altitudes_m: np.ndarray,
    inclination_rad: float,
    years: np.ndarray,
) -> np.ndarray:
    """Σ_k w_k F(δ_k, h_i, inclination, t_j), shape (n_h, n_t): a quadrature over diameters
    on an (altitude, year) grid (a tape's cut-rate table, physics.survival). Models whose flux
    factors in δ, h and t (NASA-91, Grün, their sums and scalings) do it in a few array
    operations (``weighted_grid``); any other is evaluated point by point. A table of a 25-year
    mission was 0.37 s of Python calls (issue 40)."""
    own = getattr(flux, "weighted_grid", None)
    if own is not None:
        return np.asarray(own(diameters_m, weights, altitudes_m, inclination_rad, years))
    w = np.asarray(weights, dtype=float)
    return np.array(
        [
            [float(w @ flux.cumulative_flux(diameters_m, float(h), inclination_rad, float(y)))
             for y in np.asarray(years)]
            for h in np.asarray(altitudes_m)
        ]
    )  # fmt: skip


# ------------------------------------------------------------------------------------------------
# Two-slope power law (the design paper's parametrization)


@dataclass(frozen=True)
class PowerLawParameters:
    """F = F* (δ/δ*)^{−n₀} for δ < δ*, F* (δ/δ*)^{−n₁} above (slopes of the cumulative flux)."""

    n0: float
    n1: float
    delta_star_m: float
    flux_star: float

    def flux(self, diameters_m: np.ndarray) -> np.ndarray:
        ratio = np.asarray(diameters_m, dtype=float) / self.delta_star_m
        return self.flux_star * np.where(ratio < 1.0, ratio**-self.n0, ratio**-self.n1)


@dataclass(frozen=True)
class PowerLawFlux:
    """The paper's (n₀, n₁, δ*, F*) against altitude, interpolated linearly (log F*, log δ*)
    between table altitudes and held constant outside. Inclination and epoch are those the table
    was made for (the paper's Fig. 1: MASTER at 92°)."""

    altitudes_m: np.ndarray
    n0: np.ndarray
    n1: np.ndarray
    delta_star_m: np.ndarray
    flux_star: np.ndarray

    def parameters(self, altitude_m: float) -> PowerLawParameters:
        h = self.altitudes_m
        return PowerLawParameters(
            n0=float(np.interp(altitude_m, h, self.n0)),
            n1=float(np.interp(altitude_m, h, self.n1)),
            delta_star_m=float(np.exp(np.interp(altitude_m, h, np.log(self.delta_star_m)))),
            flux_star=float(np.exp(np.interp(altitude_m, h, np.log(self.flux_star)))),
        )

    def cumulative_flux(
        self, diameters_m: np.ndarray, altitude_m: float, inclination_rad: float, year: float
    ) -> np.ndarray:
        return self.parameters(altitude_m).flux(diameters_m)

    @classmethod
    def from_csv(cls, path: str | Path) -> PowerLawFlux:
        """Read ``altitude_km,n0,n1,delta_star_m,flux_star_m2_yr`` rows (one header line)."""
        rows = _read_csv_rows(path, ("altitude_km", "n0", "n1", "delta_star_m", "flux_star_m2_yr"))
        data = np.array(
            [
                [r[k] for k in ("altitude_km", "n0", "n1", "delta_star_m", "flux_star_m2_yr")]
                for _, r in rows
            ]
        )
        order = np.argsort(data[:, 0])
        data = data[order]
        for line, r in rows:
            if (
                r["n0"] <= 2.0
                or r["n1"] <= 1.0
                or r["delta_star_m"] <= 0
                or r["flux_star_m2_yr"] <= 0
            ):
                raise FluxTableError(f"{path}, line {line}: need n0 > 2, n1 > 1, δ* > 0, F* > 0")
        return cls(data[:, 0] * 1e3, data[:, 1], data[:, 2], data[:, 3], data[:, 4])


def fit_power_law(
    model: FluxModel,
    altitude_m: float,
    inclination_rad: float,
    year: float,
    d_min_m: float = 1e-4,
    d_max_m: float = 2e-2,
) -> PowerLawParameters:
    """Least-squares two-slope fit (continuous at δ*) of log F against log δ on [d_min, d_max].

    The paper's parameters come from MASTER; this gives the same parametrization for any model
    (the default when ``debris = 'power-law'`` has no table: fitted to NASA-91).
    """
    from scipy.optimize import minimize_scalar  # here, not at import: start-up (issue 19)

    d = np.geomspace(d_min_m, d_max_m, 121)
    y = np.log(model.cumulative_flux(d, altitude_m, inclination_rad, year))
    x = np.log(d)

    def solve(x_star: float) -> tuple[float, np.ndarray]:
        # y = a − n0 (x − x*) below, a − n1 (x − x*) above: linear least squares in (a, n0, n1)
        design = np.column_stack(
            [np.ones_like(x), -np.minimum(x - x_star, 0.0), -np.maximum(x - x_star, 0.0)]
        )
        coef, *_ = np.linalg.lstsq(design, y, rcond=None)
        return float(np.sum((design @ coef - y) ** 2)), coef

    candidates = x[10:-10]
    k = int(np.argmin([solve(xs)[0] for xs in candidates]))
    lo, hi = candidates[max(k - 1, 0)], candidates[min(k + 1, candidates.size - 1)]
    x_star = float(
        minimize_scalar(
            lambda xs: solve(xs)[0], bounds=(lo, hi), method="bounded", options={"xatol": 1e-10}
        ).x
    )
    coef = solve(x_star)[1]
    return PowerLawParameters(
        n0=float(coef[1]),
        n1=float(coef[2]),
        delta_star_m=math.exp(x_star),
        flux_star=float(math.exp(coef[0])),
    )


# ------------------------------------------------------------------------------------------------
# User tables

_FLUX_FLOOR = 1e-30  # zero entries (no particles that large) become this before taking logs


@dataclass(frozen=True)
class TabulatedFlux:
    """Cumulative flux tables at several altitudes (and optionally inclinations), interpolated
    log-log in diameter and in altitude (and linearly in inclination); beyond the table's
    diameters, the end segments' power laws continue; beyond its altitudes, the nearest table."""

    altitudes_m: np.ndarray  # (n_h,)
    inclinations_rad: np.ndarray  # (n_i,), a single NaN when the table has no inclinations
    log_diameters: np.ndarray  # (n_d,)
    log_flux: np.ndarray  # (n_i, n_h, n_d)

    def cumulative_flux(
        self, diameters_m: np.ndarray, altitude_m: float, inclination_rad: float, year: float
    ) -> np.ndarray:
        x = np.log(np.asarray(diameters_m, dtype=float))
        per_incl = [self._at_altitude(k, x, altitude_m) for k in range(self.log_flux.shape[0])]
        if len(per_incl) == 1:
            return np.exp(per_incl[0])
        incl = self.inclinations_rad
        i = float(np.clip(inclination_rad, incl[0], incl[-1]))
        j = int(np.clip(np.searchsorted(incl, i) - 1, 0, incl.size - 2))
        t = (i - incl[j]) / (incl[j + 1] - incl[j])
        return np.exp((1.0 - t) * per_incl[j] + t * per_incl[j + 1])

    def _at_altitude(self, k: int, x: np.ndarray, altitude_m: float) -> np.ndarray:
        h = self.altitudes_m
        curves = [_loglog(self.log_diameters, self.log_flux[k, j], x) for j in range(h.size)]
        if h.size == 1:
            return curves[0]
        a = float(np.clip(altitude_m, h[0], h[-1]))
        j = int(np.clip(np.searchsorted(h, a) - 1, 0, h.size - 2))
        t = (math.log(a) - math.log(h[j])) / (math.log(h[j + 1]) - math.log(h[j]))
        return (1.0 - t) * curves[j] + t * curves[j + 1]


def _loglog(xs: np.ndarray, ys: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Piecewise-linear interpolation of y(x) with linear extrapolation from the end segments."""
    y = np.interp(x, xs, ys)
    lo_slope = (ys[1] - ys[0]) / (xs[1] - xs[0])
    hi_slope = (ys[-1] - ys[-2]) / (xs[-1] - xs[-2])
    y = np.where(x < xs[0], ys[0] + lo_slope * (x - xs[0]), y)
    return np.where(x > xs[-1], ys[-1] + hi_slope * (x - xs[-1]), y)


def load_flux_table(path: str | Path) -> TabulatedFlux:
    """Read a flux table: the plain CSV format, or a manifest of MASTER-8 files.

    Plain CSV (header line, then rows; ``#`` lines are comments)::

        altitude_km,diameter_m,flux_m2_yr            (or with inclination_deg as 2nd column)
        800,1e-4,12.5
        ...

    Manifest of MASTER-8 cumulative diameter files (one per altitude, optionally inclination),
    paths relative to the manifest::

        altitude_km,file                              (or altitude_km,inclination_deg,file)
        700,master_700km_c.dia

    A MASTER-8 file has ``#`` header lines, then rows whose first column is the diameter [m] and
    last column the total flux [m⁻² yr⁻¹] (per-source columns between).
    """
    path = Path(path)
    header, _ = _header(path)
    if "file" in header:
        return _from_manifest(path, header)
    required = ("altitude_km", "diameter_m", "flux_m2_yr")
    with_incl = "inclination_deg" in header
    rows = _read_csv_rows(path, required + (("inclination_deg",) if with_incl else ()))
    points: dict[tuple[float, float], list[tuple[float, float]]] = {}
    for line, r in rows:
        if r["diameter_m"] <= 0 or r["flux_m2_yr"] < 0 or r["altitude_km"] <= 0:
            raise FluxTableError(
                f"{path}, line {line}: diameter and altitude must be > 0 and flux ≥ 0"
            )
        key = (r["inclination_deg"] if with_incl else math.nan, r["altitude_km"])
        points.setdefault(key, []).append((r["diameter_m"], r["flux_m2_yr"]))
    curves = {k: np.array(sorted(v)) for k, v in points.items()}
    return _assemble(path, curves)


def read_master_file(path: str | Path) -> np.ndarray:
    """(diameter [m], total flux [m⁻² yr⁻¹]) rows of a MASTER-8 cumulative diameter file."""
    path = Path(path)
    rows = []
    lines = _table_text(path, lenient=True).splitlines()
    for number, text in enumerate(lines, start=1):
        text = text.strip()
        if not text or text.startswith("#"):
            continue
        fields = text.replace(",", " ").split()
        try:
            values = [float(f) for f in fields]
        except ValueError:
            raise FluxTableError(f"{path}, line {number}: not numbers: {text[:60]!r}") from None
        if len(values) < 2:
            raise FluxTableError(f"{path}, line {number}: needs a diameter and a flux column")
        if values[0] <= 0 or values[-1] < 0 or not all(map(math.isfinite, values)):
            raise FluxTableError(f"{path}, line {number}: diameter must be > 0 and flux ≥ 0")
        rows.append((values[0], values[-1]))
    if len(rows) < 2:
        raise FluxTableError(f"{path}: needs at least two data rows")
    return np.array(sorted(rows))


def _from_manifest(path: Path, header: Sequence[str]) -> TabulatedFlux:
    with_incl = "inclination_deg" in header
    curves: dict[tuple[float, float], np.ndarray] = {}
    lines = _table_text(path).splitlines()
    reader = csv.DictReader(line for line in lines if not line.lstrip().startswith("#"))
    numbers = [n for n, line in enumerate(lines, start=1) if not line.lstrip().startswith("#")]
    for row, number in zip(reader, numbers[1:], strict=False):
        try:
            altitude = float(row["altitude_km"])
            incl = float(row["inclination_deg"]) if with_incl else math.nan
            file = row["file"].strip()
        except (TypeError, ValueError, KeyError, AttributeError):
            raise FluxTableError(
                f"{path}, line {number}: expected altitude_km"
                f"{',inclination_deg' if with_incl else ''},file"
            ) from None
        curves[(incl, altitude)] = read_master_file(path.parent / file)
    return _assemble(path, curves)


def _assemble(path: Path, curves: dict[tuple[float, float], np.ndarray]) -> TabulatedFlux:
    if not curves:
        raise FluxTableError(f"{path}: no data rows")
    incls = sorted({k[0] for k in curves}, key=lambda v: (math.isnan(v), v))
    alts = sorted({k[1] for k in curves})
    grid = np.unique(np.concatenate([c[:, 0] for c in curves.values()]))
    if grid.size < 2:
        raise FluxTableError(f"{path}: needs at least two diameters")
    log_d = np.log(grid)
    log_f = np.empty((len(incls), len(alts), grid.size))
    for a, incl in enumerate(incls):
        for b, alt in enumerate(alts):
            key = next(
                (
                    k
                    for k in curves
                    if k[1] == alt and (k[0] == incl or (math.isnan(k[0]) and math.isnan(incl)))
                ),
                None,
            )
            if key is None:
                raise FluxTableError(
                    f"{path}: no table for altitude {alt} km, inclination "
                    f"{incl} deg (the tables must form a full grid)"
                )
            c = curves[key]
            if c.shape[0] < 2:
                raise FluxTableError(f"{path}: altitude {alt} km has fewer than two diameters")
            ys = np.log(np.maximum(c[:, 1], _FLUX_FLOOR))
            log_f[a, b] = _loglog(np.log(c[:, 0]), ys, log_d)
    incl_rad = np.radians(np.array(incls, dtype=float))
    return TabulatedFlux(np.array(alts) * 1e3, incl_rad, log_d, log_f)


def _table_text(path: Path, lenient: bool = False) -> str:
    """A table file's text by the guarded reader (a regular file ≤ 8 MiB, never a device or a
    FIFO: :mod:`baretether.user_files`); ``lenient``: undecodable bytes replaced (MASTER's
    files carry Latin-1 degree signs in their comments)."""
    try:
        if lenient:
            return read_bytes(path, "debris table").decode("utf-8", errors="replace")
        return read_text(path, "debris table")
    except UserFileError as exc:
        raise FluxTableError(str(exc)) from None


def _header(path: Path) -> tuple[list[str], int]:
    lines = _table_text(path).splitlines()
    for number, line in enumerate(lines, start=1):
        if line.strip() and not line.lstrip().startswith("#"):
            return [h.strip() for h in line.split(",")], number
    raise FluxTableError(f"{path}: empty (no header line)")


def _read_csv_rows(path: str | Path, columns: Sequence[str]) -> list[tuple[int, dict[str, float]]]:
    """Numeric rows of a CSV with a header; each with its line number. Errors name the line."""
    path = Path(path)
    header, header_line = _header(path)
    missing = [c for c in columns if c not in header]
    if missing:
        names = [h for h in header if h.isidentifier()][:12]  # column names, never other text
        raise FluxTableError(
            f"{path}, line {header_line}: header lacks {', '.join(missing)} "
            f"(found {', '.join(names) if names else 'no column names'})"
        )
    index = {c: header.index(c) for c in columns}
    rows = []
    lines = _table_text(path).splitlines()
    for number, line in enumerate(lines, start=1):
        if number <= header_line or not line.strip() or line.lstrip().startswith("#"):
            continue
        fields = [f.strip() for f in line.split(",")]
        if len(fields) != len(header):
            raise FluxTableError(
                f"{path}, line {number}: {len(fields)} fields, header has {len(header)}"
            )
        try:
            row = {c: float(fields[i]) for c, i in index.items()}
        except ValueError:
            raise FluxTableError(
                f"{path}, line {number}: not a number in {line.strip()!r}"
            ) from None
        if not all(math.isfinite(v) for v in row.values()):
            raise FluxTableError(f"{path}, line {number}: values must be finite")
        rows.append((number, row))
    if not rows:
        raise FluxTableError(f"{path}: no data rows")
    return rows


@dataclass(frozen=True)
class FittedPowerLaw:
    """The two-slope law fitted, at each altitude asked, to another model (default NASA-91):
    what ``debris = 'power-law'`` means when no parameter table is given."""

    base: FluxModel

    def cumulative_flux(
        self, diameters_m: np.ndarray, altitude_m: float, inclination_rad: float, year: float
    ) -> np.ndarray:
        p = fit_power_law(self.base, altitude_m, inclination_rad, year)
        return p.flux(diameters_m)


def build_flux_model(
    name: str,
    table_path: str | None = None,
    solar_flux_sfu: float | Callable[[float], float] = 140.0,
    scale: float = 1.0,
) -> FluxModel:
    """The flux model the mission file names (``models.debris``; see config.DEBRIS_MODELS)."""
    debris, _, extra = name.partition("+")
    if extra not in ("", "meteoroids"):
        raise ValueError(f"debris model {name!r}: only '+meteoroids' may be added")
    nasa = NASA91(solar_flux_sfu=solar_flux_sfu)
    model: FluxModel
    if debris == "nasa91":
        model = nasa
    elif debris == "meteoroids":
        model = GrunMeteoroids()
    elif debris == "power-law":
        model = PowerLawFlux.from_csv(table_path) if table_path else FittedPowerLaw(nasa)
    elif debris == "table":
        if table_path is None:
            raise ValueError("debris = 'table' needs a table file")
        model = load_flux_table(table_path)
    else:
        raise ValueError(f"unknown debris model {name!r}")
    if extra == "meteoroids":
        model = CombinedFlux((model, GrunMeteoroids()))
    return model if scale == 1.0 else ScaledFlux(model, scale)
