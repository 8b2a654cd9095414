"""One bracketing root finder: false position with the Illinois modification (Dowell & Jarratt,
BIT 11, 168–174, 1971), as numba helpers a caller's loop uses around its own function.

False position keeps a bracket [lo, hi] whose ends have values of opposite sign; plain false
position converges slowly when one end never moves. The Illinois rule halves the value kept at
the end that stayed twice in a row, which makes the convergence superlinear (order ≈ 1.44).
"""

from __future__ import annotations

import math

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
