"""The optimization module's daily-averaged profiles: the altitude nodes, their Simpson
integral, and the environment sampled at each node (:func:`daily_profiles`: on the first day,
BETsMA's, or across a deorbit window, :mod:`baretether.design.window`; the module doc of
:mod:`baretether.design.optimize` gives the equations)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from baretether.constants import DRAG_COEFFICIENT, EARTH_ROTATION_RAD_S, MU_EARTH_M3_S2
from baretether.environment.sun import in_sunlight
from baretether.jit import njit
from baretether.mission import perturbations as pt
from baretether.mission.context import MissionContext
from baretether.mission.diagnostics import DIAG, N_DIAG
from baretether.mission.sampling import orbit_day_samples, orbit_samples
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
    return np.sum(np.asarray(y) * altitude_weights(H), axis=-1)


def altitude_weights(H: np.ndarray) -> np.ndarray:
    """The weights of :func:`altitude_integral`: ∫ y dH = y · weights."""
    n = H.size
    weights = np.full(n, 2.0)
    weights[1::2] = 4.0
    weights[0] = weights[-1] = 1.0
    return weights * (H[-1] - H[0]) / (3.0 * (n - 1))


class DeorbitWindow(NamedTuple):
    """Where and when the design profiles are sampled (:mod:`baretether.design.window`)."""

    altitudes_m: np.ndarray
    """(n_alt,) the nodes, H_f to H₀ [m]."""
    times_s: np.ndarray
    """(n_alt, n_times) the sample times at each node [s since J2000] (PROFILE_ROTATION of
    them on the first day; a multiple of it in a deorbit window)."""
    raan_rad: np.ndarray
    """(n_alt, n_times) the ascending node Ω at each [rad]."""
    inclination_rad: np.ndarray
    """(n_alt, n_times) the inclination at each [rad]."""


@dataclass(frozen=True)
class DailyProfiles:
    """The daily-averaged environment against altitude (paper Fig. 4), with its raw samples."""

    altitudes_m: np.ndarray  # (n_alt,)
    E_m: np.ndarray  # (n_alt, n_samples) [V/m], positive where the current can flow
    E_work: np.ndarray
    """(n_alt, n_samples) [V/m] the field whose product with the current is the Lorentz drag's
    power per length: u·(v × B) with the inertial velocity, signed as E_m (E_m is in the
    corotating plasma's frame, u·(v_rel × B), and drives the current; the force's power on the
    orbit, I L (u × B)·v, takes the inertial v: for a retrograde orbit E_m exceeds it by
    ≈ ω_E r |cos i|/v, 7 % at 98°). BETsMA's first-day estimate uses E_m for both (paper eq. 9)."""
    n_e: np.ndarray  # (n_alt, n_samples) [m⁻³]
    flows: np.ndarray  # (n_alt, n_samples) bool
    conductivity_S_m: float
    temperature_K: np.ndarray  # (n_alt, n_samples) an LWT coating's temperature (else 0)
    lit_fraction: np.ndarray  # (n_alt, n_samples) (2/π) sin ψ of the Sun on the tape (else 0)
    sun_au: np.ndarray  # (n_alt, n_samples) the Sun's distance [AU] (else 1)
    times_s: np.ndarray  # (n_alt,) the mean time of each node's samples [s since J2000]
    drag_power_W_m2: np.ndarray
    """(n_alt,) ⟨½ρ C_D v_rel (v_rel·v)⟩: the air drag's mean power per m² of area [W/m²]
    (zero when the mission flies without drag): P_drag/M_s = this × A/M_s."""
    inclination_per_metre: np.ndarray
    """(n_alt,) di/dH [rad/m] of the mission's own tape: ⟨di/dt⟩/⟨da/dt⟩ over the samples
    (zero on the first day: BETsMA's plane is fixed)."""
    window: str = "first day"
    """Where the samples were taken: "first day" (BETsMA's) or "deorbit window"."""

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


def daily_profiles(
    ctx: MissionContext,
    hollow_cathodes: int | None = None,
    window: DeorbitWindow | None = None,
) -> DailyProfiles:
    """Sample E_m, n_e and the air drag over the orbit at every altitude node: across the
    mission's first day from H_f to the initial altitude (BETsMA's), or at the ``window``'s
    nodes and times (:class:`baretether.design.window.DeorbitWindow`: when the deorbit passes
    each node, the plane turned by its J2 drift); the current flows where the circuit lets it
    (:func:`baretether.physics.current.current_can_flow`, the kernel's rule;
    ``hollow_cathodes``, default the mission's)."""
    m = ctx.mission
    cathodes = m.tape.hollow_cathodes if hollow_cathodes is None else hollow_cathodes
    contactor = ctx.env.circuit.contactor._replace(hollow_cathodes=cathodes)
    circuit = ctx.env.circuit._replace(contactor=contactor)
    lwt = m.models.current == "lwt"
    if window is None:
        altitudes = altitude_nodes(m.orbit.final_altitude_m, m.orbit.initial_altitude_km * 1e3)
    else:
        altitudes = window.altitudes_m
    params = ctx.params._replace(j2=False)
    e_rows, n_rows, f_rows, light, times, drag, tilt = [], [], [], [], [], [], []
    work_rows = []
    sign = 1.0 if ctx.params.upward else -1.0
    for a, h in enumerate(altitudes):
        if window is None:
            ts, rs, vs = orbit_day_samples(ctx, ctx.t0, float(h))
        else:
            ts, rs, vs = orbit_samples(
                ctx, float(h), window.times_s[a], window.raan_rad[a], window.inclination_rad[a]
            )
        acc = np.empty((ts.size, 3))
        diag = np.empty((ts.size, N_DIAG))
        pt.evaluate_batch(ts, rs, vs, params, ctx.env, acc, diag)
        E = diag[:, DIAG.E_m_V_m]
        e_rows.append(np.abs(E))
        if window is None:
            work_rows.append(np.abs(E))
        else:
            b = diag[:, DIAG.B_x_nT : DIAG.B_z_nT + 1] * 1e-9
            u = sign * rs / np.linalg.norm(rs, axis=1)[:, None]
            work_rows.append(np.einsum("ij,ij->i", u, np.cross(vs, b)) * np.sign(E))
        n_rows.append(np.maximum(diag[:, DIAG.n_e_m3], 1.0))
        f_rows.append(currents_can_flow(np.ascontiguousarray(E), circuit))
        light.append(_illumination(ctx.env.circuit, ts, rs) if lwt else np.zeros((3, ts.size)))
        if window is None:  # BETsMA's estimate: the Lorentz drag alone, the flux of the start
            times.append(ctx.t0)
            drag.append(0.0)
            tilt.append(0.0)
        else:
            times.append(float(np.mean(ts)))
            drag.append(_drag_power(rs, vs, diag[:, DIAG.air_density_kg_m3]))
            tilt.append(_inclination_per_metre(rs, vs, acc))
    glow = np.array(light)  # (n_alt, 3, n_samples)
    return DailyProfiles(
        altitudes,
        np.array(e_rows),
        np.array(work_rows),
        np.array(n_rows),
        np.array(f_rows),
        m.tape.conductor.conductivity_S_m,
        glow[:, 0],
        glow[:, 1],
        np.where(glow[:, 2] > 0, glow[:, 2], 1.0),
        np.array(times),
        np.array(drag),
        np.array(tilt),
        "first day" if window is None else "deorbit window",
    )


def _inclination_per_metre(rs: np.ndarray, vs: np.ndarray, acc: np.ndarray) -> float:
    """⟨di/dt⟩/⟨da/dt⟩ [rad/m] of the accelerations on the circular samples (Gauss's equations:
    di/dt = r cos u f_n/h, da/dt = 2a² (f·v)/μ; u from the ascending node ẑ × ĥ). The ratio is
    nearly the same for every tape (both are means of the same current's force), so the
    mission's own tape gives it for all (:mod:`baretether.design.window`)."""
    h = np.cross(rs, vs)
    h_norm = np.linalg.norm(h, axis=1)
    w = h / h_norm[:, None]
    node = np.stack([-w[:, 1], w[:, 0], np.zeros(len(w))], axis=1)
    node /= np.maximum(np.linalg.norm(node, axis=1), 1e-300)[:, None]
    r = np.linalg.norm(rs, axis=1)
    cos_u = np.einsum("ij,ij->i", rs, node) / r
    di_dt = r * cos_u * np.einsum("ij,ij->i", acc, w) / h_norm
    da_dt = 2.0 * r**2 * np.einsum("ij,ij->i", acc, vs) / MU_EARTH_M3_S2
    mean_da = float(np.mean(da_dt))
    return float(np.mean(di_dt)) / mean_da if mean_da < 0.0 else 0.0


def _drag_power(rs: np.ndarray, vs: np.ndarray, rho: np.ndarray) -> float:
    """⟨½ρ C_D v_rel (v_rel·v)⟩ [W/m²] over the samples: the drag force of
    :func:`baretether.physics.forces.drag_acceleration` (air corotating with the Earth) times
    the orbital velocity, per unit A/M."""
    rel = vs.copy()
    rel[:, 0] += EARTH_ROTATION_RAD_S * rs[:, 1]
    rel[:, 1] -= EARTH_ROTATION_RAD_S * rs[:, 0]
    speed = np.linalg.norm(rel, axis=1)
    along = np.einsum("ij,ij->i", rel, vs)
    return float(np.mean(0.5 * rho * DRAG_COEFFICIENT * speed * along))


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
