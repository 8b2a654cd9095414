"""The rigid tether coupled to DROMO (models.attitude = 'rigid').

Sources: physics-notes §9 and Peláez, Lorenzini, López-Rebollal & Ruiz (J. Astronaut. Sci. 48,
2000): on a circular orbit the small librations have the periods T/√3 (in-plane) and T/2
(out-of-plane) and the Jacobi integral is conserved without current; the in-plane equation
θ'' + 3 sin θ cos θ = 0 is a pendulum in 2θ (period 4K(sin²θ₀)/√3 in true anomaly, the complete
elliptic integral from scipy); a constant current pumps the libration on an inclined orbit and
not on an equatorial one in an aligned dipole; a self-balanced tether with a uniform current
(manual eq. 63) feels no Lorentz torque about its centre of mass.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.special import ellipk

from baretether.config import mission_from_toml, with_overrides
from baretether.constants import MU_EARTH_M3_S2
from baretether.errors import MissionError
from baretether.examples import example_text
from baretether.mission.context import MissionContext
from baretether.mission.deorbit import run_deorbit, run_dromo
from baretether.mission.rod import tether_rod

FREE = [
    'models.attitude="rigid"',
    'models.current="off"',
    "orbit.eccentricity=0.0",
    'numerics.stop="time"',
    "numerics.step=0.05",
]


@pytest.fixture(scope="module")
def manual():
    return mission_from_toml(example_text("betsma_manual"))


def _orbits(m, k: float) -> float:
    a = m.orbit.semi_major_axis_m
    return k * 2.0 * math.pi * math.sqrt(a**3 / MU_EARTH_M3_S2) / 86400.0


def _period_s(t: np.ndarray, x: np.ndarray) -> float:
    """The mean time between upward zero crossings (linear interpolation)."""
    k = np.where((x[:-1] < 0.0) & (x[1:] >= 0.0))[0]
    crossings = t[k] - x[k] * (t[k + 1] - t[k]) / (x[k + 1] - x[k])
    return float(np.mean(np.diff(crossings)))


def test_small_librations_periods_and_jacobi_integral(manual) -> None:
    m = with_overrides(
        manual,
        [*FREE, f"numerics.max_days={_orbits(manual, 10.0)}",
         "attitude.initial_inplane_deg=2.0", "attitude.initial_outofplane_deg=1.0"],
    )  # fmt: skip
    r = run_deorbit(m)
    c = r.columns
    a = m.orbit.semi_major_axis_m
    n = math.sqrt(MU_EARTH_M3_S2 / a**3)
    T = 2.0 * math.pi / n
    assert _period_s(c["time_s"], c["inplane_angle_deg"]) == pytest.approx(
        T / math.sqrt(3), rel=5e-3
    )
    assert _period_s(c["time_s"], c["outofplane_angle_deg"]) == pytest.approx(T / 2, rel=5e-3)
    inertia = tether_rod(m).inertia_kg_m2
    jacobi = c["libration_energy_J"] - 2.0 * inertia * n**2  # physics.attitude module doc
    assert np.ptp(jacobi) / abs(jacobi[0]) < 1e-8
    assert r.attitude["max_inplane_deg"] == pytest.approx(2.0, abs=0.05)
    assert not r.attitude["tumbled"]


def test_large_inplane_amplitude_period_is_the_pendulums(manual) -> None:
    theta0 = 60.0
    m = with_overrides(
        manual,
        [*FREE, f"numerics.max_days={_orbits(manual, 3.0)}",
         f"attitude.initial_inplane_deg={theta0}"],
    )  # fmt: skip
    c = run_deorbit(m).columns
    T = 2.0 * math.pi * math.sqrt(m.orbit.semi_major_axis_m**3 / MU_EARTH_M3_S2)
    pendulum = (
        T * 4.0 * ellipk(math.sin(math.radians(theta0)) ** 2) / (2.0 * math.pi * math.sqrt(3))
    )
    assert _period_s(c["time_s"], c["inplane_angle_deg"]) == pytest.approx(pendulum, rel=1e-3)
    assert np.max(np.abs(c["outofplane_angle_deg"])) < 1e-9
    assert np.max(c["inplane_angle_deg"]) == pytest.approx(theta0, abs=0.01)


def _constant_current(manual, inclination: float, days: float):
    """A 0.6 A current (short-circuit, capped below I* almost everywhere), dipole field, circular
    orbit, 10 kg at the tip."""
    m = with_overrides(
        manual,
        ['models.attitude="rigid"', 'models.current="short-circuit"', "circuit.max_current_A=0.6",
         'models.magnetic="dipole"', "orbit.eccentricity=0.0",
         f"orbit.inclination_deg={inclination}",
         'numerics.stop="time"', f"numerics.max_days={days}", "attitude.tip_mass_kg=10.0",
         "attitude.initial_inplane_deg=0.5"],
    )  # fmt: skip
    return m, MissionContext.build(m, window_days=days + 1.0)


def _daily_max(c: dict, name: str) -> np.ndarray:
    day = np.floor(c["time_days"]).astype(int)
    return np.array([np.max(c[name][day == d]) for d in range(day[-1])])


def test_constant_current_pumps_an_inclined_orbit_not_an_equatorial_one(manual) -> None:
    m, ctx = _constant_current(manual, 50.0, 30.0)
    c = run_dromo(m, context=ctx).columns
    assert np.all(np.abs(c["abs_I_av_A"][1:] - 0.6) < 0.05)  # the current is (nearly) constant
    energy = _daily_max(c, "libration_energy_J")
    assert energy[-3:].max() > 1.4 * energy[:3].max()

    m, ctx = _constant_current(manual, 0.0, 10.0)
    axis = ctx.env.dip_um
    ctx.env = ctx.env._replace(
        dip_um=np.array([0.0, 0.0, math.copysign(1.0, axis[2])]),
        dip_offset=np.array([0.0, 0.0, 0.0, ctx.env.dip_offset[3]]),
    )  # an aligned, centred dipole
    c = run_dromo(m, context=ctx).columns
    assert np.max(np.abs(c["outofplane_angle_deg"])) < 1e-6
    inplane = _daily_max(c, "inplane_angle_deg")
    assert inplane.max() < 1.01 * inplane[0]


def test_self_balanced_tether_deorbits_as_the_vertical(manual) -> None:
    """With a uniform current (short-circuit) the force centre is the conductive tape's middle;
    a tip mass putting the centre of mass there leaves no Lorentz torque about it: the rod stays
    near the vertical (the eccentricity's forcing) and deorbits as the vertical tether."""
    base = with_overrides(manual, ['models.current="short-circuit"'])
    rod = tether_rod(base)
    far = base.tether.length_m + base.tether.inert_length_m
    middle = 0.5 * base.tether.length_m
    tip = rod.mass_kg * (middle - rod.centre_of_mass_m) / (far - middle)
    balanced = with_overrides(base, [f"attitude.tip_mass_kg={tip!r}", 'models.attitude="rigid"'])
    assert tether_rod(balanced).centre_of_mass_m == pytest.approx(middle, rel=1e-12)
    vertical = run_deorbit(base)
    rigid = run_deorbit(balanced)
    assert rigid.status == vertical.status == "reentered"
    assert rigid.deorbit_time_days == pytest.approx(vertical.deorbit_time_days, rel=1e-2)
    assert rigid.attitude["max_inplane_deg"] < 1.0 and rigid.attitude["max_outofplane_deg"] < 1.0


def test_switch_control_keeps_the_manual_example_from_tumbling(manual, tmp_path) -> None:
    """The manual's tether (ε_i ~ 0.3–1) tumbles within days; with the switch it does not."""
    limit = ['models.attitude="rigid"', 'numerics.stop="time"', "numerics.max_days=20.0"]
    free = run_deorbit(with_overrides(manual, limit))
    assert free.attitude["tumbled"] and free.attitude["tumble_time_days"] < 20.0
    assert "TUMBLED" in free.warnings[0]
    held = run_deorbit(with_overrides(manual, [*limit, 'attitude.control="switch"']))
    assert not held.attitude["tumbled"]
    assert held.attitude["max_inplane_deg"] < 60.0
    assert 0.2 < held.attitude["contactor_closed_fraction"] < 1.0
    from baretether.io.plots import plot_runs, plot_types_of

    assert "libration" in plot_types_of(held.columns)
    runs = [("free", free.columns, {"attitude": free.attitude}), ("held", held.columns, {})]
    png, svg = plot_runs(runs, "libration", tmp_path / "libration")
    assert png.stat().st_size > 20_000 and svg.exists()
    # the run folder: the summary's attitude block, the CLI rows, the web page's figure
    from baretether.io.runs import write_deorbit_results
    from baretether.io.summary_text import attitude_rows
    from baretether.web.figures import figure

    m = with_overrides(manual, limit)
    record = write_deorbit_results(tmp_path / "run", m, free)
    assert record["attitude"]["tumbled"] and record["attitude"]["control"] == "none"
    assert any(label == "TUMBLED" for label, _ in attitude_rows(record["attitude"]))
    web = figure(tmp_path / "run", "libration")
    titles = [v["title"]["text"] for k, v in web["layout"].items() if k.startswith("yaxis")]
    assert titles[:3] == ["in-plane angle θ [deg]", "out-of-plane angle φ [deg]",
                          "libration energy [J]"] and len(web["data"]) >= 3  # fmt: skip


def test_rigid_needs_dromo_and_attitude_inputs_need_rigid(manual) -> None:
    with pytest.raises(MissionError, match="libration is not orbit-averaged"):
        with_overrides(manual, ['models.attitude="rigid"', 'numerics.integrator="averaged"'])
    with pytest.raises(MissionError, match=r"act only with models.attitude = 'rigid'"):
        with_overrides(manual, ["attitude.initial_inplane_deg=5.0"])
    # the averaged runs made from a rigid mission (natural decay, compliance) drop the rod
    from baretether.mission.deorbit import natural_mission
    from baretether.studies.compliance import study_mission

    rigid = with_overrides(
        manual, ['models.attitude="rigid"', 'attitude.control="switch"', "attitude.tip_mass_kg=5.0"]
    )
    for m in (natural_mission(rigid), study_mission(rigid)[0]):
        assert m.models.attitude == "vertical" and m.attitude.tip_mass_kg == 0.0
    assert "vertical" in study_mission(rigid)[1][0]
