"""Ionosphere (baretether.environment.ionosphere).

Sources: the Fortran IRI-2016 (tests/data/iri2016_reference.json, made by
tests/data/make_iri2016_reference.py with the iri2016 package; 10 locations × 4 UT on 2013-01-01
and 2005-01-01, 400–1000 km, each with IRI's own F10.7); direct PyIRI calls (the reference of
the cached representation, with the same drivers).

Measured (2026-12-12): topside 'iri' / IRI-2016 = 0.94–1.21 (RMS of the log ratio 0.08–0.09) at
400–1000 km; 'nequick2' (PyIRI as it is) / IRI-2016 = 0.39–0.54 at 600–1000 km (2.2× low).
Representation vs direct PyIRI (2026-12-14): 2.2 % RMS at 1000 random points and epochs.
"""

from __future__ import annotations

import json
import math
from datetime import UTC, date, datetime, timedelta
from pathlib import Path

import numpy as np
import pytest

from baretether.environment.ionosphere import IonosphereModel, density_profiles, epochs_for
from baretether.environment.solar import SolarDrivers, drivers_from_record_file
from baretether.environment.time import seconds_since_j2000

REFERENCE = json.loads((Path(__file__).parents[1] / "data" / "iri2016_reference.json").read_text())


def _ratios(topside: str) -> dict[float, np.ndarray]:
    out: dict[float, list[float]] = {}
    for row in REFERENCE["rows"]:
        when = datetime.fromisoformat(row["time"])
        ne = density_profiles(
            when.date(),
            row["f107"],
            np.array([when.hour + 0.0]),
            np.array([row["lat"]]),
            np.array([row["lon"]]),
            np.array(row["alt_km"]),
            topside,
        )[0, :, 0]
        for alt, ours, ref in zip(row["alt_km"], ne, row["ne"], strict=True):
            out.setdefault(alt, []).append(ours / ref)
    return {alt: np.array(v) for alt, v in out.items()}


def test_iri_topside_matches_iri2016() -> None:
    for alt, ratio in _ratios("iri").items():
        assert np.all((ratio > 0.85) & (ratio < 1.3)), (alt, ratio)
        assert np.sqrt(np.mean(np.log(ratio) ** 2)) < 0.12, alt


def test_nequick2_topside_is_the_measured_problem() -> None:
    """PyIRI's own topside is ~2× below IRI-2016 above 600 km (physics-notes §6)."""
    for alt, ratio in _ratios("nequick2").items():
        if alt >= 600.0:
            assert np.median(ratio) < 0.6


@pytest.fixture(scope="module")
def drivers() -> SolarDrivers:
    return drivers_from_record_file()


@pytest.fixture(scope="module")
def model(drivers: SolarDrivers) -> IonosphereModel:
    return IonosphereModel.build(drivers)


def _random_comparison(model: IonosphereModel, drivers: SolarDrivers, topside: str, seed: int):
    """log(model / direct PyIRI) at 1000 random points: 50 random days 1961–2029 (the record's
    drivers: PyIRI gets the same 13-month smoothed F10.7) × 20 random (UT, lat, lon, altitude
    300–1500 km) each. One PyIRI call per day evaluates the 20 × 20 × 20 combinations of its
    UTs, altitudes and points; the diagonal is the 20 random points."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(50):
        day = date(1961, 1, 1) + timedelta(days=int(rng.integers(0, 69 * 365)))
        ut = rng.uniform(0.0, 24.0, 20)
        lat = np.degrees(np.arcsin(rng.uniform(-1.0, 1.0, 20)))
        lon = rng.uniform(0.0, 360.0, 20)
        alt = rng.uniform(300.0, 1500.0, 20)
        order = np.argsort(ut)  # PyIRI wants its UTs and altitudes as given: keep pairs aligned
        ut, lat, lon, alt = ut[order], lat[order], lon[order], alt[order]
        direct = density_profiles(day, drivers.iri_f107_at(day), ut, lat, lon, alt, topside)
        ref = direct[np.arange(20), np.arange(20), np.arange(20)]
        t = seconds_since_j2000(datetime(day.year, day.month, day.day, tzinfo=UTC)) + ut * 3600
        ours = model.at_many(t, np.radians(lat), np.radians(lon), alt * 1e3)
        out.append(np.log(ours / ref))
    return np.concatenate(out)


def test_model_against_direct_pyiri(model: IonosphereModel, drivers: SolarDrivers) -> None:
    """Target (issue 14): ≤ 3 % RMS at ≥ 1000 random points and epochs, 300–1500 km.
    Measured 2026-12-14: 2.2 % RMS (log ratio), 99th percentile 8 %."""
    errors = _random_comparison(model, drivers, "iri", seed=11)
    assert errors.size >= 1000
    assert np.sqrt(np.mean(errors**2)) < 0.03
    assert np.percentile(np.abs(errors), 99) < 0.15


def test_nequick2_topside_against_direct_pyiri(drivers: SolarDrivers) -> None:
    """The same representation with PyIRI's own topside."""
    model = IonosphereModel.build(drivers, topside="nequick2")
    errors = _random_comparison(model, drivers, "nequick2", seed=12)
    assert np.sqrt(np.mean(errors**2)) < 0.03


def test_bottomside_against_direct_pyiri(model: IonosphereModel, drivers: SolarDrivers) -> None:
    """Below the F2 peak (E, F1 and the F2 bottomside at 150–250 km, F1/E at one epoch): a
    looser check. Measured: median 2 %, one point of 144 off by 4.6× at 150 km, where the F1
    layer appears between grid nodes (PyIRI switches it on and off point by point)."""
    day = date(2013, 3, 1)
    ut = np.linspace(0.5, 23.5, 12)
    lat, lon = np.linspace(-60.0, 60.0, 12), np.linspace(5.0, 355.0, 12)
    alt = np.linspace(150.0, 250.0, 12)
    direct = density_profiles(day, drivers.iri_f107_at(day), ut, lat, lon, alt)
    t0 = seconds_since_j2000(datetime(2013, 3, 1, tzinfo=UTC))
    errors = []
    for i in range(12):
        for j in range(12):
            ours = model.electron_density(
                t0 + ut[i] * 3600, math.radians(lat[j]), math.radians(lon[j]), alt[i] * 1e3
            )
            errors.append(math.log(ours / direct[i, i, j]))
    errors = np.abs(errors)
    assert np.median(errors) < 0.05 and np.percentile(errors, 95) < 0.15


def test_day_night_contrast(model: IonosphereModel) -> None:
    """At 400 km over the equator, local noon has several times the density of 04 LT."""
    t_noon = seconds_since_j2000(datetime(2013, 1, 10, 12, tzinfo=UTC))  # noon at lon 0
    t_dawn = seconds_since_j2000(datetime(2013, 1, 10, 4, tzinfo=UTC))
    day = model.electron_density(t_noon, 0.0, 0.0, 400e3)
    night = model.electron_density(t_dawn, 0.0, 0.0, 400e3)
    assert day > 3.0 * night


def test_solar_cycle_in_the_ionosphere(model: IonosphereModel) -> None:
    """Solar maximum 2001 against minimum 2008 (the record's drivers): the noon topside at
    700 km is more than twice as dense (PyIRI's foF2 grows ~1.6× from IG12 0 to 100)."""
    t_max = seconds_since_j2000(datetime(2001, 11, 1, 12, tzinfo=UTC))
    t_min = seconds_since_j2000(datetime(2008, 11, 1, 12, tzinfo=UTC))
    assert model.electron_density(t_max, 0.1, 0.0, 700e3) > 2.0 * model.electron_density(
        t_min, 0.1, 0.0, 700e3
    )


def test_model_is_cached_and_offline(model: IonosphereModel, no_network: None) -> None:
    """A second build comes from the cache (no PyIRI run), with the network disabled."""
    again = IonosphereModel.build(drivers_from_record_file())
    assert again.kernel.f2 is model.kernel.f2


def test_epochs_for_a_span_of_days() -> None:
    """The epoch nodes (every 10 years from 1960) around a mission's days, clamped to the
    nodes and at least the kernel's pair (counted by hand)."""
    assert epochs_for(date(2013, 1, 1), date(2038, 1, 2)) == (5, 7)  # 2010, 2020, 2030
    assert epochs_for(date(1995, 3, 1), date(1996, 3, 1)) == (3, 4)  # 1990, 2000
    assert epochs_for(date(2000, 1, 1), date(2000, 6, 1)) == (4, 5)  # on a node: the pair
    assert epochs_for(date(1957, 10, 2), date(1958, 1, 1)) == (0, 1)
    assert epochs_for(date(2045, 1, 1), date(2070, 1, 1)) == (6, 7)


def test_a_missions_epochs_give_the_whole_tables_density(
    model: IonosphereModel, drivers: SolarDrivers
) -> None:
    """Built for a mission's span (2013 + 25 years: nodes 2010–2030, three of eight), the
    model's n_e equals the all-epochs model's bit for bit over the span (the same nodes, the
    same interpolation weights: issue 40, item 3)."""
    span = IonosphereModel.build(drivers, span=(date(2013, 1, 1), date(2038, 1, 2)))
    assert span.kernel.f2.shape[0] == 3 and span.kernel.first_epoch == 5
    rng = np.random.default_rng(3)
    t0 = seconds_since_j2000(datetime(2013, 1, 1, tzinfo=UTC))
    t = t0 + rng.uniform(0.0, 25.0 * 365.25 * 86400.0, 4000)
    lat = rng.uniform(-1.5, 1.5, t.size)
    lon = rng.uniform(-math.pi, math.pi, t.size)
    alt = rng.uniform(150e3, 1500e3, t.size)  # the bottomside and the topside
    assert np.array_equal(span.at_many(t, lat, lon, alt), model.at_many(t, lat, lon, alt))


def test_pyiri_runs_offline(no_network: None) -> None:
    ne = density_profiles(
        datetime(2014, 3, 1).date(),
        120.0,
        np.array([6.0]),
        np.array([10.0]),
        np.array([20.0]),
        np.array([700.0]),
    )
    assert 1e9 < ne[0, 0, 0] < 1e13


def test_bad_topside() -> None:
    with pytest.raises(ValueError, match="topside"):
        density_profiles(
            datetime(2014, 3, 1).date(),
            120.0,
            np.array([6.0]),
            np.array([10.0]),
            np.array([20.0]),
            np.array([700.0]),
            topside="chapman",
        )
