"""Ionosphere (baretether.environment.ionosphere).

Sources: the Fortran IRI-2016 (tests/data/iri2016_reference.json, made by
tests/data/make_iri2016_reference.py with the iri2016 package; 10 locations × 4 UT on 2013-01-01
and 2005-01-01, 400–1000 km, each with IRI's own F10.7); direct PyIRI calls along an orbit for the
grid's interpolation error.

Measured (2026-12-12): topside 'iri' / IRI-2016 = 0.94–1.21 (RMS of the log ratio 0.08–0.09) at
400–1000 km; 'nequick2' (PyIRI as it is) / IRI-2016 = 0.39–0.54 at 600–1000 km (2.2× low). Grid vs
direct PyIRI along an 800 km, 71° orbit: 2.3 % RMS, 9.6 % max.
"""

from __future__ import annotations

import json
import math
import shutil
from datetime import UTC, datetime, timedelta
from pathlib import Path

import numpy as np
import pytest

from baretether.constants import EARTH_RADIUS_M, MU_EARTH_M3_S2
from baretether.environment.ionosphere import IonosphereGrid, density_profiles, direct_density
from baretether.environment.time import (
    elements_to_state,
    gei_to_ecef,
    geocentric,
    seconds_since_j2000,
)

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


@pytest.mark.skipif(shutil.which("gfortran") is None, reason="needs a Fortran compiler")
def test_cross_check_with_fortran_iri2016() -> None:
    """Optional: run the Fortran IRI-2016 itself when it can be built here."""
    iri2016 = pytest.importorskip("iri2016")
    row = REFERENCE["rows"][0]
    when = datetime.fromisoformat(row["time"])
    out = iri2016.IRI(when, (400.0, 1000.0, 200.0), row["lat"], row["lon"])
    assert np.allclose(out["ne"].values, row["ne"], rtol=1e-6)


@pytest.fixture(scope="module")
def grid() -> IonosphereGrid:
    start = datetime(2013, 1, 10, tzinfo=UTC)
    return IonosphereGrid.build(start, start + timedelta(days=1), f107=140.0)


def test_grid_against_direct_pyiri_along_orbit(grid: IonosphereGrid) -> None:
    a = EARTH_RADIUS_M + 800e3
    n = math.sqrt(MU_EARTH_M3_S2 / a**3)
    t0 = seconds_since_j2000(datetime(2013, 1, 10, 5, tzinfo=UTC))
    errors = []
    for k in range(40):
        dt = k * 300.0
        r, _ = elements_to_state(a, 0.0, math.radians(71.0), 0.3, 0.0, n * dt)
        _, lat, lon = geocentric(gei_to_ecef(r, t0 + dt))
        alt = float(np.linalg.norm(r)) - EARTH_RADIUS_M
        ref = direct_density(t0 + dt, lat, lon, alt, 140.0)
        errors.append(grid.electron_density(t0 + dt, lat, lon, alt) / ref - 1.0)
    errors = np.array(errors)
    assert np.sqrt(np.mean(errors**2)) < 0.05
    assert np.max(np.abs(errors)) < 0.2


def test_day_night_contrast(grid: IonosphereGrid) -> None:
    """At 400 km over the equator, local noon has several times the density of 04 LT."""
    t_noon = seconds_since_j2000(datetime(2013, 1, 10, 12, tzinfo=UTC))  # noon at lon 0
    t_dawn = seconds_since_j2000(datetime(2013, 1, 10, 4, tzinfo=UTC))
    day = grid.electron_density(t_noon, 0.0, 0.0, 400e3)
    night = grid.electron_density(t_dawn, 0.0, 0.0, 400e3)
    assert day > 3.0 * night


def test_grid_is_cached_and_offline(grid: IonosphereGrid, no_network: None) -> None:
    """A second build comes from the disk cache, with the network disabled."""
    start = datetime(2013, 1, 10, tzinfo=UTC)
    again = IonosphereGrid.build(start, start + timedelta(days=1), f107=140.0)
    assert np.array_equal(again.values, grid.values)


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
