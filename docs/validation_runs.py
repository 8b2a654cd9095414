"""The mission-level numbers of docs/validation.md that come from whole runs (issue 14), printed
as Markdown tables: the manual's example on the record with both integrators; the Cryosat f_τ
with and without plasma corotation in E_m, with IGRF and with a dipole; deorbit times across
epochs 1990–2029; the inclination sweep of the manual's §0.7.4 style. Nothing is tuned.

Run: python docs/validation_runs.py [manual|cryosat|epochs|inclinations|circuits|lwt_map|averaged
|field_extrapolation ...]
(default: all).
"""

from __future__ import annotations

import sys
import time

import numpy as np

from baretether.config import mission_from_toml
from baretether.design.optimize import optimize
from baretether.examples import example_text
from baretether.mission import diagnostics as dg
from baretether.mission import perturbations as pt
from baretether.mission.context import MissionContext
from baretether.mission.deorbit import run_deorbit
from baretether.mission.sampling import orbit_day_samples
from baretether.mission.summary import deorbit_summary

MANUAL = example_text("betsma_manual")
CRYOSAT = example_text("cryosat")
TEMPEST_CASE = [
    "satellite.mass_kg=1000.0",
    "tether.length_km=3.0",
    "tether.width_cm=4.0",
    "tether.thickness_um=50.0",
    "tether.hollow_cathodes=2",
    "orbit.apogee_altitude_km=800.0",
    "orbit.eccentricity=0.0",
    "orbit.final_altitude_km=500.0",
    "orbit.inclination_deg=90.0",
    "epoch.start=2005-01-01T00:00:00Z",
]


def _run(text: str, overrides: list[str]) -> dict:
    mission = mission_from_toml(text, overrides=overrides)
    return deorbit_summary(mission, run_deorbit(mission))


def manual() -> None:
    print("| integrator | solar activity | deorbit time | N_c | I_max | V_max |")
    print("|---|---|---|---|---|---|")
    for integrator in ("dromo", "circular"):
        extra = [f'numerics.integrator="{integrator}"']
        for solar in ("record", "mean"):
            s = _run(MANUAL, [*extra, f'models.solar_activity="{solar}"'])
            print(
                f"| {integrator} | {solar} | {s['deorbit_time_days']:.1f} days | "
                f"{100 * s['cut_probability']:.2f} % | {s['max_current_A']:.2f} A | "
                f"{s['max_voltage_V']:.0f} V |"
            )
    o = optimize(mission_from_toml(MANUAL)).optimum
    print(
        f"\noptimization (record): L/h^(2/3) = {o['optimal_L_over_h23']:.3g}; 3 % design "
        f"L = {o['length_km']:.2f} km, w = {o['width_cm']:.2f} cm, t_d = "
        f"{o['deorbit_time_days']:.0f} days, m_c/M_s = {100 * o['conductive_mass_ratio']:.3f} %"
    )


def _f_tau(overrides: list[str]) -> tuple[float, float, float, float]:
    """(min, max) of f_τ over the altitudes 300–720 km, with and without corotation in E_m:
    the fraction of (orbit phase × one day) samples where the one-cathode current can flow."""
    mission = mission_from_toml(CRYOSAT, overrides=overrides)
    ctx = MissionContext.build(mission, window_days=2.0)
    upward = mission.orbit.prograde
    with_rot, without = [], []
    for h in np.arange(300e3, 720e3 + 1, 20e3):
        ts, rs, vs = orbit_day_samples(ctx, ctx.t0, float(h))
        acc = np.empty((ts.size, 3))
        diag = np.empty((ts.size, dg.N_DIAG))
        pt.evaluate_batch(ts, rs, vs, ctx.params, ctx.env, acc, diag)
        b = diag[:, dg.DIAG.B_x_nT : dg.DIAG.B_z_nT + 1] * 1e-9
        e_inertial = np.einsum("ij,ij->i", rs, np.cross(vs, b)) / np.linalg.norm(rs, axis=1)
        e_inertial = e_inertial if upward else -e_inertial
        with_rot.append(np.mean(diag[:, dg.DIAG.E_m_V_m] > 0))
        without.append(np.mean(e_inertial > 0))
    return min(with_rot), max(with_rot), min(without), max(without)


def cryosat() -> None:
    print("| field | E_m with corotation | E_m without corotation |")
    print("|---|---|---|")
    for label, field in (
        ("IGRF-14", "igrf"),
        ("eccentric (tilted, offset) dipole", "eccentric-dipole"),
        ("centred axial dipole", "dipole"),
    ):
        a, b, c, d = _f_tau([f'models.magnetic="{field}"'])
        print(f"| {label} | {a:.3f}–{b:.3f} | {c:.3f}–{d:.3f} |")


def epochs() -> None:
    print("| epoch | smoothed F10.7 (PyIRI) | deorbit time (DROMO) | N_c |")
    print("|---|---|---|---|")
    for year in range(1990, 2030, 2):
        case = [*TEMPEST_CASE[:-1], f"epoch.start={year}-01-01T00:00:00Z"]
        s = _run(MANUAL, case)
        low, high = s["solar_activity"]["iri_f107_range_sfu"]
        print(
            f"| {year}-01-01 | {low:.0f}–{high:.0f} sfu | {s['deorbit_time_days']:.1f} days | "
            f"{100 * s['cut_probability']:.2f} % |"
        )


def inclinations() -> None:
    print("| inclination | deorbit time (record) | deorbit time (mean level) | N_c (record) |")
    print("|---|---|---|---|")
    for incl in (60.0, 80.0, 90.0, 100.0):
        case = [*TEMPEST_CASE, f"orbit.inclination_deg={incl}"]
        rec = _run(MANUAL, case)
        mean = _run(MANUAL, [*case, 'models.solar_activity="mean"'])
        print(
            f"| {incl:.0f}° | {rec['deorbit_time_days']:.1f} days | "
            f"{mean['deorbit_time_days']:.1f} days | {100 * rec['cut_probability']:.2f} % |"
        )


ETPACK = [
    "satellite.mass_kg=24.0",
    "satellite.frontal_area_m2=0.06",
    "tether.length_km=0.5",
    "tether.insulated_length_km=0.1",
    "tether.width_cm=2.5",
    "tether.thickness_um=40.0",
    "orbit.apogee_altitude_km=600.0",
    "orbit.eccentricity=0.0",
    "orbit.final_altitude_km=250.0",
    "orbit.inclination_deg=51.6",
    "epoch.start=2026-01-01T00:00:00Z",
    "models.drag=true",
    "models.j2=true",
]


def circuits() -> None:
    """Issue 16: the manual's example with supplies and resistors; the E.T.PACK-like case."""
    print("| manual's example (DROMO) | deorbit time | I_max | mean power | energy |")
    print("|---|---|---|---|---|")
    cases = [
        ("no element", []),
        ("20 V supply", ["circuit.element='power-supply'", "circuit.supply_voltage_V=20.0"]),
        ("100 V supply", ["circuit.element='power-supply'", "circuit.supply_voltage_V=100.0"]),
        ("50 W supply", ["circuit.element='power-supply'", "circuit.supply_power_W=50.0"]),
        ("resistor 50 Ω", ["circuit.element='resistor'", "circuit.resistance_ohm=50.0"]),
        ("resistor 200 Ω", ["circuit.element='resistor'", "circuit.resistance_ohm=200.0"]),
        ("resistor 1000 Ω", ["circuit.element='resistor'", "circuit.resistance_ohm=1000.0"]),
    ]
    for label, extra in cases:
        s = _run(MANUAL, extra)
        drawn, got = s["mean_supply_power_W"], s["mean_harvested_power_W"]
        power = f"{drawn:.1f} W drawn" if drawn > 0 else f"{got:.1f} W harvested"
        energy = s["energy_drawn_kWh"] if drawn > 0 else s["energy_harvested_kWh"]
        print(
            f"| {label} | {s['deorbit_time_days']:.1f} days | {s['max_current_A']:.2f} A | "
            f"{power} | {energy:.1f} kWh |"
        )
    print()
    print(
        "| active mode, 10 days (tether down) | a change | mean I_C | energy drawn | efficiency |"
    )
    print("|---|---|---|---|---|")
    from baretether.constants import MU_EARTH_M3_S2
    from baretether.mission.summary import circuit_totals

    for power in (300.0, 1000.0, 3000.0):
        mission = mission_from_toml(
            MANUAL,
            overrides=[
                'numerics.stop="time"',
                "numerics.max_days=10.0",
                "tether.deployment='down'",
                "circuit.mode='active'",
                "circuit.element='power-supply'",
                f"circuit.supply_power_W={power}",
            ],
        )
        result = run_deorbit(mission)
        a = result.columns["semi_major_axis_km"] * 1e3
        gained = mission.satellite.mass_kg * MU_EARTH_M3_S2 / 2.0 * (1.0 / a[0] - 1.0 / a[-1])
        spent = circuit_totals(result)["energy_drawn_kWh"] * 3.6e6
        mean_ic = float(np.mean(result.columns["emitter_current_A"]))
        print(
            f"| {power:.0f} W | {(a[-1] - a[0]) / 1e3:+.1f} km | {mean_ic:.2f} A | "
            f"{spent / 3.6e6:.1f} kWh | {100 * gained / spent:.1f} % |"
        )
    print()
    print("| E.T.PACK-like | integrator | deorbit time | N_c | mean I_C | tether system |")
    print("|---|---|---|---|---|---|")
    for duty in (1.0, 0.3):
        for integrator in ("circular", "dromo"):
            extra = [f"circuit.emitter_duty_cycle={duty}", f'numerics.integrator="{integrator}"']
            mission = mission_from_toml(MANUAL, overrides=[*ETPACK, *extra])
            t0 = time.perf_counter()
            result = run_deorbit(mission)
            s = deorbit_summary(mission, result)
            mean_ic = float(np.mean(result.columns["emitter_current_A"]))
            print(
                f"| duty {100 * duty:.0f} % | {integrator} | {s['deorbit_time_days']:.1f} days | "
                f"{100 * s['cut_probability']:.2f} % | {1e3 * mean_ic:.0f} mA | "
                f"{s['tether_system_mass_kg']:.2f} kg ({time.perf_counter() - t0:.0f} s run) |"
            )


def lwt_map() -> None:
    """Issue 16: the floating LWT's current over work function and photoemission level, at one
    sunlit point of the manual's orbit (800 km, E_m = 150 V/km, n_e = 1e11 m⁻³, the Sun at 90°
    from the tether: lit width 2w/π), the tape at its radiative-equilibrium temperature
    (α = ε = 0.9, cos Z = 0)."""
    from baretether.constants import EARTH_RADIUS_M
    from baretether.physics.current import Contactor, Tape, tether_current
    from baretether.physics.emission import Coating, emission_per_length, tape_temperature

    tape = Tape(2750.0, 0.01, 50e-6, 3.546e7)
    lit = 2.0 / np.pi
    radius = EARTH_RADIUS_M + 800e3
    hc = tether_current("oml", 0.15, 1e11, tape, Contactor(1, 20.0)).current_A
    ideal = tether_current("oml", 0.15, 1e11, tape, Contactor(1, 0.0)).current_A
    levels = (1e-4, 1e-3, 1e-2, 1e-1)
    print(f"(bare tape with a 20 V hollow cathode: {hc:.3f} A; ideal cathode: {ideal:.3f} A)\n")
    print("| W [eV] | T [K] | " + " | ".join(f"j_ph = {j:g} A/m²" for j in levels) + " |")
    print("|---|---|" + "---|" * len(levels))
    for work in (0.5, 0.6, 0.7, 0.8, 1.0, 2.6):
        cells = []
        for j_ph in levels:
            coating = Coating(work, 1.0, j_ph, 0.9, 0.9)
            temperature = tape_temperature(coating, lit, 0.0, radius, 1.0)
            emission = emission_per_length(
                coating, tape.width_m, tape.perimeter_m, temperature, lit, 1.0
            )
            state = tether_current(
                "lwt", 0.15, 1e11, tape, Contactor(0, 0.0), emission_A_m=emission
            )
            cells.append(f"{state.current_A:.3f} A")
        print(f"| {work:g} | {temperature:.0f} | " + " | ".join(cells) + " |")


def averaged() -> None:
    """The averaged model against DROMO on the cases of baretether.studies.comparison."""
    from baretether.studies.comparison import CASES, compare

    print("| case | DROMO | averaged | difference | N_c DROMO / averaged | Δi DROMO / averaged |")
    print("|---|---|---|---|---|---|")
    for name in CASES:
        c = compare(name)
        print(
            f"| {name} | {c.dromo_days:.2f} days | {c.averaged_days:.2f} days | "
            f"{100 * c.time_difference:+.2f} % | {100 * c.dromo_cut:.2f} / "
            f"{100 * c.averaged_cut:.2f} % | {c.dromo_delta_i_deg:+.3f}° / "
            f"{c.averaged_delta_i_deg:+.3f}° |"
        )


def field_extrapolation() -> None:
    """Issue 26, item 1: what an extrapolated field costs. ppigrf ships IGRF-14 alone (no older
    generation to extrapolate and compare with its successor), so the scale is IGRF-14's own
    change over 5 and 10 years at 800 km (|ΔB| of the vector, 20 000 points uniform on the
    sphere), and the manual's example deorbited with the field of 5 and 10 years later at every
    instant (a field error of that size); an SV forecast's error is a fraction of the change."""
    from datetime import UTC, datetime

    from baretether.constants import EARTH_RADIUS_M
    from baretether.environment.magnetic import IGRF
    from baretether.environment.time import seconds_since_j2000

    rng = np.random.default_rng(1)
    u = rng.normal(size=(20_000, 3))
    pos = u / np.linalg.norm(u, axis=1)[:, None] * (EARTH_RADIUS_M + 800e3)

    def field(year: int) -> np.ndarray:
        return IGRF().field_ecef(pos, seconds_since_j2000(datetime(year, 1, 1, tzinfo=UTC)))

    print("| change of IGRF-14 at 800 km | RMS |ΔB| | max |ΔB| | RMS |ΔB|/|B| |")
    print("|---|---|---|---|")
    for a, b in ((2020, 2025), (2020, 2030), (2025, 2030)):
        d = np.linalg.norm(field(b) - field(a), axis=1) * 1e9
        rel = d / (np.linalg.norm(field(a), axis=1) * 1e9)
        rms, top = np.sqrt(np.mean(d**2)), np.max(d)
        print(
            f"| {a} → {b} | {rms:.0f} nT | {top:.0f} nT | {100 * np.sqrt(np.mean(rel**2)):.2f} % |"
        )
    year_s = 365.25 * 86400.0
    mission = mission_from_toml(MANUAL)
    print("\n| the manual's example (DROMO) with the field of | deorbit time | change |")
    print("|---|---|---|")
    base = None
    for ahead in (0, 5, 10):
        ctx = MissionContext.build(mission, window_days=200.0)  # one window: the env is kept
        ctx.env = ctx.env._replace(mag_epochs=ctx.env.mag_epochs - ahead * year_s)
        days = run_deorbit(mission, context=ctx).deorbit_time_days
        base = days if base is None else base
        change = f"{100 * (days / base - 1):+.2f} %" if ahead else "—"
        print(f"| t + {ahead} years | {days:.2f} days | {change} |")


if __name__ == "__main__":
    chosen = sys.argv[1:] or [
        "manual",
        "cryosat",
        "epochs",
        "inclinations",
        "circuits",
        "lwt_map",
        "averaged",
        "field_extrapolation",
    ]
    for name in chosen:
        t0 = time.perf_counter()
        print(f"\n## {name}\n")
        globals()[name]()
        print(f"\n({time.perf_counter() - t0:.0f} s)")
