"""Optimization module: the tape geometry minimizing Π = N_c · m_c/M_s (manual §0.5, §0.6.2.1;
Sanmartín & Khan's design paper, eqs. 9–12).

Daily-averaged profiles. For each altitude H (every 10 km from H_f to H₀) the environment is
sampled as in the averaged model at e = 0 (:func:`baretether.mission.sampling.orbit_day_samples`: 24
points around the circular orbit × 12 times across the mission's first day), giving E_m,j and
n_e,j. The paper's profiles follow: f_τ(H) = fraction of samples in which the current can flow
(E_m pointing away from the hollow cathode, or always with two), ⟨E_m²⟩, and
l^{1/3} = (9π² m_e σ² E_m / (128 e³ n_e²))^{1/3} (its eq. 5).

Rates. Instead of multiplying averaged factors, each geometry gets the exact average of the
orbit-decay rate (manual eq. 16, paper eq. 9),

    dH/dt = −2 r² L σ w h ⟨E_m² i_av(ξ_j, φ_C,j)⟩ / (μ M_s),

with ξ_j = L/(h^{2/3} l_j^{1/3}) and φ_C,j = |ΔV_HC|/(E_m,j L*_j) in the exact OML solution (the
fast table); h is the thickness (h = 2A/p differs from it by h/w < 1 %). Time is eliminated as
in the paper's eq. 12:

    t_d = ∫ dH/|dH/dt|,   N_c = ∫ L ṅ_c(H; w, h) dH/|dH/dt|,   m_c/M_s = ρ L w h/M_s,
    Π = N_c m_c/M_s = ∫ ρ L ṅ_c μ / (2 r² σ ⟨E_m² i_av⟩) dH      (independent of M_s)

with ṅ_c the general tape fatal-impact rate of the mission's flux model (computed every 50 km,
interpolated log-linearly). BETsMA's analysis types: 0, 1 or 2 varied parameters among length,
width and thickness. The optimum is the L/h^{2/3} minimizing Π (averaged in log over the widths),
and for a target cut probability the manual's Fig. 14 construction: at that L/h^{2/3}, the width
whose N_c equals the target.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from baretether.config import OPTIMIZATION_KEYS, Mission
from baretether.constants import EARTH_RADIUS_M, MU_EARTH_M3_S2, SECONDS_PER_DAY, SECONDS_PER_YEAR
from baretether.environment.time import decimal_year
from baretether.jit import njit
from baretether.mission import perturbations as pt
from baretether.mission.context import MissionContext, tether_circuit_of
from baretether.mission.diagnostics import DIAG, N_DIAG
from baretether.mission.sampling import orbit_day_samples
from baretether.physics.current import (
    ELEMENT_NONE,
    MODEL_OML,
    CurrentTables,
    TapeInputs,
    TetherCircuit,
    characteristic_length,
    current_tables,
    tether_current_kernel,
    with_tape,
)
from baretether.physics.survival import tape_fatal_rate

ALTITUDE_STEP_M = 10e3
CUT_RATE_STEP_M = 50e3


@dataclass(frozen=True)
class DailyProfiles:
    """The daily-averaged environment against altitude (paper Fig. 4), with its raw samples."""

    altitudes_m: np.ndarray  # (n_alt,)
    E_m: np.ndarray  # (n_alt, n_samples) [V/m], positive where the current can flow
    n_e: np.ndarray  # (n_alt, n_samples) [m⁻³]
    flows: np.ndarray  # (n_alt, n_samples) bool
    conductivity_S_m: float

    @property
    def f_tau(self) -> np.ndarray:
        """Fraction of the time the current can flow (paper's f_τ)."""
        return self.flows.mean(axis=1)

    @property
    def mean_E_m2(self) -> np.ndarray:
        """⟨E_m²⟩ over the samples where the current flows [V²/m²]."""
        e2 = np.where(self.flows, self.E_m**2, np.nan)
        return np.nanmean(e2, axis=1)

    @property
    def l_cube_root(self) -> np.ndarray:
        """⟨l^{1/3}⟩ [m^{1/3}] (paper eq. 5) over the samples where the current flows."""
        # l^{1/3} is L* for h = 1 m
        unit_h = np.vectorize(characteristic_length)(self.E_m, self.n_e, 1.0, self.conductivity_S_m)
        l3 = np.where(self.flows, unit_h, np.nan)
        return np.nanmean(l3, axis=1)


def daily_profiles(ctx: MissionContext) -> DailyProfiles:
    """Sample E_m and n_e over the orbit and the first day, at every altitude node."""
    m = ctx.mission
    h0 = m.orbit.initial_altitude_km * 1e3
    hf = m.orbit.final_altitude_m
    altitudes = np.arange(hf, h0 + 0.5 * ALTITUDE_STEP_M, ALTITUDE_STEP_M)
    params = ctx.params._replace(j2=False)
    e_rows, n_rows, f_rows = [], [], []
    for h in altitudes:
        ts, rs, vs = orbit_day_samples(ctx, ctx.t0, float(h))
        acc = np.empty((ts.size, 3))
        diag = np.empty((ts.size, N_DIAG))
        pt.evaluate_batch(ts, rs, vs, params, ctx.env, acc, diag)
        E = diag[:, DIAG.E_m_V_m]
        flows = (E > 0.0) | (m.tether.hollow_cathodes == 2)
        e_rows.append(np.abs(E))
        n_rows.append(np.maximum(diag[:, DIAG.n_e_m3], 1.0))
        f_rows.append(flows & (E != 0.0))
    return DailyProfiles(
        altitudes,
        np.array(e_rows),
        np.array(n_rows),
        np.array(f_rows),
        m.tether.conductor.conductivity_S_m,
    )


@njit(cache=True)
def mean_power_factor(
    E: np.ndarray,
    n_e: np.ndarray,
    flows: np.ndarray,
    lengths: np.ndarray,
    widths: np.ndarray,
    thicknesses: np.ndarray,
    perimeters: np.ndarray,
    circuit: TetherCircuit,
    tables: CurrentTables,
    emitter_on: float,
) -> np.ndarray:
    """⟨E_m I_av⟩/(σA) [V²/m²] for each (length, width, thickness) triple and altitude:
    (n_triples, n_alt).

    For the bare tape with no circuit element this is ⟨E_m² i_av⟩ of the paper's eq. 9 (the
    width drops out: i_av depends on L/L*, L* on h); with a circuit element it does not (the
    element's resistance or power set against the tape's, R_t = L/(σwh)), so each triple has
    its own tape. The current comes from the one current kernel, with the mission's circuit
    (OML model, h = the thickness as in the paper, the conductive length split as the
    mission's).
    """
    n_alt, n_s = E.shape
    out = np.zeros((lengths.size, n_alt))
    for p in range(lengths.size):
        L, w, h, perimeter = lengths[p], widths[p], thicknesses[p], perimeters[p]
        base = circuit.tape
        bare = L - base.insulated_length_m
        if bare <= 0.0:
            continue
        area = w * h
        tape = with_tape(
            circuit,
            MODEL_OML,
            TapeInputs(
                bare_length_m=bare,
                insulated_length_m=base.insulated_length_m,
                width_m=w,
                h_eff_m=h,
                area_m2=area,
                perimeter_m=perimeter,
                conductivity_S_m=base.conductivity_S_m,
            ),
        )
        sigma_A = base.conductivity_S_m * area
        for a in range(n_alt):
            acc = 0.0
            for j in range(n_s):
                if not flows[a, j]:
                    continue
                e = E[a, j]
                state = tether_current_kernel(e, n_e[a, j], 0.0, tape, tables, emitter_on, 0.0)
                acc += e * state.current_A / sigma_A
            out[p, a] = acc / n_s
    return out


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


def grid_values(mission: Mission) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The lengths [km], widths [cm] and thicknesses [µm] of the analysis (manual §0.6.2.1)."""
    opt, t = mission.optimization, mission.tether
    values = {}
    for name, key in OPTIMIZATION_KEYS.items():
        grid = getattr(opt, key)
        fixed = getattr(t, key)
        values[name] = np.array(grid.values() if name in opt.parameters and grid else [fixed])
    return values["length"], values["width"], values["thickness"]


def optimize(
    mission: Mission, context: MissionContext | None = None, risk: float | None = None
) -> DesignResult:
    """Evaluate Π, N_c, m_c/M_s and t_d on the mission's grid; find the optimum.

    Raises ValueError when the grid is impossible (:meth:`Mission.optimization_grid_problem`).
    """
    m = mission
    problem = m.optimization_grid_problem()
    if problem:
        raise ValueError(problem)
    ctx = context or MissionContext.build(m, window_days=2.0)
    notes = []
    if m.models.current != "oml":
        notes.append(
            f"the optimization uses the OML current (the mission's model is {m.models.current!r})"
        )
    prof = daily_profiles(ctx)
    lengths_km, widths_cm, thick_um = grid_values(m)
    L = lengths_km * 1e3
    w = widths_cm * 1e-2
    h = thick_um * 1e-6
    sigma = m.tether.conductor.conductivity_S_m
    rho = m.tether.conductor.density_kg_m3
    circuit = tether_circuit_of(m)
    # the width drops out of the normalized current unless a circuit element sets a resistance,
    # a power or a cap against the tape's own (mean_power_factor): then each width has its own
    width_free = circuit.element.kind == ELEMENT_NONE and math.isinf(circuit.element.max_current_A)
    tape = circuit.tape
    triples = list(itertools.product(range(L.size), range(w.size), range(h.size)))
    evaluated = [(i, 0, k) for i, _, k in triples] if width_free else triples
    unique = sorted(set(evaluated))
    power_unique = mean_power_factor(
        prof.E_m,
        prof.n_e,
        prof.flows,
        np.array([L[i] for i, _, _ in unique]),
        np.array([tape.width_m if width_free else w[j] for _, j, _ in unique]),
        np.array([h[k] for _, _, k in unique]),
        np.array([tape.perimeter_m if width_free else 2.0 * (w[j] + h[k]) for _, j, k in unique]),
        circuit,
        current_tables(),
        float(m.circuit.emitter_duty_cycle),
    )  # (unique triples, alt)
    power = power_unique[[unique.index(x) for x in evaluated]]  # (triples, alt)
    H = prof.altitudes_m
    r = EARTH_RADIUS_M + H
    year = decimal_year(ctx.t0)
    coarse = np.unique(np.append(np.arange(H[0], H[-1], CUT_RATE_STEP_M), H[-1]))
    rows: dict[str, list[float]] = {
        k: []
        for k in (
            "length_km",
            "width_cm",
            "thickness_um",
            "L_over_h23",
            "s_cube_root",
            "Pi",
            "cut_probability",
            "conductive_mass_ratio",
            "deorbit_time_days",
            "mass_ratio_x_time",
        )
    }
    incl = m.orbit.inclination_rad
    for k_w, k_h in itertools.product(range(w.size), range(h.size)):
        rates = np.array(
            [tape_fatal_rate(ctx.flux, hh, incl, year, w[k_w], h[k_h]) for hh in coarse]
        )
        n_dot = np.exp(np.interp(H, coarse, np.log(np.maximum(rates, 1e-300))))
        n_dot_s = n_dot / SECONDS_PER_YEAR  # per metre per second
        for k_l in range(L.size):
            p = triples.index((k_l, k_w, k_h))
            with np.errstate(divide="ignore"):
                dt_dh = (
                    MU_EARTH_M3_S2
                    * m.satellite.mass_kg
                    / (2.0 * r**2 * L[k_l] * sigma * w[k_w] * h[k_h] * power[p])
                )  # seconds per metre of altitude
            t_d = float(np.trapezoid(dt_dh, H))
            n_c = float(np.trapezoid(L[k_l] * n_dot_s * dt_dh, H))
            ratio = rho * L[k_l] * w[k_w] * h[k_h] / m.satellite.mass_kg
            rows["length_km"].append(lengths_km[k_l])
            rows["width_cm"].append(widths_cm[k_w])
            rows["thickness_um"].append(thick_um[k_h])
            rows["L_over_h23"].append(L[k_l] / h[k_h] ** (2.0 / 3.0))
            rows["s_cube_root"].append((L[k_l] ** 3 / h[k_h] ** 2) ** (1.0 / 3.0))
            rows["Pi"].append(n_c * ratio)
            rows["cut_probability"].append(n_c)
            rows["conductive_mass_ratio"].append(ratio)
            rows["deorbit_time_days"].append(t_d / SECONDS_PER_DAY)
            rows["mass_ratio_x_time"].append(ratio * t_d / SECONDS_PER_DAY)
    table_out = {k: np.array(v) for k, v in rows.items()}
    target = risk if risk is not None else m.optimization.target_cut_probability
    result = DesignResult(table_out, {}, prof, widths_cm, lengths_km, thick_um, notes)
    result.optimum = _optimum(result, target, rho, m.satellite.mass_kg)
    return result


def _optimum(res: DesignResult, target: float, rho: float, mass_kg: float) -> dict[str, Any]:
    """Optimal L/h^{2/3} (min of Π, log-averaged over widths) and the design meeting the risk;
    ``status`` says whether one was found (``"found"``) or not (``"failed"``, with ``error``)."""
    t = res.table
    out: dict[str, Any] = {"status": "found", "target_cut_probability": target}
    finite = np.isfinite(t["Pi"]) & (t["Pi"] > 0)
    if not np.any(finite):
        out.update(status="failed", error="no geometry gives a finite deorbit")
        return out
    x = np.unique(t["L_over_h23"][finite])
    mean_log = np.array([np.mean(np.log(t["Pi"][finite & (t["L_over_h23"] == v)])) for v in x])
    k = int(np.argmin(mean_log))
    if 0 < k < x.size - 1:  # refine the minimum with a parabola through its neighbours (in log x)
        lx = np.log(x[k - 1 : k + 2])
        c = np.polyfit(lx, mean_log[k - 1 : k + 2], 2)
        x_opt = float(np.exp(-c[1] / (2 * c[0]))) if c[0] > 0 else float(x[k])
    else:
        x_opt = float(x[k])
    out["optimal_L_over_h23"] = x_opt
    out["optimum_at_grid_edge"] = k in (0, x.size - 1)
    best = int(np.nanargmin(np.where(finite, t["Pi"], np.nan)))
    out["min_Pi"] = {name: float(v[best]) for name, v in t.items()}
    # the manual's Fig. 14 construction: at x_opt, the width with N_c = target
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
    for key in ("deorbit_time_days", "cut_probability"):
        design[key] = float(np.exp(np.interp(np.log(x_opt), np.log(xs), np.log(t[key][sel]))))
    if design.get("meets_target"):
        design["cut_probability"] = target
        # deorbit time at the interpolated width: t_d ∝ 1/w at fixed L and h (eq. 9)
        w_grid = float(widths[np.argmin(np.abs(widths - w_cm))])
        design["deorbit_time_days"] *= w_grid / w_cm
    design["conductive_mass_ratio"] = rho * length_m * w_cm * 1e-2 * h / mass_kg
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
                "conductive_mass_ratio",
            )
        }
    )
    return out
