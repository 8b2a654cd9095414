"""Run folders, plots, report and the BETsMA export (baretether.io).

Source for the export layout: the manual's §0.6.2.2 item 7(a)ii (N_p, then rows of the 30
documented history columns, then a 28-column summary row).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from baretether.cli import app
from baretether.examples import example_text
from baretether.io.export import HISTORY_COLUMNS, SUMMARY_COLUMNS
from baretether.io.plots import PLOT_TYPES
from baretether.io.results import (
    history_csv,
    new_run_folder,
    read_history,
    read_summary,
    write_history,
    write_summary,
)

runner = CliRunner()


@pytest.fixture(scope="module")
def run_folder(tmp_path_factory) -> Path:
    base = tmp_path_factory.mktemp("project")
    mission = base / "m.toml"
    mission.write_text(example_text("betsma_manual"))
    result = runner.invoke(
        app,
        [
            "deorbit",
            str(mission),
            "--project",
            str(base / "runs"),
            "--set",
            "numerics.max_days=10",
            "--set",
            "numerics.stop=time",
        ],
    )
    assert result.exit_code == 0, result.output
    return base / "runs" / "run_0001"


def test_round_trip(tmp_path: Path) -> None:
    cols = {"time_s": np.array([0.0, 1.5, 3.25]), "I_av_A": np.array([0.1, 0.2, 1e-7])}
    folder = new_run_folder(tmp_path, "run")
    assert folder.name == "run_0001" and new_run_folder(tmp_path, "run").name == "run_0002"
    write_history(folder, cols)
    write_summary(folder, {"x": 1.5, "nan": float("nan"), "nested": {"a": [1, 2]}})
    back = read_history(folder)
    assert set(back) == set(cols)
    assert all(np.allclose(back[k], cols[k], rtol=1e-9) for k in cols)
    assert read_summary(folder) == {"x": 1.5, "nan": None, "nested": {"a": [1, 2]}}
    assert history_csv(cols).splitlines()[0] == "time_s,I_av_A"


def test_deorbit_run_reloads(run_folder: Path) -> None:
    summary = read_summary(run_folder)
    history = read_history(run_folder)
    assert summary["status"] == "time-limit"
    assert summary["deorbit_time_days"] == pytest.approx(history["time_days"][-1], rel=1e-8)
    # every saved point is in the summary; history.csv holds those of the cadence (24 a day)
    assert summary["history_rows_written"] == history["time_s"].size < summary["points"]
    assert abs(history["time_s"].size - 24 * summary["deorbit_time_days"]) <= 3


def test_export_layout(run_folder: Path) -> None:
    assert runner.invoke(app, ["export", str(run_folder)]).exit_code == 0
    lines = (run_folder / "F_Orbit_0000.dat").read_text().splitlines()
    n = int(lines[0])
    assert len(HISTORY_COLUMNS) == 30 and len(SUMMARY_COLUMNS) == 28
    assert len(lines) == n + 2
    assert all(len(line.split()) == 30 for line in lines[1:-1])
    assert len(lines[-1].split()) == 28
    first = [float(x) for x in lines[1].split()]
    assert first[0] == 0.0 and first[3] == pytest.approx(71.0)  # time, inclination
    last_summary = [float(x) for x in lines[-1].split()]
    assert last_summary[0] == 500.0  # satellite mass


@pytest.mark.slow
def test_plots_every_type(run_folder: Path) -> None:
    result = runner.invoke(app, ["plot", str(run_folder)])
    assert result.exit_code == 0, result.output
    for kind in PLOT_TYPES:
        for ext in ("png", "svg"):
            path = run_folder / f"{kind}.{ext}"
            if kind == "libration":  # a vertical tether has no libration to draw
                assert not path.exists()
                continue
            assert path.exists() and path.stat().st_size > 5000, path
    bad = runner.invoke(app, ["plot", str(run_folder), "--type", "bogus"])
    assert bad.exit_code == 2 and "mass" in bad.output


@pytest.mark.slow
def test_overlay_report_runs_show(run_folder: Path) -> None:
    result = runner.invoke(app, ["plot", str(run_folder), str(run_folder), "--type", "elements"])
    assert result.exit_code == 0 and (run_folder / "elements_compare.png").exists()
    assert runner.invoke(app, ["report", str(run_folder)]).exit_code == 0
    page = (run_folder / "report.html").read_text()
    assert page.count("data:image/png;base64,") >= 6 and "deorbit_time_days" in page
    listing = runner.invoke(app, ["runs", "--project", str(run_folder.parent)])
    assert listing.exit_code == 0 and "run_0001" in listing.output
    shown = runner.invoke(app, ["show", str(run_folder)])
    assert shown.exit_code == 0 and "cut probability" in shown.output  # words, units, %
    rows = {line.split("│")[0].strip(): line for line in shown.output.splitlines() if "│" in line}
    assert rows["cut probability"].rstrip().endswith("%")
    growth = next(k for k in rows if k.startswith("stability: max abs growth rate"))
    assert rows[growth].rstrip().endswith("1/s")
    missing = runner.invoke(app, ["show", str(run_folder.parent / "nope")])
    assert missing.exit_code == 2 and "not a baretether run folder" in missing.output


def test_summary_is_valid_json(run_folder: Path) -> None:
    json.loads((run_folder / "summary.json").read_text())


def test_angle_panels_have_no_wrap_jumps() -> None:
    """Ω and ω are drawn unwrapped (no 0/360° spikes; issue 17's rough edge), shifted by whole
    turns to a median in [0°, 360°). Source: the definition of an angle's continuous branch."""
    from baretether.io.plots import continuous_degrees

    wrapped = np.array([359.0, 359.8, 0.5, 1.5, 0.2, 359.9])
    assert np.allclose(continuous_degrees(wrapped), [-1.0, -0.2, 0.5, 1.5, 0.2, -0.1])
    turning = np.mod(np.arange(0.0, 1000.0, 7.0), 360.0)  # ω advancing through several turns
    assert np.allclose(np.diff(continuous_degrees(turning)), 7.0)


def test_histories_written_before_the_registry_read_in_todays_names() -> None:
    """Old run folders keep working: the renamed columns of mission/diagnostics.py are mapped
    (a DROMO history has field components; an averaged one has none)."""
    from baretether.io.results import with_current_names

    one = np.array([1.0, -2.0])
    dromo = with_current_names(
        {"I_av_A": one, "B_x_nT": one, "current_flows": one, "dr_dt_m_s": one}
    )
    assert set(dromo) == {"I_av_A", "B_x_nT", "current_on_fraction", "radial_speed_m_s",
                          "abs_I_av_A"}  # fmt: skip
    assert list(dromo["abs_I_av_A"]) == [1.0, 2.0]
    averaged = with_current_names({"I_av_A": one, "current_fraction": one, "dr_dt_m_s": one})
    assert {"current_on_fraction", "da_dt_m_s", "abs_I_av_A"} <= set(averaged)
    today = {"I_av_A": one, "current_on_fraction": one, "radial_speed_m_s": one}
    assert with_current_names(today) is today


def test_envelope_keeps_the_extrema() -> None:
    """A dense history is drawn at the figure's resolution: at most ENVELOPE_BINS columns, each
    the min and max of its span, so the global extrema survive (and a short one is drawn as
    is)."""
    from baretether.io.plots import ENVELOPE_BINS, envelope

    x = np.linspace(0.0, 100.0, 36_001)
    y = np.sin(37.0 * x) * (1.0 + 0.01 * x)
    y[12_345] = 7.0  # one spike between samples of any regular decimation
    cx, lo, hi = envelope(x, y)
    assert cx.size <= ENVELOPE_BINS and np.all(lo <= hi)
    assert hi.max() == 7.0 and lo.min() == y.min()
    assert np.all(np.diff(cx) > 0)
    short = np.arange(10.0)
    assert envelope(short, short)[1] is not None and envelope(short, short)[0].size == 10


@pytest.mark.slow
def test_report_reuses_figures(run_folder: Path) -> None:
    """report draws only the figures missing or older than the history (issue 30, item 3)."""
    assert runner.invoke(app, ["report", str(run_folder)]).exit_code == 0
    stamps = {p.name: p.stat().st_mtime_ns for p in run_folder.glob("*.png")}
    assert runner.invoke(app, ["report", str(run_folder)]).exit_code == 0
    assert {p.name: p.stat().st_mtime_ns for p in run_folder.glob("*.png")} == stamps
    (run_folder / "mass.png").unlink()
    assert runner.invoke(app, ["report", str(run_folder)]).exit_code == 0
    assert (run_folder / "mass.png").exists()
    assert (run_folder / "elements.png").stat().st_mtime_ns == stamps["elements.png"]


@pytest.mark.slow
def test_plot_in_its_own_process_draws_on_every_core(run_folder: Path, tmp_path: Path) -> None:
    """`baretether plot RUN` as a command (one thread: the figures are drawn by forked workers,
    io.plots.plot_many) writes every figure the run has, as in-process drawing does."""
    import subprocess
    import sys

    out = tmp_path / "figures"
    done = subprocess.run(
        [sys.executable, "-m", "baretether.cli", "plot", str(run_folder), "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr
    for kind in PLOT_TYPES:
        if kind == "libration":
            continue
        png = out / f"{kind}.png"
        assert png.exists() and png.stat().st_size > 5000, kind


def test_the_argument_of_perigee_is_drawn_only_where_it_is_defined() -> None:
    """Issue 42, item 3: on a near-circular orbit (e ~ 1e-4, J2's short-period scatter) ω is
    undefined and wanders by ±180° from row to row; the previous main unwrapped that noise into
    a 700 km, 98° orbit's ω from −400 000° to +400 000°. The elements figure now draws ω only
    where e ≥ 1e-3 (mission.summary.OMEGA_MIN_ECCENTRICITY) and says so; on e = 0.005 every
    point is drawn. Source: ω is the angle of the eccentricity vector, undefined at e = 0."""
    from baretether.io.plots import drawn_angle, runs_figure

    rng = np.random.default_rng(1)
    n = 3000
    days = np.linspace(0.0, 100.0, n)
    h = {
        "time_days": days,
        "semi_major_axis_km": np.full(n, 7078.0),
        "eccentricity": 1e-4 * (1.0 + rng.random(n)),
        "inclination_deg": np.full(n, 98.0),
        "raan_deg": np.mod(0.98 * days, 360.0),
        "arg_perigee_deg": rng.uniform(0.0, 360.0, n),  # the direction of a noise vector
        "perigee_altitude_km": np.full(n, 700.0),
    }
    fig = runs_figure([("circular", h, {})], "elements")
    (omega,) = [ax for ax in fig.axes if ax.get_ylabel().startswith("ω")]
    drawn = [np.asarray(line.get_ydata(), dtype=float) for line in omega.get_lines()]
    drawn += [
        np.asarray(c.get_paths()[0].vertices[:, 1]) for c in omega.collections if c.get_paths()
    ]
    assert all(not np.isfinite(y).any() for y in drawn), "ω drawn on a circular orbit"
    assert any("e ≥ 0.001" in t.get_text() for t in omega.texts)
    eccentric = {**h, "eccentricity": np.full(n, 0.005)}
    assert np.isfinite(drawn_angle(eccentric, "arg_perigee_deg", h["arg_perigee_deg"])).all()
    assert np.isfinite(drawn_angle(h, "raan_deg", h["raan_deg"])).all()  # Ω: always defined


def test_the_report_reads_as_a_result(run_folder: Path) -> None:
    """Issue 42, item 2: report.html is for people — the run's result in words with units
    (status, the times, the cut probability as 1 − e^(−N_c), the rules' verdicts: the CLI's
    table), every number of the summary with its unit (its key as the row's tooltip), the
    figures and the mission; the previous main's page was a list of summary keys."""
    import re

    assert runner.invoke(app, ["report", str(run_folder)]).exit_code == 0
    page = (run_folder / "report.html").read_text()
    result = page[page.index("<h2>Result</h2>") : page.index("<h2>Every number</h2>")]
    for words in ("status", "time to the final altitude", "cut probability 1 − e^(−N_c)",
                  "5-year rule (re-entry)", "tether system mass", " kg ", " %"):  # fmt: skip
        assert words in result, words
    numbers = re.findall(r'<tr title="([^"]+)"><th>([^<]+)</th><td class="n">([^<]*)</td>'
                         r"<td>([^<]*)</td></tr>", page)  # fmt: skip
    by_key = {key: (quantity, value, unit) for key, quantity, value, unit in numbers}
    assert (
        by_key["deorbit_time_days"][0] == "deorbit time"
        and by_key["deorbit_time_days"][2] == "days"
    )
    assert by_key["cut_probability"][2] == "%" and by_key["max_current_A"][2] == "A"
    assert "<h2>Inputs: the mission (resolved)</h2>" in page and "[tether]" in page


def test_the_stability_figure_says_what_gammas_sign_is(run_folder: Path) -> None:
    """Issue 42, item 3: the Γ panel says |Γ| is eq. 64's growth-rate indicator and its sign
    that of ε_i³ cos i, not a damping (manual §0.4.5: any current destabilizes the vertical), so
    a curve at Γ ≤ 0 is not read as "stable"; the page lists the largest |Γ| and 1/|Γ|."""
    from baretether.io.plots import runs_figure
    from baretether.io.results import read_history, read_summary
    from baretether.web.app import RESULT_NUMBERS

    fig = runs_figure([("run", read_history(run_folder), read_summary(run_folder))], "stability")
    (gamma,) = [ax for ax in fig.axes if ax.get_ylabel().startswith("Γ")]
    assert any("not a damping" in t.get_text() for t in gamma.texts)
    keys = [key for key, _, _ in RESULT_NUMBERS["deorbit"]]
    assert "stability.max_abs_growth_rate_1_s" in keys
    assert "stability.shortest_e_folding_days" in keys
