#!/usr/bin/env python3
"""Developer tasks with nothing but Python ≥ 3.11: set up a virtual environment and run a job.

    python3 dev.py demo     # set up, then run the main job on the bundled example mission
    python3 dev.py test     # set up, then lint (ruff), type-check (mypy) and run the suite (pytest)
    python3 dev.py test --cov   # ... with a coverage report
    python3 dev.py bench    # set up, then run the benchmark scripts (timings, no pass/fail)
    python3 dev.py docs     # set up, then build the documentation site and API reference

The environment lives in ``.venv`` (or ``$BARETETHER_VENV``) and is reinstalled when
``pyproject.toml`` changes.
"""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
import venv
from pathlib import Path

ROOT = Path(__file__).resolve().parent
VENV = Path(os.environ.get("BARETETHER_VENV", ROOT / ".venv"))
BIN = VENV / ("Scripts" if os.name == "nt" else "bin")
DEMO_MISSION = ROOT / "examples" / "betsma_manual.toml"


def run(*args: str | Path) -> None:
    print("+", " ".join(map(str, args)), flush=True)
    code = subprocess.call([str(a) for a in args], cwd=ROOT)
    if code:
        sys.exit(code)


def setup(extras: tuple[str, ...] = ("test",)) -> None:
    """Create the virtual environment and install the package: with the ``extras`` the task
    needs (none for ``demo``: a smaller environment). Reinstalled when pyproject.toml changes
    or when extras are needed that are not installed; the installed ones are kept."""
    stamp = VENV / ".baretether-installed"
    want = hashlib.sha256((ROOT / "pyproject.toml").read_bytes()).hexdigest()
    have = stamp.read_text().split() if stamp.exists() else []
    # the names installed with this pyproject.toml (an older stamp wrote "[test]")
    installed = {n.strip("[]") for n in have[1:]} - {""} if have and have[0] == want else set()
    if have and have[0] == want and set(extras) <= installed:
        return
    if not (BIN / "python").exists():
        print(f"+ creating virtual environment {VENV}", flush=True)
        venv.EnvBuilder(with_pip=True).create(VENV)
    names = sorted(installed | set(extras))
    spec = f"{ROOT}[{','.join(names)}]" if names else str(ROOT)
    run(BIN / "python", "-m", "pip", "install", "--quiet", "--upgrade", "pip")
    run(BIN / "python", "-m", "pip", "install", "--quiet", "-e", spec)
    stamp.write_text(" ".join([want, *names]))


def demo() -> None:
    run(BIN / "baretether", "deorbit", DEMO_MISSION, "--plots")


def test() -> None:
    """Lint (ruff), type-check (mypy), then the suite: on every core (pytest-xdist, a test file
    per worker: module fixtures are computed once) unless pytest arguments are given (then as
    they say). ``--cov``: with a coverage report (the numba kernels counted by a second pass of
    their unit tests as plain Python, ``BARETETHER_JIT=0``)."""
    args = sys.argv[2:]
    cov = "--cov" in args
    args = [a for a in args if a != "--cov"]
    run(BIN / "ruff", "check", ROOT)
    run(BIN / "mypy")
    args = args or ["-n", "auto", "--dist", "loadfile"]
    if not cov:
        run(BIN / "python", "-m", "pytest", *args)
        return
    report = ["--cov=baretether", "--cov-report="]
    run(BIN / "python", "-m", "pytest", *report, *args)
    kernels = ["tests/physics", "tests/numerics", "tests/environment", "-m", "not slow"]
    env = {**os.environ, "BARETETHER_JIT": "0"}
    print("+ (BARETETHER_JIT=0) pytest", *kernels, flush=True)
    code = subprocess.call(
        [BIN / "python", "-m", "pytest", *report, "--cov-append", "-q", *kernels], cwd=ROOT, env=env
    )
    run(BIN / "python", "-m", "coverage", "report", "--skip-covered", "--sort=cover")
    if code:
        sys.exit(code)


def docs() -> None:
    """The documentation site with its API reference (mkdocs.yml: the guides in docs/ and the
    docstrings, read by mkdocstrings) into build/site; any warning fails the build."""
    run(BIN / "mkdocs", "build", "--strict", "--config-file", ROOT / "mkdocs.yml")
    print(f"+ the site: {ROOT / 'build' / 'site' / 'index.html'}", flush=True)


def bench() -> None:
    for script in sorted((ROOT / "benchmarks").glob("bench_*.py")):
        run(BIN / "python", script)


TASKS = {"demo": demo, "test": test, "bench": bench, "docs": docs, "setup": lambda: None}
EXTRAS: dict[str, tuple[str, ...]] = {"demo": (), "docs": ("docs",)}  # the others: test

if __name__ == "__main__":
    if len(sys.argv) < 2 or sys.argv[1] not in TASKS:
        sys.exit(f"usage: python3 dev.py {{{'|'.join(TASKS)}}}")
    setup(EXTRAS.get(sys.argv[1], ("test",)))
    TASKS[sys.argv[1]]()
