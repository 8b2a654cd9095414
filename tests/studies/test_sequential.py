"""Sequential verdicts (issue 38, item 6): the error spent over the looks keeps a wrong verdict
at most α/2 = 5 % per rule whatever the look it stops at, measured by simulation on Bernoulli
sources near 0.9; a study of all-compliant samples stops at 60; a resumed one is the same."""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.stats import beta

from baretether.studies import sequential as sq
from baretether.studies.compliance import REQUIRED_PROBABILITY, binomial_interval, verdict


def _intervals(k: np.ndarray, n: int, confidence: float) -> tuple[np.ndarray, np.ndarray]:
    """binomial_interval over an array of successes (the same Clopper–Pearson formula)."""
    a = 1.0 - confidence
    with np.errstate(invalid="ignore"):
        lo = np.where(k == 0, 0.0, beta.ppf(a / 2, k, n - k + 1))
        hi = np.where(k == n, 1.0, beta.ppf(1 - a / 2, k + 1, n - k))
    return lo, hi


def _simulate(p: float, runs: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """The sequential procedure on ``runs`` Bernoulli(p) sources: each run's verdict (+1
    compliant, −1 not compliant, 0 undecided at the maximum) and its samples used."""
    rng = np.random.default_rng(seed)
    outcomes = rng.random((runs, sq.MAX_SAMPLES)) < p
    k_all = np.cumsum(outcomes, axis=1)
    result = np.zeros(runs, int)
    used = np.full(runs, sq.MAX_SAMPLES)
    open_ = np.ones(runs, bool)
    for look in range(1, sq.MAX_SAMPLES // sq.BATCH + 1):
        n = look * sq.BATCH
        lo, hi = _intervals(k_all[:, n - 1], n, 1.0 - sq.look_alpha(look))
        yes, no = open_ & (lo >= REQUIRED_PROBABILITY), open_ & (hi < REQUIRED_PROBABILITY)
        result[yes], result[no] = 1, -1
        used[yes | no] = n
        open_ &= ~(yes | no)
        if not open_.any():
            break
    return result, used


def test_the_vectorized_interval_is_the_studys() -> None:
    for k, n, c in ((0, 20, 0.9), (17, 20, 0.98), (59, 60, 0.99), (60, 60, 1 - 0.1 / 12)):
        lo, hi = _intervals(np.array([k]), n, c)
        assert (lo[0], hi[0]) == pytest.approx(binomial_interval(k, n, c), abs=1e-12)


@pytest.mark.parametrize(("p", "wrong"), [(0.86, 1), (0.89, 1), (0.91, -1), (0.95, -1)])
def test_the_error_rate_near_the_threshold(p: float, wrong: int) -> None:
    """A wrong verdict (compliant below 0.9, not compliant above) in at most α/2 = 5 % of 400
    runs (plus 3 standard errors of a 5 % rate). Measured (2026-12-24): wrong 0, 0, 1.5 %, 0
    at p = 0.86, 0.89, 0.91, 0.95 (the union bound is conservative); right 93 %, 6 %, 1.5 %,
    100 %, the median run using 900, 2000, 2000, 400 samples (printed with -s)."""
    result, used = _simulate(p, 400, seed=int(p * 1000))
    rate = float(np.mean(result == wrong))
    assert rate <= sq.ALPHA / 2 + 3 * np.sqrt(0.05 * 0.95 / 400), rate
    right = float(np.mean(result == -wrong))
    print(f"p = {p}: wrong {rate:.3f}, right {right:.3f}, median samples {np.median(used):.0f}")


def test_all_compliant_samples_decide_at_sixty() -> None:
    """With every sample compliant the first look that decides is the third (n = 60): the lower
    end (α_3/2)^(1/60) = 0.913 ≥ 0.9, while at n = 40 it is 0.887."""
    for look, decided in ((2, False), (3, True)):
        n = look * sq.BATCH
        interval = binomial_interval(n, n, 1.0 - sq.look_alpha(look))
        assert (verdict(interval) == "compliant") is decided
    assert sum(sq.look_alpha(j) for j in range(1, 100_000)) == pytest.approx(sq.ALPHA, rel=1e-4)


@pytest.mark.slow
def test_an_auto_study_stops_when_decided_and_resumes_exactly(tmp_path) -> None:
    """A low orbit whose samples all re-enter within 5 years (the tethered run in days, the
    natural decay in about a year and a half): `samples="auto"` stops at 60 samples, both rules
    compliant, the summary says how; a resumed folder (one case deleted) gives the same rows."""
    import baretether as bt
    from baretether.config import mission_from_toml
    from baretether.examples import example_text

    low = ["models.drag=true", 'numerics.integrator="averaged"', "orbit.apogee_altitude_km=450.0",
           "orbit.eccentricity=0.0", "orbit.final_altitude_km=250.0"]  # fmt: skip
    m = mission_from_toml(example_text("betsma_manual"), overrides=low)
    run = bt.compliance(m, "auto", project=tmp_path / "a", workers=2)
    s = run.summary
    assert run.complete and s["samples"] == 60 == len(run.rows)
    assert s["verdict_5_years"] == s["verdict_25_years"] == "compliant"
    assert s["sequential"]["looks"] == 3 and s["sequential"]["samples_used"] == 60
    assert s["interval_confidence"] == pytest.approx(1 - 0.1 / 12)
    (run.folder / "cases" / "case_0042.json").unlink()
    resumed = bt.compliance(m, "auto", project=tmp_path / "a", resume=True)
    assert resumed.rows == run.rows and resumed.summary["samples"] == 60
    saved = json.loads((resumed.folder / "summary.json").read_text())
    assert saved["sequential"]["method"].startswith("alpha spending")
