"""Mission file schema: examples, defaults, ranges, cross-field checks, overrides, round trip.

Sources: the BETsMA manual's example (§0.8, Tables 1-2) for the example file's values, and the
issue's list of cross-field rules.
"""

from __future__ import annotations

import math
import tomllib
from datetime import UTC, datetime
from pathlib import Path

import pytest

from baretether.config import load_mission, mission_from_toml, mission_to_toml
from baretether.constants import EARTH_RADIUS_M
from baretether.errors import MissionError
from baretether.examples import EXAMPLES, example_text

ROOT = Path(__file__).resolve().parents[1]


def _error(text: str, *overrides: str) -> MissionError:
    with pytest.raises(MissionError) as info:
        mission_from_toml(text, source="m.toml", overrides=overrides)
    return info.value


@pytest.mark.parametrize("name", EXAMPLES)
def test_examples_load_from_package_and_repo(name: str) -> None:
    packaged = mission_from_toml(example_text(name))
    in_repo = load_mission(ROOT / "examples" / f"{name}.toml")
    assert packaged == in_repo


def test_manual_example_values(manual_toml: str) -> None:
    """The manual's Table 1-2 inputs, and its m_c/M_s = 0.74 % (Table 2) from ρLwh/M_s."""
    m = mission_from_toml(manual_toml)
    assert m.satellite.mass_kg == 500.0
    assert (m.tether.length_m, m.tether.width_m, m.tether.thickness_m) == pytest.approx(
        (2750.0, 0.01, 50e-6)
    )
    assert m.orbit.inclination_deg == 71.0 and m.orbit.e == 0.005
    assert m.epoch.start == datetime(2013, 1, 1, tzinfo=UTC)
    assert round(100 * m.tether.conductive_mass_kg / m.satellite.mass_kg, 2) == 0.74
    # r_a = (1 + e) a (manual §0.6.2.2)
    assert m.orbit.semi_major_axis_m * 1.005 == pytest.approx(EARTH_RADIUS_M + 800e3)
    assert m.satellite.area_m2 == pytest.approx(5.0)  # A/M = 0.01 m²/kg (manual eq. 12)
    assert m.orbit.prograde


def test_defaults_are_filled(manual_toml: str) -> None:
    """Defaults: the manual's A/M, DROMO's Δσ = 0.4 (issue 19's error per cost; the manual used
    0.1), the recorded solar activity, inert = conductive."""
    m = mission_from_toml(manual_toml)
    assert m.numerics.tolerance is None and m.numerics.max_days == pytest.approx(25 * 365.25)
    minimal = """
    [satellite]
    mass_kg = 100
    [tether]
    length_km = 1
    width_cm = 2
    thickness_um = 40
    [orbit]
    altitude_km = 700
    inclination_deg = 98
    [epoch]
    start = "2020-06-01T12:00:00"
    """
    m = mission_from_toml(minimal)
    assert m.numerics.integrator == "dromo" and m.numerics.step == 0.4
    assert m.models.uses_record and m.models.solar_description == "record"
    assert m.tether.inert_width_m == pytest.approx(0.02)
    assert m.epoch.start.tzinfo is not None  # naive times are UTC
    assert not m.orbit.prograde


@pytest.mark.parametrize(
    ("override", "field", "words"),
    [
        ("tether.width_cm=-1", "tether.width_cm", "must be > 0"),
        ("tether.thickness_um=0", "tether.thickness_um", "must be ≥ 1.0"),
        ("orbit.inclination_deg=181", "orbit.inclination_deg", "≤ 180"),
        ("orbit.eccentricity=1.0", "orbit.eccentricity", "< 1"),
        ('satellite.mass_kg="heavy"', "satellite.mass_kg", "number"),
        ("tether.hollow_cathodes=3", "tether.hollow_cathodes", "one of"),
        ("models.magnetic=igrf11", "models.magnetic", "one of"),
        ("models.drag=1", "models.drag", "true or false"),
        ("numerics.save_every=2.5", "numerics.save_every", "integer"),
        ("tether.lenght_km=3", "tether.lenght_km", "did you mean 'length_km'"),
        ("orbit.final_altitude_km=900", "orbit", "final_altitude_km = 900"),
        ("orbit.final_altitude_km=750", "orbit", "perigee"),
        ("tether.width_cm=0.004", "tether", "larger than width_cm"),
        ('epoch.start="yesterday"', "epoch.start", "ISO 8601"),
        ("epoch.start=1850-01-01T00:00:00Z", "epoch.start", "1900"),
        ("tether.material=copper", "tether.material", "'aluminium'"),
        ("tether.density_kg_m3=8900", "tether", "custom"),
        ("models.debris=table", "models", "debris_table"),
        ("models.f107=150", "models", "not both"),
        ("numerics.step=5.0", "numerics", "out of range"),
        ('optimization.parameters=["length","width","thickness"]', "optimization", "at most two"),
        ('optimization.parameters=["thickness"]', "optimization", "no range"),
        ("bogus.key=1", "bogus", "unknown key"),
        ("models.topside=chapman", "models.topside", "one of"),
        ('models.space_weather_file="x.csv"', "models.space_weather_file", "file not found"),
        ("models.electron_temperature_K=50", "models.electron_temperature_K", "≥ 100"),
        ("tether.anode_radius_m=0", "tether.anode_radius_m", "> 0"),
    ],
)
def test_bad_values_name_the_field(manual_toml: str, override: str, field: str, words: str) -> None:
    error = _error(manual_toml, override)
    text = str(error)
    assert text.startswith("m.toml:")
    assert any(p.field == field for p in error.problems), text
    assert words in text


def test_value_is_quoted(manual_toml: str) -> None:
    text = str(_error(manual_toml, "tether.width_cm=-3.5"))
    assert "tether.width_cm = -3.5" in text and "(cm)" in text


def test_missing_required_field() -> None:
    """[orbit] is required; [tether] is not (a mission without it is the satellite alone:
    tests/studies/test_reentry_window.py flies one)."""
    text = str(_error("[satellite]\nmass_kg = 10\n"))
    assert "orbit: is required" in text and "tether" not in text


def test_missing_epoch_is_named() -> None:
    """[epoch] may be left out only when a TLE gives the date (tests/test_tle.py)."""
    from baretether.examples import example_text

    text = example_text("betsma_manual").replace("[epoch]\nstart = 2013-01-01T00:00:00Z\n", "")
    assert "epoch.start is missing" in str(_error(text))


def test_toml_syntax_error_names_line() -> None:
    text = str(_error("[satellite]\nmass_kg = = 3\n"))
    assert "not valid TOML" in text and "line 2" in text


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(MissionError, match="file not found"):
        load_mission(tmp_path / "nope.toml")


def test_bad_override_syntax(manual_toml: str) -> None:
    assert "section.key=value" in str(_error(manual_toml, "tether.length_km"))
    assert "not a section" in str(_error(manual_toml, "tether.length_km.x=3"))


def test_override_applies_and_is_typed(manual_toml: str) -> None:
    m = mission_from_toml(
        manual_toml,
        overrides=[
            "tether.length_km=3.5",
            "models.debris=nasa91+meteoroids",
            "models.drag=true",
            "epoch.start=2015-03-01T06:00:00+02:00",
            'optimization.parameters=["length"]',
        ],
    )
    assert m.tether.length_km == 3.5
    assert m.models.debris == "nasa91+meteoroids" and m.models.drag is True
    assert m.epoch.start == datetime(2015, 3, 1, 4, 0, tzinfo=UTC)
    assert m.optimization.parameters == ["length"]


def test_custom_material(manual_toml: str) -> None:
    m = mission_from_toml(
        manual_toml,
        overrides=[
            "tether.material=custom",
            "tether.density_kg_m3=8960",
            "tether.conductivity_S_m=5.96e7",
        ],
    )
    assert m.tether.conductor.conductivity_S_m == 5.96e7
    assert m.tether.conductive_mass_kg == pytest.approx(8960 * 2750 * 0.01 * 50e-6)


def test_debris_table_path_resolved_against_mission_file(tmp_path: Path, manual_toml: str) -> None:
    # a two-altitude, two-diameter table (read at validation since issue 43)
    (tmp_path / "flux.csv").write_text(
        "altitude_km,diameter_m,flux_m2_yr\n"
        "500,0.001,1e-3\n500,0.01,1e-5\n900,0.001,2e-3\n900,0.01,2e-5\n"
    )
    path = tmp_path / "m.toml"
    path.write_text(manual_toml)
    m = load_mission(path, ["models.debris=table", "models.debris_table=flux.csv"])
    assert m.models.debris_table == str((tmp_path / "flux.csv").resolve())


@pytest.mark.parametrize("name", EXAMPLES)
def test_round_trip(name: str) -> None:
    m = mission_from_toml(example_text(name))
    again = mission_from_toml(mission_to_toml(m))
    assert again == m
    assert mission_to_toml(again) == mission_to_toml(m)


def test_resolved_toml_names_every_key(manual_toml: str) -> None:
    """Issue 30, item 4: `validate --toml` writes every key: a value, or (TOML has no null; some
    defaults follow the integrator) a comment saying why it is not written and what it means."""
    from baretether.config import Mission, section_model_of

    text = mission_to_toml(mission_from_toml(manual_toml))
    written = tomllib.loads(text)
    for section, info in Mission.model_fields.items():
        model = section_model_of(info.annotation)
        assert model is not None, section
        for name in model.model_fields:
            assert name in written.get(section, {}) or f"# {section}.{name} (" in text, name
    assert "# satellite.frontal_area_m2 (unset): " in text
    assert "# numerics.step (0.4: the integrator's default)" in text


def test_round_trip_with_numeric_solar_and_custom_fields(manual_toml: str) -> None:
    text = manual_toml.replace('solar_activity = "record"', "f107 = 120.5\nap = 9")
    m = mission_from_toml(
        text, overrides=["tether.inert_width_cm=0.5", "satellite.frontal_area_m2=3"]
    )
    assert m.models.solar.f107a == 120.5
    assert mission_from_toml(mission_to_toml(m)) == m


def test_grid_values() -> None:
    from baretether.config import ParameterRange

    r = ParameterRange(min=0.5, max=5.5, step=0.25)
    values = r.values()
    assert len(values) == 21 and values[0] == 0.5 and math.isclose(values[-1], 5.5)


def test_space_weather_file_must_exist(manual_toml: str) -> None:
    text = manual_toml.replace('solar_activity = "record"', 'space_weather_file = "nofile.csv"')
    assert "space-weather file not found" in str(_error(text))


def test_epoch_outside_the_record(manual_toml: str) -> None:
    """The record (with predictions and the synthetic cycle) starts on 1957-10-02; before it a
    constant level must be chosen, never a silent fallback."""
    text = str(_error(manual_toml, "epoch.start=1950-01-01T00:00:00Z"))
    assert "outside the solar-activity record" in text and "1957-10-02" in text
    m = mission_from_toml(
        manual_toml, overrides=["epoch.start=1950-01-01T00:00:00Z", 'models.solar_activity="mean"']
    )
    assert m.models.solar.f107 == 140.0


def test_record_and_explicit_indices_conflict(manual_toml: str) -> None:
    assert "not both" in str(_error(manual_toml, "models.f107=150", "models.ap=7"))


def test_malformed_space_weather_file_names_file_and_line(tmp_path, manual_toml: str) -> None:
    bad = tmp_path / "SW-All.txt"
    bad.write_text("DATATYPE CssiSpaceWeather\nBEGIN OBSERVED\n2013 01 01 bad\n")
    text = str(_error(manual_toml, f'models.space_weather_file="{bad}"'))
    assert str(bad) in text and "line 3" in text


def test_byte_order_mark_is_accepted(tmp_path, manual_toml: str) -> None:
    """Issue 18, defect 12: a UTF-8 file with a BOM (as some Windows editors write) loads."""
    from baretether.config import load_mission

    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbf" + manual_toml.encode("utf-8"))
    assert load_mission(path).satellite.mass_kg == 500.0


def test_epoch_range_error_quotes_the_value(manual_toml: str) -> None:
    """Issue 18, defect 12: the message says which epoch was refused (issue 26: the span is
    1900 to 2100; a mission of 2031 is accepted)."""
    text = str(_error(manual_toml, "epoch.start=2100-06-01T00:00:00Z"))
    assert "2100-06-01" in text and "2100-01-01" in text
    later = mission_from_toml(manual_toml, overrides=["epoch.start=2031-06-01T00:00:00Z"])
    assert later.start.year == 2031


def test_validated_missions_are_frozen(manual_toml: str) -> None:
    """Issue 29 (and 31's misuse list): a validated mission cannot be changed behind its checks
    (an assignment raises); a variant is a new, validated mission (config.with_overrides)."""
    import pydantic

    from baretether.config import with_overrides

    mission = mission_from_toml(manual_toml)
    with pytest.raises(pydantic.ValidationError):
        mission.numerics.integrator = "bogus"  # type: ignore[misc]
    with pytest.raises(pydantic.ValidationError):
        mission.satellite.mass_kg = -1.0  # type: ignore[misc]
    variant = with_overrides(mission, ['numerics.integrator="averaged"'])
    assert variant.numerics.integrator == "averaged" and mission.numerics.integrator == "dromo"
    assert variant.numerics.step == 5 * 86400.0  # the averaged model's default, not DROMO's
    with pytest.raises(MissionError, match=r"numerics\.integrator"):
        with_overrides(mission, ['numerics.integrator="bogus"'])


def test_a_tape_heavier_than_its_satellite_is_refused_where_it_flies() -> None:
    """Issue 31, item 4: a 1 ng satellite "deorbiting" with a 4 kg tape sent the averaged model
    into a loop of minimum steps; it is refused, naming both masses (the manual's tape: 3.71 kg
    conductive + 0.30 kg PEEK inert). Issue 44, item 5: where the tape flies (a tethered run's
    context), not by the schema: the satellite's natural decay flies no tape."""
    from baretether.errors import MissionError
    from baretether.mission.context import MissionContext

    light = mission_from_toml(example_text("betsma_manual"), overrides=["satellite.mass_kg=1e-9"])
    assert "the tape (4.01 kg: 3.71 kg conductive" in (light.tape_mass_problem() or "")
    with pytest.raises(MissionError, match=r"the tape \(4\.01 kg: 3\.71 kg conductive"):
        MissionContext.build(light)
    MissionContext.build(light, natural=True)
    heavy = mission_from_toml(example_text("betsma_manual"), overrides=["satellite.mass_kg=5"])
    assert heavy.tape_mass_problem() is None


def test_many_unknown_keys_are_refused_unvalidated() -> None:
    """Issue 31, item 4: 60 000 unknown keys cost 3.4 s of validation on the server; past 50
    the mission is refused before validating, the first 50 named and the rest counted (pydantic
    would report every one of them, as "Extra inputs are not permitted")."""
    import tomllib

    from baretether.config import mission_from_dict

    data = tomllib.loads(example_text("betsma_manual"))
    data["tether"].update({f"bogus_{k}": 1 for k in range(60_000)})
    with pytest.raises(MissionError) as info:
        mission_from_dict(data)
    problems = info.value.problems
    assert len(problems) == 51 and problems[0].field == "tether.bogus_0"
    assert "and 59950 more unknown keys" in problems[-1].message
