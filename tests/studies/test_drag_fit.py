"""The drag fit from an element-set history (studies.drag_fit, tle.read_element_history; issue 26
item 4).

Sources: the project's own DROMO propagation (osculating, drag and J2: a different integrator and
a different model of the orbit than the averaged model the fit uses) makes a history of known
area; sgp4's own exporter (sgp4.exporter.export_tle / export_omm) writes the TLE and OMM files of
the format tests, so the files are what sgp4 itself would read."""

from __future__ import annotations

import json
import math
from datetime import timedelta

import numpy as np
import pytest
from sgp4.api import WGS72, Satrec
from sgp4.exporter import export_omm, export_tle

from baretether.config import mission_from_toml
from baretether.examples import example_text
from baretether.tle import ElementSet, read_element_history

LINE1 = "1 28057U 03049A   06177.78615833  .00000060  00000-0  35940-4 0  1836"
LINE2 = "2 28057  98.4283 247.6961 0000884  88.1964 271.9322 14.35478080140550"


def element_sets(days: list[float], number: int = 28057) -> list[Satrec]:
    """The example TLE's elements at epochs ``days`` after its own (sgp4init)."""
    base = Satrec.twoline2rv(LINE1, LINE2, WGS72)
    sats = []
    for d in days:
        sat = Satrec()
        sat.sgp4init(WGS72, "i", number, base.jdsatepoch - 2433281.5 + base.jdsatepochF + d,
                     base.bstar, base.ndot, base.nddot, base.ecco, base.argpo, base.inclo,
                     base.mo, base.no_kozai, base.nodeo)  # fmt: skip
        sat.classification, sat.intldesg, sat.elnum, sat.revnum = "U", "03049A", 999, 14055
        sats.append(sat)
    return sats


def decaying_sets(days: list[float], rate_per_day: float = 6e-5) -> list[Satrec]:
    """Element sets at ``days`` of a 400 km orbit whose mean motion rises by ``rate_per_day``
    (relative): a decaying orbit (≈ 270 m/day), as sgp4 itself would write it."""
    base = Satrec.twoline2rv(LINE1, LINE2, WGS72)
    n0 = 15.5 * 2.0 * math.pi / 1440.0  # 15.5 rev/day in rad/min
    sats = []
    for d in days:
        sat = Satrec()
        sat.sgp4init(WGS72, "i", 28057, base.jdsatepoch - 2433281.5 + base.jdsatepochF + d,
                     0.0, 0.0, 0.0, 0.0005, base.argpo, base.inclo, base.mo,
                     n0 * (1.0 + rate_per_day * d), base.nodeo)  # fmt: skip
        sat.classification, sat.intldesg, sat.elnum, sat.revnum = "U", "03049A", 999, 14055
        sats.append(sat)
    return sats


def tle_text(sats: list[Satrec]) -> str:
    return "\n".join("\n".join(export_tle(s)) for s in sats) + "\n"


def test_tle_and_omm_histories_read_alike(tmp_path) -> None:
    sats = element_sets([0.0, 5.0, 10.0])
    tle = tmp_path / "h.tle"
    tle.write_text(tle_text(sats))
    omm = tmp_path / "h.json"
    omm.write_text(json.dumps([export_omm(s, "CBERS 1") for s in sats]))
    a, b = read_element_history(tle), read_element_history(omm)
    for x, y in zip(a, b, strict=True):  # the TLE gives the day to 1e-8 (≈ 1 ms)
        assert abs((x.epoch - y.epoch).total_seconds()) < 1e-3
    assert (b[1].epoch - b[0].epoch).total_seconds() == pytest.approx(5 * 86400.0, abs=1e-3)
    for x, y in zip(a, b, strict=True):
        assert np.allclose(x.position_m, y.position_m, atol=1.0)  # TLE text rounds the elements


@pytest.mark.parametrize(
    ("days", "numbers", "words"),
    [
        ([0.0], [28057], "one epoch"),
        ([0.0, 0.0], [28057] * 2, "one epoch"),
        ([0.0, 5.0], [28057, 40000], "mixes 2 objects"),
    ],
)
def test_bad_histories_get_one_line(tmp_path, days, numbers, words) -> None:
    path = tmp_path / "h.tle"
    sats = [element_sets([d], n)[0] for d, n in zip(days, numbers, strict=True)]
    path.write_text(tle_text(sats))
    with pytest.raises(ValueError, match=words):
        read_element_history(path)


def test_a_history_is_sorted_and_a_repeated_epoch_kept_once(tmp_path) -> None:
    """A catalogue's history may list its sets in any order and re-issue one at the same
    epoch: the history comes sorted, each epoch once (the set listed last)."""
    path = tmp_path / "h.tle"
    path.write_text(tle_text(element_sets([0.0, 10.0, 5.0, 10.0])))
    history = read_element_history(path)
    days = [(h.epoch - history[0].epoch).total_seconds() / 86400.0 for h in history]
    assert days == pytest.approx([0.0, 5.0, 10.0], abs=1e-6)


def test_a_decayed_object_is_refused(tmp_path) -> None:
    """An element set whose own epoch SGP4 cannot propagate (a decayed orbit: mean motion of a
    perigee inside the Earth) names the set."""
    sats = element_sets([0.0, 1.0])
    sats[1].sgp4init(WGS72, "i", 28057, sats[1].jdsatepoch - 2433281.5 + sats[1].jdsatepochF,
                     0.0, 0.0, 0.0, 0.9, 0.0, 1.0, 0.0, 0.0656, 0.0)  # fmt: skip
    path = tmp_path / "h.tle"
    path.write_text(tle_text(sats))
    with pytest.raises(ValueError, match="element set 2"):
        read_element_history(path)


@pytest.mark.slow
def test_fit_recovers_a_known_area_from_a_dromo_history() -> None:
    """A 30-day DROMO natural decay (drag and J2) from 380 km with A = 4 m² on 500 kg; four
    osculating states, 10 days apart, as the element sets. The fit (averaged model) recovers the
    area within 2 % (measured −1.0 %: the two models' own difference)."""
    from baretether.environment.time import elements_to_state
    from baretether.mission.context import MissionContext
    from baretether.mission.deorbit import run_dromo
    from baretether.studies.drag_fit import fit_drag

    m = mission_from_toml(example_text("betsma_manual"), overrides=[
        "models.drag=true", "models.j2=true", "orbit.apogee_altitude_km=380.0",
        "orbit.eccentricity=0.001", "numerics.max_days=30", "satellite.frontal_area_m2=4.0",
        "orbit.final_altitude_km=150"])  # fmt: skip
    c = run_dromo(m, context=MissionContext.build(m, natural=True)).columns
    history = []
    for day in (0.0, 10.0, 20.0, 30.0):
        k = int(np.argmin(np.abs(c["time_days"] - day)))
        names = ("inclination_deg", "raan_deg", "arg_perigee_deg", "true_anomaly_deg")
        angles = [math.radians(c[n][k]) for n in names]
        r, v = elements_to_state(c["semi_major_axis_km"][k] * 1e3, c["eccentricity"][k], *angles)
        when = m.start + timedelta(seconds=float(c["time_s"][k]))
        history.append(ElementSet("99999", when, tuple(r), tuple(v)))
    fit = fit_drag(m, history, predict=False)
    assert fit.area_m2 == pytest.approx(4.0, rel=0.02)
    assert len(fit.pair_coefficients_m2_kg) == 3
    assert fit.outliers == () and fit.change_epochs == ()
    import tomllib

    parsed = tomllib.loads(fit.snippet())  # the snippet is pasted into a mission: valid TOML
    assert parsed["satellite"]["frontal_area_m2"] == pytest.approx(fit.area_m2, rel=1e-3)
    assert parsed["satellite"]["frontal_area_sigma"] == pytest.approx(fit.area_sigma, rel=1e-2)


# ------------------------------------------------------------------------------------------------
# Synthetic histories in the fit's own convention (issue 44): the averaged model's natural decay
# of a known C_D A/M, each element set a state whose mean a (the fit's reduction) is the run's
# mean a at that epoch plus a known noise. They test the fit's statistics, not the physics (the
# DROMO history above does that).

B_TRUE = 0.02
"""C_D A/M of the synthetic object [m²/kg] (A = 4.55 m² on 500 kg)."""


def _base():
    return mission_from_toml(example_text("betsma_manual"), overrides=[
        "models.drag=true", "models.j2=true", "orbit.apogee_altitude_km=420.0",
        "orbit.eccentricity=0.001", "orbit.final_altitude_km=150"])  # fmt: skip


def synthetic_history(days, coefficients, noise_m=0.0, seed=0, bad=None):
    """(the base mission, its synthetic history: studies.drag_history)."""
    from baretether.studies.drag_history import synthetic_history as made

    base = _base()
    return base, made(base, days, coefficients, noise_m=noise_m, seed=seed, bad=bad)


def test_fit_recovers_a_known_coefficient_and_its_interval_covers_it() -> None:
    """Known B = 0.02 m²/kg, 7 sets 20 days apart, noise-free: recovered to 0.5 %, no outlier,
    no change; the interval is narrow (the arcs agree: s → 0)."""
    from baretether.studies.drag_fit import fit_drag

    base, history = synthetic_history([0, 20, 40, 60, 80, 100, 120], [B_TRUE] * 6)
    fit = fit_drag(base, history, predict=False)
    assert fit.ballistic_coefficient_m2_kg == pytest.approx(B_TRUE, rel=5e-3)
    assert fit.outliers == () and fit.change_epochs == ()
    assert fit.arc_sigma < 0.02


def test_a_step_change_of_area_is_found_and_the_last_segment_used() -> None:
    """B doubles at day 100 (a deployed panel): the change is found at the arc that starts
    there and the prediction uses the new B (within 3 %); one B for all would be ~1.5× off."""
    from baretether.studies.drag_fit import fit_drag

    days = [0, 20, 40, 60, 80, 100, 120, 140, 160, 180]
    base, history = synthetic_history(days, [B_TRUE] * 5 + [2 * B_TRUE] * 4, noise_m=30.0, seed=4)
    fit = fit_drag(base, history, predict=False)
    assert len(fit.change_epochs) == 1
    assert fit.change_epochs[0][:10] == history[5].epoch.isoformat()[:10]
    assert fit.ballistic_coefficient_m2_kg == pytest.approx(2 * B_TRUE, rel=0.03)
    assert [a.segment for a in fit.arcs] == [0] * 5 + [1] * 4


@pytest.mark.parametrize(
    ("offset_m", "words"),
    [(3000.0, "a bad element set"), (-700.0, "from the other arcs' law")],
)
def test_a_bad_element_set_is_named_and_left_out(offset_m, words) -> None:
    """Set 4 of 9 has its mean a off: 3 km too high (the orbit seems to rise, then falls below
    it again) or 700 m too low (the arcs on either side ≈ ±35 % off, both beyond 3 σ of the
    others' law): named, left out, and B recovered within its 90 % interval and 2 %."""
    from baretether.studies.drag_fit import fit_drag

    days = [0, 15, 30, 45, 60, 75, 90, 105, 120]
    base, history = synthetic_history(days, [B_TRUE] * 8, noise_m=30.0, seed=7,
                                      bad=(4, offset_m))  # fmt: skip
    fit = fit_drag(base, history, predict=False)
    assert len(fit.outliers) == 1, fit.outliers
    assert history[4].epoch.strftime("%Y-%m-%dT%H:%M") in fit.outliers[0]
    assert words in fit.outliers[0]
    lo, hi = fit.as_dict()["ballistic_coefficient_interval_m2_kg"]
    assert lo <= B_TRUE <= hi
    assert fit.ballistic_coefficient_m2_kg == pytest.approx(B_TRUE, rel=0.02)


@pytest.mark.slow
def test_the_interval_covers_the_true_coefficient_at_its_rate() -> None:
    """20 synthetic histories (6 sets 10 days apart, mean-a noise 300 m: 3× the fit's assumed
    σ_a, so the scatter s must be estimated from the arcs): the estimates centre on the truth
    (median within 3 %; measured 0.0199 for 0.02) and the 90 % interval covers the true B in
    ≥ 15 of 20 (binomial(20, 0.9) gives ≥ 15 with probability 0.99; measured 20 of 20: the
    interval is a *prediction* interval, a new arc's own scatter s included, so it is wider
    than a confidence interval of B alone)."""
    from baretether.studies.drag_fit import fit_drag

    covered, estimates = 0, []
    for seed in range(20):
        base, history = synthetic_history([0, 10, 20, 30, 40, 50], [B_TRUE] * 5, noise_m=300.0,
                                          seed=100 + seed)  # fmt: skip
        fit = fit_drag(base, history, predict=False)
        lo, hi = fit.as_dict()["ballistic_coefficient_interval_m2_kg"]
        covered += lo <= B_TRUE <= hi
        estimates.append(fit.ballistic_coefficient_m2_kg)
    assert float(np.median(estimates)) == pytest.approx(B_TRUE, rel=0.03)
    assert covered >= 15


def test_fit_drag_command_reports_a_history_without_decay(tmp_path) -> None:
    """Element sets with the same mean motion (no decay between them: a manoeuvre or noise)
    get one clear line and exit code 2, on the command line and as a mission's drag history."""
    from typer.testing import CliRunner

    from baretether.cli import app

    path = tmp_path / "h.tle"
    path.write_text(tle_text(element_sets([0.0, 20.0])))
    result = CliRunner().invoke(app, ["fit-drag", str(path)])
    assert result.exit_code == 2
    assert "no drag area explains it" in result.output or "does not converge" in result.output
    mission = tmp_path / "m.toml"
    mission.write_text(
        example_text("betsma_manual").replace(
            "mass_kg = 500.0", f'mass_kg = 500.0\ndrag_history_file = "{path.name}"'
        )
    )
    result = CliRunner().invoke(app, ["deorbit", str(mission), "--project", str(tmp_path)])
    assert result.exit_code == 2 and "satellite.drag_history_file" in result.output


def test_fit_drag_prints_valid_toml_the_window_and_a_figure(tmp_path) -> None:
    """Issue 44, item 5: the printed [satellite] snippet parses (tomllib) with the area and its
    σ; the table names the natural re-entry's window; --plot writes a PNG; --write-mission
    writes a satellite-only mission whose `deorbit` is the fit's prediction: the same re-entry
    time (the same model on the same state) and window."""
    import json

    from typer.testing import CliRunner

    from baretether.cli import app

    path = tmp_path / "h.tle"
    path.write_text(tle_text(decaying_sets([0.0, 60.0, 120.0, 180.0])))
    figure = tmp_path / "fit.png"
    written = tmp_path / "alone.toml"
    options = ["--mass-kg", "1450", "--plot", str(figure), "--write-mission", str(written)]
    result = CliRunner().invoke(app, ["fit-drag", str(path), *options])
    assert result.exit_code == 0, result.output
    flown = CliRunner().invoke(app, ["deorbit", str(written), "--out", str(tmp_path / "r")])
    assert flown.exit_code == 0, flown.output
    summary = json.loads((tmp_path / "r" / "summary.json").read_text())
    assert summary["run"] == "natural decay"
    import baretether as bt

    fit = bt.fit_drag(path, mass_kg=1450)
    predicted = fit.predicted_reentry
    assert summary["reentry_time_days"] == pytest.approx(predicted["reentry_time_days"], rel=1e-9)
    assert summary["reentry_time_days_interval"] == pytest.approx(
        predicted["reentry_time_days_interval"], rel=1e-6
    )
    snippet = result.stdout[result.stdout.index("[satellite]") :]
    import tomllib

    parsed = tomllib.loads(snippet)["satellite"]
    assert parsed["mass_kg"] == 1450 and parsed["frontal_area_m2"] > 0
    assert parsed["frontal_area_sigma"] > 0
    assert "natural re-entry from the last set" in result.stdout
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_mission_with_a_drag_history_flies_its_window(tmp_path) -> None:
    """Issue 44, item 2: a mission whose satellite names its element-set history gets the
    fitted area *and* its σ (satellite.frontal_area_sigma) when loaded, and its natural decay
    reports the re-entry date inside a 90 % window."""
    import baretether as bt

    history = tmp_path / "h.tle"
    history.write_text(tle_text(decaying_sets([0.0, 60.0, 120.0, 180.0])))
    mission = tmp_path / "m.toml"
    mission.write_text(example_text("betsma_manual").replace(
        "mass_kg = 500.0", 'mass_kg = 500.0\ndrag_history_file = "h.tle"'))  # fmt: skip
    m = bt.load_mission(mission, ["models.drag=true", 'numerics.integrator="averaged"',
                                  "orbit.apogee_altitude_km=400.0", "orbit.eccentricity=0.0",
                                  "orbit.final_altitude_km=250.0"])  # fmt: skip
    assert m.satellite.frontal_area_m2 is not None
    assert m.satellite.frontal_area_sigma is not None and m.satellite.frontal_area_sigma > 0
    run = bt.deorbit(m, alone=True)
    low, high = run.summary["reentry_time_days_interval"]
    assert low < run.summary.reentry_time_days < high
    assert run.summary["reentry_date_window"].startswith(run.summary["reentry_date"][:10])


def test_without_its_own_solar_response_an_object_takes_the_populations() -> None:
    """Arcs all at one activity cannot fit β: the prediction moves ln B from their level by
    the population's β times the change of activity (studies.drag_law's definition), with that
    β's σ in the variance; at the arcs' own activity it is their level, unchanged. An object
    with its own β keeps it, held within its arcs' activity."""
    from datetime import datetime

    from baretether.studies.drag_law import (
        POPULATION_SOLAR_EXPONENT,
        POPULATION_SOLAR_SIGMA,
        Arc,
        best_law,
        prediction,
    )

    def arc(k: int, x: float, ln_b: float) -> Arc:
        day = datetime(2020, 1, 1) + timedelta(days=30 * k)
        return Arc(day, day + timedelta(days=30), 400.0, 399.0, 1e3, math.exp(ln_b), x, 0.02)

    flat, _ = best_law([arc(k, -0.7, math.log(0.01)) for k in range(4)])
    assert not flat.fits_beta
    level, sigma_level = prediction(flat, flat.x_level)
    assert level == pytest.approx(math.log(0.01), abs=1e-9)
    moved, sigma_moved = prediction(flat, flat.x_level + 0.5)
    assert moved - level == pytest.approx(0.5 * POPULATION_SOLAR_EXPONENT, rel=1e-12)
    assert sigma_moved**2 - sigma_level**2 == pytest.approx((0.5 * POPULATION_SOLAR_SIGMA) ** 2)
    # its own β (0.6 here, from arcs across activity) is used, and not beyond its arcs
    own, _ = best_law(
        [arc(k, x, math.log(0.01) + 0.6 * x) for k, x in enumerate([-0.7, -0.4, 0.0])]
    )
    assert own.fits_beta and own.params[-1] == pytest.approx(0.6, rel=1e-9)
    assert prediction(own, 0.5)[0] == pytest.approx(prediction(own, 0.0)[0], abs=1e-12)
