"""The Python API (baretether.api, issue 17): missions from a Mission, a path or text with
overrides; results with a summary, a pandas history, matplotlib figures and the CLI's folder;
exceptions, not error keys. The numbers are the CLI's own (same functions underneath): the test
checks the API gives the same, and the documented example script runs."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import baretether as bt
from baretether.examples import example_text
from baretether.io.results import read_result

SHORT = ['numerics.integrator="circular"', 'numerics.stop="time"']


@pytest.fixture(scope="module")
def run() -> bt.DeorbitRun:
    return bt.deorbit(bt.example("betsma_manual"), overrides=[*SHORT, "numerics.max_days=15.0"])


def test_missions_from_a_mission_a_path_or_text(tmp_path: Path) -> None:
    text = example_text("betsma_manual")
    path = tmp_path / "m.toml"
    path.write_text(text)
    from_text = bt.load_mission(text, ["tether.length_km=3.0"])
    from_path = bt.load_mission(path, ["tether.length_km=3.0"])
    from_mission = bt.load_mission(bt.example(), ["tether.length_km=3.0"])
    assert from_text == from_path == from_mission
    assert from_text.tether.length_m == 3000.0
    with pytest.raises(bt.MissionError, match=r"tether\.width_cm"):
        bt.load_mission(text, ["tether.width_cm=-1"])
    with pytest.raises(ValueError, match="must be one of"):
        bt.example("nope")


def test_deorbit_result(run: bt.DeorbitRun, tmp_path: Path) -> None:
    assert run.summary["status"] == "time-limit"
    assert run.summary["deorbit_time_days"] == pytest.approx(15.0, abs=0.05)
    history = run.history
    assert type(history).__name__ == "DataFrame" and len(history) == len(
        run.result.columns["time_s"]
    )
    assert {"time_days", "mean_altitude_km", "I_av_A", "expected_cuts"} <= set(history.columns)
    figure = run.plot("electrical")
    assert len(figure.axes) >= 4 and all(ax.lines for ax in figure.axes if ax.get_visible())
    folder = run.save(tmp_path / "project", figures=("mass",))
    name, saved = read_result(folder)
    assert name == "summary.json"
    assert saved["deorbit_time_days"] == run.summary["deorbit_time_days"]
    assert {p.name for p in folder.iterdir()} >= {
        "mission.toml", "history.csv", "summary.json", "run.log", "mass.png"
    }  # fmt: skip


def test_optimize_raises_for_an_impossible_grid() -> None:
    grid = [
        'optimization.parameters=["thickness"]',
        "optimization.thickness_um={min = 50.0, max = 10000.0, step = 4950.0}",
        "tether.width_cm=0.5",
    ]
    with pytest.raises(ValueError, match="larger than a width"):
        bt.optimize(bt.example(), grid)


def test_the_documented_example_runs(tmp_path: Path) -> None:
    script = Path(__file__).parent.parent / "docs" / "examples" / "from_python.py"
    out = subprocess.run(
        [sys.executable, str(script), str(tmp_path)], capture_output=True, text=True, check=True
    ).stdout
    assert "reentered" in out and "run folder:" in out
    assert (tmp_path / "electrical.png").exists() and list(tmp_path.glob("run_*/summary.json"))


def test_the_readme_one_liner_and_a_typed_summary(run: bt.DeorbitRun) -> None:
    """Issue 17's "done when": ``r.summary.deorbit_time_days`` and ``r.history.shape``; the
    typed summary is the record's numbers (summary.json), with units in the names."""
    s = run.summary
    assert s.deorbit_time_days == s["deorbit_time_days"] == run.result.deorbit_time_days
    assert s.survival_probability == pytest.approx(math.exp(-s.expected_cuts))
    assert s.cut_probability == pytest.approx(1.0 - math.exp(-s.expected_cuts))
    assert s.status == "time-limit" and s.integrator == "circular"
    assert run.history.shape[0] == len(run.result.columns["time_s"])


def test_api_and_cli_give_the_same_numbers_and_folder(run: bt.DeorbitRun, tmp_path: Path) -> None:
    """The CLI is a shell over the API: the same mission gives the same summary and files."""
    from typer.testing import CliRunner

    from baretether.cli import app

    path = tmp_path / "m.toml"
    path.write_text(example_text("betsma_manual"))
    sets = [a for o in [*SHORT, "numerics.max_days=15.0"] for a in ("--set", o)]
    result = CliRunner().invoke(app, ["deorbit", str(path), *sets, "--project", str(tmp_path)])
    assert result.exit_code == 0, result.output
    cli_folder = tmp_path / "run_0001"
    api_folder = run.save(tmp_path / "api")
    for name in ("mission.toml", "history.csv", "summary.json"):
        assert (cli_folder / name).read_bytes() == (api_folder / name).read_bytes(), name


def test_scan_and_montecarlo_from_python(tmp_path: Path) -> None:
    """bt.scan and bt.montecarlo: the CLI's batch folders, a table of cases, figures; a bad
    range or an empty [uncertainty] is a ValueError naming it."""
    grid = bt.scan(
        bt.example(),
        ["tether.length_km=2.5:3:0.5"],
        [*SHORT, "numerics.max_days=10.0"],
        project=tmp_path,
        histories=True,
    )
    assert grid.complete and grid.folder.name == "scan_0001" and grid.keys == ["tether.length_km"]
    assert list(grid.table["tether.length_km"]) == [2.5, 3.0]
    assert grid.summary["cases"][1]["deorbit_time_days"] == pytest.approx(10.0, abs=0.05)
    assert (grid.folder / "cases" / "case_0001.csv").exists()
    assert grid.plot().axes and (grid.folder / "scan_curve.png").exists()
    with pytest.raises(ValueError, match="STEP > 0"):
        bt.scan(bt.example(), ["tether.length_km=3:2:0.5"], project=tmp_path)
    with pytest.raises(ValueError, match="uncertainty"):
        bt.montecarlo(bt.example(), 2, project=tmp_path)
    text = example_text("betsma_manual") + (
        '\n[uncertainty]\nseed = 3\n[uncertainty.vary]\n"satellite.mass_kg" = '
        '{distribution = "normal", mean = 500.0, std = 20.0}\n'
    )
    sample = bt.montecarlo(text, 2, [*SHORT, "numerics.max_days=10.0"], project=tmp_path)
    assert sample.folder.name == "mc_0001" and len(sample.table) == 2
    assert sample.summary["probability_reentry_within_5_years"] == 0.0  # time-limited cases


def test_stages_name_the_one_off_steps(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Issue 30, item 1: the API's ``stages`` callback hears every one-off step (the first
    compilation, a cache table's build, the figures) and the reporter it replaced is back
    afterwards."""
    from baretether import cache

    heard: list[str] = []
    monkeypatch.setattr(cache, "kernels_compiled", lambda: False)  # as on a first run
    bt.deorbit(
        bt.example("betsma_manual"),
        [*SHORT, "numerics.max_days=2.0"],
        folder=tmp_path / "run",
        figures=["mass"],
        stages=heard.append,
    )
    assert heard[0] == bt.api.COMPILING
    assert "drawing the run's figures: mass" in heard
    # a cache table's build, relayed while the block runs, and nothing after it
    monkeypatch.setenv("BARETETHER_CACHE", str(tmp_path / "cache"))
    before = cache.set_reporter(None)
    with bt.api.announced(heard.append):
        cache.cached_arrays("stage-test", {"n": 1}, lambda: {"x": np.zeros(3)}, label="test")
    assert heard[-1] == "building the test cache (once)"
    assert cache.set_reporter(before) is None
