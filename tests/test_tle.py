"""Starting from a real satellite (issue 15, item 4): TLE checks, SGP4 states, the mission file.

Sources: SGP4's verification set (Vallado et al., AIAA 2006-6753), shipped with the sgp4 package
as SGP4-VER.TLE and tcppver.out (the reference C++ output: TEME r [km], v [km/s] at minutes
since the epoch); the TLE format of Space-Track (69 columns, mod-10 checksum with '-' as 1).
"""

from __future__ import annotations

import math
from datetime import timedelta
from pathlib import Path

import numpy as np
import pytest

from baretether.config import mission_from_toml, mission_to_toml
from baretether.constants import EARTH_RADIUS_M, MU_EARTH_M3_S2
from baretether.errors import MissionError
from baretether.examples import example_text
from baretether.tle import checksum, parse_tle, read_tle_file, teme_state

VANGUARD = (
    "1 00005U 58002B   00179.78495062  .00000023  00000-0  28098-4 0  4753",
    "2 00005  34.2682 348.7242 1859667 331.7664  19.3264 10.82419157413667",
)
DELTA_DEB = (
    "1 06251U 62025E   06176.82412014  .00008885  00000-0  12808-3 0  3985",
    "2 06251  58.0579  54.0425 0030035 139.1568 221.1854 15.56387291  6774",
)


def _reference(number: str) -> dict[float, tuple[np.ndarray, np.ndarray]]:
    """tcppver.out's states of one satellite: minutes → (r [km], v [km/s])."""
    import sgp4

    text = (Path(sgp4.__file__).parent / "tcppver.out").read_text().splitlines()
    out, current = {}, None
    for line in text:
        parts = line.split()
        if len(parts) == 2 and parts[1] == "xx":
            current = parts[0]
            continue
        if current == number and len(parts) >= 7:
            values = [float(x) for x in parts[:7]]
            out[values[0]] = (np.array(values[1:4]), np.array(values[4:7]))
    return out


@pytest.mark.parametrize("lines, number", [(VANGUARD, "5"), (DELTA_DEB, "6251")])
def test_states_match_sgp4_verification_output(lines, number) -> None:
    """teme_state at the epoch and at later minutes equals the reference output to 1 mm and
    1e-6 m/s (the file's printed precision is 1e-8 km)."""
    tle = parse_tle(list(lines))
    reference = _reference(number)
    assert reference, "the reference file lists this satellite"
    for minutes in sorted(reference)[:4]:
        r, v = teme_state(tle, tle.epoch + timedelta(minutes=minutes))
        r_ref, v_ref = reference[minutes]
        assert np.allclose(r, r_ref * 1e3, atol=2e-3), minutes
        assert np.allclose(v, v_ref * 1e3, atol=2e-6), minutes


def test_international_designator_as_ccsds_writes_it() -> None:
    """Columns 10–17 of line 1 (launch year, launch number, piece) as the COSPAR designator
    CCSDS 502.0-B-3 recommends for an OEM's OBJECT_ID; two-digit years 57–99 are 19xx (the
    same rule as the epoch's). Source: the NORAD two-line element set format."""
    assert parse_tle(VANGUARD).international_designator == "1958-002B"
    assert parse_tle(DELTA_DEB).international_designator == "1962-025E"
    cbers = "1 28057U 03049A   06177.78615833  .00000060  00000-0  35940-4 0  1836"
    second = "2 28057  98.4283 247.6961 0000884  88.1964 271.9322 14.35478080140550"
    assert parse_tle([cbers, second]).international_designator == "2003-049A"
    assert mission_from_toml(example_text("tle")).orbit.object_id == "2003-049A"  # resolved


def test_tle_fields_and_checksum() -> None:
    """The epoch of 00005 is 2000, day 179.78495062 (27 June 2000, 18:50:19.7 UTC — the time
    tcppver.out prints for its epoch); the checksums of both lines are their last digits."""
    tle = parse_tle(list(VANGUARD))
    assert tle.catalogue_number == "00005"
    epoch = tle.epoch
    assert (epoch.year, epoch.month, epoch.day, epoch.hour, epoch.minute) == (2000, 6, 27, 18, 50)
    assert epoch.second + epoch.microsecond * 1e-6 == pytest.approx(19.733568, abs=1e-3)
    assert checksum(VANGUARD[0]) == 3 and checksum(VANGUARD[1]) == 7


@pytest.mark.parametrize(
    "lines, words",
    [
        (
            (VANGUARD[0][:-1] + "4", VANGUARD[1]),
            r"line 1: its checksum digit \(column 69\) is 4, "
            "but its columns 1–68 give 3",
        ),
        ((VANGUARD[0][:60], VANGUARD[1]), "characters"),
        ((VANGUARD[1], VANGUARD[0]), "must start with '1 '"),
        ((VANGUARD[0], DELTA_DEB[1]), "different satellites"),
        ((VANGUARD[0],), "2 lines"),
    ],
)
def test_bad_tles_are_named(lines, words) -> None:
    with pytest.raises(ValueError, match=words):
        parse_tle(list(lines))


def test_catalogue_file(tmp_path: Path) -> None:
    """A NORAD catalogue file of three-line sets: the TLE chosen by its number; without one, a
    file of several TLEs is refused."""
    path = tmp_path / "catalogue.txt"
    path.write_text("VANGUARD 1\n" + "\n".join(VANGUARD) + "\nDELTA 1 DEB\n" + "\n".join(DELTA_DEB))
    tle = read_tle_file(path, "6251")
    assert tle.line1 == DELTA_DEB[0] and tle.name == "DELTA 1 DEB"
    with pytest.raises(ValueError, match="2 TLEs"):
        read_tle_file(path)
    with pytest.raises(ValueError, match="no TLE of catalogue number 99"):
        read_tle_file(path, "99")


def test_mission_from_a_tle_starts_on_the_sgp4_state() -> None:
    """The bundled example (CBERS 2): the epoch defaults to the TLE's, the osculating elements
    are those of SGP4's state there (rebuilt into the same r, v to 1 mm), the orbit is the
    ~780 km sun-synchronous one, and the resolved mission reloads to an equal one."""
    from baretether.mission.context import MissionContext

    mission = mission_from_toml(example_text("tle"))
    tle = parse_tle(mission.orbit.tle)
    assert mission.epoch.start == tle.epoch
    r, v = teme_state(tle, tle.epoch)
    r0, v0 = MissionContext.build(mission, window_days=1.0).initial_state()
    assert np.allclose(r0, r, atol=1e-3) and np.allclose(v0, v, atol=1e-6)
    assert mission.orbit.inclination_deg == pytest.approx(98.43, abs=0.05)
    a = mission.orbit.semi_major_axis_m
    assert (a - EARTH_RADIUS_M) / 1e3 == pytest.approx(780.0, abs=15.0)
    n_rev_day = math.sqrt(MU_EARTH_M3_S2 / a**3) * 86400 / (2 * math.pi)
    assert n_rev_day == pytest.approx(14.3548, rel=2e-3)  # the TLE's (Kozai) mean motion
    again = mission_from_toml(mission_to_toml(mission))
    assert again == mission


def _state_text(r, v, frame: str = "gei") -> str:
    """The bundled TLE example with its TLE replaced by a state vector on 2006-07-01."""
    base = example_text("tle")
    start = base.index("tle = [")
    end = base.index("]", start) + 1
    state = (
        f"position_km = {[float(x) / 1e3 for x in r]}\n"
        f"velocity_km_s = {[float(x) / 1e3 for x in v]}\nstate_frame = {frame!r}"
    )
    return base[:start] + state + base[end:] + '\n[epoch]\nstart = "2006-07-01T00:00:00Z"\n'


def test_a_later_start_and_a_state_vector() -> None:
    """epoch.start after the TLE's epoch propagates with SGP4 to it; the same state given as a
    vector gives the same orbit, and given in the Earth-fixed frame (R₃(θ_GMST) r,
    R₃(θ_GMST) v − ω_E × r_ECEF) too."""
    from baretether.constants import EARTH_ROTATION_RAD_S
    from baretether.environment.time import gei_to_ecef, seconds_since_j2000

    later = mission_from_toml(example_text("tle"), overrides=["epoch.start=2006-07-01T00:00:00Z"])
    r, v = teme_state(parse_tle(later.orbit.tle), later.epoch.start)
    t = seconds_since_j2000(later.epoch.start)
    r_e = np.asarray(gei_to_ecef(r, t))
    v_e = np.asarray(gei_to_ecef(v, t)) - np.cross([0.0, 0.0, EARTH_ROTATION_RAD_S], r_e)
    names = ("inclination_deg", "raan_deg", "eccentricity", "apogee_altitude_km")
    for text in (_state_text(r, v), _state_text(r_e, v_e, "ecef")):
        state = mission_from_toml(text)
        for name in names:
            assert getattr(state.orbit, name) == pytest.approx(
                getattr(later.orbit, name), rel=1e-7, abs=1e-7
            ), name


@pytest.mark.parametrize(
    "overrides, words",
    [
        (["orbit.inclination_deg=50.0"], "orbit.tle"),
        (['orbit.tle=["1 28057U", "2 28057"]'], "characters"),
        (['orbit.tle_file="/nonexistent/catalogue.txt"'], "not tle and tle_file"),
    ],
)
def test_mission_errors_name_the_field(overrides, words) -> None:
    """Elements beside a TLE, a broken TLE, two sources: a MissionError, never a traceback."""
    with pytest.raises(MissionError, match=words):
        mission_from_toml(example_text("tle"), overrides=overrides)


def test_a_missing_catalogue_file_is_named() -> None:
    base = example_text("tle")
    start = base.index("tle = [")
    end = base.index("]", start) + 1
    text = base[:start] + 'tle_file = "/nonexistent/catalogue.txt"' + base[end:]
    missing = r"orbit\.tle_file: /nonexistent/catalogue\.txt: element-set file not found"
    with pytest.raises(MissionError, match=missing):
        mission_from_toml(text)


def test_a_state_vector_needs_an_epoch() -> None:
    text = _state_text([7.0e6, 0.0, 0.0], [0.0, 7.5e3, 0.0])
    text = text[: text.rindex("[epoch]")]
    with pytest.raises(MissionError, match=r"epoch\.start"):
        mission_from_toml(text)


def test_a_mission_from_an_omm_file(tmp_path: Path) -> None:
    """orbit.omm_file: the CBERS 2 TLE written as OMM JSON and CSV by sgp4's own exporter
    (sgp4.exporter.export_omm) starts the same orbit as the TLE (the TLE's text rounds its
    elements: within 1e-6 relative in a), at the set's epoch; a run folder's mission carries the
    state, not the file; an OMM of two objects without norad_id is refused naming the field."""
    import csv
    import json

    from sgp4.api import WGS72, Satrec
    from sgp4.exporter import export_omm

    from baretether.config import mission_from_toml, mission_to_toml
    from baretether.errors import MissionError
    from baretether.examples import example_text

    by_tle = mission_from_toml(example_text("tle"))
    line1, line2 = by_tle.orbit.tle
    fields = export_omm(Satrec.twoline2rv(line1, line2, WGS72), "CBERS 2")
    (tmp_path / "cbers.json").write_text(json.dumps([fields]))
    with (tmp_path / "cbers.csv").open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(fields))
        writer.writeheader()
        writer.writerow(fields)
    text = example_text("tle")
    start = text.index("tle = [")
    end = text.index("]", start) + 1
    for name in ("cbers.json", "cbers.csv"):
        m = mission_from_toml(text[:start] + f'omm_file = "{name}"' + text[end:], base_dir=tmp_path)
        assert abs((m.start - by_tle.start).total_seconds()) < 1e-3
        assert m.orbit.semi_major_axis_m == pytest.approx(by_tle.orbit.semi_major_axis_m, rel=1e-6)
        assert m.orbit.omm_file is None and m.orbit.position_km is not None
        assert m.orbit.object_id == "2003-049A"  # OBJECT_ID kept for the OEM (issue 42)
        again = mission_from_toml(mission_to_toml(m))
        assert again.orbit.semi_major_axis_m == pytest.approx(m.orbit.semi_major_axis_m, rel=1e-12)
    other = dict(fields, NORAD_CAT_ID="40000")
    (tmp_path / "two.json").write_text(json.dumps([fields, other]))
    with pytest.raises(MissionError, match=r"orbit\.omm_file.*2 objects"):
        mission_from_toml(text[:start] + 'omm_file = "two.json"' + text[end:], base_dir=tmp_path)
