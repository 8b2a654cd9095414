"""The satellite's ballistic coefficient from its whole element-set history (issues 26 and 44).

The largest unknown of a natural decay is B = C_D A/M. Given an object's element sets (TLEs or
OMM, :func:`baretether.tle.read_element_history`), B is fitted so that the averaged model's
natural decay (drag and J2 on, the mission's environment: the recorded solar indices,
NRLMSIS 2.1) reproduces the decay of the mean semi-major axis over *every* arc between
consecutive element sets at once.

**Mean elements, compared honestly.** SGP4's mean motion is a Brouwer/Kozai mean of SGP4's own
theory, not the mean of this model; comparing it with our mean a would bias B by the
difference of the two theories (kilometres in a). So neither end uses it: each element set is
propagated by SGP4 to its own epoch (the osculating TEME state, taken as GEI), and that state
is reduced to this model's mean a by the same average the averaged model starts from (the time
mean of h and e over one J2-only orbit, :func:`baretether.mission.averaged.mean_vectors_j2`).
Each arc starts from that same state, so model and "observation" share one convention.

**One arc** (set k to set k+1): B_k is the root of Δa_model(B) = Δa_observed, found by the
secant method on (ln B, ln decay) (Δa is nearly ∝ B: two or three propagations an arc). Its
noise is σ(ln B_k) = √2 σ_a / |Δa_observed| with σ_a = :data:`MEAN_A_SIGMA_M` the scatter of
one element set's mean a (both ends count).

**The whole history**: weighted least squares on y_k = ln B_k,

    y_k = c_s(k) + β x_k + ε_k,   x_k = ⟨ln F̄₁₀.₇⟩_k − ln 150 sfu,
    var ε_k = σ_noise,k² + s²,

with c_s one level per *segment* of constant area, β the response of the fitted B to solar
activity (x_k: the 81-day F10.7 NRLMSIS uses, its log averaged over the arc weighted by the
arc's own decay rate |da/dt|, where the arc's decay happens) and s the arc-to-arc scatter the
model leaves (found so that the weighted residuals have their expected χ² = n − p, the
Paule–Mandel estimate; s₀ = :data:`PRIOR_ARC_SIGMA` when there are no degrees of freedom).
Why β: an empirical thermosphere's error depends on solar activity; on the development set of
real re-entries (docs/validation.md) every object's B_k is 15–25 % lower over the 2019–2020
minimum than over 2022–2023, so a constant B fitted on a quiet past under-predicts the decay
of an active future. β is fitted per object from its own arcs, only where they span enough
activity (the spread of x ≥ :data:`MIN_SOLAR_SPREAD`, three arcs or more); else the level
is the arcs' own, and the prediction moves it by the population's β
(:data:`baretether.studies.drag_law.POPULATION_SOLAR_EXPONENT`, estimated from the objects that
fit their own).
Sets more than one solar cycle (11 years) before the last one are left out: an arc across a
cycle averages activity that one x cannot stand for, and the thermosphere cools secularly
(not in NRLMSIS). Of the methods compared on the development set (one recent pair, one B for
the whole history, β over all arcs, β within a cycle, β within a cycle held to the activity
its arcs saw), the last had the smallest errors: docs/validation.md.

**Arcs, outliers and changes of area.** Consecutive sets whose decay is within their noise
are merged into one arc (each arc decays by ≥ :data:`MIN_ARC_DECAY_M`). An element set whose
mean a stands above its predecessor's by more than the noise while the next one is below it
again is a bad set (dropped, named); a rise that stays is a
manoeuvre (the history before it is dropped, named). After the fit, two adjacent arcs whose
residuals from the law of the *other* arcs are beyond ±:data:`OUTLIER_Z` σ, of opposite signs,
name their shared set as an outlier (dropped, refitted), where the other arcs leave three
degrees of freedom or more. A change of area (attitude,
tumbling, a deployed panel) is one more level c from some arc on: accepted when it lowers
−2 ln L (each model with its own s) by more than :data:`CHANGE_CHI2` (χ²₁ at 0.1 %: a change
must be plain, not one of many tries), with two arcs or more after it; the prediction uses
the last segment.

**The prediction**: ln B_pred = c_last + β x_pred, x_pred over the natural decay from the last
element set, held within the arcs' range of x (the object's own law is not extrapolated beyond
the activity it saw); without an own β, ln B_pred = c_last + β_pop (x_pred − x̄_last), x̄_last
the last segment's arcs' activity (iterated: the future's activity sets B, B sets how long the
future is); its variance gᵀ C g + s² (C the parameters' covariance, g = (1, x_pred): a new
arc's own scatter and the fit's), plus (σ_pop Δx)² with the population's β. The area is
A = B M / C_D with C_D = 2.2 (the model's drag coefficient).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from datetime import datetime, timedelta
from itertools import pairwise
from typing import TYPE_CHECKING, Any

import numpy as np

from baretether.config import Mission, mission_from_dict, mission_to_dict, with_overrides
from baretether.constants import (
    DRAG_COEFFICIENT,
    EARTH_RADIUS_M,
    JULIAN_YEAR_DAYS,
    MU_EARTH_M3_S2,
    SECONDS_PER_DAY,
)
from baretether.mission.reentry_window import QUANTILE_Z
from baretether.studies.drag_law import (
    F107_REFERENCE_SFU,
    Arc,
    Law,
    bad_sets,
    best_law,
    prediction,
    quantile,
)
from baretether.tle import ElementSet

if TYPE_CHECKING:
    from baretether.mission.result import DeorbitResult

B_MIN, B_MAX = 1e-5, 1.0
"""The ballistic coefficients C_D A/M allowed [m²/kg] (a dense sphere to a sail)."""
ARC_FINAL_ALTITUDE_KM = 100.0
"""The arcs' stop: far below any element set's orbit (an arc ends at the later epoch)."""
MEAN_A_SIGMA_M = 100.0
"""σ of one element set's mean a [m] (assumption: TLE-derived mean a scatters by tens to a
hundred metres; the short arcs of the development set are consistent with it)."""
RISE_NOISE_M = 3.0 * math.sqrt(2.0) * MEAN_A_SIGMA_M
"""A rise of the mean a between two sets larger than this (3 σ of their difference) is not
noise: a bad set or a manoeuvre."""
MIN_ARC_DECAY_M = 5.0 * math.sqrt(2.0) * MEAN_A_SIGMA_M
"""An arc's least decay: 5 σ of its two ends' noise (sets closer in decay are merged)."""
SOLAR_CYCLE_DAYS = 11.0 * JULIAN_YEAR_DAYS
"""Sets older than one mean solar cycle (11 years) before the last one are not used."""
PREDICTION_DAYS = 25.0 * JULIAN_YEAR_DAYS + 1.0
"""The natural decay from the last set is followed this long at most (the 25-year rule)."""


class DragFitError(ValueError):
    """The element sets do not give a ballistic coefficient (the message says why)."""


@dataclass(frozen=True)
class DragFit:
    """The fitted ballistic coefficient, what it rests on, and the natural decay it predicts."""

    catalogue_number: str
    epochs: int
    first_epoch: str
    last_epoch: str
    ballistic_coefficient_m2_kg: float
    """C_D A/M for the prediction from the last element set [m²/kg]."""
    sigma_log: float
    """σ of ln B for that prediction (fit and arc scatter)."""
    interval_z: float
    """The 90 % quantile that goes with sigma_log (Student's t with the fit's dof, or 1.645)."""
    solar_exponent: float
    """β: d ln B / d ln F̄10.7 of the object's own arcs (0 when they cannot fit it: the
    prediction then takes the population's, studies.drag_law.POPULATION_SOLAR_EXPONENT)."""
    solar_exponent_sigma: float
    arc_sigma: float
    """s: the arc-to-arc scatter of ln B left by the model."""
    arcs: tuple[Arc, ...]
    outliers: tuple[str, ...]
    """The element sets left out and why."""
    change_epochs: tuple[str, ...]
    """Where the area changes (the first arc of each later segment)."""
    mass_kg: float
    predicted_reentry: dict[str, Any] = field(default_factory=dict)
    """The natural decay from the last element set: days, date and 90 % interval."""
    drag_coefficient: float = DRAG_COEFFICIENT
    natural_mission_toml: str = ""
    """The prediction's mission as a satellite-only mission file (no [tether]: the last set's
    state and epoch, the fitted area and its σ, the base's environment, stopped at re-entry):
    ``baretether deorbit`` on it runs that natural decay with its window ("" without a
    prediction)."""

    @property
    def area_m2(self) -> float:
        """The frontal area [m²] at C_D = 2.2 for ``mass_kg``."""
        return self.ballistic_coefficient_m2_kg * self.mass_kg / self.drag_coefficient

    @property
    def pair_coefficients_m2_kg(self) -> tuple[float, ...]:
        """Each arc's own B_k [m²/kg]."""
        return tuple(a.coefficient_m2_kg for a in self.arcs)

    @property
    def area_sigma(self) -> float:
        """σ of ln A for a 90 % interval at ±1.645 σ (sigma_log widened to the fit's quantile)."""
        return self.sigma_log * self.interval_z / QUANTILE_Z

    def as_dict(self) -> dict[str, Any]:
        return {
            "catalogue_number": self.catalogue_number,
            "epochs": self.epochs,
            "first_epoch": self.first_epoch,
            "last_epoch": self.last_epoch,
            "ballistic_coefficient_m2_kg": self.ballistic_coefficient_m2_kg,
            "ballistic_coefficient_interval_m2_kg": [
                self.ballistic_coefficient_m2_kg * math.exp(-self.interval_z * self.sigma_log),
                self.ballistic_coefficient_m2_kg * math.exp(self.interval_z * self.sigma_log),
            ],
            "sigma_log": self.sigma_log,
            "frontal_area_sigma": self.area_sigma,
            "solar_exponent": self.solar_exponent,
            "solar_exponent_sigma": self.solar_exponent_sigma,
            "arc_sigma": self.arc_sigma,
            "arcs": [a.as_dict() for a in self.arcs],
            "outliers": list(self.outliers),
            "change_epochs": list(self.change_epochs),
            "mass_kg": self.mass_kg,
            "drag_coefficient": self.drag_coefficient,
            "area_m2": self.area_m2,
            "predicted_reentry": self.predicted_reentry,
        }

    def snippet(self) -> str:
        """The ``[satellite]`` block that uses the fit (valid TOML: comments on their own
        lines, short enough not to wrap)."""
        return (
            "[satellite]\n"
            f"# C_D A/M = {self.ballistic_coefficient_m2_kg:.4g} m²/kg at C_D = "
            f"{self.drag_coefficient:g},\n"
            f"# fitted to {self.epochs} element sets of object {self.catalogue_number}\n"
            f"mass_kg = {self.mass_kg:g}\n"
            f"frontal_area_m2 = {self.area_m2:.4g}\n"
            f"frontal_area_sigma = {self.area_sigma:.3g}\n"
        )


def mean_semi_major_axis_m(element: ElementSet) -> float:
    """This model's mean a of an element set's SGP4 state (module doc)."""
    from baretether.mission.averaged import mean_vectors_j2

    hv_ev = mean_vectors_j2(np.array(element.position_m), np.array(element.velocity_m_s))
    h, e = np.linalg.norm(hv_ev[:3]), np.linalg.norm(hv_ev[3:])
    return float(h * h / (MU_EARTH_M3_S2 * (1.0 - e * e)))


def arc_mission(base: Mission, start: ElementSet, days: float, coefficient: float) -> Mission:
    """The natural decay from one element set: the base mission's environment, the set's state
    at its epoch, drag and J2 on, the averaged model, area from ``coefficient`` = C_D A/M."""
    area = coefficient * base.satellite.mass_kg / DRAG_COEFFICIENT
    r = [float(x) / 1e3 for x in start.position_m]
    v = [float(x) / 1e3 for x in start.velocity_m_s]
    data = mission_to_dict(base)
    data["orbit"] = {  # the state alone: the base's elements would over-determine the orbit
        "position_km": r,
        "velocity_km_s": v,
        "state_frame": "teme",
        "final_altitude_km": ARC_FINAL_ALTITUDE_KM,
    }
    data["epoch"] = {"start": start.epoch}
    data["satellite"]["frontal_area_m2"] = area
    data["satellite"].pop("frontal_area_sigma", None)
    data["models"].update(drag=True, j2=True)
    data["numerics"] = {"integrator": "averaged", "max_days": days}
    return mission_from_dict(data, source="drag fit")


def _natural(mission: Mission) -> DeorbitResult:
    from baretether.mission.deorbit import run_natural

    return run_natural(mission)


class _Activity:
    """ln F̄10.7 (the 81-day mean NRLMSIS gets) per day of the base mission's record."""

    def __init__(self, base: Mission) -> None:
        from baretether.mission.context import solar_drivers

        drivers = solar_drivers(base)
        self.first_day = drivers.first_day
        self.log_f107a = np.log(np.asarray(drivers.msis_f107a, dtype=float))

    def weighted(self, start: datetime, result: DeorbitResult) -> float:
        """x = ⟨ln F̄⟩ − ln 150 over a run, weighted by its |da/dt| (module doc)."""
        c = result.columns
        days = np.asarray(c["time_days"], dtype=float)
        rate = np.abs(np.asarray(c["da_dt_m_s"], dtype=float))
        offset = (start.date() - self.first_day).days + start.hour / 24.0
        grid = np.arange(days[0], max(days[-1], days[0] + 1.0), 0.25)
        index = np.clip((offset + grid).astype(int), 0, self.log_f107a.size - 1)
        weight = np.interp(grid, days, rate) if days.size > 1 else np.ones(grid.size)
        if not np.any(weight > 0.0):
            weight = np.ones(grid.size)
        return float(np.average(self.log_f107a[index], weights=weight)) - math.log(
            F107_REFERENCE_SFU
        )


def _decay_at(base: Mission, start: ElementSet, days: float, b: float) -> tuple[float, Any]:
    """(mean a at the start minus the modelled mean a after ``days`` [m], the run); a
    re-entry within the arc counts as an infinite decay."""
    from baretether.mission.lifetime import reached_end

    result = _natural(arc_mission(base, start, days, b))
    if reached_end(result.status):
        return math.inf, result
    return float(result.columns["semi_major_axis_km"][0] - result.columns[
        "semi_major_axis_km"][-1]) * 1e3, result  # fmt: skip


def fit_arc(
    base: Mission, start: ElementSet, end: ElementSet, a_start: float, a_end: float,
    guess: float, activity: _Activity,
) -> Arc:  # fmt: skip
    """The arc's B_k (secant on ln B against ln decay, module doc) and its activity x_k."""
    observed = a_start - a_end
    span = f"{start.epoch:%Y-%m-%d} → {end.epoch:%Y-%m-%d}"
    days = (end.epoch - start.epoch).total_seconds() / SECONDS_PER_DAY
    # the model's own offset between the state's mean a and its first row cancels: both ends
    # are this model's means, the start's taken from the run itself
    if observed <= 0.0:
        raise DragFitError(
            f"the mean a did not decay from {span} ({-observed:.0f} m up: a manoeuvre, or element "
            "sets too close for drag to show): no drag area explains it"
        )
    target = math.log(observed)
    lo, hi = math.log(B_MIN), math.log(B_MAX)  # the bracket on ln B
    x = math.log(min(max(guess, B_MIN), B_MAX))
    points: list[tuple[float, float]] = []  # (ln B, ln decay) of the runs that did not re-enter
    result, converged = None, False
    for _ in range(40):
        decay, result = _decay_at(base, start, days, math.exp(x))
        if math.isfinite(decay) and decay > 0.0:
            y = math.log(decay)
            points.append((x, y))
            if abs(y - target) < 1e-3:  # 0.1 % in B: far below the sets' noise
                converged = True
                break
            lo, hi = (x, hi) if y < target else (lo, x)
        else:  # re-entered within the arc: far too much drag (no decay at all: far too little)
            lo, hi = (lo, x) if not math.isfinite(decay) else (x, hi)
        if hi - lo < 1e-7:
            break
        if len(points) >= 2:
            (x0, y0), (x1, y1) = points[-2], points[-1]
            slope = (y1 - y0) / (x1 - x0) if abs(x1 - x0) > 1e-12 else 1.0
        else:
            slope = 1.0  # Δa ∝ B to first order
        step = (target - points[-1][1]) / max(slope, 0.2) if points else -1.4
        x_next = (points[-1][0] if points else x) + step
        if not lo < x_next < hi:
            x_next = 0.5 * (lo + hi)
        x = x_next
    if not converged:
        raise DragFitError(
            f"the fit does not converge over {span}: no C_D A/M in [{B_MIN:g}, {B_MAX:g}] m²/kg "
            f"reproduces the observed decay of {observed:.0f} m"
        )
    b = math.exp(points[-1][0])
    assert result is not None
    return Arc(
        start.epoch,
        end.epoch,
        a_start / 1e3 - EARTH_RADIUS_M / 1e3,
        a_end / 1e3 - EARTH_RADIUS_M / 1e3,
        observed,
        b,
        activity.weighted(start.epoch, result),
        math.sqrt(2.0) * MEAN_A_SIGMA_M / observed,
        model_track=track_of(result),
    )


def track_of(result: DeorbitResult, points: int = 60) -> tuple[tuple[float, float], ...]:
    """A run's (days, mean altitude [km]), thinned to about ``points`` rows (for figures)."""
    c = result.columns
    days, alt = np.asarray(c["time_days"]), np.asarray(c["mean_altitude_km"])
    keep = np.unique(np.linspace(0, days.size - 1, min(points, days.size)).astype(int))
    return tuple((float(days[k]), float(alt[k])) for k in keep)


def screened_sets(history: list[ElementSet], mean_a: list[float]) -> tuple[list[int], list[str]]:
    """The indices of the sets kept and the reasons for those left out (module doc): a set
    above its predecessor with the next below it again is bad; a rise that stays is a
    manoeuvre (the history before it is dropped)."""
    kept: list[int] = []
    notes: list[str] = []
    for k in range(len(history)):
        if not kept:
            kept.append(k)
            continue
        rise = mean_a[k] - mean_a[kept[-1]]
        if rise < RISE_NOISE_M:  # a decay, or a rise within the two sets' noise
            kept.append(k)
            continue
        when = f"{history[k].epoch:%Y-%m-%dT%H:%M}"
        later = [mean_a[j] for j in range(k + 1, len(history))]
        if later and min(later) < mean_a[kept[-1]]:
            notes.append(
                f"{when}: mean a {rise:.0f} m above the set before and the next sets below "
                "it again (a bad element set): left out"
            )
            continue
        notes.append(
            f"{when}: the orbit rose by {rise:.0f} m and stayed up (a manoeuvre): the "
            f"{len(kept)} set(s) before it left out"
        )
        kept = [k]
    return kept, notes


def arc_ends(kept: list[int], mean_a: list[float]) -> list[int]:
    """The sets that end arcs: consecutive kept sets, merged until each arc's decay is at
    least :data:`MIN_ARC_DECAY_M` (its ln B_k noise ≤ 0.2: a dense history's sets a day apart
    hold no drag the noise does not drown); the last set always ends the last arc."""
    ends = [kept[0]]
    for k in kept[1:]:
        if mean_a[ends[-1]] - mean_a[k] >= MIN_ARC_DECAY_M:
            ends.append(k)
    if ends[-1] != kept[-1]:
        if len(ends) > 1:
            ends[-1] = kept[-1]  # the short remainder joins the last arc
        else:
            ends.append(kept[-1])
    return ends


def recent_sets(history: list[ElementSet], kept: list[int]) -> tuple[list[int], list[str]]:
    """The kept sets within one solar cycle (:data:`SOLAR_CYCLE_DAYS`) of the last one (at
    least the last two), and a note on those left out (module doc)."""
    last = history[kept[-1]].epoch
    recent = [k for k in kept if (last - history[k].epoch).days <= SOLAR_CYCLE_DAYS]
    if len(recent) < 2:
        recent = kept[-2:]
    old = [k for k in kept if k not in recent]
    if not old:
        return kept, []
    first, final = history[old[0]].epoch, history[old[-1]].epoch
    return recent, [
        f"{first:%Y-%m-%dT%H:%M}: {len(old)} set(s) to {final:%Y-%m-%d}, more than a solar "
        "cycle before the last set, left out (their arcs average over a cycle's activity "
        "and an older thermosphere)"
    ]


def _predict(
    base: Mission, last: ElementSet, law: Law, x_start: float, activity: _Activity
) -> tuple[float, float, dict[str, Any]]:
    """(B, σ ln B, the predicted natural decay from the last set), B iterated on the activity
    of the decay it predicts (twice: module doc)."""
    from baretether.mission.lifetime import reached_end

    x = x_start
    result, b, sigma = None, 0.0, 0.0
    for _ in range(3):
        ln_b, sigma = prediction(law, x)
        b = min(max(math.exp(ln_b), B_MIN), B_MAX)
        mission = with_final(arc_mission(base, last, PREDICTION_DAYS, b))
        result = _natural(mission)
        x_new = activity.weighted(last.epoch, result)
        if abs(x_new - x) < 1e-3:
            break
        x = x_new
    assert result is not None
    days = result.reentry_time_days if reached_end(result.status) else None
    return (
        b,
        sigma,
        {
            "reentry_time_days": days,
            "reentry_date": None
            if days is None
            else (last.epoch + timedelta(days=days)).isoformat(),
            "mean_f107a_sfu": F107_REFERENCE_SFU * math.exp(x),
            "track": [list(p) for p in track_of(result, 200)],
        },
    )


def with_final(mission: Mission) -> Mission:
    """The mission stopped at its re-entry altitude (the lifetime's end)."""
    reentry = mission.orbit.reentry_km
    return with_overrides(mission, [f"orbit.final_altitude_km={reentry!r}"], source="drag fit")


def fit_drag(base: Mission, history: list[ElementSet], predict: bool = True) -> DragFit:
    """The ballistic coefficient of ``history`` (module doc) in ``base``'s environment; its
    satellite mass gives the area. ``predict``: also the natural decay from the last set, with
    its 90 % interval (:func:`baretether.mission.reentry_window.reentry_window`)."""
    if len(history) < 2:
        raise DragFitError("a fit needs two element sets or more")
    mean_a = [mean_semi_major_axis_m(e) for e in history]
    kept, outliers = screened_sets(history, mean_a)
    if len(kept) < 2:
        first, last = history[0], history[-1]
        raise DragFitError(
            f"the orbit does not decay from {first.epoch:%Y-%m-%d} to {last.epoch:%Y-%m-%d} "
            "(a manoeuvre, or element sets too close for drag to show): no drag area explains it"
        )
    kept, old = recent_sets(history, kept)
    outliers.extend(old)
    activity = _Activity(base)
    cache: dict[tuple[int, int], Arc] = {}

    def arcs_of(indices: list[int]) -> list[Arc]:
        out, guess = [], 0.01
        for i, j in pairwise(indices):
            if (i, j) not in cache:
                cache[i, j] = fit_arc(base, history[i], history[j], mean_a[i], mean_a[j],
                                      guess, activity)  # fmt: skip
            out.append(cache[i, j])
            guess = out[-1].coefficient_m2_kg
        return out

    ends = arc_ends(kept, mean_a)
    arcs = arcs_of(ends)
    law, changes = best_law(arcs)
    for _ in range(len(kept)):  # outlier sets: two adjacent arcs pulled apart by one set
        bad = bad_sets(arcs, law)
        if not bad or len(ends) <= 3:
            break
        k, z_before, z_after = max(bad, key=lambda b: min(abs(b[1]), abs(b[2])))
        drop = ends[k]
        outliers.append(
            f"{history[drop].epoch:%Y-%m-%dT%H:%M}: the arcs on either side stand "
            f"{z_before:+.1f} σ and {z_after:+.1f} σ from the other arcs' law (a bad element "
            "set): left out"
        )
        kept = [i for i in kept if i != drop]
        ends = arc_ends(kept, mean_a)
        arcs = arcs_of(ends)
        law, changes = best_law(arcs)
    segs = law.segments
    arcs = [
        replace(a, segment=int(segs[k]), residual_z=float(law.residual_z[k]))
        for k, a in enumerate(arcs)
    ]
    beta = float(law.params[-1]) if law.fits_beta else 0.0
    beta_sigma = math.sqrt(float(law.cov[-1, -1])) if law.fits_beta else 0.0
    z90 = quantile(law.dof)
    last = history[kept[-1]]
    predicted: dict[str, Any] = {}
    if predict:
        b, sigma, predicted = _predict(base, last, law, arcs[-1].log_activity, activity)
    else:  # no future to move B to: B at the last arc's activity (its own arcs' level)
        ln_b, sigma = prediction(law, arcs[-1].log_activity if law.fits_beta else law.x_level)
        b = math.exp(ln_b)
    fit = DragFit(
        history[0].catalogue_number,
        len(history),
        history[0].epoch.isoformat(),
        last.epoch.isoformat(),
        b,
        sigma,
        z90,
        beta,
        beta_sigma,
        law.arc_sigma,
        tuple(arcs),
        tuple(outliers),
        tuple(changes),
        float(base.satellite.mass_kg),
        predicted,
    )
    if predict:
        mission = with_final(arc_mission(base, last, PREDICTION_DAYS, b))
        fit = replace(fit, natural_mission_toml=satellite_only_toml(mission, fit.area_sigma))
        if predicted.get("reentry_time_days") is not None:
            from baretether.mission.reentry_window import reentry_window

            window = reentry_window(mission, predicted["reentry_time_days"], fit.area_sigma)
            predicted.update(window)
    return fit


def satellite_only_toml(mission: Mission, area_sigma: float) -> str:
    """``mission`` without its tether (the satellite alone) and with ``area_sigma`` as its
    frontal_area_sigma, as mission-file TOML (the natural decay a drag fit predicts)."""
    from baretether.config import mission_to_toml

    data = mission_to_dict(mission)
    for tape_only in ("tether", "optimization", "circuit", "coating", "masses", "other_systems"):
        data.pop(tape_only, None)  # a satellite alone: no tape, circuit or kit
    data["satellite"]["frontal_area_sigma"] = area_sigma
    return mission_to_toml(mission_from_dict(data, source="drag fit"))
