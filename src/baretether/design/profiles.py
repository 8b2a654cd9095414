"""The optimization module's daily-averaged profiles: the altitude nodes, their Simpson
integral, and the environment sampled at each node (:func:`daily_profiles`; the module doc of
:mod:`baretether.design.optimize` gives the equations)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from baretether.environment.sun import in_sunlight
from baretether.jit import njit
from baretether.mission import perturbations as pt
from baretether.mission.context import MissionContext
from baretether.mission.diagnostics import DIAG, N_DIAG
from baretether.mission.sampling import orbit_day_samples
from baretether.physics.current import (
    TetherCircuit,
    characteristic_length,
    currents_can_flow,
)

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
    current flows where the circuit lets it (:func:`baretether.physics.current.current_can_flow`,
    the kernel's rule; ``hollow_cathodes``, default the mission's)."""
    m = ctx.mission
    cathodes = m.tether.hollow_cathodes if hollow_cathodes is None else hollow_cathodes
    contactor = ctx.env.circuit.contactor._replace(hollow_cathodes=cathodes)
    circuit = ctx.env.circuit._replace(contactor=contactor)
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
        e_rows.append(np.abs(E))
        n_rows.append(np.maximum(diag[:, DIAG.n_e_m3], 1.0))
        f_rows.append(currents_can_flow(np.ascontiguousarray(E), circuit))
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
