"""Geomagnetic field models (baretether.environment.magnetic).

Sources: ppigrf 2.1 (Laundal; IGRF-14) as the reference for the IGRF synthesis; the closed forms of
the axial and eccentric dipoles (manual eqs. 30–38); the eccentric dipole's known offset of about
500–550 km towards the western Pacific (Fraser-Smith, Rev. Geophys. 25, 1987, and IGRF-based
updates); the physics-notes value at 45°N 10°E, 700 km, 2013-01-01 via ppigrf's geodetic call.
"""

from __future__ import annotations

import math
from datetime import UTC, datetime

import numpy as np
import ppigrf
import pytest

from baretether.constants import IGRF_REFERENCE_RADIUS_M
from baretether.environment.magnetic import (
    EXTRAPOLATION_S,
    IGRF,
    Dipole,
    EccentricDipole,
    beyond_coefficients,
    coefficients_at,
    igrf_coefficients,
    motional_field,
    synthesize,
)
from baretether.environment.time import seconds_since_j2000


def _spherical(B: np.ndarray, pos: np.ndarray) -> np.ndarray:
    """(B_r, B_θ, B_φ) from Earth-fixed Cartesian components."""
    x, y, z = pos.T
    r = np.linalg.norm(pos, axis=1)
    th = np.arccos(z / r)
    ph = np.arctan2(y, x)
    ur = pos / r[:, None]
    uth = np.stack([np.cos(th) * np.cos(ph), np.cos(th) * np.sin(ph), -np.sin(th)], axis=1)
    uph = np.stack([-np.sin(ph), np.cos(ph), np.zeros_like(ph)], axis=1)
    return np.stack([(B * u).sum(1) for u in (ur, uth, uph)], axis=1)


def test_igrf_against_ppigrf_random_points() -> None:
    """≥ 1000 random points, 300–2000 km, dates 1990–2030: within 0.1 nT of ppigrf."""
    rng = np.random.default_rng(42)
    model = IGRF()
    worst = 0.0
    for _ in range(50):
        date = datetime(int(rng.integers(1990, 2030)), int(rng.integers(1, 13)), 1)
        n = 21
        r_km = IGRF_REFERENCE_RADIUS_M / 1e3 + rng.uniform(300, 2000, n)
        colat = np.degrees(np.arccos(rng.uniform(-1, 1, n)))
        lon = rng.uniform(-180, 180, n)
        ref = np.squeeze(np.array(ppigrf.igrf_gc(r_km, colat, lon, date))).T  # (n, 3) nT
        th, ph = np.radians(colat), np.radians(lon)
        pos = (
            1e3
            * r_km[:, None]
            * np.stack([np.sin(th) * np.cos(ph), np.sin(th) * np.sin(ph), np.cos(th)], axis=1)
        )
        ours = _spherical(model.field_ecef(pos, seconds_since_j2000(date)), pos) * 1e9
        worst = max(worst, float(np.max(np.abs(ours - ref))))
    assert worst < 0.1, worst


def test_igrf_notes_reference_point() -> None:
    """45°N 10°E, 700 km geodetic, 2013-01-01 (physics-notes §6, from ppigrf's geodetic call):
    our field, rotated to north/east/down at ppigrf's geocentric point, has the same magnitude."""
    be, bn, bu = (
        float(np.squeeze(v)) for v in ppigrf.igrf(10.0, 45.0, 700.0, datetime(2013, 1, 1))
    )
    assert (bn, be, -bu) == pytest.approx((17026.77, 214.17, 29833.90), abs=0.01)
    # the same point in geocentric coordinates (WGS-84, ppigrf's geod2geoc)
    from ppigrf.ppigrf import geod2geoc

    gclat_colat, r_km, _, _ = geod2geoc(
        np.array([45.0]), np.array([700.0]), np.zeros(1), np.zeros(1)
    )
    th, ph = math.radians(float(gclat_colat[0])), math.radians(10.0)
    pos = (
        1e3
        * float(r_km[0])
        * np.array([[math.sin(th) * math.cos(ph), math.sin(th) * math.sin(ph), math.cos(th)]])
    )
    B = IGRF().field_ecef(pos, seconds_since_j2000(datetime(2013, 1, 1, tzinfo=UTC)))[0]
    assert np.linalg.norm(B) * 1e9 == pytest.approx(math.hypot(bn, be, bu), abs=0.05)


def test_secular_variation_continues_after_2030_then_the_field_is_held() -> None:
    """Issue 26, item 1 (environment.magnetic's rule): IGRF-14's 2025–2030 slope continues to
    2035; from 2035 on the field is that of 2035, in the coefficients and in the synthesis."""
    epochs, g, h = igrf_coefficients()
    t = seconds_since_j2000(datetime(2032, 1, 1, tzinfo=UTC))
    g_t, _ = coefficients_at(t, epochs, g, h)
    slope = (g[-1, 1, 0] - g[-2, 1, 0]) / (epochs[-1] - epochs[-2])
    assert g_t[1, 0] == pytest.approx(g[-1, 1, 0] + slope * (t - epochs[-1]))
    hold = epochs[-1] + EXTRAPOLATION_S
    g_hold, h_hold = coefficients_at(hold, epochs, g, h)
    assert g_hold[1, 0] == pytest.approx(g[-1, 1, 0] + slope * EXTRAPOLATION_S)
    for year in (2036, 2060, 2099):
        t_late = seconds_since_j2000(datetime(year, 1, 1, tzinfo=UTC))
        g_late, h_late = coefficients_at(t_late, epochs, g, h)
        assert np.array_equal(g_late, g_hold) and np.array_equal(h_late, h_hold)
    pos = np.array([[7.1e6, 0.3e6, 0.5e6]])
    late = seconds_since_j2000(datetime(2070, 1, 1, tzinfo=UTC))
    assert np.array_equal(IGRF().field_ecef(pos, late), IGRF().field_ecef(pos, hold))
    assert beyond_coefficients(epochs[-1] - 1e7, hold + 3.15576e7, epochs) == pytest.approx(
        (5.0, 1.0)
    )


def test_dipole_closed_form_and_igrf_low_degree() -> None:
    epoch = datetime(2013, 1, 1, tzinfo=UTC)
    d = Dipole(epoch)
    r = IGRF_REFERENCE_RADIUS_M + 700e3
    equator = d.field_ecef(np.array([[r, 0.0, 0.0]]), 0.0)[0]
    pole = d.field_ecef(np.array([[0.0, 0.0, r]]), 0.0)[0]
    scale = d.b_eq * (IGRF_REFERENCE_RADIUS_M / r) ** 3
    assert equator == pytest.approx([0.0, 0.0, scale])  # northward at the equator
    assert pole == pytest.approx([0.0, 0.0, -2.0 * scale])  # downward at the north pole
    # identical to IGRF truncated to its g₁⁰ term
    epochs, g, h = igrf_coefficients()
    g_t, h_t = coefficients_at(seconds_since_j2000(epoch), epochs, g, h)
    g1 = np.zeros_like(g_t)
    g1[1, 0] = g_t[1, 0]
    rng = np.random.default_rng(1)
    pts = rng.normal(size=(20, 3))
    pts *= (r / np.linalg.norm(pts, axis=1))[:, None]
    truncated = np.array([synthesize(*p, g1, np.zeros_like(h_t), 1) for p in pts])
    assert np.allclose(d.field_ecef(pts, 0.0), truncated, rtol=1e-12, atol=1e-15)


def test_eccentric_dipole() -> None:
    epoch = datetime(2013, 1, 1, tzinfo=UTC)
    ed = EccentricDipole(epoch)
    b0, u_m, offset = ed.parameters()
    dist = np.linalg.norm(offset)
    lat = math.degrees(math.asin(offset[2] / dist))
    lon = math.degrees(math.atan2(offset[1], offset[0]))
    assert 450e3 < dist < 650e3 and 10.0 < lat < 35.0 and 120.0 < lon < 160.0
    # with zero offset it is the tilted centred dipole, i.e. IGRF's degree-1 field
    epochs, g, h = igrf_coefficients()
    g_t, h_t = coefficients_at(seconds_since_j2000(epoch), epochs, g, h)
    g1, h1 = np.zeros_like(g_t), np.zeros_like(h_t)
    g1[1, :2], h1[1, 1] = g_t[1, :2], h_t[1, 1]
    from baretether.environment.magnetic import _dipole

    rng = np.random.default_rng(2)
    pts = rng.normal(size=(50, 3))
    pts *= ((IGRF_REFERENCE_RADIUS_M + 800e3) / np.linalg.norm(pts, axis=1))[:, None]
    tilted = _dipole(pts, u_m, np.zeros(3), b0)
    degree1 = np.array([synthesize(*p, g1, h1, 1) for p in pts])
    assert np.allclose(tilted, degree1, rtol=1e-12, atol=1e-15)
    # and it approximates IGRF up to degree 2 better than the centred dipole does
    deg2 = np.array([synthesize(*p, g_t, h_t, 2) for p in pts])
    err_ecc = np.linalg.norm(ed.field_ecef(pts, 0.0) - deg2, axis=1).mean()
    err_tilted = np.linalg.norm(tilted - deg2, axis=1).mean()
    assert err_ecc < 0.6 * err_tilted


def test_motional_field() -> None:
    """E_m = u_t·((v − ω×r) × B): eastward orbit, northward B, upward tether → E_m > 0."""
    r = np.array([7e6, 0.0, 0.0])
    v = np.array([0.0, 7.5e3, 0.0])
    b = np.array([0.0, 0.0, 2.5e-5])
    expected = (7.5e3 - 7.2921158e-5 * 7e6) * 2.5e-5
    assert motional_field(r, v, b, True) == pytest.approx(expected)
    assert motional_field(r, v, b, False) == pytest.approx(-expected)
