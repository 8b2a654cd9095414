"""The package's numba policy: every kernel is compiled through :func:`njit` from here.

- **Cache.** ``cache=True`` by default, in a folder keyed by the hash of the package's sources
  (:func:`kernel_cache_folder`): numba keeps a compiled kernel until *its own* file changes, and
  a kernel calling jitted functions of other modules is not recompiled when those change, so a
  stale kernel could run after an edit. The folder lives in the user cache
  (``$BARETETHER_CACHE`` or ``~/.cache/baretether``, ``numba/<hash>``); an explicit
  ``NUMBA_CACHE_DIR`` is respected. The folder is chosen when the first kernel is decorated
  (importing this module does nothing); old folders are evicted with the rest of the cache,
  least recently used first (:func:`baretether.cache.evict`), never at import.
- **fastmath.** Off by default; hot arithmetic kernels ask for :data:`SAFE_FASTMATH`
  (reassociation, contraction, reciprocals, signless zeros: last-bit changes only) and never for
  the no-NaN/no-infinity flags, so a NaN still propagates and ``math.isfinite`` still works.
- **inline.** Small look-up helpers called from one hot loop use ``inline="always"``.
- **Reference counts.** ``refcount=False`` compiles a kernel without numba's reference counting
  (its ``_nrt`` flag): for scalar kernels that only read arrays they are given and allocate none
  (the current's look-ups). Their array arguments are borrowed from the caller, who holds them
  for the call. Counted, every call that passes the current's tables (a named tuple of four
  arrays) increments and decrements each array's counter atomically: ~30 % of a circuit solve,
  and the threads of the design kernel contend for the same counters. A kernel that would
  allocate fails to compile with this flag, so the promise is checked.
- **Pure Python.** ``BARETETHER_JIT=0`` returns every kernel as the plain Python function: for
  coverage (the kernels' lines are then counted) and for a debugger. Slow: a test-sized mission
  only.

Kernel modules import ``njit`` from here rather than from numba, so that the policy is one
place.
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Callable
from functools import cache
from pathlib import Path
from typing import Any

__all__ = [
    "JIT_ENABLED",
    "SAFE_FASTMATH",
    "kernel_cache_folder",
    "njit",
    "use_kernel_cache_folder",
]

SAFE_FASTMATH: set[str] = {"nsz", "arcp", "contract", "reassoc"}
"""numba ``fastmath`` flags for hot arithmetic kernels: reassociation, contraction into FMAs,
reciprocals and signless zeros (results change in the last bits only), but *not* the no-NaN and
no-infinity assumptions, so a NaN still propagates and ``math.isfinite`` still works (issue 19)."""

JIT_ENABLED = os.environ.get("BARETETHER_JIT", "1").strip() not in ("0", "false", "no")
"""False when ``BARETETHER_JIT=0``: kernels run as plain Python."""


@cache
def _sources_digest() -> str:
    """SHA-256 over the package's Python sources (relative path and contents), 16 hex digits;
    once per process (the cache's eviction and the CLI ask for the folder again)."""
    root = Path(__file__).parent
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        digest.update(path.relative_to(root).as_posix().encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def kernel_cache_folder() -> Path:
    """Where the compiled kernels of these sources live: ``<user cache>/numba/<sources hash>``
    (not created here)."""
    base = os.environ.get("BARETETHER_CACHE")
    if not base:
        xdg = os.environ.get("XDG_CACHE_HOME")
        base = str((Path(xdg) if xdg else Path.home() / ".cache") / "baretether")
    return Path(base) / "numba" / _sources_digest()


_cache_folder_chosen = False


def use_kernel_cache_folder() -> str | None:
    """Point numba at :func:`kernel_cache_folder` (unless ``NUMBA_CACHE_DIR`` says otherwise),
    once, before the first kernel compiles; returns the folder numba uses (None: its default)."""
    global _cache_folder_chosen
    if not _cache_folder_chosen:
        _cache_folder_chosen = True
        if "NUMBA_CACHE_DIR" not in os.environ:
            folder = kernel_cache_folder()
            try:
                folder.mkdir(parents=True, exist_ok=True)
                os.utime(folder)  # its last use, for the cache's least-recently-used eviction
                os.environ["NUMBA_CACHE_DIR"] = str(folder)
            except OSError:
                pass  # an unwritable cache: numba falls back to its own default
        from numba.core import config

        # numba reads the variable once, at its own import, which may have come first
        config.CACHE_DIR = os.environ.get(  # type: ignore[attr-defined]
            "NUMBA_CACHE_DIR",
            config.CACHE_DIR,  # type: ignore[attr-defined]
        )
    return os.environ.get("NUMBA_CACHE_DIR")


def njit(*args: Any, **options: Any) -> Any:
    """numba's ``njit`` with the package's policy: ``cache=True`` unless told otherwise,
    ``refcount=False`` for numba's ``_nrt=False`` (module doc); with ``BARETETHER_JIT=0`` the
    function itself. Use as ``@njit`` or ``@njit(fastmath=...)``."""
    options.setdefault("cache", True)
    if not options.pop("refcount", True):
        options["_nrt"] = False
    if len(args) == 1 and callable(args[0]):
        return _compile(args[0], options)

    def decorate(function: Callable[..., Any]) -> Any:
        return _compile(function, options)

    return decorate


def _compile(function: Callable[..., Any], options: dict[str, Any]) -> Any:
    if not JIT_ENABLED:
        return function
    use_kernel_cache_folder()
    import numba

    return numba.njit(**options)(function)
