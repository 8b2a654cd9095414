"""Optimization module: the tape geometry minimizing Π = N_c · m_c/M_s (manual §0.5, §0.6.2.1;
Sanmartín & Khan's design paper, eqs. 9–12).

Daily-averaged profiles. For each altitude node H (:func:`altitude_nodes`: H_f to H₀ in an even
number of equal steps of at most 25 km) the environment is sampled as in the averaged model at
e = 0 (:func:`baretether.mission.sampling.orbit_day_samples`: 24 points around the circular
orbit × 12 times across the mission's first day), giving E_m,j and n_e,j. The paper's profiles
follow: f_τ(H) = fraction of samples in which the current can flow (the kernel's rule,
:func:`baretether.physics.current.current_can_flow`: E_m pointing away from one hollow cathode,
either way with two, an emitting tape or an active element), ⟨E_m²⟩, and
l^{1/3} = (9π² m_e σ² E_m / (128 e³ n_e²))^{1/3} (its eq. 5).

Rates. Instead of multiplying averaged factors, each geometry gets the exact average of the
orbit-decay rate (manual eq. 16, paper eq. 9),

    dH/dt = −2 r² L σ w h ⟨E_m² i_av(ξ_j, φ_C,j)⟩ / (μ M_s),

with ξ_j = L/(h^{2/3} l_j^{1/3}) and φ_C,j = |ΔV_HC|/(E_m,j L*_j) in the exact OML solution (the
fast table); h is the thickness (h = 2A/p differs from it by h/w < 1 %). Time is eliminated as
in the paper's eq. 12:

    t_d = ∫ dH/|dH/dt|,   N_c = ∫ L ṅ_c(H; w, h) dH/|dH/dt|,   m_c/M_s = ρ L w h/M_s,
    Π = N_c m_c/M_s = ∫ ρ L ṅ_c μ / (2 r² σ ⟨E_m² i_av⟩) dH      (independent of M_s)

with ṅ_c the general tape fatal-impact rate of the mission's flux model at each node (N_c is the
expected number of cuts, Π the paper's figure of merit on it; the cut probability, what the
tables show and the target is, is 1 − e^(−N_c), physics-notes §11); the
integrals are composite Simpson's rule on the nodes (:func:`altitude_integral`; measured on the
manual's example against the same integrals on 2.5 km nodes: 2e-6 in t_d and in N_c, where
the trapezoid rule every 10 km that preceded it was off by 3e-4 and 5e-4 with 2.4 times the
current solutions). BETsMA's analysis types: 0, 1 or 2 varied parameters among length,
width and thickness. The optimum is the L/h^{2/3} minimizing Π (averaged in log over the widths),
and for a target cut probability the manual's Fig. 14 construction: at that L/h^{2/3}, the width
whose cut probability equals the target.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from baretether.config import Mission, with_overrides
from baretether.design.grids import DesignGrid, design_grid, grid_values
from baretether.design.pareto import objectives_for, pareto_front
from baretether.design.profiles import DailyProfiles, DeorbitWindow, daily_profiles
from baretether.design.table import between_windows, design_table
from baretether.design.window import (
    TapeDesign,
    consistent_profiles,
)
from baretether.errors import MissionError
from baretether.mission.context import MissionContext


@dataclass
class DesignResult:
    """Every evaluated geometry, and the optimum."""

    table: dict[str, np.ndarray]
    optimum: dict[str, Any]
    profiles: DailyProfiles
    widths_cm: np.ndarray
    lengths_km: np.ndarray
    thicknesses_um: np.ndarray
    notes: list[str] = field(default_factory=list)

    def chosen_rows(self) -> np.ndarray:
        """The table's rows at the optimum's design-grid point (every row without grids)."""
        mask = np.ones(self.table["Pi"].size, dtype=bool)
        for name, value in self.optimum.get("design_fields", {}).items():
            mask &= self.table[name] == value
        return mask


ESTIMATES = ("window", "first-day")
"""The design profiles: ``"window"`` (sampled across the deorbit's own window, to
self-consistency: :mod:`baretether.design.window`) or ``"first-day"`` (BETsMA's: the first day,
the Lorentz drag alone)."""


def optimize(
    mission: Mission,
    context: MissionContext | None = None,
    risk: float | None = None,
    grids: Sequence[str | DesignGrid] = (),
    progress: Callable[[int, int], None] | None = None,
    estimate: str = "window",
    objectives: Sequence[str] = (),
) -> DesignResult:
    """Evaluate Π, N_c, m_c/M_s, t_d, the system mass and the energies on the mission's tape
    grid, for every combination of the ``grids`` over circuit and tether fields
    (:func:`design_grid`); find the optimum (the combination whose Fig. 14 design has the
    smallest Π) and the Pareto front in the ``objectives``
    (:data:`baretether.design.pareto.OBJECTIVES`; default the deorbit time, the cut
    probability and the tether system's mass, and the harvested energy when a design harvests:
    ``optimum["pareto_objectives"]``). ``progress`` is called with (finished, total)
    combinations after each. ``estimate``: one of :data:`ESTIMATES`; with ``"window"`` the
    profiles are those of the mission's own tape's deorbit window, then the grid on the chosen
    design's window and on those of :data:`WINDOW_FACTORS` (``optimum["window"]``: the chosen
    design's deorbit time at each sampling, whether it settled, the windows' times).

    Raises ValueError when the grid is impossible (:meth:`Mission.optimization_grid_problem`)
    or a design grid is refused.
    """

    m = mission
    problem = m.optimization_grid_problem()
    if problem:
        raise ValueError(problem)
    parsed = [g if isinstance(g, DesignGrid) else design_grid(g, m) for g in grids]
    if estimate not in ESTIMATES:
        raise ValueError(f"estimate = {estimate!r}: one of {', '.join(ESTIMATES)}")
    objectives_for({}, objectives)  # an unknown objective is refused before any work
    ctx = context or MissionContext.build(m, window_days=2.0)
    notes = []
    if m.models.current not in ("oml", "lwt"):
        notes.append(
            f"the optimization uses the OML current (the mission's model is {m.models.current!r})"
        )
    target = risk if risk is not None else m.optimization.target_cut_probability
    points = []
    for combo in itertools.product(*(g.values for g in parsed)):
        overrides = [g.override(v) for g, v in zip(parsed, combo, strict=True)]
        try:
            points.append((combo, with_overrides(m, overrides, source="--grid")))
        except MissionError as exc:
            raise ValueError(f"design grid {', '.join(overrides)}: {exc}") from None
    first_day = estimate == "first-day"

    def profiles_of(hc: int) -> list[tuple[DailyProfiles, float]]:
        if first_day:
            return [(daily_profiles(ctx, hc), math.nan)]
        t = m.tape  # the mission's own tape's window, to self-consistency
        own = TapeDesign(m, t.length_m, t.width_m, t.thickness_m)
        found = consistent_profiles(ctx, hc, own)
        return [(found.profiles, found.deorbit_times_days[-1])]

    parts = _evaluate(m, ctx, parsed, points, target, profiles_of, progress)
    best = min(parts, key=_design_pi)
    info: dict[str, Any] | None = None
    if not first_day and best.optimum.get("status") == "found":
        parts, info = _on_the_chosen_window(m, ctx, parsed, points, target, parts, progress)
        best = min(parts, key=_design_pi)
        if not info["converged"]:
            times = info["chosen_deorbit_times_days"]
            notes.append(
                "the design profiles' window did not settle to 1 % in "
                f"{len(times) - 1} samplings (deorbit times {', '.join(f'{x:.1f}' for x in times)}"
                " days): the estimate is less certain than usual"
            )
    table_out = {k: np.concatenate([p.table[k] for p in parts]) for k in parts[0].table}
    front_objectives = objectives_for(table_out, objectives)
    table_out["pareto"] = pareto_front(table_out, front_objectives)
    result = DesignResult(
        table_out, best.optimum, best.profiles, best.widths_cm, best.lengths_km,
        best.thicknesses_um, notes,
    )  # fmt: skip
    result.optimum["estimate"] = estimate
    result.optimum["pareto_objectives"] = front_objectives
    if info is not None:
        result.optimum["window"] = info
    if parsed:
        result.optimum["combinations"] = [
            dict(p.optimum["design_fields"], Pi=_design_pi(p), **{
                k: p.optimum.get(k) for k in ("length_km", "width_cm", "thickness_um",
                                              "deorbit_time_days", "cut_probability")})
            for p in parts
        ]  # fmt: skip
    return result


WINDOW_FACTORS = (1 / 8, 1 / 4, 1 / 2, 1.0, 2.0, 4.0, 8.0, 16.0)
"""The deorbit windows of a grid: those of the chosen design and of references deorbiting
these factors faster or slower (the chosen tape at width w/f), each design's row read between
the two windows whose references bracket its deorbit time, so that a design taking ten
times longer is estimated on its own seasons and solar cycle."""


BAND_SAMPLINGS = 2
"""Samplings of each of the grid's other windows (from the chosen design's)."""
BAND_ROTATIONS = 2
"""PROFILE_ROTATION cycles a node in the grid's other windows (half of WINDOW_ROTATIONS: they
set the far designs' rows, and their tables are most of a grid's cost)."""


def _on_the_chosen_window(
    m: Mission,
    ctx: MissionContext,
    parsed: list[DesignGrid],
    points: list[tuple[tuple[Any, ...], Mission]],
    target: float,
    parts: list[DesignResult],
    progress: Callable[[int, int], None] | None,
) -> tuple[list[DesignResult], dict[str, Any]]:
    """The chosen design's own window (from the first evaluation's profiles, to
    self-consistency) and the windows of :data:`WINDOW_FACTORS` that the grid's deorbit times
    span, the grid evaluated on them, and the design chosen on them estimated on its own
    window (:func:`_on_its_own_window`); returns the parts and what happened."""
    best = min(parts, key=_design_pi)
    o = best.optimum
    point = best_point(points, best)
    chosen = TapeDesign(point, o["length_km"] * 1e3, o["width_cm"] * 1e-2, o["thickness_um"] * 1e-6)
    hc = point.tape.hollow_cathodes
    again = consistent_profiles(ctx, hc, chosen, start=best.profiles)
    times = again.deorbit_times_days
    t_chosen = times[-1]
    spans = np.concatenate([p.table["deorbit_time_days"] for p in parts])
    spans = spans[np.isfinite(spans) & (spans > 0)]
    low, high = (float(np.min(spans)), float(np.max(spans))) if spans.size else (t_chosen,) * 2
    factors = [
        f for f in WINDOW_FACTORS
        if f == 1.0 or (low / t_chosen / math.sqrt(2) < f < high / t_chosen * math.sqrt(2))
    ]  # fmt: skip
    windows: list[tuple[DailyProfiles, float, DeorbitWindow | None]] = []
    for f in factors:
        if f == 1.0:
            windows.append((again.profiles, t_chosen, again.window))
            continue
        scaled = chosen._replace(width_m=chosen.width_m / f)
        # two samplings from the chosen window: the band's windows set the far designs' rows,
        # whose estimate is looser than the chosen design's anyway (docs/validation.md)
        band = consistent_profiles(ctx, hc, scaled, start=again.profiles,
                                   samplings=BAND_SAMPLINGS, rotations=BAND_ROTATIONS)  # fmt: skip
        windows.append((band.profiles, band.deorbit_times_days[-1], band.window))
    info: dict[str, Any] = {
        "chosen_deorbit_times_days": times,
        "converged": again.converged,
        "windows_deorbit_days": [t for _, t, _ in windows],
        "grid_evaluations": 2,
    }

    def on_windows(count: int) -> list[tuple[DailyProfiles, float]]:
        return [
            (prof if count == hc or win is None else daily_profiles(ctx, count, win), t)
            for prof, t, win in windows
        ]

    chosen_index = factors.index(1.0)
    parts = _evaluate(m, ctx, parsed, points, target, on_windows, progress, chosen_index)
    best = min(parts, key=_design_pi)
    if best.optimum.get("status") == "found":
        info["chosen_own_window"] = _on_its_own_window(ctx, points, target, best)
    return parts, info


OWN_WINDOW_KEYS = (
    "length_km", "width_cm", "thickness_um", "deorbit_time_days", "cut_probability",
    "expected_cuts", "conductive_mass_ratio", "system_mass_ratio", "energy_drawn_kWh",
    "energy_harvested_kWh", "anodic_length_km",
)  # fmt: skip
"""The chosen design's numbers that its own window re-estimates."""


def _on_its_own_window(
    ctx: MissionContext,
    points: list[tuple[tuple[Any, ...], Mission]],
    target: float,
    best: DesignResult,
) -> dict[str, Any]:
    """The chosen design (its L/h^{2/3}) estimated on its own window: the grid's windows are
    those of references, and the chosen design's row read between two of them was off by up
    to 12 % (Cryosat, docs/validation.md); its own window, sampled to consistency from the
    grid's, gives its width for the target (Fig. 14 at the same L/h^{2/3}) and its numbers.
    Updates ``best.optimum`` in place; returns what changed."""
    o = best.optimum
    point = best_point(points, best)
    chosen = TapeDesign(point, o["length_km"] * 1e3, o["width_cm"] * 1e-2, o["thickness_um"] * 1e-6)
    own = consistent_profiles(ctx, point.tape.hollow_cathodes, chosen, start=best.profiles)
    res = DesignResult(design_table(point, ctx, own.profiles), {}, own.profiles,
                       best.widths_cm, best.lengths_km, best.thicknesses_um)  # fmt: skip
    again = _optimum(res, target, point, x_opt=o["optimal_L_over_h23"])
    if again.get("status") != "found":  # the grid's reading stays
        return {"used": False, "deorbit_times_days": own.deorbit_times_days}
    before = {k: o[k] for k in ("width_cm", "deorbit_time_days")}
    o.update({k: again[k] for k in OWN_WINDOW_KEYS})
    o["design"] = again["design"]
    return {
        "used": True,
        "converged": own.converged,
        "deorbit_times_days": own.deorbit_times_days,
        "between_windows": before,
    }


def best_point(points: list[tuple[tuple[Any, ...], Mission]], part: DesignResult) -> Mission:
    """The mission of a combination's result (its design fields)."""
    values = tuple(part.optimum["design_fields"].values())
    return next(p for combo, p in points if tuple(combo) == values)


def _evaluate(
    m: Mission,
    ctx: MissionContext,
    parsed: list[DesignGrid],
    points: list[tuple[tuple[Any, ...], Mission]],
    target: float,
    profiles_of: Callable[[int], list[tuple[DailyProfiles, float]]],
    progress: Callable[[int, int], None] | None,
    main: int = 0,
) -> list[DesignResult]:
    """Every combination's table and Fig. 14 design on its profiles: ``profiles_of(count)``
    gives, for each hollow-cathode count, the windows' profiles and their references' deorbit
    times [days], ordered by them; each row is read between the windows that bracket it
    (:func:`baretether.design.table.between_windows`); ``main``: the window of the result's
    profiles."""
    lengths_km, widths_cm, thick_um = grid_values(m)
    profiles: dict[int, list[tuple[DailyProfiles, float]]] = {}
    cut_rates: dict[Any, np.ndarray] = {}
    parts = []
    for done, (combo, point) in enumerate(points, start=1):
        hc = point.tape.hollow_cathodes
        if hc not in profiles:
            profiles[hc] = profiles_of(hc)
        tables = [design_table(point, ctx, prof, cut_rates) for prof, _ in profiles[hc]]
        table = between_windows(tables, [t for _, t in profiles[hc]])
        for g, v in zip(parsed, combo, strict=True):
            table[g.field] = np.full(table["Pi"].size, v)
        part = DesignResult(table, {}, profiles[hc][main][0], widths_cm, lengths_km, thick_um)
        part.optimum = _optimum(part, target, point)
        part.optimum["design_fields"] = dict(zip((g.field for g in parsed), combo, strict=True))
        parts.append(part)
        if progress is not None:
            progress(done, len(points))
    return parts


def _design_pi(part: DesignResult) -> float:
    """Π of a combination's Fig. 14 design (inf when it has none)."""
    o = part.optimum
    if o.get("status") != "found":
        return math.inf
    return float(o["expected_cuts"] * o["conductive_mass_ratio"])


def _optimum(
    res: DesignResult, target: float, m: Mission, x_opt: float | None = None
) -> dict[str, Any]:
    """Optimal L/h^{2/3} (min of Π, log-averaged over widths) and the design meeting the risk;
    ``status`` says whether one was found (``"found"``) or not (``"failed"``, with ``error``).
    ``x_opt``: the design at that L/h^{2/3} instead of the table's own optimum."""
    rho, mass_kg = m.tape.conductor.density_kg_m3, m.satellite.mass_kg
    t = res.table
    out: dict[str, Any] = {"status": "found", "target_cut_probability": target}
    finite = np.isfinite(t["Pi"]) & (t["Pi"] > 0)
    if not np.any(finite):
        out.update(status="failed", error="no geometry gives a finite deorbit")
        return out
    x = np.unique(t["L_over_h23"][finite])
    mean_log = np.array([np.mean(np.log(t["Pi"][finite & (t["L_over_h23"] == v)])) for v in x])
    k = int(np.argmin(mean_log))
    if x_opt is None:
        x_opt = float(x[k])
        if 0 < k < x.size - 1:  # refine the minimum with a parabola through its neighbours
            c = np.polyfit(np.log(x[k - 1 : k + 2]), mean_log[k - 1 : k + 2], 2)
            x_opt = float(np.exp(-c[1] / (2 * c[0]))) if c[0] > 0 else x_opt
    out["optimal_L_over_h23"] = x_opt
    out["optimum_at_grid_edge"] = k in (0, x.size - 1)
    best = int(np.nanargmin(np.where(finite, t["Pi"], np.nan)))
    out["min_Pi"] = {name: float(v[best]) for name, v in t.items()}
    # the manual's Fig. 14 construction: at x_opt, the width whose cut probability is the
    # target (the manual's "risk" N_c; at 3 %, 1 − e^(−N_c) differs from N_c by 1.5 %)
    h_um = float(res.thicknesses_um[len(res.thicknesses_um) // 2])
    h = h_um * 1e-6
    length_m = x_opt * h ** (2.0 / 3.0)
    widths = res.widths_cm
    rows = t["thickness_um"] == h_um
    at_x_opt = []
    for wc in widths:
        sel = rows & (t["width_cm"] == wc)
        xs, ys = t["L_over_h23"][sel], t["cut_probability"][sel]
        at_x_opt.append(float(np.exp(np.interp(np.log(x_opt), np.log(xs), np.log(ys)))))
    nc_at = np.array(at_x_opt)
    design: dict[str, Any] = {"thickness_um": h_um, "length_km": length_m / 1e3}
    if widths.size > 1 and nc_at.min() <= target <= nc_at.max():
        order = np.argsort(nc_at)
        w_cm = float(np.interp(math.log(target), np.log(nc_at[order]), widths[order]))
        design["width_cm"] = w_cm
        design["meets_target"] = True
    else:
        w_cm = float(widths[int(np.argmin(np.abs(np.log(nc_at / target))))])
        design["width_cm"] = w_cm
        design["meets_target"] = bool(np.isclose(nc_at.min(), target, rtol=0.05))
    sel = rows & np.isclose(t["width_cm"], widths[np.argmin(np.abs(widths - w_cm))])
    xs = t["L_over_h23"][sel]
    for key in ("deorbit_time_days", "cut_probability", "expected_cuts"):
        design[key] = float(np.exp(np.interp(np.log(x_opt), np.log(xs), np.log(t[key][sel]))))
    if design.get("meets_target"):
        design["cut_probability"] = target
        design["expected_cuts"] = -math.log1p(-target)
        # deorbit time at the interpolated width: t_d ∝ 1/w at fixed L and h (eq. 9)
        w_grid = float(widths[np.argmin(np.abs(widths - w_cm))])
        design["deorbit_time_days"] *= w_grid / w_cm
    design["conductive_mass_ratio"] = rho * length_m * w_cm * 1e-2 * h / mass_kg
    for key in ("system_mass_ratio", "energy_drawn_kWh", "energy_harvested_kWh",
                "anodic_length_km"):  # fmt: skip
        design[key] = float(np.interp(np.log(x_opt), np.log(xs), t[key][sel]))
    out["design"] = design
    out.update(
        {
            k: design[k]
            for k in (
                "length_km",
                "width_cm",
                "thickness_um",
                "deorbit_time_days",
                "cut_probability",
                "expected_cuts",
                "conductive_mass_ratio",
                "system_mass_ratio",
                "energy_drawn_kWh",
                "energy_harvested_kWh",
                "anodic_length_km",
            )
        }
    )
    return out
