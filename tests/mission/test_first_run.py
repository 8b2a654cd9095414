"""The first run's set-up (issue 40, item 3): a mission flown without drag that descends to
re-entry (drag on below its final altitude) has its atmosphere tables built by a process of
their own while it compiles and flies; a process that needs an entry being built elsewhere
names the wait."""

from __future__ import annotations

import pytest

from baretether import cache
from baretether.config import mission_from_toml
from baretether.examples import example_text
from baretether.mission import context


@pytest.mark.parametrize(
    ("overrides", "started"),
    [
        ([], True),  # the manual's example: no drag down to 350 km, then the descent
        (["models.drag=true"], False),  # its own tables are built as it starts
        (["orbit.reentry_altitude_km=350.0"], False),  # no descent below the final altitude
    ],
)
def test_tables_for_the_descent_start_building_at_once(
    monkeypatch: pytest.MonkeyPatch, overrides: list[str], started: bool
) -> None:
    calls: list[bool] = []
    monkeypatch.setattr(context, "build_tables_in_background", lambda: calls.append(True))
    m = mission_from_toml(example_text("betsma_manual"), overrides=overrides)
    context.MissionContext.build(m, window_days=1.0)
    assert bool(calls) is started


def test_a_wait_for_another_build_is_named(tmp_path, monkeypatch: pytest.MonkeyPatch) -> None:
    import subprocess
    import sys
    import time

    monkeypatch.setenv("BARETETHER_CACHE", str(tmp_path))
    entry = tmp_path / "x.mapped"
    heard: list[str] = []
    previous = cache.set_reporter(heard.append)
    try:
        with cache.building(entry, "test"):  # free: no message
            pass
        assert heard == []
        hold = (
            "import sys, time; from filelock import FileLock; lock = FileLock(sys.argv[1]); "
            "lock.acquire(); print('held', flush=True); time.sleep(1.0)"
        )
        lock_file = str(tmp_path / ".x.mapped.lock")
        holder = subprocess.Popen([sys.executable, "-c", hold, lock_file], stdout=subprocess.PIPE)
        assert holder.stdout is not None and holder.stdout.readline().strip() == b"held"
        start = time.perf_counter()
        with cache.building(entry, "test"):  # another process holds it: waited for, named
            waited = time.perf_counter() - start
        holder.wait()
        assert waited > 0.5  # entered only once the holder let go (it holds the lock 1 s)
    finally:
        cache.set_reporter(previous)
    assert heard == ["waiting for the test cache: another process is building it"]
