"""Tether current in physical units: scales, contactor logic and the four current models.

Scales (manual eqs. 43–44, physics-notes §2), for a tape of width w, thickness t, conductivity σ:

    A = w t,  p = 2(w + t),  h = 2A/p  (≈ t for a thin tape; the radius for a round wire)
    I* = σ |E_m| A,   Φ* = |E_m| L*,
    L* = [ (9π²/128) m_e σ² |E_m| h² / (e³ N₀² G²) ]^{1/3}

and ξ_L = L/L*, φ_C = |ΔV_HC|/(|E_m| L*). The average current is I_av = i_av I*, the maximum
current (at B) i_B I*, the maximum (anode) bias φ_A Φ*, the anodic length ξ_B L*.

Contactor (manual §0.6.2.1(e), Fig. 1): the tether axis u_t is fixed by the deployment (up for
prograde, down for retrograde) and E_m = u_t·((v − ω_E × r) × B). With one hollow cathode the
current flows only while E_m > 0; with two (one at each end) it flows either way, with |E_m|,
and the anodic end swaps. :attr:`TetherCurrent.direction` is +1 along u_t, −1 against, 0 none.

Models, selected by name as in BETsMA:

- ``short-circuit``: the upper bound i_av = 1 (ideal collection and contactor, no drop).
- ``oml``: the bare tape in the orbital-motion-limited regime, G = 1 (exact solver).
- ``beyond-oml``: OML with L* ∝ G^{-2/3}, G from Laframboise's cylinder results at the tape's
  equivalent radius w/4 in electron Debye lengths (see :mod:`baretether.physics.laframboise`).
- ``insulated``: an insulated tether with a spherical anode of radius R_a at the far end,
  collecting the Parker–Murphy current (Parker & Murphy, J. Geophys. Res. 72, 1967):
  I = (I_th/2)(1 + √(Φ/Φ₀)), Φ₀ = e B² R_a²/(8 m_e), I_th = 4πR_a² e n_e √(kT_e/2πm_e), with
  Boltzmann retardation I = (I_th/2) e^{eΦ/kT_e} for Φ < 0. The circuit closes through the tether
  resistance and the hollow cathode: E_m L = Φ + I L/(σA) + |ΔV_HC|. Default R_a = 0.8 m (the
  TSS-1R satellite, 1.6 m across).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit
from scipy.optimize import brentq

from baretether.constants import BOLTZMANN_J_K, ELECTRON_MASS_KG, ELEMENTARY_CHARGE_C
from baretether.physics.laframboise import oml_reduction_factor
from baretether.physics.oml import solve_bare_tether
from baretether.physics.oml_table import lookup_oml
from baretether.physics.plasma import (
    DEFAULT_ANODE_RADIUS_M,
    DEFAULT_ELECTRON_TEMPERATURE_K,
    electron_debye_length,
    electron_thermal_flux_current_density,
)

CURRENT_MODELS = ("short-circuit", "oml", "beyond-oml", "insulated")
_L_STAR_FACTOR = 9.0 * math.pi**2 / 128.0 * ELECTRON_MASS_KG / ELEMENTARY_CHARGE_C**3


@dataclass(frozen=True)
class Tape:
    """The conductive tape: length, width, thickness [m] and conductivity [S/m]."""

    length_m: float
    width_m: float
    thickness_m: float
    conductivity_S_m: float

    @property
    def area_m2(self) -> float:
        return self.width_m * self.thickness_m

    @property
    def perimeter_m(self) -> float:
        return 2.0 * (self.width_m + self.thickness_m)

    @property
    def h_eff_m(self) -> float:
        """h = 2A/p (manual eq. 44)."""
        return 2.0 * self.area_m2 / self.perimeter_m

    @property
    def equivalent_radius_m(self) -> float:
        """OML-equivalent cylinder radius of a thin tape, w/4 (Sanmartín & Estes 1999)."""
        return self.width_m / 4.0


@dataclass(frozen=True)
class Contactor:
    """Hollow cathodes (1 or 2) and their potential drop |ΔV_HC| [V]."""

    hollow_cathodes: int = 1
    hc_drop_V: float = 20.0


@dataclass(frozen=True)
class TetherCurrent:
    """Current and voltage of the tether at one point of the orbit (SI units)."""

    model: str
    direction: int
    I_av_A: float
    I_max_A: float
    V_max_V: float
    anodic_length_m: float
    f_e: float
    i_av: float
    L_star_m: float
    I_star_A: float
    oml_efficiency: float

    @property
    def signed_I_av_A(self) -> float:
        """Average current along the fixed tether axis u_t (the force is I_av L u_t × B)."""
        return self.direction * self.I_av_A


def characteristic_length(
    E_m: float, n_e: float, h_eff_m: float, conductivity_S_m: float, G: float = 1.0
) -> float:
    """L* [m] (manual eq. 44); infinite when n_e = 0 or G = 0 (no collection)."""
    if n_e <= 0.0 or G <= 0.0:
        return math.inf
    return (_L_STAR_FACTOR * conductivity_S_m**2 * abs(E_m) * h_eff_m**2 / (n_e**2 * G**2)) ** (
        1.0 / 3.0
    )


def tether_current(
    model: str,
    E_m: float,
    n_e: float,
    tape: Tape,
    contactor: Contactor = Contactor(),
    *,
    B_T: float | None = None,
    T_e_K: float = DEFAULT_ELECTRON_TEMPERATURE_K,
    anode_radius_m: float = DEFAULT_ANODE_RADIUS_M,
) -> TetherCurrent:
    """The tether current for motional field ``E_m`` [V/m] and electron density ``n_e`` [m⁻³].

    ``B_T`` (field magnitude, tesla) is needed by ``insulated`` only; ``T_e_K`` by ``beyond-oml``
    and ``insulated``. Raises ValueError for an unknown model or non-physical inputs.
    """
    if model not in CURRENT_MODELS:
        raise ValueError(f"current model {model!r}: must be one of {', '.join(CURRENT_MODELS)}")
    for name, value in (("E_m", E_m), ("n_e", n_e), ("T_e_K", T_e_K)):
        if not math.isfinite(value):
            raise ValueError(f"{name} = {value!r}: must be finite")
    if n_e < 0.0 or T_e_K <= 0.0:
        raise ValueError(f"n_e = {n_e!r} must be ≥ 0 and T_e_K = {T_e_K!r} > 0")
    if contactor.hollow_cathodes not in (1, 2):
        raise ValueError(f"hollow_cathodes = {contactor.hollow_cathodes!r}: must be 1 or 2")

    direction = 1 if E_m > 0.0 else (-1 if E_m < 0.0 else 0)
    if direction < 0 and contactor.hollow_cathodes == 1:
        direction = 0  # the only cathode is at the wrong end
    E = abs(E_m)
    I_star = tape.conductivity_S_m * E * tape.area_m2
    G = 1.0
    if model == "beyond-oml" and n_e > 0.0:
        G = oml_reduction_factor(tape.equivalent_radius_m / electron_debye_length(n_e, T_e_K))
    L_star = characteristic_length(E, n_e, tape.h_eff_m, tape.conductivity_S_m, G)
    none = TetherCurrent(model, 0, 0.0, 0.0, 0.0, 0.0, 0.5, 0.0, L_star, I_star, G)
    if direction == 0 or E == 0.0:
        return none

    if model == "short-circuit":
        return TetherCurrent(
            model, direction, I_star, I_star, 0.0, tape.length_m, 0.5, 1.0, L_star, I_star, 1.0
        )
    if model == "insulated":
        if B_T is None or not (math.isfinite(B_T) and B_T > 0.0):
            raise ValueError(f"B_T = {B_T!r}: the insulated model needs the field magnitude > 0")
        if n_e == 0.0:
            return none
        current, bias = parker_murphy_circuit(
            E, n_e, tape, contactor.hc_drop_V, B_T, T_e_K, anode_radius_m
        )
        return TetherCurrent(
            model,
            direction,
            current,
            current,
            bias,
            0.0,
            0.5,
            current / I_star,
            L_star,
            I_star,
            1.0,
        )
    if not math.isfinite(L_star):
        return none
    sol = solve_bare_tether(tape.length_m / L_star, contactor.hc_drop_V / (E * L_star))
    if not sol.collecting:
        return none
    return TetherCurrent(
        model,
        direction,
        sol.i_av * I_star,
        sol.i_B * I_star,
        sol.phi_A * E * L_star,
        sol.xi_B * L_star,
        sol.f_e,
        sol.i_av,
        L_star,
        I_star,
        G,
    )


def parker_murphy_current(
    bias_V: float, n_e: float, B_T: float, T_e_K: float, radius_m: float
) -> float:
    """Parker–Murphy current [A] to a sphere of radius R at bias Φ (Boltzmann for Φ < 0)."""
    half_thermal = 2.0 * math.pi * radius_m**2 * electron_thermal_flux_current_density(n_e, T_e_K)
    if bias_V < 0.0:
        return half_thermal * math.exp(ELEMENTARY_CHARGE_C * bias_V / (BOLTZMANN_J_K * T_e_K))
    phi_0 = ELEMENTARY_CHARGE_C * B_T**2 * radius_m**2 / (8.0 * ELECTRON_MASS_KG)
    return half_thermal * (1.0 + math.sqrt(bias_V / phi_0))


def parker_murphy_circuit(
    E_m: float, n_e: float, tape: Tape, hc_drop_V: float, B_T: float, T_e_K: float, radius_m: float
) -> tuple[float, float]:
    """(current [A], anode bias [V]) of the insulated tether: E_m L = Φ + I R + |ΔV_HC|."""
    half_thermal = 2.0 * math.pi * radius_m**2 * electron_thermal_flux_current_density(n_e, T_e_K)
    phi_0 = ELEMENTARY_CHARGE_C * B_T**2 * radius_m**2 / (8.0 * ELECTRON_MASS_KG)
    kT_e = BOLTZMANN_J_K * T_e_K / ELEMENTARY_CHARGE_C
    resistance = tape.length_m / (tape.conductivity_S_m * tape.area_m2)
    emf = E_m * tape.length_m - hc_drop_V

    def bias_for(current: float) -> float:  # inverse of parker_murphy_current
        ratio = current / half_thermal
        return phi_0 * (ratio - 1.0) ** 2 if ratio >= 1.0 else kT_e * math.log(ratio)

    def residual(log_current: float) -> float:
        current = math.exp(log_current)
        return emf - current * resistance - bias_for(current)

    hi = max(half_thermal, abs(emf) / resistance, 1e-30)
    while residual(math.log(hi)) > 0.0:
        hi *= 2.0
    lo = hi
    while residual(math.log(lo)) < 0.0:
        lo /= 1e3
        if lo < 1e-300:
            return 0.0, emf
    log_i = brentq(residual, math.log(lo), math.log(hi), xtol=1e-14, rtol=1e-14)
    current = math.exp(log_i)
    return current, bias_for(current)


@njit(cache=True)
def bare_current_kernel(
    E_m: float,
    n_e: float,
    length_m: float,
    h_eff_m: float,
    area_m2: float,
    conductivity_S_m: float,
    hc_drop_V: float,
    hollow_cathodes: int,
    G: float,
    anodic: np.ndarray,
    root: np.ndarray,
    x0: float,
    dx: float,
    z0: float,
    dz: float,
) -> tuple[float, float, float, float, float]:
    """Fast bare-tape current for propagation kernels, from the cached table.

    Returns (signed I_av along u_t [A], I_max [A], V_max [V], anodic length [m], f_e); the same
    contactor rule as :func:`tether_current`. The table arguments come from
    ``oml_table().kernel_args()``.
    """
    if n_e <= 0.0 or E_m == 0.0 or G <= 0.0 or (E_m < 0.0 and hollow_cathodes == 1):
        return 0.0, 0.0, 0.0, 0.0, 0.5
    E = abs(E_m)
    L_star = (_L_STAR_FACTOR * conductivity_S_m**2 * E * h_eff_m**2 / (n_e * n_e * G * G)) ** (
        1.0 / 3.0
    )
    i_av, i_B, phi_A, xi_B, f_e = lookup_oml(
        anodic, root, x0, dx, z0, dz, length_m / L_star, hc_drop_V / (E * L_star)
    )
    I_star = conductivity_S_m * E * area_m2
    sign = 1.0 if E_m > 0.0 else -1.0
    return sign * i_av * I_star, i_B * I_star, phi_A * E * L_star, xi_B * L_star, f_e
