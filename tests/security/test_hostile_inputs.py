"""Hostile inputs other than named files, from the probe of issue 43 ("Why"): nesting that
exhausted the stack, damaged run folders, run folders claimed twice, orphaned workers, the
web's 500s, a disk budget passed while a job runs, the API's unbounded arguments and the
smaller items. Each test reproduces one item; the message or exit code it checks is the
refusal the issue asks for (one clean line, exit code 2, a 4xx)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from baretether.cli import app
from baretether.errors import MissionError
from baretether.examples import example_text

runner = CliRunner()


def _clean(result, code: int = 2) -> str:
    assert result.exit_code == code, result.output
    assert "Traceback" not in result.output
    return result.output


# --- nesting ------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "text",
    [
        "a = " + "[" * 10_000 + "]" * 10_000,  # 10k-deep array: tomllib's RecursionError
        "[" + ".".join(["a"] * 5000) + "]\n",  # a 5000-part header: toml_io._deep_copy's
        "a = " + "{b = " * 3000 + "1" + "}" * 3000,  # a 3000-deep inline table
    ],
    ids=["deep-array", "long-header", "deep-inline-table"],
)
def test_deeply_nested_toml_is_one_line(tmp_path: Path, text: str) -> None:
    path = tmp_path / "deep.toml"
    path.write_text(text)
    assert "nested deeper" in _clean(runner.invoke(app, ["validate", str(path)]))


def test_a_deeply_nested_override_is_one_line(manual_file: Path) -> None:
    deep = "[" * 5000 + "1" + "]" * 5000
    result = runner.invoke(app, ["validate", str(manual_file), "--set", f"tether.length_km={deep}"])
    assert "nested deeper" in _clean(result)


def test_an_override_with_a_line_break_is_refused(manual_file: Path) -> None:
    """`--set 'a=1\\n[satellite]…'` used to drop what followed the newline silently."""
    result = runner.invoke(
        app, ["validate", str(manual_file), "--set", "tether.length_km=3\n[satellite]\nmass_kg=1"]
    )
    assert "line break" in _clean(result)


def test_the_unknown_key_message_has_its_separator(manual_file: Path) -> None:
    result = runner.invoke(app, ["validate", str(manual_file), "--set", "tether.bogus=1"])
    assert "unknown key. Allowed here:" in _clean(result)


def test_a_tle_epoch_of_day_400_is_refused() -> None:
    from baretether.tle import checksum, parse_tle

    line1 = "1 28057U 03049A   06400.78615833  .00000060  00000-0  35940-4 0  183"
    line2 = "2 28057  98.4283 247.6961 0000884  88.1964 271.9322 14.3547808014055"
    lines = [line1 + str(checksum(line1)), line2 + str(checksum(line2))]
    with pytest.raises(ValueError, match="day of year is 400"):
        parse_tle(lines)


# --- damaged run folders ------------------------------------------------------------------------

DAMAGED_FILES = {
    "truncated-json": '{"status": "final-altitude", "deorbit_ti',
    "binary": bytes(range(256)) * 8,
    "empty": "",
    "a-list": "[1, 2, 3]",
    "deep": "[" * 100_000 + "]" * 100_000,
    "partial": '{"status": "final-altitude"}',
}
DAMAGED_HISTORIES = {
    "truncated": "time_s,time_days,altitude_km\n0,0,800\n1,",
    "binary": bytes(range(256)) * 8,
    "empty": "",
    "header-only": "time_s,time_days,altitude_km\n",
    "text-in-numbers": "time_s,time_days,altitude_km\n0,0,eight hundred\n",
}


def _run_folder(tmp_path: Path, summary: str | bytes, history: str | bytes) -> Path:
    run = tmp_path / "run_0001"
    run.mkdir(exist_ok=True)
    (run / "mission.toml").write_text(example_text("betsma_manual"))
    for name, content in (("summary.json", summary), ("history.csv", history)):
        path = run / name
        if isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content)
    return run


GOOD_HISTORY = "time_s,time_days,altitude_km\n0,0,800\n86400,1,799\n"


@pytest.mark.parametrize("damage", list(DAMAGED_FILES))
def test_show_plot_report_on_a_damaged_summary(tmp_path: Path, damage: str) -> None:
    run = _run_folder(tmp_path, DAMAGED_FILES[damage], GOOD_HISTORY)
    for command in ("show", "plot", "report"):
        result = runner.invoke(app, [command, str(run)])
        if damage == "partial" and command in ("show", "report"):
            assert result.exit_code in (0, 2) and "Traceback" not in result.output
            continue
        _clean(result)


@pytest.mark.parametrize("damage", list(DAMAGED_HISTORIES))
def test_plot_and_export_on_a_damaged_history(tmp_path: Path, damage: str) -> None:
    summary = json.dumps({"status": "final-altitude", "integrator": "dromo"})
    run = _run_folder(tmp_path, summary, DAMAGED_HISTORIES[damage])
    assert "history.csv" in _clean(runner.invoke(app, ["plot", str(run)]))
    _clean(runner.invoke(app, ["export", str(run)]))


def test_plot_of_a_batch_without_cases(tmp_path: Path) -> None:
    """A compliance folder without cases/ used to end in a ZeroDivisionError."""
    folder = _run_folder(tmp_path, json.dumps({"kind": "cmp", "total_cases": 3}), "")
    (folder / "history.csv").unlink()
    assert "no finished cases" in _clean(runner.invoke(app, ["plot", str(folder)]))


@pytest.mark.parametrize(
    "content",
    ['{"case": 9}', "", b"\x00\xff\xfe" * 10, "[1]", '{"case": 2, "status": 1}'],
    ids=["no-keys", "empty", "binary", "a-list", "another-case"],
)
def test_a_damaged_case_file_names_itself(tmp_path: Path, content: str | bytes) -> None:
    """`--resume` with a damaged case file used to end in KeyError or "Expecting value"
    without the file's name: the case rows are read by runs.collect."""
    from baretether.io.results import RunFolderError
    from baretether.io.runs import collect

    folder = tmp_path / "mc_0001"
    (folder / "cases").mkdir(parents=True)
    path = folder / "cases" / "case_0009.json"
    path.write_bytes(content if isinstance(content, bytes) else content.encode())
    with pytest.raises(RunFolderError, match=r"case_0009\.json"):
        collect(folder)
    summary = {"kind": "scan", "total_cases": 10, "parameters": []}
    (folder / "summary.json").write_text(json.dumps(summary))
    (folder / "mission.toml").write_text(example_text("betsma_manual"))
    assert "case_0009.json" in _clean(runner.invoke(app, ["show", str(folder)]))


def test_a_damaged_plan_is_refused_on_resume(tmp_path: Path) -> None:
    from baretether.config import mission_from_toml
    from baretether.io.results import RunFolderError
    from baretether.io.runs import prepare_batch_folder
    from baretether.studies.scan import grid_cases

    mission = mission_from_toml(example_text("betsma_manual"))
    cases = grid_cases([("tether.length_km", [2.0, 3.0])])
    folder = tmp_path / "scan_0001"
    prepare_batch_folder(folder, mission, cases, False, "scan")
    for damage in ("", "[1]", '{"cases": 2, "overrides": 3}', '{"cases": 2, "overrides": [1]}'):
        (folder / "plan.json").write_text(damage)
        with pytest.raises(RunFolderError):
            prepare_batch_folder(folder, mission, cases, True, "scan")


def test_export_does_not_replace_an_export(tmp_path: Path) -> None:
    run = _run_folder(tmp_path, "{}", GOOD_HISTORY)
    (run / "F_Orbit_0000.dat").write_text("an earlier export\n")
    assert "--force" in _clean(runner.invoke(app, ["export", str(run)]))
    assert (run / "F_Orbit_0000.dat").read_text() == "an earlier export\n"


# --- run folders claimed once -------------------------------------------------------------------

CLAIMER = textwrap.dedent(
    """
    import sys, time
    from pathlib import Path
    from baretether.io.results import RunFolderError, chosen_run_folder
    try:
        chosen_run_folder(Path(sys.argv[1]), force=sys.argv[2] == "force")
    except RunFolderError as exc:
        print("refused:", exc, flush=True)
        sys.exit(2)
    print("claimed", flush=True)
    time.sleep(float(sys.argv[3]))
    """
)


@pytest.mark.parametrize("force", ["no", "force"])
def test_two_runs_into_one_folder(tmp_path: Path, force: str) -> None:
    """Two `deorbit --out X` started together used to both exit 0 into one folder: the claim
    (exclusive create, then a lock held while the run lives) lets one of them in."""
    out = tmp_path / "X"
    procs = [
        subprocess.Popen(
            [sys.executable, "-c", CLAIMER, str(out), force, "2"],
            stdout=subprocess.PIPE,
            text=True,
        )
        for _ in range(2)
    ]
    outputs = [p.communicate(timeout=60)[0] for p in procs]
    codes = sorted(p.returncode for p in procs)
    assert codes == [0, 2], outputs
    assert any("another run" in o for o in outputs)
    # the first has ended: its lock is gone, --force may reuse the folder, a plain run not
    again = subprocess.run(
        [sys.executable, "-c", CLAIMER, str(out), "no", "0"], capture_output=True, text=True
    )
    assert again.returncode == 2 and "not empty" in again.stdout
    forced = subprocess.run(
        [sys.executable, "-c", CLAIMER, str(out), "force", "0"], capture_output=True, text=True
    )
    assert forced.returncode == 0, forced.stdout


# --- workers that die with their parent ---------------------------------------------------------


def _pids_alive(pids: list[int]) -> list[int]:
    alive = []
    for pid in pids:
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            continue
        stat = Path(f"/proc/{pid}/stat")
        if stat.exists() and stat.read_text().split(")")[-1].split()[0] == "Z":
            continue  # a zombie waiting for its reaper is dead
        alive.append(pid)
    return alive


PARENT = textwrap.dedent(
    """
    import os, sys, time
    from baretether.pools import process_pool

    def pid(_):
        time.sleep(0.3)
        return os.getpid()

    pool = process_pool(2)
    print(" ".join(map(str, sorted(set(pool.map(pid, range(8)))))), flush=True)
    pool.submit(time.sleep, 600)
    time.sleep(600)
    """
)


def _orphans_after_killing(script: str, wait_s: float) -> list[int]:
    """Start ``script`` (it prints the pids of its worker processes on one line), SIGKILL it,
    and return those of its workers still alive ``wait_s`` later."""
    parent = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    assert parent.stdout is not None
    workers = [int(p) for p in parent.stdout.readline().split()]
    assert workers and _pids_alive(workers) == workers, "no worker processes seen"
    parent.send_signal(signal.SIGKILL)
    parent.wait(10)
    deadline = time.monotonic() + wait_s
    while _pids_alive(workers) and time.monotonic() < deadline:
        time.sleep(0.1)
    return _pids_alive(workers)


@pytest.mark.skipif(not hasattr(signal, "SIGKILL"), reason="POSIX signals")
def test_pool_workers_die_with_a_killed_parent() -> None:
    """`kill -9` of a `compliance --workers 2` used to leave both workers alive (PPID 1)."""
    assert _orphans_after_killing(PARENT, 10.0) == []


DASK_PARENT = textwrap.dedent(
    """
    import os, time
    from distributed import Client, LocalCluster
    from baretether.dask_watch import register_parent_watch

    cluster = LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                           host="127.0.0.1", dashboard_address=None)
    client = Client(cluster)
    register_parent_watch(client)
    client.submit(os.getpid).result()
    import psutil
    children = [p.pid for p in psutil.Process().children(recursive=True)]
    print(" ".join(map(str, children)), flush=True)
    time.sleep(600)
    """
)


@pytest.mark.slow
def test_dask_local_workers_die_with_a_killed_parent() -> None:
    """The same for `--dask-local`: its nannies and their workers."""
    pytest.importorskip("distributed")
    pytest.importorskip("psutil")
    assert _orphans_after_killing(DASK_PARENT, 20.0) == []


def test_workers_are_capped_to_the_cases_and_the_cores() -> None:
    from baretether.pools import WORKERS_PER_CORE, capped_workers

    assert capped_workers(16, 2, cores=2) == (2, "--workers 16: 2 started (2 cases)")
    n, note = capped_workers(64, 1000, cores=2)
    assert n == WORKERS_PER_CORE * 2 and note is not None and "per core" in note
    assert capped_workers(2, 1000, cores=2) == (2, None)


# --- the web ------------------------------------------------------------------------------------


@pytest.fixture
def client(tmp_path: Path):
    pytest.importorskip("fastapi")
    from fastapi.testclient import TestClient

    from baretether.web.app import create_app

    project = tmp_path / "project"
    return TestClient(create_app(project), base_url="http://127.0.0.1"), project


def test_long_run_names_are_404(client) -> None:
    """Run names of 300+ characters used to answer 500 (ENAMETOOLONG) on the run routes."""
    http, _ = client
    name = "r" * 300
    for route in (
        f"/api/runs/{name}",
        f"/api/runs/{name}/cases",
        f"/api/runs/{name}/plot/elements",
        f"/api/runs/{name}/file/summary.json",
        f"/api/compare/elements?runs={name}",
    ):
        assert http.get(route).status_code == 404, route


def test_a_deep_upload_is_refused(client) -> None:
    http, _ = client
    reply = http.post("/api/upload", json={"text": "a = " + "[" * 5000 + "]" * 5000})
    assert reply.status_code == 200 and not reply.json()["ok"]
    assert "nested deeper" in reply.text


def test_runs_show_no_server_paths(client, tmp_path: Path) -> None:
    """/api/runs used to show the server's absolute path of the space-weather file."""
    http, project = client
    run = project / "run_0001"
    run.mkdir(parents=True)
    (run / "mission.toml").write_text(example_text("betsma_manual"))
    record = {"file": "/opt/somewhere/private/SW-All.txt", "own": f"{project.resolve()}/x.txt"}
    (run / "summary.json").write_text(json.dumps({"solar_activity": record, "status": "x"}))
    text = http.get("/api/runs").text + http.get("/api/runs/run_0001").text
    assert "/opt/somewhere" not in text and str(project.resolve()) not in text
    assert "SW-All.txt" in text and "<project>/x.txt" in text


def test_the_disk_budget_stops_a_running_job(tmp_path: Path) -> None:
    """`--max-project-mb` used to be checked only at submit (a job wrote 17 MB into 3 MB)."""
    pytest.importorskip("fastapi")
    from baretether.config import mission_from_toml
    from baretether.web.worker import run_job

    mission = mission_from_toml(example_text("betsma_manual"))
    folder = tmp_path / "run_0001"
    folder.mkdir()
    outcome = run_job(
        "deorbit",
        mission,
        {},
        folder,
        on_progress=lambda _report: None,
        should_stop=lambda: False,
        over_budget=lambda: "the project holds 17 MB of runs (at most 3 MB)",
    )
    assert outcome.status == "failed" and "at most 3 MB" in (outcome.error or "")


def test_serve_refuses_no_token_with_a_token() -> None:
    pytest.importorskip("fastapi")
    result = runner.invoke(app, ["serve", "--no-token", "--token", "x" * 20])
    assert "exclude each other" in _clean(result)


# --- the Python API -----------------------------------------------------------------------------


@pytest.mark.parametrize("risk", [2, -1, float("nan"), "0.1"])
def test_optimize_bounds_its_risk(risk) -> None:
    import baretether as bt

    with pytest.raises(ValueError, match="risk"):
        bt.optimize(bt.example("betsma_manual"), risk=risk)


def test_scan_takes_one_key_as_a_string() -> None:
    """bt.scan(m, "tether.…") used to split the string into characters."""
    import baretether as bt

    with pytest.raises(MissionError, match=r"tether\.nope"):
        bt.scan(bt.example("betsma_manual"), "tether.nope=1:2:1")


def test_deorbit_of_toml_text_that_is_not_toml() -> None:
    import baretether as bt

    with pytest.raises(MissionError, match="not valid TOML"):
        bt.deorbit("[[[ not toml")


def test_an_unknown_figure_is_refused_before_the_run() -> None:
    import baretether as bt

    start = time.monotonic()
    with pytest.raises(ValueError, match="nope"):
        bt.deorbit(bt.example("betsma_manual"), figures=["nope"])
    assert time.monotonic() - start < 5.0  # refused, not flown
