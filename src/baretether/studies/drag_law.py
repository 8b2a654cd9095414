"""The law fitted to a drag fit's arcs (issue 44; :mod:`baretether.studies.drag_fit` makes the
arcs): weighted least squares on y_k = ln B_k,

    y_k = c_s(k) + β x_k + ε_k,   var ε_k = σ_noise,k² + s²,

one level c per segment of constant area, β the fitted drag's response to solar activity
(x_k = ⟨ln F̄10.7⟩ − ln 150 sfu over the arc), s the arc-to-arc scatter the model leaves
(Paule–Mandel: Σ r²/var = n − p; the prior :data:`PRIOR_ARC_SIGMA` without degrees of
freedom); the bad-set test against the law of the other arcs; one change of area by the drop
of −2 ln L; the prediction of a new arc and its 90 % quantile (Student's t with the fit's
degrees of freedom). The reasons for each rule are in drag_fit's module doc.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from datetime import datetime
from typing import Any

import numpy as np

from baretether.mission.reentry_window import QUANTILE_Z

PRIOR_ARC_SIGMA = 0.15
"""s when the arcs leave no degree of freedom: NRLMSIS-class density error, 1σ (physics-notes
§11; the compliance study's default air_density_sigma)."""
F107_REFERENCE_SFU = 150.0
"""x = 0 at this 81-day F10.7 [sfu] (a mid-cycle level; only moves where c is read)."""
MIN_SOLAR_SPREAD = 0.1
"""β is fitted only when the arcs' x spread (max − min) is at least this (F̄ varies by 10 %)."""
POPULATION_SOLAR_EXPONENT = 0.30
POPULATION_SOLAR_SIGMA = 0.12
"""β for an object whose own arcs cannot tell it (fewer than three, or all at one activity):
the population's, and its σ for a new object. Estimated, not tuned: the 14 objects of the
development set of real re-entries (tests/data/reentries/, 2019–2024) whose arcs fit their own
β give 0.05–0.65, weighted mean 0.30 ± 0.04 with a between-object spread τ = 0.11 (Paule–Mandel);
σ = √(τ² + 0.04²). It is a property of the thermosphere model in this pipeline (its density
error follows solar activity: every object's B is lower at solar minimum), not of an object,
so it carries to objects outside the set (docs/validation.md says what it changes there)."""
OUTLIER_Z = 3.0
"""|standardised residual| beyond which two adjacent arcs of opposite sign flag their set."""
MIN_JUDGING_DOF = 3
"""A set is judged bad only by a law of the other arcs with this many degrees of freedom."""
CHANGE_CHI2 = 10.83
"""Δχ² that accepts a change of area (χ² with one degree of freedom at p = 0.001)."""


@dataclass(frozen=True)
class Arc:
    """One arc between consecutive kept element sets and the B it asks for."""

    start: datetime
    end: datetime
    start_altitude_km: float
    """Mean a − R_E at the start [km]."""
    end_altitude_km: float
    observed_decay_m: float
    """Mean a at the start minus mean a at the end [m] (> 0)."""
    coefficient_m2_kg: float
    """B_k: C_D A/M that reproduces this arc's decay [m²/kg]."""
    log_activity: float
    """x_k = ⟨ln F̄10.7⟩ − ln 150 sfu over the arc, weighted by |da/dt|."""
    noise: float
    """σ(ln B_k) from the element sets' mean-a scatter."""
    segment: int = 0
    residual_z: float = 0.0
    """(ln B_k − fit)/σ_k after the fit."""
    model_track: tuple[tuple[float, float], ...] = ()
    """The fitted run's (days from the start, mean altitude [km]), thinned (for the figure)."""

    def as_dict(self) -> dict[str, Any]:
        return {
            "start": self.start.isoformat(),
            "end": self.end.isoformat(),
            "start_altitude_km": self.start_altitude_km,
            "end_altitude_km": self.end_altitude_km,
            "observed_decay_m": self.observed_decay_m,
            "coefficient_m2_kg": self.coefficient_m2_kg,
            "mean_f107a_sfu": F107_REFERENCE_SFU * math.exp(self.log_activity),
            "noise_log": self.noise,
            "segment": self.segment,
            "residual_z": self.residual_z,
        }


@dataclass
class Law:
    """The weighted least-squares fit of ln B_k (module doc)."""

    params: np.ndarray
    cov: np.ndarray
    residual_z: np.ndarray
    chi2: float
    arc_sigma: float
    dof: int
    fits_beta: bool
    segments: np.ndarray
    x_range: tuple[float, float]
    """The arcs' activity range: an object's own β is not extrapolated beyond it."""
    x_level: float
    """The activity the last segment's level c stands for without a β of the object's own
    (its arcs' x, weighted as in the fit): the population's β moves B from there."""
    m2ll: float
    """−2 ln L of the arcs under the law (Gaussian in ln B, up to a constant)."""


def _solve(arcs: list[Arc], segments: np.ndarray, fits_beta: bool, s: float) -> tuple[Any, ...]:
    y = np.log([a.coefficient_m2_kg for a in arcs])
    x = np.array([a.log_activity for a in arcs])
    n_seg = int(segments.max()) + 1
    cols = [(segments == j).astype(float) for j in range(n_seg)]
    if fits_beta:
        cols.append(x)
    design = np.column_stack(cols)
    var = np.array([a.noise for a in arcs]) ** 2 + s * s
    w = 1.0 / var
    normal = design.T @ (design * w[:, None])
    cov = np.linalg.pinv(normal)
    params = cov @ (design.T @ (w * y))
    resid = y - design @ params
    return params, cov, resid, var, design.shape[1]


def fit_law(arcs: list[Arc], segments: np.ndarray, fits_beta: bool) -> Law:
    """The law with s by Paule–Mandel: Σ r²/(σ_k² + s²) = n − p (module doc)."""
    n = len(arcs)
    p = int(segments.max()) + 1 + int(fits_beta)
    dof = n - p
    if dof <= 0:
        s = PRIOR_ARC_SIGMA
    else:

        def excess(s: float) -> float:
            *_, resid, var, _ = _solve(arcs, segments, fits_beta, s)
            return float(np.sum(resid * resid / var)) - dof

        if excess(0.0) <= 0.0:
            s = 0.0
        else:
            lo, hi = 0.0, 1.0
            while excess(hi) > 0.0 and hi < 10.0:
                hi *= 2.0
            for _ in range(50):
                mid = 0.5 * (lo + hi)
                lo, hi = (mid, hi) if excess(mid) > 0.0 else (lo, mid)
            s = hi
    params, cov, resid, var, _ = _solve(arcs, segments, fits_beta, s)
    x = np.array([a.log_activity for a in arcs])
    last = segments == segments.max()
    x_level = float(np.sum(x[last] / var[last]) / np.sum(1.0 / var[last]))
    chi2 = float(np.sum(resid**2 / var))
    return Law(params, cov, resid / np.sqrt(var), chi2, s, dof, fits_beta, segments,
                (float(x.min()), float(x.max())), x_level,
                chi2 + float(np.sum(np.log(var))))  # fmt: skip


def bad_sets(arcs: list[Arc], law: Law) -> list[tuple[int, float, float]]:
    """(k, z before, z after) of each set k (between arcs k−1 and k) whose two arcs stand
    beyond ±OUTLIER_Z of opposite signs from the law fitted to the *other* arcs (so the bad
    set's own pull on s does not hide it; module doc)."""
    found = []
    for k in range(1, len(arcs)):
        keep = [j for j in range(len(arcs)) if j not in (k - 1, k)]
        levels = sorted({int(law.segments[j]) for j in keep})
        if len(keep) < 2 or not {int(law.segments[k - 1]), int(law.segments[k])} <= set(levels):
            continue
        index = {level: n for n, level in enumerate(levels)}
        sub = [arcs[j] for j in keep]
        x = [a.log_activity for a in sub]
        beta = law.fits_beta and len(sub) >= 3 and max(x) - min(x) >= MIN_SOLAR_SPREAD
        other = fit_law(sub, np.array([index[int(law.segments[j])] for j in keep]), beta)
        if other.dof < MIN_JUDGING_DOF:  # too few others to tell a bad set from the law's shape
            continue
        z = []
        for j in (k - 1, k):
            g = np.zeros(other.params.size)
            g[index[int(law.segments[j])]] = 1.0
            if other.fits_beta:
                g[-1] = arcs[j].log_activity
            var = float(g @ other.cov @ g) + other.arc_sigma**2 + arcs[j].noise ** 2
            z.append(
                (math.log(arcs[j].coefficient_m2_kg) - float(g @ other.params)) / math.sqrt(var)
            )
        if z[0] * z[1] < 0.0 and min(abs(z[0]), abs(z[1])) > OUTLIER_Z:
            found.append((k, z[0], z[1]))
    return found


def best_law(arcs: list[Arc]) -> tuple[Law, list[str]]:
    """The law on one segment, or with one change of area where that lowers −2 ln L (each
    model with its own s) by more than CHANGE_CHI2; the last segment needs two arcs or more
    (one arc alone cannot tell a change from its own scatter) (module doc)."""
    x = np.array([a.log_activity for a in arcs])
    fits_beta = len(arcs) >= 3 and float(x.max() - x.min()) >= MIN_SOLAR_SPREAD
    law = fit_law(arcs, np.zeros(len(arcs), dtype=int), fits_beta)
    best, best_gain = None, CHANGE_CHI2
    for j in range(1, len(arcs) - 1):
        split = fit_law(arcs, (np.arange(len(arcs)) >= j).astype(int), fits_beta)
        if split.dof < 1:
            continue
        gain = law.m2ll - split.m2ll
        if gain > best_gain:
            best, best_gain = split, gain
    if best is None:
        return law, []
    first = int(np.argmax(best.segments))
    return best, [arcs[first].start.isoformat()]


def prediction(law: Law, x_pred: float) -> tuple[float, float]:
    """(ln B, σ of ln B) of a new arc of the last segment at activity x_pred. With the
    object's own β, held within the activity its arcs saw (fitted from minimum to mid-cycle,
    it over-corrects at the maximum, where B saturates); without one, the population's β
    (:data:`POPULATION_SOLAR_EXPONENT`) from the activity of the last segment's arcs, its σ
    in the variance."""
    g = np.zeros(law.params.size)
    g[int(law.segments.max())] = 1.0
    shift = shift_var = 0.0
    if law.fits_beta:
        g[-1] = min(max(x_pred, law.x_range[0]), law.x_range[1])
    else:
        dx = x_pred - law.x_level
        shift, shift_var = POPULATION_SOLAR_EXPONENT * dx, (POPULATION_SOLAR_SIGMA * dx) ** 2
    mean = float(g @ law.params) + shift
    var = float(g @ law.cov @ g) + law.arc_sigma**2 + shift_var
    return mean, math.sqrt(max(var, 0.0))


def quantile(dof: int) -> float:
    """The 90 % two-sided quantile: Student's t with the fit's degrees of freedom (the scatter
    s is estimated from them), normal when s is the prior."""
    if dof <= 0:
        return QUANTILE_Z
    from scipy.stats import t

    return float(t.ppf(0.95, dof))
