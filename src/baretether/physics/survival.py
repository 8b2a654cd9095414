"""Tether survival against debris: fatal-impact rate per unit length and cut probability.

Tape of width w and thickness h (manual eqs. 52–55; Khan & Sanmartín, J. Spacecr. Rockets 50,
2013; Adv. Space Res. 53, 2014). θ is the angle between the particle velocity and the tape normal,
W′(θ) = w cos θ + h sin θ the projected width, δ_min = max(f_m W′, δ*_min) the smallest cutting
diameter with f_m = 1/3 and δ*_min = (2/3)√(wh/π), D_eff = δ + W′ − δ_min, δ_∞ = 1 m:

    ṅ_c = −(2/π) ∫₀^{π/2} dθ ∫_{δ_min}^{δ_∞} D_eff (dF/dδ) dδ
        = (2/π) ∫₀^{π/2} [ W′ F(δ_min) + ∫_{δ_min}^{δ_∞} F dδ − (δ_∞ + W′ − δ_min) F(δ_∞) ] dθ

(integration by parts, eq. 55), in cuts per metre of tether per year for F in m⁻² yr⁻¹. The θ
integral is split at θ* (where f_m W′ = δ*_min, the kink of δ_min) and both integrals use
Gauss–Legendre, the inner one in ln δ. Round wire of diameter D (paper eq. 2): δ_m = D/3,
D_eff = D + δ − δ_m, no angle average.

Cuts along a deorbit: N_c = ∫ L ṅ_c(H, i, t) dt (manual eq. 56) is the expected number of fatal
impacts; the cut probability is 1 − e^{−N_c}, the survival e^{−N_c}.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from baretether.constants import SECONDS_PER_YEAR
from baretether.environment.debris import FluxModel, PowerLawParameters, weighted_flux_grid
from baretether.jit import njit

F_M = 1.0 / 3.0
"""Fraction of the projected width a particle must have to cut the tape (manual eq. 53)."""
DELTA_INFINITY_M = 1.0
"""Upper debris size: larger objects are tracked and avoided (manual §0.4.4)."""

_THETA_X, _THETA_W = np.polynomial.legendre.leggauss(48)
_DELTA_X, _DELTA_W = np.polynomial.legendre.leggauss(64)


def tape_min_cutting_diameter(width_m: float, thickness_m: float) -> float:
    """δ*_min = (2/3)√(wh/π) (manual eq. 54)."""
    return (2.0 / 3.0) * math.sqrt(width_m * thickness_m / math.pi)


def tape_fatal_rate(
    flux: FluxModel,
    altitude_m: float,
    inclination_rad: float,
    year: float,
    width_m: float,
    thickness_m: float,
) -> float:
    """Fatal impacts per metre of tape per year, ṅ_c (manual eqs. 52–55), for any flux model."""
    diameters, weights = tape_rate_quadrature(width_m, thickness_m)
    return float(weights @ flux.cumulative_flux(diameters, altitude_m, inclination_rad, year))


@lru_cache(maxsize=512)
def tape_rate_quadrature(width_m: float, thickness_m: float) -> tuple[np.ndarray, np.ndarray]:
    """Diameters δ_k [m] and weights W_k [m] with ṅ_c = Σ_k W_k F(δ_k) for any flux F.

    Eq. 55 is linear in F, and its nodes depend on the tape alone: the θ nodes (split at θ*),
    δ_min(θ) at each, the inner Gauss–Legendre nodes in ln δ on [δ_min, δ_∞], and δ_∞. So the
    quadrature is set up once per tape and one flux call per (altitude, year) gives ṅ_c
    (a cut-rate table: 5× fewer flux calls, no per-point set-up; issue 19)."""
    if not (width_m > 0.0 and thickness_m > 0.0):
        raise ValueError(f"tape width {width_m!r} and thickness {thickness_m!r} must be > 0")
    d_star = tape_min_cutting_diameter(width_m, thickness_m)

    def projected(theta: np.ndarray | float) -> np.ndarray | float:
        return width_m * np.cos(theta) + thickness_m * np.sin(theta)

    # θ* where f_m W′ falls to δ*_min on (θ₀, π/2]: W′ = w cos θ + h sin θ = R cos(θ − θ₀) with
    # R = √(w² + h²), θ₀ = atan(h/w), so θ* = θ₀ + acos(δ*_min/(f_m R)), in closed form
    theta_0 = math.atan2(thickness_m, width_m)
    pieces = [(0.0, math.pi / 2.0)]
    g0, g1 = F_M * projected(theta_0) - d_star, F_M * projected(math.pi / 2.0) - d_star
    if g0 > 0.0 > g1:
        theta_star = theta_0 + math.acos(d_star / (F_M * math.hypot(width_m, thickness_m)))
        pieces = [(0.0, theta_star), (theta_star, math.pi / 2.0)]
    diameters: list[np.ndarray] = [np.array([DELTA_INFINITY_M])]
    weights: list[np.ndarray] = []
    w_inf = 0.0
    hi = math.log(DELTA_INFINITY_M)
    for a, b in pieces:
        theta = 0.5 * (b - a) * _THETA_X + 0.5 * (b + a)
        q = 0.5 * (b - a) * _THETA_W
        w_proj = projected(theta)
        d_min = np.maximum(F_M * w_proj, d_star)
        lo = np.log(d_min)[:, None]
        nodes = np.exp(0.5 * (hi - lo) * _DELTA_X[None, :] + 0.5 * (hi + lo))
        diameters += [d_min, nodes.ravel()]
        weights += [q * w_proj, (q[:, None] * 0.5 * (hi - lo) * _DELTA_W[None, :] * nodes).ravel()]
        w_inf -= float(np.sum(q * (DELTA_INFINITY_M + w_proj - d_min)))
    scale = 2.0 / math.pi
    out = np.concatenate(diameters), scale * np.concatenate([[w_inf], *weights])
    for array in out:
        array.flags.writeable = False
    return out


def wire_fatal_rate(
    flux: FluxModel, altitude_m: float, inclination_rad: float, year: float, diameter_m: float
) -> float:
    """Fatal impacts per metre of round wire per year (paper eq. 2): δ_m = D/3."""
    d_min = np.array([F_M * diameter_m])
    inner = _integral_of_flux(flux, d_min, altitude_m, inclination_rad, year)[0]
    f_min, f_inf = flux.cumulative_flux(
        np.array([d_min[0], DELTA_INFINITY_M]), altitude_m, inclination_rad, year
    )
    return float(diameter_m * f_min + inner - (diameter_m + DELTA_INFINITY_M - d_min[0]) * f_inf)


def _integral_of_flux(
    flux: FluxModel, lower_m: np.ndarray, altitude_m: float, inclination_rad: float, year: float
) -> np.ndarray:
    """∫_{lower}^{δ_∞} F dδ for each lower limit, Gauss–Legendre in ln δ (one flux call)."""
    lo = np.log(np.asarray(lower_m, dtype=float))[:, None]
    hi = math.log(DELTA_INFINITY_M)
    s = 0.5 * (hi - lo) * _DELTA_X[None, :] + 0.5 * (hi + lo)
    d = np.exp(s)
    f = flux.cumulative_flux(d.ravel(), altitude_m, inclination_rad, year).reshape(d.shape)
    return np.sum(0.5 * (hi - lo) * _DELTA_W[None, :] * f * d, axis=1)


def tape_fatal_rate_power_law(p: PowerLawParameters, width_m: float, thickness_m: float) -> float:
    """The design paper's closed form for a two-slope power-law flux (its eq. 3, corrected as in
    physics-notes §3: the square root on πw/4h and the factor δ*F*):

        ṅ_c ≈ [ (3n₀+2)/(π(n₀−2)) (3δ*/w)^{n₀−1} (πw/4h)^{(n₀−2)/2} − (n₁−n₀)/((n₁−1)(n₀−1)) ] δ*F*

    with n₀ the cumulative slope below δ* and n₁ above; needs n₀ > 2. Per metre per year.
    """
    n0, n1 = p.n0, p.n1
    if n0 <= 2.0 or n1 <= 1.0:
        raise ValueError(f"closed form needs n0 > 2 and n1 > 1 (got n0 = {n0}, n1 = {n1})")
    main = (
        (3.0 * n0 + 2.0)
        / (math.pi * (n0 - 2.0))
        * (3.0 * p.delta_star_m / width_m) ** (n0 - 1.0)
        * (math.pi * width_m / (4.0 * thickness_m)) ** ((n0 - 2.0) / 2.0)
    )
    correction = (n1 - n0) / ((n1 - 1.0) * (n0 - 1.0))
    return (main - correction) * p.delta_star_m * p.flux_star


@dataclass(frozen=True)
class CutRateTable:
    """ṅ_c tabulated against altitude and year for one tape and inclination, for propagation.

    ``log_rate[i, j]`` = ln ṅ_c at ``altitudes_m[i]``, ``years[j]``; look-ups are bilinear in
    (altitude, year) on ln ṅ_c and clamp outside the grid (:func:`cut_rate_kernel`). Rebuild when
    the inclination moves by more than 0.5° (manual §0.4.4).
    """

    altitudes_m: np.ndarray
    years: np.ndarray
    log_rate: np.ndarray
    inclination_rad: float

    def rate(self, altitude_m: float, year: float) -> float:
        """Fatal impacts per metre per year at (altitude, year)."""
        return cut_rate_kernel(self.altitudes_m, self.years, self.log_rate, altitude_m, year)


def build_cut_rate_table(
    flux: FluxModel,
    inclination_rad: float,
    width_m: float,
    thickness_m: float,
    altitudes_m: np.ndarray,
    years: np.ndarray,
) -> CutRateTable:
    """Evaluate :func:`tape_fatal_rate` on the (altitude, year) grid."""
    altitudes_m = np.asarray(altitudes_m, dtype=float)
    years = np.atleast_1d(np.asarray(years, dtype=float))
    diameters, weights = tape_rate_quadrature(width_m, thickness_m)
    rates = weighted_flux_grid(flux, diameters, weights, altitudes_m, inclination_rad, years)
    return CutRateTable(altitudes_m, years, np.log(np.maximum(rates, 1e-300)), inclination_rad)


@njit(cache=True, refcount=False)
def cut_rate_kernel(
    altitudes_m: np.ndarray, years: np.ndarray, log_rate: np.ndarray, altitude_m: float, year: float
) -> float:
    """Bilinear look-up of ln ṅ_c on a (possibly non-uniform) grid, clamped at its edges."""
    n_h, n_y = altitudes_m.size, years.size
    h = min(max(altitude_m, altitudes_m[0]), altitudes_m[n_h - 1])
    i = min(max(np.searchsorted(altitudes_m, h) - 1, 0), n_h - 2)
    t = (h - altitudes_m[i]) / (altitudes_m[i + 1] - altitudes_m[i])
    if n_y == 1:
        return math.exp((1.0 - t) * log_rate[i, 0] + t * log_rate[i + 1, 0])
    y = min(max(year, years[0]), years[n_y - 1])
    j = min(max(np.searchsorted(years, y) - 1, 0), n_y - 2)
    s = (y - years[j]) / (years[j + 1] - years[j])
    low = (1.0 - t) * log_rate[i, j] + t * log_rate[i + 1, j]
    high = (1.0 - t) * log_rate[i, j + 1] + t * log_rate[i + 1, j + 1]
    return math.exp((1.0 - s) * low + s * high)


def expected_cuts(times_s: np.ndarray, rates_per_m_yr: np.ndarray, length_m: float) -> np.ndarray:
    """Cumulative N_c(t) = ∫ L ṅ_c dt (manual eq. 56), the expected number of fatal impacts, by
    the trapezoid rule over a history."""
    times_s = np.asarray(times_s, dtype=float)
    rates = np.asarray(rates_per_m_yr, dtype=float) * length_m / SECONDS_PER_YEAR
    steps = 0.5 * (rates[1:] + rates[:-1]) * np.diff(times_s)
    return np.concatenate([[0.0], np.cumsum(steps)])


def survival_probability(n_c: float | np.ndarray) -> float | np.ndarray:
    """Probability of no cut, e^{−N_c} (Poisson impacts)."""
    return np.exp(-np.asarray(n_c))


def cut_probability_of(n_c: float) -> float:
    """The probability of at least one cut, 1 − e^(−N_c), for N_c expected fatal impacts
    (Poisson impacts, physics-notes §11; ≈ N_c only while N_c ≪ 1)."""
    return -math.expm1(-n_c)
