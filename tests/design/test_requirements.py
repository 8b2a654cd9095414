"""Requirements on a design (baretether.design.requirements; issue 39, item 3): the lightest
kit of the design table meeting every requirement when flown.

Checked against things the search does not compute itself: an independent deorbit of the
answer on the averaged model, an independent compliance study of it (another seed), and the
table's own ordering by kit mass (every lighter design flown failed, or its estimate missed by
more than the screening margin).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from baretether import api
from baretether.config import mission_from_toml, with_overrides
from baretether.design.requirements import (
    SCREEN_MARGIN,
    estimated_value,
    parse_requirement,
    search,
)
from baretether.examples import example_text

SMALL_GRID = [
    'optimization.parameters=["length", "width"]',
    "optimization.length_km={min = 2.0, max = 4.0, step = 0.5}",
    "optimization.width_cm={min = 0.5, max = 1.5, step = 0.25}",
]


def test_requirements_are_parsed_or_refused_by_name() -> None:
    r = parse_requirement(" reentry_years <= 5 ")
    assert (r.key, r.op, r.value) == ("reentry_years", "<=", 5.0) and r.met(4.9)
    assert not r.met(5.1) and not r.met(math.nan)
    assert parse_requirement("p_within_5_years>=0.9").rule_years == 5
    for bad, words in (
        ("reentry_years = 5", "KEY OP VALUE"),
        ("mass<=3", "unknown key 'mass'"),
        ("cut_probability<=5", "in [0, 1]"),
        ("p_within_7_years>=0.9", "unknown key .p_within_7_years."),
        ("deorbit_days<=-1", "> 0"),
    ):
        with pytest.raises(ValueError, match=words.replace("[", r"\[").replace("]", r"\]")):
            parse_requirement(bad)


def test_the_lightest_design_meeting_the_requirements() -> None:
    """On a 3 × 3 grid of the manual's example: the answer meets both requirements when flown
    by an independent deorbit; every lighter design was flown and failed, or was passed over
    because its estimate missed a bound by more than the margin."""
    m = mission_from_toml(example_text("betsma_manual"), overrides=[
        'optimization.parameters=["length", "width"]',
        "optimization.length_km={min = 2.5, max = 3.5, step = 0.5}",
        "optimization.width_cm={min = 0.75, max = 1.25, step = 0.25}",
    ])  # fmt: skip
    wanted = ["reentry_years<=0.6", "cut_probability<=0.04"]
    run = api.optimize(m, require=wanted)
    answer = run.optimum["requirement"]
    assert answer["status"] == "met"
    design = answer["design"]
    again = api.deorbit(m, [*design["overrides"], 'numerics.integrator="averaged"'])
    assert again.summary.reentry_time_days / 365.25 <= 0.6
    assert again.summary.cut_probability <= 0.04
    assert run.chosen_tape() == design["overrides"]
    table = run.result.table
    requirements = [parse_requirement(w) for w in wanted]
    lighter = table["tether_system_mass_kg"] < design["estimated_tether_system_mass_kg"]
    flown_rows = {f["row"]: f for f in answer["flown"]}
    for row in np.flatnonzero(lighter):
        if row in flown_rows:
            assert flown_rows[row]["failed"], row
        else:
            misses = [r.miss(estimated_value(r, table, row)) for r in requirements]
            assert max(misses) > SCREEN_MARGIN, row


def test_a_requirement_that_cannot_be_met_names_the_closest() -> None:
    """No tape of the grid re-enters within 10 days: the answer says so, with the closest
    flown design and what it missed."""
    m = mission_from_toml(example_text("betsma_manual"), overrides=SMALL_GRID)
    answer = api.optimize(m, require=["deorbit_days<=10"]).optimum["requirement"]
    assert answer["status"] == "not met" and "no design of the table meets" in answer["reason"]
    if answer["flown"]:
        assert answer["closest"]["failed"] == ["deorbit_days <= 10"]
    else:  # every estimate missed by more than the margin
        assert answer["screened_by_the_estimate"] > 0


@pytest.mark.slow
def test_a_rule_requirement_runs_the_sequential_compliance_study() -> None:
    """``p_within_5_years>=0.9`` on the manual's own tape (one design): the candidate's
    compliance study is sequential (whole batches of 20, decided), the answer's interval's
    lower end is ≥ 0.9, and an independent compliance study of the chosen design (another
    seed, 20 samples) agrees: its own 90 % interval reaches above 0.9 (measured: 60 of 60
    samples in time, 0.913–1.000, then the check's 20 of 20). From a 450 km circular orbit
    (the natural decay each sample also flies takes ~1.4 years, not the 25 years from 800 km:
    30 s on this machine instead of 77 s; the verdict's mechanism is the same)."""
    low_orbit = [
        "models.drag=true",
        'numerics.integrator="averaged"',
        "orbit.apogee_altitude_km=450.0",
        "orbit.eccentricity=0.0",
        "orbit.final_altitude_km=250.0",
    ]
    overrides = ["optimization.parameters=[]", *low_orbit]
    m = mission_from_toml(example_text("betsma_manual"), overrides=overrides)
    run = api.optimize(m, require=["p_within_5_years>=0.9"])
    answer = run.optimum["requirement"]
    assert answer["status"] == "met"
    study = answer["design"]["compliance"]
    assert study["samples"] % 20 == 0 and study["verdict_5_years"] == "compliant"
    low, _ = answer["design"]["intervals"]["p_within_5_years >= 0.9"]
    assert low >= 0.9
    check = api.compliance(with_overrides(m, ["uncertainty.seed=777"]), 20, run.chosen_tape())
    assert check.summary["p_within_5_years_interval"][1] >= 0.9


def test_search_passes_over_designs_the_estimate_rules_out() -> None:
    """A requirement the estimate says every design misses by far (a kit under 1 g) flies
    nothing, and a rule's requirement needs a compliance study to be given."""
    m = mission_from_toml(example_text("betsma_manual"), overrides=SMALL_GRID)
    table = api.optimize(m, estimate="first-day").result.table
    out = search(m, table, [], [parse_requirement("system_mass_kg<=0.001")])
    assert out["status"] == "not met" and out["flown"] == []
    assert out["screened_by_the_estimate"] == table["Pi"].size
    with pytest.raises(ValueError, match="compliance"):
        search(m, table, [], [parse_requirement("p_within_5_years>=0.9")])
