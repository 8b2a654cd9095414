"""Scans and Monte Carlo (baretether.studies: the engine, scan, montecarlo): executors agree,
resume loses nothing, the seed fixes the sample."""

from __future__ import annotations

import json
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import pytest

from baretether.config import mission_from_toml, with_overrides
from baretether.examples import example_text
from baretether.io import runs
from baretether.studies import engine as sc
from baretether.studies import montecarlo as mc
from baretether.studies import scan as grid

BASE = ['numerics.integrator="circular"', "orbit.final_altitude_km=600.0"]
TEXT = (
    example_text("betsma_manual")
    + """
[uncertainty]
seed = 7
[uncertainty.vary]
"satellite.mass_kg" = {distribution = "normal", mean = 500.0, std = 20.0}
"tether.hc_potential_drop_V" = {distribution = "uniform", min = 15.0, max = 30.0}
"models.debris_flux_scale" = {distribution = "loguniform", min = 0.5, max = 2.0}
[uncertainty.vary."epoch.start"]
distribution = "uniform-date"
min = "2013-01-01T00:00:00Z"
max = "2013-03-01T00:00:00Z"
"""
)


def _cases():
    return grid.grid_cases([("tether.length_km", [2.5, 3.0]), ("tether.width_cm", [1.0, 1.5])])


BASE_MISSION = mission_from_toml(TEXT, overrides=BASE)


def _run(cases, folder: Path, executor=None, progress=None, resume=False) -> list[dict]:
    """The API's batch loop: the pending cases on the engine, each written as it finishes."""
    todo = runs.pending_cases(folder, cases, resume)
    writer = runs.CaseWriter(folder, len(cases), len(cases) - len(todo), progress)
    sc.run_cases(BASE_MISSION, todo, executor, writer)
    return runs.collect(folder)


def _rows(folder: Path, executor) -> list[dict]:
    return _run(_cases(), folder, executor)


def _numbers(rows):
    return [(r["case"], r["deorbit_time_days"], r["cut_probability"]) for r in rows]


@pytest.mark.slow
def test_same_results_on_every_executor(tmp_path: Path) -> None:
    sc.prewarm(BASE_MISSION)
    serial = _rows(tmp_path / "a", None)
    with ProcessPoolExecutor(max_workers=2) as pool:
        parallel = _rows(tmp_path / "b", pool)
    distributed = pytest.importorskip("distributed")
    with (
        distributed.LocalCluster(
            n_workers=2,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        dask_rows = _rows(tmp_path / "c", client.get_executor())
    assert len(serial) == 4
    assert _numbers(serial) == _numbers(parallel) == _numbers(dask_rows)


def test_interrupted_scan_resumes(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    computed: list[int] = []
    real = sc.run_case

    def counting(mission, case, keep_history=False):
        computed.append(case.index)
        return real(mission, case, keep_history)

    monkeypatch.setattr(sc, "run_case", counting)

    def stop_after_two(done: int, total: int) -> None:
        if done == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        _run(_cases(), tmp_path, progress=stop_after_two)
    assert sorted(computed) == [0, 1]
    assert len(list((tmp_path / "cases").glob("case_*.json"))) == 2
    rows = _run(_cases(), tmp_path, resume=True)
    assert sorted(computed) == [0, 1, 2, 3]  # nothing computed twice
    assert [r["case"] for r in rows] == [0, 1, 2, 3]  # nothing lost


def test_montecarlo_seed(tmp_path: Path) -> None:
    mission = BASE_MISSION
    a = mc.montecarlo_cases(mission, 5)
    b = mc.montecarlo_cases(mission, 5)
    assert [c.overrides for c in a] == [c.overrides for c in b]
    other = mission_from_toml(TEXT.replace("seed = 7", "seed = 8"))
    assert [c.overrides for c in mc.montecarlo_cases(other, 5)] != [c.overrides for c in a]
    for case in a:  # every sample is a valid mission
        m = sc.case_mission(mission, case)
        assert 15.0 <= m.tether.hc_potential_drop_V <= 30.0
        assert 0.5 <= m.models.debris_flux_scale <= 2.0
    rows = _run(a[:2], tmp_path)
    stats = mc.statistics(rows, 1.0)
    assert stats["cases"] == 2 and "probability_reentry_within_1_years" in stats
    assert json.loads((tmp_path / "cases" / "case_0000.json").read_text())["case"] == 0


def test_cli_scan_and_montecarlo(tmp_path: Path) -> None:
    from typer.testing import CliRunner

    from baretether.cli import app

    path = tmp_path / "m.toml"
    path.write_text(TEXT)
    runner = CliRunner()
    common = ["--project", str(tmp_path / "p"), "--workers", "1"]
    for item in BASE:
        common += ["--set", item]
    result = runner.invoke(
        app,
        [
            "scan",
            str(path),
            "--param",
            "tether.length_km=2.5:3:0.5",
            "--param",
            "tether.width_cm=1:1.5:0.5",
            *common,
        ],
    )
    assert result.exit_code == 0, result.output
    folder = tmp_path / "p" / "scan_0001"
    assert (folder / "scan_map.png").exists() and (folder / "histograms.png").exists()
    assert len((folder / "cases.csv").read_text().splitlines()) == 5
    result = runner.invoke(
        app, ["montecarlo", str(path), "--samples", "3", "--deadline-years", "0.5", *common]
    )
    assert result.exit_code == 0, result.output
    summary = json.loads((tmp_path / "p" / "mc_0001" / "summary.json").read_text())
    assert summary["complete"] and "probability_reentry_within_0.5_years" in summary
    again = runner.invoke(app, ["montecarlo", str(path), "--samples", "3", "--resume", *common])
    assert again.exit_code == 0  # everything already done: nothing recomputed
    # issue 18, defect 2: a resume with another --samples would mix two samples: refused
    other = runner.invoke(app, ["montecarlo", str(path), "--samples", "5", "--resume", *common])
    assert other.exit_code == 2 and "holds 3 cases, this run asks for 5" in other.output
    bad = runner.invoke(app, ["scan", str(path), "--param", "tether.length_km=-1:1:1", *common])
    assert bad.exit_code == 2 and "tether.length_km" in bad.output
    plain = tmp_path / "plain.toml"
    plain.write_text(example_text("betsma_manual"))
    empty = runner.invoke(app, ["montecarlo", str(plain), "--samples", "2", *common])
    assert empty.exit_code == 2 and "uncertainty" in empty.output


def test_each_case_draw_is_independent_of_the_sample_size() -> None:
    """Issue 18, defect 2: per-case streams, so the first cases of a 12-sample draw are those of
    a 4-sample draw (the old shared stream shifted them), and adding a key shifts nothing."""
    mission = mission_from_toml(TEXT)
    small = mc.montecarlo_cases(mission, 4)
    large = mc.montecarlo_cases(mission, 12)
    assert [c.inputs for c in small] == [c.inputs for c in large[:4]]
    assert len({tuple(c.inputs.values()) for c in large}) == 12  # distinct draws


def test_a_used_batch_folder_is_resumed_or_refused(tmp_path: Path) -> None:
    """An --out folder that holds a batch is continued with resume, never written over (its old
    cases would mix with the new ones)."""
    from baretether.io.results import RunFolderError

    used = tmp_path / "batch"
    used.mkdir()
    (used / "plan.json").write_text("{}")
    with pytest.raises(RunFolderError, match="not empty"):
        runs.batch_folder(tmp_path, "scan", used)
    assert runs.batch_folder(tmp_path, "scan", used, resume=True) == used
    assert runs.batch_folder(tmp_path, "scan", tmp_path / "new") == tmp_path / "new"


def test_a_case_stopped_midway_stops_the_batch(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A Ctrl-C (or the web page's stop, a SIGINT) inside a case's propagation makes the
    propagator return what it computed as status "interrupted" (mission.chunks): for a batch
    that case is not finished. Its cases before it are kept, it is not written, the next case
    does not start. On the previous main, with one worker, the interrupted case was written as
    a finished one and the batch went on."""
    from baretether.mission import deorbit

    real = deorbit.run_deorbit
    calls: list[int] = []

    def interrupted_second(mission, *args, **kwargs):
        result = real(mission, *args, **kwargs)
        calls.append(1)
        if len(calls) == 2:  # as run_chunks returns on a KeyboardInterrupt
            result.status = "interrupted"
        return result

    monkeypatch.setattr(deorbit, "run_deorbit", interrupted_second)
    short = with_overrides(BASE_MISSION, ['numerics.stop="time"', "numerics.max_days=2.0"])
    writer = runs.CaseWriter(tmp_path, 4)
    with pytest.raises(KeyboardInterrupt):
        sc.run_cases(short, _cases(), None, writer)
    assert len(calls) == 2
    assert [r["case"] for r in runs.collect(tmp_path)] == [0]
    assert sorted(p.name for p in (tmp_path / "cases").glob("case_*.json")) == ["case_0000.json"]
