"""The natural decay beside the tethered deorbit, and the collision ledger (issue 15, item 5).

Sources: the lifetime rules' own definitions (reach the final altitude within 5 or 25 years);
the ledger's definition, ∫ F(≥ 10 cm) A_c dt, checked on a history of constant altitude against
the flux model called directly (NASA-91, Kessler 1991, tested in tests/environment/test_debris.py).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from baretether.cli import app
from baretether.config import mission_from_toml
from baretether.constants import EARTH_RADIUS_M
from baretether.examples import example_text
from baretether.mission.context import flux_model_of
from baretether.mission.result import DeorbitResult
from baretether.mission.summary import (
    COLLISION_SIZES_M,
    collision_cross_section_m2,
    collision_ledger,
    natural_summary,
)


def test_ledger_of_a_constant_orbit() -> None:
    """Ten years at a constant 800 km, 71°: expected collisions = F(≥ 10 cm) A_c × 10 years
    (F at the middle year: NASA-91's flux grows with the year, linearly enough over ten), and
    the area-time product (A_s + 2wL/π) × 10 years; without the tether A_c is (√A_s + δ)²."""
    mission = mission_from_toml(example_text("betsma_manual"))
    t = np.linspace(0.0, 10 * 365.25 * 86400.0, 50)
    columns = {
        "time_s": t,
        "time_days": t / 86400.0,
        "semi_major_axis_km": np.full_like(t, EARTH_RADIUS_M / 1e3 + 800.0),
        "inclination_deg": np.full_like(t, 71.0),
    }
    result = DeorbitResult(columns, "time-limit", "averaged")
    ledger = collision_ledger(mission, result)
    flux = flux_model_of(mission)
    COLLISION_SIZE_M = COLLISION_SIZES_M["10cm"]
    F = float(
        flux.cumulative_flux(np.array([COLLISION_SIZE_M]), 800e3, math.radians(71.0), 2018.0)[0]
    )
    area = collision_cross_section_m2(mission)
    assert ledger["expected_collisions_10cm"] == pytest.approx(F * area * 10.0, rel=0.02)
    tape = 2.0 * mission.tether.width_m * mission.tether.length_m / math.pi
    assert ledger["area_time_m2_yr"] == pytest.approx((mission.satellite.area_m2 + tape) * 10.0)
    alone = collision_ledger(mission, result, tethered=False)
    sat = (math.sqrt(mission.satellite.area_m2) + COLLISION_SIZE_M) ** 2
    assert alone["expected_collisions_10cm"] == pytest.approx(F * sat * 10.0, rel=0.02)
    # ≥ 1 cm: the same integral with that size's flux and cross-section
    F1 = float(flux.cumulative_flux(np.array([0.01]), 800e3, math.radians(71.0), 2018.0)[0])
    area1 = collision_cross_section_m2(mission, size_m=0.01)
    assert ledger["expected_collisions_1cm"] == pytest.approx(F1 * area1 * 10.0, rel=0.02)
    # a tape cut to a tenth at year 5 (a compliance sample): half the years at each length
    cut = DeorbitResult(columns, "time-limit", "averaged", cuts=[
        {"time_days": 5 * 365.25, "kept_length_km": mission.tether.length_km / 10}])  # fmt: skip
    short = collision_cross_section_m2(mission, length_m=mission.tether.length_m / 10)
    F_half = [
        float(flux.cumulative_flux(np.array([COLLISION_SIZE_M]), 800e3, math.radians(71.0), y)[0])
        for y in (2015.5, 2020.5)  # each half's middle year
    ]
    assert collision_ledger(mission, cut)["expected_collisions_10cm"] == pytest.approx(
        (F_half[0] * area + F_half[1] * short) * 5.0, rel=0.02
    )
    # the manual's mission has drag off: the comparison says the natural decay has it on
    assert natural_summary(mission, result)["notes"][0].startswith("the natural decay has drag")


def test_compare_natural_meets_and_misses_the_rules(tmp_path: Path) -> None:
    """CBERS 2 (the TLE example, 780 km): with its 4 km tape it reaches 300 km within the first
    year, so both rules are met; alone, with drag, it is still near 760 km after 25 years, so
    both are missed. The natural run carries no current."""
    path = tmp_path / "m.toml"
    path.write_text(example_text("tle"))
    result = CliRunner().invoke(
        app, ["deorbit", str(path), "--out", str(tmp_path / "r"), "--compare-natural"]
    )
    assert result.exit_code == 0, result.output
    summary = json.loads((tmp_path / "r" / "summary.json").read_text())
    assert summary["status"] == "reentered" and summary["deorbit_time_days"] < 365.0
    assert summary["lifetime"]["meets_25_year_rule"] is True
    natural = summary["natural_decay"]
    assert natural["status"] == "time-limit" and natural["deorbit_time_days"] == pytest.approx(
        9131.25
    )
    assert natural["lifetime"]["meets_5_year_rule"] is False
    assert natural["lifetime"]["meets_25_year_rule"] is False
    assert 700.0 < natural["lifetime"]["mean_altitude_reached_km"] < 780.0
    assert "natural decay" in result.output and "not met" in result.output
    # the tether's cross-section is larger, but it is exposed for a year, not for centuries
    assert natural["collisions"]["area_time_m2_yr"] > summary["collisions"]["area_time_m2_yr"]
