"""The table of designs: every evaluated geometry's deorbit time, cut number, masses and energy."""

from __future__ import annotations

import itertools
import math
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from baretether.config import Mission
from baretether.constants import EARTH_RADIUS_M, MU_EARTH_M3_S2, SECONDS_PER_DAY, SECONDS_PER_YEAR
from baretether.design.grids import grid_values
from baretether.design.kernel import design_averages
from baretether.design.profiles import altitude_weights
from baretether.environment.time import decimal_year
from baretether.mission.budget import kit_mass_budget
from baretether.mission.context import MissionContext, tether_circuit_of
from baretether.physics.current import (
    ELEMENT_NONE,
    MODEL_LWT,
    MODEL_OML,
)
from baretether.physics.forces import tether_frontal_area_m2
from baretether.physics.survival import tape_fatal_rate

if TYPE_CHECKING:
    from baretether.design.profiles import DailyProfiles


def design_table(
    m: Mission,
    ctx: MissionContext,
    prof: DailyProfiles,
    cut_rates: dict[tuple[float, float, bytes], np.ndarray] | None = None,
) -> dict[str, np.ndarray]:
    """One mission's rows: every tape of its grid with Π = N_c m_c/M_s (the paper's, on the
    expected number of cuts N_c), N_c and the cut probability 1 − e^(−N_c), m_c/M_s, t_d, Π·t, the
    anodic length (the electron-collecting part, time-averaged over the current's flow: the
    cathodic rest collects nothing, and insulating it costs no current), the energies drawn
    and harvested, the power system's and the whole tether system's mass
    (:func:`baretether.physics.masses.mass_budget` with the design's peak current and voltage
    and its time with current). ``cut_rates`` keeps the fatal-impact rate per metre and second
    at the altitude nodes for each (width, thickness [m], the nodes' years) across one grid (the
    design fields do not change the orbit or the flux)."""
    cut_rates = {} if cut_rates is None else cut_rates
    lengths_km, widths_cm, thick_um = grid_values(m)
    L = lengths_km * 1e3
    w = widths_cm * 1e-2
    h = thick_um * 1e-6
    power, supply, harvested, i_peak, v_peak, anodic = tape_electrics(m, prof, L, w, h)
    H = prof.altitudes_m
    years = np.array([decimal_year(t) for t in prof.times_s])
    rows: dict[str, list[float]] = {k: [] for k in TABLE_COLUMNS}
    incl = m.orbit.inclination_rad
    t = m.tape
    q = altitude_weights(H)  # Simpson's rule on the nodes: ∫ y dH = y · q
    f_tau = prof.f_tau
    for k_w, k_h in itertools.product(range(w.size), range(h.size)):
        tape_key = (float(w[k_w]), float(h[k_h]), years.tobytes())
        if tape_key not in cut_rates:
            rates = np.array([
                tape_fatal_rate(ctx.flux, hh, incl, yy, float(w[k_w]), float(h[k_h]))
                for hh, yy in zip(H, years, strict=True)
            ])  # fmt: skip
            cut_rates[tape_key] = rates / SECONDS_PER_YEAR  # per metre per second
        n_dot_s = cut_rates[tape_key]
        for k_l in range(L.size):
            p = (k_l * w.size + k_w) * h.size + k_h  # itertools.product order
            dt_dh = seconds_per_metre(m, prof, L[k_l], w[k_w], h[k_h], power[p])
            t_d = float(dt_dh @ q)
            n_c = float((L[k_l] * n_dot_s * dt_dh) @ q)
            tape_kg = t.tape_masses_kg(float(L[k_l]), float(w[k_w]), float(h[k_h]))
            conductive_kg = tape_kg[0]
            ratio = conductive_kg / m.satellite.mass_kg
            with np.errstate(invalid="ignore"):
                on_time = float((f_tau * dt_dh) @ q)
                flowing = on_time > 0.0 and math.isfinite(on_time)
                anodic_m = float((anodic[p] * f_tau * dt_dh) @ q) / on_time if flowing else 0.0
                drawn = float((supply[p] * dt_dh) @ q) / 3.6e6
                gained = float((harvested[p] * dt_dh) @ q) / 3.6e6
            on_hc = on_time if t.hollow_cathodes > 0 and math.isfinite(on_time) else 0.0
            budget = kit_mass_budget(
                m, tape_kg=tape_kg, current_on_time_s=on_hc, max_current_A=float(i_peak[p]),
                max_voltage_V=float(v_peak[p]),
            )  # fmt: skip
            row = {
                "length_km": lengths_km[k_l],
                "width_cm": widths_cm[k_w],
                "thickness_um": thick_um[k_h],
                "L_over_h23": L[k_l] / h[k_h] ** (2.0 / 3.0),
                "s_cube_root": (L[k_l] ** 3 / h[k_h] ** 2) ** (1.0 / 3.0),
                "Pi": n_c * ratio,  # the paper's Π = N_c m_c/M_s, on the expected count
                "expected_cuts": n_c,
                "cut_probability": -math.expm1(-n_c),
                "conductive_mass_ratio": ratio,
                "deorbit_time_days": t_d / SECONDS_PER_DAY,
                "mass_ratio_x_time": ratio * t_d / SECONDS_PER_DAY,
                "max_current_A": float(i_peak[p]),
                "max_voltage_V": float(v_peak[p]),
                "anodic_length_km": anodic_m / 1e3,
                "energy_drawn_kWh": drawn,
                "energy_harvested_kWh": gained,
                "power_system_mass_kg": budget.power_system,
                "tether_system_mass_kg": budget.total,
                "system_mass_ratio": budget.fraction,
            }
            for key, value in row.items():
                rows[key].append(value)
    return {k: np.array(v) for k, v in rows.items()}


class TapeElectrics(NamedTuple):
    """The orbit-averaged electrics of each tape of a (lengths × widths × thicknesses) grid, in
    ``itertools.product`` order, at each altitude node (:func:`tape_electrics`)."""

    power_factor: np.ndarray  # (n_tapes, n_alt) ⟨E_m I_av⟩/(σA) [V²/m²]
    supply_power_W: np.ndarray  # (n_tapes, n_alt)
    harvested_power_W: np.ndarray  # (n_tapes, n_alt)
    max_current_A: np.ndarray  # (n_tapes,) over the nodes
    max_voltage_V: np.ndarray  # (n_tapes,)
    anodic_length_m: np.ndarray  # (n_tapes, n_alt) mean over the samples with current


def tape_electrics(
    m: Mission, prof: DailyProfiles, L: np.ndarray, w: np.ndarray, h: np.ndarray
) -> TapeElectrics:
    """:func:`baretether.design.kernel.design_averages` of every (L, w, h) [m] of the grid with
    the mission's circuit, solving each current once: the width drops out of the normalized
    current unless a circuit element sets a resistance, a power or a cap against the tape's
    own, or a coating emits by its lit width (mean_power_factor); then each width has its own."""
    circuit = tether_circuit_of(m)
    model = MODEL_LWT if m.models.current == "lwt" else MODEL_OML
    width_free = (
        circuit.element.kind == ELEMENT_NONE
        and math.isinf(circuit.element.max_current_A)
        and model == MODEL_OML
    )
    tape = circuit.tape
    triples = list(itertools.product(range(L.size), range(w.size), range(h.size)))
    evaluated = [(i, 0, k) for i, _, k in triples] if width_free else triples
    unique = sorted(set(evaluated))
    averages = design_averages(
        prof,
        np.array([L[i] for i, _, _ in unique]),
        np.array([tape.width_m if width_free else w[j] for _, j, _ in unique]),
        np.array([h[k] for _, _, k in unique]),
        np.array([tape.perimeter_m if width_free else 2.0 * (w[j] + h[k]) for _, j, k in unique]),
        circuit,
        float(m.circuit.emitter_duty_cycle),
        model,
    )  # (unique triples, alt)
    index = {x: n for n, x in enumerate(unique)}
    order = [index[x] for x in evaluated]
    # with the width free the current scales with it (A = w h at fixed h): I ∝ w/w_mission
    scale = np.array([w[j] / tape.width_m if width_free else 1.0 for _, j, _ in triples])
    return TapeElectrics(
        averages.power_factor[order],
        averages.supply_power_W[order] * scale[:, None],
        averages.harvested_power_W[order] * scale[:, None],
        averages.max_current_A[order].max(axis=1) * scale,
        averages.max_voltage_V[order].max(axis=1),
        averages.anodic_length_m[order],
    )


def tape_seconds_per_metre(
    m: Mission, prof: DailyProfiles, length_m: float, width_m: float, thickness_m: float
) -> np.ndarray:
    """dt/dH [s/m] at the profiles' nodes of one tape (:func:`seconds_per_metre`)."""
    one = [np.array([x]) for x in (length_m, width_m, thickness_m)]
    power = tape_electrics(m, prof, *one).power_factor[0]
    return seconds_per_metre(m, prof, length_m, width_m, thickness_m, power)


def seconds_per_metre(
    m: Mission,
    prof: DailyProfiles,
    length_m: float,
    width_m: float,
    thickness_m: float,
    power_factor: np.ndarray,
) -> np.ndarray:
    """dt/dH [s/m] at the altitude nodes of a circular orbit losing energy to the Lorentz drag
    (manual eq. 16, paper eq. 9) and to the air drag:

        |dH/dt| = (2 r²/(μ M_s)) (L σ w h ⟨E_m I_av⟩/(σA) + q (A_s + 2wL/π)),

    from ε = −μ/(2a): da/dt = (2a²/μ) dε/dt, dε/dt the specific power of the forces; q is
    the profiles' ⟨½ρ C_D v_rel (v_rel·v)⟩ (zero for BETsMA's first-day estimate and without
    drag), 2wL/π the tape's frontal area (manual eq. 12). Infinite where nothing acts."""
    r = EARTH_RADIUS_M + prof.altitudes_m
    lorentz = length_m * m.tape.conductor.conductivity_S_m * width_m * thickness_m * power_factor
    area = m.satellite.area_m2 + tether_frontal_area_m2(width_m, length_m)
    with np.errstate(divide="ignore"):
        return (
            MU_EARTH_M3_S2
            * m.satellite.mass_kg
            / (2.0 * r**2 * (lorentz + prof.drag_power_W_m2 * area))
        )


def between_windows(
    tables: list[dict[str, np.ndarray]], references_days: list[float]
) -> dict[str, np.ndarray]:
    """Each row between the two windows that bracket it: on window k the row deorbits
    s_k = ln(t_row,k/t_ref,k) from the reference, s falls with k (the references are ordered by
    time); the row is (1 − α) row_k + α row_{k+1} with α = s_k/(s_k − s_{k+1}) where s changes
    sign, the first or last window's row outside them (the cut probability, Π and Π·t
    computed again from the blended N_c, m_c/M_s and t_d). Blended, not picked: the rows of a
    length or width sweep stay continuous, and so does Π near its flat minimum."""
    if len(tables) == 1:
        return tables[0]
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.array(
            [
                np.log(t["deorbit_time_days"] / ref)
                for t, ref in zip(tables, references_days, strict=True)
            ]
        )  # fmt: skip (n_windows, n_rows)
    n_w, n_rows = s.shape
    rows = np.arange(n_rows)
    k = np.sum(s >= 0.0, axis=0) - 1  # the last window the row is slower than (or −1)
    k = np.clip(k, 0, n_w - 2)
    s_lo, s_hi = s[k, rows], s[k + 1, rows]
    with np.errstate(divide="ignore", invalid="ignore"):
        alpha = np.clip(s_lo / (s_lo - s_hi), 0.0, 1.0)
    alpha = np.where(np.isfinite(alpha), alpha, 0.0)
    out = {}
    for key in tables[0]:
        values = np.array([t[key] for t in tables])
        if np.all(values == values[0]):  # the tape's own columns: kept to the bit
            out[key] = tables[0][key]
            continue
        lo, hi = values[k, rows], values[k + 1, rows]
        with np.errstate(invalid="ignore"):
            out[key] = np.where(alpha > 0.0, (1.0 - alpha) * lo + alpha * hi, lo)
    # the columns derived from others stay their functions of the blended ones
    out["cut_probability"] = -np.expm1(-out["expected_cuts"])
    out["Pi"] = out["expected_cuts"] * out["conductive_mass_ratio"]
    out["mass_ratio_x_time"] = out["conductive_mass_ratio"] * out["deorbit_time_days"]
    return out


TABLE_COLUMNS = (
    "length_km", "width_cm", "thickness_um", "L_over_h23", "s_cube_root", "Pi",
    "expected_cuts", "cut_probability", "conductive_mass_ratio", "deorbit_time_days",
    "mass_ratio_x_time", "max_current_A", "max_voltage_V", "anodic_length_km", "energy_drawn_kWh",
    "energy_harvested_kWh", "power_system_mass_kg", "tether_system_mass_kg", "system_mass_ratio",
)  # fmt: skip
"""designs.csv's columns for each tape (then the design grids' fields, then ``pareto``)."""
