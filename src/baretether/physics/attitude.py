"""The tether as a rigid rod: its mass geometry, the torques on it, its libration (numba, SI).

Physics-notes §9. The rod has unit direction u, from the satellite (s = 0, the cathodic end) to
the far end; point masses m_k at s_k (the satellite, the tip: deployer and ballast) and uniform
segments of linear density λ (the conductive tape on [0, L], the inert tape after it, manual
Fig. 1). Its centre of mass G and its moment of inertia about G, perpendicular to u:

    s_G = (Σ m_k s_k + ∫ λ s ds)/M,   I_G = Σ m_k (s_k − s_G)² + ∫ λ (s − s_G)² ds.

No spin about u: the angular velocity ω stays perpendicular to u (d(ω·u)/dt = τ·u/I_G + ω·(ω×u)
= 0, for torques of the form u × (·)). In the inertial frame

    du/dt = ω × u,   I_G dω/dt = τ_gg + τ_L,
    τ_gg = 3 μ I_G (u·r̂)(u × r̂)/r³   (gravity gradient on a rod, exact to second order in L/r),
    τ_L = M_I u × (u × B),   M_I = ∫ (s − s_G) I(s) ds   (the Lorentz torque of the current
    profile I(s), signed along u).

The libration angles are measured from the local vertical of the deployment (d = +1 upward,
−1 downward) in the orbit frame (r̂, t̂ = ĥ × r̂, ĥ): with w = d u,

    θ (in-plane) = atan2(w·t̂, w·r̂),   φ (out-of-plane) = asin(w·ĥ)

(Peláez, Lorenzini, López-Rebollal & Ruiz, J. Astronaut. Sci. 48, 2000). The libration energy is
the rod's Jacobi-type energy in the frame turning with the orbit (angular velocity
Ω = r × v/r²), from its value at rest on the vertical:

    E_lib = I_G [½ |(ω − Ω) × u|² + ½ Ω² (ĥ·u)² + (3/2)(μ/r³)(1 − (u·r̂)²)]  ≥ 0.

On a circular Kepler orbit (Ω² = μ/r³ = n², constant) E_lib − 2 I_G n² is the Jacobi integral
½[φ'² + (θ'² − 1) cos²φ − 3 cos²θ cos²φ] I_G n² of physics-notes §9, conserved without current;
at rest at an in-plane angle θ it is (3/2) I_G n² sin²θ; the horizontal, (3/2) I_G n².
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from baretether.constants import MU_EARTH_M3_S2
from baretether.jit import njit


class RodInertia(NamedTuple):
    """The rod's mass geometry: M [kg], s_G [m] from the satellite, I_G [kg m²]."""

    mass_kg: float
    centre_of_mass_m: float
    inertia_kg_m2: float


def rod_inertia(
    point_masses: Sequence[tuple[float, float]], segments: Sequence[tuple[float, float, float]]
) -> RodInertia:
    """The :class:`RodInertia` of point masses (mass [kg], position s [m]) and uniform segments
    (mass [kg], start [m], length [m]) along the rod (module doc: exact for uniform segments,
    a segment of mass m and length ℓ centred at c adds m (c − s_G)² + m ℓ²/12)."""
    items = [(m, s, 0.0) for m, s in point_masses] + [
        (m, a + 0.5 * ell, ell) for m, a, ell in segments
    ]
    mass = sum(m for m, _, _ in items)
    if not mass > 0.0:
        raise ValueError("rod_inertia: the rod has no mass")
    s_g = sum(m * c for m, c, _ in items) / mass
    inertia = sum(m * ((c - s_g) ** 2 + ell * ell / 12.0) for m, c, ell in items)
    return RodInertia(mass_kg=mass, centre_of_mass_m=s_g, inertia_kg_m2=inertia)


@njit(cache=True)
def orbit_frame(r: np.ndarray, v: np.ndarray):
    """(r̂, t̂, ĥ) as nine scalars and Ω = |r × v|/r² [rad/s], the orbit frame's rate."""
    rn = math.sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2])
    hx = r[1] * v[2] - r[2] * v[1]
    hy = r[2] * v[0] - r[0] * v[2]
    hz = r[0] * v[1] - r[1] * v[0]
    hn = math.sqrt(hx * hx + hy * hy + hz * hz)
    rx, ry, rz = r[0] / rn, r[1] / rn, r[2] / rn
    hx, hy, hz = hx / hn, hy / hn, hz / hn
    tx, ty, tz = hy * rz - hz * ry, hz * rx - hx * rz, hx * ry - hy * rx
    return rx, ry, rz, tx, ty, tz, hx, hy, hz, hn / (rn * rn)


@njit(cache=True, refcount=False)
def angular_acceleration(
    r: np.ndarray, u: np.ndarray, b: np.ndarray, moment_A_m2: float, inertia_kg_m2: float
) -> tuple[float, float, float]:
    """dω/dt = (τ_gg + τ_L)/I_G [rad/s²] (module doc), GEI; B [T], M_I [A m²]."""
    rn = math.sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2])
    rx, ry, rz = r[0] / rn, r[1] / rn, r[2] / rn
    ux, uy, uz = u[0], u[1], u[2]
    k = 3.0 * MU_EARTH_M3_S2 / (rn * rn * rn) * (ux * rx + uy * ry + uz * rz)
    ax = k * (uy * rz - uz * ry)
    ay = k * (uz * rx - ux * rz)
    az = k * (ux * ry - uy * rx)
    if moment_A_m2 != 0.0:
        # u × (u × B) = u (u·B) − B
        ub = ux * b[0] + uy * b[1] + uz * b[2]
        q = moment_A_m2 / inertia_kg_m2
        ax += q * (ux * ub - b[0])
        ay += q * (uy * ub - b[1])
        az += q * (uz * ub - b[2])
    return ax, ay, az


@njit(cache=True)
def libration_angles(r: np.ndarray, v: np.ndarray, u: np.ndarray, sign: float):
    """(θ in-plane, φ out-of-plane) [rad] of the rod from the deployment's vertical (module
    doc); ``sign`` = d, +1 for a tether deployed upward, −1 downward."""
    rx, ry, rz, tx, ty, tz, hx, hy, hz, _ = orbit_frame(r, v)
    wr = sign * (u[0] * rx + u[1] * ry + u[2] * rz)
    wt = sign * (u[0] * tx + u[1] * ty + u[2] * tz)
    wh = sign * (u[0] * hx + u[1] * hy + u[2] * hz)
    return math.atan2(wt, wr), math.asin(min(1.0, max(-1.0, wh)))


@njit(cache=True)
def libration_energy(
    r: np.ndarray, v: np.ndarray, u: np.ndarray, w: np.ndarray, inertia_kg_m2: float
) -> float:
    """E_lib [J] (module doc): the rod's energy in the orbiting frame above rest on the
    vertical; ω = w [rad/s] in GEI."""
    rx, ry, rz, _, _, _, hx, hy, hz, omega = orbit_frame(r, v)
    rn = math.sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2])
    # relative angular velocity ω − Ω ĥ; its part across u gives the rod's relative speed
    wx, wy, wz = w[0] - omega * hx, w[1] - omega * hy, w[2] - omega * hz
    cx = wy * u[2] - wz * u[1]
    cy = wz * u[0] - wx * u[2]
    cz = wx * u[1] - wy * u[0]
    uh = u[0] * hx + u[1] * hy + u[2] * hz
    ur = u[0] * rx + u[1] * ry + u[2] * rz
    n2 = MU_EARTH_M3_S2 / (rn * rn * rn)
    return inertia_kg_m2 * (
        0.5 * (cx * cx + cy * cy + cz * cz)
        + 0.5 * omega * omega * uh * uh
        + 1.5 * n2 * (1.0 - ur * ur)
    )


@njit(cache=True)
def libration_many(
    r: np.ndarray, v: np.ndarray, u: np.ndarray, w: np.ndarray, inertia_kg_m2: float, sign: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """θ, φ [rad] and E_lib [J] at the rows of r, v, u, w (a history's saved states)."""
    n = r.shape[0]
    theta = np.empty(n)
    phi = np.empty(n)
    energy = np.empty(n)
    for k in range(n):
        theta[k], phi[k] = libration_angles(r[k], v[k], u[k], sign)
        energy[k] = libration_energy(r[k], v[k], u[k], w[k], inertia_kg_m2)
    return theta, phi, energy


def initial_attitude(
    r: np.ndarray,
    v: np.ndarray,
    sign: float,
    inplane_rad: float,
    outofplane_rad: float,
    inplane_rate: float,
    outofplane_rate: float,
) -> tuple[np.ndarray, np.ndarray]:
    """(u, ω [rad/s]) in GEI of a rod at angles (θ, φ) from the deployment's vertical with
    rates dθ/dM, dφ/dM in units of the mean motion n = √(μ/a³) (a from r, v by vis-viva).

    u = d[cos φ (cos θ r̂ + sin θ t̂) + sin φ ĥ]; du/dt = θ̇ ∂u/∂θ + φ̇ ∂u/∂φ + Ω × u;
    ω = u × du/dt (perpendicular to u)."""
    rx, ry, rz, tx, ty, tz, hx, hy, hz, omega = orbit_frame(
        np.asarray(r, float), np.asarray(v, float)
    )
    rh, th, hh = np.array([rx, ry, rz]), np.array([tx, ty, tz]), np.array([hx, hy, hz])
    a = 1.0 / (2.0 / np.linalg.norm(r) - float(np.dot(v, v)) / MU_EARTH_M3_S2)
    n = math.sqrt(MU_EARTH_M3_S2 / a**3)
    ct, st, cp, sp = (
        math.cos(inplane_rad),
        math.sin(inplane_rad),
        math.cos(outofplane_rad),
        math.sin(outofplane_rad),
    )
    u = sign * (cp * (ct * rh + st * th) + sp * hh)
    du_theta = sign * cp * (-st * rh + ct * th)
    du_phi = sign * (-sp * (ct * rh + st * th) + cp * hh)
    du = n * (inplane_rate * du_theta + outofplane_rate * du_phi) + omega * np.cross(hh, u)
    return u, np.cross(u, du)
