"""Time and frames (baretether.environment.time).

Sources: Vallado, *Fundamentals of Astrodynamics and Applications* (4th ed.), Example 3-5:
GMST on 1992 August 20, 12:14 UT1 is 152.578787886°; the definition of J2000; round trips of the
manual's eqs. 1–3 and their inverse.
"""

from __future__ import annotations

import math
from datetime import UTC, datetime

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from baretether.constants import EARTH_RADIUS_M, MU_EARTH_M3_S2
from baretether.environment.time import (
    decimal_year,
    ecef_to_gei,
    elements_to_state,
    gei_to_ecef,
    geocentric,
    gmst_rad,
    julian_date,
    local_solar_time_h,
    seconds_since_j2000,
    state_to_elements,
)


def test_gmst_vallado_example_3_5() -> None:
    t = seconds_since_j2000(datetime(1992, 8, 20, 12, 14, tzinfo=UTC))
    assert math.degrees(gmst_rad(t)) == pytest.approx(152.578787886, abs=1e-6)


def test_j2000_and_julian_date() -> None:
    assert seconds_since_j2000(datetime(2000, 1, 1, 12, tzinfo=UTC)) == 0.0
    assert julian_date(0.0) == 2451545.0
    assert decimal_year(seconds_since_j2000(datetime(2013, 7, 2, 12, tzinfo=UTC))) == pytest.approx(
        2013.5, abs=1e-3
    )


def test_frame_rotation_round_trip_and_sidereal_rate() -> None:
    v = np.array([7000e3, -1200e3, 300e3])
    t = 4.2e8
    back = ecef_to_gei(gei_to_ecef(v, t), t)
    assert np.allclose(back, v, rtol=0, atol=1e-6)
    # after one sidereal day (86164.0905 s) the Earth-fixed frame is back where it was
    assert np.allclose(gei_to_ecef(v, t + 86164.0905), gei_to_ecef(v, t), atol=50.0)


def test_geocentric_and_local_time() -> None:
    r, lat, lon = geocentric(np.array([0.0, 7e6, 7e6]))
    assert r == pytest.approx(7e6 * math.sqrt(2)) and math.degrees(lat) == pytest.approx(45.0)
    assert math.degrees(lon) == pytest.approx(90.0)
    t = seconds_since_j2000(datetime(2013, 1, 1, 6, tzinfo=UTC))
    assert local_solar_time_h(t, math.radians(90.0)) == pytest.approx(12.0)


angles = st.floats(min_value=0.0, max_value=2 * math.pi * 0.999)


@settings(max_examples=200, deadline=None)
@given(
    alt=st.floats(200e3, 2000e3),
    e=st.floats(0.001, 0.3),
    i=st.floats(0.01, math.pi - 0.01),
    raan=angles,
    argp=angles,
    nu=angles,
)
def test_elements_round_trip(alt, e, i, raan, argp, nu) -> None:
    a = (EARTH_RADIUS_M + alt) / (1 - e)
    r, v = elements_to_state(a, e, i, raan, argp, nu)
    out = state_to_elements(r, v)
    assert out[0] == pytest.approx(a, rel=1e-9)
    assert out[1] == pytest.approx(e, rel=1e-7)
    for got, want in zip(out[2:], (i, raan, argp, nu), strict=True):
        assert math.remainder(got - want, 2 * math.pi) == pytest.approx(0.0, abs=1e-7)


def test_circular_and_equatorial_conventions() -> None:
    a = EARTH_RADIUS_M + 700e3
    r, v = elements_to_state(a, 0.0, math.radians(51.6), 1.0, 0.0, 0.7)
    _, e, _, raan, argp, nu = state_to_elements(r, v)
    assert e < 1e-11 and argp == 0.0 and nu == pytest.approx(0.7) and raan == pytest.approx(1.0)
    r, v = elements_to_state(a, 0.01, 0.0, 0.0, 0.4, 0.3)
    _, _, i, raan, argp, nu = state_to_elements(r, v)
    assert i == 0.0 and raan == 0.0 and argp == pytest.approx(0.4) and nu == pytest.approx(0.3)
    # vis-viva on the state of eq. 1
    assert np.linalg.norm(v) ** 2 == pytest.approx(
        MU_EARTH_M3_S2 * (2 / np.linalg.norm(r) - 1 / a), rel=1e-12
    )
