"""The package's numba policy: every kernel is compiled through :func:`njit` from here.

- **Cache.** ``cache=True`` by default, in a folder keyed by the hash of the sources the kernels
  can depend on (:func:`kernel_cache_folder`, :func:`kernel_sources`: the kernel modules and
  what their module-level imports reach): numba keeps a compiled kernel until *its own* file
  changes, and a kernel calling jitted functions of other modules is not recompiled when those
  change, so a stale kernel could run after an edit. An edit outside them (the CLI, the web
  page, the writers, the studies) keeps the compiled kernels. The folder lives in the user cache
  (``$BARETETHER_CACHE`` or ``~/.cache/baretether``, ``numba/<hash>``); an explicit
  ``NUMBA_CACHE_DIR`` is respected. Inside it a kernel is filed by its module's path in the
  package and the hash of that file (:mod:`baretether.kernel_locator`), not by the absolute
  path: a fresh clone of the same sources reuses the kernels. The folder is chosen when the
  first kernel is decorated (importing this module does nothing); old folders are evicted
  with the rest of the cache, least recently used first (:func:`baretether.cache.evict`),
  never at import.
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
  allocate fails to compile with this flag, so the promise is checked; the functions it calls
  are compiled under the same flag, so the whole chain below it must allocate nothing either.
  Such a kernel returns scalars (or writes into arrays it was lent), never an array. The
  force path is compiled so (issue 40): DROMO's step and right-hand side, the force model and
  every look-up under it (field, plasma, air, Sun, current, cut rate), with their scratch lent
  by the caller (``dromo.StepWork``): counted, every call that passed the environment's ~25
  arrays incremented and decremented each; without, DROMO's propagation is ~20 % faster
  (3.4 → 2.8 ms per simulated day on TEMPEST's case, A/B in alternating runs).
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
    "kernel_sources",
    "kernel_sources_digest",
    "njit",
    "use_kernel_cache_folder",
]

SAFE_FASTMATH: set[str] = {"nsz", "arcp", "contract", "reassoc"}
"""numba ``fastmath`` flags for hot arithmetic kernels: reassociation, contraction into FMAs,
reciprocals and signless zeros (results change in the last bits only), but *not* the no-NaN and
no-infinity assumptions, so a NaN still propagates and ``math.isfinite`` still works (issue 19)."""

INDEX_ENTRIES = 20
"""Source states remembered in ``sources-index.json`` (most recent last)."""

JIT_ENABLED = os.environ.get("BARETETHER_JIT", "1").strip() not in ("0", "false", "no")
"""False when ``BARETETHER_JIT=0``: kernels run as plain Python."""


@cache
def _sources_digest() -> str:
    """:func:`kernel_sources_digest` of this package, once per process (the cache's eviction
    and the CLI ask for the folder again). Parsing every module costs ~0.2 s, so the answer is
    kept in ``numba/sources-index.json`` of the user cache under the files' (path, mtime, size)
    list: a process start then stats the files only."""
    import json

    root = Path(__file__).parent
    stats = sorted(
        (p.relative_to(root).as_posix(), st.st_mtime_ns, st.st_size)
        for p in root.rglob("*.py")
        for st in (p.stat(),)
    )
    key = hashlib.sha256(repr(stats).encode()).hexdigest()[:16]
    index_file = _cache_base() / "numba" / "sources-index.json"
    try:
        index = json.loads(index_file.read_text())
        if isinstance(index, dict) and isinstance(index.get(key), str):
            return index[key]
    except (OSError, ValueError):
        index = {}
    digest = kernel_sources_digest(root)
    try:
        kept = dict(list(index.items())[-(INDEX_ENTRIES - 1) :]) if isinstance(index, dict) else {}
        kept[key] = digest
        index_file.parent.mkdir(parents=True, exist_ok=True)
        temporary = index_file.with_name(f"{index_file.name}.{os.getpid()}.tmp")
        temporary.write_text(json.dumps(kept))
        temporary.replace(index_file)  # atomic: a concurrent reader sees the old or the new
    except OSError:
        pass  # an unwritable cache: parse again next time
    return digest


def kernel_sources_digest(root: Path) -> str:
    """SHA-256 over the sources a compiled kernel can depend on (relative path and contents,
    :func:`kernel_sources`), 16 hex digits: an edit of the CLI, the web page, the writers or
    the studies leaves the kernels' folder (and the compiled kernels) as they are (issue 40)."""
    digest = hashlib.sha256()
    for path in kernel_sources(root):
        digest.update(path.relative_to(root).as_posix().encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def kernel_sources(root: Path) -> list[Path]:
    """The package's modules (under ``root``, the package folder) a compiled kernel can depend
    on: every module that imports this one (a kernel module: numba freezes the globals it
    reads and compiles the jitted functions it calls), and everything their top-level imports
    reach, transitively, with the packages' ``__init__`` files on the way (a jitted call or a
    constant can only come from a module imported at module level; imports inside functions
    and under ``if TYPE_CHECKING`` run no kernel code). Sorted by path."""
    package = root.name
    files: dict[str, Path] = {}
    for path in root.rglob("*.py"):
        parts = list(path.relative_to(root.parent).with_suffix("").parts)
        files[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path

    def known(name: str) -> str:
        while name and name not in files:
            name = name.rpartition(".")[0]
        return name

    top: dict[str, set[str]] = {}
    stack = [f"{package}.jit"]
    for name, path in files.items():
        imported, uses_jit = _imports_of(path, f"{package}.jit")
        top[name] = {known(i) for i in imported if i.split(".")[0] == package} - {""}
        if uses_jit:
            stack.append(name)
    reached: set[str] = set()
    while stack:
        name = stack.pop()
        if name in reached or name not in files:
            continue
        reached.add(name)
        stack.extend(".".join(name.split(".")[:k]) for k in range(1, name.count(".") + 1))
        stack.extend(top[name])
    return sorted(files[name] for name in reached)


def _imports_of(path: Path, jit_module: str) -> tuple[set[str], bool]:
    """(the modules and names a file imports at its top level, whether it imports
    ``jit_module`` anywhere)."""
    import ast

    tree = ast.parse(path.read_bytes(), filename=str(path))
    imported: set[str] = set()
    for node in tree.body:
        if isinstance(node, ast.Import):
            imported |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            imported |= {node.module, *(f"{node.module}.{a.name}" for a in node.names)}
    uses_jit = False
    for item in ast.walk(tree):
        if isinstance(item, ast.ImportFrom):
            uses_jit = uses_jit or item.module == jit_module
        elif isinstance(item, ast.Import):
            uses_jit = uses_jit or any(a.name == jit_module for a in item.names)
    return imported, uses_jit


def _cache_base() -> Path:
    """The user cache: ``$BARETETHER_CACHE`` or ``$XDG_CACHE_HOME/baretether`` or
    ``~/.cache/baretether``."""
    base = os.environ.get("BARETETHER_CACHE")
    if not base:
        xdg = os.environ.get("XDG_CACHE_HOME")
        base = str((Path(xdg) if xdg else Path.home() / ".cache") / "baretether")
    return Path(base)


def kernel_cache_folder() -> Path:
    """Where the compiled kernels of these sources live: ``<user cache>/numba/<kernel sources
    hash>`` (not created here)."""
    return _cache_base() / "numba" / _sources_digest()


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

        # numba reads the variables once, at its own import, which may have come first
        config.CACHE_DIR = os.environ.get(  # type: ignore[attr-defined]
            "NUMBA_CACHE_DIR",
            config.CACHE_DIR,  # type: ignore[attr-defined]
        )
        if not os.environ.get("NUMBA_CACHE_LOCATOR_CLASSES"):
            from baretether.kernel_locator import LOCATOR_CLASSES

            # the kernels filed by their path in the package: a fresh clone finds them
            os.environ["NUMBA_CACHE_LOCATOR_CLASSES"] = LOCATOR_CLASSES
        config.CACHE_LOCATOR_CLASSES = os.environ[  # type: ignore[attr-defined]
            "NUMBA_CACHE_LOCATOR_CLASSES"
        ]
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
