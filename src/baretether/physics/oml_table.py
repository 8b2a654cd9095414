"""Fast path for propagation: the bare-tether solution from cached tables, in numba.

The exact solver (:mod:`baretether.physics.oml`) costs ~20 µs a point; a propagation needs the
current at every force evaluation. The anodic segment depends on one number only, c = 1 − i_B,
so the fast path tabulates three smooth functions of v = c^{1/3} ∈ [0, 1]:

    G(v) = ξ_B / φ_A,   H(v) = ∫₀^{ξ_B} i dξ / (φ_A q),   K(v) = ∫₀^{ξ_B} ξ i dξ / (ξ_B Q),

Q = ∫₀^{ξ_B} i dξ,

with q = φ_A^{3/2} = 1 − c². All three are analytic on [0, 1]: near saturation ξ_B has the
expansion 4φ_A^{1/4} − C c^{1/3} + O(c), regular in v; near zero current they are analytic in
q = 1 − v⁶ (G → 1, H → 3/10, K → 9/14). A look-up solves the scalar equation

    h(v) = φ_A(v) G(v) + φ_C / v³ − ξ_L = 0

by bracketed Newton iterations (:func:`_solve_root`), started from a 2-D table of the root over
(ln ξ_L, (φ_C/ξ_L)^{1/3}), and then assembles i_av, i_B, φ_A, ξ_B, f_e in closed form. All
interpolation is cubic Lagrange on uniform grids. Outside ξ_L ∈ [1e-4, 1e4]: below, the
short-tether self-similarity (i ∝ ξ_L^{3/2}, φ ∝ ξ_L at fixed φ_C/ξ_L); above, the root is still
solved exactly, only its starting guess is clamped.

The tables are built once (~2 s) and cached on disk (:mod:`baretether.cache`). The measured
error against the exact solver is printed by ``benchmarks/bench_oml.py`` and bounded in
``tests/physics/test_oml_table.py``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache

import numpy as np

from baretether.cache import cached_arrays
from baretether.jit import njit
from baretether.numerics import roots
from baretether.physics.oml import (
    SATURATION_LENGTH,
    all_anodic_end_bias,
    all_anodic_profile,
    anodic_integrals,
    cathodic_integrals,
    solve_c,
)

TABLE_VERSION = "oml-table-3"
NEWTON_STOP = 1e-6
"""Newton stops after a step smaller than this fraction of min(x, 1 − x). Convergence is
quadratic, so 1e-3 would already leave only ~4e-8 (and save 20 % of a look-up), but then the
current jumps by that much where the iteration count changes: the tight (1e-12) adaptive
integrations see a rough right-hand side (DROMO vs Cowell: 43 m after a day instead of 2 m)."""
N_V = 2049
X_MIN, X_MAX, N_X = math.log(1e-4), math.log(1e4), 185
Z_MIN, Z_MAX, N_Z = 0.0, 1.0, 257  # the guess table's second axis: y = (φ_C/ξ_L)^{1/3}

I_AV, I_B, PHI_A, XI_B, F_E = range(5)
"""Indices of the quantities in a look-up result."""

# Limits at v = 1 (zero current): G = 1, H = 3/10, K = 9/14 (short-tether profile
# i ∝ 1 − (1 − ξ/ξ_B)^{3/2}).
_LIMITS_AT_ZERO_CURRENT = (1.0, 0.3, 9.0 / 14.0)


@dataclass(frozen=True)
class OMLTable:
    """Cached tables: ``anodic[k, j]`` = (G, H, K)(v_j) on v ∈ [0, 1]; ``root[ix, iz]`` = v."""

    anodic: np.ndarray
    root: np.ndarray
    x0: float
    dx: float
    z0: float
    dz: float

    def lookup(
        self, length_ratio: float, hc_drop_ratio: float
    ) -> tuple[float, float, float, float, float]:
        """(i_av, i_B, φ_A, ξ_B, f_e) at one point (see :func:`lookup_oml`)."""
        return lookup_oml(
            self.anodic,
            self.root,
            self.x0,
            self.dx,
            self.z0,
            self.dz,
            float(length_ratio),
            float(hc_drop_ratio),
        )

    def kernel_args(self) -> tuple[np.ndarray, np.ndarray, float, float, float, float]:
        """The table arguments of :func:`lookup_oml`, for use inside other numba kernels."""
        return self.anodic, self.root, self.x0, self.dx, self.z0, self.dz


def build_anodic_table(n_v: int = N_V) -> np.ndarray:
    """(G, H, K) on a uniform grid of v = c^{1/3} ∈ [0, 1], from the exact quadrature."""
    out = np.empty((3, n_v))
    for j, v in enumerate(np.linspace(0.0, 1.0, n_v)):
        c = v**3
        i_B = 1.0 - c
        q = i_B * (2.0 - i_B)
        if q <= 0.0:
            out[:, j] = _LIMITS_AT_ZERO_CURRENT
            continue
        phi_A = q ** (2.0 / 3.0)
        xi_B, charge, moment = anodic_integrals(c, q, True)
        out[0, j] = xi_B / phi_A
        out[1, j] = charge / (phi_A * q)
        out[2, j] = moment / (xi_B * charge)
    return out


def build_root_table(n_x: int = N_X, n_z: int = N_Z) -> np.ndarray:
    """The root v = c^{1/3} over (ln ξ_L, y = (φ_C/ξ_L)^{1/3}): the look-up's starting guess.

    The cube root in y keeps v ≈ (φ_C/(ξ_L − 4))^{1/3} smooth near the saturated edge φ_C → 0.
    """
    out = np.empty((n_x, n_z))
    for ix, x in enumerate(np.linspace(X_MIN, X_MAX, n_x)):
        xi_L = math.exp(x)
        for iz, y in enumerate(np.linspace(Z_MIN, Z_MAX, n_z)):
            root = solve_c(xi_L, xi_L * y**3)
            out[ix, iz] = 1.0 if root is None else root[0] ** (1.0 / 3.0)
    return out


@cache
def oml_table() -> OMLTable:
    """The cached tables (built and stored on first use)."""
    inputs = {
        "version": TABLE_VERSION,
        "v": N_V,
        "x": [X_MIN, X_MAX, N_X],
        "z": [Z_MIN, Z_MAX, N_Z],
    }
    arrays = cached_arrays(
        "oml", inputs, lambda: {"anodic": build_anodic_table(), "root": build_root_table()}
    )
    return OMLTable(
        anodic=np.ascontiguousarray(arrays["anodic"]),
        root=np.ascontiguousarray(arrays["root"]),
        x0=X_MIN,
        dx=(X_MAX - X_MIN) / (N_X - 1),
        z0=Z_MIN,
        dz=(Z_MAX - Z_MIN) / (N_Z - 1),
    )


@njit(cache=True, refcount=False, inline="always")
def _stencil(t: float, n: int) -> tuple[int, float, float, float, float]:
    """First node and cubic Lagrange weights for fractional grid position t (clamped)."""
    i = min(max(int(math.floor(t)) - 1, 0), n - 4)
    s = t - (i + 1)
    w0 = -s * (s - 1.0) * (s - 2.0) / 6.0
    w1 = (s + 1.0) * (s - 1.0) * (s - 2.0) / 2.0
    w2 = -(s + 1.0) * s * (s - 2.0) / 2.0
    w3 = (s + 1.0) * s * (s - 1.0) / 6.0
    return i, w0, w1, w2, w3


@njit(cache=True, refcount=False, inline="always")
def _stencil_derivative(t: float, n: int) -> tuple[float, float, float, float]:
    """d/dt of the cubic Lagrange weights of :func:`_stencil`."""
    i = min(max(int(math.floor(t)) - 1, 0), n - 4)
    s = t - (i + 1)
    d0 = -(3.0 * s * s - 6.0 * s + 2.0) / 6.0
    d1 = (3.0 * s * s - 4.0 * s - 1.0) / 2.0
    d2 = -(3.0 * s * s - 2.0 * s - 2.0) / 2.0
    d3 = (3.0 * s * s - 1.0) / 6.0
    return d0, d1, d2, d3


@njit(cache=True, refcount=False, inline="always")
def _anodic_at(anodic: np.ndarray, k: int, v: float) -> float:
    n = anodic.shape[1]
    i, w0, w1, w2, w3 = _stencil(v * (n - 1), n)
    return w0 * anodic[k, i] + w1 * anodic[k, i + 1] + w2 * anodic[k, i + 2] + w3 * anodic[k, i + 3]


@njit(cache=True, refcount=False, inline="always")
def _length_and_slope(anodic: np.ndarray, v: float) -> tuple[float, float]:
    """ξ_B(v) = φ_A(v) G(v) and dξ_B/dv, v = c^{1/3}."""
    n = anodic.shape[1]
    t = v * (n - 1)
    i, w0, w1, w2, w3 = _stencil(t, n)
    d0, d1, d2, d3 = _stencil_derivative(t, n)
    a0, a1, a2, a3 = anodic[0, i], anodic[0, i + 1], anodic[0, i + 2], anodic[0, i + 3]
    g = w0 * a0 + w1 * a1 + w2 * a2 + w3 * a3
    dg = (d0 * a0 + d1 * a1 + d2 * a2 + d3 * a3) * (n - 1)
    v3 = v * v * v
    q = 1.0 - v3 * v3
    if q <= 0.0:
        return 0.0, -1e300
    cbrt_q = q ** (1.0 / 3.0)
    phi_A = cbrt_q * cbrt_q
    return phi_A * g, -4.0 * v3 * v * v / cbrt_q * g + phi_A * dg


@njit(cache=True, refcount=False)
def _solve_root(anodic: np.ndarray, v: float, xi_L: float, phi_C: float) -> float:
    """The root v of the bare-tether equation, by bracketed Newton iterations from ``v``.

    With φ_C > 0 the unknown is c = v³ and the residual g(c) = φ_C − c (ξ_L − ξ_B), nearly
    linear in c even at the saturation corner; with φ_C = 0 (ξ_L < 4) it is v and
    h(v) = ξ_B − ξ_L. Both residuals decrease monotonically on the bracket [0, 1].
    """
    if phi_C > 0.0:
        lo, hi, x = 0.0, 1.0, v * v * v
        for _ in range(100):
            cv = x ** (1.0 / 3.0)
            xi_B, dxi_dv = _length_and_slope(anodic, cv)
            res = phi_C - x * (xi_L - xi_B)
            if res == 0.0:
                break
            if res > 0.0:
                lo = x
            else:
                hi = x
            slope = -(xi_L - xi_B) + cv * dxi_dv / 3.0  # dg/dc, with c dξ_B/dc = (v/3) dξ_B/dv
            x_new = x - res / slope if slope < 0.0 else -1.0
            if not lo <= x_new <= hi:
                x_new = 0.5 * (lo + hi)
            done = abs(x_new - x) <= NEWTON_STOP * min(x, 1.0 - x) + 1e-300
            x = x_new
            if done:
                break
        return x ** (1.0 / 3.0)
    lo, hi, x = 0.0, 1.0, v
    for _ in range(100):
        xi_B, dxi_dv = _length_and_slope(anodic, x)
        res = xi_B - xi_L
        if res == 0.0:
            break
        if res > 0.0:
            lo = x
        else:
            hi = x
        x_new = x - res / dxi_dv if dxi_dv < 0.0 else -1.0
        if not lo <= x_new <= hi:
            x_new = 0.5 * (lo + hi)
        done = abs(x_new - x) <= NEWTON_STOP * min(x, 1.0 - x) + 1e-300
        x = x_new
        if done:
            break
    return x


@njit(cache=True, refcount=False, inline="always")
def _root_guess(
    root: np.ndarray, x0: float, dx: float, z0: float, dz: float, x: float, z: float
) -> float:
    n_x, n_z = root.shape
    xc = min(max(x, x0), x0 + dx * (n_x - 1))
    zc = min(max(z, z0), z0 + dz * (n_z - 1))
    ix, a0, a1, a2, a3 = _stencil((xc - x0) / dx, n_x)
    iz, b0, b1, b2, b3 = _stencil((zc - z0) / dz, n_z)
    acc = 0.0
    for p in range(4):
        ap = a0 if p == 0 else (a1 if p == 1 else (a2 if p == 2 else a3))
        r = ix + p
        acc += ap * (
            b0 * root[r, iz] + b1 * root[r, iz + 1] + b2 * root[r, iz + 2] + b3 * root[r, iz + 3]
        )
    return min(max(acc, 0.0), 1.0)


@njit(cache=True, refcount=False)
def lookup_oml(
    anodic: np.ndarray,
    root: np.ndarray,
    x0: float,
    dx: float,
    z0: float,
    dz: float,
    xi_L: float,
    phi_C: float,
) -> tuple[float, float, float, float, float]:
    """(i_av, i_B, φ_A, ξ_B, f_e) for ξ_L = L/L* > 0 and φ_C = |ΔV_HC|/(E_m L*) ≥ 0.

    No current (zeros, f_e = 1/2) when φ_C ≥ ξ_L or an input is NaN. Never NaN for finite
    inputs. A negative φ_C (a supply above the emitter drop) is outside this table's problem:
    it raises ValueError; :func:`lookup_circuit` solves it.
    """
    if phi_C < 0.0:
        raise ValueError("lookup_oml: phi_C < 0 is lookup_circuit's domain")
    if not (phi_C < xi_L and xi_L > 0.0):
        return 0.0, 0.0, 0.0, 0.0, 0.5
    x_min = x0
    scale = 1.0
    if math.log(xi_L) < x_min:
        # short-tether self-similarity: solve at ξ_min with the same φ_C/ξ_L, then rescale
        scale = xi_L / math.exp(x_min)
        phi_C = phi_C / scale
        xi_L = xi_L / scale
    v = _classic_root(anodic, root, x0, dx, z0, dz, xi_L, phi_C)
    return _closed_form(anodic, v, xi_L, scale)


@njit(cache=True, refcount=False)
def _classic_root(
    anodic: np.ndarray,
    root: np.ndarray,
    x0: float,
    dx: float,
    z0: float,
    dz: float,
    xi_L: float,
    phi_C: float,
) -> float:
    """The root v = c^{1/3} of h(v) = φ_A G + φ_C/v³ − ξ_L for 0 ≤ φ_C < ξ_L, ln ξ_L ≥ x0:
    started from the 2-D root table, polished by :func:`_solve_root`."""
    if phi_C == 0.0 and xi_L >= SATURATION_LENGTH:
        return 0.0
    y = (phi_C / xi_L) ** (1.0 / 3.0)
    v = _root_guess(root, x0, dx, z0, dz, math.log(xi_L), y)
    return _solve_root(anodic, v, xi_L, phi_C)


@njit(cache=True, refcount=False)
def _closed_form(
    anodic: np.ndarray, v: float, xi_L: float, scale: float
) -> tuple[float, float, float, float, float]:
    """(i_av, i_B, φ_A, ξ_B, f_e) of the solution with root v = c^{1/3} (the cathodic segment
    at i = i_B closes the profile), rescaled by the short-tether self-similarity ``scale``."""
    c = v * v * v
    i_B = 1.0 - c
    q = i_B * (2.0 - i_B)
    if q <= 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.5
    phi_A = q ** (2.0 / 3.0)
    xi_B = phi_A * _anodic_at(anodic, 0, v)
    charge = phi_A * q * _anodic_at(anodic, 1, v)
    moment = xi_B * charge * _anodic_at(anodic, 2, v)
    total = charge + i_B * (xi_L - xi_B)
    moment += i_B * (xi_L - xi_B) * (xi_L + xi_B) / 2.0
    s15 = scale**1.5
    return (total / xi_L * s15, i_B * s15, phi_A * scale, xi_B * scale, moment / (xi_L * total))


# --- the bare segment in a circuit (physics-notes §8) -----------------------------------------
#
# Between the cathodic end C and the plasma lie the emitter (drop ΔV_em), the circuit element and
# the insulated segment. In normalized form the bias at C is a falling function of the end
# current i_C:
#
#   φ(ξ_L) = −φ_C(i_C),   φ_C(i) = φ_C0 + ρ i − p / i,
#   φ_C0 = (ΔV_em − V_ps − E_t L_i)/(E_t L*),  ρ = (R + R_i) σA / L*,  p = P_ps / (I* E_t L*),
#
# while the bare segment needs a rising one; their crossing is the solution. Where φ_C ≥ 0 the
# profile is the classic one (an anodic segment, then a cathodic one at i = i_B), and the root is
# one scalar equation in c = 1 − i_B on the table's ξ_B(c); where φ_C < 0 the whole segment
# collects (:func:`baretether.physics.oml.all_anodic_profile`, exact quadrature) and the root is
# found in i_C. A current cap i_max (a variable resistor) fixes i_C and takes up the difference
# of end bias.


@njit(cache=True, refcount=False)
def _circuit_drop(phi_C0: float, rho: float, power: float, i_C: float) -> float:
    """φ_C(i_C) = φ_C0 + ρ i_C − p/i_C (−inf at i_C = 0 with a power-limited supply)."""
    if power > 0.0:
        return -math.inf if i_C <= 0.0 else phi_C0 + rho * i_C - power / i_C
    return phi_C0 + rho * i_C


@njit(cache=True, refcount=False)
def _solve_circuit_c(
    anodic: np.ndarray, c_lo: float, xi_L: float, phi_C0: float, rho: float, power: float
) -> float:
    """The root v = c^{1/3} of g(c) = φ_C(1 − c) − c (ξ_L − ξ_B(c)) on [c_lo, 1] (g falls)."""
    lo, hi = c_lo, 1.0
    x = 0.5 * (lo + hi)
    for _ in range(200):
        cv = x ** (1.0 / 3.0)
        xi_B, dxi_dv = _length_and_slope(anodic, cv)
        i_B = 1.0 - x
        res = _circuit_drop(phi_C0, rho, power, i_B) - x * (xi_L - xi_B)
        if res == 0.0:
            break
        if res > 0.0:
            lo = x
        else:
            hi = x
        slope = -rho - (power / (i_B * i_B) if power > 0.0 else 0.0)
        slope += -(xi_L - xi_B) + cv * dxi_dv / 3.0
        x_new = x - res / slope if slope < 0.0 else -1.0
        if not lo <= x_new <= hi:
            x_new = 0.5 * (lo + hi)
        done = abs(x_new - x) <= NEWTON_STOP * min(x, 1.0 - x) + 1e-300
        x = x_new
        if done or hi - lo <= 1e-16 * hi:
            break
    return x ** (1.0 / 3.0)


@njit(cache=True, refcount=False)
def _all_anodic_residual(i_C: float, xi_L: float, phi_C0: float, rho: float, power: float) -> float:
    """Length of the all-anodic profile ending at i_C with the circuit's end bias, minus ξ_L."""
    return all_anodic_profile(i_C, -_circuit_drop(phi_C0, rho, power, i_C))[0] - xi_L


@njit(cache=True, refcount=False)
def _equilibrium_edge(phi_C0: float, rho: float, power: float) -> float:
    """The largest end current i_b > 1 that an all-anodic profile can reach with the circuit's
    end bias φ_L(i) = −φ_C(i): where (i − 1)² = φ_L^{3/2} (beyond, it would have to pass φ = 0
    with i > 1). At i_b the profile touches the equilibrium φ = 0, i = 1, on which a longer
    tether rests over a stretch. inf when φ_L(1) ≤ 0 (no end current above 1 is possible)."""
    top = -_circuit_drop(phi_C0, rho, power, 1.0)
    if top <= 0.0:
        return math.inf
    lo, hi = 1.0, 1.0 + top**0.75  # φ_L falls with i, so the crossing lies below this
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if mid <= lo or mid >= hi:
            break
        end = max(-_circuit_drop(phi_C0, rho, power, mid), 0.0)
        if (mid - 1.0) ** 2 <= end**1.5:
            lo = mid
        else:
            hi = mid
    return lo  # the reachable side


@njit(cache=True, refcount=False)
def _solve_all_anodic(i_lo: float, xi_L: float, phi_C0: float, rho: float, power: float) -> float:
    """The end current i_C > i_lo of the all-anodic solution: Illinois on [i_lo, i_hi], with
    i_hi the lesser of the end bias's zero and the equilibrium edge (where the length is finite
    and the residual continuous); the edge itself when even it is too short."""
    # the circuit's end bias reaches 0 where ρ i² + φ_C0 i − p = 0
    disc = math.sqrt(phi_C0 * phi_C0 + 4.0 * rho * power)
    if phi_C0 >= 0.0:
        i_z = 2.0 * power / (phi_C0 + disc) if phi_C0 + disc > 0.0 else math.inf
    else:
        i_z = (disc - phi_C0) / (2.0 * rho) if rho > 0.0 else math.inf
    i_b = _equilibrium_edge(phi_C0, rho, power)
    lo, hi = i_lo, min(i_z, i_b)
    f_lo = _all_anodic_residual(lo, xi_L, phi_C0, rho, power)
    if f_lo >= 0.0:
        return lo
    f_hi = _all_anodic_residual(hi, xi_L, phi_C0, rho, power)
    if hi == i_b and f_hi <= 0.0:
        return i_b  # resting on the equilibrium over the extra length
    side = 0
    for _ in range(300):
        x = roots.false_position(lo, hi, f_lo, f_hi)
        f = _all_anodic_residual(x, xi_L, phi_C0, rho, power)
        if f == 0.0:
            return x
        lo, hi, f_lo, f_hi, side = roots.illinois_keep(lo, hi, f_lo, f_hi, side, x, f, f < 0.0)
        if hi - lo <= 4e-16 * hi or abs(f) <= 1e-15 * xi_L:
            break
    return lo if f_lo == 0.0 or not math.isfinite(f_hi) else (hi if abs(f_hi) < abs(f_lo) else lo)


@njit(cache=True, refcount=False)
def _all_anodic_closed_form(
    i_C: float, phi_L: float, xi_L: float
) -> tuple[float, float, float, float, float]:
    """(i_av, i_C, φ_A, ξ_B = ξ_L, f_e) of the all-anodic profile ending at (i_C, φ_L)."""
    _, phi_integral, phi_A = all_anodic_profile(i_C, phi_L)
    charge = xi_L + phi_L - phi_A
    moment = 0.5 * xi_L * xi_L + xi_L * phi_L - phi_integral
    f_e = moment / (xi_L * charge) if charge > 0.0 else 0.5
    return charge / xi_L, i_C, phi_A, xi_L, f_e


@njit(cache=True, refcount=False)
def lookup_circuit(
    anodic: np.ndarray,
    root: np.ndarray,
    x0: float,
    dx: float,
    z0: float,
    dz: float,
    xi_L: float,
    phi_C0: float,
    rho: float,
    power: float,
    i_max: float,
) -> tuple[float, float, float, float, float, float, float]:
    """The bare segment in a circuit: (i_av, i_C, φ_A, ξ_B, f_e, φ_end, φ_cap).

    ``phi_C0``, ``rho``, ``power`` define the circuit's end bias (see above; φ_C0 may be
    negative, ρ ≥ 0, p ≥ 0), ``i_max`` caps i_C (inf for none). φ_end is the bias at C (< 0
    where a cathodic segment exists) and φ_cap ≥ 0 the drop taken by the variable resistor
    that enforces the cap. With ρ = p = 0, φ_C0 ≥ 0 and no cap this is :func:`lookup_oml`.
    Never NaN for finite inputs.
    """
    if not xi_L > 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0
    # a passive end (no power-set supply, φ_C ≥ 0): g(c) = φ_C0 + ρ(1 − c) − c (ξ_L − ξ_B(c)) is
    # the short-circuit residual φ_C − c (ξ_L' − ξ_B(c)) at ξ_L' = ξ_L + ρ, φ_C = φ_C0 + ρ (ξ_B(c)
    # does not depend on ξ_L): that problem's table-started root is this one's, and the φ_end = 0
    # solution i0 (the bracket's end otherwise) is not needed
    passive = power == 0.0 and phi_C0 >= 0.0 and xi_L + rho >= math.exp(x0)
    i0 = -1.0 if passive else lookup_oml(anodic, root, x0, dx, z0, dz, xi_L, 0.0)[1]
    if passive:
        if phi_C0 >= xi_L:
            return 0.0, 0.0, 0.0, 0.0, 0.5, -phi_C0, 0.0  # the EMF cannot beat the drop
        v = _classic_root(anodic, root, x0, dx, z0, dz, xi_L + rho, phi_C0 + rho)
        sol = _closed_form(anodic, v, xi_L, 1.0)
        i_C = sol[1]
        end = -_circuit_drop(phi_C0, rho, power, i_C)
    elif _circuit_drop(phi_C0, rho, power, i0) >= 0.0:
        if power == 0.0 and phi_C0 >= xi_L:
            return 0.0, 0.0, 0.0, 0.0, 0.5, -phi_C0, 0.0  # the EMF cannot beat the drop
        v = _solve_circuit_c(anodic, 1.0 - i0, xi_L, phi_C0, rho, power)
        sol = _closed_form(anodic, v, xi_L, 1.0)
        i_C = sol[1]
        end = -_circuit_drop(phi_C0, rho, power, i_C)
    else:
        i_C = _solve_all_anodic(i0, xi_L, phi_C0, rho, power)
        end = -_circuit_drop(phi_C0, rho, power, i_C)
        sol = _all_anodic_closed_form(i_C, max(end, 0.0), xi_L)
    if not i_C > i_max:
        return sol[0], sol[1], sol[2], sol[3], sol[4], end, 0.0
    # the variable resistor holds i_C = i_max: the end bias is whatever that current needs
    wanted = -_circuit_drop(phi_C0, rho, power, i_max)
    if i0 < 0.0:
        i0 = lookup_oml(anodic, root, x0, dx, z0, dz, xi_L, 0.0)[1]
    if i_max <= i0:
        c = 1.0 - i_max
        sol = _closed_form(anodic, c ** (1.0 / 3.0), xi_L, 1.0)
        end = -c * (xi_L - sol[3])
    else:
        end = all_anodic_end_bias(i_max, xi_L, max(wanted, 1e-3))
        sol = _all_anodic_closed_form(i_max, end, xi_L)
    return sol[0], i_max, sol[2], sol[3], sol[4], end, max(wanted - end, 0.0)


# --- an emitting cathodic segment: LWT coatings and ion collection (physics-notes §8) ----------
#
# Where the bias is negative the tape emits electrons (ε per unit ξ: a low-work-function coating)
# and collects ions (OML, δ√(−φ) with δ = (3/4)√(m_e/m_i)), so the current falls again:
#
#   dφ/dξ = i − 1,   di/dξ = −ε − δ √u,   u = −φ ≥ 0,
#
# with the first integral (1 − i)² = c² + 2ε u + (4/3) δ u^{3/2}, c = 1 − i_B at B (u = 0). The
# cathodic length is ∫₀^{u_C} du / √(c² + 2εu + (4/3)δu^{3/2}) (u = w⁴ removes the endpoint
# behaviour), u_C the end's depth. At C either the tape floats (i = 0) or a hollow cathode takes
# i_C at the drop u_C = φ_C0 + ρ i_C (it conducts only when the floating depth would exceed
# φ_C0). The root is one scalar equation in v = c^{1/3}: ξ_B(v) + ξ_cath(v) = ξ_L; when even
# c = 0 is too short the profile rests on the equilibrium φ = 0, i = 1 over a stretch.


@njit(cache=True, refcount=False)
def _depth_for(q: float, e2: float, d43: float) -> float:
    """u ≥ 0 with e2 u + d43 u^{3/2} = q (the floating end: i falls from i_B to 0): closed form
    with one term, else Newton on the cubic d43 s³ + e2 s² = q in s = √u (convex and rising for
    s > 0, so Newton from above converges monotonically)."""
    if q <= 0.0:
        return 0.0
    if d43 <= 0.0:
        return q / e2
    if e2 <= 0.0:
        return (q / d43) ** (2.0 / 3.0)
    s = min(math.sqrt(q / e2), (q / d43) ** (1.0 / 3.0))  # above the root: each term alone
    for _ in range(100):
        g = (d43 * s + e2) * s * s - q
        step = g / ((3.0 * d43 * s + 2.0 * e2) * s)
        s -= step
        if abs(step) <= 1e-15 * s:
            break
    return s * s


@njit(cache=True, refcount=False)
def _cathode_end(
    i_B: float, e2: float, d43: float, cathode: bool, phi_C0: float, rho: float
) -> tuple[float, float]:
    """(i_C, u_C) at the end C for the maximum current i_B: floating, or through the hollow
    cathode when (1 − i)² − (1 − i_B)² = e2 u + d43 u^{3/2} at u = φ_C0 + ρ i has a root i > 0
    (the left side written as (i_B − i)(2 − i_B − i), without cancellation)."""
    q = i_B * (2.0 - i_B)
    if cathode:
        u0 = phi_C0
        if e2 * u0 + d43 * u0**1.5 < q:  # the cathode conducts: h(i) = 0 on [0, i_B]
            # h(i) = (i_B − i)(2 − i_B − i) − e2 u − d43 u^{3/2} falls with i: safeguarded Newton
            lo, hi = 0.0, i_B
            i = 0.5 * i_B
            for _ in range(100):
                u = phi_C0 + rho * i
                h = (i_B - i) * (2.0 - i_B - i) - e2 * u - d43 * u**1.5
                if h > 0.0:
                    lo = i
                else:
                    hi = i
                slope = -2.0 * (1.0 - i) - rho * (e2 + 1.5 * d43 * math.sqrt(u))
                nxt = i - h / slope if slope < 0.0 else -1.0
                if not lo <= nxt <= hi:
                    nxt = 0.5 * (lo + hi)
                done = abs(nxt - i) <= 1e-15 * i_B or hi - lo <= 1e-15 * i_B
                i = nxt
                if done:
                    break
            return i, phi_C0 + rho * i
    return 0.0, _depth_for(q, e2, d43)


@njit(cache=True, refcount=False)
def _emitting_length(
    anodic: np.ndarray,
    i_B: float,
    e2: float,
    d43: float,
    cathode: bool,
    phi_C0: float,
    rho: float,
) -> float:
    """ξ_B + ξ_cath: the tether length the profile with maximum current i_B needs."""
    c = 1.0 - i_B
    q = i_B * (2.0 - i_B)
    if q <= 0.0:
        return 0.0
    phi_A = q ** (2.0 / 3.0)
    _, u_C = _cathode_end(i_B, e2, d43, cathode, phi_C0, rho)
    xi_c = cathodic_integrals(c, q, e2, d43, u_C)[0]
    return phi_A * _anodic_at(anodic, 0, c ** (1.0 / 3.0)) + xi_c


@njit(cache=True, refcount=False)
def lookup_emitting(
    anodic: np.ndarray,
    xi_L: float,
    eps: float,
    delta: float,
    cathode: bool,
    phi_C0: float,
    rho: float,
) -> tuple[float, float, float, float, float, float, float]:
    """The bare segment whose cathodic part emits (ε) and collects ions (δ), floating or with a
    hollow cathode at drop φ_C0 + ρ i_C ≥ 0: (i_av, i_C, φ_A, ξ_B, f_e, φ_end, i_B).

    i_C is the current into the hollow cathode (0 floating), i_B the maximum; 1 − i_C/i_B of the
    collected electrons leave through the coating and the ions. The root is found in ln i_B
    (Illinois), so small currents keep their relative precision. Never NaN for finite inputs.
    """
    e2, d43 = 2.0 * eps, 4.0 / 3.0 * delta
    if not xi_L > 0.0 or (e2 <= 0.0 and d43 <= 0.0 and not cathode):
        return 0.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0
    if cathode and e2 <= 0.0 and d43 <= 0.0 and phi_C0 >= xi_L:
        return 0.0, 0.0, 0.0, 0.0, 0.5, -phi_C0, 0.0  # the EMF cannot beat the drop
    # F(i_B) = length needed − ξ_L rises with i_B, to F(1) at saturation
    if _emitting_length(anodic, 1.0, e2, d43, cathode, phi_C0, rho) <= xi_L:
        i_B = 1.0  # resting on φ = 0, i = 1 over the extra length
    else:
        hi, f_hi = 0.0, _emitting_length(anodic, 1.0, e2, d43, cathode, phi_C0, rho) - xi_L
        lo = math.log(0.5)
        f_lo = _emitting_length(anodic, 0.5, e2, d43, cathode, phi_C0, rho) - xi_L
        while f_lo > 0.0 and lo > -690.0:
            hi, f_hi = lo, f_lo
            lo -= 7.0
            f_lo = _emitting_length(anodic, math.exp(lo), e2, d43, cathode, phi_C0, rho) - xi_L
        if f_lo > 0.0:
            return 0.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0
        side = 0
        x = lo
        for _ in range(200):
            x = roots.false_position(lo, hi, f_lo, f_hi)
            f = _emitting_length(anodic, math.exp(x), e2, d43, cathode, phi_C0, rho) - xi_L
            if f == 0.0:
                break
            lo, hi, f_lo, f_hi, side = roots.illinois_keep(lo, hi, f_lo, f_hi, side, x, f, f < 0.0)
            if hi - lo <= 1e-15 or abs(f) <= 1e-15 * xi_L:
                break
        i_B = math.exp(x)
    c = 1.0 - i_B
    v = c ** (1.0 / 3.0)
    q = i_B * (2.0 - i_B)
    phi_A = q ** (2.0 / 3.0)
    xi_B = phi_A * _anodic_at(anodic, 0, v)
    charge_a = phi_A * q * _anodic_at(anodic, 1, v)
    moment_a = xi_B * charge_a * _anodic_at(anodic, 2, v)
    i_C, u_C = _cathode_end(i_B, e2, d43, cathode, phi_C0, rho)
    xi_c, depth, charge_c = cathodic_integrals(c, q, e2, d43, u_C)
    end = -u_C
    rest = max(xi_L - xi_B - xi_c, 0.0) if i_B == 1.0 else 0.0  # the stretch at i = 1
    charge = charge_a + rest + charge_c
    phi_integral = 0.5 * xi_B * xi_B - moment_a - depth  # ∫ φ dξ (anodic: ∫ ξ dφ by parts)
    moment = 0.5 * xi_L * xi_L + xi_L * end - phi_integral
    f_e = moment / (xi_L * charge) if charge > 0.0 else 0.5
    if not 0.0 <= f_e <= 1.0:
        f_e = 0.5  # the identity cancels for vanishing currents
    return charge / xi_L, i_C, phi_A, xi_B, f_e, end, i_B
