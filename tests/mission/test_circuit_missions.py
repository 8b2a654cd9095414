"""Circuit elements and emitter schedules in whole propagations (issue 16).

Sources: the current kernel's circuit (tested in tests/physics/test_circuit.py against an
independent shooting); here the expectations are the exact consequences of the schedule rules:
a duty cycle d scales the orbit-averaged Lorentz decay by d in the circular model (the averaged
rule), and the duty schedule in DROMO is on for exactly d of each period; the energy the supply
draws is ∫ V_ps I_C dt.
"""

from __future__ import annotations

import numpy as np
import pytest

from baretether.config import mission_from_toml
from baretether.examples import example_text
from baretether.mission.deorbit import run_deorbit
from baretether.mission.summary import circuit_totals

CIRCULAR = [
    'numerics.integrator="circular"',
    'numerics.stop="time"',
    "numerics.max_days=20.0",
    "models.drag=false",
]


def _run(*overrides: str):
    return run_deorbit(mission_from_toml(example_text("betsma_manual"), overrides=[*overrides]))


def test_duty_cycle_scales_the_averaged_decay() -> None:
    full = _run(*CIRCULAR)
    duty = _run(*CIRCULAR, "circuit.emitter_duty_cycle=0.3")
    # at the same altitude and date (the first row) the averaged rate is exactly 30 %
    rate_full, rate_duty = full.columns["da_dt_m_s"][0], duty.columns["da_dt_m_s"][0]
    assert rate_duty / rate_full == pytest.approx(0.3, rel=1e-9)
    # later the 30 % run stays higher, where this orbit decays a little more slowly
    drop_full = full.columns["mean_altitude_km"][0] - full.columns["mean_altitude_km"][-1]
    drop_duty = duty.columns["mean_altitude_km"][0] - duty.columns["mean_altitude_km"][-1]
    assert 0.27 < drop_duty / drop_full < 0.3
    on = duty.columns["emitter_on"]
    assert np.allclose(on[on > 0], 0.3)
    # the rows fall at different times (the steps adapt to each decay): compare the first
    assert duty.columns["current_on_fraction"][0] == pytest.approx(
        0.3 * full.columns["current_on_fraction"][0], rel=1e-9
    )


def test_dromo_schedule_and_supply_energy() -> None:
    dromo = ['numerics.stop="time"', "numerics.max_days=1.0", "models.drag=false"]
    base = _run(*dromo)
    run = _run(
        *dromo,
        "circuit.emitter_duty_cycle=0.5",
        "circuit.emitter_period_s=1000.0",
        "circuit.element='power-supply'",
        "circuit.supply_voltage_V=50.0",
    )
    c = run.columns
    t = c["time_s"]
    on = ((t / 1000.0) % 1.0) < 0.5
    assert np.array_equal(c["emitter_on"] > 0, on)
    assert np.all(c["emitter_current_A"][~on] == 0.0)
    assert np.allclose(c["supply_power_W"], 50.0 * c["emitter_current_A"], rtol=1e-12)
    totals = circuit_totals(run)
    expected = np.trapezoid(50.0 * c["emitter_current_A"], t) / 3.6e6
    assert totals["energy_drawn_kWh"] == pytest.approx(expected, rel=1e-12)
    # more current while on than the bare tether's
    assert np.max(c["emitter_current_A"]) > np.max(base.columns["emitter_current_A"])


def test_sunlight_only_emitter() -> None:
    run = _run(
        'numerics.stop="time"',
        "numerics.max_days=0.5",
        "models.drag=false",
        "circuit.emitter_sunlight_only=true",
    )
    c = run.columns
    assert 0.05 < 1.0 - np.mean(c["sunlit"]) < 0.5  # the orbit sees eclipses
    assert np.all(c["I_av_A"][c["sunlit"] == 0.0] == 0.0)


def test_floating_lwt_deorbits_on_its_coating() -> None:
    """A floating LWT (no hollow cathode) carries current in sunlight (photoemission) and almost
    none in eclipse (at W = 2.6 eV thermionic emission is negligible at these temperatures)."""
    run = _run(
        'numerics.stop="time"',
        "numerics.max_days=0.3",
        "models.drag=false",
        "models.current='lwt'",
        "tether.hollow_cathodes=0",
    )
    c = run.columns
    lit = c["sunlit"] == 1.0
    assert np.mean(np.abs(c["I_av_A"][lit])) > 1e3 * np.mean(np.abs(c["I_av_A"][~lit]) + 1e-30)
    assert np.all(c["emitter_current_A"] == 0.0)
    assert np.all(c["emitted_fraction"][np.abs(c["I_av_A"]) > 0] == pytest.approx(1.0))
    assert 150.0 < np.min(c["tape_temperature_K"]) < np.max(c["tape_temperature_K"]) < 450.0
    assert c["semi_major_axis_km"][-1] < c["semi_major_axis_km"][0]


def test_active_mode_raises_the_orbit() -> None:
    """Issue 16: a supply driving the current against the EMF gives thrust. The manual's
    satellite with its tether deployed down (so that E_m < 0 on the prograde orbit) and a 1 kW
    supply in active mode: the orbit rises, and the supply's energy exceeds the orbital energy
    gained (the rest is ohmic, collection and emitter loss)."""
    from baretether.constants import MU_EARTH_M3_S2

    run = _run(
        'numerics.stop="time"',
        "numerics.max_days=1.0",
        "models.drag=false",
        "tether.deployment='down'",
        "circuit.mode='active'",
        "circuit.element='power-supply'",
        "circuit.supply_power_W=1000.0",
    )
    c = run.columns
    a = c["semi_major_axis_km"] * 1e3
    assert a[-1] > a[0] + 1e3  # more than a kilometre a day
    gained = 500.0 * MU_EARTH_M3_S2 / 2.0 * (1.0 / a[0] - 1.0 / a[-1])
    spent = circuit_totals(run)["energy_drawn_kWh"] * 3.6e6
    assert 0.0 < gained < spent
    assert np.allclose(c["supply_power_W"][c["emitter_current_A"] > 0], 1000.0)


def test_reboost_to_a_target_and_altitude_keeping() -> None:
    """The reboost stops at orbit.target_altitude_km (mean altitude a − R_E); altitude keeping
    switches the supply off above circuit.keep_altitude_km, so a stays near it."""
    from baretether.constants import EARTH_RADIUS_M

    active = [
        "models.drag=false",
        "tether.deployment='down'",
        "circuit.mode='active'",
        "circuit.element='power-supply'",
        "circuit.supply_power_W=1000.0",
        "orbit.eccentricity=0.0",
    ]
    run = _run(*active, "orbit.target_altitude_km=805.0", "numerics.max_days=5.0")
    assert run.status == "target-altitude"
    a_km = run.columns["semi_major_axis_km"]
    assert a_km[-1] - EARTH_RADIUS_M / 1e3 == pytest.approx(805.0, abs=0.2)
    kept = _run(
        *active, "circuit.keep_altitude_km=802.0", 'numerics.stop="time"', "numerics.max_days=1.0"
    )
    altitude = kept.columns["semi_major_axis_km"] - EARTH_RADIUS_M / 1e3
    assert altitude.max() < 802.5 and altitude[-1] > 801.0
    on = kept.columns["emitter_on"]
    assert 0.0 < np.mean(on) < 1.0  # the supply cycles
