"""The Sun's direction and the Earth's cylindrical shadow (baretether.environment.sun).

Sources: USNO "Earth's Seasons and Apsides" dates for 2024 (March equinox 2024-03-20 03:06 UTC,
June solstice 2024-06-20 20:51 UTC, perihelion 2024-01-03 00:39 UTC at 0.983307 AU, JPL
Horizons); the obliquity 23.44° (IAU 2006 at 2024: 23.436°); the geometric eclipse fraction of a
circular orbit whose plane contains the Sun, arcsin(R_E/r)/π, for a cylindrical shadow.
"""

from __future__ import annotations

import math
from datetime import UTC, datetime

import numpy as np
import pytest

from baretether.constants import EARTH_RADIUS_M
from baretether.environment.sun import in_sunlight, sun_direction
from baretether.environment.time import seconds_since_j2000


def _declination_deg(when: datetime) -> float:
    sx, sy, sz, _ = sun_direction(seconds_since_j2000(when))
    return math.degrees(math.asin(sz / math.sqrt(sx * sx + sy * sy + sz * sz)))


def test_equinox_and_solstice() -> None:
    assert _declination_deg(datetime(2024, 3, 20, 3, 6, tzinfo=UTC)) == pytest.approx(0, abs=0.01)
    assert _declination_deg(datetime(2024, 6, 20, 20, 51, tzinfo=UTC)) == pytest.approx(
        23.436, abs=0.01
    )


def test_perihelion_distance() -> None:
    distance = sun_direction(seconds_since_j2000(datetime(2024, 1, 3, 0, 39, tzinfo=UTC)))[3]
    assert distance == pytest.approx(0.983307, abs=2e-5)


@pytest.mark.parametrize("altitude_km", [400.0, 600.0, 1200.0])
def test_eclipse_fraction_of_a_noon_midnight_orbit(altitude_km: float) -> None:
    t = seconds_since_j2000(datetime(2024, 9, 1, tzinfo=UTC))
    s = np.array(sun_direction(t)[:3])
    q = np.cross(s, [0.0, 0.0, 1.0])
    q /= np.linalg.norm(q)
    r = EARTH_RADIUS_M + altitude_km * 1e3
    u = (np.arange(200_000) + 0.5) / 200_000 * 2 * math.pi
    dark = sum(not in_sunlight(r * (math.cos(x) * s + math.sin(x) * q), t) for x in u)
    expected = math.asin(EARTH_RADIUS_M / r) / math.pi
    assert dark / u.size == pytest.approx(expected, abs=2e-5)
