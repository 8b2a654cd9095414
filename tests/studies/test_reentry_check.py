"""Lifetime predictions on real re-entries (studies.reentry_check; issue 44, item 3).

Source: the development set in tests/data/reentries/ (19 real natural re-entries of 2019–2024:
TLEs as published in the keeptrack.space catalogue snapshots, decay days from the SATCAT copy,
corroborated where a source was found; its README gives every source). No constant was tuned
to it: the fit's constants are stated assumptions (studies.drag_fit), the method was chosen
among six on this set (the comparison is in docs/validation.md), and one number is estimated
from it, openly: the population's solar response β (studies.drag_law.POPULATION_SOLAR_EXPONENT,
the weighted mean of the objects' own β), used only for objects whose arcs cannot fit theirs."""

from __future__ import annotations

from pathlib import Path

import pytest

from baretether.config import mission_from_toml
from baretether.examples import example_text
from baretether.studies.reentry_check import check_reentries, read_reentry_set, score

DEV_SET = Path(__file__).parents[1] / "data" / "reentries" / "dev_set.json"


def test_the_set_reads_with_its_checked_element_sets() -> None:
    """19 objects, 3–9 element sets each (the README's counts), all of one object each."""
    cases = read_reentry_set(DEV_SET)
    assert len(cases) == 19
    assert all(6 <= len(c.lines) <= 18 for c in cases)
    assert {c.category for c in cases} == {"satellite", "cubesat", "rocket_body", "debris"}


@pytest.mark.slow
def test_predictions_on_real_reentries_do_not_regress() -> None:
    """The whole set, in the manual's example's environment (the shipped solar record, NRLMSIS
    2.1): measured 2026-12-24 mean |error| 5.6 %, 15 of 19 within 10 %, 9 predicted late, the
    90 % window covering 19 of 19 (7.2 % and 13 of 19 before the population's β; before
    issue 44, one pair of element sets: 9.1 %, 12 of 19, 13 late). The guard keeps a margin for
    platform noise, not for a worse method. Every object is predicted, the 1 kg cubesats too
    (no tape flies in a natural decay)."""
    base = mission_from_toml(example_text("betsma_manual"))
    rows = list(check_reentries(base, read_reentry_set(DEV_SET)))
    s = score(rows)
    assert s["predicted"] == 19, [r.get("error") for r in rows]
    assert s["mean_abs_error"] <= 0.065
    assert s["within_10_percent"] >= 14
    assert s["covered"] >= 17
    assert 5 <= s["predicted_late"] <= 14  # no lean: the old method predicted 13 of 19 late
