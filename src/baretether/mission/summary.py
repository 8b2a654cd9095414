"""The summary numbers of a deorbit run (the manual's §0.6.2.2 summary row, in named form)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np

from baretether.config import Mission
from baretether.constants import (
    EARTH_RADIUS_M,
    JULIAN_YEAR_DAYS,
    MU_EARTH_M3_S2,
    SECONDS_PER_DAY,
)
from baretether.mission.budget import kit_mass_budget
from baretether.mission.lifetime import LIFETIME_RULES_YEARS, reached_end, rule_met, years_of
from baretether.mission.result import DeorbitResult
from baretether.physics.forces import tether_frontal_area_m2
from baretether.physics.masses import MassBudget
from baretether.physics.stability import (
    MassDistribution,
    dipole_moment_T_m3,
    stability_indicators,
)
from baretether.physics.survival import cut_probability_of

OMEGA_MIN_ECCENTRICITY = 1e-3
"""Below this eccentricity anywhere on the way down, the argument of perigee's change is not
reported (None): ω is undefined at e = 0, and in LEO J2's short-period terms alone move the
osculating e by ~1e-3 (J2 (R_E/a)² ≈ 9e-4 at 700 km), so below it ω follows the noise of the
eccentricity vector (it wanders by ±180° from row to row and its unwrapping accumulates that)."""


def deorbit_summary(
    mission: Mission, result: DeorbitResult, tethered: bool = True
) -> dict[str, Any]:
    """Key numbers of a run: times (to the final altitude, BETsMA's deorbit; to re-entry), cuts
    (expected and their probability), currents, voltages, orbit changes, masses, stability,
    lifetime and collisions. The orbit's changes and altitudes are BETsMA's, over the deorbit
    to the final altitude; currents, voltages and energies over the whole run (the kit sees
    them all). ``tethered`` False (always for a satellite-only mission): the satellite alone,
    its natural decay: no tape to cut, no kit's mass, its own collision ledger. Reads the
    result, changes nothing."""
    tethered = tethered and mission.tether is not None
    c = result.columns
    first, last = 0, final_altitude_row(result)

    # the satellite's altitude (DROMO), the mean orbit's for the averaged models
    altitude = "altitude_km" if "altitude_km" in c else "mean_altitude_km"

    def change(name: str) -> float:
        return float(c[name][last] - c[name][first])

    def angle_change(name: str) -> float:
        """The accumulated change of an angle [deg], unwrapped along the history (a −1.3°
        drift of ω is −1.3°, not 358.7°; a node precessing by 400° is 400°)."""
        unwrapped = np.unwrap(np.asarray(c[name][: last + 1], dtype=float), period=360.0)
        return float(unwrapped[-1] - unwrapped[first])

    summary: dict[str, Any] = {
        "status": result.status,
        "integrator": result.integrator,
        "deorbit_time_days": result.deorbit_time_days,
        "deorbit_time_s": result.deorbit_time_days * SECONDS_PER_DAY,
        "reached_final_altitude": result.final_altitude is not None
        or result.status == "target-altitude",
        "reentry_time_days": result.reentry_time_days,
        "reentry_altitude_km": mission.orbit.reentry_km,
        # the date and its 90 % window when the drag is fitted (api.deorbit fills it in)
        "reentry_date_window": None,
        "run_time_days": float(c["time_days"][-1]),
        "expected_cuts": result.expected_cuts,
        "cut_probability": result.cut_probability,
        "survival_probability": math.exp(-result.expected_cuts),
        "expected_cuts_to_reentry": result.expected_cuts_to_reentry,
        "cut_probability_to_reentry": cut_probability_of(result.expected_cuts_to_reentry),
        "satellite_mass_kg": mission.satellite.mass_kg,
        "conductive_mass_kg": mission.tape.conductive_mass_kg if tethered else 0.0,
        "conductive_mass_ratio": mission.tape.conductive_mass_kg / mission.satellite.mass_kg
        if tethered
        else 0.0,
        "max_current_A": float(np.nanmax(c["I_max_A"])),
        "mean_current_A": time_mean(c, "abs_I_av_A"),
        "max_voltage_V": float(np.nanmax(c["V_max_V"])),
        "altitude_change_km": change(altitude),
        "eccentricity_change": change("eccentricity"),
        "inclination_change_deg": change("inclination_deg"),
        "raan_change_deg": angle_change("raan_deg"),
        # ω is undefined on a circular orbit: its "change" there accumulates the noise of the
        # unwrapping (a 700 km, 98° circular orbit reported 803 239°, issue 42)
        "arg_perigee_change_deg": angle_change("arg_perigee_deg")
        if float(np.nanmin(c["eccentricity"][: last + 1])) >= OMEGA_MIN_ECCENTRICITY
        else None,
        "final_altitude_km": float(c[altitude][last]),
        # the input's stop and what was reached, named apart (the history's row there); a
        # reboost's target is a mean altitude (orbit.target_altitude_km)
        "target_perigee_altitude_km": mission.orbit.final_altitude_km
        if mission.orbit.target_altitude_km is None
        else None,
        "final_perigee_altitude_km": float(c["perigee_altitude_km"][last]),
        "final_mean_altitude_km": float(c["semi_major_axis_km"][last] - EARTH_RADIUS_M / 1e3),
        "points": int(len(c["time_s"])),
        "notes": list(result.notes),
        "warnings": list(result.warnings),
        "solar_activity": dict(result.solar),
        "magnetic_field": dict(result.magnetic_field),
    }
    if result.handover:
        summary["handover"] = dict(result.handover)
    summary.update(circuit_totals(result))
    if mission.orbit.target_altitude_km is None:  # a reboost has no lifetime to judge
        summary["lifetime"] = lifetime_verdict(result)
    summary["collisions"] = collision_ledger(mission, result, tethered=tethered)
    if not tethered:  # no tape flies: nothing to cut, no kit (a 1 kg cubesat's file with a
        # 4 kg tape read "m_c/M_s 337 %")
        summary.update(expected_cuts=0.0, cut_probability=0.0, survival_probability=1.0)
        summary.update(expected_cuts_to_reentry=0.0, cut_probability_to_reentry=0.0)
        summary.update(tether_system_mass_kg=0.0, tether_system_mass_ratio=0.0)
        return summary
    budget = budget_for(mission, result)
    summary["masses"] = budget.as_dict()
    summary["tether_system_mass_kg"] = budget.total
    summary["tether_system_mass_ratio"] = budget.fraction
    summary["stability"] = stability_summary(mission, result, budget, last)
    if result.attitude:
        summary["attitude"] = attitude_summary(mission, result)
    return summary


def attitude_summary(mission: Mission, result: DeorbitResult) -> dict[str, Any]:
    """The rigid tether's numbers: the largest libration angles and energy, whether and when it
    tumbled (passed the horizontal), the control and the time with the contactor closed (the
    kernel's watch over every step, :attr:`DeorbitResult.attitude`)."""
    c = result.columns
    a = mission.attitude
    return {
        "model": mission.models.attitude,
        "control": a.control,
        **result.attitude,
        "max_libration_energy_J": float(np.max(c["libration_energy_J"])),
        "tip_mass_kg": a.tip_mass_kg,
    }


def final_altitude_row(result: DeorbitResult) -> int:
    """The history's row where the run passed the final altitude (its last row when it did
    not): the end of BETsMA's deorbit."""
    t = result.columns["time_s"]
    if result.final_altitude is None:
        return len(t) - 1
    row = int(np.searchsorted(t, result.final_altitude.time_s - 1e-6))
    return min(row, len(t) - 1)


def time_mean(columns: dict[str, np.ndarray], name: str) -> float:
    """The time-weighted mean of a history column (trapezoid rule): the averaged model's rows
    are not evenly spaced in time."""
    t, x = columns["time_s"], columns[name]
    if t.size < 2 or t[-1] == t[0]:
        return float(np.mean(x))
    return float(np.trapezoid(x, t) / (t[-1] - t[0]))


def lifetime_verdict(result: DeorbitResult) -> dict[str, Any]:
    """Whether the run meets each rule of :data:`LIFETIME_RULES_YEARS`, i.e. re-entered
    (``orbit.reentry_altitude_km``) within that span: True or False, or None when the run ended
    (time limit or interruption) before the span was over, undecided; ``years`` is the time to
    re-entry (the run's length when it did not re-enter). A run that did not re-enter also
    reports where it ended: the mean altitude a − R_E and its mean decay rate over
    the last tenth of the run (at least its last day), in km/day (no extrapolation: the decay
    speeds up as the orbit falls)."""
    c = result.columns
    days = c["time_days"]
    years = years_of(float(days[-1]))
    reached = reached_end(result.status)
    verdict: dict[str, Any] = {"years": years, "end_point": "re-entry"}
    for rule in LIFETIME_RULES_YEARS:
        verdict[f"meets_{rule}_year_rule"] = rule_met(years, reached, rule)
    if not reached:
        mean_altitude = c["semi_major_axis_km"] - EARTH_RADIUS_M / 1e3
        window = max(0.1 * float(days[-1]), min(1.0, float(days[-1])))
        # from the last row at or before the window's start (the averaged model's rows may be
        # days apart)
        k = max(int(np.searchsorted(days, days[-1] - window, side="right")) - 1, 0)
        span = float(days[-1] - days[k])
        verdict["mean_altitude_reached_km"] = float(mean_altitude[-1])
        verdict["decay_rate_km_per_day"] = (
            float(mean_altitude[k] - mean_altitude[-1]) / span if span > 0 else 0.0
        )
    return verdict


COLLISION_SIZES_M = {"1cm": 0.01, "10cm": 0.1}
"""The collision ledger's size classes: ≥ 10 cm, the tracked population, large enough to break a
satellite up (IADC's 'catastrophic collision' size class); ≥ 1 cm, the lethal-to-a-satellite
class of ESA's collision requirements (and what cuts a tape)."""
LEDGER_SAMPLES = 400


def collision_cross_section_m2(
    mission: Mission, tethered: bool = True, size_m: float = 0.1, length_m: float | None = None
) -> float:
    """The area within which the centre of an object of size δ = ``size_m`` hits the system:
    (√A_s + δ)² for the satellite (frontal area A_s) and L (δ + 2w/π) for the vertical tape
    (its mean width across a horizontal flux of random azimuth, manual eq. 12, widened by δ: a
    10 cm object hits a 2.5 cm tape from 12.5 cm of its axis); ``length_m``: the tape's length
    (default the mission's; a cut tape's kept piece)."""
    d = size_m
    area = (math.sqrt(mission.satellite.area_m2) + d) ** 2
    if tethered:
        t = mission.tape
        length = t.length_m if length_m is None else length_m
        area += length * (d + 2.0 * t.width_m / math.pi)
    return area


def tether_length_history(
    mission: Mission, result: DeorbitResult, times_s: np.ndarray
) -> np.ndarray:
    """The conductive length [m] at ``times_s``: the mission's, then each cut's kept piece."""
    length = np.full(times_s.shape, mission.tape.length_m)
    for cut in result.cuts:
        length[times_s >= cut["time_days"] * SECONDS_PER_DAY] = cut["kept_length_km"] * 1e3
    return length


def collision_ledger(
    mission: Mission, result: DeorbitResult, tethered: bool = True
) -> dict[str, float]:
    """The collision side of the lifetime ledger over the run: the area-time product
    ∫ (A_s + 2wL/π) dt [m² yr] and the expected number of collisions with objects ≥ 1 cm and
    ≥ 10 cm, ∫ F(≥ δ; H, i, year) A_c(δ, L(t)) dt, with F the mission's flux model
    (models.debris) at the history's mean altitude and inclination, A_c
    :func:`collision_cross_section_m2` and L(t) the tape's length (shortened by a compliance
    sample's cuts), sampled at LEDGER_SAMPLES times (trapezoid rule). ``tethered``: False for
    the satellite alone (its natural decay)."""
    from baretether.environment.time import decimal_year, seconds_since_j2000
    from baretether.mission.context import flux_model_of

    c = result.columns
    t_s = c["time_s"]
    empty = {"area_time_m2_yr": 0.0}
    empty.update({f"expected_collisions_{name}": 0.0 for name in COLLISION_SIZES_M})
    if t_s.size < 2:
        return empty
    times = np.linspace(float(t_s[0]), float(t_s[-1]), LEDGER_SAMPLES)
    altitude = np.interp(times, t_s, c["semi_major_axis_km"]) * 1e3 - EARTH_RADIUS_M
    incl = np.radians(np.interp(times, t_s, c["inclination_deg"]))
    year0 = decimal_year(seconds_since_j2000(mission.start))
    sample_years = year0 + times / (JULIAN_YEAR_DAYS * 86400.0)
    flux = flux_model_of(mission)
    sizes = np.array(list(COLLISION_SIZES_M.values()))
    rates = np.array(
        [
            flux.cumulative_flux(sizes, float(h), float(i), float(y))
            for h, i, y in zip(altitude, incl, sample_years, strict=True)
        ]
    )  # (time, size) [1/m²/yr]
    length = tether_length_history(mission, result, times) if tethered else np.zeros_like(times)
    tape_area = (
        tether_frontal_area_m2(mission.tape.width_m, length) if tethered else np.zeros_like(length)
    )
    area = mission.satellite.area_m2 + tape_area
    elapsed_years = (times - times[0]) / (JULIAN_YEAR_DAYS * 86400.0)
    out = {"area_time_m2_yr": float(np.trapezoid(area, elapsed_years))}
    for k, (name, size) in enumerate(COLLISION_SIZES_M.items()):
        cross = np.array(
            [collision_cross_section_m2(mission, tethered, size, float(x)) for x in length]
        )
        out[f"expected_collisions_{name}"] = float(np.trapezoid(rates[:, k] * cross, elapsed_years))
    return out


def natural_summary(mission: Mission, result: DeorbitResult) -> dict[str, Any]:
    """The key numbers of the satellite's natural decay (the result of
    :func:`baretether.mission.deorbit.run_natural`) for ``mission``, the tethered one."""
    notes = list(result.notes)
    if not mission.models.drag:
        notes.insert(
            0,
            "the natural decay has drag on (nothing else lowers the orbit); the tethered run "
            "has it off, as the mission sets it",
        )
    return {
        "status": result.status,
        "integrator": result.integrator,
        "deorbit_time_days": result.deorbit_time_days,
        "reached_final_altitude": result.final_altitude is not None,
        "reentry_time_days": result.reentry_time_days,
        "run_time_days": float(result.columns["time_days"][-1]),
        "lifetime": lifetime_verdict(result),
        "collisions": collision_ledger(mission, result, tethered=False),
        "notes": notes,
    }


def circuit_totals(result: DeorbitResult) -> dict[str, float]:
    """Energy drawn from the supply and harvested [kWh] (∫ P dt over the history), mean powers
    [W], the largest emitter current [A] and the sunlit fraction."""
    c = result.columns
    t = c["time_s"]
    span = float(t[-1] - t[0]) if t.size > 1 else 0.0

    def integral(name: str) -> float:
        return float(np.trapezoid(c[name], t)) if name in c and t.size > 1 else 0.0

    drawn, harvested = integral("supply_power_W"), integral("harvested_power_W")
    return {
        "energy_drawn_kWh": drawn / 3.6e6,
        "energy_harvested_kWh": harvested / 3.6e6,
        "mean_supply_power_W": drawn / span if span > 0 else 0.0,
        "mean_harvested_power_W": harvested / span if span > 0 else 0.0,
        "max_emitter_current_A": float(np.max(c["emitter_current_A"]))
        if "emitter_current_A" in c
        else 0.0,
        "sunlit_fraction": integral("sunlit") / span if span > 0 else 1.0,
    }


def current_on_time_s(result: DeorbitResult) -> float:
    """Time with current flowing: ∫ (current on fraction) dt over the history."""
    c = result.columns
    return float(np.trapezoid(c["current_on_fraction"], c["time_s"]))


def budget_for(mission: Mission, result: DeorbitResult) -> MassBudget:
    """The mission's mass budget with what the run saw: the time with current (a floating LWT
    spends no xenon), the peak current and voltage."""
    on_time = current_on_time_s(result) if mission.tape.hollow_cathodes > 0 else 0.0
    return kit_mass_budget(
        mission,
        current_on_time_s=on_time,
        max_current_A=float(np.max(result.columns["I_max_A"])),
        max_voltage_V=float(np.max(result.columns["V_max_V"])),
    )


def _mass_distribution(mission: Mission, budget: MassBudget) -> MassDistribution:
    t = mission.tape
    return MassDistribution(
        satellite_kg=mission.satellite.mass_kg,
        tether_kg=budget.conductive_tether + budget.inert_tether,
        end_mass_kg=budget.deployer,
        conductive_length_m=t.length_m,
        inert_length_m=t.inert_length_m,
    )


def stability_columns(
    mission: Mission, result: DeorbitResult, budget: MassBudget | None = None
) -> dict[str, np.ndarray]:
    """f̂, ε_i and Γ along the history (manual eqs. 57–64): the history columns ``f_hat``,
    ``epsilon_i``, ``orbit_mean_epsilon_i`` and ``orbit_mean_growth_rate_1_s`` (added by
    :func:`baretether.mission.deorbit.run_deorbit`). Reads the result, changes nothing.

    ε_i takes the current as the force's, |I_av| L (for a bare tape I* i_av L; it includes the
    emitter's duty and the contactor). Γ ~ ε̄³ n cos i sin² i is a growth rate over many orbits
    (Peláez et al. 2000: the libration is pumped by the orbit-periodic torque), so ε̄ is ε_i's
    mean over the orbits: the averaged model's own column (its average over the orbit and a day
    of Earth rotation), and for a DROMO history the same average, a running mean over one day.
    Cubing DROMO's instantaneous ε_i instead, and taking its largest value, gave a Γ 35× the
    averaged model's on the manual's example; a one-orbit window still 4× (the tilted field's
    daily cycle)."""
    c = result.columns
    budget = budget or budget_for(mission, result)
    dist = _mass_distribution(mission, budget)
    a = c["semi_major_axis_km"] * 1e3
    f_hat, eps, _ = stability_indicators(
        dist,
        c["abs_I_av_A"],  # as I* i_av with i_av = 1 below
        np.ones_like(a),
        c["f_e"],
        a,
        np.radians(c["inclination_deg"]),
        dipole_moment_T_m3(mission.start),
    )
    # DROMO's rows (a DROMO run's, an averaged run's after its hand-over) are instantaneous
    first_dromo = 0 if result.integrator == "dromo" else len(a)
    if result.handover:
        first_dromo = int(np.searchsorted(c["time_days"], result.handover["time_days"], "right"))
    eps_orbit = eps.copy()
    if first_dromo < len(a):
        tail = slice(first_dromo, None)
        eps_orbit[tail] = orbit_mean(
            c["time_s"][tail], eps[tail], np.full_like(a[tail], SECONDS_PER_DAY)
        )
    inc = np.radians(c["inclination_deg"])
    gamma = eps_orbit**3 * np.sqrt(MU_EARTH_M3_S2 / a**3) * np.cos(inc) * np.sin(inc) ** 2
    return {
        "f_hat": f_hat,
        "epsilon_i": eps,
        "orbit_mean_epsilon_i": eps_orbit,
        "orbit_mean_growth_rate_1_s": gamma,
    }


def orbit_mean(t: np.ndarray, x: np.ndarray, period: np.ndarray) -> np.ndarray:
    """The time mean of x over the window ``period`` [s] centred on each row (trapezoid rule on
    the rows); near the history's ends the window keeps its length and is shifted inside (a
    shortened one would weigh the first and last orbits alone); a history shorter than the
    window gets its whole mean."""
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    if t.size < 2:
        return x.copy()
    area = np.concatenate([[0.0], np.cumsum(0.5 * (x[1:] + x[:-1]) * np.diff(t))])
    width = np.minimum(np.broadcast_to(period, t.shape), t[-1] - t[0])
    lo = np.clip(t - 0.5 * width, t[0], t[-1] - width)
    hi = lo + width
    span = hi - lo
    mean = (np.interp(hi, t, area) - np.interp(lo, t, area)) / np.where(span > 0, span, 1.0)
    return np.where(span > 0, mean, x)


def stability_summary(
    mission: Mission, result: DeorbitResult, budget: MassBudget, last: int | None = None
) -> dict:
    """The stability numbers of a run: the mass distribution's cos²φ and moment of inertia, the
    mean f_e and f̂, self-balance and the end mass that would balance it, and the largest and
    the time-mean |Γ| and the largest |ε̄_i| of the orbit means (:func:`stability_columns`,
    computed here only for a result that lacks them), over the deorbit to the final altitude
    (history row ``last``; BETsMA's phase: below it an averaged run's rows are DROMO's, whose
    instantaneous ε_i is not an orbit mean). Γ's magnitude is reported
    (``max_abs_growth_rate_1_s``): the history's column keeps eq. 64's sign (that of
    ε_i³ cos i), which is no damping (manual §0.4.5: with a current the vertical is unstable;
    issue 42 read Γ ≤ 0 as stable)."""
    c = result.columns
    if "orbit_mean_growth_rate_1_s" not in c:
        c = {**c, **stability_columns(mission, result, budget)}
    if last is not None:
        c = {name: values[: last + 1] for name, values in c.items()}
    dist = _mass_distribution(mission, budget)
    flowing = c["i_av"] > 0
    f_e_mean = float(np.mean(c["f_e"][flowing])) if np.any(flowing) else 0.5
    # eq. 64's Γ is an indicator of the growth's rate (manual §0.4.5: with a current the
    # vertical equilibrium is unstable whatever ε_i's sign); its magnitude is what it says
    gamma = np.abs(c["orbit_mean_growth_rate_1_s"])
    largest = float(np.max(gamma))
    return {
        "cos2_phi": dist.cos2_phi,
        "moment_of_inertia_kg_m2": dist.moment_of_inertia,
        "mean_f_e": f_e_mean,
        "mean_f_hat": dist.cos2_phi - f_e_mean,
        "self_balanced": abs(dist.cos2_phi - f_e_mean) < 0.01,
        "balancing_end_mass_kg": dist.balancing_end_mass(f_e_mean),
        "max_abs_growth_rate_1_s": largest,
        "mean_abs_growth_rate_1_s": time_mean({**c, "g": gamma}, "g"),
        # 1/|Γ|: the shortest e-folding time of the libration's amplitude the indicator gives
        "shortest_e_folding_days": 1.0 / largest / SECONDS_PER_DAY if largest > 0.0 else None,
        "max_abs_orbit_mean_epsilon_i": float(np.max(np.abs(c["orbit_mean_epsilon_i"]))),
    }


@dataclass(frozen=True)
class DeorbitSummary:
    """A deorbit's key numbers, typed (units in the names; fractions are 0–1, not %).

    ``record`` is the whole summary as written to summary.json (masses, stability, lifetime,
    collisions, solar activity, versions); ``summary["key"]`` reads it too.
    """

    status: str
    """How the run ended: "reentered", "target-altitude" (a reboost), "time-limit", "failed"
    or "interrupted"."""
    integrator: str
    deorbit_time_days: float
    """Time to the final altitude, BETsMA's deorbit time (or to the end of the run) [days]."""
    reentry_time_days: float | None
    """Time to re-entry (``orbit.reentry_altitude_km``) [days]; None: not within the run."""
    expected_cuts: float
    """Expected number of fatal debris impacts on the tape to the final altitude, N_c."""
    cut_probability: float
    """The probability of at least one cut, 1 − e^(−N_c)."""
    survival_probability: float
    """e^(−N_c)."""
    conductive_mass_ratio: float
    """Conductive tape mass over satellite mass, m_c/M_s."""
    tether_system_mass_kg: float
    """The whole tether system (tapes, deployer, cathode, power), parametric laws [kg]."""
    tether_system_mass_ratio: float
    max_current_A: float
    mean_current_A: float
    """Time-weighted mean of |I_av| [A]."""
    max_voltage_V: float
    """Largest anode bias over the run [V]."""
    inclination_change_deg: float
    final_altitude_km: float
    warnings: tuple[str, ...]
    record: dict[str, Any] = field(repr=False, compare=False)

    @classmethod
    def from_record(cls, record: dict[str, Any]) -> DeorbitSummary:
        """The typed view of a summary dictionary (:func:`deorbit_summary`'s)."""
        names = [f.name for f in fields(cls) if f.name not in ("warnings", "record")]
        values: dict[str, Any] = {name: record.get(name) for name in names}
        return cls(**values, warnings=tuple(record.get("warnings", ())), record=record)

    def __getitem__(self, key: str) -> Any:
        return self.record[key]

    def __contains__(self, key: str) -> bool:
        return key in self.record
