"""Shared test fixtures."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from baretether.examples import example_text

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture
def manual_toml() -> str:
    """The BETsMA manual's example mission (§0.8) as TOML text."""
    return example_text("betsma_manual")


@pytest.fixture
def manual_file(tmp_path: Path, manual_toml: str) -> Path:
    path = tmp_path / "mission.toml"
    path.write_text(manual_toml)
    return path


TABLE_PACKAGES = ("numpy", "numba", "ppigrf", "pyiri", "pymsis", "scipy")
"""The installed packages the environment and current tables are computed with."""

KEPT_TABLE_FOLDERS = 2
"""Test table folders kept in the user cache (the most recently used)."""


def test_table_folder() -> Path:
    """The run's cache of tables (current, ionosphere, atmosphere, ...): in the user cache under
    ``tests/<key>``, the key hashing the sources a table's builder can depend on (every table is
    built by a kernel module: baretether.jit.kernel_sources_digest) and the versions of the
    packages in :data:`TABLE_PACKAGES`. So a run reuses the tables its very code under test
    built, and builds them afresh after any edit that could change one (issue 40, item 4: the
    tables cost every run about a minute of both cores). ``BARETETHER_TEST_FRESH_TABLES=1``:
    a new empty folder for this run."""
    import hashlib
    import shutil
    from importlib.metadata import version

    from baretether.jit import kernel_cache_folder

    versions = ",".join(f"{name}={version(name)}" for name in TABLE_PACKAGES)
    text = f"{kernel_cache_folder().name}|{versions}"
    key = hashlib.sha256(text.encode()).hexdigest()[:16]
    base = kernel_cache_folder().parent.parent / "tests"  # <user cache>/numba/<digest>
    base.mkdir(parents=True, exist_ok=True)
    folder = base / key
    folder.mkdir(exist_ok=True)
    os.utime(folder)
    stale = sorted(base.iterdir(), key=lambda p: p.stat().st_mtime, reverse=True)
    for old in stale[KEPT_TABLE_FOLDERS:]:
        shutil.rmtree(old, ignore_errors=True)
    return folder


@pytest.fixture(autouse=True, scope="session")
def _isolated_cache(tmp_path_factory: pytest.TempPathFactory) -> None:
    """Tests use their own caches instead of the user's: the tables in
    :func:`test_table_folder` (under pytest-xdist the workers of one run share it: the cache's
    writes are atomic renames and a build holds a lock, so concurrent builders keep one whole
    entry and the tables are built once), a test of the cache itself in a folder of its own.
    The compiled kernels stay in the user's kernel folder (issue 40, item 4): it is keyed by
    the sources the kernels depend on (baretether.jit.kernel_sources), so a run reuses kernels
    compiled from the very code under test and compiles afresh after any edit that could
    change them."""
    from baretether.jit import kernel_cache_folder

    if "NUMBA_CACHE_DIR" not in os.environ and os.environ.get("BARETETHER_JIT", "1") != "0":
        kernels = kernel_cache_folder()  # the user's cache: BARETETHER_CACHE is not set yet
        kernels.mkdir(parents=True, exist_ok=True)
        os.environ["NUMBA_CACHE_DIR"] = str(kernels)
    if os.environ.get("BARETETHER_TEST_FRESH_TABLES", "") not in ("", "0"):
        if os.environ.get("PYTEST_XDIST_WORKER"):
            folder = tmp_path_factory.getbasetemp().parent / "shared-cache"
            folder.mkdir(exist_ok=True)
        else:
            folder = tmp_path_factory.mktemp("cache")
    else:
        folder = test_table_folder()
    os.environ["BARETETHER_CACHE"] = str(folder)


ENVIRONMENT_USERS = ("tests/mission", "tests/design", "test_api.py", "test_cli.py", "test_tle.py")
"""Test paths whose tests build MissionContexts (the ionosphere and atmosphere tables)."""


@pytest.fixture(autouse=True, scope="session")
def _environment_tables(_isolated_cache: None, request: pytest.FixtureRequest) -> None:
    """The environment tables of the run's cache, built at start-up in parallel: under
    pytest-xdist worker gw0 builds the ionosphere's and gw1 the atmosphere's (about half a
    minute each); every other user waits on the cache's build lock for the one being built
    instead of building it again. Made once for the sources under test (test_table_folder):
    a later run of the same sources finds them. Only when the run holds tests that use them."""
    worker = os.environ.get("PYTEST_XDIST_WORKER")
    paths = {str(item.path) for item in request.session.items}
    if worker not in ("gw0", "gw1") or not any(
        use in path for path in paths for use in ENVIRONMENT_USERS
    ):
        return
    if worker == "gw0":
        from baretether.environment.ionosphere import EPOCHS, f2_epochs, layer_parameters

        layer_parameters()
        f2_epochs(0, EPOCHS.size - 1)  # every epoch: the tests fly 1957–2100
    else:
        from baretether.environment.atmosphere import density_tables

        density_tables()


@pytest.fixture
def no_network(monkeypatch: pytest.MonkeyPatch) -> None:
    """Fail any attempt to open a network connection (the models must work offline)."""
    import socket

    def refuse(*_args, **_kwargs):
        raise AssertionError("network access attempted")

    monkeypatch.setattr(socket.socket, "connect", refuse)
    monkeypatch.setattr(socket, "create_connection", refuse)
    monkeypatch.setattr(socket, "getaddrinfo", refuse)
