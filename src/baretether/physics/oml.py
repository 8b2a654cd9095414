"""The normalized bare-tether current problem, solved exactly (manual §0.4.3, eqs. 41–51).

A bare tape of length L collects electrons on its anodic segment 0 < ξ < ξ_B (bias φ > 0) and
carries them to a hollow cathode at the other end C, which costs the potential drop φ_C. In the
normalized variables of the manual (ξ = x/L*, i = I/I*, φ = Φ/Φ*, eqs. 43–45):

    anodic segment:   dφ/dξ = i − 1,   di/dξ = (3/4) √φ,   i(0) = 0,  φ(ξ_B) = 0     (47–50)
    cathodic segment: i = i_B,          φ_C = (1 − i_B)(ξ_L − ξ_B)                     (51)

with ξ_L = L/L*. The anodic end A (ξ = 0) is the end opposite the contactor.

Exact solution (physics-notes §2; Sanmartín, Martínez-Sánchez & Ahedo, J. Propul. Power 9, 1993).
The first integral (1 − i)² = c² + φ^{3/2}, c ≡ 1 − i_B, gives φ_A^{3/2} = 1 − c² and

    ξ_B(c) = ∫₀^{φ_A} dφ / √(c² + φ^{3/2}),

so the whole problem is the scalar root ξ_B(c) + φ_C/c = ξ_L for c ∈ (0, 1] (no root when
φ_C ≥ ξ_L: the EMF cannot overcome the contactor drop and I = 0). With φ_C = 0 and ξ_L ≥ 4 the
current saturates (c = 0, ξ_B = 4, i = 1 on ξ > 4) and i_av = 1 − 1/ξ_L exactly.

Quadrature. With φ = φ_A u⁴ the integrand becomes 4φ_A u³/√(c² + φ_A^{3/2} u⁶), smooth except
for a layer at u ~ u_s = (c/φ_A^{3/4})^{1/3} when c is small. Panels [0, u_s], [u_s, 2u_s],
[2u_s, 4u_s] … [·, 1] each hold the nearest complex singularity (at |u| = u_s) well outside their
Bernstein ellipse, so 24-point Gauss–Legendre per panel reaches machine precision for every c.
The current integral uses i(φ) = (φ_A^{3/2} − φ^{3/2})/(1 + √(c² + φ^{3/2})), which has no
cancellation, so i_av keeps full relative precision even as ξ_L → 0 (i_av → 0.3 ξ_L^{3/2}).

Torque factor (physics-notes §2): f_e = ∫₀^{ξ_L} ξ i dξ / (ξ_L ∫₀^{ξ_L} i dξ), the normalized
position of the Lorentz-force centre measured from A; 1/2 for uniform current, 5/7 for short
tethers (i ∝ ξ^{3/2}). When no current flows, f_e takes its limit 1/2 as the current vanishes
(the profile tends to uniform); the caller should not use it then.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np

from baretether.jit import njit

_GL_X, _GL_W = np.polynomial.legendre.leggauss(24)
_GL_X = np.ascontiguousarray(_GL_X)
_GL_W = np.ascontiguousarray(_GL_W)
_U_MIN = 1e-16  # below this the layer's share of ξ_B is < 4e-16 · φ_A^{1/4}: negligible
SATURATION_LENGTH = 4.0
"""ξ_B of the saturated solution (c = 0): with φ_C = 0 the current reaches I* at ξ = 4."""


@njit(cache=True)
def _panel_edges(c: float, phi_A: float) -> np.ndarray:
    """Panel boundaries in u ∈ [0, 1]: 0, u_s, 2u_s, 4u_s, …, 1 (just [0, 1] when u_s ≥ 1/2)."""
    if c <= 0.0:
        return np.array([0.0, 1.0])
    u_s = (c / phi_A**0.75) ** (1.0 / 3.0)
    if u_s >= 0.5:
        return np.array([0.0, 1.0])
    u_s = max(u_s, _U_MIN)
    n = int(math.ceil(math.log2(1.0 / u_s)))
    edges = np.empty(n + 2)
    edges[0] = 0.0
    for k in range(n + 1):
        edges[k + 1] = min(u_s * 2.0**k, 1.0)
    edges[n + 1] = 1.0
    return edges


@njit(cache=True)
def _weight(u: float, c: float, q: float, phi_A: float) -> float:
    """dξ/du = 4 φ_A u³ / √(c² + q u⁶), q = φ_A^{3/2} (the anodic-segment length element)."""
    u3 = u * u * u
    return 4.0 * phi_A * u3 / math.sqrt(c * c + q * u3 * u3)


@njit(cache=True)
def _current(u: float, c: float, q: float) -> float:
    """i(φ) = (q − φ^{3/2}) / (1 + √(c² + φ^{3/2})) at φ = φ_A u⁴ (no cancellation)."""
    u6 = u**6
    return q * (1.0 - u6) / (1.0 + math.sqrt(c * c + q * u6))


@njit(cache=True)
def anodic_integrals(c: float, q: float, with_moment: bool) -> tuple[float, float, float]:
    """Integrals over the anodic segment for c = 1 − i_B and q = φ_A^{3/2} = 1 − c².

    Returns (ξ_B, ∫₀^{ξ_B} i dξ, ∫₀^{ξ_B} ξ i dξ); the last only when ``with_moment`` (else 0).
    ξ(u), the distance from A of the point φ = φ_A u⁴, is ∫_u^1 (dξ/du) du.
    """
    if q <= 0.0:
        return 0.0, 0.0, 0.0
    phi_A = q ** (2.0 / 3.0)
    edges = _panel_edges(c, phi_A)
    n_panels = edges.size - 1
    n = _GL_X.size
    panel_length = np.zeros(n_panels)
    xi_B = 0.0
    charge = 0.0
    for p in range(n_panels):
        a, b = edges[p], edges[p + 1]
        half, mid = 0.5 * (b - a), 0.5 * (b + a)
        s = 0.0
        for k in range(n):
            u = mid + half * _GL_X[k]
            w = _GL_W[k] * half * _weight(u, c, q, phi_A)
            s += w
            charge += w * _current(u, c, q)
        panel_length[p] = s
        xi_B += s
    moment = 0.0
    if with_moment:
        # length of the segment to the right of each panel: ξ at the panel's right edge
        right = np.zeros(n_panels)
        acc = 0.0
        for p in range(n_panels - 1, -1, -1):
            right[p] = acc
            acc += panel_length[p]
        for p in range(n_panels):
            a, b = edges[p], edges[p + 1]
            half, mid = 0.5 * (b - a), 0.5 * (b + a)
            for k in range(n):
                u = mid + half * _GL_X[k]
                # ξ(u) = ∫_u^b dξ + ξ(b): a second Gauss rule on [u, b]
                h2, m2 = 0.5 * (b - u), 0.5 * (b + u)
                xi = right[p]
                for j in range(n):
                    xi += _GL_W[j] * h2 * _weight(m2 + h2 * _GL_X[j], c, q, phi_A)
                moment += _GL_W[k] * half * _weight(u, c, q, phi_A) * _current(u, c, q) * xi
    return xi_B, charge, moment


@njit(cache=True)
def anodic_length(c: float, q: float) -> float:
    """ξ_B for c = 1 − i_B, q = 1 − c² (see :func:`anodic_integrals`)."""
    return anodic_integrals(c, q, False)[0]


@dataclass(frozen=True)
class BareTetherSolution:
    """Normalized solution of the bare-tether problem (manual eqs. 45–51).

    ``i_av`` average current over I*; ``i_B`` current at B (the maximum) over I*; ``phi_A`` anode
    bias over Φ* (the maximum bias); ``xi_B`` anodic length over L*; ``f_e`` torque factor from
    A; ``collecting`` False when φ_C ≥ ξ_L (no current). The profiles, when asked for, are arrays
    along ξ from A (0) to C (ξ_L).
    """

    length_ratio: float
    hc_drop_ratio: float
    i_av: float
    i_B: float
    phi_A: float
    xi_B: float
    f_e: float
    collecting: bool
    xi: np.ndarray | None = field(default=None, repr=False, compare=False)
    current: np.ndarray | None = field(default=None, repr=False, compare=False)
    bias: np.ndarray | None = field(default=None, repr=False, compare=False)

    @property
    def anodic_fraction(self) -> float:
        """L_AB / L = ξ_B / ξ_L (manual Fig. 7)."""
        return self.xi_B / self.length_ratio


LENGTH_RATIO_RANGE = (1e-20, 1e50)
"""The exact solver's domain in ξ_L = L/L*: far beyond any tether (L* is metres to tens of
kilometres), and inside it every quantity is finite; outside, ratios underflow (ξ_L ≲ 1e-100
divides by zero) or f_e loses all precision (ξ_L ≳ 1e154), so the solver refuses."""


def _check_inputs(length_ratio: float, hc_drop_ratio: float) -> tuple[float, float]:
    xi_L, phi_C = float(length_ratio), float(hc_drop_ratio)
    lo, hi = LENGTH_RATIO_RANGE
    if not (math.isfinite(xi_L) and lo <= xi_L <= hi):
        raise ValueError(
            f"length_ratio = {length_ratio!r}: must be a finite number in [{lo:g}, {hi:g}]"
        )
    if not (math.isfinite(phi_C) and phi_C >= 0.0):
        raise ValueError(
            f"hc_drop_ratio = {hc_drop_ratio!r}: must be a finite number ≥ 0 (a negative φ_C, "
            "a supply above the emitter drop, is physics.oml_table.lookup_circuit's)"
        )
    return xi_L, phi_C


def solve_c(xi_L: float, phi_C: float) -> tuple[float, float] | None:
    """The root (c, i_B) of ξ_B(c) + φ_C/c = ξ_L, with both c and i_B = 1 − c to full relative
    precision; None when no current flows (φ_C ≥ ξ_L)."""
    if phi_C >= xi_L:
        return None
    if phi_C == 0.0 and xi_L >= SATURATION_LENGTH:
        return 0.0, 1.0
    from scipy.optimize import brentq  # here, not at import: start-up time (issue 19)

    def residual(c: float, i_B: float) -> float:
        q = i_B * (2.0 - i_B)  # = 1 − c², without cancellation for small i_B
        return anodic_length(c, q) + (phi_C / c if phi_C > 0.0 else 0.0) - xi_L

    if residual(0.5, 0.5) > 0.0:
        # small current: unknown x = ln i_B, i_B ∈ (0, 1/2); residual < 0 as i_B → 0
        lo = 0.25
        while residual(1.0 - lo, lo) > 0.0:
            lo *= 1e-3
            if lo < 1e-300:
                return 1.0, 0.0
        x = brentq(
            lambda x: residual(1.0 - math.exp(x), math.exp(x)),
            math.log(lo),
            math.log(0.5),
            xtol=1e-300,
            rtol=1e-15,
            maxiter=200,
        )
        i_B = math.exp(x)
        return 1.0 - i_B, i_B
    # large current: unknown x = ln c, c ∈ (0, 1/2); residual > 0 as c → 0
    lo = max(phi_C / (2.0 * xi_L), 1e-300) if phi_C > 0.0 else 0.25
    while residual(lo, 1.0 - lo) <= 0.0:
        lo *= 1e-3
        if lo < 1e-300:
            return 0.0, 1.0
    x = brentq(
        lambda x: residual(math.exp(x), 1.0 - math.exp(x)),
        math.log(lo),
        math.log(0.5),
        xtol=1e-300,
        rtol=1e-15,
        maxiter=200,
    )
    c = math.exp(x)
    return c, 1.0 - c


def solve_bare_tether(
    length_ratio: float,
    hc_drop_ratio: float = 0.0,
    *,
    profiles: bool = False,
    n_points: int = 200,
) -> BareTetherSolution:
    """Solve the normalized bare-tether problem for ξ_L = L/L* and φ_C = |ΔV_HC|/(E_m L*).

    Exact to rounding: one scalar root (Brent, in log variables) and Gauss–Legendre quadrature on
    geometric panels. With ``profiles=True`` the solution also holds ξ, i(ξ) and φ(ξ) from A to C
    (``n_points`` points on the anodic segment, then the straight cathodic segment).
    """
    xi_L, phi_C = _check_inputs(length_ratio, hc_drop_ratio)
    root = solve_c(xi_L, phi_C)
    if root is None or root[1] == 0.0:
        sol = BareTetherSolution(xi_L, phi_C, 0.0, 0.0, 0.0, 0.0, 0.5, False)
        if profiles:
            xi = np.array([0.0, xi_L])
            bias = np.array([xi_L - phi_C if root is None else 0.0, -phi_C])
            sol = _with_profiles(sol, xi, np.zeros(2), bias)
        return sol
    c, i_B = root
    q = i_B * (2.0 - i_B)
    xi_B, charge, moment = anodic_integrals(c, q, True)
    phi_A = q ** (2.0 / 3.0)
    total = charge + i_B * (xi_L - xi_B)  # ∫₀^{ξ_L} i dξ
    moment += i_B * (xi_L - xi_B) * (xi_L + xi_B) / 2.0
    sol = BareTetherSolution(
        length_ratio=xi_L,
        hc_drop_ratio=phi_C,
        i_av=total / xi_L,
        i_B=i_B,
        phi_A=phi_A,
        xi_B=xi_B,
        f_e=moment / (xi_L * total),
        collecting=True,
    )
    if profiles:
        sol = _with_profiles(sol, *_profiles(c, q, xi_B, xi_L, i_B, phi_C, n_points))
    return sol


def _with_profiles(
    sol: BareTetherSolution, xi: np.ndarray, current: np.ndarray, bias: np.ndarray
) -> BareTetherSolution:
    return BareTetherSolution(**{**sol.__dict__, "xi": xi, "current": current, "bias": bias})


def _profiles(
    c: float, q: float, xi_B: float, xi_L: float, i_B: float, phi_C: float, n_points: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """i(ξ), φ(ξ) on the anodic segment from the exact ξ(φ), then the cathodic segment."""
    phi_A = q ** (2.0 / 3.0)
    u = np.linspace(1.0, 0.0, n_points)  # from A (φ = φ_A) to B (φ = 0)
    xi = np.array([_xi_of_u(float(uk), c, q, phi_A) for uk in u])
    phi = phi_A * u**4
    cur = np.array([_current(float(uk), c, q) for uk in u])
    if xi_L > xi_B:
        xi = np.append(xi, xi_L)
        cur = np.append(cur, i_B)
        phi = np.append(phi, -(1.0 - i_B) * (xi_L - xi_B) if phi_C > 0.0 else 0.0)
    return xi, cur, phi


def _xi_of_u(u: float, c: float, q: float, phi_A: float) -> float:
    """ξ(u) = ∫_u^1 dξ/du du: the distance from A of the point with φ = φ_A u⁴."""
    edges = _panel_edges(c, phi_A)
    total = 0.0
    for a, b in itertools.pairwise(edges):
        lo = max(a, u)
        if b <= lo:
            continue
        half, mid = 0.5 * (b - lo), 0.5 * (b + lo)
        nodes = mid + half * _GL_X
        total += half * float(np.sum(_GL_W * np.array([_weight(x, c, q, phi_A) for x in nodes])))
    return total


# --- the all-anodic tether: the bias stays positive up to the cathodic end (physics-notes §8) ---
#
# A power supply stronger than the emitter drop, or an insulated segment whose EMF exceeds it,
# leaves the cathodic end C at a positive bias φ_L = −φ_C > 0: the whole bare segment collects.
# The first integral still holds, (1 − i)² − φ^{3/2} = k = 1 − φ_A^{3/2}, so for an end current
# i_C and end bias φ_L, k = (1 − i_C)² − φ_L^{3/2} and the length is a quadrature in φ:
#
#   i_C ≤ 1:  i < 1 everywhere, φ falls from φ_A to φ_L,   ξ = ∫_{φ_L}^{φ_A} dφ / √(k + φ^{3/2});
#   i_C > 1:  i crosses 1 where φ is least, φ_m^{3/2} = −k, and
#             ξ = ∫_{φ_m}^{φ_A} dφ/√(φ^{3/2} − φ_m^{3/2}) + ∫_{φ_m}^{φ_L} (same integrand).
#
# With φ = φ₀ + w⁴ (φ₀ = φ_L or φ_m) every integrand is smooth in w, even where it is singular
# in φ; geometric panels in w from 0 keep the nearest complex singularity well outside each
# panel's Bernstein ellipse, as in :func:`anodic_integrals`. The same rule gives ∫ φ dξ, and
# ∫ i dξ = ξ_L + φ_L − φ_A,  ∫ ξ i dξ = ξ_L²/2 + ξ_L φ_L − ∫ φ dξ  (integrating dφ = (i − 1) dξ).
_W_FLOOR = 1e-16  # first panel never narrower than this fraction of the w range


@njit(cache=True)
def _branch_integrals(phi_0: float, s2: float, w_max: float, w_first: float) -> tuple[float, float]:
    """(∫ dφ/D, ∫ φ dφ/D) over φ ∈ [φ₀, φ₀ + w_max⁴], D = √(s² + φ^{3/2} − φ₀^{3/2})."""
    if not w_max > 0.0:
        return 0.0, 0.0
    d = min(max(w_first, _W_FLOOR * w_max), w_max)
    if not d > 0.0:  # w_first NaN or w_max denormal: one panel
        d = w_max
    n = _GL_X.size
    length = 0.0
    moment = 0.0
    a = 0.0
    b = d
    sq0 = math.sqrt(phi_0)
    while True:
        half, mid = 0.5 * (b - a), 0.5 * (b + a)
        for k in range(n):
            w = mid + half * _GL_X[k]
            x = w * w * w * w
            phi = phi_0 + x
            sq = math.sqrt(phi)
            # φ^{3/2} − φ₀^{3/2} = x (φ + √(φ φ₀) + φ₀)/(√φ + √φ₀), without cancellation
            denom = sq + sq0
            diff = x * (phi + sq * sq0 + phi_0) / denom if denom > 0.0 else 0.0
            f = _GL_W[k] * half * 4.0 * w * w * w / math.sqrt(s2 + diff)
            length += f
            moment += f * phi
        if b >= w_max:
            break
        a = b
        b = min(2.0 * b, w_max)
    return length, moment


@njit(cache=True)
def all_anodic_profile(i_C: float, phi_L: float) -> tuple[float, float, float]:
    """(ξ_L, ∫₀^{ξ_L} φ dξ, φ_A) of the bare segment that ends at C with current i_C > 0 and bias
    φ_L ≥ 0; ξ_L = inf when no such profile exists (i_C too large for φ_L)."""
    phi_L = max(phi_L, 0.0)  # rounding at the edge of the regime
    s = 1.0 - i_C
    q_L = phi_L**1.5
    q_A = 1.0 - s * s + q_L  # φ_A^{3/2} = 1 − k
    if q_A <= 0.0:
        return math.inf, 0.0, 0.0
    phi_A = q_A ** (2.0 / 3.0)
    if s >= 0.0:
        # the nearest singularities in w: φ = 0 (|w| = φ_L^{1/4}) and D = 0, at |w| ≈ s^{1/3}
        # (φ_L ≪ s^{4/3}) or (s²/√φ_L)^{1/4}
        w_first = phi_L**0.25
        if s > 0.0:
            w_first = min(w_first, s ** (1.0 / 3.0))
            if phi_L > 0.0:
                w_first = min(w_first, (s * s / math.sqrt(phi_L)) ** 0.25)
        xi, moment = _branch_integrals(phi_L, s * s, (phi_A - phi_L) ** 0.25, w_first)
        return xi, moment, phi_A
    q_m = q_L - s * s  # φ_m^{3/2}
    if q_m < 0.0:
        return math.inf, 0.0, 0.0
    phi_m = q_m ** (2.0 / 3.0)
    w_first = phi_m**0.25
    xa, ma = _branch_integrals(phi_m, 0.0, max(phi_A - phi_m, 0.0) ** 0.25, w_first)
    xl, ml = _branch_integrals(phi_m, 0.0, max(phi_L - phi_m, 0.0) ** 0.25, w_first)
    return xa + xl, ma + ml, phi_A


@njit(cache=True)
def all_anodic_end_bias(i_C: float, xi_L: float, phi_hi: float) -> float:
    """The end bias φ_L ∈ [0, φ_hi] at which a bare segment of length ξ_L carries i_C at C
    (the length falls as φ_L rises); bisection to rounding. −1 when even φ_L = 0 is too short."""
    lo, hi = 0.0, phi_hi
    if all_anodic_profile(i_C, lo)[0] < xi_L:
        return -1.0
    while all_anodic_profile(i_C, hi)[0] > xi_L:
        hi *= 2.0
        if hi > 1e300:
            return hi
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if mid <= lo or mid >= hi:
            break
        if all_anodic_profile(i_C, mid)[0] > xi_L:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


@njit(cache=True)
def cathodic_integrals(
    c: float, q: float, e2: float, d43: float, u_C: float
) -> tuple[float, float, float]:
    """(∫ du/D, ∫ u du/D, ∫ i du/D) over [0, u_C], D = √(c² + e2 u + d43 u^{3/2}) = 1 − i: the
    length, the depth integral and the charge of an emitting cathodic segment (see
    physics.oml_table.lookup_emitting), with u = w⁴ and geometric panels from the layer where c²
    meets the emission terms; i = (q − e2 u − d43 u^{3/2})/(1 + D), with q = 1 − c² given (as
    i_B (2 − i_B)), has no cancellation when the current is small."""
    w_max = u_C**0.25
    if not w_max > 0.0:
        return 0.0, 0.0, 0.0
    c2 = c * c
    if c2 <= 0.0 and e2 <= 0.0 and d43 <= 0.0:
        return math.inf, math.inf, math.inf
    w_first = w_max
    if c2 > 0.0:  # the layer where c² ~ the emission terms
        if e2 > 0.0:
            w_first = min(w_first, (c2 / e2) ** 0.25)
        if d43 > 0.0:
            w_first = min(w_first, (c2 / d43) ** (1.0 / 6.0))
    d = min(max(w_first, 1e-16 * w_max), w_max)
    n = _GL_X.size
    length = 0.0
    depth = 0.0
    charge = 0.0
    a, b = 0.0, d
    while True:
        half, mid = 0.5 * (b - a), 0.5 * (b + a)
        for k in range(n):
            w = mid + half * _GL_X[k]
            w2 = w * w
            u = w2 * w2
            g = e2 * u + d43 * u * w2
            D = math.sqrt(c2 + g)
            f = _GL_W[k] * half * 4.0 * w2 * w / D
            length += f
            depth += f * u
            charge += f * (q - g) / (1.0 + D)
        if b >= w_max:
            break
        a, b = b, min(2.0 * b, w_max)
    return length, depth, charge


# --- thrust: the supply drives the current against the motional field (active mode) ---------
#
# With the EMF opposing the current (physics-notes §8, active mode), the bias equation becomes
# dφ/dξ = i + 1 (normalized by |E_t|): the bias rises from A to C, where the supply holds it at
# φ_L = (V_ps − ΔV_em)/(|E_t| L*) > 0. The first integral is (1 + i)² − φ^{3/2} = 1 − φ_A^{3/2}.
# If Λ(φ_L) = ∫₀^{φ_L} dφ/√(1 + φ^{3/2}) ≤ ξ_L the part of the tape next to A is at a negative
# bias and collects nothing (i = 0, φ = φ_A + ξ, φ_A = Λ − ξ_L ≤ 0); otherwise the whole tape
# collects and φ_A > 0 solves ∫_{φ_A}^{φ_L} dφ/√(1 − φ_A^{3/2} + φ^{3/2}) = ξ_L. Then
# ∫ i dξ = φ_L − φ_A − ξ_L and ∫ ξ i dξ = ξ_L φ_L − ξ_L²/2 − ∫ φ dξ (integrating dφ = (i + 1) dξ).
# With φ = w² the integrands 2w/√(k + w³) and 2w³/√(k + w³) are smooth; geometric panels from
# the lower end keep the singularity at |w| = |k|^{1/3} outside each panel's ellipse.


@njit(cache=True)
def _thrust_integrals(w_lo: float, w_hi: float) -> tuple[float, float]:
    """(∫ dφ/D, ∫ φ dφ/D) over φ ∈ [w_lo², w_hi²] for the profile with anode bias φ_A = w_lo²
    (or the idle-stretch profile, w_lo = 0), D = √(1 + φ^{3/2} − φ_A^{3/2}) = 1 + i, written
    as 1 + (w − w_lo)(w² + w w_lo + w_lo²) so that it has no cancellation."""
    if not w_hi > w_lo:
        return 0.0, 0.0
    span = w_hi - w_lo
    # the nearest singularity: D = 0 at w_s³ = w_lo³ − 1 (real below w_lo when w_lo > 1)
    if w_lo > 1.0:
        w_s = (w_lo**3 - 1.0) ** (1.0 / 3.0)
        near = 1.0 / (w_lo * w_lo + w_lo * w_s + w_s * w_s)  # w_lo − w_s without cancellation
    else:
        near = 0.5
    d = min(max(near, 1e-16 * span), 0.5, span)
    n = _GL_X.size
    length = 0.0
    moment = 0.0
    a, b = w_lo, min(w_lo + d, w_hi)
    width = d
    while True:
        half, mid = 0.5 * (b - a), 0.5 * (b + a)
        for j in range(n):
            w = mid + half * _GL_X[j]
            x = w - w_lo
            f = _GL_W[j] * half * 2.0 * w / math.sqrt(1.0 + x * (w * w + w * w_lo + w_lo * w_lo))
            length += f
            moment += f * w * w
        if b >= w_hi:
            break
        width *= 2.0
        a, b = b, min(b + width, w_hi)
    return length, moment


@njit(cache=True)
def thrust_profile(xi_L: float, phi_L: float) -> tuple[float, float, float, float, float]:
    """(∫ i dξ, i_C, φ_A, collecting length, ∫ ξ i dξ) of the thrusting bare segment with end
    bias φ_L > 0 (see above); zeros when φ_L ≤ 0."""
    if not (phi_L > 0.0 and xi_L > 0.0):
        return 0.0, 0.0, 0.0, 0.0, 0.0
    top = math.sqrt(phi_L)
    lam, phi_int = _thrust_integrals(0.0, top)
    if lam <= xi_L:
        phi_A = lam - xi_L
        i_C = math.sqrt(1.0 + phi_L**1.5) - 1.0
        collecting = lam
        phi_int -= 0.5 * phi_A * phi_A  # the idle stretch, φ from φ_A to 0 with dξ = dφ
    else:
        lo, hi = 0.0, phi_L  # the length falls from Λ > ξ_L to 0 as φ_A rises
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            if mid <= lo or mid >= hi:
                break
            if _thrust_integrals(math.sqrt(mid), top)[0] > xi_L:
                lo = mid
            else:
                hi = mid
        phi_A = 0.5 * (lo + hi)
        w_a = math.sqrt(phi_A)
        phi_int = _thrust_integrals(w_a, top)[1]
        # 1 + i_C = √(1 + φ_L^{3/2} − φ_A^{3/2}), the difference without cancellation
        i_C = math.sqrt(1.0 + (top - w_a) * (phi_L + top * w_a + phi_A)) - 1.0
        collecting = xi_L
    charge = phi_L - phi_A - xi_L
    moment = xi_L * phi_L - 0.5 * xi_L * xi_L - phi_int
    return charge, i_C, phi_A, collecting, moment
