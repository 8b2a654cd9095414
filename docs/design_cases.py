"""The optimization module's worked cases of docs/validation.md (issue 28, item 5): prints their
numbers. Anyone can run it (a few minutes warm):

    .venv/bin/python docs/design_cases.py

1. The manual's example with a resistor, its own tape (2.75 km × 1 cm × 50 µm), R = 50…450 Ω:
   the module's deorbit time and the energy harvested, and the averaged model's deorbit time of
   each (the Pareto front here is every resistance: less time costs harvested energy).
2. An E.T.PACK-like device flown as its own satellite, 600 km: bare fraction × emitter duty
   cycle on a 500 m tape. Assumptions (not E.T.PACK's published design): a 24 kg satellite
   (the kit's mass, flown alone), 600 km circular at 97.8°, an aluminium tape 500 m × 2.5 cm ×
   40 µm with one hollow cathode, the record's activity from 2026-01-01.
3. A low-work-function tape (no cathode, `models.current = "lwt"`) on the manual's example at
   the measured C12A7:e⁻ work function (2.6 eV) and the ideal 0.6 eV: the optimization's
   work-function grid (its estimate) and the deorbit module (the averaged model).
"""

from __future__ import annotations

import baretether as bt

SMALL_TAPE = ["optimization.parameters=[]"]


def resistor_range() -> None:
    m = bt.example("betsma_manual")
    run = bt.optimize(
        m,
        [*SMALL_TAPE, 'circuit.element="resistor"', "circuit.resistance_ohm=150.0"],
        grids=["circuit.resistance_ohm=50:450:100"],
        time_model="averaged-all",
        workers=2,
    )
    t = run.table
    print("1. manual's example, its tape, a resistor")
    print("   R [Ω]  t_d module [d]  t_d averaged [d]  harvested [kWh]  mean power [W]  N_c [%]")
    for _, r in t.iterrows():
        days = r["averaged_deorbit_time_days"]
        print(f"   {r['circuit.resistance_ohm']:5.0f}  {r['deorbit_time_days']:14.1f}  "
              f"{days:16.1f}  {r['energy_harvested_kWh']:15.1f}  "
              f"{1e3 * r['energy_harvested_kWh'] / (24 * r['deorbit_time_days']):14.2f}  "
              f"{100 * r['cut_probability']:7.2f}")  # fmt: skip
    print(f"   on the Pareto front: {int(t['pareto'].sum())} of {len(t)}")


def etpack_like() -> None:
    m = bt.load_mission(
        bt.example("betsma_manual"),
        [
            "satellite.mass_kg=24.0", "orbit.apogee_altitude_km=600.0", "orbit.eccentricity=0.0",
            "orbit.inclination_deg=97.8", "orbit.final_altitude_km=300.0",
            "tether.length_km=0.5", "tether.width_cm=2.5", "tether.thickness_um=40.0",
            "epoch.start=2026-01-01T00:00:00Z", *SMALL_TAPE,
        ],
    )  # fmt: skip
    run = bt.optimize(
        m,
        grids=["tether.insulated_length_km=0:0.3:0.1", "circuit.emitter_duty_cycle=0.25:1:0.25"],
        time_model="averaged-all",
        workers=2,
    )
    t = run.table
    print("2. E.T.PACK-like: 24 kg, 600 km, 500 m × 2.5 cm × 40 µm")
    print("   insulated [km]  duty  t_d module [d]  t_d averaged [d]  N_c [%]  m_T/M_s [%]")
    for _, r in t.iterrows():
        insulated, duty = r["tether.insulated_length_km"], r["circuit.emitter_duty_cycle"]
        print(f"   {insulated:14.1f}  {duty:4.2f}  {r['deorbit_time_days']:14.1f}  "
              f"{r['averaged_deorbit_time_days']:16.1f}  {100 * r['cut_probability']:7.2f}  "
              f"{100 * r['system_mass_ratio']:11.1f}")  # fmt: skip


def lwt() -> None:
    print("3. manual's example as a low-work-function tape (no cathode)")
    lwt_tape = ['models.current="lwt"', "tether.hollow_cathodes=0", *SMALL_TAPE]
    grid = bt.optimize(bt.example("betsma_manual"), lwt_tape,
                       grids=["coating.work_function_eV=0.6:2.6:1.0"]).table  # fmt: skip
    for _, r in grid.iterrows():
        w, days, cut = r["coating.work_function_eV"], r["deorbit_time_days"], r["cut_probability"]
        print(f"   module, W = {w} eV: {days:.1f} days, cut probability {100 * cut:.2f} %")
    for w in (2.6, 0.6):
        run = bt.deorbit(
            bt.example("betsma_manual"),
            ['models.current="lwt"', "tether.hollow_cathodes=0",
             'numerics.integrator="averaged"', f"coating.work_function_eV={w!r}"],
        )  # fmt: skip
        s = run.summary
        print(
            f"   W = {w} eV: {s.deorbit_time_days:.1f} days ({s['status']}), "
            f"cut probability {100 * s.cut_probability:.2f} %, I_max = {s['max_current_A']:.2f} A"
        )


if __name__ == "__main__":
    resistor_range()
    etpack_like()
    lwt()
