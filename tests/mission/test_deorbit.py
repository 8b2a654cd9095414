"""Whole deorbits: circular model against DROMO, outputs, CLI, interruption.

Measured on the manual's example made circular (800 km, 71°, 2013, 2.75 km × 1 cm × 50 µm, one
cathode, IGRF, PyIRI with the IRI-2016 topside, NASA-91, the recorded solar activity; 2026-12-15):
DROMO 196.3 days, circular model 196.7 days (0.2 % apart; both raise the inclination by 2.48°).
The old circular model, at constant inclination, gave 182.2 days (7.2 %). The averaged model
against DROMO on more cases: tests/mission/test_averaged.py.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from baretether.cli import app
from baretether.config import mission_from_toml
from baretether.constants import EARTH_RADIUS_M
from baretether.examples import example_text
from baretether.mission.deorbit import run_deorbit
from baretether.mission.summary import deorbit_summary, final_altitude_row

CIRCULAR = ["orbit.apogee_altitude_km=800.0", "orbit.eccentricity=0.0"]


@pytest.fixture(scope="module")
def circular_runs():
    text = example_text("betsma_manual")
    dromo = run_deorbit(mission_from_toml(text, overrides=CIRCULAR))
    circ_mission = mission_from_toml(text, overrides=[*CIRCULAR, 'numerics.integrator="circular"'])
    return dromo, run_deorbit(circ_mission), circ_mission


def test_circular_model_agrees_with_dromo(circular_runs) -> None:
    dromo, circular, _ = circular_runs
    assert dromo.status == circular.status == "reentered"
    assert circular.deorbit_time_days == pytest.approx(dromo.deorbit_time_days, rel=0.03)
    assert circular.cut_probability == pytest.approx(dromo.cut_probability, rel=0.03)
    assert circular.reentry_time_days == pytest.approx(dromo.reentry_time_days, rel=0.01)


def _at_final(result, name: str) -> float:
    """A history column where the run passed the final altitude (on its way to re-entry)."""
    return float(result.columns[name][final_altitude_row(result)])


def test_dromo_ends_on_the_final_altitude(circular_runs) -> None:
    """The last step is shortened to end on the stop (regula falsi on the step length): the
    final radius is the mission's to the 1 m tolerance of dromo.STOP_GAP_TOLERANCE_M, not the
    first state past it (a whole step of the default Δσ = 0.4 decays ~0.4 km here). Source: the
    stop's own definition, radius = R_E + final altitude."""
    dromo, _, _ = circular_runs
    assert _at_final(dromo, "altitude_km") == pytest.approx(350.0, abs=1.5e-3)
    assert _at_final(dromo, "altitude_km") <= 350.0
    assert dromo.deorbit_time_days == pytest.approx(_at_final(dromo, "time_days"), abs=1e-9)
    # and it goes on to re-entry, ending on the re-entry altitude the same way
    assert dromo.columns["altitude_km"][-1] == pytest.approx(120.0, abs=1.5e-3)


def test_dromo_ends_on_the_final_perigee() -> None:
    """An eccentric orbit stops when its osculating perigee reaches the final altitude, to 1 m,
    with RK4 and with the adaptive Dormand–Prince integrator (manual example, initial perigee
    728.6 km, stopped at 725 km)."""
    text = example_text("betsma_manual")
    for numerics in (["numerics.step=0.1"], ["numerics.tolerance=1e-9"]):
        mission = mission_from_toml(text, overrides=["orbit.final_altitude_km=725.0", *numerics])
        result = run_deorbit(mission)
        assert result.status == "reentered"
        assert _at_final(result, "perigee_altitude_km") == pytest.approx(725.0, abs=1.5e-3)
    # issue 30, item 4: the input's target and what was reached, named apart in the summary
    summary = deorbit_summary(mission, result)
    assert summary["target_perigee_altitude_km"] == 725.0
    assert summary["final_perigee_altitude_km"] == pytest.approx(725.0, abs=1.5e-3)
    assert summary["final_mean_altitude_km"] == pytest.approx(
        _at_final(result, "semi_major_axis_km") - EARTH_RADIUS_M / 1e3, abs=1e-9
    )


def _low(apogee_km: float, final_km: float, *numerics: str) -> float:
    text = example_text("betsma_manual")
    overrides = [
        f"orbit.apogee_altitude_km={apogee_km}",
        "orbit.eccentricity=0",
        f"orbit.final_altitude_km={final_km}",
        f"orbit.reentry_altitude_km={min(final_km, 120.0)}",
        "models.drag=true",
        *numerics,
    ]
    result = run_deorbit(mission_from_toml(text, overrides=overrides))
    assert result.status == "reentered"
    return result.deorbit_time_days * 86400.0


def test_circular_step_follows_a_fast_low_decay() -> None:
    """Issue 18, defect 3: 150 → 100 km with drag took 102 s at the old circular model's 1 h
    step and 1680 s at 10 s. The averaged model's error control shortens its steps where the
    decay needs it, so the default (5-day) longest step gives the answer of a 10-minute one;
    at 250 → 200 km, where the decay takes 19 orbits, it agrees with DROMO to one orbit. Below
    ~150 km the decay takes less than an orbit and the orbit-averaged premise fails (DROMO:
    3439 s): see docs/validation.md."""
    circular = ['numerics.integrator="circular"']
    default = _low(150.0, 100.0, *circular)
    assert default == pytest.approx(_low(150.0, 100.0, *circular, "numerics.step=600.0"), rel=0.005)
    # 250 → 200 km takes 19 orbits; DROMO stops at one phase of the last, which the averaged
    # model does not resolve: they agree to within that orbit's period (measured: 4170 s)
    period_s = 2.0 * np.pi * np.sqrt((EARTH_RADIUS_M + 200e3) ** 3 / 398600.436233e9)
    assert abs(_low(250.0, 200.0, *circular) - _low(250.0, 200.0)) < period_s


def test_history_and_summary(circular_runs) -> None:
    dromo, circular, mission = circular_runs
    for result in (dromo, circular):
        cols = result.columns
        assert np.all(np.diff(cols["time_s"]) > 0)
        # DROMO's radius, the averaged model's mean perigee a(1 − e), pass the final altitude
        assert _at_final(result, "perigee_altitude_km") == pytest.approx(350.0, abs=5.0)
        assert np.all(np.diff(cols["expected_cuts"]) >= -1e-15)
        for name in (
            "n_e_m3",
            "E_m_V_m",
            "B_nT",
            "i_av",
            "I_av_A",
            "L_star_m",
            "I_max_A",
            "V_max_V",
            "f_e",
            "semi_major_axis_km",
            "inclination_deg",
        ):
            assert np.all(np.isfinite(cols[name])), name
    summary = deorbit_summary(mission, circular)
    for key in (
        "deorbit_time_days",
        "reentry_time_days",
        "expected_cuts",
        "cut_probability",
        "conductive_mass_ratio",
        "max_current_A",
        "max_voltage_V",
    ):
        assert key in summary
    assert summary["conductive_mass_ratio"] == pytest.approx(0.007425)


def test_interrupt_keeps_partial_history() -> None:
    mission = mission_from_toml(
        example_text("betsma_manual"),
        overrides=[*CIRCULAR, 'numerics.integrator="circular"'],
    )
    calls = []

    def progress(report) -> None:
        calls.append(report.days)
        assert 0.0 <= report.fraction <= 1.0
        if report.days > 20.0:
            raise KeyboardInterrupt

    result = run_deorbit(mission, progress=progress)
    assert result.status == "interrupted"
    assert 20.0 < result.deorbit_time_days < 60.0 and len(result.columns["time_s"]) > 5


@pytest.mark.slow
def test_cli_deorbit_and_scan(tmp_path: Path) -> None:
    runner = CliRunner()
    path = tmp_path / "m.toml"
    path.write_text(example_text("betsma_manual"))
    args = [
        "deorbit",
        str(path),
        "--project",
        str(tmp_path / "runs"),
        "--set",
        'numerics.integrator="circular"',
    ]
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    folder = tmp_path / "runs" / "run_0001"
    summary = json.loads((folder / "summary.json").read_text())
    assert summary["status"] == "reentered" and summary["versions"]["PyIRI"]
    header = (folder / "history.csv").read_text().splitlines()[0].split(",")
    assert "time_days" in header and "I_av_A" in header
    mission_from_toml((folder / "mission.toml").read_text())  # the resolved mission reloads
    result = runner.invoke(app, [*args, "--scan", "tether.length_km=2.5:3.0:0.5"])
    assert result.exit_code == 0, result.output
    folder = tmp_path / "runs" / "scan_0001"  # the layout of `scan` (one batch path)
    scan = (folder / "cases.csv").read_text().splitlines()
    assert len(scan) == 3 and scan[0].startswith("case,tether.length_km")
    assert scan[1].startswith("0,2.5,")
    assert (folder / "cases" / "case_0000.csv").exists()  # each case's history kept
    assert (folder / "cases" / "case_0001.csv").exists()
    bad = runner.invoke(app, [*args, "--scan", "tether.length_km=3:2:0.5"])
    assert bad.exit_code == 2 and "STOP" in bad.output
    bad = runner.invoke(app, [*args, "--scan", "tether.length_km=-1:1:1"])
    assert bad.exit_code == 2 and "tether.length_km" in bad.output


def test_summary_names_the_solar_indices(circular_runs) -> None:
    _, circular, mission = circular_runs
    solar = deorbit_summary(mission, circular)["solar_activity"]
    assert solar["solar_indices"] == "record"
    assert str(solar["solar_source_file"]).endswith("SW-All.txt")
    assert solar["solar_first_day"] == "2013-01-01"
    assert solar["solar_days_observed"] > 100 and solar["solar_days_synthetic"] == 0


def test_long_mission_sees_the_solar_cycle() -> None:
    """Eleven years from the 2008 minimum with the circular model: the orbit-averaged n_e at
    the (slowly falling) altitude follows the recorded cycle, low in 2008–2009 and 2019, high
    around the 2014 maximum (the record's smoothed F10.7: 69 → 145 → 70 sfu)."""
    mission = mission_from_toml(
        example_text("betsma_manual"),
        overrides=[
            'numerics.integrator="circular"',
            "satellite.mass_kg=1000.0",
            "tether.length_km=0.3",
            "orbit.apogee_altitude_km=850.0",
            "orbit.eccentricity=0.0",
            "epoch.start=2008-12-01T00:00:00Z",
            "numerics.max_days=4000.0",
        ],
    )
    cols = run_deorbit(mission).columns
    years = 2008.92 + cols["time_days"] / 365.25
    n_e = cols["n_e_m3"]

    def mean_over(a: float, b: float) -> float:
        return float(np.mean(n_e[(years >= a) & (years < b)]))

    assert mean_over(2014.0, 2015.0) > 2.0 * mean_over(2009.0, 2010.0)
    assert mean_over(2014.0, 2015.0) > 2.0 * mean_over(2019.0, 2019.9)


def test_dromo_history_memory_is_bounded(monkeypatch: pytest.MonkeyPatch) -> None:
    """Past MAX_HISTORY_ROWS the kept history is thinned and saved half as often, so memory is
    bounded whatever the mission's length (here shrunk: 200 rows, chunks of 500 steps)."""
    from baretether.mission import dromo_driver as deorbit_module

    monkeypatch.setattr(deorbit_module, "MAX_HISTORY_ROWS", 200)
    monkeypatch.setattr(deorbit_module, "CHUNK_STEPS", 500)
    mission = mission_from_toml(
        example_text("betsma_manual"), overrides=['numerics.stop="time"', "numerics.max_days=3.0"]
    )
    result = run_deorbit(mission)
    t = result.columns["time_days"]
    assert result.status == "time-limit" and t[-1] == pytest.approx(3.0, abs=0.01)
    assert len(t) < 2 * 200 + 500 // 5 + 2
    assert np.all(np.diff(t) > 0)
    assert any("thinned" in note for note in result.notes)


def test_warnings_for_extrapolated_field_synthetic_cycle_and_no_current() -> None:
    """Issue 18, defect 11 (the parts issue 14 touches): a run past IGRF-14's end and into the
    synthetic solar cycle says so; a tape too short to beat the hollow-cathode drop (0.1 km:
    E_m L ≈ 15 V < 20 V) says it never carried current."""
    circular = ['numerics.integrator="circular"', 'numerics.stop="time"']
    long_run = mission_from_toml(
        example_text("betsma_manual"),
        overrides=[
            *circular,
            "epoch.start=2029-06-01T00:00:00Z",
            "numerics.max_days=5000.0",
            "satellite.mass_kg=50000.0",
        ],
    )
    warnings = run_deorbit(long_run).warnings
    assert any("past the end of IGRF-14" in w for w in warnings), warnings
    assert any("synthetic solar cycle" in w for w in warnings), warnings
    short = mission_from_toml(
        example_text("betsma_manual"),
        overrides=[*circular, "tether.length_km=0.1", "numerics.max_days=5.0"],
    )
    assert "the tether carried no current during the whole run" in run_deorbit(short).warnings


@pytest.mark.parametrize(("start", "extrapolated"), [("2032-03-01", 2.84), ("2060-06-01", 0.0)])
def test_missions_after_igrf_run_warn_and_say_which_field(start: str, extrapolated: float) -> None:
    """Issue 26, item 1: a mission from 2032 or 2060 runs (averaged model, 400 days), warns
    that it goes past IGRF-14, and its summary says which field and which indices it used: from
    2032-03-01 the secular variation continues for 2.84 years (to 2035-01-01, within a day), the
    rest on the held 2035 field; from 2060 all of it is held. The indices after CelesTrak's
    predictions (2041-10) are the synthetic cycle's."""
    from baretether.mission.summary import deorbit_summary

    mission = mission_from_toml(
        example_text("betsma_manual"),
        overrides=[
            'numerics.integrator="averaged"',
            f"epoch.start={start}T00:00:00Z",
            "numerics.max_days=400.0",
            'numerics.stop="time"',
        ],
    )
    result = run_deorbit(mission)
    summary = deorbit_summary(mission, result)
    field = summary["magnetic_field"]
    span = float(result.columns["time_days"][-1]) / 365.25  # the whole run (to re-entry)
    assert field["model"] == "igrf" and "IGRF-14" in field["coefficients"]
    assert field["years_extrapolated"] == pytest.approx(min(extrapolated, span), abs=0.01)
    assert field["years_held"] == pytest.approx(span - field["years_extrapolated"], abs=0.01)
    assert any("past the end of IGRF-14" in w for w in result.warnings), result.warnings
    solar = summary["solar_activity"]
    if start.startswith("2060"):
        assert solar["solar_days_synthetic"] > 0 and solar["solar_days_observed"] == 0
    assert np.all(np.isfinite(result.columns["semi_major_axis_km"]))


def test_lifetime_verdict(circular_runs) -> None:
    """Issue 15, item 5: the 5- and 25-year rules (IADC/ISO 24113 and FCC 2022: reach the
    final altitude within the span). A deorbit of 161–196 days meets both; a run stopped by its
    time limit before 5 years leaves both undecided and reports its mean altitude a − R_E and
    decay rate over its last tenth, from the last row at or before it (checked here against the
    history by hand); a run past 5
    years that did not arrive fails the 5-year rule and leaves the 25-year one undecided."""
    from baretether.mission.summary import lifetime_verdict

    dromo, circular, mission = circular_runs
    for result in (dromo, circular):
        verdict = deorbit_summary(mission, result)["lifetime"]
        assert verdict["meets_5_year_rule"] is True and verdict["meets_25_year_rule"] is True
        assert "mean_altitude_reached_km" not in verdict
    text = example_text("betsma_manual")
    circ = ['numerics.integrator="circular"', 'numerics.stop="time"']
    short = run_deorbit(mission_from_toml(text, overrides=[*circ, "numerics.max_days=40.0"]))
    verdict = lifetime_verdict(short)
    assert verdict["meets_5_year_rule"] is None and verdict["meets_25_year_rule"] is None
    c = short.columns
    a = c["semi_major_axis_km"] - EARTH_RADIUS_M / 1e3
    k = int(np.searchsorted(c["time_days"], c["time_days"][-1] - 4.0, side="right")) - 1
    by_hand = (a[k] - a[-1]) / (c["time_days"][-1] - c["time_days"][k])
    assert verdict["decay_rate_km_per_day"] == pytest.approx(by_hand, rel=1e-12)
    assert verdict["mean_altitude_reached_km"] == pytest.approx(a[-1])
    heavy = [*circ[:2], "satellite.mass_kg=1e5", "tether.length_km=0.1", "numerics.max_days=2200"]
    slow = lifetime_verdict(run_deorbit(mission_from_toml(text, overrides=heavy)))
    assert slow["meets_5_year_rule"] is False and slow["meets_25_year_rule"] is None


def test_cli_years_sets_the_time_limit(tmp_path: Path) -> None:
    """`deorbit --years Y` is numerics.max_days = 365.25 Y; the summary prints the rules."""
    mission = tmp_path / "m.toml"
    mission.write_text(example_text("betsma_manual"))
    runner = CliRunner()
    args = ["deorbit", str(mission), "--out", str(tmp_path / "r"), "--years", "0.01"]
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    summary = json.loads((tmp_path / "r" / "summary.json").read_text())
    assert summary["status"] == "time-limit"
    assert summary["deorbit_time_days"] == pytest.approx(3.6525, abs=0.01)
    assert "5-year rule" in result.output and "undecided" in result.output


def test_growth_rate_is_the_same_quantity_in_both_integrators(circular_runs) -> None:
    """Issue 27, item 4: Γ (manual eq. 64) from ε_i's mean over the orbits and the day, in DROMO
    (a running mean over one day) as in the averaged model (its own average): the largest and the
    mean Γ agree within 10 % (they differed 35× when DROMO cubed its instantaneous ε_i)."""
    dromo, circular, mission = circular_runs
    a = deorbit_summary(mission, dromo)["stability"]
    b = deorbit_summary(mission, circular)["stability"]
    for key in ("max_abs_growth_rate_1_s", "mean_abs_growth_rate_1_s"):
        assert a[key] == pytest.approx(b[key], rel=0.1), key
    assert a["max_abs_orbit_mean_epsilon_i"] == pytest.approx(
        b["max_abs_orbit_mean_epsilon_i"], rel=0.05
    )
    # issue 42: the summary names Γ's magnitude (the history's column keeps eq. 64's sign)
    # and its e-folding time 1/|Γ|
    column = dromo.columns["orbit_mean_growth_rate_1_s"][: final_altitude_row(dromo) + 1]
    assert a["max_abs_growth_rate_1_s"] == pytest.approx(np.max(np.abs(column)))
    assert a["shortest_e_folding_days"] == pytest.approx(
        1.0 / a["max_abs_growth_rate_1_s"] / 86400.0
    )


def test_below_the_final_altitude_the_tape_collects_or_is_passive() -> None:
    """Issue 38, item 1: past the final altitude the run goes on to re-entry. By default the
    tape keeps collecting (current flows below 350 km); 'passive' turns its current off there
    (zero current after the passage: only drag lowers the orbit), so it re-enters later, with
    the same time to the final altitude (the two runs are the same until then). Drag is on
    below the final altitude though the manual's example has models.drag = false (a note)."""
    text = example_text("betsma_manual")
    base = ['numerics.integrator="averaged"']
    on = run_deorbit(mission_from_toml(text, overrides=base))
    off = run_deorbit(
        mission_from_toml(text, overrides=[*base, 'tether.below_final_altitude="passive"'])
    )
    assert on.status == off.status == "reentered"
    assert off.deorbit_time_days == on.deorbit_time_days
    below_on = on.columns["time_days"] > on.deorbit_time_days + 1e-9
    below_off = off.columns["time_days"] > off.deorbit_time_days + 1e-9
    assert np.any(on.columns["abs_I_av_A"][below_on] > 0.1)
    assert np.all(off.columns["abs_I_av_A"][below_off] == 0.0)
    assert off.reentry_time_days > on.reentry_time_days > on.deorbit_time_days
    assert any("air drag is on below the final altitude" in n for n in on.notes)
    assert any("handed over to DROMO" in n for n in on.notes) and on.handover


def test_the_argument_of_perigee_change_is_none_on_a_circular_orbit() -> None:
    """Issue 42: ω is undefined at e ≈ 0, and a near-circular orbit's unwrapped ω accumulated
    noise (300 kg, 700 km, 98°: 803 239°). Below e = 1e-3 (J2's short-period scatter of the
    osculating e, mission.summary.OMEGA_MIN_ECCENTRICITY) the change is None; the manual
    example's e = 0.005 keeps its number, and the node's change (defined) stays reported."""
    circular = [
        "satellite.mass_kg=300.0", "orbit.apogee_altitude_km=700.0", "orbit.eccentricity=0.0",
        "orbit.inclination_deg=98.0", "models.j2=true", "numerics.max_days=2.0",
        'numerics.stop="time"',
    ]  # fmt: skip
    m = mission_from_toml(example_text("betsma_manual"), overrides=circular)
    result = run_deorbit(m)
    s = deorbit_summary(m, result)
    assert float(np.min(result.columns["eccentricity"])) < 1e-3
    assert s["arg_perigee_change_deg"] is None
    assert abs(s["raan_change_deg"]) < 10.0  # 2 days of J2's (sun-synchronous) precession
    eccentric = mission_from_toml(
        example_text("betsma_manual"), overrides=["numerics.max_days=2.0", 'numerics.stop="time"']
    )
    s = deorbit_summary(eccentric, run_deorbit(eccentric))
    assert s["arg_perigee_change_deg"] is not None and abs(s["arg_perigee_change_deg"]) < 5.0
