"""The optimization over circuit and tether fields (issue 28, items 2 and 3).

Sources: the definition of a grid (each point is the mission with that value, to the last
bits); Pareto dominance (a design is on the front when no other is at most as large in every
objective and smaller in one: Deb, *Multi-Objective Optimization Using Evolutionary
Algorithms*, 2001, §2.4), checked against a brute-force comparison of every pair; energy
conservation (the resistor's energy comes from the orbit through the Lorentz force's work, so
it is below the orbital energy lost between the initial and final altitudes,
μ M_s/2 (1/r_f − 1/r_0)); the power law of a small load (P = I²R with I nearly the
short-circuit current: the harvested energy per unit resistance tends to a constant as R → 0).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from typer.testing import CliRunner

from baretether.cli import app
from baretether.config import mission_from_toml
from baretether.constants import EARTH_RADIUS_M, MU_EARTH_M3_S2
from baretether.design.grids import design_grid
from baretether.design.optimize import optimize
from baretether.design.pareto import pareto_front
from baretether.examples import example_text

SMALL = [
    'optimization.parameters=["length", "width"]',
    "optimization.length_km={min = 2.0, max = 4.0, step = 1.0}",
    "optimization.width_cm={min = 1.0, max = 2.0, step = 1.0}",
]
RESISTOR = ['circuit.element="resistor"', "circuit.resistance_ohm=150.0"]
SETS = [arg for o in [*SMALL, *RESISTOR] for arg in ("--set", o)]


def mission(*overrides: str):
    return mission_from_toml(example_text("betsma_manual"), overrides=[*SMALL, *overrides])


@pytest.fixture(scope="module")
def resistor_grid():
    m = mission(*RESISTOR)
    # BETsMA's first-day profiles: the same for every grid point and every mission with its
    # value (the window estimate samples the chosen design's window, one for the whole grid)
    return m, optimize(m, grids=["circuit.resistance_ohm=50:250:100"], estimate="first-day")


def test_each_grid_point_is_the_mission_with_that_value(resistor_grid) -> None:
    """Every row of the resistance grid equals the optimization of a mission whose resistance
    is that point's (1e-12 relative), and the table says which point each row is."""
    _, result = resistor_grid
    t = result.table
    assert sorted(set(t["circuit.resistance_ohm"])) == [50.0, 150.0, 250.0]
    for r in (50.0, 150.0, 250.0):
        alone = optimize(
            mission('circuit.element="resistor"', f"circuit.resistance_ohm={r!r}"),
            estimate="first-day",
        )
        rows = t["circuit.resistance_ohm"] == r
        for name in ("deorbit_time_days", "cut_probability", "Pi", "energy_harvested_kWh",
                     "system_mass_ratio", "max_current_A"):  # fmt: skip
            np.testing.assert_allclose(t[name][rows], alone.table[name], rtol=1e-12)


def test_the_optimum_is_the_best_combination(resistor_grid) -> None:
    """The optimum names its grid point, is the combination of least Π at its design, and the
    chosen tape's overrides carry that point."""
    _, result = resistor_grid
    o = result.optimum
    combos = o["combinations"]
    assert len(combos) == 3
    best = min(combos, key=lambda c: c["Pi"])
    assert o["design_fields"] == {"circuit.resistance_ohm": best["circuit.resistance_ohm"]}
    assert o["expected_cuts"] * o["conductive_mass_ratio"] == pytest.approx(best["Pi"])
    rows = result.chosen_rows()
    assert rows.sum() == result.table["Pi"].size // 3


def test_harvested_energy_is_bounded_by_the_orbit_energy(resistor_grid) -> None:
    """Energy conservation: 0 < E_harvested < μ M_s/2 (1/r_f − 1/r_0) for every design; and a
    larger load harvests more per ampere (P = I²R), so the energy per ohm falls with R."""
    m, result = resistor_grid
    t = result.table
    r0 = EARTH_RADIUS_M + m.orbit.initial_altitude_km * 1e3
    rf = EARTH_RADIUS_M + m.orbit.final_altitude_m
    lost_kWh = MU_EARTH_M3_S2 * m.satellite.mass_kg / 2 * (1 / rf - 1 / r0) / 3.6e6
    e = t["energy_harvested_kWh"]
    assert np.all(e > 0) and np.all(e < lost_kWh)
    assert np.all(t["energy_drawn_kWh"] == 0.0)
    pick = (t["length_km"] == 3.0) & (t["width_cm"] == 1.0)
    per_ohm = e[pick] / t["circuit.resistance_ohm"][pick]
    assert np.all(np.diff(per_ohm) < 0)


def test_a_supply_draws_energy() -> None:
    """A power-set supply (200 W) draws energy over the deorbit: at most its power times the
    deorbit time, more than nothing (on the first day's profiles: the bound holds on any, and
    the window's cost 30 s here)."""
    m = mission('circuit.element="power-supply"', "circuit.supply_power_W=200.0")
    t = optimize(m, grids=["circuit.supply_power_W=100:200:100"], estimate="first-day").table
    hours = t["deorbit_time_days"] * 24
    assert np.all(t["energy_drawn_kWh"] > 0)
    assert np.all(t["energy_drawn_kWh"] <= t["circuit.supply_power_W"] * hours / 1e3 * (1 + 1e-9))


def test_pareto_front_is_the_non_dominated_set() -> None:
    """The front of 300 random designs (with ties and a NaN) is exactly the brute-force set of
    the designs no other dominates."""
    rng = np.random.default_rng(7)
    values = np.round(rng.lognormal(size=(300, 3)), 1)  # rounding makes ties
    values[5, 1] = np.nan
    columns = ("deorbit_time_days", "cut_probability", "system_mass_ratio")
    table = dict(zip(columns, values.T, strict=True))
    front = pareto_front(table, columns)  # columns to minimize
    for i in range(300):
        if not np.all(np.isfinite(values[i])):
            assert not front[i]
            continue
        dominated = any(
            np.all(values[j] <= values[i]) and np.any(values[j] < values[i])
            for j in range(300)
            if j != i and np.all(np.isfinite(values[j]))
        )
        assert front[i] == (not dominated), i
    assert 0 < front.sum() < 300


@pytest.mark.parametrize(
    ("spec", "words"),
    [
        ("circuit.resistance_ohm=450:50:100", "STOP ≥ START"),
        ("circuit.resistance_ohm=50:nan:100", "finite"),
        ("circuit.resistance_ohm=50:450", "START:STOP:STEP"),
        ("orbit.altitude_km=700:800:50", "not a design variable"),
        ("circuit.supply_power_W=100:200:100", "belongs to circuit.element = 'power-supply'"),
        ("tether.length_km=2:4:1", "[optimization]"),
        ("coating.work_function_eV=0.6:2.6:1", "needs models.current = 'lwt'"),
        ("tether.hollow_cathodes=1:2:0.5", "whole numbers"),
        ("circuit.resistance_ohm=0:100:50", "circuit.resistance_ohm"),
    ],
)
def test_bad_grids_are_refused_in_one_line(spec: str, words: str, tmp_path) -> None:
    """Bad grids (empty, non-finite, malformed, not a design variable, of another element,
    the tape's own, a coating, a fractional count, a value the schema refuses): a ValueError
    naming the grid, and `optimize --grid` exits 2 with one line and no folder."""
    m = mission(*RESISTOR)
    with pytest.raises(ValueError) as caught:
        design_grid(spec, m)
    assert words in str(caught.value) and spec in str(caught.value)
    path = tmp_path / "m.toml"
    path.write_text(example_text("betsma_manual"))
    project = tmp_path / "p"
    result = CliRunner().invoke(
        app, ["optimize", str(path), *SETS, "--grid", spec, "--project", str(project)]
    )
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    assert len([x for x in result.output.splitlines() if x.strip()]) <= 3  # rich may wrap it
    assert not project.exists() or not any(project.iterdir())


@pytest.mark.slow
def test_cli_writes_the_designs_the_front_and_its_figure(tmp_path) -> None:
    """`optimize --grid --time-model averaged` writes designs.csv (every design, the grid's
    column), pareto.csv (the front), optimum.json (the optimum's grid point), the Pareto figure
    and the averaged model's deorbits; a bad time model exits 2 before any folder."""
    import csv
    import json

    path = tmp_path / "m.toml"
    path.write_text(example_text("betsma_manual"))
    out = tmp_path / "opt"
    result = CliRunner().invoke(app, ["optimize", str(path), *SETS, "--out", str(out),
                                      "--grid", "circuit.resistance_ohm=50:450:200",
                                      "--time-model", "averaged"])  # fmt: skip
    assert result.exit_code == 0, result.output
    assert "deorbit time (averaged model)" in result.output
    assert (out / "averaged" / "cases.csv").exists()
    bad = CliRunner().invoke(app, ["optimize", str(path), "--time-model", "exact",
                                   "--project", str(tmp_path / "q")])  # fmt: skip
    assert bad.exit_code == 2 and "one of first-day, averaged, averaged-all" in bad.output
    assert not (tmp_path / "q").exists()
    designs = list(csv.DictReader((out / "designs.csv").open()))
    front = list(csv.DictReader((out / "pareto.csv").open()))
    assert len(designs) == 3 * 3 * 2 and "circuit.resistance_ohm" in designs[0]
    assert 0 < len(front) == sum(float(d["pareto"]) for d in designs)
    optimum = json.loads((out / "optimum.json").read_text())
    assert optimum["design_fields"]["circuit.resistance_ohm"] in (50.0, 250.0, 450.0)
    assert (out / "design_pareto.png").stat().st_size > 10_000
    assert math.isfinite(optimum["system_mass_ratio"])


@pytest.mark.slow
def test_the_averaged_time_model_deorbits_the_front_and_the_optimum(tmp_path) -> None:
    """Issue 28, item 4: `time_model="averaged"` gives every design of the Pareto front (and
    no other) the averaged model's deorbit time and cut probability, and the optimum the
    averaged deorbit of its own design: the same numbers as a deorbit of the mission with that
    design and the averaged model (the one batch path, to the last bits)."""
    import baretether as bt

    m = mission(*RESISTOR)
    calls: list[tuple[int, int]] = []
    named: list[str] = []
    run = bt.optimize(m, grids=["circuit.resistance_ohm=50:250:200"], time_model="averaged",
                      folder=tmp_path / "opt", progress=lambda d, n: calls.append((d, n)),
                      stages=named.append)  # fmt: skip
    t = run.result.table
    front = t["pareto"]
    # progress: the grid's 2 combinations, then the optimum's and the front's deorbits, each
    # phase named as it begins
    deorbits = 1 + int(front.sum())
    assert calls[:2] == [(1, 2), (2, 2)] and calls[-1] == (deorbits, deorbits)
    assert "evaluating the design grid: 2 combinations" in named
    assert f"the averaged model's deorbits: {deorbits} designs" in named
    assert np.all(np.isfinite(t["averaged_deorbit_time_days"][front]))
    assert np.all(np.isnan(t["averaged_deorbit_time_days"][~front]))
    assert "averaged_deorbit_time_days" in run.pareto.columns
    o = run.optimum
    tape = [c for c in run.chosen_tape() if not c.startswith("tether.width_cm=")]
    estimated = [*tape, f"tether.width_cm={o['width_cm']!r}"]  # the module's width
    alone = bt.deorbit(m, [*estimated, 'numerics.integrator="averaged"'])
    assert o["averaged_deorbit_time_days"] == alone.summary.deorbit_time_days
    assert o["averaged_cut_probability"] == alone.summary.cut_probability
    assert (tmp_path / "opt" / "averaged" / "cases.csv").exists()
    # issue 39, item 2: the chosen width refined on the averaged model meets the target cut
    # probability when flown (within 3 %; the secant stops at 1 %), checked here by an
    # independent deorbit of the flown width
    flown = o["flown_design"]
    assert flown["meets_target"] and flown["iterations"] <= 9
    assert flown["cut_probability"] == pytest.approx(o["target_cut_probability"], rel=0.03)
    assert f"tether.width_cm={flown['width_cm']!r}" in run.chosen_tape()
    # its masses are the flown tape's: m_c/M_s ∝ w at fixed L and h (ρ L w h / M_s)
    assert flown["conductive_mass_ratio"] == pytest.approx(
        o["conductive_mass_ratio"] * flown["width_cm"] / o["width_cm"], rel=1e-9
    )
    again = bt.deorbit(m, [*tape, f"tether.width_cm={flown['width_cm']!r}",
                           'numerics.integrator="averaged"'])  # fmt: skip
    assert again.summary.cut_probability == pytest.approx(o["target_cut_probability"], rel=0.03)
    assert "flown to the target" in " ".join(named)
    with pytest.raises(ValueError, match="time_model"):
        bt.optimize(m, time_model="exact")


def test_a_coatings_work_function_as_a_design_variable() -> None:
    """A floating low-work-function tape (models.current = "lwt", no cathode): each point of
    a work-function grid is the mission with that work function (1e-12), and the lower work
    function emits more (Richardson–Dushman, exp(−W/kT)) so it deorbits faster with fewer
    expected cuts."""
    lwt = ['models.current="lwt"', "tether.hollow_cathodes=0", "optimization.parameters=[]"]
    m = mission_from_toml(example_text("betsma_manual"), overrides=lwt)
    t = optimize(m, grids=["coating.work_function_eV=0.6:2.6:2.0"], estimate="first-day").table
    point = [*lwt, "coating.work_function_eV=0.6"]
    alone = optimize(
        mission_from_toml(example_text("betsma_manual"), overrides=point), estimate="first-day"
    ).table
    rows = t["coating.work_function_eV"] == 0.6
    np.testing.assert_allclose(t["deorbit_time_days"][rows], alone["deorbit_time_days"], rtol=1e-12)
    low, high = (t["deorbit_time_days"][t["coating.work_function_eV"] == w][0] for w in (0.6, 2.6))
    assert low < high / 3
    assert t["cut_probability"][rows][0] < t["cut_probability"][~rows][0]


def test_the_front_weighs_the_harvested_energy(resistor_grid) -> None:
    """Issue 39, item 3: with a resistor every design harvests, and the front counts the energy
    harvested as an objective (more is better) beside the deorbit time, the cut probability
    and the tether system's mass: its designs are no longer all at the grid's lowest
    resistance (Π alone prefers the smallest load)."""
    _, result = resistor_grid
    o = result.optimum
    assert o["pareto_objectives"] == [
        "deorbit_time", "cut_probability", "system_mass", "energy_harvested"
    ]  # fmt: skip
    t = result.table
    on_front = set(t["circuit.resistance_ohm"][t["pareto"]])
    assert len(on_front) > 1 and max(on_front) > 50.0


def test_pareto_front_by_name_and_sense() -> None:
    """Domination with a maximized objective: of two designs as fast, the one harvesting more
    is on the front alone; an unknown objective is refused by name."""
    from baretether.design.pareto import objectives_for, pareto_front

    table = {
        "deorbit_time_days": np.array([100.0, 100.0, 50.0]),
        "energy_harvested_kWh": np.array([1.0, 2.0, 0.5]),
    }
    front = pareto_front(table, ["deorbit_time", "energy_harvested"])
    assert front.tolist() == [False, True, True]
    with pytest.raises(ValueError, match="'speed' unknown"):
        objectives_for(table, ["speed", "deorbit_time"])
    with pytest.raises(ValueError, match="two or more"):
        objectives_for(table, ["deorbit_time"])
