"""The satellite's ballistic coefficient from its own element-set history (issue 26, item 4).

The largest unknown of a natural decay is B = C_D A/M. Given an object's element sets (TLEs or
OMM, :func:`baretether.tle.read_element_history`), B is the value for which the averaged
model's natural decay (drag and J2 on, the mission's environment: the recorded solar indices,
NRLMSIS 2.1) started from one element set reproduces the mean semi-major axis of a later one.

**Mean elements, compared honestly.** SGP4's mean motion is a Brouwer/Kozai mean of SGP4's own
theory, not the mean of this model; comparing it with our mean a would bias B by the
difference of the two theories (kilometres in a). So neither end uses it: each element set is
propagated by SGP4 to its own epoch (the osculating TEME state, taken as GEI), and that state
is reduced to this model's mean a by the same average the averaged model starts from (the time
mean of h and e over one J2-only orbit, :func:`baretether.mission.averaged.mean_vectors_j2`).
The start of each arc is that same state, so the model and the "observation" share one
convention and the conversion's own offset cancels.

**The fit.** For an arc from set i to set j, Δa_model(B) − Δa_observed is monotonic in B (more
area, more decay); it is solved by Brent's method on log B. The value reported is the fit over
the whole history (first to last epoch); its spread is that of the fits over consecutive pairs
(the short arcs carry the element sets' own noise: a TLE's mean a scatters by tens of metres).
The area is A = B M / C_D with C_D = 2.2 (the model's drag coefficient). An arc over which the
orbit rises (a manoeuvre) or that no B in [B_MIN, B_MAX] explains raises DragFitError.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from itertools import pairwise
from typing import Any

import numpy as np

from baretether.config import Mission, mission_from_dict, mission_to_dict
from baretether.constants import DRAG_COEFFICIENT, MU_EARTH_M3_S2, SECONDS_PER_DAY
from baretether.tle import ElementSet

B_MIN, B_MAX = 1e-5, 1.0
"""The ballistic coefficients C_D A/M searched [m²/kg] (a dense sphere to a sail)."""
ARC_FINAL_ALTITUDE_KM = 100.0
"""The arcs' stop: far below any element set's orbit (an arc ends at the later epoch)."""


class DragFitError(ValueError):
    """The element sets do not give a ballistic coefficient (the message says why)."""


@dataclass(frozen=True)
class DragFit:
    """The fitted ballistic coefficient and what it rests on."""

    catalogue_number: str
    epochs: int
    first_epoch: str
    last_epoch: str
    ballistic_coefficient_m2_kg: float
    """C_D A/M over the whole history [m²/kg]."""
    pair_coefficients_m2_kg: tuple[float, ...]
    """The fits over consecutive pairs of epochs (their spread is the fit's)."""
    mass_kg: float
    drag_coefficient: float = DRAG_COEFFICIENT

    @property
    def area_m2(self) -> float:
        """The frontal area [m²] at C_D = 2.2 for ``mass_kg``."""
        return self.ballistic_coefficient_m2_kg * self.mass_kg / self.drag_coefficient

    @property
    def spread_m2_kg(self) -> float:
        """The standard deviation of the consecutive pairs' fits (0 for one pair)."""
        values = self.pair_coefficients_m2_kg
        return float(np.std(values, ddof=1)) if len(values) > 1 else 0.0

    def as_dict(self) -> dict[str, Any]:
        values = np.array(self.pair_coefficients_m2_kg)
        return {
            "catalogue_number": self.catalogue_number,
            "epochs": self.epochs,
            "first_epoch": self.first_epoch,
            "last_epoch": self.last_epoch,
            "ballistic_coefficient_m2_kg": self.ballistic_coefficient_m2_kg,
            "pairs_median_m2_kg": float(np.median(values)),
            "pairs_std_m2_kg": self.spread_m2_kg,
            "pairs_min_max_m2_kg": [float(values.min()), float(values.max())],
            "mass_kg": self.mass_kg,
            "drag_coefficient": self.drag_coefficient,
            "area_m2": self.area_m2,
        }

    def snippet(self) -> str:
        """The ``[satellite]`` block that uses the fit."""
        return (
            "[satellite]\n"
            f"mass_kg = {self.mass_kg:g}\n"
            f"frontal_area_m2 = {self.area_m2:.4g}   # C_D A/M = "
            f"{self.ballistic_coefficient_m2_kg:.4g} m²/kg (C_D = {self.drag_coefficient:g}) "
            f"fitted to {self.epochs} element sets of object {self.catalogue_number}\n"
        )


def mean_semi_major_axis_m(element: ElementSet) -> float:
    """This model's mean a of an element set's SGP4 state (module doc)."""
    from baretether.mission.averaged import mean_vectors_j2

    hv_ev = mean_vectors_j2(np.array(element.position_m), np.array(element.velocity_m_s))
    h, e = np.linalg.norm(hv_ev[:3]), np.linalg.norm(hv_ev[3:])
    return float(h * h / (MU_EARTH_M3_S2 * (1.0 - e * e)))


def arc_mission(base: Mission, start: ElementSet, days: float, coefficient: float) -> Mission:
    """The natural decay over one arc: the base mission's environment, the element set's state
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
    data["models"].update(drag=True, j2=True)
    data["numerics"] = {"integrator": "averaged", "max_days": days}
    return mission_from_dict(data, source="drag fit")


def arc_decay_m(base: Mission, start: ElementSet, end: ElementSet, coefficient: float) -> float:
    """The modelled mean a at ``end``'s epoch minus the observed one [m] (> 0: too little decay)."""
    from baretether.mission.deorbit import run_natural
    from baretether.mission.lifetime import reached_end

    days = (end.epoch - start.epoch).total_seconds() / SECONDS_PER_DAY
    result = run_natural(arc_mission(base, start, days, coefficient))
    if reached_end(result.status):
        return -math.inf  # re-entered before the later epoch: far too much decay
    return float(result.columns["semi_major_axis_km"][-1]) * 1e3 - mean_semi_major_axis_m(end)


def fit_arc(base: Mission, start: ElementSet, end: ElementSet) -> float:
    """C_D A/M [m²/kg] that the arc from ``start`` to ``end`` asks for (Brent on log B)."""
    from scipy.optimize import brentq

    observed = mean_semi_major_axis_m(end) - mean_semi_major_axis_m(start)
    span = f"{start.epoch:%Y-%m-%d} → {end.epoch:%Y-%m-%d}"
    if observed >= 0.0:
        raise DragFitError(
            f"the orbit rose by {observed:.0f} m from {span} (a manoeuvre, or element sets too "
            "close for drag to show): no drag area explains it"
        )

    def g(log_b: float) -> float:
        value = arc_decay_m(base, start, end, math.exp(log_b))
        return max(value, -1e9)  # a re-entry counts as far too much decay

    lo, hi = math.log(B_MIN), math.log(B_MAX)
    g_lo, g_hi = g(lo), g(hi)
    if g_lo < 0.0 or g_hi > 0.0:
        raise DragFitError(
            f"the fit does not converge over {span}: no C_D A/M in [{B_MIN:g}, {B_MAX:g}] m²/kg "
            f"reproduces the observed decay of {-observed:.0f} m"
        )
    return math.exp(brentq(g, lo, hi, xtol=1e-6, rtol=1e-8, maxiter=60))


def fit_drag(base: Mission, history: list[ElementSet]) -> DragFit:
    """The ballistic coefficient of ``history`` (module doc) in ``base``'s environment; its
    satellite mass gives the area."""
    if len(history) < 2:
        raise DragFitError("a fit needs two element sets or more")
    pairs = tuple(fit_arc(base, a, b) for a, b in pairwise(history))
    whole = fit_arc(base, history[0], history[-1]) if len(history) > 2 else pairs[0]
    return DragFit(
        history[0].catalogue_number,
        len(history),
        history[0].epoch.isoformat(),
        history[-1].epoch.isoformat(),
        whole,
        pairs,
        float(base.satellite.mass_kg),
    )
