"""Mass budget (baretether.physics.masses) and instability indicators (physics.stability).

Sources: manual eq. 61 (I_G for L_i = 0, M_B = 0) as the limit of eq. 60; eq. 63 (self-balance
f̂ = 0); eq. 64's factor cos i sin² i; the laws' own definitions (scaling, sums). The manual's
example budget (3.82 % of 500 kg) is reported in the issue note, not asserted.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from baretether.physics.masses import MassLaws, mass_budget
from baretether.physics.stability import MassDistribution, stability_indicators


def _budget(**changes):
    args = dict(
        satellite_kg=500.0,
        conductive_kg=3.7,
        inert_kg=0.3,
        hollow_cathodes=1,
        current_on_time_s=1e7,
        max_current_A=1.8,
        max_voltage_V=200.0,
        bus_voltage_V=50.0,
        battery_charge_rate=5.0,
    )
    args.update(changes)
    return mass_budget(**args)


def test_masses_sum_and_scale() -> None:
    b = _budget()
    parts = (
        b.conductive_tether
        + b.inert_tether
        + b.reel
        + b.outer_shell
        + b.deployer_electronics
        + b.hollow_cathode_dry
        + b.xenon
        + b.xenon_tank
        + b.batteries
        + b.converter
        + b.harvester
        + b.power_supply
        + b.power_dump
        + b.power_enclosure
    )
    assert b.total == pytest.approx(parts)
    assert b.fraction == pytest.approx(b.total / 500.0)
    assert _budget(current_on_time_s=2e7).xenon == pytest.approx(2 * b.xenon)
    assert b.xenon == pytest.approx(1.0 * 0.0983e-6 * 1e7)  # 1 sccm of xenon for 1e7 s
    assert _budget(max_current_A=3.6).converter == pytest.approx(2 * b.converter)
    assert _budget(battery_charge_rate=10.0).batteries == pytest.approx(b.batteries / 2)
    assert _budget(hollow_cathodes=2).hollow_cathode_dry == pytest.approx(2 * 0.5)
    custom = _budget(laws=MassLaws(converter_kg_per_kW=6.0))
    assert custom.converter == pytest.approx(2 * b.converter)


def test_moment_of_inertia_limit_eq61() -> None:
    L, m_c, M_s = 2750.0, 3.7, 500.0
    d = MassDistribution(M_s, m_c, 0.0, L, 0.0)
    assert d.moment_of_inertia == pytest.approx(
        L**2 / 12 * m_c * (4 * M_s + m_c) / (M_s + m_c), rel=1e-12
    )
    assert d.cos2_phi + d.sin2_phi == pytest.approx(1.0)


def test_self_balance_and_growth_rate_geometry() -> None:
    d = MassDistribution(500.0, 4.0, 5.7, 2750.0, 550.0)
    f_e = 0.6
    balanced = MassDistribution(500.0, 4.0, d.balancing_end_mass(f_e), 2750.0, 550.0)
    assert balanced.cos2_phi == pytest.approx(f_e)
    incl = np.radians([0.0, 45.0, 90.0, 135.0, 180.0])
    f_hat, eps, gamma = stability_indicators(
        d, np.full(5, 2.6), np.full(5, 0.35), np.full(5, f_e), np.full(5, 7.1e6), incl, 7.7e15
    )
    assert gamma[0] == pytest.approx(0.0, abs=1e-30) and abs(gamma[2]) < 1e-12 * abs(gamma[1])
    assert abs(gamma[4]) < 1e-12 * abs(gamma[1])
    assert gamma[1] == pytest.approx(-gamma[3])  # cos i changes sign
    assert f_hat[0] == pytest.approx(d.cos2_phi - f_e)
    _, _, g_bal = stability_indicators(
        balanced,
        np.full(5, 2.6),
        np.full(5, 0.35),
        np.full(5, f_e),
        np.full(5, 7.1e6),
        incl,
        7.7e15,
    )
    assert np.allclose(g_bal, 0.0, atol=1e-25)
    assert math.isfinite(eps[1])
