"""Package set-up: numba's cache folder is keyed by the package sources (so a kernel is never
served stale after an edit of a kernel it calls in another module)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path


def test_numba_cache_keyed_by_sources(tmp_path: Path) -> None:
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env["BARETETHER_CACHE"] = str(tmp_path)
    code = (
        "import baretether, os; from numba.core import config; "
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
