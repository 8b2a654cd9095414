"""Where numba keeps the package's compiled kernels inside the kernel folder: under the
module's path *in the package* (``baretether/physics/...``), stamped with the hash of the
file's contents, so a clone or an install of the same sources somewhere else finds them.

numba's own locator for ``NUMBA_CACHE_DIR`` files a kernel under a hash of the source file's
absolute folder, and before numba 0.68 stamps it with the file's modification time: every
fresh clone (a CI run, a second checkout) compiled every kernel again (1.5–2 minutes) beside
kernels compiled from the very same code (issue 40, item 4). The folder numba is pointed at is
already keyed by the contents of every source a kernel can depend on
(:func:`baretether.jit.kernel_cache_folder`), so equal sources mean equal kernels here.

Imported by numba (``NUMBA_CACHE_LOCATOR_CLASSES``, set by
:func:`baretether.jit.use_kernel_cache_folder`) when a kernel is first decorated; files outside
the package go to numba's own locators, unchanged.
"""

from __future__ import annotations

import hashlib
import os
from functools import cache
from pathlib import Path
from typing import Any

from numba.core.caching import UserProvidedCacheLocator

__all__ = ["LOCATOR_CLASSES", "PackageCacheLocator"]

PACKAGE_ROOT = Path(__file__).resolve().parent

LOCATOR_CLASSES = ",".join(
    [
        f"{__name__}.PackageCacheLocator",
        # numba's own list (numba.core.caching.CacheImpl), for every other file
        "UserProvidedCacheLocator",
        "InTreeCacheLocator",
        "UserWideCacheLocator",
        "IPythonCacheLocator",
        "ZipCacheLocator",
    ]
)
"""The value of numba's ``CACHE_LOCATOR_CLASSES``: this locator first."""


def package_subpath(py_file: str) -> str | None:
    """The folder of ``py_file`` relative to the package's parent (``baretether/physics``), or
    None for a file outside the package."""
    try:
        return Path(py_file).resolve().parent.relative_to(PACKAGE_ROOT.parent).as_posix()
    except ValueError:
        return None


@cache
def _contents_hash(path: str, mtime_ns: int, size: int) -> bytes:
    """SHA-256 of a file's bytes; (mtime, size) in the key so that an edit during the process
    is hashed again."""
    return hashlib.sha256(Path(path).read_bytes()).digest()


class PackageCacheLocator(UserProvidedCacheLocator):
    """numba's ``NUMBA_CACHE_DIR`` locator with a path-independent folder and stamp, for the
    package's own modules."""

    @classmethod
    def get_suitable_cache_subpath(cls, py_file: str) -> str:
        return package_subpath(py_file) or super().get_suitable_cache_subpath(py_file)

    def __init__(self, py_func: Any, py_file: str) -> None:
        super().__init__(py_func, py_file)
        self.source_file = py_file

    def get_source_stamp(self) -> Any:
        status = os.stat(self.source_file)
        return _contents_hash(self.source_file, status.st_mtime_ns, status.st_size)

    @classmethod
    def from_function(cls, py_func: Any, py_file: str) -> Any:
        if package_subpath(py_file) is None:
            return None  # not ours: numba's next locator
        return super().from_function(py_func, py_file)
