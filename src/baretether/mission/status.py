"""The one set of status codes both propagators (DROMO, the averaged model) return from a chunk,
and what each ending is called in a result (:data:`ENDINGS`).

A chunk ends on a code: ``CHUNK`` (its steps or time are done: go on), ``INCLINATION`` (the
orbit turned by more than the cut-rate table's 0.5°: rebuild it), ``WINDOW`` (the environment's
window ends: extend it), ``CUT`` (a drawn cut of the tape: the averaged model's), or one that
ends the run. Numba reads these as compile-time constants.
"""

from __future__ import annotations

(
    CHUNK,
    FINAL_ALTITUDE,
    TIME,
    INCLINATION,
    WINDOW,
    TARGET_ALTITUDE,
    CUT,
    DIVERGED,
    INTERRUPTED,
) = range(9)

REENTERED = "reentered"
"""The status of a run that reached ``orbit.reentry_altitude_km``: its last stop (a falling
run passes the final altitude on the way, :attr:`DeorbitResult.final_altitude`)."""

ENDINGS = {
    FINAL_ALTITUDE: REENTERED,
    TIME: "time-limit",
    TARGET_ALTITUDE: "target-altitude",
    DIVERGED: "failed",
    INTERRUPTED: "interrupted",
}
"""The codes that end a run, and the result's status for each (:class:`DeorbitResult`):
``FINAL_ALTITUDE`` is the kernels' "the stop radius is reached", the last of which is re-entry."""
