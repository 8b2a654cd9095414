"""The drag fit from an element-set history (studies.drag_fit, tle.read_element_history; issue 26
item 4).

Sources: the project's own DROMO propagation (osculating, drag and J2: a different integrator and
a different model of the orbit than the averaged model the fit uses) makes a history of known
area; sgp4's own exporter (sgp4.exporter.export_tle / export_omm) writes the TLE and OMM files of
the format tests, so the files are what sgp4 itself would read."""

from __future__ import annotations

import json
import math
from datetime import timedelta

import numpy as np
import pytest
from sgp4.api import WGS72, Satrec
from sgp4.exporter import export_omm, export_tle

from baretether.config import mission_from_toml
from baretether.examples import example_text
from baretether.tle import ElementSet, read_element_history

LINE1 = "1 28057U 03049A   06177.78615833  .00000060  00000-0  35940-4 0  1836"
LINE2 = "2 28057  98.4283 247.6961 0000884  88.1964 271.9322 14.35478080140550"


def element_sets(days: list[float], number: int = 28057) -> list[Satrec]:
    """The example TLE's elements at epochs ``days`` after its own (sgp4init)."""
    base = Satrec.twoline2rv(LINE1, LINE2, WGS72)
    sats = []
    for d in days:
        sat = Satrec()
        sat.sgp4init(WGS72, "i", number, base.jdsatepoch - 2433281.5 + base.jdsatepochF + d,
                     base.bstar, base.ndot, base.nddot, base.ecco, base.argpo, base.inclo,
                     base.mo, base.no_kozai, base.nodeo)  # fmt: skip
        sat.classification, sat.intldesg, sat.elnum, sat.revnum = "U", "03049A", 999, 14055
        sats.append(sat)
    return sats


def tle_text(sats: list[Satrec]) -> str:
    return "\n".join("\n".join(export_tle(s)) for s in sats) + "\n"


def test_tle_and_omm_histories_read_alike(tmp_path) -> None:
    sats = element_sets([0.0, 5.0, 10.0])
    tle = tmp_path / "h.tle"
    tle.write_text(tle_text(sats))
    omm = tmp_path / "h.json"
    omm.write_text(json.dumps([export_omm(s, "CBERS 1") for s in sats]))
    a, b = read_element_history(tle), read_element_history(omm)
    for x, y in zip(a, b, strict=True):  # the TLE gives the day to 1e-8 (≈ 1 ms)
        assert abs((x.epoch - y.epoch).total_seconds()) < 1e-3
    assert (b[1].epoch - b[0].epoch).total_seconds() == pytest.approx(5 * 86400.0, abs=1e-3)
    for x, y in zip(a, b, strict=True):
        assert np.allclose(x.position_m, y.position_m, atol=1.0)  # TLE text rounds the elements


@pytest.mark.parametrize(
    ("days", "numbers", "words"),
    [
        ([0.0], [28057], "one epoch"),
        ([0.0, 5.0, 3.0], [28057] * 3, "epochs must increase"),
        ([0.0, 5.0], [28057, 40000], "mixes 2 objects"),
    ],
)
def test_bad_histories_get_one_line(tmp_path, days, numbers, words) -> None:
    path = tmp_path / "h.tle"
    sats = [element_sets([d], n)[0] for d, n in zip(days, numbers, strict=True)]
    path.write_text(tle_text(sats))
    with pytest.raises(ValueError, match=words):
        read_element_history(path)


def test_a_decayed_object_is_refused(tmp_path) -> None:
    """An element set whose own epoch SGP4 cannot propagate (a decayed orbit: mean motion of a
    perigee inside the Earth) names the set."""
    sats = element_sets([0.0, 1.0])
    sats[1].sgp4init(WGS72, "i", 28057, sats[1].jdsatepoch - 2433281.5 + sats[1].jdsatepochF,
                     0.0, 0.0, 0.0, 0.9, 0.0, 1.0, 0.0, 0.0656, 0.0)  # fmt: skip
    path = tmp_path / "h.tle"
    path.write_text(tle_text(sats))
    with pytest.raises(ValueError, match="element set 2"):
        read_element_history(path)


@pytest.mark.slow
def test_fit_recovers_a_known_area_from_a_dromo_history() -> None:
    """A 30-day DROMO natural decay (drag and J2) from 380 km with A = 4 m² on 500 kg; four
    osculating states, 10 days apart, as the element sets. The fit (averaged model) recovers the
    area within 2 % (measured −1.0 %: the two models' own difference)."""
    from baretether.environment.time import elements_to_state
    from baretether.mission.context import MissionContext
    from baretether.mission.deorbit import run_dromo
    from baretether.studies.drag_fit import fit_drag

    m = mission_from_toml(example_text("betsma_manual"), overrides=[
        "models.drag=true", "models.j2=true", "orbit.apogee_altitude_km=380.0",
        "orbit.eccentricity=0.001", "numerics.max_days=30", "satellite.frontal_area_m2=4.0",
        "orbit.final_altitude_km=150"])  # fmt: skip
    c = run_dromo(m, context=MissionContext.build(m, natural=True)).columns
    history = []
    for day in (0.0, 10.0, 20.0, 30.0):
        k = int(np.argmin(np.abs(c["time_days"] - day)))
        names = ("inclination_deg", "raan_deg", "arg_perigee_deg", "true_anomaly_deg")
        angles = [math.radians(c[n][k]) for n in names]
        r, v = elements_to_state(c["semi_major_axis_km"][k] * 1e3, c["eccentricity"][k], *angles)
        when = m.start + timedelta(seconds=float(c["time_s"][k]))
        history.append(ElementSet("99999", when, tuple(r), tuple(v)))
    fit = fit_drag(m, history)
    assert fit.area_m2 == pytest.approx(4.0, rel=0.02)
    assert len(fit.pair_coefficients_m2_kg) == 3
    assert "frontal_area_m2 = " in fit.snippet()


def test_fit_drag_command_reports_a_history_without_decay(tmp_path) -> None:
    """Element sets with the same mean motion (no decay between them: a manoeuvre or noise)
    get one clear line and exit code 2, on the command line and as a mission's drag history."""
    from typer.testing import CliRunner

    from baretether.cli import app

    path = tmp_path / "h.tle"
    path.write_text(tle_text(element_sets([0.0, 20.0])))
    result = CliRunner().invoke(app, ["fit-drag", str(path)])
    assert result.exit_code == 2
    assert "no drag area explains it" in result.output or "does not converge" in result.output
    mission = tmp_path / "m.toml"
    mission.write_text(
        example_text("betsma_manual").replace(
            "mass_kg = 500.0", f'mass_kg = 500.0\ndrag_history_file = "{path.name}"'
        )
    )
    result = CliRunner().invoke(app, ["deorbit", str(mission), "--project", str(tmp_path)])
    assert result.exit_code == 2 and "satellite.drag_history_file" in result.output
