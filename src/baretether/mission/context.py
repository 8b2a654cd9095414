"""Everything a propagation kernel needs for one mission, built once from the mission file.

:class:`MissionContext` turns a validated :class:`~baretether.config.Mission` into the inputs of
:func:`baretether.mission.perturbations.evaluate`: the parameter vector and the
:class:`~baretether.mission.perturbations.KernelEnvironment` (the magnetic model's
coefficients, the ionosphere and atmosphere representations with the mission's per-day solar
drivers, the tether circuit and the current kernel's tables, the emitter schedule, the cut-rate
table for the current inclination). The ionosphere and atmosphere cover every date from 1957 to
2130 and are shared by all
missions of a process (cached on disk once, loaded once); only the cut-rate table has a time
window, extended as the mission goes on and rebuilt when the inclination drifts by more than
0.5° (as BETsMA does).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from datetime import timedelta

import numpy as np

from baretether.config import Mission, with_overrides
from baretether.config.sections import Tether
from baretether.constants import ATOMIC_MASS_KG, EARTH_RADIUS_M, SECONDS_PER_DAY
from baretether.environment.atmosphere import AtmosphereModel, build_tables_in_background
from baretether.environment.debris import FluxModel, build_flux_model
from baretether.environment.ionosphere import IonosphereModel
from baretether.environment.magnetic import Dipole, EccentricDipole, igrf_coefficients
from baretether.environment.solar import (
    SolarDrivers,
    constant_drivers,
    drivers_from_record_file,
)
from baretether.environment.time import decimal_year, seconds_since_j2000
from baretether.mission import perturbations as pt
from baretether.mission.rod import attitude_parameters
from baretether.physics.current import (
    Contactor,
    Element,
    Tape,
    TetherCircuit,
    current_tables,
    tether_circuit,
)
from baretether.physics.emission import Coating
from baretether.physics.forces import tether_frontal_area_m2
from baretether.physics.survival import CutRateTable, build_cut_rate_table

NOMINAL_TAPE = Tether(length_km=1.0, width_cm=1.0, thickness_um=50.0)
"""The kernel's tape inputs for a satellite-only mission's natural decay, which never reads them
(no current flows, the tape adds no area and is never cut)."""

NO_RATE_LOG = -690.0
"""ln ṅ_c of the natural decay's table (e^−690 ≈ 1e-300 per metre per year: no tape, no cut)."""
MIN_BARE_LENGTH_M = 1.0
"""A cut piece with less bare tape than this collects nothing (a natural decay)."""
INCLINATION_UPDATE_RAD = math.radians(0.5)
"""BETsMA updates ṅ_c(H, i) each time the inclination changes by 0.5° (manual §0.4.4)."""


def solar_drivers(mission: Mission) -> SolarDrivers:
    """The mission's per-day solar drivers: the record (the shipped file or
    ``models.space_weather_file``; its future as ``solar_forecast`` says) or a constant level,
    × ``solar_flux_scale``."""
    models = mission.models
    if models.uses_record:
        return drivers_from_record_file(
            models.space_weather_file,
            models.solar_flux_scale,
            models.solar_forecast,
            models.future_cycles,
        )
    return constant_drivers(models.solar, models.solar_description)


def flux_model_of(mission: Mission, drivers: SolarDrivers | None = None) -> FluxModel:
    """The mission's debris and meteoroid flux model (models.debris, its table and scale)."""
    drivers = drivers or solar_drivers(mission)
    return build_flux_model(
        mission.models.debris,
        mission.models.debris_table,
        drivers.nasa91_f107_at_year,
        scale=mission.models.debris_flux_scale,
    )


def tether_circuit_of(mission: Mission) -> TetherCircuit:
    """The current kernel's input for the mission's tether, circuit and current model."""
    # a satellite-only mission's natural decay: the kernel's tape inputs are never used (no
    # current flows: duty 0, Lorentz off; no area), a nominal tape fills them
    t, c = mission.tether or NOMINAL_TAPE, mission.circuit
    tape = Tape(t.bare_length_m, t.width_m, t.thickness_m, t.conductor.conductivity_S_m)
    element = Element(
        kind=c.element,
        supply_voltage_V=c.supply_voltage_V or 0.0,
        supply_power_W=c.supply_power_W or 0.0,
        resistance_ohm=c.resistance_ohm or 0.0,
        max_current_A=c.max_current_A if c.max_current_A is not None else math.inf,
    )
    return tether_circuit(
        mission.models.current,
        tape,
        Contactor(t.hollow_cathodes, t.hc_potential_drop_V),
        element,
        insulated_length_m=t.insulated_length_m,
        T_e_K=mission.models.electron_temperature_K,
        anode_radius_m=t.anode_radius_m,
        coating=Coating(**mission.coating.model_dump()),
        ion_collection=mission.models.ion_collection,
        ion_mass_kg=mission.models.ion_mass_amu * ATOMIC_MASS_KG,
        active=mission.circuit.mode == "active",
    )


def emitter_schedule(mission: Mission, averaged: bool = False) -> pt.EmitterSchedule:
    """The emitter's duty cycle and sunlight rule (``averaged`` for orbit-averaged models)."""
    c = mission.circuit
    return pt.EmitterSchedule(
        duty_cycle=float(c.emitter_duty_cycle),
        period_s=float(c.emitter_period_s),
        sunlight_only=bool(c.emitter_sunlight_only),
        averaged=averaged,
        keep_radius_m=EARTH_RADIUS_M + c.keep_altitude_km * 1e3
        if c.keep_altitude_km is not None
        else math.inf,
    )


@dataclass
class MissionContext:
    """The propagation inputs of one mission (mutable: window and cut table can be renewed)."""

    mission: Mission
    params: pt.ForceParameters
    env: pt.KernelEnvironment
    t0: float
    window_end: float
    cut_inclination_rad: float
    flux: FluxModel
    drivers: SolarDrivers
    ionosphere: IonosphereModel
    atmosphere: AtmosphereModel
    _cut: CutRateTable | None = None  # the cut-rate table of the window (extend_window)
    natural: bool = False
    """The satellite without its tether: no current, no tether area (natural decay)."""
    current_off: bool = False
    """The tape flies on without current (``tether.below_final_altitude = 'passive'``, below
    the final altitude: :meth:`begin_descent`)."""

    @classmethod
    def build(
        cls, mission: Mission, window_days: float = 120.0, natural: bool = False
    ) -> MissionContext:
        """The context of ``mission``; ``natural``: of the same satellite without its tether
        (the tether carries no current and adds no area: its natural decay)."""
        m = mission
        # the tape flown (a satellite-only mission: MissionError naming [tether]); none for a
        # natural decay
        t = m.tether if natural else m.tape
        if not natural and (problem := m.tape_mass_problem()) is not None:
            from baretether.errors import MissionError, Problem

            raise MissionError("mission", [Problem("satellite.mass_kg", problem)])
        start = m.start
        t0 = seconds_since_j2000(start)
        tether_area = 0.0 if natural or t is None else tether_frontal_area_m2(t.width_m, t.length_m)
        p = pt.ForceParameters(
            length_m=float(t.length_m) if t is not None else 0.0,
            mass_kg=float(m.satellite.mass_kg),
            drag_area_over_mass=(m.satellite.area_m2 + tether_area) / m.satellite.mass_kg,
            upward=bool(t.deployed_upward(m.orbit.prograde)) if t is not None else True,
            magnetic=pt.MAGNETIC_IGRF if m.models.magnetic == "igrf" else pt.MAGNETIC_DIPOLE,
            igrf_degree=13,
            lorentz=not natural,
            drag=bool(m.models.drag),
            j2=bool(m.models.j2),
            t0=float(t0),
            year0=float(decimal_year(t0)),
            attitude=attitude_parameters(m),
            electron_density_scale=float(m.models.electron_density_scale),
            air_density_scale=float(m.models.air_density_scale),
        )
        drivers = solar_drivers(m)
        flux = flux_model_of(m, drivers)
        # the F2 epochs of the days this mission can fly (built on demand, issue 40 item 3)
        last_day = (start + timedelta(days=m.numerics.max_days + 1.0)).date()
        ionosphere = IonosphereModel.build(drivers, m.models.topside, span=(start.date(), last_day))
        atmosphere = AtmosphereModel.build(drivers) if m.models.drag else AtmosphereModel.empty()
        ctx = cls(
            mission=m,
            params=p,
            env=None,  # type: ignore[arg-type]  # set by extend_window
            t0=t0,
            window_end=t0,
            cut_inclination_rad=m.orbit.inclination_rad,
            flux=flux,
            drivers=drivers,
            ionosphere=ionosphere,
            atmosphere=atmosphere,
            natural=natural,
        )
        if not m.models.drag and ctx.descends_with_drag:
            build_tables_in_background()  # for the descent, while the kernels compile
        ctx.extend_window(t0 + window_days * SECONDS_PER_DAY)
        return ctx

    @property
    def descends_with_drag(self) -> bool:
        """Whether the run goes on below its final altitude to re-entry, where drag is on
        (:meth:`begin_descent`): a falling run whose re-entry is below its final altitude."""
        return not self.stop_rising and self.reentry_radius_m < self.final_radius_m

    # -- pieces ----------------------------------------------------------------------------------

    def _altitude_range_km(self) -> tuple[float, float]:
        o = self.mission.orbit
        lo = max(100.0, 20.0 * math.floor((o.reentry_km - 60.0) / 20.0))
        hi = min(2100.0, 20.0 * math.ceil((o.initial_altitude_km + 80.0) / 20.0))
        return lo, hi

    def extend_window(self, new_end_s: float) -> None:
        """Cover [t0, new_end] with the cut-rate table (the environment covers every date)."""
        self.window_end = max(self.window_end, new_end_s)
        self._cut = self._cut_table(self.cut_inclination_rad)
        self._assemble()

    def _cut_table(self, inclination_rad: float, from_s: float | None = None) -> CutRateTable:
        """ṅ_c on (altitude, year) over the window from ``from_s`` (default the start: a table
        rebuilt for a new inclination needs no past years); a longer window at the same
        inclination computes only the new years."""
        if self.natural and self._cut is None:  # no tape flies from the start: nothing to cut
            return CutRateTable(
                np.array([0.0, 1e7]), np.array([1900.0, 2200.0]), np.full((2, 2), NO_RATE_LOG),
                inclination_rad,
            )  # fmt: skip
        m = self.mission
        lo, hi = self._altitude_range_km()
        first = self.t0 if from_s is None else max(self.t0, from_s)
        years = np.arange(
            math.floor(decimal_year(first)), math.ceil(decimal_year(self.window_end)) + 1.0
        )
        old = self._cut
        if self.natural and old is not None and old.log_rate[0, 0] == NO_RATE_LOG:
            return old  # the natural decay's empty table stays empty
        if old is not None and old.inclination_rad == inclination_rad:
            years = years[years >= old.years[0]]  # a table rebuilt mid-run needs no earlier year
            new_years = years[~np.isin(years, old.years)]
            if new_years.size == 0:
                return old
        else:
            old, new_years = None, years
        new = build_cut_rate_table(
            self.flux,
            inclination_rad,
            m.tape.width_m,
            m.tape.thickness_m,
            np.arange(lo, hi + 1e-9, 10.0) * 1e3,
            new_years,
        )
        if old is None:
            return new
        all_years = np.concatenate([old.years, new.years])
        order = np.argsort(all_years)
        log_rate = np.concatenate([old.log_rate, new.log_rate], axis=1)[:, order]
        return CutRateTable(old.altitudes_m, all_years[order], log_rate, inclination_rad)

    def update_inclination(self, inclination_rad: float, now_s: float | None = None) -> None:
        """Rebuild ṅ_c(H) for a new inclination (BETsMA's 0.5° rule), from the year of
        ``now_s`` [s since J2000] on (default: the start)."""
        self.cut_inclination_rad = inclination_rad
        self._cut = self._cut_table(inclination_rad, now_s)
        self._assemble()

    def _assemble(self) -> None:
        m = self.mission
        epochs, g, h = igrf_coefficients()
        if m.models.magnetic == "eccentric-dipole":
            b0, u_m, offset = EccentricDipole(m.start).parameters()
        else:
            b0, u_m, offset = Dipole(m.start).b_eq, np.array([0.0, 0.0, -1.0]), np.zeros(3)
        cut = self._cut
        assert cut is not None, "the cut-rate table is built with the window"
        self.env = pt.KernelEnvironment(
            mag_epochs=epochs,
            mag_g=g,
            mag_h=h,
            dip_um=u_m,
            dip_offset=np.append(offset, b0),
            ion=self.ionosphere.kernel,
            atm=self.atmosphere.kernel,
            circuit=tether_circuit_of(m),
            current_tables=current_tables(),
            # natural decay or a passive tape: the emitter never on, so no current flows
            schedule=emitter_schedule(m)._replace(duty_cycle=0.0)
            if self.natural or self.current_off
            else emitter_schedule(m),
            cut_alts=cut.altitudes_m,
            cut_years=cut.years,
            cut_log=cut.log_rate,
        )

    @property
    def collecting(self) -> bool:
        """The tether can carry current (False for the natural decay and once a cut left no
        bare tape)."""
        return not self.natural

    def cut_tether(self, kept_length_m: float) -> None:
        """The tape is cut ``kept_length_m`` from the satellite: the piece between the cut and
        the far end (the inert segment and a far hollow cathode with it) is gone. The kept
        piece keeps collecting, its contactor being the satellite's (the insulated part, at the
        satellite end, stays whole up to its length); a piece no longer than the insulated
        part collects nothing and the run becomes the satellite's natural decay with the piece's
        drag area. The cut-rate table (per metre, of the tape's width and thickness) stays; the
        satellite mass M_S (the dynamics' mass, the tape's excluded) does not change."""
        m = self.mission
        t = m.tape
        kept_length_m = max(float(kept_length_m), 0.0)
        if kept_length_m > t.insulated_length_m + MIN_BARE_LENGTH_M:
            changes = [f"tether.length_km={kept_length_m / 1e3!r}"]
            if t.hollow_cathodes == 2:
                changes.append("tether.hollow_cathodes=1")  # the far one went with the piece
            self.mission = with_overrides(m, changes, source="the cut tape")
        else:
            self.natural = True
        area = tether_frontal_area_m2(t.width_m, kept_length_m)
        self.params = self.params._replace(
            length_m=kept_length_m,
            drag_area_over_mass=(m.satellite.area_m2 + area) / m.satellite.mass_kg,
            lorentz=not (self.natural or self.current_off),
        )
        self._assemble()

    def begin_descent(self) -> list[str]:
        """The run passed the final altitude and goes on to re-entry: the tape's current goes
        off if the mission says so (``tether.below_final_altitude = 'passive'``), and drag is
        on whatever ``models.drag`` says (below the tape's target, drag is what brings the
        satellite down: without it a run would never re-enter). Returns the notes to show."""
        notes = []
        m = self.mission
        if not self.natural and m.tape.below_final_altitude == "passive":
            self.current_off = True
            self.params = self.params._replace(lorentz=False)
            notes.append("below the final altitude the tape carries no current (passive)")
        if not self.params.drag:
            self.atmosphere = AtmosphereModel.build(self.drivers)
            self.params = self.params._replace(drag=True)
            notes.append(
                "air drag is on below the final altitude (models.drag = false held only down "
                "to it): the descent to re-entry is drag's"
            )
        self._assemble()
        return notes

    def lose_emitter(self, t: float) -> str:
        """A hollow cathode fails at t [s since J2000] (a compliance sample's drawn failure):
        with two, the tape goes on with one; with the last one gone (or a floating LWT tape,
        whose coating is its emitter and does not fail this way: nothing happens) no current
        flows from then on. Returns the note to show."""
        day = (t - self.t0) / SECONDS_PER_DAY
        if self.natural or self.current_off or self.mission.tape.hollow_cathodes == 0:
            return f"an emitter failure drawn for day {day:.1f} changed nothing (none working)"
        if self.mission.tape.hollow_cathodes == 2:
            self.mission = with_overrides(
                self.mission, ["tether.hollow_cathodes=1"], source="a failed cathode"
            )
            self._assemble()
            return f"a hollow cathode failed on day {day:.1f}: the tape goes on with the other"
        self.current_off = True
        self.params = self.params._replace(lorentz=False)
        self._assemble()
        return f"the hollow cathode failed on day {day:.1f}: no current from then on"

    # -- conveniences ----------------------------------------------------------------------------

    def initial_state(self) -> tuple[np.ndarray, np.ndarray]:
        """GEI (r, v) of the mission's initial orbit."""
        from baretether.environment.time import elements_to_state

        o = self.mission.orbit
        return elements_to_state(
            o.semi_major_axis_m,
            o.e,
            o.inclination_rad,
            math.radians(o.raan_deg),
            math.radians(o.arg_perigee_deg),
            math.radians(o.true_anomaly_deg),
        )

    @property
    def final_radius_m(self) -> float:
        return EARTH_RADIUS_M + self.mission.orbit.final_altitude_m

    @property
    def reentry_radius_m(self) -> float:
        """Every falling run's end: the re-entry (perigee) radius."""
        return EARTH_RADIUS_M + self.mission.orbit.reentry_km * 1e3

    @property
    def stop_rising(self) -> bool:
        """A reboost: the run stops when the semi-major axis rises to :attr:`stop_radius_m`."""
        return self.mission.orbit.target_altitude_km is not None

    @property
    def stop_radius_m(self) -> float:
        """The DROMO kernel's stop: the final radius (falling), or the target's semi-major axis
        for a reboost (:attr:`stop_rising`)."""
        target = self.mission.orbit.target_altitude_km
        if target is not None:
            return EARTH_RADIUS_M + target * 1e3
        return self.final_radius_m
