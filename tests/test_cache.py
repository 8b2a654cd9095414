"""The on-disk cache (baretether.cache): a corrupt or truncated entry is detected by the zip
container's CRC-32 (checked by zipfile when an array is read, Python's zipfile documentation)
and rebuilt with a message; new versions of a single-entry kind replace the old ones."""

from __future__ import annotations

import numpy as np
import pytest

from baretether.cache import cache_dir, cache_key, cached_arrays, set_reporter


@pytest.fixture(autouse=True)
def _own_cache(tmp_path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Each test of the cache in an empty folder of its own (the run's table cache persists
    between runs, tests/conftest.py)."""
    monkeypatch.setenv("BARETETHER_CACHE", str(tmp_path / "own-cache"))


@pytest.fixture
def messages():
    seen: list[str] = []
    previous = set_reporter(seen.append)
    yield seen
    set_reporter(previous)


def _build() -> dict[str, np.ndarray]:
    return {"x": np.arange(100_000, dtype=float)}


def test_corrupt_entry_is_rebuilt_with_a_message(messages: list[str]) -> None:
    inputs = {"version": "t-1"}
    cached_arrays("corrupt-test", inputs, _build, label="test table")
    assert messages == ["building the test table cache (once)"]
    path = cache_dir() / f"{cache_key('corrupt-test', inputs)}.npz"
    data = bytearray(path.read_bytes())
    data[len(data) // 2] ^= 0xFF  # one flipped byte inside the array
    path.write_bytes(bytes(data))
    again = cached_arrays("corrupt-test", inputs, _build, label="test table")
    assert np.array_equal(again["x"], _build()["x"])
    assert any("corrupt" in m and "rebuilding" in m for m in messages)


def test_truncated_entry_is_rebuilt(messages: list[str]) -> None:
    inputs = {"version": "t-2"}
    cached_arrays("truncated-test", inputs, _build)
    path = cache_dir() / f"{cache_key('truncated-test', inputs)}.npz"
    path.write_bytes(path.read_bytes()[:5000])  # a half-written file
    again = cached_arrays("truncated-test", inputs, _build)
    assert np.array_equal(again["x"], _build()["x"])
    assert any("corrupt" in m for m in messages)


def test_single_kind_keeps_the_newest_version() -> None:
    cached_arrays("single-test", {"version": 1}, _build, single=True)
    cached_arrays("single-test", {"version": 2}, _build, single=True)
    entries = list(cache_dir().glob("single-test-*.npz"))
    assert [p.name for p in entries] == [f"{cache_key('single-test', {'version': 2})}.npz"]


def test_shared_tables_are_memory_mapped_and_rebuilt_when_damaged(messages: list[str]) -> None:
    """Issue 19: the environment tables are stored converted (one .npy per array, numpy's format)
    and loaded by one copy (no conversion at start-up); the zipped first copy is then removed; a
    truncated array file is reported and made again."""
    from baretether.cache import forget_shared, shared_arrays

    builds: list[int] = []

    def build() -> dict[str, np.ndarray]:
        builds.append(1)
        return {"x": np.arange(50_000, dtype=np.float16)}

    def convert(stored: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        return {"x": stored["x"].astype(np.float32) * 2.0}

    inputs = {"version": "mapped-1"}
    first = np.array(shared_arrays("mapped-test", inputs, build, "test table", convert)["x"])
    key = cache_key("mapped-test", inputs)
    assert not (cache_dir() / f"{key}.npz").exists()
    forget_shared()
    again = shared_arrays("mapped-test", inputs, build, "test table", convert)
    assert builds == [1] and again["x"].dtype == np.float32
    assert np.array_equal(again["x"], first) and again["x"][10] == 20.0
    assert again["x"].flags.writeable and not isinstance(again["x"].base, np.memmap)
    forget_shared()
    path = cache_dir() / f"{key}.mapped" / "x.npy"
    path.write_bytes(path.read_bytes()[:1000])
    rebuilt = shared_arrays("mapped-test", inputs, build, "test table", convert)
    assert builds == [1, 1] and np.array_equal(rebuilt["x"], first)
    assert any("damaged" in m for m in messages)


def test_cache_is_bounded_least_recently_used_first(
    tmp_path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Issue 18, defect 8: beyond $BARETETHER_CACHE_LIMIT_MB the least recently used entries
    are removed after a new one is written (a load counts as a use); entries this process uses
    are kept; `clear` removes one kind or all."""
    import os

    from baretether.cache import cache_entries, clear_cache

    monkeypatch.setenv("BARETETHER_CACHE", str(tmp_path))
    monkeypatch.setenv("BARETETHER_CACHE_LIMIT_MB", "2.0")  # each entry below is 0.8 MB
    for k in range(3):
        path = tmp_path / f"{cache_key('lru-test', {'k': k})}.npz"
        np.savez(path, x=np.zeros(100_000))
        os.utime(path, (1e9 + k, 1e9 + k))  # k = 0 the least recently used
    cached_arrays("lru-test", {"k": 0}, _build)  # a use: now the most recent of the old ones
    cached_arrays("lru-new", {"k": 9}, _build)  # over the limit: the oldest unused go
    kinds = [(e["kind"], e["path"].name) for e in cache_entries()]
    names = [name for _, name in kinds]
    assert f"{cache_key('lru-test', {'k': 1})}.npz" not in names
    assert f"{cache_key('lru-test', {'k': 0})}.npz" in names
    assert f"{cache_key('lru-new', {'k': 9})}.npz" in names
    assert sum(e["bytes"] for e in cache_entries()) <= 2e6
    count, freed = clear_cache("lru-new")
    assert count == 1 and freed > 7e5
    assert all(e["kind"] != "lru-new" for e in cache_entries())


def test_cache_commands(tmp_path, monkeypatch: pytest.MonkeyPatch) -> None:
    """`baretether cache info` lists the entries with sizes; `cache clear --kind` of a kind the
    cache does not hold exits 2 naming the kinds it holds; `cache clear` empties it."""
    from typer.testing import CliRunner

    from baretether.cli import app

    monkeypatch.setenv("BARETETHER_CACHE", str(tmp_path))
    cached_arrays("cli-test", {"v": 1}, _build)
    runner = CliRunner()
    info = runner.invoke(app, ["cache", "info"])
    assert info.exit_code == 0 and "cli-test" in info.output and "MB" in info.output
    wrong = runner.invoke(app, ["cache", "clear", "--kind", "nope"])
    assert wrong.exit_code == 2 and "cli-test" in wrong.output
    cleared = runner.invoke(app, ["cache", "clear", "--kind", "cli-test"])
    assert cleared.exit_code == 0 and "removed 1 entries" in cleared.output
    assert not list(tmp_path.glob("cli-test-*.npz"))


def test_a_bad_cache_limit_is_reported(monkeypatch: pytest.MonkeyPatch, messages) -> None:
    """A $BARETETHER_CACHE_LIMIT_MB that is not a size names itself and the default used."""
    from baretether.cache import DEFAULT_LIMIT_MB, limit_bytes

    for text in ("lots", "-5", "nan"):
        monkeypatch.setenv("BARETETHER_CACHE_LIMIT_MB", text)
        assert limit_bytes() == DEFAULT_LIMIT_MB * 1e6
        assert "BARETETHER_CACHE_LIMIT_MB" in messages[-1] and repr(text) in messages[-1]


def test_kernels_keep_their_folder_after_an_edit_outside_them(tmp_path) -> None:
    """Issue 40, item 4: the compiled kernels' folder is keyed by the sources a kernel can
    depend on (jit.kernel_sources): an edit of the CLI, the page, the writers, a study or the
    API keeps it (no recompilation); an edit of a kernel module, of a constant kernels read, or
    of a module their imports reach moves it. Checked on a copy of the package's sources."""
    import shutil
    from pathlib import Path

    import baretether
    from baretether.jit import kernel_sources, kernel_sources_digest

    root = tmp_path / "baretether"
    skipped = shutil.ignore_patterns("__pycache__", "*.txt", "*.toml", "*.html")
    shutil.copytree(Path(baretether.__file__).parent, root, ignore=skipped)
    names = {p.relative_to(root).as_posix() for p in kernel_sources(root)}
    assert {"physics/oml.py", "mission/averaged_kernels.py", "constants.py", "jit.py"} <= names
    assert not any(n.startswith(("cli/", "web/", "io/")) for n in names)
    before = kernel_sources_digest(root)

    def edited(rel: str) -> str:
        path = root / rel
        text = path.read_text()
        path.write_text(text + "\n# an edit\n")
        try:
            return kernel_sources_digest(root)
        finally:
            path.write_text(text)

    for rel in ("cli/tables.py", "web/app.py", "io/plots.py", "studies/drag_fit.py", "api.py"):
        assert edited(rel) == before, rel
    for rel in ("physics/oml.py", "constants.py", "environment/atmosphere.py", "config/models.py"):
        assert edited(rel) != before, rel
