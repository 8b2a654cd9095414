"""Sequential verdicts: a compliance study that samples in batches until both rules are decided
(``--samples auto``), with an error control valid at every look.

Looking at a fixed-n 90 % Clopper–Pearson interval after every batch and stopping when it
excludes 0.9 inflates the error rate (physics-notes §11). Here the error is *spent* over the
looks by a union bound (Bonferroni over looks, an alpha-spending bound): look j (after j batches
of :data:`BATCH` samples) uses the exact (Clopper–Pearson) interval of confidence 1 − α_j with

    α_j = α / (j (j + 1)),    Σ_j α_j = α = :data:`ALPHA` = 0.10,

so the probability that *any* look's interval misses the true probability is at most α, and a
wrong verdict (``compliant`` when p < 0.9, or ``not compliant`` when p ≥ 0.9) needs the interval
to miss it on one side: at most α/2 = 5 % for each rule, however many looks are taken. The
study stops at the first look where both rules are decided, or at :data:`MAX_SAMPLES`. With every
sample compliant the first verdict comes at 60 samples (the lower end 0.0042^(1/60) = 0.913 ≥
0.9); a fixed n = 60 study's own 90 % interval would say so from 29 samples, a price of the
any-look guarantee. The error rate is measured by simulation in tests/studies/test_sequential.py.
"""

from __future__ import annotations

from typing import Any

ALPHA = 0.10
"""The error spent over all looks (two-sided): a wrong verdict at most ALPHA/2 per rule."""
BATCH = 20
"""Samples per look."""
MAX_SAMPLES = 2000
"""The most a sequential study draws (then it reports what it has, undecided if so)."""


def look_alpha(look: int, alpha: float = ALPHA) -> float:
    """α_j = α / (j (j + 1)) of look j ≥ 1 (module doc)."""
    return alpha / (look * (look + 1))


def look_of(samples: int, batch: int = BATCH) -> int:
    """The look a sample count is at: ⌈n / batch⌉ (a partial last batch counts as its look)."""
    return max(1, -(-samples // batch))


def method_record(samples: int, batch: int = BATCH) -> dict[str, Any]:
    """The summary's description of the sequential method at ``samples`` samples."""
    look = look_of(samples, batch)
    return {
        "method": "alpha spending over looks by a union bound: look j uses the exact "
        "(Clopper-Pearson) interval of confidence 1 - alpha/(j(j+1)); a wrong verdict has "
        "probability at most alpha/2 per rule at any look",
        "alpha": ALPHA,
        "batch": batch,
        "max_samples": MAX_SAMPLES,
        "looks": look,
        "confidence_at_this_look": 1.0 - look_alpha(look),
        "samples_used": samples,
    }
