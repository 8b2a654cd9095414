"""The one guarded reader of every file a mission or a command names.

A path in a mission file, on the command line or in a web request is untrusted: it may name a
device (``/dev/zero`` never ends), a FIFO (a read blocks until someone writes), a socket, a
folder, a sparse file of a terabyte, or a file outside the project a server may show. Every
such file is read here, and only here:

- **regular files only**: the kind is checked with ``stat`` *before* the file is opened, and
  again on the open descriptor (``O_NONBLOCK``: opening a FIFO that appeared in between does
  not block either), so no read ever waits on a writer;
- **a size cap per kind** of file (:data:`SIZE_LIMITS`), checked on the size the file system
  reports and again while reading (a file that grows is cut off at the cap, not read to the end);
- **confinement** (:func:`confined_to`): while a server handles a request or runs a job, a file
  must resolve (links followed, ``..`` removed) inside one of the allowed folders, the project
  and the package's own data; the refusal is the same whether the path exists or not, and no
  error quotes a file's content.

Errors are :class:`UserFileError` (a ``ValueError``), one line naming the path, the kind of file
and what is wrong. This module is the lowest layer beside :mod:`baretether._fs` (the writer):
it imports nothing of the package.
"""

from __future__ import annotations

import contextlib
import contextvars
import errno
import os
import stat
from collections.abc import Iterable, Iterator
from pathlib import Path

MiB = 2**20

SIZE_LIMITS: dict[str, int] = {
    "mission file": 10 * MiB,  # a mission is a few kB
    "element-set file": 16 * MiB,  # 40 years of daily TLEs of one object are ~2 MB
    "space-weather file": 32 * MiB,  # CelesTrak's SW-All.txt: 2.5 MB
    "debris table": 8 * MiB,
    "run summary": 16 * MiB,  # summary.json, optimum.json: kB to a few MB
    "case file": 4 * MiB,  # cases/case_NNNN.json: one row
    "run history": 1024 * MiB,  # history.csv: a year of dense DROMO is ~100 MB
}
"""The largest file of each kind that is read (bytes); a larger one is refused unread."""

MAX_NESTING = 64
"""Deepest nesting of arrays/tables accepted in a parsed mission, JSON or XML file: a mission is
at most 4 deep; deeper is refused before any recursive code walks it."""


class UserFileError(ValueError):
    """A named file that is not read: missing, not a regular file, too large, outside the
    allowed folders, or not text. The message names the path and says why, in one line."""


_ALLOWED_ROOTS: contextvars.ContextVar[tuple[Path, ...] | None] = contextvars.ContextVar(
    "baretether_allowed_roots", default=None
)


@contextlib.contextmanager
def confined_to(roots: Iterable[str | Path]) -> Iterator[None]:
    """Within the block, :func:`read_bytes` reads only files that resolve inside ``roots``
    (a server's project folder and the package's data)."""
    resolved = tuple(Path(r).resolve() for r in roots)
    token = _ALLOWED_ROOTS.set(resolved)
    try:
        yield
    finally:
        _ALLOWED_ROOTS.reset(token)


def allowed_roots() -> tuple[Path, ...] | None:
    """The folders reads are confined to, or None (not confined: the CLI and the Python API)."""
    return _ALLOWED_ROOTS.get()


def confined_path(path: str | Path, roots: Iterable[Path]) -> Path | None:
    """The resolved ``path`` when it lies inside one of ``roots`` (links followed, so a link
    inside a root that points out is outside), else None; None as well for a name that cannot
    be a path (a NUL byte, too long)."""
    try:
        real = Path(os.path.realpath(path))
    except (OSError, ValueError):
        return None
    return real if any(real.is_relative_to(root) for root in roots) else None


def _outside_message(path: str | Path) -> str:
    return f"{_shown(path)}: must name a file inside the project folder (put the file there)"


def _shown(path: str | Path) -> str:
    """The path as an error shows it (cut to a readable length)."""
    text = str(path)
    return text if len(text) <= 160 else text[:100] + "…" + text[-40:]


def check_file(path: str | Path, kind: str) -> os.stat_result:
    """``stat`` of the regular file ``path`` that may be read as a ``kind``
    (:data:`SIZE_LIMITS`), without opening it. Raises :class:`UserFileError`."""
    limit = SIZE_LIMITS[kind]
    roots = allowed_roots()
    if roots is not None and confined_path(path, roots) is None:
        raise UserFileError(_outside_message(path))
    try:
        info = os.stat(path)
    except FileNotFoundError:
        raise UserFileError(f"{_shown(path)}: {kind} not found") from None
    except (OSError, ValueError) as exc:
        raise UserFileError(f"{_shown(path)}: {kind} cannot be read ({_reason(exc)})") from None
    _check_kind(path, kind, info, limit)
    return info


def _check_kind(path: str | Path, kind: str, info: os.stat_result, limit: int) -> None:
    mode = info.st_mode
    if stat.S_ISDIR(mode):
        raise UserFileError(f"{_shown(path)}: is a folder, not {_a(kind)}")
    if not stat.S_ISREG(mode):
        raise UserFileError(
            f"{_shown(path)}: is not a regular file (a device, FIFO or socket): not read as "
            f"{_a(kind)}"
        )
    if info.st_size > limit:
        raise UserFileError(
            f"{_shown(path)}: is {info.st_size / MiB:.1f} MiB, larger than {_a(kind)} may be "
            f"({limit // MiB} MiB): not read"
        )


def read_bytes(path: str | Path, kind: str) -> bytes:
    """The content of the regular file ``path``, read as a ``kind`` (module doc): at most its
    size cap, never blocking. Raises :class:`UserFileError`."""
    limit = SIZE_LIMITS[kind]
    check_file(path, kind)
    flags = os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0)
    try:
        fd = os.open(path, flags)
    except (OSError, ValueError) as exc:
        raise UserFileError(f"{_shown(path)}: {kind} cannot be read ({_reason(exc)})") from None
    try:
        _check_kind(path, kind, os.fstat(fd), limit)  # the file opened is the file checked
        chunks, total = [], 0
        while total <= limit:
            chunk = os.read(fd, min(MiB, limit + 1 - total))
            if not chunk:
                break
            chunks.append(chunk)
            total += len(chunk)
    except OSError as exc:
        raise UserFileError(f"{_shown(path)}: {kind} cannot be read ({_reason(exc)})") from None
    finally:
        os.close(fd)
    if total > limit:
        raise UserFileError(
            f"{_shown(path)}: grew past {limit // MiB} MiB while being read: not {_a(kind)}"
        )
    return b"".join(chunks)


def read_text(path: str | Path, kind: str) -> str:
    """The UTF-8 text of ``path`` (a byte-order mark dropped), read as :func:`read_bytes` reads.
    A file that is not text is refused with its kind, without quoting it."""
    data = read_bytes(path, kind)
    if b"\x00" in data:
        raise UserFileError(f"{_shown(path)}: is binary (NUL bytes), not {_a(kind)}")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise UserFileError(
            f"{_shown(path)}: is not UTF-8 text (byte {exc.start}): not {_a(kind)}"
        ) from None


def _a(kind: str) -> str:
    """The kind with its article: "a mission file", "an element-set file"."""
    return f"{'an' if kind[0] in 'aeiou' else 'a'} {kind}"


def _reason(exc: BaseException) -> str:
    if isinstance(exc, OSError):
        if exc.errno == errno.ENAMETOOLONG:
            return "the name is too long"
        return exc.strerror or exc.__class__.__name__
    return "not a possible file name"


def nesting_depth(value: object, limit: int = MAX_NESTING) -> int:
    """The nesting depth of parsed lists and dicts (a scalar is 0), counted without recursion
    and stopping at ``limit + 1``: the guard that runs before code that recurses."""
    deepest = 0
    stack: list[tuple[object, int]] = [(value, 0)]
    while stack:
        item, depth = stack.pop()
        if isinstance(item, dict):
            children: Iterable[object] = item.values()
        elif isinstance(item, list | tuple):
            children = item
        else:
            deepest = max(deepest, depth)
            continue
        deepest = max(deepest, depth + 1)
        if deepest > limit:
            return deepest
        stack.extend((child, depth + 1) for child in children)
    return deepest
