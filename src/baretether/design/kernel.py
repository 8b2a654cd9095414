"""The design kernel: the exact orbit-and-day average of the decay rate's current factor for each
tape geometry (numba; :mod:`baretether.design.optimize` gives the equations)."""

from __future__ import annotations

import itertools
import os
from concurrent.futures import ThreadPoolExecutor
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from baretether.jit import njit
from baretether.physics.current import (
    MODEL_LWT,
    MODEL_OML,
    CurrentTables,
    TapeInputs,
    TetherCircuit,
    current_tables,
    tether_current_kernel,
    with_tape,
)
from baretether.physics.emission import emission_per_length

if TYPE_CHECKING:
    from baretether.design.profiles import DailyProfiles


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
    anodic_length_m: np.ndarray
    """The mean anodic (electron-collecting) length over the samples with current [m]."""

    @classmethod
    def empty(cls, n_triples: int, n_alt: int) -> DesignAverages:
        return cls(*(np.zeros((n_triples, n_alt)) for _ in range(6)))


@njit(cache=True, nogil=True, refcount=False)
def mean_power_factor(
    E: np.ndarray,
    E_work: np.ndarray,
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
    anodic_length_m: np.ndarray,
) -> None:
    """Fill :class:`DesignAverages` (its fields, in order) for each (length, width, thickness)
    triple and altitude; ``model`` is the current model (OML, or LWT: then the coating's
    emission per length at each sample from its temperature and lit fraction, for the
    triple's width, physics.emission); the power is that of ``E_work`` (the inertial motional
    field, :class:`baretether.design.profiles.DailyProfiles`) times the current.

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
            acc = supply = harvested = peak_i = peak_v = anodic = 0.0
            flowing = 0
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
                acc += E_work[a, j] * state.current_A / sigma_A
                supply += state.supply_power_W
                harvested += state.harvested_power_W
                peak_i = max(peak_i, state.max_current_A)
                peak_v = max(peak_v, state.max_bias_V)
                if state.current_A != 0.0:
                    anodic += state.anodic_length_m
                    flowing += 1
            power_factor[p, a] = acc / n_s
            supply_power_W[p, a] = supply / n_s
            harvested_power_W[p, a] = harvested / n_s
            max_current_A[p, a] = peak_i
            max_voltage_V[p, a] = peak_v
            anodic_length_m[p, a] = anodic / flowing if flowing > 0 else 0.0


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
            prof.E_m, prof.E_work, prof.n_e, prof.flows, lengths_m[part], widths_m[part],
            thicknesses_m[part], perimeters_m[part], circuit, tables, emitter_on, model,
            prof.temperature_K, prof.lit_fraction, prof.sun_au, *(a[part] for a in out),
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
