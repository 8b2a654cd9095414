"""One bracketing root finder: false position with the Illinois modification (Dowell & Jarratt,
BIT 11, 168–174, 1971), as numba helpers a caller's loop uses around its own function.

False position keeps a bracket [lo, hi] whose ends have values of opposite sign; plain false
position converges slowly when one end never moves. The Illinois rule halves the value kept at
the end that stayed twice in a row, which makes the convergence superlinear (order ≈ 1.44).
"""

from __future__ import annotations

import math
from typing import NamedTuple

from baretether.jit import njit


@njit(inline="always")
def false_position(lo: float, hi: float, f_lo: float, f_hi: float) -> float:
    """The next point of a bracketed search (f_lo and f_hi of opposite sign): the secant's zero,
    or the midpoint when the secant fails (an infinite end, a flat function, a point outside)."""
    if math.isfinite(f_hi) and math.isfinite(f_lo) and f_hi != f_lo:
        x = hi - f_hi * (hi - lo) / (f_hi - f_lo)
        if lo < x < hi:
            return x
    return 0.5 * (lo + hi)


@njit(inline="always")
def illinois_keep(
    lo: float,
    hi: float,
    f_lo: float,
    f_hi: float,
    side: int,
    x: float,
    f: float,
    replaces_lo: bool,
) -> tuple[float, float, float, float, int]:
    """The bracket (lo, hi, f_lo, f_hi, side) after evaluating f(x): x replaces lo when
    ``replaces_lo`` (f has lo's sign), else hi; the value kept at the other end is halved when
    the same end was replaced the time before. ``side`` starts at 0."""
    if replaces_lo:
        return x, hi, f, f_hi * 0.5 if side == -1 else f_hi, -1
    return lo, x, f_lo * 0.5 if side == 1 else f_lo, f, 1


class Bracket(NamedTuple):
    """A bracketed search for a stop on a step (:func:`start_bracket`): the step lengths at
    both ends, their gaps to the stop (> 0: not reached; ≤ 0: reached), the Illinois rule's
    last side, and whether the reached end was found by the search (not given)."""

    lo: float
    hi: float
    f_lo: float
    f_hi: float
    side: int
    found: bool


@njit(inline="always")
def start_bracket(lo: float, hi: float, f_lo: float, f_hi: float) -> Bracket:
    """The search for the stop between a start not reached (f_lo > 0) and an end reached
    (f_hi ≤ 0)."""
    return Bracket(lo, hi, f_lo, f_hi, 0, False)


@njit(inline="always")
def on_the_stop(b: Bracket, tolerance: float, width: float, trust_end: bool) -> bool:
    """Whether the search is done: its reached end lies within ``tolerance`` of the stop
    (-tolerance < f_hi ≤ 0; the given end counts with ``trust_end``), or the bracket is
    narrower than ``width``. THE stop criterion of every propagator's locator (DROMO's final
    altitude, the averaged model's final altitude and its drawn cuts)."""
    near = (b.found or trust_end) and -tolerance < b.f_hi <= 0.0
    return near or b.hi - b.lo < width


@njit(inline="always")
def next_trial(b: Bracket) -> float:
    """The next step length to try (:func:`false_position`)."""
    return false_position(b.lo, b.hi, b.f_lo, b.f_hi)


@njit(inline="always")
def narrowed(b: Bracket, x: float, f: float) -> Bracket:
    """The bracket after trying x (gap f): x is the new start when not reached (f > 0), else
    the new reached end (:func:`illinois_keep`)."""
    lo, hi, f_lo, f_hi, side = illinois_keep(b.lo, b.hi, b.f_lo, b.f_hi, b.side, x, f, f > 0.0)
    return Bracket(lo, hi, f_lo, f_hi, side, b.found or f <= 0.0)
