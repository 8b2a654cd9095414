"""The shared step formulas and root finder (baretether.numerics) against analytic results.

Sources: y' = λy has the exact solution e^{λt}, and a method of order q has a local error
∝ h^{q+1} (Hairer, Nørsett & Wanner, Solving ODEs I, §II.1–II.4); the Dottie number, the root of
cos x = x, 0.7390851332151606416... (OEIS A003957); the Illinois method's superlinear
convergence (Dowell & Jarratt, BIT 11, 1971).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from baretether.numerics import rk, roots

LAMBDA = np.array([-1.3, 0.7])


def _f(y: np.ndarray) -> np.ndarray:
    return LAMBDA * y


def _rk4(y: np.ndarray, h: float) -> np.ndarray:
    def stage(a: float, k: np.ndarray) -> np.ndarray:
        out = np.empty(y.size)
        rk.stage_state(y, a, k, out)  # in place
        return out

    k1 = _f(y)
    k2 = _f(stage(0.5 * h, k1))
    k3 = _f(stage(0.5 * h, k2))
    k4 = _f(stage(h, k3))
    out = np.empty(y.size)
    rk.rk4_solution(y, h, k1, k2, k3, k4, out)
    return out


def _dopri5(y: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    k = np.zeros((rk.DOPRI5_STAGES, y.size))
    for i in range(rk.DOPRI5_STAGES):
        k[i] = _f(rk.dopri5_stage_state(y, h, k, i))
    return rk.dopri5_solution(y, h, k)


def _bs3(y: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    c = rk.BS3_C
    k1 = _f(y)
    k2 = _f(y + c[1] * h * k1)
    k3 = _f(y + c[2] * h * k2)
    y_new = rk.bs3_solution(y, h, k1, k2, k3)
    return y_new, rk.bs3_error(h, k1, k2, k3, _f(y_new))


def _local_error(step, h: float) -> float:
    y0 = np.array([1.0, 2.0])
    y = step(y0, h)
    y = y[0] if isinstance(y, tuple) else y
    return float(np.max(np.abs(y - y0 * np.exp(LAMBDA * h))))


@pytest.mark.parametrize(("step", "order"), [(_rk4, 4), (_dopri5, 5), (_bs3, 3)])
def test_local_error_has_the_method_order(step, order: int) -> None:
    """Halving h divides the local error by 2^{q+1} (to 5 % at these steps)."""
    e1, e2 = _local_error(step, 0.1), _local_error(step, 0.05)
    assert math.log2(e1 / e2) == pytest.approx(order + 1, abs=0.07)


@pytest.mark.parametrize(("step", "order"), [(_dopri5, 4), (_bs3, 2)])
def test_error_estimate_is_the_lower_order_local_error(step, order: int) -> None:
    """The embedded estimate falls as h^{q+1} of the lower order q, and it is close to the true
    error of the lower-order solution (the higher one being far more accurate)."""
    y0 = np.array([1.0, 2.0])
    ratios = []
    for h in (0.01, 0.005):
        y_high, err = step(y0, h)
        true_low = (y_high - err) - y0 * np.exp(LAMBDA * h)
        assert np.allclose(-err, true_low, rtol=0.1)
        ratios.append(float(np.max(np.abs(err))))
    assert math.log2(ratios[0] / ratios[1]) == pytest.approx(order + 1, abs=0.1)


def test_error_ratio_blocks_and_step_factor() -> None:
    err = np.array([3.0, 4.0, 0.0, 1.0, 0.0, 0.0])
    assert rk.error_ratio(err, np.array([1.0, 1.0]), 3) == 5.0  # |(3, 4, 0)|
    assert rk.error_ratio(err, np.array([10.0, 0.5]), 3) == 2.0  # |(1, 0, 0)| / 0.5
    assert rk.error_ratio(err, np.full(6, 2.0), 1) == 2.0  # max |err_i| / 2
    assert math.isnan(rk.error_ratio(np.array([0.0, math.nan, 0.0]), np.ones(3), 1))
    assert rk.step_factor(math.nan, -0.2) == 0.2
    assert rk.step_factor(0.0, -0.2) == 5.0
    assert rk.step_factor(1e-12, -0.2) == 5.0
    assert rk.step_factor(1e12, -0.25) == 0.2
    assert rk.step_factor(2.0, -1.0 / 3.0) == pytest.approx(0.9 * 2.0 ** (-1.0 / 3.0))


def test_illinois_finds_the_dottie_number_superlinearly() -> None:
    dottie = 0.7390851332151607

    def f(x: float) -> float:
        return math.cos(x) - x  # decreasing: positive at lo

    lo, hi, f_lo, f_hi, side = 0.0, 1.5, f(0.0), f(1.5), 0
    iterations = 0
    x = lo
    while abs(x - dottie) >= 1e-15 and iterations < 60:
        x = roots.false_position(lo, hi, f_lo, f_hi)
        fx = f(x)
        lo, hi, f_lo, f_hi, side = roots.illinois_keep(lo, hi, f_lo, f_hi, side, x, fx, fx > 0)
        assert lo <= dottie <= hi
        iterations += 1
    assert abs(x - dottie) < 1e-15
    assert iterations <= 12  # plain false position needs ~30 here


def test_false_position_falls_back_to_the_midpoint() -> None:
    assert roots.false_position(0.0, 2.0, -1.0, math.inf) == 1.0
    assert roots.false_position(0.0, 2.0, 1.0, 1.0) == 1.0


def test_the_stop_bracket_ends_within_its_tolerance_on_the_reached_side() -> None:
    """The one stop criterion (roots.Bracket, used by DROMO's and the averaged model's
    locators): on the gap cos x − x (> 0 before the stop at the Dottie number), the search ends
    on the reached side (gap ≤ 0) within the tolerance; the given end counts only when trusted;
    a bracket narrower than the width ends the search."""
    dottie = 0.7390851332151607

    def gap(x: float) -> float:
        return math.cos(x) - x

    b = roots.start_bracket(0.0, 1.5, gap(0.0), gap(1.5))
    for _ in range(60):
        if roots.on_the_stop(b, 1e-12, 0.0, False):
            break
        x = roots.next_trial(b)
        b = roots.narrowed(b, x, gap(x))
    assert b.found and -1e-12 < b.f_hi <= 0.0 and b.hi >= dottie and b.hi - dottie < 1e-11
    near_end = roots.start_bracket(0.0, 1.0, 1.0, -1e-13)
    assert roots.on_the_stop(near_end, 1e-12, 0.0, True)
    assert not roots.on_the_stop(near_end, 1e-12, 0.0, False)
    assert roots.on_the_stop(roots.start_bracket(0.0, 1e-4, 1.0, -1.0), 1e-12, 1e-3, False)
