"""Ctrl-C that waits: finish writing results before an interrupt takes effect.

A first Ctrl-C stops a propagation cleanly (it keeps what it computed); a second one, arriving
while those results are being written, must not lose them. :func:`deferred_interrupts` holds
SIGINT for the duration of a block and reports whether one arrived, so the caller can finish its
writes and then exit as interrupted.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager


class InterruptFlag:
    """Whether a SIGINT arrived during the block."""

    def __init__(self) -> None:
        self.raised = False


@contextmanager
def deferred_interrupts() -> Iterator[InterruptFlag]:
    """Within the block, SIGINT sets the flag instead of raising KeyboardInterrupt (main thread
    only; elsewhere signals cannot be handled and the block runs unprotected)."""
    flag = InterruptFlag()
    if threading.current_thread() is not threading.main_thread():
        yield flag
        return

    def hold(_signum: int, _frame: object) -> None:
        flag.raised = True

    previous = signal.signal(signal.SIGINT, hold)
    try:
        yield flag
    finally:
        signal.signal(signal.SIGINT, previous)
