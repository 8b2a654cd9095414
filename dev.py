#!/usr/bin/env python3
"""Developer tasks with nothing but Python ≥ 3.11: set up a virtual environment and run a job.

    python3 dev.py demo     # set up, then run the main job on the bundled example mission
    python3 dev.py test     # set up, then lint (ruff), type-check (mypy) and run the suite (pytest)
    python3 dev.py test --cov   # ... with a coverage report
    python3 dev.py bench    # set up, then run the benchmark scripts (timings, no pass/fail)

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


def setup(extras: str = "[test]") -> None:
    """Create the virtual environment and install the package: with its test extras for
    ``test`` and ``bench``, without them for ``demo`` (a smaller environment). Reinstalled when
    pyproject.toml changes or when extras are needed that are not installed."""
    stamp = VENV / ".baretether-installed"
    want = hashlib.sha256((ROOT / "pyproject.toml").read_bytes()).hexdigest()
    have = stamp.read_text().split() if stamp.exists() else []
    if have and have[0] == want and (not extras or extras in have[1:]):
        return
    if not (BIN / "python").exists():
        print(f"+ creating virtual environment {VENV}", flush=True)
        venv.EnvBuilder(with_pip=True).create(VENV)
    run(BIN / "python", "-m", "pip", "install", "--quiet", "--upgrade", "pip")
    run(BIN / "python", "-m", "pip", "install", "--quiet", "-e", f"{ROOT}{extras}")
    stamp.write_text(f"{want} {extras}".strip())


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


def bench() -> None:
    for script in sorted((ROOT / "benchmarks").glob("bench_*.py")):
        run(BIN / "python", script)


TASKS = {"demo": demo, "test": test, "bench": bench, "setup": lambda: None}
EXTRAS = {"demo": ""}  # the others install the test extras

if __name__ == "__main__":
    if len(sys.argv) < 2 or sys.argv[1] not in TASKS:
        sys.exit(f"usage: python3 dev.py {{{'|'.join(TASKS)}}}")
    setup(EXTRAS.get(sys.argv[1], "[test]"))
    TASKS[sys.argv[1]]()
