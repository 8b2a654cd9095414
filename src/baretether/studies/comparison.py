"""The averaged model against DROMO on the cases of issue 15 (docs/validation.md's table; the
test tests/mission/test_averaged.py runs them).

Each case is an example mission with overrides; both integrators run it from the same osculating
start, and the table compares the deorbit time (to the final altitude), the expected cuts, the
inclination change and the time to re-entry.
"""

from __future__ import annotations

from dataclasses import dataclass

from baretether.config import Mission, mission_from_toml
from baretether.examples import example_text

TEMPEST = (
    "satellite.mass_kg=1000",
    "tether.length_km=3",
    "tether.width_cm=4",
    "tether.thickness_um=50",
    "tether.hollow_cathodes=1",
    "orbit.inclination_deg=60",
    "orbit.eccentricity=0",
    "orbit.apogee_altitude_km=800",
    "orbit.final_altitude_km=500",
    "epoch.start=2005-01-01T00:00:00Z",
    "models.drag=true",
    "models.j2=true",
)
"""Issue 19's case (TEMPEST's own): 1000 kg, 800 → 500 km circular at 60°, drag and J2."""

LONG_MISSION = (
    'numerics.integrator="circular"',
    "satellite.mass_kg=1000.0",
    "tether.length_km=1.0",
    "orbit.apogee_altitude_km=850.0",
    "orbit.eccentricity=0.0",
    "orbit.inclination_deg=98.0",
)
"""Issue 14's 25-year case (the manual's example with these overrides): a 1 km tape that does
not bring 1000 kg down from 850 km within the 9131-day limit."""

CASES: dict[str, tuple[str, tuple[str, ...]]] = {
    "manual example (e = 0.005, 71°)": ("betsma_manual", ()),
    "manual example made circular": (
        "betsma_manual",
        ("orbit.apogee_altitude_km=800.0", "orbit.eccentricity=0.0"),
    ),
    "manual example, e = 0.04, 1000 km apogee": (
        "betsma_manual",
        ("orbit.apogee_altitude_km=1000.0", "orbit.eccentricity=0.04"),
    ),
    "Cryosat (720 → 300 km, 92°, J2)": ("cryosat", ()),
    "retrograde 98°, 700 km, drag and J2": (
        "betsma_manual",
        (
            "orbit.apogee_altitude_km=700.0",
            "orbit.eccentricity=0.001",
            "orbit.inclination_deg=98.0",
            "orbit.final_altitude_km=300.0",
            "models.drag=true",
            "models.j2=true",
            "satellite.mass_kg=300.0",
        ),
    ),
    "60°, TEMPEST's case (drag and J2)": ("betsma_manual", TEMPEST),
    "30°, 650 km, e = 0.02, J2": (
        "betsma_manual",
        (
            "orbit.apogee_altitude_km=650.0",
            "orbit.eccentricity=0.02",
            "orbit.inclination_deg=30.0",
            "orbit.final_altitude_km=300.0",
            "models.j2=true",
            "satellite.mass_kg=2000.0",
        ),
    ),
}


def case_mission(name: str, integrator: str, *extra: str) -> Mission:
    """The mission of a comparison case, for ``integrator``."""
    example, overrides = CASES[name]
    return mission_from_toml(
        example_text(example),
        overrides=[*overrides, f'numerics.integrator="{integrator}"', *extra],
    )


@dataclass(frozen=True)
class Comparison:
    """One case run by both integrators."""

    name: str
    dromo_days: float
    averaged_days: float
    dromo_cut: float
    averaged_cut: float
    dromo_delta_i_deg: float
    averaged_delta_i_deg: float
    dromo_reentry_days: float | None = None
    averaged_reentry_days: float | None = None
    """The times to re-entry (the averaged run's last revolutions DROMO's, from its hand-over)."""

    @property
    def time_difference(self) -> float:
        """(averaged − DROMO) / DROMO deorbit time (to the final altitude)."""
        return self.averaged_days / self.dromo_days - 1.0

    @property
    def reentry_difference_days(self) -> float:
        """Averaged − DROMO time to re-entry [days] (NaN when either did not re-enter)."""
        if self.dromo_reentry_days is None or self.averaged_reentry_days is None:
            return float("nan")
        return self.averaged_reentry_days - self.dromo_reentry_days


def compare(name: str, dromo_step: float | None = None) -> Comparison:
    """Run one case with DROMO (Δσ = ``dromo_step``, default the manual's 0.1) and with the
    averaged model."""
    from baretether.mission.deorbit import run_deorbit

    extra = {"dromo": [f"numerics.step={dromo_step}"] if dromo_step else [], "averaged": []}
    runs = {k: run_deorbit(case_mission(name, k, *extra[k])) for k in ("dromo", "averaged")}

    def delta_i(run) -> float:
        incl = run.columns["inclination_deg"]
        return float(incl[-1] - incl[0])

    d, a = runs["dromo"], runs["averaged"]
    return Comparison(
        name,
        d.deorbit_time_days,
        a.deorbit_time_days,
        d.expected_cuts,
        a.expected_cuts,
        delta_i(d),
        delta_i(a),
        d.reentry_time_days,
        a.reentry_time_days,
    )
