"""baretether: mission analysis for de-orbiting satellites with bare electrodynamic tape tethers.

The public API (:mod:`baretether.api`, imported on first use):

- :func:`deorbit`, :func:`optimize`: run a mission (a Mission, a TOML path or TOML text, plus
  ``--set``-style overrides) into a result with ``.summary``, ``.history`` (pandas), ``.plot()``
  and ``.save()``; :func:`scan`, :func:`montecarlo`: batches of cases into a folder, with
  ``.table`` (pandas), ``.summary`` and ``.plot()``.
- :func:`load_mission`, :func:`example`, :class:`Mission`: read and validate a mission.
- :class:`MissionError`: what a bad mission raises (field, value, what is allowed).
"""

import os as _os


def _set_numba_cache_dir() -> None:
    """Give numba a cache folder keyed by the hash of this package's sources.

    numba's ``cache=True`` keeps a compiled kernel until *its own* file changes; a kernel calling
    jitted functions of other modules is not recompiled when those change, so a stale kernel can
    run. Keying the whole cache by every source file avoids that. The folder lives in the user
    cache (``$BARETETHER_CACHE`` or ``~/.cache/baretether``); older versions' folders beyond the
    three most recent are removed. An explicit ``NUMBA_CACHE_DIR`` is respected.
    """
    if "NUMBA_CACHE_DIR" in _os.environ:
        return
    import hashlib
    import shutil
    from pathlib import Path

    root = Path(__file__).parent
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        digest.update(path.relative_to(root).as_posix().encode())
        digest.update(path.read_bytes())
    base = _os.environ.get("BARETETHER_CACHE")
    if not base:
        xdg = _os.environ.get("XDG_CACHE_HOME")
        base = str((Path(xdg) if xdg else Path.home() / ".cache") / "baretether")
    folder = Path(base) / "numba" / digest.hexdigest()[:16]
    try:
        folder.mkdir(parents=True, exist_ok=True)
        _os.utime(folder)  # its last use, for the cache's least-recently-used eviction
        others = sorted(
            (p for p in folder.parent.iterdir() if p.is_dir() and p != folder),
            key=lambda p: p.stat().st_mtime,
            reverse=True,
        )
        for old in others[2:]:
            shutil.rmtree(old, ignore_errors=True)
    except OSError:
        return  # an unwritable cache: numba falls back to its own default
    _os.environ["NUMBA_CACHE_DIR"] = str(folder)


_set_numba_cache_dir()

__version__ = "0.1.0"

__all__ = [
    "BatchRun",
    "DeorbitRun",
    "DesignRun",
    "Mission",
    "MissionError",
    "__version__",
    "deorbit",
    "example",
    "load_mission",
    "mission_from_toml",
    "mission_to_toml",
    "montecarlo",
    "optimize",
    "scan",
]

_LAZY = {
    "BatchRun": "baretether.api",
    "scan": "baretether.api",
    "montecarlo": "baretether.api",
    "DeorbitRun": "baretether.api",
    "DesignRun": "baretether.api",
    "deorbit": "baretether.api",
    "optimize": "baretether.api",
    "example": "baretether.api",
    "load_mission": "baretether.api",
    "Mission": "baretether.config",
    "mission_from_toml": "baretether.config",
    "mission_to_toml": "baretether.config",
    "MissionError": "baretether.errors",
}


def __getattr__(name: str):
    """The public names, imported on first use: ``import baretether`` (and ``baretether
    --help``) need not load pydantic (PEP 562; start-up time, issue 19)."""
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'baretether' has no attribute {name!r}")
