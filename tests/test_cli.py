"""Command line: exit codes and messages for user errors, example, validate, --set."""

from __future__ import annotations

import io
import json
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest
from typer.testing import CliRunner

from baretether.cli import app
from baretether.config import mission_from_toml
from baretether.examples import example_text

runner = CliRunner()


def test_help() -> None:
    result = runner.invoke(app, ["--help"])
    assert result.exit_code == 0
    assert "validate" in result.output and "example" in result.output


def test_example_to_stdout_is_valid_toml() -> None:
    result = runner.invoke(app, ["example"])
    assert result.exit_code == 0
    assert tomllib.loads(result.stdout)["satellite"]["mass_kg"] == 500.0


def test_example_to_file(tmp_path: Path) -> None:
    target = tmp_path / "m.toml"
    assert runner.invoke(app, ["example", "cryosat", "-o", str(target)]).exit_code == 0
    assert tomllib.loads(target.read_text())["orbit"]["inclination_deg"] == 92.0
    again = runner.invoke(app, ["example", "cryosat", "-o", str(target)])
    assert again.exit_code == 2 and "exists" in again.output


def test_unknown_example() -> None:
    result = runner.invoke(app, ["example", "apollo"])
    assert result.exit_code == 2 and "apollo" in result.output


def test_validate_prints_resolved_values(manual_file: Path) -> None:
    result = runner.invoke(app, ["validate", str(manual_file), "--set", "tether.length_km=3.1"])
    assert result.exit_code == 0, result.output
    assert "valid" in result.output and "3.1" in result.output
    assert "[tether]" in result.output and "µm" in result.output


def test_validate_toml_round_trips(manual_file: Path) -> None:
    result = runner.invoke(app, ["validate", str(manual_file), "--toml"])
    assert result.exit_code == 0
    mission_from_toml(result.stdout)


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--set", "tether.width_cm=0"], "tether.width_cm = 0: must be > 0"),
        (["--set", "orbit.inclination_deg=200"], "orbit.inclination_deg = 200"),
        (["--set", "tether.widht_cm=2"], "did you mean 'width_cm'"),
        (["--set", "tether.width_cm"], "section.key=value"),
        (["--set", "satellite.mass_kg=[1,2]"], "satellite.mass_kg"),
        (["--set", "optimization.length_km=5"], "a [section]"),
        # impossible circuits (issue 16): the field named, the allowed range given
        (
            ["--set", "circuit.element=resistor", "--set", "circuit.supply_voltage_V=20"],
            "belong to element = 'power-supply'",
        ),
        (["--set", "circuit.element=power-supply"], "needs exactly one of supply_voltage_V"),
        (["--set", "circuit.emitter_duty_cycle=0"], "circuit.emitter_duty_cycle = 0: must be > 0"),
        (["--set", "circuit.emitter_duty_cycle=1.5"], "must be ≤ 1"),
        (["--set", "circuit.element=resistor"], "needs resistance_ohm"),
        (["--set", "circuit.supply_power_W=-3"], "circuit.supply_power_W = -3: must be > 0"),
        (["--set", "circuit.mode=active"], "mode = 'active' needs element = 'power-supply'"),
        (["--set", "circuit.mode=bogus"], "circuit.mode"),
        (["--set", "orbit.target_altitude_km=900"], "go with circuit.mode = 'active'"),
        (["--set", "tether.insulated_length_km=5"], "must be less than length_km"),
        (["--set", "tether.hollow_cathodes=0"], "needs models.current = 'lwt'"),
        (["--set", "coating.work_function_eV=0"], "coating.work_function_eV = 0: must be > 0"),
        (
            [
                "--set",
                "models.current=lwt",
                "--set",
                "circuit.element=power-supply",
                "--set",
                "circuit.supply_voltage_V=40",
            ],
            "not yet supported",
        ),
    ],
)
def test_user_errors_exit_2_with_message(manual_file: Path, args: list[str], words: str) -> None:
    result = runner.invoke(app, ["validate", str(manual_file), *args])
    assert result.exit_code == 2
    assert words in result.output
    assert "Traceback" not in result.output


def test_syntax_error_and_missing_file(tmp_path: Path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text("[tether\nlength_km = 1\n")
    result = runner.invoke(app, ["validate", str(bad)])
    assert result.exit_code == 2 and "bad.toml" in result.output and "TOML" in result.output
    result = runner.invoke(app, ["validate", str(tmp_path / "none.toml")])
    assert result.exit_code == 2 and "file not found" in result.output


def test_console_script_exit_code(manual_file: Path) -> None:
    """The installed entry point, as a user runs it: exit code 2 and no traceback on stderr."""
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "baretether.cli",
            "validate",
            str(manual_file),
            "--set",
            "orbit.eccentricity=2",
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2
    assert "orbit.eccentricity = 2" in proc.stderr and "Traceback" not in proc.stderr


@pytest.mark.parametrize(
    ("overrides", "words"),
    [
        (["epoch.start=1955-01-01T00:00:00Z"], "outside the solar-activity record"),
        (["models.space_weather_file=BAD"], "line 3"),
    ],
)
def test_solar_input_errors_exit_2(tmp_path: Path, overrides: list[str], words: str) -> None:
    """An epoch before the record, or a malformed space-weather file: one clear line naming
    the file and line, exit code 2, nothing computed (issue 14)."""
    bad = tmp_path / "SW-All.txt"
    bad.write_text("DATATYPE CssiSpaceWeather\nBEGIN OBSERVED\n1990 01 0x\n")
    mission = tmp_path / "m.toml"
    mission.write_text(runner.invoke(app, ["example"]).stdout)
    sets = [arg for o in overrides for arg in ("--set", o.replace("BAD", f'"{bad}"'))]
    result = runner.invoke(app, ["deorbit", str(mission), "--project", str(tmp_path / "p"), *sets])
    assert result.exit_code == 2, result.output
    assert words in result.output and "Traceback" not in result.output
    assert not (tmp_path / "p").exists()


def test_out_never_overwrites_a_run(tmp_path: Path) -> None:
    """Issue 18, defect 1: --out naming an existing non-empty folder is refused (exit 2, the
    first run's files untouched) unless --force; a file is refused too."""
    mission = tmp_path / "m.toml"
    mission.write_text(runner.invoke(app, ["example"]).stdout)
    run = tmp_path / "p" / "run_0001"
    run.mkdir(parents=True)
    (run / "summary.json").write_text('{"first": true}')
    sets = ["--set", "numerics.max_days=0.01", "--set", 'numerics.stop="time"']
    refused = runner.invoke(app, ["deorbit", str(mission), "--out", str(run), *sets])
    assert refused.exit_code == 2 and "not empty" in refused.output
    assert (run / "summary.json").read_text() == '{"first": true}'
    a_file = tmp_path / "file.txt"
    a_file.write_text("x")
    assert runner.invoke(app, ["optimize", str(mission), "--out", str(a_file)]).exit_code == 2
    forced = runner.invoke(app, ["deorbit", str(mission), "--out", str(run), "--force", *sets])
    assert forced.exit_code == 0, forced.output
    assert '"first": true' not in (run / "summary.json").read_text()


def test_deorbit_draws_figures_only_when_asked(tmp_path: Path) -> None:
    """Issue 19: a deorbit writes its data; figures (matplotlib: ~0.8 s of start-up) only with
    --plots, the same set `baretether plot RUN` draws."""
    mission = tmp_path / "m.toml"
    mission.write_text(runner.invoke(app, ["example"]).stdout)
    sets = ["--set", "numerics.max_days=0.05", "--set", 'numerics.stop="time"']
    plain = runner.invoke(app, ["deorbit", str(mission), "--out", str(tmp_path / "a"), *sets])
    assert plain.exit_code == 0, plain.output
    assert not list((tmp_path / "a").glob("*.png"))
    drawn = runner.invoke(
        app, ["deorbit", str(mission), "--out", str(tmp_path / "b"), "--plots", *sets]
    )
    assert drawn.exit_code == 0, drawn.output
    names = {p.stem for p in (tmp_path / "b").glob("*.png")}
    assert {"mass", "elements", "electrical"} <= names


@pytest.mark.parametrize(
    "spec", ["tether.length_km=nan:nan:1", "tether.length_km=1:inf:1", "tether.length_km=1:2:inf"]
)
def test_scan_rejects_non_finite_ranges(tmp_path: Path, spec: str) -> None:
    """Issue 18, defect 9: NaN or infinite scan ranges get one clear line and exit 2."""
    mission = tmp_path / "m.toml"
    mission.write_text(runner.invoke(app, ["example"]).stdout)
    result = runner.invoke(app, ["deorbit", str(mission), "--scan", spec])
    assert result.exit_code == 2 and "finite" in result.output, result.output


@pytest.mark.slow
def test_ctrl_c_while_writing_keeps_the_results(
    manual_file: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Issue 18, defect 4: a Ctrl-C arriving while the results are written (the reproduction's
    second Ctrl-C) waits until history, summary and plots are on disk; the run exits 130."""
    import os
    import signal

    from baretether.io import results

    original = results.write_history

    def interrupted_write(folder, columns):
        os.kill(os.getpid(), signal.SIGINT)  # Ctrl-C in the middle of the final write
        original(folder, columns)

    monkeypatch.setattr(results, "write_history", interrupted_write)
    out = tmp_path / "run"
    args = [
        "deorbit",
        str(manual_file),
        "--out",
        str(out),
        "--set",
        'numerics.integrator="circular"',
        "--set",
        'numerics.stop="time"',
        "--set",
        "numerics.max_days=3.0",
    ]
    result = runner.invoke(app, args)
    assert result.exit_code == 130, result.output
    assert (out / "history.csv").stat().st_size > 0
    assert (out / "summary.json").exists()
    assert "interrupted" in result.output


def test_optimization_grid_is_checked_only_by_optimize(manual_file: Path) -> None:
    """Issue 18, defect 12: an impossible optimization grid (a 10 mm thickness above a 0.5 cm
    width) does not refuse a validation (nor a deorbit); `optimize` refuses it, naming the grid."""
    grid = [
        "--set",
        'optimization.parameters=["thickness"]',
        "--set",
        "optimization.thickness_um={min = 50.0, max = 10000.0, step = 4950.0}",
        "--set",
        "tether.width_cm=0.5",
    ]
    assert runner.invoke(app, ["validate", str(manual_file), *grid]).exit_code == 0
    result = runner.invoke(app, ["optimize", str(manual_file), *grid])
    assert result.exit_code == 2
    assert "optimization: the grid has a thickness 9950.0 µm larger than a width 0.5 cm" in (
        result.output
    )


def test_a_broken_summary_does_not_break_runs_show_or_report(tmp_path: Path) -> None:
    """Issue 18, defect 9: one invalid summary.json is skipped with a warning by `runs`; `show`
    and `report` name the file and exit 2 (no traceback); a folder without a summary too."""
    project = tmp_path / "p"
    (project / "run_0001").mkdir(parents=True)
    (project / "run_0001" / "summary.json").write_text("{not json")
    (project / "run_0002").mkdir()
    (project / "run_0002" / "summary.json").write_text(
        json.dumps(
            {
                "status": "final-altitude",
                "integrator": "circular",
                "deorbit_time_days": 12.0,
                "cut_probability": 0.01,
                "conductive_mass_ratio": 0.007,
                "max_current_A": 1.2,
            }
        )
    )
    (project / "run_0003").mkdir()
    for k in (1, 2, 3):
        (project / f"run_000{k}" / "mission.toml").write_text(example_text("betsma_manual"))
    listing = runner.invoke(app, ["runs", "--project", str(project)])
    assert listing.exit_code == 0, listing.output
    text = " ".join(listing.output.split())  # rich wraps and truncates to the test's width
    assert "run_0002" in text and "unread" in text and "incompl" in text
    assert "is not readable" in text
    for command in ("show", "report"):
        result = runner.invoke(app, [command, str(project / "run_0001")])
        assert result.exit_code == 2 and "is not readable" in " ".join(result.output.split())
        assert "Traceback" not in result.output
        empty = runner.invoke(app, [command, str(project / "run_0003")])
        assert empty.exit_code == 2 and "has no summary" in empty.output


def test_out_or_project_that_cannot_hold_a_run(manual_file: Path, tmp_path: Path) -> None:
    """Issue 18, defect 9: --project naming a file, --out under a file: exit 2, one line."""
    a_file = tmp_path / "afile"
    a_file.write_text("x")
    for args in (["--project", str(a_file)], ["--out", str(a_file / "run")]):
        result = runner.invoke(app, ["deorbit", str(manual_file), *args])
        assert result.exit_code == 2 and "Traceback" not in result.output
        assert str(a_file) in " ".join(result.output.split()).replace(" ", "") or "afile" in (
            result.output
        )


def test_version() -> None:
    from baretether import __version__

    result = runner.invoke(app, ["--version"])
    assert result.exit_code == 0 and result.output.strip() == f"baretether {__version__}"


def test_words_of_a_time_limited_run_and_its_angle_changes(tmp_path: Path) -> None:
    """A run that hits its time limit says so (not "deorbit time"); the node's and perigee's
    changes are accumulated along the history (unwrapped), so a small drift is small; a start
    far from its TLE's epoch is warned about."""
    import numpy as np

    from baretether import api

    run = api.deorbit(
        bt_example_mission(["numerics.max_days=20", 'numerics.integrator="averaged"'])
    )
    s = run.summary.record
    c = run.result.columns
    for key, col in (
        ("raan_change_deg", "raan_deg"),
        ("arg_perigee_change_deg", "arg_perigee_deg"),
    ):
        unwrapped = np.unwrap(c[col], period=360.0)
        assert s[key] == pytest.approx(unwrapped[-1] - unwrapped[0])
        assert abs(s[key]) < 180.0  # 20 days at 71°: small drifts
    path = tmp_path / "m.toml"
    path.write_text(example_text("betsma_manual"))
    sets = ["--set", "numerics.max_days=20", "--set", 'numerics.integrator="averaged"']
    result = runner.invoke(app, ["deorbit", str(path), "--project", str(tmp_path), *sets])
    assert result.exit_code == 0 and "not reached: the run ended at" in result.output
    assert "not within the run's" in result.output  # nor re-entry
    tle = api.deorbit(
        example_text("tle"), ["epoch.start=2007-06-01T00:00:00Z", "numerics.max_days=5"]
    )
    assert any("days after the TLE's epoch" in w for w in tle.result.warnings)


def bt_example_mission(overrides: list[str]):
    return mission_from_toml(example_text("betsma_manual"), overrides=overrides)


def test_help_summaries_are_not_cut() -> None:
    """Every command's one-line summary fits an 80-column terminal (no "..." in the list)."""
    result = runner.invoke(app, ["--help"], terminal_width=80)
    commands = result.output.split("Commands:")[1]
    assert result.exit_code == 0 and "..." not in commands, commands


def test_misuse_gets_a_clear_refusal(tmp_path: Path) -> None:
    """Issue 31, item 4 (part): `validate /dev/zero` is refused unread (issue 43: not a regular
    file; it used to stop at 10 MiB); `plot` on a run stopped
    between history.csv and summary.json says "incomplete run" (exit 2); the API names a
    source or overrides of the wrong type (one string is not split into characters)."""
    import baretether as bt

    if Path("/dev/zero").exists():
        zero = runner.invoke(app, ["validate", "/dev/zero"])
        assert zero.exit_code == 2 and "not a regular file" in zero.output
    run = tmp_path / "run_0001"
    run.mkdir()
    (run / "history.csv").write_text("time_s,time_days\n0,0\n")
    (run / "mission.toml").write_text(example_text("betsma_manual"))
    result = runner.invoke(app, ["plot", str(run)])
    assert result.exit_code == 2 and "incomplete run" in result.output
    for bad in (None, 123, b"x", ""):
        with pytest.raises(TypeError, match="source"):
            bt.load_mission(bad)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="overrides"):
        bt.load_mission(bt.example(), "tether.length_km=3")  # type: ignore[arg-type]


def test_a_scan_table_fits_80_columns_with_units() -> None:
    """Issue 30, item 4: the scan table fits an 80-column terminal, every header with its unit
    (the scanned keys' from their names) and nothing cut ("…")."""
    from types import SimpleNamespace

    from rich.console import Console

    from baretether.cli import batch, common

    rows = [
        {"case": k, "orbit.inclination_deg": 60.0 + 40 * (k // 3),
         "tether.length_km": 2.0 + k % 3, "deorbit_time_days": 131.4, "cut_probability": 0.013,
         "reentry_time_days": 140.2,
         "conductive_mass_ratio": 0.0054, "tether_system_mass_ratio": 0.0228,
         "max_current_A": 1.95, "max_voltage_V": 174.0, "status": "reentered"}
        for k in range(6)
    ]  # fmt: skip
    from baretether.studies.registry import STUDIES

    run = SimpleNamespace(kind="scan", rows=rows, total_cases=6, folder=Path("scan_0001"),
                          keys=["orbit.inclination_deg", "tether.length_km"],
                          study=STUDIES["scan"], summary={"total_cases": 6})  # fmt: skip
    narrow = Console(width=80, record=True, file=io.StringIO())
    saved, common.console = common.console, narrow
    batch.console = narrow
    try:
        batch.print_batch(run)
    finally:
        common.console = batch.console = saved
    text = narrow.export_text()
    assert max(len(line) for line in text.splitlines()) <= 80
    assert "…" not in text
    for unit in ("[deg]", "[km]", "[days]", "[%]", "[A]", "[V]"):
        assert unit in text
    assert text.count("reentered") == 6  # issue 38: the status is the re-entry


def test_show_gives_percentiles_their_quantitys_unit(tmp_path: Path) -> None:
    """Issue 30, item 4: `show mc_NNNN` prints the deorbit-time percentiles in days and the
    cut-probability percentiles in % (they were bare fractions beside rows in %)."""
    folder = tmp_path / "mc_0001"
    folder.mkdir()
    (folder / "mission.toml").write_text(example_text("betsma_manual"))
    summary = {"kind": "mc", "complete": True, "total_cases": 3, "finished_cases": 3,
               "deorbit_time_days_percentiles": {"p5": 162.91, "p50": 250.27},
               "cut_probability_percentiles": {"p5": 0.024159, "p50": 0.0296097}}  # fmt: skip
    (folder / "summary.json").write_text(json.dumps(summary))
    result = runner.invoke(app, ["show", str(folder)], env={"COLUMNS": "100"})
    assert result.exit_code == 0, result.output
    lines = {" ".join(line.split()) for line in result.output.splitlines()}
    assert any("percentiles: p5" in x and "162.9" in x and x.endswith("days") for x in lines)
    assert any("cut probability percentiles: p50" in x and "2.961" in x and x.endswith("%")
               for x in lines)  # fmt: skip


def test_user_text_is_printed_as_written(tmp_path) -> None:
    """Issue 42, item 5: rich turned ":100:" in a user's path into an emoji, and a "[...]" in
    it into markup; the CLI prints user text as written."""
    from baretether.examples import example_text

    path = tmp_path / "run:100:[bold].toml"
    path.write_text(example_text("betsma_manual"))
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 0, result.output
    assert "run:100:[bold].toml" in result.output and "💯" not in result.output


def test_validate_gives_the_steps_unit_and_says_default(tmp_path) -> None:
    """Issue 42, item 5: `validate` printed "step 0.4" with no unit and no "default" (the
    integrator fills it in): DROMO's step is Δσ in rad, the averaged model's Δt in s."""
    from baretether.examples import example_text

    path = tmp_path / "m.toml"
    path.write_text(example_text("betsma_manual"))
    dromo = runner.invoke(app, ["validate", str(path)])
    line = next(x for x in dromo.output.splitlines() if x.startswith("step "))
    assert "0.4" in line and "rad" in line and "default" in line
    averaged = runner.invoke(
        app, ["validate", str(path), "--set", 'numerics.integrator="averaged"']
    )
    line = next(x for x in averaged.output.splitlines() if x.startswith("step "))
    assert "432000" in line and " s " in f"{line} " and "default" in line


def test_runs_reads_at_80_columns_with_the_mission_file(tmp_path: Path) -> None:
    """Issue 42, item 5: `runs` at 80 columns shows what each folder is and its result in
    words, none truncated ("integrat…", "complian…" on the previous main), with the mission
    file the run was started from (run.log's command) and the cut probability named P_cut
    (it is 1 − e^(−N_c), not the expected number of cuts N_c)."""
    from baretether.io import results, runs
    from baretether.studies.registry import STUDIES

    project = tmp_path / "p"
    run = project / "run_0001"
    run.mkdir(parents=True)
    (run / "mission.toml").write_text(example_text("betsma_manual"))
    (run / "run.log").write_text("2026-12-24T13:11:37Z deorbit /home/me/cbers_tape.toml\n")
    summary = {
        "status": "reentered",
        "integrator": "circular",
        "deorbit_time_days": 196.6,
        "cut_probability": 0.031,
        "conductive_mass_ratio": 0.00742,
        "max_current_A": 1.89,
    }
    (run / "summary.json").write_text(json.dumps(summary))  # fmt: skip
    folder = results.new_run_folder(project, "cmp")
    results.write_mission(folder, mission_from_toml(example_text("betsma_manual")))
    rows = [{"case": k, "deorbit_time_days": 200.0, "reentry_time_days": 230.0,
             "status": "reentered", "expected_cuts_to_reentry": 0.02,
             "cut_probability_to_reentry": 0.0198, "cuts": 0, "natural_deorbit_time_days": 9132.0,
             "natural_reentry_time_days": None, "natural_status": "time-limit",
             "first_cut_days": None, "kept_length_km": None, "expected_collisions_1cm": 1e-3,
             "expected_collisions_10cm": 1e-4, "natural_expected_collisions_1cm": 1e-2,
             "natural_expected_collisions_10cm": 1e-3}
            for k in range(4)]  # fmt: skip
    runs.write_batch_results(folder, STUDIES["cmp"], [], rows, 4, True)
    listing = CliRunner().invoke(app, ["runs", "--project", str(project)], env={"COLUMNS": "80"})
    assert listing.exit_code == 0, listing.output
    assert max(len(line) for line in listing.output.splitlines()) <= 80
    assert "…" not in listing.output
    text = " ".join(listing.output.split())
    assert "cbers_tape.toml" in text and "deorbit (circular)" in text
    assert "compliance, 4 of 4" in text and "P_cut 3." in text
