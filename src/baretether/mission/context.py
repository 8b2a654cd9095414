"""Everything a propagation kernel needs for one mission, built once from the mission file.

:class:`MissionContext` turns a validated :class:`~baretether.config.Mission` into the plain
arrays of :func:`baretether.mission.perturbations.evaluate`: the parameter vector, the magnetic
model's coefficients, the ionosphere grid and atmosphere table over a time window, the OML table,
the cut-rate table for the current inclination and the beyond-OML G table. The window can be
extended and the cut-rate table rebuilt (when the inclination drifts by more than 0.5°, as
BETsMA does) without touching the rest.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from datetime import timedelta

import numpy as np

from baretether.config import Mission
from baretether.constants import EARTH_RADIUS_M, SECONDS_PER_DAY
from baretether.environment.atmosphere import AtmosphereTable
from baretether.environment.debris import FluxModel, build_flux_model
from baretether.environment.ionosphere import IonosphereGrid
from baretether.environment.magnetic import Dipole, EccentricDipole, igrf_coefficients
from baretether.environment.solar import SolarActivity, read_space_weather_csv
from baretether.environment.time import decimal_year, seconds_since_j2000
from baretether.mission import perturbations as pt
from baretether.physics.current import Tape
from baretether.physics.forces import tether_frontal_area_m2
from baretether.physics.laframboise import oml_reduction_factor
from baretether.physics.oml_table import oml_table
from baretether.physics.survival import CutRateTable, build_cut_rate_table

CURRENT_CODES = {
    "short-circuit": pt.CURRENT_SHORT,
    "oml": pt.CURRENT_OML,
    "beyond-oml": pt.CURRENT_BEYOND,
    "insulated": pt.CURRENT_INSULATED,
}
INCLINATION_UPDATE_RAD = math.radians(0.5)
"""BETsMA updates ṅ_c(H, i) each time the inclination changes by 0.5° (manual §0.4.4)."""


def _solar_source(mission: Mission):
    """A function day → SolarActivity (constant level, explicit values, or a file)."""
    models = mission.models
    if models.space_weather_file:
        sw = read_space_weather_csv(models.space_weather_file)
        k = models.solar_flux_scale

        def scaled(day):
            level = sw.at(day)
            return SolarActivity(f107=k * level.f107, f107a=k * level.f107a, ap=level.ap)

        return scaled
    level = models.solar
    return lambda _day: level


@dataclass
class MissionContext:
    """The propagation inputs of one mission (mutable: window and cut table can be renewed)."""

    mission: Mission
    params: np.ndarray
    env: tuple
    t0: float
    window_end: float
    cut_inclination_rad: float
    flux: FluxModel
    ionosphere: IonosphereGrid
    atmosphere: AtmosphereTable | None

    @classmethod
    def build(cls, mission: Mission, window_days: float = 120.0) -> MissionContext:
        m = mission
        start = m.epoch.start
        t0 = seconds_since_j2000(start)
        tape = Tape(
            m.tether.length_m,
            m.tether.width_m,
            m.tether.thickness_m,
            m.tether.conductor.conductivity_S_m,
        )
        p = np.zeros(pt.N_PARAMS)
        p[pt.P_LENGTH] = tape.length_m
        p[pt.P_H_EFF] = tape.h_eff_m
        p[pt.P_AREA] = tape.area_m2
        p[pt.P_SIGMA] = tape.conductivity_S_m
        p[pt.P_HC_DROP] = m.tether.hc_potential_drop_V
        p[pt.P_N_HC] = m.tether.hollow_cathodes
        p[pt.P_MASS] = m.satellite.mass_kg
        p[pt.P_DRAG_AREA_OVER_MASS] = (
            m.satellite.area_m2 + tether_frontal_area_m2(tape.width_m, tape.length_m)
        ) / m.satellite.mass_kg
        p[pt.P_UPWARD] = 1.0 if m.orbit.prograde else 0.0
        p[pt.P_MAGNETIC] = pt.MAGNETIC_IGRF if m.models.magnetic == "igrf" else pt.MAGNETIC_DIPOLE
        p[pt.P_CURRENT] = CURRENT_CODES[m.models.current]
        p[pt.P_DRAG] = 1.0 if m.models.drag else 0.0
        p[pt.P_J2] = 1.0 if m.models.j2 else 0.0
        p[pt.P_TE] = m.models.electron_temperature_K
        p[pt.P_ANODE_RADIUS] = m.tether.anode_radius_m
        p[pt.P_WIDTH] = tape.width_m
        p[pt.P_T0] = t0
        p[pt.P_YEAR0] = decimal_year(t0)
        p[pt.P_NMAX] = 13
        p[pt.P_LORENTZ] = 1.0
        solar = _solar_source(m)
        mean_level: SolarActivity = solar(start.date())
        flux = build_flux_model(
            m.models.debris,
            m.models.debris_table,
            mean_level.f107a,
            scale=m.models.debris_flux_scale,
        )
        ctx = cls(
            mission=m,
            params=p,
            env=(),
            t0=t0,
            window_end=t0,
            cut_inclination_rad=m.orbit.inclination_rad,
            flux=flux,
            ionosphere=None,
            atmosphere=None,
        )  # type: ignore[arg-type]
        ctx._solar = solar  # type: ignore[attr-defined]
        ctx.extend_window(t0 + window_days * SECONDS_PER_DAY)
        return ctx

    # -- pieces ----------------------------------------------------------------------------------

    def _altitude_range_km(self) -> tuple[float, float]:
        o = self.mission.orbit
        lo = max(100.0, 20.0 * math.floor((o.final_altitude_km - 60.0) / 20.0))
        hi = min(2100.0, 20.0 * math.ceil((o.initial_altitude_km + 80.0) / 20.0))
        return lo, hi

    def extend_window(self, new_end_s: float) -> None:
        """Environment grids (ionosphere, atmosphere, cut rate) covering [t0, new_end]."""
        m = self.mission
        start = m.epoch.start
        end = start + timedelta(seconds=new_end_s - self.t0)
        solar = self._solar  # type: ignore[attr-defined]
        lo, hi = self._altitude_range_km()
        self.ionosphere = IonosphereGrid.build(
            start,
            end,
            lambda d: solar(d).f107,
            topside=m.models.topside,
            alt_min_km=lo,
            alt_max_km=hi,
        )
        level = solar(start.date())
        if m.models.drag:
            self.atmosphere = AtmosphereTable.build(
                start, level.f107, level.f107a, level.ap, end, solar_at=solar
            )
        self.window_end = self.t0 + (len(self.ionosphere.values) - 1) * self.ionosphere.dt_date
        self.window_end = max(self.window_end, new_end_s)
        self._cut = self._cut_table(self.cut_inclination_rad)
        self._assemble()

    def _cut_table(self, inclination_rad: float) -> CutRateTable:
        m = self.mission
        lo, hi = self._altitude_range_km()
        years = np.arange(
            math.floor(decimal_year(self.t0)), math.ceil(decimal_year(self.window_end)) + 1.0
        )
        return build_cut_rate_table(
            self.flux,
            inclination_rad,
            m.tether.width_m,
            m.tether.thickness_m,
            np.arange(lo, hi + 1e-9, 10.0) * 1e3,
            years,
        )

    def update_inclination(self, inclination_rad: float) -> None:
        """Rebuild ṅ_c(H) for a new inclination (BETsMA's 0.5° rule)."""
        self.cut_inclination_rad = inclination_rad
        self._cut = self._cut_table(inclination_rad)
        self._assemble()

    def _assemble(self) -> None:
        m = self.mission
        epochs, g, h = igrf_coefficients()
        if m.models.magnetic == "eccentric-dipole":
            b0, u_m, offset = EccentricDipole(m.epoch.start).parameters()
        else:
            b0, u_m, offset = Dipole(m.epoch.start).b_eq, np.array([0.0, 0.0, -1.0]), np.zeros(3)
        dip_offset = np.append(offset, b0)
        iono = self.ionosphere
        iono_f = np.array(iono.kernel_args()[1:], dtype=float)
        if self.atmosphere is not None:
            atm_values = self.atmosphere.values
            atm_f = np.array(self.atmosphere.kernel_args()[1:], dtype=float)
        else:
            atm_values = np.zeros((1, 1, 2, 2, 1), dtype=np.float32)
            atm_f = np.array([self.t0, 1.0, 0.0, 1.0, -math.pi / 2, math.pi, 0.0, 2 * math.pi])
        table = oml_table()
        oml_f = np.array([table.x0, table.dx, table.z0, table.dz])
        radius = np.linspace(0.0, 100.0, 2001)
        g_values = np.array([oml_reduction_factor(x) for x in radius])
        cut = self._cut
        self.env = (
            epochs,
            g,
            h,
            u_m,
            dip_offset,
            iono.values,
            iono_f,
            atm_values,
            atm_f,
            table.anodic,
            table.root,
            oml_f,
            cut.altitudes_m,
            cut.years,
            cut.log_rate,
            radius,
            g_values,
        )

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

    def with_params(self, **changes: float) -> MissionContext:
        """A copy whose parameter vector has some entries changed (P_* names without 'P_')."""
        p = self.params.copy()
        for name, value in changes.items():
            p[getattr(pt, f"P_{name.upper()}")] = value
        return replace(self, params=p)

    @property
    def final_radius_m(self) -> float:
        return EARTH_RADIUS_M + self.mission.orbit.final_altitude_m
