"""The one loop both deorbit drivers run (DROMO's, the averaged model's): chunk after chunk,
the progress after each, the environment window extended, the cut-rate table rebuilt when the
orbit has turned, and Ctrl-C keeping what was computed; and the stops in turn (the final
altitude, then the re-entry: :func:`run_to_stops`).

A driver hands over ``advance`` (prepare and run one chunk of its propagator, returning a
:class:`ChunkEnd`) and ``extend_window`` (its rule for the window's new end); what differs
between the propagators (their state, their kernels, a drawn cut) stays in ``advance``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import NamedTuple

from baretether.mission import status as st
from baretether.mission.context import MissionContext
from baretether.mission.result import ProgressMeter


class ChunkEnd(NamedTuple):
    """How a chunk ended."""

    status: int
    """A :mod:`baretether.mission.status` code."""
    t: float
    """The time reached [s since J2000]."""
    watched_radius_m: float
    """The radius the stop watches (the progress meter's altitude) [m]."""
    inclination_rad: float
    """The orbit's inclination now (the cut-rate table's, when it is rebuilt)."""


def run_chunks(
    ctx: MissionContext,
    meter: ProgressMeter,
    advance: Callable[[], ChunkEnd],
    extend_window: Callable[[float], None],
    notes: list[str],
) -> int:
    """Run chunks until one ends the run (:data:`baretether.mission.status.ENDINGS`); returns
    its code, ``INTERRUPTED`` on Ctrl-C (every finished chunk is kept by ``advance``).
    ``extend_window(t)`` is called when a chunk reached the window's end at time t; the cut-rate
    table is rebuilt (and a note added) when a chunk ends on ``INCLINATION``."""
    try:
        while True:
            end = advance()
            meter(end.t, end.watched_radius_m)
            if end.status in st.ENDINGS:
                return end.status
            if end.status == st.WINDOW:
                extend_window(end.t)
            elif end.status == st.INCLINATION:
                ctx.update_inclination(end.inclination_rad, end.t)
                degrees = math.degrees(end.inclination_rad)
                notes.append(f"cut-rate table rebuilt at i = {degrees:.2f}°")
    except KeyboardInterrupt:
        return st.INTERRUPTED


def run_to_stops(
    ctx: MissionContext,
    meter: ProgressMeter,
    advance: Callable[[], ChunkEnd],
    extend_window: Callable[[float], None],
    notes: list[str],
    stops: int,
    passed: Callable[[int], None],
) -> int:
    """:func:`run_chunks` to each of ``stops`` stop radii in turn (the final altitude, then the
    re-entry or the hand-over): when a chunk reaches stop k before the last, ``passed(k)`` is
    called (the driver records where and lowers its stop) and the run goes on. Returns the code
    that ended the run (``FINAL_ALTITUDE``: the last stop was reached)."""
    for k in range(stops):
        code = run_chunks(ctx, meter, advance, extend_window, notes)
        if code != st.FINAL_ALTITUDE or k == stops - 1:
            return code
        passed(k)
    return st.FINAL_ALTITUDE
