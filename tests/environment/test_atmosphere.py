"""Atmosphere (baretether.environment.atmosphere): NRLMSIS 2.1 via pymsis.

Sources: direct pymsis calls (the reference of the cached representation) with the same
indices; the network is disabled to prove pymsis never downloads its space-weather file.
Measured (2026-12-14): representation vs direct MSIS at 3000 random points and epochs 1960–2040
with the record's indices, 300–1500 km: 3.3 % RMS (log ratio), storms (Ap > 40) ~10 %; the
manual's cubic fit (eq. 40) to the global day-mean profile, 150–900 km: RMS of ln ρ 0.07–0.09.
"""

from __future__ import annotations

from dataclasses import replace
from datetime import UTC, date, datetime, timedelta

import numpy as np
import pytest

from baretether.environment.atmosphere import (
    AtmosphereModel,
    fit_density_profile,
    fitted_density,
    msis_density,
)
from baretether.environment.solar import (
    SolarDrivers,
    constant_drivers,
    drivers_from_record_file,
)
from baretether.environment.solar_levels import SolarActivity
from baretether.environment.time import seconds_since_j2000

START = datetime(2013, 1, 10, tzinfo=UTC)


@pytest.fixture(scope="module")
def drivers() -> SolarDrivers:
    return drivers_from_record_file()


@pytest.fixture(scope="module")
def model(drivers: SolarDrivers) -> AtmosphereModel:
    return AtmosphereModel.build(drivers)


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


def _direct_comparison(
    model: AtmosphereModel, drivers: SolarDrivers, n: int, lo_km: float, hi_km: float, seed: int
) -> tuple[np.ndarray, np.ndarray]:
    """(log(model/pymsis), the day's Ap) at n random points and days 1960–2040."""
    import pymsis

    rng = np.random.default_rng(seed)
    days = [date(1960, 1, 1) + timedelta(days=int(rng.integers(0, 80 * 365))) for _ in range(n)]
    ut = rng.uniform(0.0, 24.0, n)
    lat = np.degrees(np.arcsin(rng.uniform(-1.0, 1.0, n)))
    lon = rng.uniform(0.0, 360.0, n)
    alt = rng.uniform(lo_km, hi_km, n)
    t = np.array([seconds_since_j2000(datetime(*d.timetuple()[:3], tzinfo=UTC)) for d in days])
    t = t + ut * 3600.0
    times = np.array([np.datetime64(d.isoformat()) for d in days]) + (ut * 3600.0).astype(
        "timedelta64[s]"
    )
    idx = np.array([[*(lambda s: (s.f107, s.f107a, s.ap))(drivers.at(d))] for d in days])
    ref = pymsis.calculate(
        times,
        lon,
        lat,
        alt,
        f107s=idx[:, 0],
        f107as=idx[:, 1],
        aps=np.repeat(idx[:, 2:3], 7, axis=1),
        version=2.1,
    )[:, 0]
    ours = model.at_many(t, np.radians(lat), np.radians(lon), alt * 1e3)
    return np.log(ours / ref), idx[:, 2]


def test_model_against_direct_msis(
    model: AtmosphereModel, drivers: SolarDrivers, no_network: None
) -> None:
    """Target (issue 14): ≤ 5 % RMS at ≥ 1000 random points and epochs, 300–1500 km, with the
    same indices (previous day's F10.7, F10.7a, daily Ap)."""
    errors, _ = _direct_comparison(model, drivers, 2000, 300.0, 1500.0, seed=21)
    assert np.sqrt(np.mean(errors**2)) < 0.05
    assert np.percentile(np.abs(errors), 99) < 0.2


def test_storm_response(model: AtmosphereModel, drivers: SolarDrivers) -> None:
    """A storm day (Ap 100 against 7) raises the density at 500 km by the factor MSIS gives
    (1.40 here), within 15 %."""
    quiet = SolarDrivers(
        drivers.first_day,
        np.full(drivers.kind.size, 150.0),
        np.full(drivers.kind.size, 150.0),
        np.full(drivers.kind.size, 7.0),
        drivers.iri_f107,
        drivers.nasa91_f107,
        drivers.kind,
        "test",
    )
    storm = replace(quiet, msis_ap=np.full(drivers.kind.size, 100.0))
    t = seconds_since_j2000(datetime(2013, 3, 20, 14, tzinfo=UTC))
    ratio = AtmosphereModel.build(storm).density(t, 0.8, 0.5, 500e3) / AtmosphereModel.build(
        quiet
    ).density(t, 0.8, 0.5, 500e3)
    when = np.array([np.datetime64("2013-03-20T14:00")])
    lon_deg, lat_deg = np.degrees(0.5), np.degrees(0.8)
    ref = msis_density(when, [lon_deg], [lat_deg], [500.0], 150, 150, 100).ravel()[0]
    ref /= msis_density(when, [lon_deg], [lat_deg], [500.0], 150, 150, 7).ravel()[0]
    assert ref > 1.3
    assert ratio == pytest.approx(ref, rel=0.15)


def test_solar_activity_raises_density() -> None:
    low = msis_density(np.array([np.datetime64("2013-01-10")]), [0.0], [0.0], [500.0], 65, 65, 0)
    high = msis_density(
        np.array([np.datetime64("2013-01-10")]), [0.0], [0.0], [500.0], 250, 250, 45
    )
    assert high.ravel()[0] > 5 * low.ravel()[0]


def test_extrapolation_above_table() -> None:
    """Above 1500 km ln ρ continues with the top scale height."""
    model = AtmosphereModel.build(constant_drivers(SolarActivity(140.0, 140.0, 15.0), "mean"))
    t = seconds_since_j2000(START) + 3600.0
    r1 = model.density(t, 0.1, 0.2, 1510e3)
    r2 = model.density(t, 0.1, 0.2, 1520e3)
    r3 = model.density(t, 0.1, 0.2, 1530e3)
    assert r3 / r2 == pytest.approx(r2 / r1, rel=1e-4)
    assert r3 < r2 < r1


def test_manual_fit_form() -> None:
    coef, rms = fit_density_profile(140.0, 140.0, 15.0, START)
    assert rms < 0.15
    assert 1e-13 < fitted_density(coef, 500e3) < 1e-11
