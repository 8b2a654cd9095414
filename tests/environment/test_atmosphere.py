"""Atmosphere (baretether.environment.atmosphere): NRLMSIS 2.1 via pymsis.

Sources: direct pymsis calls (the reference for the table), with explicit indices; the network is
disabled during the tests to prove pymsis never downloads its space-weather file. Measured
(2026-12-12): table vs direct MSIS along 300/500/800 km orbits 1.1/2.3/2.5 % RMS; the manual's
cubic fit (eq. 40) to the global day-mean profile, 150–900 km: RMS of ln ρ 0.07 (low), 0.09
(mean), 0.08 (high).
"""

from __future__ import annotations

import math
from datetime import UTC, datetime, timedelta

import numpy as np
import pytest

from baretether.constants import EARTH_RADIUS_M, MU_EARTH_M3_S2
from baretether.environment.atmosphere import (
    AtmosphereTable,
    fit_density_profile,
    fitted_density,
    msis_density,
)
from baretether.environment.time import (
    datetime_from_seconds,
    elements_to_state,
    gei_to_ecef,
    geocentric,
    seconds_since_j2000,
)

START = datetime(2013, 1, 10, tzinfo=UTC)


def test_msis_offline_and_sane(no_network: None) -> None:
    rho = msis_density(
        np.array([np.datetime64("2013-01-10T12:00")]),
        np.array([0.0]),
        np.array([0.0]),
        np.array([400.0]),
        140.0,
        140.0,
        15.0,
    )
    assert 1e-13 < rho.ravel()[0] < 1e-10


@pytest.mark.parametrize("alt_km", [300.0, 600.0])
def test_table_matches_direct_msis(no_network: None, alt_km: float) -> None:
    table = AtmosphereTable.build(START, 140.0, 140.0, 15.0, START + timedelta(days=20))
    a = EARTH_RADIUS_M + alt_km * 1e3
    n = math.sqrt(MU_EARTH_M3_S2 / a**3)
    t0 = seconds_since_j2000(START) + 3.3 * 86400.0
    errors = []
    for k in range(100):
        dt = k * 97.0
        r, _ = elements_to_state(a, 0.0, math.radians(71.0), 0.3, 0.0, n * dt)
        _, lat, lon = geocentric(gei_to_ecef(r, t0 + dt))
        alt = float(np.linalg.norm(r)) - EARTH_RADIUS_M
        when = np.datetime64(datetime_from_seconds(t0 + dt).replace(tzinfo=None))
        ref = msis_density(
            np.array([when]),
            np.array([math.degrees(lon)]),
            np.array([math.degrees(lat)]),
            np.array([alt / 1e3]),
            140.0,
            140.0,
            15.0,
        ).ravel()[0]
        errors.append(table.density(t0 + dt, lat, lon, alt) / ref - 1.0)
    errors = np.array(errors)
    assert np.sqrt(np.mean(errors**2)) < 0.04 and np.max(np.abs(errors)) < 0.12


def test_solar_activity_raises_density() -> None:
    low = msis_density(np.array([np.datetime64("2013-01-10")]), [0.0], [0.0], [500.0], 65, 65, 0)
    high = msis_density(
        np.array([np.datetime64("2013-01-10")]), [0.0], [0.0], [500.0], 250, 250, 45
    )
    assert high.ravel()[0] > 5 * low.ravel()[0]


def test_extrapolation_above_table() -> None:
    table = AtmosphereTable.build(START, 140.0, 140.0, 15.0)
    t = seconds_since_j2000(START) + 3600.0
    r990, r1000 = table.density(t, 0.1, 0.2, 990e3), table.density(t, 0.1, 0.2, 1000e3)
    r1010 = table.density(t, 0.1, 0.2, 1010e3)
    assert r1010 / r1000 == pytest.approx(r1000 / r990, rel=1e-4)


def test_manual_fit_form() -> None:
    coef, rms = fit_density_profile(140.0, 140.0, 15.0, START)
    assert rms < 0.15
    assert 1e-13 < fitted_density(coef, 500e3) < 1e-11
