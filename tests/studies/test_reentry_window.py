"""The re-entry window of a run with a fitted drag, the satellite-only natural decay and the
fit-drag command (issue 44, items 2 and 5).

Sources: the window's ends are checked against runs of the same model at the stated quantiles
(a natural decay's time depends on C_D A/M × ρ alone, so the 5 % and 95 % runs are exact
quantiles: a property of the model, not a tuned number);"""

from __future__ import annotations

import json
import math

import pytest
from typer.testing import CliRunner

from baretether.cli import app
from baretether.config import mission_from_toml
from baretether.examples import example_text

runner = CliRunner()
LOW_ORBIT = [
    "models.drag=true",
    'numerics.integrator="averaged"',
    "orbit.apogee_altitude_km=400.0",
    "orbit.eccentricity=0.0",
    "orbit.final_altitude_km=250.0",
]
"""The manual's satellite from a 400 km circular orbit (2013: inside the observed record)."""


def test_the_window_brackets_the_run_at_the_stated_quantiles() -> None:
    """σ = 0.1 on ln A: the window's ends are the runs at A e^(∓1.645 σ) (exactly: a hindcast
    inside the record has no solar part), the central time inside, the dates from the start."""
    from baretether.mission.deorbit import run_natural
    from baretether.mission.reentry_window import reentry_window

    m = mission_from_toml(example_text("betsma_manual"), overrides=LOW_ORBIT)
    central = run_natural(m).reentry_time_days
    w = reentry_window(m, central, 0.1)
    low, high = w["reentry_time_days_interval"]
    area = m.satellite.area_m2
    for value, factor in ((low, math.exp(1.645 * 0.1)), (high, math.exp(-1.645 * 0.1))):
        run = mission_from_toml(example_text("betsma_manual"), overrides=[
            *LOW_ORBIT, f"satellite.frontal_area_m2={area * factor!r}"])  # fmt: skip
        assert value == pytest.approx(run_natural(run).reentry_time_days, rel=1e-9)
    assert low < central < high
    assert 0.8 < low / central < 0.9 and 1.1 < high / central < 1.25  # T ∝ 1/B roughly
    assert w["reentry_window"]["solar"].startswith("the observed record")
    assert w["reentry_date_interval"][0] < w["reentry_date"] < w["reentry_date_interval"][1]


def test_a_stated_air_density_sigma_widens_the_window_in_quadrature() -> None:
    """σ_A = 0.1 and uncertainty.air_density_sigma = 0.1: the natural decay depends on A ρ
    alone, so the window's ends are the runs at A e^(∓1.645 √(0.1² + 0.1²))."""
    from baretether.mission.deorbit import run_natural
    from baretether.mission.reentry_window import reentry_window

    stated = [*LOW_ORBIT, "uncertainty.air_density_sigma=0.1"]
    m = mission_from_toml(example_text("betsma_manual"), overrides=stated)
    w = reentry_window(m, run_natural(m).reentry_time_days, 0.1)
    area, sigma = m.satellite.area_m2, math.hypot(0.1, 0.1)
    for value, sign in zip(w["reentry_time_days_interval"], (1.0, -1.0), strict=True):
        scaled = f"satellite.frontal_area_m2={area * math.exp(sign * 1.645 * sigma)!r}"
        run = mission_from_toml(example_text("betsma_manual"), overrides=[*LOW_ORBIT, scaled])
        assert value == pytest.approx(run_natural(run).reentry_time_days, rel=1e-6)


def test_a_cubesat_decays_naturally_and_its_tape_is_refused_only_where_it_flies(
    tmp_path,
) -> None:
    """Issue 44, item 5: a 1 kg cubesat with the manual's 4 kg tape in its file: `deorbit
    --natural` runs (no tape flies) and reports the window of its frontal_area_sigma; the
    tethered run is refused with exit code 2, naming both masses; validate warns."""
    path = tmp_path / "m.toml"
    path.write_text(example_text("betsma_manual"))
    items = [*LOW_ORBIT, "satellite.mass_kg=1.0", "satellite.frontal_area_m2=0.01",
             "satellite.frontal_area_sigma=0.1"]  # fmt: skip
    sets = [x for item in items for x in ("--set", item)]
    project = str(tmp_path / "p")
    alone = runner.invoke(app, ["deorbit", str(path), "--natural", "--project", project, *sets])
    assert alone.exit_code == 0, alone.output
    assert "90 % window" in alone.output
    summary = json.loads((tmp_path / "p" / "run_0001" / "summary.json").read_text())
    low, high = summary["reentry_time_days_interval"]
    assert low < summary["reentry_time_days"] < high
    assert summary["conductive_mass_ratio"] == 0.0 and "masses" not in summary  # no tape flies
    tethered = runner.invoke(app, ["deorbit", str(path), "--project", project, *sets])
    assert tethered.exit_code == 2
    assert "heavier than the satellite" in tethered.output and "Traceback" not in tethered.output
    checked = runner.invoke(app, ["validate", str(path), *sets])
    assert checked.exit_code == 0 and "only its natural decay" in checked.output


def satellite_only_text() -> str:
    """The manual's example without its [tether] section: the satellite alone."""
    text = example_text("betsma_manual")
    start = text.index("[tether]")
    end = text.index("\n[", start + 1)
    return text[:start] + text[end + 1 :]


def test_a_satellite_only_mission_runs_its_natural_decay(tmp_path) -> None:
    """Issue 44, item 5: a mission file without [tether] is the satellite alone. `deorbit` runs
    its natural decay, equal to `deorbit --natural` of the same satellite with a tape in its
    file (the tape does not fly in either: no cut, no kit, no Γ, the natural figures only).
    What needs a tape (a comparison, an optimization, a compliance study) is refused with exit
    code 2 naming [tether], never a traceback; validate says what the file is."""
    from baretether.config import mission_to_toml

    bare = tmp_path / "bare.toml"
    bare.write_text(satellite_only_text())
    taped = tmp_path / "taped.toml"
    taped.write_text(example_text("betsma_manual"))
    sets = [x for item in LOW_ORBIT for x in ("--set", item)]
    project = str(tmp_path / "p")
    alone = runner.invoke(app, ["deorbit", str(bare), "--project", project, "--plots", *sets])
    assert alone.exit_code == 0, alone.output
    assert "natural decay (the satellite alone)" in alone.output
    first = tmp_path / "p" / "run_0001"
    summary = json.loads((first / "summary.json").read_text())
    assert summary["run"] == "natural decay" and summary["status"] == "reentered"
    assert summary["expected_cuts"] == 0.0 and summary["tether_system_mass_kg"] == 0.0
    assert "stability" not in summary and "masses" not in summary
    assert sorted(p.stem for p in first.glob("*.png")) == ["elements", "environment", "orbit"]
    same = runner.invoke(app, ["deorbit", str(taped), "--natural", "--project", project, *sets])
    assert same.exit_code == 0, same.output
    other = json.loads((tmp_path / "p" / "run_0002" / "summary.json").read_text())
    assert summary["reentry_time_days"] == pytest.approx(other["reentry_time_days"], rel=1e-12)
    for command in (["deorbit", "--compare-natural"], ["optimize"], ["compliance"]):
        refused = runner.invoke(app, [*command, str(bare), "--project", project, *sets])
        assert refused.exit_code == 2, (command, refused.output)
        assert "tether" in refused.output and "Traceback" not in refused.output
    checked = runner.invoke(app, ["validate", str(bare)])
    assert checked.exit_code == 0 and "no [tether]" in checked.output
    m = mission_from_toml(bare.read_text())
    assert m.tether is None and "[tether]" not in mission_to_toml(m)
    assert mission_from_toml(mission_to_toml(m)) == m
