"""Optimization module: the tape geometry minimizing Π = N_c · m_c/M_s (manual §0.5, §0.6.2.1;
Sanmartín & Khan's design paper, eqs. 9–12).

Daily-averaged profiles. For each altitude node H (:func:`altitude_nodes`: H_f to H₀ in an even
number of equal steps of at most 25 km) the environment is sampled as in the averaged model at
e = 0 (:func:`baretether.mission.sampling.orbit_day_samples`: 24 points around the circular
orbit × 12 times across the mission's first day), giving E_m,j and n_e,j. The paper's profiles
follow: f_τ(H) = fraction of samples in which the current can flow (E_m pointing away from the
hollow cathode, or always with two), ⟨E_m²⟩, and
l^{1/3} = (9π² m_e σ² E_m / (128 e³ n_e²))^{1/3} (its eq. 5).

Rates. Instead of multiplying averaged factors, each geometry gets the exact average of the
orbit-decay rate (manual eq. 16, paper eq. 9),

    dH/dt = −2 r² L σ w h ⟨E_m² i_av(ξ_j, φ_C,j)⟩ / (μ M_s),

with ξ_j = L/(h^{2/3} l_j^{1/3}) and φ_C,j = |ΔV_HC|/(E_m,j L*_j) in the exact OML solution (the
fast table); h is the thickness (h = 2A/p differs from it by h/w < 1 %). Time is eliminated as
in the paper's eq. 12:

    t_d = ∫ dH/|dH/dt|,   N_c = ∫ L ṅ_c(H; w, h) dH/|dH/dt|,   m_c/M_s = ρ L w h/M_s,
    Π = N_c m_c/M_s = ∫ ρ L ṅ_c μ / (2 r² σ ⟨E_m² i_av⟩) dH      (independent of M_s)

with ṅ_c the general tape fatal-impact rate of the mission's flux model at each node; the
integrals are composite Simpson's rule on the nodes (:func:`altitude_integral`; measured on the
manual's example against the same integrals on 2.5 km nodes: 2e-6 in t_d and in N_c, where
the trapezoid rule every 10 km that preceded it was off by 3e-4 and 5e-4 with 2.4 times the
current solutions). BETsMA's analysis types: 0, 1 or 2 varied parameters among length,
width and thickness. The optimum is the L/h^{2/3} minimizing Π (averaged in log over the widths),
and for a target cut probability the manual's Fig. 14 construction: at that L/h^{2/3}, the width
whose N_c equals the target.
"""

from __future__ import annotations

import itertools
import math
import os
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np

from baretether.config import OPTIMIZATION_KEYS, Mission, with_overrides
from baretether.constants import EARTH_RADIUS_M, MU_EARTH_M3_S2, SECONDS_PER_DAY, SECONDS_PER_YEAR
from baretether.environment.sun import in_sunlight
from baretether.environment.time import decimal_year
from baretether.errors import MissionError
from baretether.jit import njit
from baretether.mission import perturbations as pt
from baretether.mission.context import MissionContext, tether_circuit_of
from baretether.mission.diagnostics import DIAG, N_DIAG
from baretether.mission.sampling import orbit_day_samples
from baretether.physics.current import (
    ELEMENT_NONE,
    MODEL_LWT,
    MODEL_OML,
    CurrentTables,
    TapeInputs,
    TetherCircuit,
    characteristic_length,
    current_tables,
    tether_current_kernel,
    with_tape,
)
from baretether.physics.emission import emission_per_length
from baretether.physics.masses import MassLaws, mass_budget
from baretether.physics.survival import tape_fatal_rate

ALTITUDE_STEP_M = 25e3
"""The largest spacing of the altitude nodes [m] (:func:`altitude_nodes`)."""


def altitude_nodes(final_m: float, initial_m: float, step_m: float | None = None) -> np.ndarray:
    """H_f to H₀ [m] in the fewest even number of equal steps no longer than ``step_m``
    (default :data:`ALTITUDE_STEP_M`): both ends are nodes, and Simpson's rule needs pairs of
    steps."""
    step = ALTITUDE_STEP_M if step_m is None else step_m
    pairs = max(1, math.ceil((initial_m - final_m) / (2.0 * step) - 1e-9))
    return np.linspace(final_m, initial_m, 2 * pairs + 1)


def altitude_integral(y: np.ndarray, H: np.ndarray) -> np.ndarray:
    """∫ y dH over the uniform nodes of :func:`altitude_nodes` along the last axis: composite
    Simpson's rule, (ΔH/3)(y₀ + 4y₁ + 2y₂ + … + 4y_{n−2} + y_{n−1}), exact for cubics (its
    error is −(H₀ − H_f) ΔH⁴ y⁗/180). All weights are positive: an infinite integrand (no
    current at a node) gives an infinite integral, as it should."""
    n = H.size
    weights = np.full(n, 2.0)
    weights[1::2] = 4.0
    weights[0] = weights[-1] = 1.0
    return np.sum(np.asarray(y) * weights, axis=-1) * (H[-1] - H[0]) / (3.0 * (n - 1))


@dataclass(frozen=True)
class DailyProfiles:
    """The daily-averaged environment against altitude (paper Fig. 4), with its raw samples."""

    altitudes_m: np.ndarray  # (n_alt,)
    E_m: np.ndarray  # (n_alt, n_samples) [V/m], positive where the current can flow
    n_e: np.ndarray  # (n_alt, n_samples) [m⁻³]
    flows: np.ndarray  # (n_alt, n_samples) bool
    conductivity_S_m: float
    temperature_K: np.ndarray  # (n_alt, n_samples) an LWT coating's temperature (else 0)
    lit_fraction: np.ndarray  # (n_alt, n_samples) (2/π) sin ψ of the Sun on the tape (else 0)
    sun_au: np.ndarray  # (n_alt, n_samples) the Sun's distance [AU] (else 1)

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


def daily_profiles(ctx: MissionContext, hollow_cathodes: int | None = None) -> DailyProfiles:
    """Sample E_m and n_e over the orbit and the first day, at every altitude node; the
    current flows where the cathodes let it (``hollow_cathodes``, default the mission's)."""
    m = ctx.mission
    cathodes = m.tether.hollow_cathodes if hollow_cathodes is None else hollow_cathodes
    lwt = m.models.current == "lwt"
    altitudes = altitude_nodes(m.orbit.final_altitude_m, m.orbit.initial_altitude_km * 1e3)
    params = ctx.params._replace(j2=False)
    e_rows, n_rows, f_rows, light = [], [], [], []
    for h in altitudes:
        ts, rs, vs = orbit_day_samples(ctx, ctx.t0, float(h))
        acc = np.empty((ts.size, 3))
        diag = np.empty((ts.size, N_DIAG))
        pt.evaluate_batch(ts, rs, vs, params, ctx.env, acc, diag)
        E = diag[:, DIAG.E_m_V_m]
        # a floating LWT tape (no cathode) carries current with either sign of E_m
        flows = (E > 0.0) | (cathodes == 2) | (lwt and cathodes == 0)
        e_rows.append(np.abs(E))
        n_rows.append(np.maximum(diag[:, DIAG.n_e_m3], 1.0))
        f_rows.append(flows & (E != 0.0))
        light.append(_illumination(ctx.env.circuit, ts, rs) if lwt else np.zeros((3, ts.size)))
    glow = np.array(light)  # (n_alt, 3, n_samples)
    return DailyProfiles(
        altitudes,
        np.array(e_rows),
        np.array(n_rows),
        np.array(f_rows),
        m.tether.conductor.conductivity_S_m,
        glow[:, 0],
        glow[:, 1],
        np.where(glow[:, 2] > 0, glow[:, 2], 1.0),
    )


@njit(cache=True)
def _illumination(circuit: TetherCircuit, ts: np.ndarray, rs: np.ndarray) -> np.ndarray:
    """(temperature [K], lit fraction, Sun distance [AU]) of the coating at each sample, as the
    force kernel sees them (:func:`baretether.mission.perturbations.coating_illumination`)."""
    out = np.empty((3, ts.size))
    for k in range(ts.size):
        out[0, k], out[1, k], out[2, k] = pt.coating_illumination(
            circuit, rs[k], ts[k], in_sunlight(rs[k], ts[k])
        )
    return out


class DesignAverages(NamedTuple):
    """The orbit- and day-averaged electrics of each (length, width, thickness) triple at each
    altitude node, (n_triples, n_alt) arrays filled by :func:`mean_power_factor`."""

    power_factor: np.ndarray
    """⟨E_m I_av⟩/(σA) [V²/m²]: the Lorentz drag's power per σA (paper eq. 9's ⟨E_m² i_av⟩)."""
    supply_power_W: np.ndarray
    """⟨P_ps⟩: the mean power drawn from a power supply [W]."""
    harvested_power_W: np.ndarray
    """⟨P_h⟩: the mean power a resistor or current limiter delivers [W]."""
    max_current_A: np.ndarray
    """The largest current anywhere on the tether over the samples [A]."""
    max_voltage_V: np.ndarray
    """The largest bias over the samples [V]."""

    @classmethod
    def empty(cls, n_triples: int, n_alt: int) -> DesignAverages:
        return cls(*(np.zeros((n_triples, n_alt)) for _ in range(5)))


@njit(cache=True, nogil=True, refcount=False)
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
    model: int,
    temperature_K: np.ndarray,
    lit_fraction: np.ndarray,
    sun_au: np.ndarray,
    power_factor: np.ndarray,
    supply_power_W: np.ndarray,
    harvested_power_W: np.ndarray,
    max_current_A: np.ndarray,
    max_voltage_V: np.ndarray,
) -> None:
    """Fill :class:`DesignAverages` (its fields, in order) for each (length, width, thickness)
    triple and altitude; ``model`` is the current model (OML, or LWT: then the coating's
    emission per length at each sample from its temperature and lit fraction, for the
    triple's width, physics.emission).

    For the bare tape with no circuit element ⟨E_m I_av⟩/(σA) is ⟨E_m² i_av⟩ of the paper's
    eq. 9 (the width drops out: i_av depends on L/L*, L* on h); with a circuit element it does
    not (the element's resistance or power set against the tape's, R_t = L/(σwh)), so each
    triple has its own tape. The current comes from the one current kernel, with the mission's
    circuit (OML model, h = the thickness as in the paper, the conductive length split as the
    mission's); the means are over all samples (zero where no current flows). Without the
    interpreter lock: :func:`design_averages` runs slices of the triples on every core.
    """
    n_alt, n_s = E.shape
    for p in range(lengths.size):
        L, w, h, perimeter = lengths[p], widths[p], thicknesses[p], perimeters[p]
        base = circuit.tape
        bare = L - base.insulated_length_m
        if bare <= 0.0:  # no bare tape collects: its rows stay zero
            continue
        area = w * h
        tape = with_tape(
            circuit,
            model,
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
            acc = supply = harvested = peak_i = peak_v = 0.0
            for j in range(n_s):
                if not flows[a, j]:
                    continue
                e = E[a, j]
                emission = 0.0
                if model == MODEL_LWT:
                    emission = emission_per_length(
                        tape.coating, w, perimeter, temperature_K[a, j], lit_fraction[a, j],
                        sun_au[a, j],
                    )  # fmt: skip
                state = tether_current_kernel(e, n_e[a, j], 0.0, tape, tables, emitter_on, emission)
                acc += e * state.current_A / sigma_A
                supply += state.supply_power_W
                harvested += state.harvested_power_W
                peak_i = max(peak_i, state.max_current_A)
                peak_v = max(peak_v, state.max_bias_V)
            power_factor[p, a] = acc / n_s
            supply_power_W[p, a] = supply / n_s
            harvested_power_W[p, a] = harvested / n_s
            max_current_A[p, a] = peak_i
            max_voltage_V[p, a] = peak_v


def design_averages(
    prof: DailyProfiles,
    lengths_m: np.ndarray,
    widths_m: np.ndarray,
    thicknesses_m: np.ndarray,
    perimeters_m: np.ndarray,
    circuit: TetherCircuit,
    emitter_on: float,
    model: int = MODEL_OML,
) -> DesignAverages:
    """:func:`mean_power_factor` of the triples, its outputs allocated and named here."""
    out = DesignAverages.empty(lengths_m.size, prof.altitudes_m.size)
    tables = current_tables()

    def rows(part: slice) -> None:  # a slice of the triples, its rows of the outputs
        mean_power_factor(
            prof.E_m, prof.n_e, prof.flows, lengths_m[part], widths_m[part], thicknesses_m[part],
            perimeters_m[part], circuit, tables, emitter_on, model, prof.temperature_K,
            prof.lit_fraction, prof.sun_au, *(a[part] for a in out),
        )  # fmt: skip

    workers = max(1, min(os.cpu_count() or 1, lengths_m.size // 8))
    # a few slices per worker: the costs differ along the grid, so the pool balances them
    bounds = np.linspace(0, lengths_m.size, 4 * workers + 1 if workers > 1 else 2).astype(int)
    parts = [slice(a, b) for a, b in itertools.pairwise(bounds)]
    if workers == 1:
        rows(parts[0])
    else:  # the kernel holds no interpreter lock: threads run on every core
        with ThreadPoolExecutor(workers) as pool:
            list(pool.map(rows, parts))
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

    def chosen_rows(self) -> np.ndarray:
        """The table's rows at the optimum's design-grid point (every row without grids)."""
        mask = np.ones(self.table["Pi"].size, dtype=bool)
        for name, value in self.optimum.get("design_fields", {}).items():
            mask &= self.table[name] == value
        return mask


def grid_values(mission: Mission) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The lengths [km], widths [cm] and thicknesses [µm] of the analysis (manual §0.6.2.1)."""
    opt, t = mission.optimization, mission.tether
    values = {}
    for name, key in OPTIMIZATION_KEYS.items():
        grid = getattr(opt, key)
        fixed = getattr(t, key)
        values[name] = np.array(grid.values() if name in opt.parameters and grid else [fixed])
    return values["length"], values["width"], values["thickness"]


DESIGN_FIELDS: dict[str, str | None] = {
    "circuit.resistance_ohm": "resistor",
    "circuit.supply_power_W": "power-supply",
    "circuit.supply_voltage_V": "power-supply",
    "circuit.max_current_A": None,
    "circuit.emitter_duty_cycle": None,
    "tether.insulated_length_km": None,
    "tether.hollow_cathodes": None,
    "coating.work_function_eV": None,
    "coating.richardson_factor": None,
}
"""The design variables beyond the tape (``optimize --grid FIELD=START:STOP:STEP``) and the
circuit element each belongs to (None: any; the coating's need ``models.current = "lwt"``)."""

SUPPLY_FIELDS = ("circuit.supply_power_W", "circuit.supply_voltage_V")
INTEGER_FIELDS = ("tether.hollow_cathodes",)


@dataclass(frozen=True)
class DesignGrid:
    """One design variable beyond the tape and its values."""

    field: str
    values: tuple[float, ...]

    def override(self, value: float) -> str:
        """The ``--set`` override of one value (an integer field as an integer)."""
        return f"{self.field}={int(value) if self.field in INTEGER_FIELDS else value!r}"


def design_grid(spec: str, mission: Mission) -> DesignGrid:
    """``FIELD=START:STOP:STEP`` (the scans' form) as a :class:`DesignGrid`, checked against
    the mission: a design variable (:data:`DESIGN_FIELDS`) of the mission's circuit element.
    Raises ValueError in one line naming the grid, the value and what is allowed."""
    from baretether.studies.scan import parse_range

    name, values = parse_range(spec)
    if name in {f"tether.{key}" for key in OPTIMIZATION_KEYS.values()}:
        raise ValueError(f"{spec!r}: the tape's grids are [optimization]'s length_km, width_cm "
                         "and thickness_um (with optimization.parameters)")  # fmt: skip
    if name.startswith("coating.") and mission.models.current != "lwt":
        raise ValueError(f"{spec!r}: a coating's field needs models.current = 'lwt' (the "
                         f"mission's is {mission.models.current!r})")  # fmt: skip
    if name not in DESIGN_FIELDS:
        raise ValueError(f"{spec!r}: {name} is not a design variable; one of "
                         f"{', '.join(DESIGN_FIELDS)}")  # fmt: skip
    element = DESIGN_FIELDS[name]
    if element is not None and mission.circuit.element != element:
        raise ValueError(f"{spec!r}: {name} belongs to circuit.element = {element!r}; the "
                         f"mission's is {mission.circuit.element!r}")  # fmt: skip
    if name in SUPPLY_FIELDS:
        other = next(f for f in SUPPLY_FIELDS if f != name)
        if getattr(mission.circuit, other.split(".")[1]) is not None:
            raise ValueError(f"{spec!r}: the mission's supply is set by {other}; grid that, "
                             f"or give {name} in the mission instead")  # fmt: skip
    if name in INTEGER_FIELDS and any(v != int(v) for v in values):
        raise ValueError(f"{spec!r}: {name} takes whole numbers")
    grid = DesignGrid(name, tuple(values))

    for value in values:  # each value as the schema allows it (before anything is computed)
        try:
            with_overrides(mission, [grid.override(value)], source="--grid")
        except MissionError as exc:
            raise ValueError(f"{spec!r}: {exc}") from None
    return grid


def optimize(
    mission: Mission,
    context: MissionContext | None = None,
    risk: float | None = None,
    grids: Sequence[str | DesignGrid] = (),
    progress: Callable[[int, int], None] | None = None,
) -> DesignResult:
    """Evaluate Π, N_c, m_c/M_s, t_d, the system mass and the energies on the mission's tape
    grid, for every combination of the ``grids`` over circuit and tether fields
    (:func:`design_grid`); find the optimum (the combination whose Fig. 14 design has the
    smallest Π) and the Pareto front in (t_d, N_c, m_T/M_s). ``progress`` is called with
    (finished, total) combinations after each.

    Raises ValueError when the grid is impossible (:meth:`Mission.optimization_grid_problem`)
    or a design grid is refused.
    """

    m = mission
    problem = m.optimization_grid_problem()
    if problem:
        raise ValueError(problem)
    parsed = [g if isinstance(g, DesignGrid) else design_grid(g, m) for g in grids]
    ctx = context or MissionContext.build(m, window_days=2.0)
    notes = []
    if m.models.current not in ("oml", "lwt"):
        notes.append(
            f"the optimization uses the OML current (the mission's model is {m.models.current!r})"
        )
    target = risk if risk is not None else m.optimization.target_cut_probability
    lengths_km, widths_cm, thick_um = grid_values(m)
    profiles: dict[int, DailyProfiles] = {}
    cut_rates: dict[tuple[float, float], np.ndarray] = {}
    parts = []
    combos = list(itertools.product(*(g.values for g in parsed)))
    for done, combo in enumerate(combos, start=1):
        overrides = [g.override(v) for g, v in zip(parsed, combo, strict=True)]
        try:
            point = with_overrides(m, overrides, source="--grid")
        except MissionError as exc:
            raise ValueError(f"design grid {', '.join(overrides)}: {exc}") from None
        hc = point.tether.hollow_cathodes
        if hc not in profiles:
            profiles[hc] = daily_profiles(ctx, hc)
        table = design_table(point, ctx, profiles[hc], cut_rates)
        for g, v in zip(parsed, combo, strict=True):
            table[g.field] = np.full(table["Pi"].size, v)
        part = DesignResult(table, {}, profiles[hc], widths_cm, lengths_km, thick_um)
        part.optimum = _optimum(part, target, point)
        part.optimum["design_fields"] = dict(zip((g.field for g in parsed), combo, strict=True))
        parts.append(part)
        if progress is not None:
            progress(done, len(combos))
    best = min(parts, key=_design_pi)
    table_out = {k: np.concatenate([p.table[k] for p in parts]) for k in parts[0].table}
    table_out["pareto"] = pareto_front(table_out)
    result = DesignResult(
        table_out, best.optimum, best.profiles, widths_cm, lengths_km, thick_um, notes
    )
    if parsed:
        result.optimum["combinations"] = [
            dict(p.optimum["design_fields"], Pi=_design_pi(p), **{
                k: p.optimum.get(k) for k in ("length_km", "width_cm", "thickness_um",
                                              "deorbit_time_days", "cut_probability")})
            for p in parts
        ]  # fmt: skip
    return result


def _design_pi(part: DesignResult) -> float:
    """Π of a combination's Fig. 14 design (inf when it has none)."""
    o = part.optimum
    if o.get("status") != "found":
        return math.inf
    return float(o["cut_probability"] * o["conductive_mass_ratio"])


def design_table(
    m: Mission,
    ctx: MissionContext,
    prof: DailyProfiles,
    cut_rates: dict[tuple[float, float], np.ndarray] | None = None,
) -> dict[str, np.ndarray]:
    """One mission's rows: every tape of its grid with Π, N_c, m_c/M_s, t_d, Π·t, the
    energies drawn and harvested, the power system's and the whole tether system's mass
    (:func:`baretether.physics.masses.mass_budget` with the design's peak current and voltage
    and its time with current). ``cut_rates`` keeps the fatal-impact rate per metre and second
    at the altitude nodes for each (width, thickness) [m] across the calls of one grid (the
    design fields do not change the orbit or the flux)."""
    cut_rates = {} if cut_rates is None else cut_rates
    lengths_km, widths_cm, thick_um = grid_values(m)
    L = lengths_km * 1e3
    w = widths_cm * 1e-2
    h = thick_um * 1e-6
    sigma = m.tether.conductor.conductivity_S_m
    rho = m.tether.conductor.density_kg_m3
    circuit = tether_circuit_of(m)
    model = MODEL_LWT if m.models.current == "lwt" else MODEL_OML
    # the width drops out of the normalized current unless a circuit element sets a resistance,
    # a power or a cap against the tape's own, or a coating emits by its lit width
    # (mean_power_factor): then each width has its own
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
    order = [unique.index(x) for x in evaluated]
    power = averages.power_factor[order]
    # with the width free the current scales with it (A = w h at fixed h): I ∝ w/w_mission
    scale = np.array([w[j] / tape.width_m if width_free else 1.0 for _, j, _ in triples])
    supply = averages.supply_power_W[order] * scale[:, None]
    harvested = averages.harvested_power_W[order] * scale[:, None]
    i_peak = averages.max_current_A[order].max(axis=1) * scale
    v_peak = averages.max_voltage_V[order].max(axis=1)
    H = prof.altitudes_m
    r = EARTH_RADIUS_M + H
    year = decimal_year(ctx.t0)
    rows: dict[str, list[float]] = {k: [] for k in TABLE_COLUMNS}
    incl = m.orbit.inclination_rad
    laws = MassLaws(**m.masses.model_dump())
    t = m.tether
    for k_w, k_h in itertools.product(range(w.size), range(h.size)):
        tape_key = (float(w[k_w]), float(h[k_h]))
        if tape_key not in cut_rates:
            rates = np.array([tape_fatal_rate(ctx.flux, hh, incl, year, *tape_key) for hh in H])
            cut_rates[tape_key] = rates / SECONDS_PER_YEAR  # per metre per second
        n_dot_s = cut_rates[tape_key]
        for k_l in range(L.size):
            p = triples.index((k_l, k_w, k_h))
            with np.errstate(divide="ignore"):
                dt_dh = (
                    MU_EARTH_M3_S2
                    * m.satellite.mass_kg
                    / (2.0 * r**2 * L[k_l] * sigma * w[k_w] * h[k_h] * power[p])
                )  # seconds per metre of altitude
            t_d = float(altitude_integral(dt_dh, H))
            n_c = float(altitude_integral(L[k_l] * n_dot_s * dt_dh, H))
            conductive_kg = rho * L[k_l] * w[k_w] * h[k_h]
            ratio = conductive_kg / m.satellite.mass_kg
            with np.errstate(invalid="ignore"):
                on_time = float(altitude_integral(prof.f_tau * dt_dh, H))
                drawn = float(altitude_integral(supply[p] * dt_dh, H)) / 3.6e6
                gained = float(altitude_integral(harvested[p] * dt_dh, H)) / 3.6e6
            budget = mass_budget(
                satellite_kg=m.satellite.mass_kg,
                conductive_kg=conductive_kg,
                inert_kg=t.inert_density_kg_m3 * t.inert_length_ratio * L[k_l]
                * (t.inert_width_m if t.inert_width_cm is not None else w[k_w])
                * (t.inert_thickness_m if t.inert_thickness_um is not None else h[k_h]),
                insulation_kg=t.insulation_density_kg_m3 * 2.0 * t.insulation_thickness_um
                * 1e-6 * w[k_w] * t.insulated_length_m,
                hollow_cathodes=t.hollow_cathodes,
                current_on_time_s=on_time if t.hollow_cathodes > 0 and math.isfinite(on_time)
                else 0.0,
                max_current_A=float(i_peak[p]),
                max_voltage_V=float(v_peak[p]),
                bus_voltage_V=m.other_systems.bus_voltage_V,
                battery_charge_rate=m.other_systems.battery_charge_rate,
                laws=laws,
            )  # fmt: skip
            row = {
                "length_km": lengths_km[k_l],
                "width_cm": widths_cm[k_w],
                "thickness_um": thick_um[k_h],
                "L_over_h23": L[k_l] / h[k_h] ** (2.0 / 3.0),
                "s_cube_root": (L[k_l] ** 3 / h[k_h] ** 2) ** (1.0 / 3.0),
                "Pi": n_c * ratio,
                "cut_probability": n_c,
                "conductive_mass_ratio": ratio,
                "deorbit_time_days": t_d / SECONDS_PER_DAY,
                "mass_ratio_x_time": ratio * t_d / SECONDS_PER_DAY,
                "max_current_A": float(i_peak[p]),
                "max_voltage_V": float(v_peak[p]),
                "energy_drawn_kWh": drawn,
                "energy_harvested_kWh": gained,
                "power_system_mass_kg": budget.power_system,
                "tether_system_mass_kg": budget.total,
                "system_mass_ratio": budget.fraction,
            }
            for key, value in row.items():
                rows[key].append(value)
    return {k: np.array(v) for k, v in rows.items()}


TABLE_COLUMNS = (
    "length_km", "width_cm", "thickness_um", "L_over_h23", "s_cube_root", "Pi",
    "cut_probability", "conductive_mass_ratio", "deorbit_time_days", "mass_ratio_x_time",
    "max_current_A", "max_voltage_V", "energy_drawn_kWh", "energy_harvested_kWh",
    "power_system_mass_kg", "tether_system_mass_kg", "system_mass_ratio",
)  # fmt: skip
"""designs.csv's columns for each tape (then the design grids' fields, then ``pareto``)."""

PARETO_OBJECTIVES = ("deorbit_time_days", "cut_probability", "system_mass_ratio")
"""What a better design has less of: the deorbit time, the cut probability, the tether
system's mass over the satellite's."""


def pareto_front(table: dict[str, np.ndarray], objectives: Sequence[str] = PARETO_OBJECTIVES
                 ) -> np.ndarray:  # fmt: skip
    """True for the rows no other row dominates (another at most as large in every objective
    and smaller in one); rows with a non-finite objective are never on the front."""
    values = np.column_stack([table[k] for k in objectives])
    finite = np.flatnonzero(np.all(np.isfinite(values), axis=1))
    # in lexicographic order a row's dominators all come before it, and a row dominated by a
    # dominated row is dominated by a member of the front (transitivity): so each row is
    # checked against the front found so far only
    order = finite[np.lexsort(values[finite].T[::-1])]
    members = np.empty((order.size, values.shape[1]))
    n = 0
    front = np.zeros(values.shape[0], dtype=bool)
    for i in order:
        row = values[i]
        kept = members[:n]
        if not np.any(np.all(kept <= row, axis=1) & np.any(kept < row, axis=1)):
            members[n] = row
            n += 1
            front[i] = True
    return front


def _optimum(res: DesignResult, target: float, m: Mission) -> dict[str, Any]:
    """Optimal L/h^{2/3} (min of Π, log-averaged over widths) and the design meeting the risk;
    ``status`` says whether one was found (``"found"``) or not (``"failed"``, with ``error``)."""
    rho, mass_kg = m.tether.conductor.density_kg_m3, m.satellite.mass_kg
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
    for key in ("system_mass_ratio", "energy_drawn_kWh", "energy_harvested_kWh"):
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
                "conductive_mass_ratio",
                "system_mass_ratio",
                "energy_drawn_kWh",
                "energy_harvested_kWh",
            )
        }
    )
    return out
