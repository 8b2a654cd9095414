"""Optimization module (baretether.design.optimize).

Sources: the BETsMA manual's §0.8.1 example (optimal L/h^{2/3} = 2.06e6 m^{1/3}; 3 % risk at
L = 2.75 km, w = 1 cm, t_d = 168 days, m_c/M_s = 0.74 %); the properties Sanmartín & Khan state
for Π (independent of M_s; very weak dependence on h at fixed L/h^{2/3} and w; steep rise for small
s^{1/3}, flat for large). Measured here with the recorded indices of 2013 (2026-12-14): optimal
L/h^{2/3} = 2.30e6 m^{1/3}; the 3 % design L = 3.12 km, w = 1.02 cm, t_d = 170 days,
m_c/M_s = 0.86 % (with the constant 'mean' level F10.7 = 140: 2.05e6, 2.78 km, 0.98 cm, 191 days).
"""

from __future__ import annotations

import numpy as np
import pytest

from baretether.config import mission_from_toml
from baretether.design.optimize import optimize
from baretether.examples import example_text


@pytest.fixture(scope="module")
def manual():
    return optimize(mission_from_toml(example_text("betsma_manual")))


def test_no_probability_above_one_over_the_grid(manual) -> None:
    """Issue 38, item 2: the manual's grid holds tapes whose expected number of cuts N_c is
    above 1 (0.5 km × 0.5 cm: 12.8, once shown as 1282 %); their cut probability is
    1 − e^(−N_c) (Poisson impacts, physics-notes §11), ≤ 1 everywhere, and Π the paper's
    N_c m_c/M_s."""
    t = manual.table
    assert np.max(t["expected_cuts"]) > 1.0
    assert np.all((t["cut_probability"] >= 0.0) & (t["cut_probability"] <= 1.0))
    assert np.allclose(t["cut_probability"], -np.expm1(-t["expected_cuts"]), rtol=1e-14)
    assert np.allclose(t["Pi"], t["expected_cuts"] * t["conductive_mass_ratio"], rtol=1e-14)
    o = manual.optimum
    assert 0.0 < o["cut_probability"] <= 1.0
    assert o["expected_cuts"] == pytest.approx(-np.log1p(-o["cut_probability"]), rel=1e-12)


def test_manual_example(manual) -> None:
    o = manual.optimum
    # with the recorded indices of 2013 (PyIRI F10.7 ≈ 120): 2.30e6, 12 % above the manual's
    # IRI-2012 value; the optimum scales as n_e^(-2/3) and our IRI-2016 topside differs from
    # IRI's by 0.94–1.21 (test_ionosphere), i.e. 0.88–1.04 here: 15 % is that spread, not a fit
    assert o["optimal_L_over_h23"] == pytest.approx(2.06e6, rel=0.15)
    assert not o["optimum_at_grid_edge"]
    assert o["design"]["meets_target"] and o["cut_probability"] == pytest.approx(0.03)
    assert o["length_km"] == pytest.approx(2.75, rel=0.15)  # the same n_e spread as above
    assert o["width_cm"] == pytest.approx(1.0, rel=0.2)
    t = manual.table
    row = np.flatnonzero((t["length_km"] == 2.75) & (t["width_cm"] == 1.0))[0]
    assert t["conductive_mass_ratio"][row] == pytest.approx(
        2700 * 2750 * 0.01 * 50e-6 / 500, rel=1e-12
    )
    assert 0.85 < manual.profiles.f_tau.min() <= manual.profiles.f_tau.max() <= 1.0


def test_pi_shape(manual) -> None:
    """Π rises steeply to the left of the optimum and varies little to its right."""
    t = manual.table
    w = t["width_cm"] == 1.0
    pi = t["Pi"][w]
    k = int(np.argmin(pi))
    # measured: 3.9× at L = 0.5 km (L/h^{2/3} = 3.7e5), 1.17× at L = 5.5 km (4.1e6)
    assert pi[0] / pi[k] > 3.0
    assert pi[-1] / pi[k] < 1.3


def test_pi_independent_of_satellite_mass() -> None:
    text = example_text("betsma_manual")
    # the paper's property of its estimate (BETsMA's first-day profiles); the window estimate
    # samples a heavier satellite's longer window, so its Π moves with the window
    a = optimize(
        mission_from_toml(text, overrides=['optimization.parameters=["length"]']),
        estimate="first-day",
    )
    b = optimize(
        mission_from_toml(
            text, overrides=['optimization.parameters=["length"]', "satellite.mass_kg=1000.0"]
        ),
        estimate="first-day",
    )
    assert np.allclose(a.table["Pi"], b.table["Pi"], rtol=1e-10)
    assert np.allclose(2 * a.table["deorbit_time_days"], b.table["deorbit_time_days"], rtol=1e-10)


def test_pi_weakly_depends_on_thickness() -> None:
    """At fixed L/h^{2/3} and w, Π changes little with h (paper §V)."""
    text = example_text("betsma_manual")
    pis = []
    for h in (40.0, 50.0, 60.0):
        x = np.array([1.5e6, 2.0e6, 3.0e6])
        L_km = x * (h * 1e-6) ** (2 / 3) / 1e3
        overrides = [
            f"tether.thickness_um={h}",
            "optimization.parameters=[]",
            "tether.width_cm=1.5",
        ]
        values = []
        for length in L_km:
            res = optimize(
                mission_from_toml(text, overrides=[*overrides, f"tether.length_km={length}"])
            )
            values.append(res.table["Pi"][0])
        pis.append(values)
    pis = np.array(pis)
    spread = pis.max(axis=0) / pis.min(axis=0)
    assert np.all(spread < 1.3), spread


def test_two_cathodes_always_flow() -> None:
    res = optimize(
        mission_from_toml(
            example_text("cryosat"),
            overrides=["tether.hollow_cathodes=2", "optimization.parameters=[]"],
        )
    )
    assert np.all(res.profiles.f_tau == 1.0)


def test_cli_optimize_then_deorbit(tmp_path) -> None:
    import json

    from typer.testing import CliRunner

    from baretether.cli import app

    path = tmp_path / "m.toml"
    path.write_text(example_text("betsma_manual"))
    runner = CliRunner()
    result = runner.invoke(
        app,
        [
            "optimize",
            str(path),
            "--project",
            str(tmp_path / "p"),
            "--risk",
            "0.02",
            "--then-deorbit",
            "--set",
            'numerics.integrator="circular"',
        ],
    )
    assert result.exit_code == 0, result.output
    optimum = json.loads((tmp_path / "p" / "opt_0001" / "optimum.json").read_text())
    assert optimum["target_cut_probability"] == 0.02 and optimum["optimal_L_over_h23"] > 0
    for name in ("designs.csv", "design_pi.png", "design_mass_time.svg", "design_diagram.png"):
        assert (tmp_path / "p" / "opt_0001" / name).exists()
    # issue 30, item 4: every row of `show` has its unit; Π·t is in days, not a percentage
    shown = runner.invoke(app, ["show", str(tmp_path / "p" / "opt_0001")], terminal_width=120)
    rows = {line.split("│")[0].strip(): line.split("│")[-1].strip()
            for line in shown.output.splitlines() if "│" in line}  # fmt: skip
    assert rows["min Pi: mass ratio x time"] == "days" and rows["min Pi: width"] == "cm"
    assert rows["min Pi: thickness"] == "µm" and rows["optimal L over h23"] == "m^(1/3)"
    run = json.loads((tmp_path / "p" / "run_0001" / "summary.json").read_text())
    chosen = mission_from_toml((tmp_path / "p" / "run_0001" / "mission.toml").read_text())
    assert chosen.tether.width_cm == pytest.approx(optimum["width_cm"])
    assert run["status"] == "reentered"
    bad = runner.invoke(app, ["optimize", str(path), "--risk", "2"])
    assert bad.exit_code == 2


@pytest.mark.parametrize(
    "circuit",
    [
        [],
        ['circuit.element="resistor"', "circuit.resistance_ohm=150.0"],
        ['circuit.element="power-supply"', "circuit.supply_power_W=200.0"],
        ["circuit.max_current_A=0.8"],
    ],
    ids=["short", "resistor", "supply", "cap"],
)
def test_every_grid_point_is_its_own_tape(circuit: list[str]) -> None:
    """Issue 28's defect: with a circuit element the grid's points used the mission's width in
    the normalized current. Each point of a 2 × 2 × 2 grid must equal the optimization of a
    mission whose tape has that point's geometry (to 1e-9 relative), whatever the mission's
    own width (1 cm here: the grid's widths are 2 and 3 cm): the times and probabilities, and
    the peak current and voltage, the energies and the system mass of issue 28's item 2."""
    text = example_text("betsma_manual")
    grid = [
        'optimization.parameters=["length", "width"]',
        "optimization.length_km={min = 2.0, max = 3.0, step = 1.0}",
        "optimization.width_cm={min = 2.0, max = 3.0, step = 1.0}",
    ]
    # on BETsMA's first-day profiles, which every mission shares (the window estimate's
    # profiles are those of a reference design's window)
    table = optimize(
        mission_from_toml(text, overrides=[*circuit, *grid]), estimate="first-day"
    ).table
    for k in range(table["length_km"].size):
        point = [
            f"tether.length_km={float(table['length_km'][k])!r}",
            f"tether.width_cm={float(table['width_cm'][k])!r}",
            "optimization.parameters=[]",
        ]
        alone = optimize(
            mission_from_toml(text, overrides=[*circuit, *point]), estimate="first-day"
        ).table
        for name in ("deorbit_time_days", "cut_probability", "Pi", "max_current_A",
                     "max_voltage_V", "energy_drawn_kWh", "energy_harvested_kWh",
                     "system_mass_ratio"):  # fmt: skip
            assert table[name][k] == pytest.approx(alone[name][0], rel=1e-9), (name, k)


def test_altitude_nodes_and_simpson_rule() -> None:
    """The nodes run from H_f to H₀ in an even number of equal steps no longer than the step,
    and the rule is Simpson's: exact for a cubic (its error term is ∝ y⁗), fourth order for a
    smooth integrand (halving the step divides the error of ∫ e^{H/100 km} dH by ~16)."""
    from baretether.design.profiles import altitude_integral, altitude_nodes

    H = altitude_nodes(350e3, 800e3, 25e3)
    assert H[0] == 350e3 and H[-1] == 800e3 and (H.size - 1) % 2 == 0
    assert np.all(np.diff(H) <= 25e3 * (1 + 1e-12))
    assert altitude_nodes(350e3, 360e3, 25e3).size == 3  # one pair of steps at least
    cubic = lambda x: 2.0 + x - 3e-6 * x**2 + 4e-12 * x**3  # noqa: E731
    exact = lambda x: 2.0 * x + x**2 / 2 - 1e-6 * x**3 + 1e-12 * x**4  # noqa: E731
    assert altitude_integral(cubic(H), H) == pytest.approx(exact(800e3) - exact(350e3), rel=1e-13)
    errors = []
    for step in (50e3, 25e3):
        nodes = altitude_nodes(350e3, 750e3, step)  # 8 and 16 steps
        truth = 1e5 * (np.exp(7.5) - np.exp(3.5))
        errors.append(abs(altitude_integral(np.exp(nodes / 1e5), nodes) - truth))
    assert 15.0 < errors[0] / errors[1] < 16.5


def test_the_altitude_quadrature_is_converged(monkeypatch) -> None:
    """The design integrals at the default nodes (≤ 25 km) equal those on 2.5 km nodes to 2e-5
    (t_d, N_c: measured 2e-6 on the manual's example), with a resistor (every width its own
    tape) and without; the 10-km trapezoid rule it replaced was off by 3e-4 and 5e-4."""
    import baretether.design.profiles as design
    from baretether.config import with_overrides
    from baretether.mission.context import MissionContext

    m = mission_from_toml(
        example_text("betsma_manual"),
        overrides=[
            "optimization.length_km={min = 2.0, max = 4.0, step = 1.0}",
            "optimization.width_cm={min = 1.0, max = 2.0, step = 1.0}",
        ],
    )
    ctx = MissionContext.build(m, window_days=2.0)
    resistor = with_overrides(m, ['circuit.element="resistor"', "circuit.resistance_ohm=150.0"])
    missions = (m, resistor)
    # on the first-day profiles: the window's sampled days move with its nodes (the window's
    # own spread, a few per mille, is measured in test_window.py)
    default = [optimize(x, ctx, estimate="first-day").table for x in missions]
    monkeypatch.setattr(design, "ALTITUDE_STEP_M", 2.5e3)
    fine = [optimize(x, ctx, estimate="first-day").table for x in missions]
    for a, b in zip(default, fine, strict=True):
        for key in ("deorbit_time_days", "cut_probability", "energy_harvested_kWh"):
            np.testing.assert_allclose(a[key], b[key], rtol=2e-5, err_msg=key)


def test_anodic_length_of_each_design(manual) -> None:
    """Issue 39, item 4: each design's anodic (collecting) length. Bare-tether OML theory
    (Sanmartín, Martínez-Sánchez & Ahedo 1993; the manual's eq. 20 family): with the cathode at
    one end the bias falls along the tape and only its anodic part collects; 0 < L_A < L; a
    short tape spends a share ΔV_HC/(E_m L) of its length below the plasma to drive the
    cathode (20 V here), so its anodic fraction rises with length at first; past the
    optimum's lengths (L ≫ L*, the ohmic regime) it falls. Measured on the manual's grid at
    1 cm: 0.31 at 0.5 km, 0.61 at 2.25 km, 0.55 at 5.5 km."""
    t = manual.table
    assert np.all((t["anodic_length_km"] > 0) & (t["anodic_length_km"] < t["length_km"]))
    w = t["width_cm"] == 1.0
    order = np.argsort(t["length_km"][w])
    lengths = t["length_km"][w][order]
    fraction = (t["anodic_length_km"][w] / t["length_km"][w])[order]
    assert np.all(np.diff(fraction[lengths <= 1.5]) > 0), fraction
    assert np.all(np.diff(fraction[lengths >= 3.0]) < 0), fraction
    o = manual.optimum
    assert 0 < o["anodic_length_km"] < o["length_km"]


def test_one_design_optimize_says_so(tmp_path) -> None:
    """Issue 39, item 4: optimizing a mission without a grid evaluates its own tape and says
    how to add a grid (it once printed "Pareto front 1 of 1" and nothing else)."""
    from typer.testing import CliRunner

    from baretether.cli import app

    path = tmp_path / "m.toml"
    path.write_text(example_text("betsma_manual"))
    result = CliRunner().invoke(
        app,
        ["optimize", str(path), "--project", str(tmp_path / "p"), "--set",
         "optimization.parameters=[]", "--estimate", "first-day"],
        terminal_width=200,
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    text = " ".join(result.output.split())
    assert "one design evaluated" in text and "[optimization]" in text and "--grid" in text
    bad = CliRunner().invoke(app, ["optimize", str(path), "--estimate", "weekly"])
    assert bad.exit_code == 2 and "estimate" in bad.output


def test_design_figures_in_km_with_a_colour_per_width(manual, tmp_path, monkeypatch) -> None:
    """Issue 42, item 3: the design figures read in the tape's length [km] at the optimum's
    thickness (the manual's L/h^(2/3), in m^(1/3) × 10⁶, on the top axis), and each of the
    example's 15 widths has its own colour (the previous main drew them in matplotlib's ten
    cycle colours, width 11 repeating width 1, and on an axis of L/h^(2/3) × 10⁶), in the PNG
    and on the page (Plotly)."""
    from matplotlib.colors import to_hex

    from baretether.io import plots
    from baretether.io.runs import write_design_results
    from baretether.web.figures import figure

    assert len(manual.widths_cm) == 15
    shown: dict = {}
    monkeypatch.setattr(plots, "_save", lambda fig, stem: shown.setdefault(stem.name, fig) and [])
    plots.plot_design(manual, tmp_path)
    monkeypatch.undo()
    ax = shown["design_pi"].axes[0]
    curves = [line for line in ax.get_lines() if line.get_label().startswith("w = ")]
    assert len(curves) == 15 and len({to_hex(c.get_color()) for c in curves}) == 15
    assert ax.get_xlabel().startswith("tape length L [km]")
    lengths = np.concatenate([c.get_xdata() for c in curves])
    assert lengths.min() == pytest.approx(min(manual.lengths_km)) and lengths.max() <= 100.0
    write_design_results(tmp_path / "opt", manual)
    page = figure(tmp_path / "opt", "design-pi")
    assert len({trace["line"]["color"] for trace in page["data"]}) == 15
    assert page["layout"]["xaxis"]["title"]["text"].startswith("tape length L [km]")
    assert max(max(trace["x"]) for trace in page["data"]) <= max(manual.lengths_km) + 1e-9
    diagram = figure(tmp_path / "opt", "design-diagram")
    assert max(diagram["data"][0]["x"]) <= max(manual.lengths_km) + 1e-9
