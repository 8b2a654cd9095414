"""Package set-up: numba's cache folder is keyed by the package sources (so a kernel is never
served stale after an edit of a kernel it calls in another module)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest


def test_numba_cache_keyed_by_sources(tmp_path: Path) -> None:
    """The jit policy (baretether/jit.py): the first kernel points numba at
    numba/<16 hex digits of the sources' hash> in the package cache; NUMBA_CACHE_DIR wins."""
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env["BARETETHER_CACHE"] = str(tmp_path)
    code = (
        "import baretether.physics.forces, os; from numba.core import config; "
        "print(os.environ['NUMBA_CACHE_DIR']); print(config.CACHE_DIR)"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    ).stdout.split()
    assert out[0] == out[1]
    folder = Path(out[0])
    assert folder.parent == tmp_path / "numba" and len(folder.name) == 16 and folder.is_dir()
    env["NUMBA_CACHE_DIR"] = str(tmp_path / "mine")
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    ).stdout.split()
    assert out[0] == str(tmp_path / "mine")


def test_kernels_found_from_a_fresh_copy_of_the_sources(tmp_path: Path) -> None:
    """Issue 40, item 4 (baretether/kernel_locator.py): a kernel compiled from one copy of the
    sources is loaded, not compiled again, from another copy at another path with new
    modification times (a fresh clone); numba's own locator filed it under a hash of the
    absolute path (and, before 0.68, the file's mtime), so every clone recompiled. Checked
    with numba's cache log (NUMBA_DEBUG_CACHE)."""
    import shutil

    source = Path(__file__).resolve().parents[1] / "src" / "baretether"
    env = {k: v for k, v in os.environ.items() if not k.startswith("NUMBA_")}
    env |= {"BARETETHER_CACHE": str(tmp_path / "cache"), "NUMBA_DEBUG_CACHE": "1"}
    code = "from baretether.environment.time import gmst_rad; print(gmst_rad(0.0))"
    logs = []
    for clone in ("first", "second"):
        # shutil.copy: new modification times, as a checkout writes them
        ignore = shutil.ignore_patterns("__pycache__", "data")
        shutil.copytree(
            source, tmp_path / clone / "baretether", copy_function=shutil.copy, ignore=ignore
        )
        shutil.copytree(source / "data", tmp_path / clone / "baretether" / "data")
        run = subprocess.run(
            [sys.executable, "-c", code],
            env=env | {"PYTHONPATH": str(tmp_path / clone)},
            capture_output=True,
            text=True,
            check=True,
            cwd=tmp_path,
        )
        logs.append(run.stdout)
    assert "data saved" in logs[0] and "gmst_rad" in logs[0]
    assert "data loaded" in logs[1] and "data saved" not in logs[1], logs[1]
    folders = {
        p.parent.relative_to(tmp_path / "cache" / "numba").parts[1:]
        for p in (tmp_path / "cache" / "numba").rglob("*gmst_rad*.nbi")
    }
    assert folders == {("baretether", "environment")}


def test_import_has_no_side_effects(tmp_path: Path) -> None:
    """Issue 29: `import baretether` (and the API's names) neither hashes the sources, nor sets
    numba's folder, nor creates or deletes anything in the cache; importing the plots module
    leaves matplotlib's backend alone."""
    old = tmp_path / "numba" / "0123456789abcdef"
    old.mkdir(parents=True)
    env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_CACHE_DIR", "MPLBACKEND")}
    env["BARETETHER_CACHE"] = str(tmp_path)
    code = (
        "import os, baretether, baretether.api, baretether.io.plots; "
        "print('NUMBA_CACHE_DIR' in os.environ); "
        "import sys; print('matplotlib.pyplot' in sys.modules)"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    ).stdout.split()
    assert out == ["False", "False"]
    assert sorted(p.name for p in (tmp_path / "numba").iterdir()) == [old.name]


def test_uncounted_kernels_read_arrays_and_refuse_to_allocate() -> None:
    """jit policy, ``refcount=False`` (numba's _nrt=False): such a kernel reads the arrays it is
    given (here from a named tuple, as the current's tables are passed), and one that would
    allocate an array does not compile, so the policy's promise is checked by numba."""
    from typing import NamedTuple

    import numba
    import numpy as np

    from baretether.jit import JIT_ENABLED, njit

    if not JIT_ENABLED:
        pytest.skip("BARETETHER_JIT=0: kernels are plain Python")

    class Pair(NamedTuple):
        a: np.ndarray
        b: np.ndarray

    @njit(cache=False, refcount=False)
    def dot(p: Pair) -> float:
        s = 0.0
        for k in range(p.a.size):
            s += p.a[k] * p.b[k]
        return s

    @njit(cache=False, refcount=False)
    def allocates(n: int) -> float:
        return np.zeros(n).sum()

    x = np.arange(5.0)
    assert dot(Pair(x, x + 1.0)) == float(np.dot(x, x + 1.0))
    with pytest.raises(numba.core.errors.TypingError):
        allocates(3)


def test_pure_python_switch_gives_the_compiled_result() -> None:
    """BARETETHER_JIT=0 runs the kernels as plain Python (coverage, debugging): the J2
    acceleration (manual eq. 13) is a Python function there and equals the compiled one."""
    code = (
        "import baretether.physics.forces as f; "
        "print(type(f.j2_acceleration).__name__, repr(f.j2_acceleration([7e6, 1e5, 2e6])))"
    )
    plain = subprocess.run(
        [sys.executable, "-c", code],
        env={**os.environ, "BARETETHER_JIT": "0"},
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split(" ", 1)
    assert plain[0] == "function"
    import numpy as np

    from baretether.physics.forces import j2_acceleration

    assert plain[1].strip() == repr(j2_acceleration(np.array([7e6, 1e5, 2e6])))


def test_start_up_imports_only_what_a_command_needs() -> None:
    """Issue 19: `baretether --help` loads neither pydantic nor numpy; the deorbit modules load
    neither matplotlib, pandas (ppigrf's), scipy.optimize nor scipy.interpolate (those are
    imported by the functions that need them: plots, the IGRF file's first read, the debris fit,
    the beyond-OML table)."""
    code = (
        "import sys, baretether.cli; print(sorted(m for m in ('pydantic', 'numpy') "
        "if m in sys.modules)); import baretether.mission.deorbit; "
        "print(sorted(m for m in ('matplotlib', 'pandas', 'scipy.optimize', "
        "'scipy.interpolate', 'ppigrf') if m in sys.modules))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout.splitlines()
    assert out == ["[]", "[]"]


def _imports_of(path: Path, package: str, root: Path) -> set[str]:
    """The package modules a source file imports, at any depth (function-level imports too)."""
    import ast

    module = ".".join(path.relative_to(root.parent).with_suffix("").parts)
    if module.endswith(".__init__"):
        module = module[: -len(".__init__")]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.startswith(package)}
        elif (
            isinstance(node, ast.ImportFrom)
            and node.level == 0
            and (node.module or "").startswith(package)
        ):
            found.add(node.module)  # and `from package.sub import module`:
            found |= {f"{node.module}.{a.name}" for a in node.names}
    return {m for m in found if m != module}


def test_no_import_cycles() -> None:
    """Issue 17: no two modules of the package import each other, directly or through others
    (imports inside functions count: they are cycles in the design all the same). Tarjan's
    strongly connected components over the import graph read from the sources."""
    import baretether

    root = Path(baretether.__file__).parent
    modules = {}
    for path in sorted(root.rglob("*.py")):
        name = ".".join(path.relative_to(root.parent).with_suffix("").parts)
        modules[name.removesuffix(".__init__")] = path
    graph = {
        name: {m for m in _imports_of(path, "baretether", root) if m in modules}
        for name, path in modules.items()
    }
    graph = {k: {m for m in v if m != "baretether"} for k, v in graph.items()}  # the package root
    index, low, stack, on_stack, cycles = {}, {}, [], set(), []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                cycles.append(sorted(component))

    for v in graph:
        if v not in index:
            visit(v)
    assert cycles == []


LAYERS = (
    (
        "constants",
        "names",
        "errors",
        "materials",
        "_fs",
        "user_files",
        "jit",
        "kernel_locator",
        "numerics",
        "interrupts",
        "pools",
        "dask_watch",
    ),
    ("cache",),
    ("environment",),
    ("physics",),
    ("tle", "config", "examples"),
    ("mission",),
    ("studies",),
    ("design",),
    ("io",),
    ("api",),
    ("web",),
    ("cli",),
)
"""The layers, lowest first (docs/architecture.md): a module imports only its own layer and
those below it. The core (constants, file writes and the guarded reads, the numba policy, the
worker pools) needs nothing of the
package; the mission file's schema sits above the models it names and below the drivers; the
CLI and the web page are shells over the API, and the web page never imports the CLI."""


def _rank(module: str) -> int:
    unit = module.split(".")[1]
    for rank, names in enumerate(LAYERS):
        if unit in names:
            return rank
    raise AssertionError(f"{module} is in no layer of LAYERS: add its package or module there")


def test_no_upward_imports() -> None:
    """Issues 17 and 29: every module of the package has a layer and imports no upper one
    (imports inside functions and under TYPE_CHECKING count), read from the sources."""
    import baretether

    root = Path(baretether.__file__).parent
    modules = {}
    for path in sorted(root.rglob("*.py")):
        name = ".".join(path.relative_to(root.parent).with_suffix("").parts)
        modules[name.removesuffix(".__init__")] = path
    modules.pop("baretether")  # the package root only names the API lazily
    upward = sorted(
        (name, imported)
        for name, path in modules.items()
        for imported in _imports_of(path, "baretether", root)
        if imported in modules and _rank(imported) > _rank(name)
    )
    assert upward == []
    assert {"baretether.environment.solar", "baretether.cli.deorbit", "baretether.api"} <= set(
        modules
    )  # the walk sees the layers it checks


def test_the_api_reference_covers_every_module() -> None:
    """Issue 30, item 6: the reference pages (docs/reference/*.md, built by `dev.py docs`) name
    every module of the package but the CLI and web shells and the private ones, so a new
    module is not left out of the reference."""
    root = Path(__file__).resolve().parents[1]
    package = root / "src" / "baretether"
    named = {
        line.removeprefix("::: ").strip()
        for page in (root / "docs" / "reference").glob("*.md")
        for line in page.read_text().splitlines()
        if line.startswith("::: ")
    }
    modules = set()
    for path in package.rglob("*.py"):
        parts = path.relative_to(package.parent).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        if parts[1:2] in (("cli",), ("web",)) or any(p.startswith("_") for p in parts[1:]):
            continue
        modules.add(".".join(parts))
    modules -= {"baretether", "baretether.design", "baretether.mission", "baretether.io"}
    modules -= {"baretether.environment", "baretether.physics", "baretether.numerics"}
    assert sorted(modules - named) == []
    assert sorted(named - modules) == []


def test_the_year_is_written_once() -> None:
    """Issue 41, item 1: the Julian year (365.25 days) is a number of constants.py alone; every
    other module names JULIAN_YEAR_DAYS (read as tokens: a formula quoted in a docstring is
    not code)."""
    import io
    import tokenize

    import baretether

    root = Path(baretether.__file__).parent
    written = []
    for path in sorted(root.rglob("*.py")):
        if path.name == "constants.py":
            continue
        tokens = tokenize.generate_tokens(io.StringIO(path.read_text()).readline)
        written += [
            f"{path.relative_to(root)}:{t.start[0]}"
            for t in tokens
            if t.type == tokenize.NUMBER and t.string.replace("_", "") == "365.25"
        ]
    assert written == []


def test_the_structure_keeps_its_sizes() -> None:
    """Issue 41's done-when: no function of the web shell over 80 lines (its routes are grouped,
    its jobs and guards have modules of their own), and DROMO's module at most 500 lines (its
    variables and the rod's kernels in their own modules)."""
    import ast

    import baretether

    root = Path(baretether.__file__).parent
    long = []
    for path in sorted((root / "web").glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                size = node.end_lineno - node.lineno + 1
                if size > 80:
                    long.append((path.name, node.name, size))
    assert long == []
    assert len((root / "mission" / "dromo.py").read_text().splitlines()) <= 500
