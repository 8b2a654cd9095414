"""The compliance study (studies.compliance, issue 26 items 3 and 5): drawn tape cuts, the exact
binomial intervals and verdicts, and the study's folder (resume identity).

Sources: Clopper & Pearson (Biometrika 26, 1934) for the interval's definition, checked against
scipy's binomial distribution (an independent computation, not the beta quantiles used by the
code); conservation-style limits for the cuts: a cut at the satellite end leaves the satellite
alone (its natural decay), a cut that never comes leaves the plain deorbit.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.stats import binom

from baretether.config import mission_from_toml
from baretether.examples import example_text
from baretether.mission.cuts import TetherCut
from baretether.mission.deorbit import run_deorbit, run_natural
from baretether.studies.compliance import (
    binomial_interval,
    compliance_cases,
    compliance_statistics,
    study_mission,
    verdict,
)

LOW_ORBIT = [
    "models.drag=true",
    'numerics.integrator="averaged"',
    "orbit.apogee_altitude_km=450.0",
    "orbit.eccentricity=0.0",
    "orbit.final_altitude_km=250.0",
]
"""The manual's satellite and tape from a 450 km circular orbit: a natural decay of ~1.4 years
(seconds of averaged model), so tethered and natural runs fit a test."""


def low_orbit(*extra: str):
    return mission_from_toml(example_text("betsma_manual"), overrides=[*LOW_ORBIT, *extra])


@pytest.mark.parametrize(("k", "n"), [(0, 10), (3, 10), (9, 10), (10, 10), (95, 100), (480, 500)])
def test_interval_is_the_exact_binomial_one(k: int, n: int) -> None:
    """Clopper–Pearson at 90 %: P(X ≥ k | p_lo) = 0.05 and P(X ≤ k | p_hi) = 0.05 (binomial
    tails from scipy.stats.binom), p_lo = 0 for k = 0 and p_hi = 1 for k = n."""
    lo, hi = binomial_interval(k, n)
    assert lo <= k / n <= hi
    if k == 0:
        assert lo == 0.0
    else:
        assert binom.sf(k - 1, n, lo) == pytest.approx(0.05, abs=1e-9)
    if k == n:
        assert hi == 1.0
    else:
        assert binom.cdf(k, n, hi) == pytest.approx(0.05, abs=1e-9)


def test_verdicts() -> None:
    """Compliant only when the interval's lower end reaches 0.9; 30 of 30 is not enough
    (lower end 0.905), 29 of 30 is undecided, 200 of 200 compliant, 150 of 200 not."""
    assert verdict(binomial_interval(30, 30)) == "compliant"
    assert verdict(binomial_interval(29, 30)) == "undecided: more samples"
    assert verdict(binomial_interval(200, 200)) == "compliant"
    assert verdict(binomial_interval(150, 200)) == "not compliant"
    assert binomial_interval(30, 30)[0] == pytest.approx(0.05 ** (1 / 30))


def test_a_cut_that_never_comes_is_the_plain_deorbit() -> None:
    m = low_orbit()
    plain = run_deorbit(m)
    uncut = run_deorbit(m, cuts=[TetherCut(1e9, 0.5)])
    assert uncut.cuts == []
    for name in ("time_s", "semi_major_axis_km", "expected_cuts", "I_av_A"):
        assert np.array_equal(uncut.columns[name], plain.columns[name])


def test_a_cut_at_the_satellite_is_the_natural_decay() -> None:
    """Cut at once at position 0: nothing stays attached, the satellite decays alone. Same
    days as run_natural within 0.1 % (tolerance 1e-8: at the default 1e-6 the two step
    sequences differ by 0.14 %, the averaged model's own integration error)."""
    m = low_orbit("numerics.tolerance=1e-8")
    natural = run_natural(m)
    cut = run_deorbit(m, cuts=[TetherCut(1e-12, 0.0)])
    assert cut.cuts[0]["kept_length_km"] == 0.0 and "natural decay" in cut.notes[0]
    assert natural.status == cut.status == "reentered"
    assert cut.deorbit_time_days == pytest.approx(natural.deorbit_time_days, rel=1e-3)
    assert cut.reentry_time_days == pytest.approx(natural.reentry_time_days, rel=1e-3)


def test_a_cut_happens_at_its_hazard_and_shortens_the_tape() -> None:
    """The cut comes when the accumulated N_c reaches the drawn hazard (the history has a row
    there); half the tape kept → a slower deorbit than the uncut one, faster than the natural
    decay; successive cuts count from the previous one; a cut within the insulated part (at
    the satellite end) leaves no bare tape: natural decay."""
    m = low_orbit()
    plain = run_deorbit(m)
    hazard = plain.expected_cuts / 2
    half = run_deorbit(m, cuts=[TetherCut(hazard, 0.5)])
    (event,) = half.cuts
    assert event["kept_length_km"] == pytest.approx(m.tether.length_km / 2)
    k = int(np.argmin(np.abs(half.columns["time_days"] - event["time_days"])))
    assert half.columns["time_days"][k] == pytest.approx(event["time_days"], abs=1e-9)
    assert half.columns["expected_cuts"][k] == pytest.approx(hazard, rel=1e-3)
    assert plain.deorbit_time_days < half.deorbit_time_days < 300.0
    # after the cut N_c grows at half the rate (the kept piece is half as long)
    twice = run_deorbit(m, cuts=[TetherCut(hazard, 0.5), TetherCut(hazard / 4, 0.5)])
    assert len(twice.cuts) == 2 and twice.cuts[1]["kept_length_km"] == pytest.approx(0.6875)
    insulated = run_deorbit(
        low_orbit("tether.insulated_length_km=1.0"), cuts=[TetherCut(hazard, 0.3)]
    )
    assert "no bare tape left" in insulated.notes[0]
    assert np.all(insulated.columns["abs_I_av_A"][insulated.columns["time_days"] > 10.0] == 0.0)


def test_cases_draw_cycles_and_cuts_per_sample() -> None:
    """Case k's draws do not depend on the number of samples (a resumed or extended study
    keeps them); each case's mission validates; cycles and cuts are drawn by default."""
    m, notes = study_mission(low_orbit("epoch.start=2032-01-01T00:00:00Z"))
    assert m.numerics.max_days >= 25 * 365.25 and notes
    five, three = compliance_cases(m, 5), compliance_cases(m, 3)
    assert [c.overrides for c in five[:3]] == [c.overrides for c in three]
    assert [c.draws for c in five[:3]] == [c.draws for c in three]
    assert len({c.inputs["cycle_26_amplitude_sfu"] for c in five}) == 5
    # issue 38, item 5: cycle 25 peaked in the record (2024-10): its amplitude is not drawn,
    # its length is; the drawn lengths are columns too
    assert all("cycle_25_amplitude_sfu" not in c.inputs for c in five)
    assert len({c.inputs["cycle_25_length_years"] for c in five}) == 5
    assert {"cycle_26_length_years", "cycle_27_amplitude_sfu"} <= set(five[0].inputs)
    assert all(len(c.draws["cuts"]) == 3 and 0.0 <= c.draws["cuts"][0][1] <= 1.0 for c in five)
    from baretether.studies.engine import case_mission

    drawn = case_mission(m, five[0])
    assert drawn.models.solar_forecast == "cycles"
    assert sum(drawn.models.solar_cycle_lengths_years) > 100.0
    off = study_mission(low_orbit("uncertainty.solar_cycles=false", "uncertainty.cuts=false",
                                  "uncertainty.plasma_density_sigma=0",
                                  "uncertainty.air_density_sigma=0"))[0]  # fmt: skip
    assert compliance_cases(off, 2)[1].overrides == () and compliance_cases(off, 2)[1].draws == {}


def test_statistics_of_rows() -> None:
    """The summary's numbers from a table of samples: 8 of 10 in 5 years, 10 of 10 in 25; the
    natural decay never re-enters (percentiles None)."""
    rows = []
    for k in range(10):
        years = 3.0 if k < 8 else 12.0
        rows.append(
            {
                "deorbit_time_days": years * 365.25 - 30.0,
                "reentry_time_days": years * 365.25,
                "status": "reentered",
                "expected_cuts_to_reentry": 0.02,
                "cut_probability_to_reentry": 0.0198,
                "cuts": int(k == 0),
                "expected_collisions_1cm": 1e-3,
                "expected_collisions_10cm": 1e-4,
                "natural_deorbit_time_days": 9132.25,
                "natural_reentry_time_days": None,
                "natural_status": "time-limit",
                "natural_expected_collisions_1cm": 1e-2,
                "natural_expected_collisions_10cm": 1e-3,
            }
        )
    s = compliance_statistics(rows)
    assert s["p_within_5_years"] == 0.8 and s["p_within_25_years"] == 1.0
    assert s["p_within_5_years_interval"] == list(binomial_interval(8, 10))
    assert s["verdict_5_years"] == "undecided: more samples"  # 8 of 10: [0.493, 0.963]
    assert s["verdict_25_years"] == "undecided: more samples"  # 10 of 10: lower end 0.741
    assert s["fraction_cut"] == 0.1
    assert s["reentry_years_percentiles"]["p50"] == pytest.approx(3.0)
    assert s["natural"]["reentry_years_percentiles"]["p50"] is None
    assert s["natural"]["verdict_25_years"] == "not compliant"
    assert not s["natural"]["expected_collisions_10cm_below_limit"]


@pytest.mark.slow
def test_study_folder_resumes_to_the_same_table(tmp_path) -> None:
    """A study of 3 samples, and one stopped after 2 and resumed: the same rows; summary.json
    holds the keys the issue asks for; the figure is written."""
    import baretether as bt

    m = low_orbit("epoch.start=2032-01-01T00:00:00Z")
    whole = bt.compliance(m, 3, project=tmp_path / "a")
    assert whole.complete and whole.folder.name == "cmp_0001"
    for key in ("samples", "p_within_5_years", "p_within_25_years", "p_within_5_years_interval",
                "p_within_25_years_interval", "verdict_5_years", "verdict_25_years",
                "reentry_years_percentiles", "fraction_cut", "natural"):  # fmt: skip
        assert key in whole.summary
    assert (whole.folder / "reentry_cdf.png").exists()
    part = bt.compliance(m, 3, project=tmp_path / "b")
    (part.folder / "cases" / "case_0002.json").unlink()
    resumed = bt.compliance(m, 3, project=tmp_path / "b", resume=True)
    assert resumed.rows == whole.rows
    saved = json.loads((resumed.folder / "summary.json").read_text())
    assert saved["samples"] == 3 and saved["verdict_25_years"] == whole.summary["verdict_25_years"]


@pytest.mark.slow
def test_compliance_and_natural_on_the_command_line(tmp_path) -> None:
    """`compliance` writes cmp_0001 and prints the verdicts beside the natural decay; `show`
    and `runs` know the folder; `deorbit --natural` runs the satellite alone (the same days as
    run_natural); both at once are refused with exit code 2."""
    from typer.testing import CliRunner

    from baretether.cli import app

    runner = CliRunner()
    path = tmp_path / "m.toml"
    path.write_text(example_text("betsma_manual"))
    sets = [x for item in LOW_ORBIT for x in ("--set", item)]
    project = str(tmp_path / "p")
    result = runner.invoke(app, ["compliance", str(path), "--samples", "2", "--workers", "1",
                                 "--project", project, *sets])  # fmt: skip
    assert result.exit_code == 0, result.output
    assert "re-entry within 25 years" in result.output and "natural decay" in result.output
    assert (tmp_path / "p" / "cmp_0001" / "summary.json").exists()
    shown = runner.invoke(app, ["show", str(tmp_path / "p" / "cmp_0001")])
    assert shown.exit_code == 0 and "re-entry within 5 years" in shown.output
    listed = runner.invoke(app, ["runs", "--project", project])
    assert listed.exit_code == 0 and "cmp_0001" in listed.output and "complian" in listed.output
    alone = runner.invoke(app, ["deorbit", str(path), "--natural", "--project", project, *sets])
    assert alone.exit_code == 0, alone.output
    assert "natural decay (the satellite alone)" in alone.output
    summary = json.loads((tmp_path / "p" / "run_0001" / "summary.json").read_text())
    expected = run_natural(low_orbit()).deorbit_time_days
    assert summary["run"] == "natural decay"
    assert summary["deorbit_time_days"] == pytest.approx(expected, rel=1e-12)
    both = runner.invoke(app, ["deorbit", str(path), "--natural", "--compare-natural"])
    assert both.exit_code == 2 and "give one" in both.output


def test_a_deployment_failure_probability_is_drawn_at_its_rate() -> None:
    """Issue 38, item 4: deployment_failure_probability = 0.3 over 1000 samples fails a
    fraction inside the binomial 99.9 % two-sided range of 0.3 (scipy.stats.binom), each case
    from its own stream (the first 200 of 1000 are the 200 of 200)."""
    m, _ = study_mission(low_orbit("uncertainty.deployment_failure_probability=0.3"))
    cases = compliance_cases(m, 1000)
    failed = sum(c.draws["deployment_failed"] for c in cases)
    lo, hi = binom.ppf(0.0005, 1000, 0.3), binom.ppf(0.9995, 1000, 0.3)
    assert lo <= failed <= hi, failed
    assert [c.draws for c in compliance_cases(m, 200)] == [c.draws for c in cases[:200]]
    assert all(c.inputs["deployment_failed"] == int(c.draws["deployment_failed"]) for c in cases)


def test_a_failed_deployment_is_the_natural_decay() -> None:
    """A sample whose tape did not deploy is the satellite's natural decay (row and ledger)."""
    from dataclasses import replace

    from baretether.studies.compliance import run_compliance_case

    m, _ = study_mission(low_orbit("uncertainty.cuts=false", "numerics.max_days=1000.0"))
    case = compliance_cases(m, 1)[0]
    failed = run_compliance_case(m, replace(case, draws={"deployment_failed": True})).row
    assert failed["deployment_failed"] and failed["cuts"] == 0
    assert failed["reentry_time_days"] == pytest.approx(failed["natural_reentry_time_days"])
    assert failed["expected_collisions_1cm"] == failed["natural_expected_collisions_1cm"]
    flown = run_compliance_case(m, case).row
    assert (
        not flown["deployment_failed"]
        and flown["reentry_time_days"] < 0.5 * failed["reentry_time_days"]
    )


def test_a_cathode_failure_stops_the_current_at_its_time() -> None:
    """Issue 38, item 4: the one hollow cathode fails on day 20: no current from then on (the
    history's |I| is zero after it, not before), so the deorbit is slower; with two cathodes
    the tape goes on with one; an LWT tape (no cathode) is not changed by a drawn failure."""
    m = low_orbit()
    plain = run_deorbit(m)
    failed = run_deorbit(m, emitter_failures_days=[20.0])
    t, current = failed.columns["time_days"], failed.columns["abs_I_av_A"]
    assert np.all(current[(t > 20.0 + 1e-6) & (t <= failed.deorbit_time_days)] == 0.0)
    assert np.any(current[t < 20.0] > 0.0)
    assert np.any(np.isclose(t, 20.0, atol=1e-6))  # the chunk ends on the failure
    assert failed.deorbit_time_days > plain.deorbit_time_days
    assert any("failed on day 20.0: no current" in n for n in failed.notes)
    two = low_orbit("tether.hollow_cathodes=2")
    one_left = run_deorbit(two, emitter_failures_days=[20.0])
    assert any("goes on with the other" in n for n in one_left.notes)
    later = one_left.columns["time_days"] > 20.0 + 1e-6
    assert np.any(one_left.columns["abs_I_av_A"][later] > 0.0)


def test_model_error_factors_reach_the_run() -> None:
    """Issue 38, item 4: the drawn factors are the sample's models.electron_density_scale and
    models.air_density_scale; at the start (the same state) the history's n_e and ρ are the
    unscaled ones times the factor, exactly; a compliance study draws them by default (σ 0.3
    and 0.15, lognormal of median 1: the log of 2000 draws has mean ≈ 0, std ≈ σ)."""
    m = low_orbit()
    base = run_deorbit(m)
    scaled = run_deorbit(
        low_orbit("models.electron_density_scale=1.7", "models.air_density_scale=0.6")
    )
    assert scaled.columns["n_e_m3"][0] == pytest.approx(1.7 * base.columns["n_e_m3"][0], rel=1e-12)
    assert scaled.columns["air_density_kg_m3"][0] == pytest.approx(
        0.6 * base.columns["air_density_kg_m3"][0], rel=1e-12
    )
    study, _ = study_mission(m)
    cases = compliance_cases(study, 2000)
    for key, sigma in (("electron_density_scale", 0.3), ("air_density_scale", 0.15)):
        logs = np.log([c.inputs[key] for c in cases])
        assert abs(logs.mean()) < 4 * sigma / np.sqrt(logs.size)
        assert logs.std(ddof=1) == pytest.approx(sigma, rel=0.1)
    assert f"models.electron_density_scale={cases[0].inputs['electron_density_scale']!r}" in (
        cases[0].overrides
    )
    off = study_mission(
        low_orbit("uncertainty.plasma_density_sigma=0", "uncertainty.air_density_sigma=0")
    )[0]
    assert "air_density_scale" not in compliance_cases(off, 1)[0].inputs


def test_late_samples_by_cause() -> None:
    """The summary's late samples by cause: a failed deployment first, then a cathode failure,
    then a cut, else a slow decay."""

    def row(years: float, **kw) -> dict:
        r = {"deorbit_time_days": 100.0, "reentry_time_days": years * 365.25,
             "status": "reentered", "expected_cuts_to_reentry": 0.01, "cuts": 0,
             "deployment_failed": False, "emitter_failures": 0,
             "expected_collisions_1cm": 0.0, "expected_collisions_10cm": 0.0,
             "natural_deorbit_time_days": 9000.0, "natural_reentry_time_days": None,
             "natural_status": "time-limit", "natural_expected_collisions_1cm": 0.0,
             "natural_expected_collisions_10cm": 0.0}  # fmt: skip
        r.update(kw)
        return r

    rows = [row(1.0), row(7.0, deployment_failed=True, cuts=1), row(8.0, emitter_failures=1),
            row(9.0, cuts=2), row(6.0), row(30.0)]  # fmt: skip
    s = compliance_statistics(rows)
    assert s["late_by_cause_5_years"] == {
        "deployment": 1 / 6,
        "emitter": 1 / 6,
        "cut": 1 / 6,
        "slow decay": 2 / 6,
    }
    assert s["late_by_cause_25_years"] == {
        "deployment": 0.0,
        "emitter": 0.0,
        "cut": 0.0,
        "slow decay": 1 / 6,
    }


def test_the_study_step_of_a_mission_with_its_own_step() -> None:
    """A DROMO mission with its own step (Δσ in rad) gets a compliance study: the averaged
    model cannot take Δσ = 0.3 as a Δt of 0.3 s (the previous main refused the study: "step =
    0.3 is out of range for integrator = 'averaged'"), so it steps at most the study's 10 days,
    said in a note. An averaged step the user gave below a day is kept, with a note of what it
    costs (a 1-hour cap made each sample's natural decay ~100 s instead of ~1 s)."""
    from baretether.config import with_overrides
    from baretether.studies.compliance import STUDY_STEP_S, study_mission

    base = mission_from_toml(example_text("betsma_manual"))
    study, notes = study_mission(with_overrides(base, ["numerics.step=0.3"]))
    assert study.numerics.integrator == "averaged" and study.numerics.step == STUDY_STEP_S
    assert any("DROMO's Δσ [rad]" in note for note in notes)
    small = with_overrides(base, ['numerics.integrator="circular"', "numerics.step=3600.0"])
    study, notes = study_mission(small)
    assert study.numerics.step == 3600.0
    assert any("numerics.step = 3600 s caps" in note for note in notes)


def test_a_natural_decay_is_shared_by_every_tape_of_the_same_sample(monkeypatch) -> None:
    """A sample's natural decay does not depend on the tape (no current, no tether area): two
    missions that differ in their tape only get one natural decay, computed once in the
    process (a requirement search's candidates share their samples' decays), equal to the
    natural decay of the mission with its tape (the row's numbers exactly)."""
    from baretether.mission.summary import collision_ledger
    from baretether.studies import compliance

    monkeypatch.setattr(compliance, "_natural_rows", type(compliance._natural_rows)())
    runs: list[object] = []
    original = run_natural

    def counted(m, *args, **kwargs):
        runs.append(m)
        return original(m, *args, **kwargs)

    monkeypatch.setattr("baretether.mission.deorbit.run_natural", counted)
    m = low_orbit()
    shorter = low_orbit("tether.length_km=1.0", "tether.width_cm=2.0")
    first = compliance.natural_decay_row(m)
    assert compliance.natural_decay_row(shorter) == first and len(runs) == 1
    assert runs[0].tether is None  # flown as the satellite alone
    assert compliance.natural_decay_row(low_orbit("satellite.mass_kg=400.0")) != first
    own = run_natural(m)
    ledger = collision_ledger(m, own, tethered=False)
    assert first["natural_reentry_time_days"] == own.reentry_time_days
    assert first["natural_deorbit_time_days"] == own.deorbit_time_days
    assert first["natural_expected_collisions_10cm"] == ledger["expected_collisions_10cm"]
