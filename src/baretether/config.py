"""The mission file: schema (pydantic v2), TOML in and out, ``--set`` overrides, validation.

A mission file is TOML with the sections ``[satellite]``, ``[tether]``, ``[orbit]``, ``[epoch]``,
``[models]``, ``[numerics]``, ``[other_systems]`` and ``[optimization]``; together they hold every
input of BETsMA's optimization and deorbiting modules (manual §0.6.2). Keys carry their unit in
their name (``length_km``, ``hc_potential_drop_V``); inside the code everything is SI, through the
``*_m``/``*_s`` properties of the sections.

Every field has a range; unknown keys are errors (a typo must not be silently ignored). All user
errors come out as one :class:`~baretether.errors.MissionError`.
"""

from __future__ import annotations

import difflib
import math
import tomllib
from collections.abc import Iterable, Mapping
from datetime import UTC, date, datetime, time
from pathlib import Path
from typing import Any, Literal

import tomli_w
from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    ValidationError,
    ValidationInfo,
    field_validator,
    model_validator,
)

from baretether.constants import EARTH_RADIUS_M, SATELLITE_AREA_TO_MASS_M2_KG
from baretether.environment.solar_levels import (
    SOLAR_LEVELS,
    SolarActivity,
    SpaceWeatherError,
    record_span,
)
from baretether.errors import MissionError, Problem
from baretether.materials import (
    CONDUCTIVE_MATERIALS,
    KAPTON_DENSITY_KG_M3,
    PEEK_DENSITY_KG_M3,
    ConductiveMaterial,
)
from baretether.physics.plasma import (
    DEFAULT_ANODE_RADIUS_M,
    DEFAULT_ELECTRON_TEMPERATURE_K,
    DEFAULT_ION_TEMPERATURE_K,
)

EPOCH_MIN = datetime(1900, 1, 1, tzinfo=UTC)
EPOCH_MAX = datetime(2030, 1, 1, tzinfo=UTC)
"""Mission start range: the span of the IGRF-14 coefficients (1900–2030) that ``ppigrf`` ships."""

ALTITUDE_MIN_KM = 100.0
ALTITUDE_MAX_KM = 2000.0
"""Altitude range: NASA-91 and the IRI topside are defined up to 2000 km."""

DEBRIS_MODELS = (
    "nasa91",
    "power-law",
    "table",
    "meteoroids",
    "nasa91+meteoroids",
    "power-law+meteoroids",
    "table+meteoroids",
)
"""Flux models by name: a debris model, meteoroids alone, or a debris model plus meteoroids."""

DEFAULT_STEP = {"dromo": 0.4, "averaged": 5 * 86400.0, "circular": 5 * 86400.0}
"""Default integration step. DROMO: Δσ = 0.4 rad (16 RK4 steps an orbit). The manual's 0.1
(§0.8.2) costs 4× more for nothing a mission sees: against Δσ = 0.0125 on five cases (circular,
e = 0.04, drag to 300 km, an emitter switching at every shadow crossing) the deorbit time moved
≤ 2e-5 and N_c ≤ 3e-4 (docs/validation.md, issue 19). The averaged model (and its e = 0 case,
BETsMA's circular model): the longest step, 5 days (its error control chooses shorter ones
where the state's rates need them)."""
STEP_RANGE = {"dromo": (1e-4, 1.0), "averaged": (60.0, 30 * 86400.0)}
STEP_RANGE["circular"] = STEP_RANGE["averaged"]
INTEGRATOR_DEFAULTS = ("step", "save_every")
"""Numerics whose defaults depend on the integrator: a resolved mission writes them only when
set, so that it reloads, and switches integrator with one override, without a stale step."""
DEFAULT_SAVE_EVERY = {"dromo": 1, "averaged": 1, "circular": 1}
"""Rows saved: every DROMO step (16 an orbit at Δσ = 0.4), every averaged step."""


def _field(default: Any = ..., *, unit: str = "", doc: str = "", **constraints: Any) -> Any:
    """A schema field with its unit (shown by ``baretether validate``) and its documentation."""
    return Field(default, description=doc, json_schema_extra={"unit": unit}, **constraints)


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False)


class Satellite(_Section):
    """The host satellite."""

    mass_kg: float = _field(unit="kg", doc="Satellite mass M_S", gt=0, le=1e5)
    frontal_area_m2: float | None = _field(
        None,
        unit="m²",
        doc="Satellite frontal area for air drag; default A/M = 0.01 m²/kg (manual eq. 12)",
        gt=0,
        le=1e4,
    )

    @property
    def area_m2(self) -> float:
        """Frontal area [m²], the given one or the manual's A/M = 0.01 m²/kg default."""
        if self.frontal_area_m2 is not None:
            return self.frontal_area_m2
        return SATELLITE_AREA_TO_MASS_M2_KG * self.mass_kg


class Tether(_Section):
    """The conductive bare tape, its contactor and the inert segment (manual §0.3, Fig. 1)."""

    length_km: float = _field(unit="km", doc="Conductive length L", gt=0, le=100)
    width_cm: float = _field(unit="cm", doc="Tape width w", gt=0, le=100)
    thickness_um: float = _field(unit="µm", doc="Tape thickness h", gt=0, le=1e4)
    material: str = _field(
        "aluminium",
        doc="Conductor: a built-in name ('aluminium') or 'custom' with density and conductivity",
    )
    density_kg_m3: float | None = _field(
        None, unit="kg/m³", doc="Conductor density (material = 'custom' only)", gt=0, le=3e4
    )
    conductivity_S_m: float | None = _field(
        None, unit="S/m", doc="Conductor conductivity (material = 'custom' only)", gt=0, le=1e9
    )
    hollow_cathodes: Literal[0, 1, 2] = _field(
        1,
        doc="Hollow cathodes: 1 (current one way only), 2 (one at each end, either way) or 0 "
        "(a floating low-work-function tether, current = 'lwt')",
    )
    hc_potential_drop_V: float = _field(
        20.0, unit="V", doc="Hollow-cathode potential drop |ΔV_HC| (manual §0.8.1)", ge=0, le=1e4
    )
    inert_length_ratio: float = _field(
        0.2,
        doc="Inert (non-conductive) length over conductive length L_i/L (manual §0.8.2)",
        ge=0,
        le=100,
    )
    inert_density_kg_m3: float = _field(
        PEEK_DENSITY_KG_M3,
        unit="kg/m³",
        doc="Inert tether density (PEEK, manual §0.8.2)",
        gt=0,
        le=3e4,
    )
    inert_width_cm: float | None = _field(
        None, unit="cm", doc="Inert tape width; default: the conductive width", gt=0, le=100
    )
    inert_thickness_um: float | None = _field(
        None, unit="µm", doc="Inert tape thickness; default: the conductive thickness", gt=0, le=1e4
    )
    insulated_length_km: float = _field(
        0.0,
        unit="km",
        doc="Insulated part of the conductive length, at the satellite end: EMF and ohmic drop, "
        "no collection (physics-notes §8)",
        ge=0,
        le=100,
    )
    insulation_thickness_um: float = _field(
        25.0, unit="µm", doc="Insulating film on each face of the insulated part", gt=0, le=1e3
    )
    insulation_density_kg_m3: float = _field(
        KAPTON_DENSITY_KG_M3,
        unit="kg/m³",
        doc="Insulating film density (default: Kapton HN, DuPont datasheet)",
        gt=0,
        le=3e4,
    )
    deployment: Literal["auto", "up", "down"] = _field(
        "auto",
        doc="Direction of the tether from the satellite: 'auto' = up for prograde, down for "
        "retrograde orbits (manual Fig. 1); the other way round for a thrusting tether",
    )
    anode_radius_m: float = _field(
        DEFAULT_ANODE_RADIUS_M,
        unit="m",
        doc="Spherical anode radius for current = 'insulated' (default: TSS-1R's 0.8 m)",
        gt=0,
        le=100,
    )

    @field_validator("material")
    @classmethod
    def _known_material(cls, value: str) -> str:
        allowed = [*CONDUCTIVE_MATERIALS, "custom"]
        if value not in allowed:
            raise ValueError(f"must be one of {', '.join(map(repr, allowed))}")
        return value

    @model_validator(mode="after")
    def _check(self) -> Tether:
        custom = {"density_kg_m3": self.density_kg_m3, "conductivity_S_m": self.conductivity_S_m}
        if self.material == "custom":
            missing = [k for k, v in custom.items() if v is None]
            if missing:
                raise ValueError(f"material = 'custom' needs {' and '.join(missing)}")
        else:
            given = [k for k, v in custom.items() if v is not None]
            if given:
                raise ValueError(
                    f"{' and '.join(given)} may be given only with material = 'custom' "
                    f"(material {self.material!r} has its own)"
                )
        if self.thickness_um * 1e-6 > self.width_cm * 1e-2:
            raise ValueError(
                f"thickness_um = {self.thickness_um} µm is larger than width_cm = "
                f"{self.width_cm} cm: a tape is thinner than it is wide"
            )
        if self.inert_thickness_m > self.inert_width_m:
            raise ValueError("the inert tape is thicker than it is wide")
        if self.insulated_length_km >= self.length_km:
            raise ValueError(
                f"insulated_length_km = {self.insulated_length_km} km must be less than "
                f"length_km = {self.length_km} km (some of the tape must be bare)"
            )
        return self

    @property
    def length_m(self) -> float:
        return self.length_km * 1e3

    @property
    def width_m(self) -> float:
        return self.width_cm * 1e-2

    @property
    def thickness_m(self) -> float:
        return self.thickness_um * 1e-6

    def deployed_upward(self, prograde: bool) -> bool:
        """Whether the tether points up from the satellite (u_t = +r̂)."""
        return prograde if self.deployment == "auto" else self.deployment == "up"

    @property
    def insulated_length_m(self) -> float:
        return self.insulated_length_km * 1e3

    @property
    def bare_length_m(self) -> float:
        """The collecting part of the conductive length."""
        return self.length_m - self.insulated_length_m

    @property
    def insulation_mass_kg(self) -> float:
        """The insulating film on both faces of the insulated part (edges neglected)."""
        film = 2.0 * self.insulation_thickness_um * 1e-6 * self.width_m
        return self.insulation_density_kg_m3 * film * self.insulated_length_m

    @property
    def inert_length_m(self) -> float:
        return self.inert_length_ratio * self.length_m

    @property
    def inert_width_m(self) -> float:
        return (self.inert_width_cm if self.inert_width_cm is not None else self.width_cm) * 1e-2

    @property
    def inert_thickness_m(self) -> float:
        um = self.inert_thickness_um if self.inert_thickness_um is not None else self.thickness_um
        return um * 1e-6

    @property
    def conductor(self) -> ConductiveMaterial:
        """The conductor's density and conductivity, built-in or custom."""
        if self.material == "custom":
            assert self.density_kg_m3 is not None and self.conductivity_S_m is not None
            return ConductiveMaterial("custom", self.density_kg_m3, self.conductivity_S_m)
        return CONDUCTIVE_MATERIALS[self.material]

    @property
    def conductive_mass_kg(self) -> float:
        """Mass of the conductive tape m_c = ρ L w h."""
        return self.conductor.density_kg_m3 * self.length_m * self.width_m * self.thickness_m


_ANGLE = {"unit": "deg", "ge": 0.0, "lt": 360.0}


ORBIT_ELEMENT_FIELDS = (
    "altitude_km",
    "apogee_altitude_km",
    "eccentricity",
    "inclination_deg",
    "raan_deg",
    "arg_perigee_deg",
    "true_anomaly_deg",
)
"""The initial elements, given or derived from a TLE or a state vector."""


class Orbit(_Section):
    """Initial orbit: circular (``altitude_km``) or elliptical (``apogee_altitude_km`` and
    ``eccentricity``), and the final altitude that ends the deorbit."""

    altitude_km: float | None = _field(
        None,
        unit="km",
        doc="Initial altitude of a circular orbit",
        ge=ALTITUDE_MIN_KM,
        le=ALTITUDE_MAX_KM,
    )
    apogee_altitude_km: float | None = _field(
        None,
        unit="km",
        doc="Initial apogee altitude r_a − R_E of an elliptical orbit",
        ge=ALTITUDE_MIN_KM,
        le=ALTITUDE_MAX_KM,
    )
    eccentricity: float | None = _field(
        None, doc="Initial eccentricity (with apogee_altitude_km)", ge=0.0, lt=1.0
    )
    final_altitude_km: float = _field(
        350.0,
        unit="km",
        doc="Final (perigee) altitude ending the deorbit (manual §0.6.2.2)",
        ge=ALTITUDE_MIN_KM,
        le=ALTITUDE_MAX_KM,
    )
    target_altitude_km: float | None = _field(
        None,
        unit="km",
        doc="Reboost target (circuit.mode = 'active'): the run stops when the mean altitude "
        "a − R_E reaches it",
        ge=ALTITUDE_MIN_KM,
        le=ALTITUDE_MAX_KM,
    )
    inclination_deg: float | None = _field(None, unit="deg", doc="Inclination i", ge=0.0, le=180.0)
    raan_deg: float = _field(0.0, doc="Right ascension of the ascending node Ω", **_ANGLE)
    arg_perigee_deg: float = _field(0.0, doc="Argument of perigee ω", **_ANGLE)
    true_anomaly_deg: float = _field(0.0, doc="True anomaly ν", **_ANGLE)
    tle: list[str] | None = _field(
        None,
        doc="A two-line element set (two lines, or three with a name): the orbit is SGP4's "
        "state at the epoch (which defaults to the TLE's)",
    )
    tle_file: str | None = _field(
        None, doc="A NORAD catalogue file holding the satellite's TLE (with norad_id if several)"
    )
    norad_id: int | None = _field(None, doc="Catalogue number of the TLE in tle_file", ge=1)
    position_km: list[float] | None = _field(
        None, unit="km", doc="Initial position (with velocity_km_s, state_frame and epoch.start)"
    )
    velocity_km_s: list[float] | None = _field(None, unit="km/s", doc="Initial velocity")
    state_frame: Literal["gei", "teme", "ecef"] = _field(
        "gei",
        doc="Frame of position_km/velocity_km_s: 'gei' or 'teme' (the same here: the inertial "
        "frame turned to Earth-fixed by GMST, see baretether.tle), or 'ecef' (Earth-fixed)",
    )

    @property
    def start_source(self) -> str | None:
        """'tle', 'tle_file' or 'state' when the orbit comes from one (None: from elements)."""
        if self.tle is not None:
            return "tle"
        if self.tle_file is not None:
            return "tle_file"
        if self.position_km is not None or self.velocity_km_s is not None:
            return "state"
        return None

    @model_validator(mode="after")
    def _check(self) -> Orbit:
        sources = [
            name
            for name, given in (
                ("tle", self.tle is not None),
                ("tle_file", self.tle_file is not None),
                ("position_km/velocity_km_s", self.start_source == "state"),
            )
            if given
        ]
        if len(sources) > 1:
            raise ValueError(f"give one start of the orbit, not {' and '.join(sources)}")
        if sources:
            # given and not the default (a form or a resolved file fills Ω, ω, ν with 0)
            elements = [
                name
                for name in ORBIT_ELEMENT_FIELDS
                if name in self.model_fields_set
                and getattr(self, name) != type(self).model_fields[name].default
            ]
            if elements:
                raise ValueError(
                    f"orbit.{sources[0]} gives the orbit: leave out {', '.join(elements)}"
                )
            if self.norad_id is not None and self.tle_file is None:
                raise ValueError("norad_id goes with tle_file")
            if self.start_source == "state":
                for name in ("position_km", "velocity_km_s"):
                    value = getattr(self, name)
                    if value is None or len(value) != 3:
                        raise ValueError(f"{name} must be a list of 3 numbers (x, y, z)")
            return self  # the elements are derived with the epoch (Mission._resolve_orbit)
        if self.inclination_deg is None:
            raise ValueError(
                "inclination_deg is missing (or give the orbit by tle, tle_file or "
                "position_km/velocity_km_s)"
            )
        return self.check_elements()

    def check_elements(self) -> Orbit:
        """The checks of the initial elements and the final altitude against them."""
        if (self.altitude_km is None) == (self.apogee_altitude_km is None):
            raise ValueError(
                "give exactly one of altitude_km (circular orbit) or apogee_altitude_km "
                "(with eccentricity)"
            )
        if self.altitude_km is not None and self.eccentricity not in (None, 0.0):
            raise ValueError(
                f"eccentricity = {self.eccentricity} goes with apogee_altitude_km; an orbit given "
                "by altitude_km is circular"
            )
        if self.apogee_altitude_km is not None and self.eccentricity is None:
            raise ValueError("apogee_altitude_km needs eccentricity")
        if self.final_altitude_km >= self.initial_altitude_km:
            raise ValueError(
                f"final_altitude_km = {self.final_altitude_km} km must be below the initial "
                f"altitude {self.initial_altitude_km} km"
            )
        if self.perigee_altitude_km <= self.final_altitude_km:
            raise ValueError(
                f"the initial perigee altitude {self.perigee_altitude_km:.1f} km (from "
                f"eccentricity = {self.eccentricity}) must be above final_altitude_km = "
                f"{self.final_altitude_km} km"
            )
        return self

    @property
    def e(self) -> float:
        """Initial eccentricity (0 for a circular orbit)."""
        return self.eccentricity or 0.0

    def set_elements(self, r_m: Any, v_m_s: Any) -> None:
        """Fill the elements from a GEI state (a TLE's or a state vector's, at the epoch),
        without counting them as given (the resolved mission keeps the source instead)."""
        from baretether.environment.time import state_to_elements

        a, e, i, raan, argp, nu = state_to_elements(r_m, v_m_s)
        if not (0.0 <= e < 1.0 and a > 0.0):
            raise ValueError(f"the orbit's initial state is not a bound orbit (e = {e:.3f})")
        apogee_km = (a * (1.0 + e) - EARTH_RADIUS_M) / 1e3
        if not ALTITUDE_MIN_KM <= apogee_km <= ALTITUDE_MAX_KM:
            raise ValueError(
                f"the initial apogee altitude {apogee_km:.1f} km is outside "
                f"{ALTITUDE_MIN_KM:g}–{ALTITUDE_MAX_KM:g} km"
            )
        values = {
            "apogee_altitude_km": apogee_km,
            "eccentricity": e,
            "inclination_deg": math.degrees(i),
            "raan_deg": math.degrees(raan) % 360.0,
            "arg_perigee_deg": math.degrees(argp) % 360.0,
            "true_anomaly_deg": math.degrees(nu) % 360.0,
        }
        self.__dict__.update(values)
        self.check_elements()

    @property
    def initial_altitude_km(self) -> float:
        """Initial (apogee) altitude [km]."""
        value = self.altitude_km if self.altitude_km is not None else self.apogee_altitude_km
        assert value is not None
        return value

    @property
    def semi_major_axis_m(self) -> float:
        """a = r_a / (1 + e) (manual §0.6.2.2)."""
        return (EARTH_RADIUS_M + self.initial_altitude_km * 1e3) / (1.0 + self.e)

    @property
    def perigee_altitude_km(self) -> float:
        return (self.semi_major_axis_m * (1.0 - self.e) - EARTH_RADIUS_M) / 1e3

    @property
    def final_altitude_m(self) -> float:
        return self.final_altitude_km * 1e3

    @property
    def inclination_rad(self) -> float:
        return math.radians(self.inclination_deg)

    @property
    def prograde(self) -> bool:
        """Prograde (i < 90°): tether deployed upward; retrograde: downward (manual Fig. 1)."""
        return self.inclination_deg < 90.0


class Epoch(_Section):
    """Start of the mission."""

    start: datetime | None = _field(
        None,
        unit="UTC",
        doc="Start of the deorbit, ISO 8601 (UTC unless an offset is given); with orbit.tle, "
        "the TLE's epoch by default",
    )

    @field_validator("start", mode="before")
    @classmethod
    def _parse(cls, value: Any) -> datetime:
        if isinstance(value, str):
            try:
                value = datetime.fromisoformat(value.strip().replace("z", "Z"))
            except ValueError:
                raise ValueError(
                    "must be an ISO 8601 date-time such as 2013-01-01T00:00:00Z"
                ) from None
        if isinstance(value, date) and not isinstance(value, datetime):
            value = datetime.combine(value, time(0, 0))
        if not isinstance(value, datetime):
            raise ValueError("must be an ISO 8601 date-time such as 2013-01-01T00:00:00Z")
        try:
            value = value.replace(tzinfo=UTC) if value.tzinfo is None else value.astimezone(UTC)
        except (OverflowError, ValueError):
            raise ValueError("is outside the representable date range") from None
        if not EPOCH_MIN <= value < EPOCH_MAX:
            raise ValueError(
                f"{value:%Y-%m-%dT%H:%M:%SZ} is outside the span of the IGRF-14 coefficients: "
                f"must be from {EPOCH_MIN:%Y-%m-%d} to before {EPOCH_MAX:%Y-%m-%d}"
            )
        return value


class Circuit(_Section):
    """The element between the tether and its emitter, and when the emitter runs (BETsMA v2.0;
    physics-notes §8)."""

    element: Literal["none", "power-supply", "resistor"] = _field(
        "none", doc="A power supply (more current) or a resistor (power for the satellite)"
    )
    mode: Literal["passive", "active"] = _field(
        "passive",
        doc="'passive': the element aids or loads the motional EMF (drag); 'active': the "
        "power supply drives the current against it (thrust, reboost)",
    )
    supply_voltage_V: float | None = _field(
        None, unit="V", doc="Supply voltage V_ps (element = 'power-supply')", gt=0, le=1e4
    )
    supply_power_W: float | None = _field(
        None,
        unit="W",
        doc="Supply power P_ps, instead of a voltage (V_ps = P_ps/I_C)",
        gt=0,
        le=1e5,
    )
    resistance_ohm: float | None = _field(
        None, unit="Ω", doc="Load resistance R (element = 'resistor')", gt=0, le=1e7
    )
    max_current_A: float | None = _field(
        None,
        unit="A",
        doc="A variable resistor keeps the emitter current I_C at most this",
        gt=0,
        le=1e3,
    )
    emitter_duty_cycle: float = _field(
        1.0, doc="Fraction of each emitter period with the emitter on", gt=0, le=1
    )
    emitter_period_s: float = _field(600.0, unit="s", doc="Emitter duty-cycle period", gt=0, le=1e7)
    emitter_sunlight_only: bool = _field(False, doc="Run the emitter only in sunlight")
    keep_altitude_km: float | None = _field(
        None,
        unit="km",
        doc="Altitude keeping (mode = 'active'): the supply runs only while the mean altitude "
        "a − R_E is below this",
        ge=100.0,
        le=5000.0,
    )

    @model_validator(mode="after")
    def _check(self) -> Circuit:
        supply = {"supply_voltage_V": self.supply_voltage_V, "supply_power_W": self.supply_power_W}
        given = [k for k, v in supply.items() if v is not None]
        if self.element == "power-supply":
            if len(given) != 1:
                raise ValueError(
                    "element = 'power-supply' needs exactly one of supply_voltage_V or "
                    f"supply_power_W (got {', '.join(given) or 'neither'})"
                )
        elif given:
            raise ValueError(
                f"{' and '.join(given)} belong to element = 'power-supply' "
                f"(element is {self.element!r})"
            )
        if self.mode == "active" and self.element != "power-supply":
            raise ValueError(
                "mode = 'active' needs element = 'power-supply' with supply_voltage_V or "
                "supply_power_W > 0 (the supply does the work)"
            )
        if self.element == "resistor" and self.resistance_ohm is None:
            raise ValueError("element = 'resistor' needs resistance_ohm (> 0 Ω)")
        if self.element != "resistor" and self.resistance_ohm is not None:
            raise ValueError(
                f"resistance_ohm belongs to element = 'resistor' (element is {self.element!r})"
            )
        return self


class Coating(_Section):
    """The low-work-function coating of an LWT tape (models.current = 'lwt'; physics-notes §8,
    baretether.physics.emission)."""

    work_function_eV: float = _field(
        2.6,
        unit="eV",
        doc="Work function W (default: C12A7:e⁻ on tape samples, ≈ 2.6 eV measured; "
        "Fabian-Plaza et al. 2020)",
        gt=0,
        le=10,
    )
    richardson_factor: float = _field(
        1.0, doc="Factor on the Richardson–Dushman constant A_RD = 1.20e6 A/m²K²", ge=0, le=10
    )
    photoemission_A_m2: float = _field(
        1e-2,
        unit="A/m²",
        doc="Photoelectric current density at normal incidence, 1 AU (default: E.T.PACK's "
        "design target, not a measured value)",
        ge=0,
        le=10,
    )
    absorptivity: float = _field(
        0.9, doc="Solar absorptivity α (default: an assumption, no measured value)", gt=0, le=1
    )
    emissivity: float = _field(
        0.9, doc="Infrared emissivity ε (default: an assumption, no measured value)", gt=0, le=1
    )


class Models(_Section):
    """Which environment and current models to use, and the solar activity they see."""

    magnetic: Literal["dipole", "eccentric-dipole", "igrf"] = _field(
        "igrf", doc="Geomagnetic field model (manual §0.4.2.1; IGRF-14 from ppigrf)"
    )
    current: Literal["short-circuit", "oml", "beyond-oml", "insulated", "lwt"] = _field(
        "oml",
        doc="Tether current model (manual §0.4.3; 'lwt': a low-work-function coated tape that "
        "emits electrons, BETsMA v2.0)",
    )
    ion_collection: bool = _field(
        False, doc="OML ion collection on the cathodic segment (physics-notes §8)"
    )
    ion_mass_amu: float = _field(
        16.0, unit="u", doc="Ion mass for ion collection (default O⁺)", ge=1.0, le=300.0
    )
    debris: Literal[DEBRIS_MODELS] = _field(  # type: ignore[valid-type]
        "nasa91", doc="Debris/meteoroid flux model (physics-notes §3)"
    )
    debris_table: str | None = _field(
        None,
        doc="Flux table for debris = 'table' (CSV, or a manifest of MASTER-8 files), or the "
        "(n0, n1, δ*, F*) table for 'power-law' (without one: fitted to NASA-91)",
    )
    drag: bool = _field(True, doc="Air drag on satellite and tether (manual eq. 12)")
    j2: bool = _field(True, doc="J2 perturbation (manual eq. 13)")
    solar_activity: Literal["record", "low", "mean", "high"] | None = _field(
        None,
        doc="'record' (default: the recorded daily indices, then predictions, then a synthetic "
        "cycle) or a constant named level (see baretether.environment.solar)",
    )
    f107: float | None = _field(
        None,
        unit="sfu",
        doc="Daily F10.7 solar flux (with ap, instead of solar_activity)",
        ge=50.0,
        le=400.0,
    )
    f107a: float | None = _field(
        None, unit="sfu", doc="81-day average F10.7; default: f107", ge=50.0, le=400.0
    )
    ap: float | None = _field(None, doc="Daily Ap geomagnetic index (with f107)", ge=0.0, le=400.0)
    debris_flux_scale: float = _field(
        1.0, doc="Factor on the debris/meteoroid flux (Monte Carlo uncertainty)", ge=0.0, le=100.0
    )
    solar_flux_scale: float = _field(
        1.0, doc="Factor on every F10.7 (Monte Carlo uncertainty)", gt=0.0, le=5.0
    )
    space_weather_file: str | None = _field(
        None,
        doc="A newer CelesTrak space-weather file (SW-All.txt or SW-All.csv) for the record "
        "(default: the copy shipped with the package)",
    )
    topside: Literal["iri", "nequick2"] = _field(
        "iri", doc="Ionosphere topside: IRI-2016's formula on PyIRI's peak, or PyIRI's own"
    )
    electron_temperature_K: float = _field(
        DEFAULT_ELECTRON_TEMPERATURE_K,
        unit="K",
        doc="T_e for beyond-oml and insulated (PyIRI has none; see physics.plasma)",
        ge=100.0,
        le=20000.0,
    )
    ion_temperature_K: float = _field(
        DEFAULT_ION_TEMPERATURE_K,
        unit="K",
        doc="T_i (reported; see physics.plasma)",
        ge=100.0,
        le=20000.0,
    )

    @field_validator("debris_table", "space_weather_file")
    @classmethod
    def _resolve_table(cls, value: str | None, info: ValidationInfo) -> str | None:
        if value is None:
            return None
        base = (info.context or {}).get("base_dir")
        path = Path(value).expanduser()
        if not path.is_absolute() and base is not None:
            path = Path(base) / path
        return str(path.resolve())

    @model_validator(mode="after")
    def _check(self) -> Models:
        uses_table = self.debris.startswith("table")
        takes_table = uses_table or self.debris.startswith("power-law")
        if uses_table and self.debris_table is None:
            raise ValueError(f"debris = {self.debris!r} needs debris_table (a file path)")
        if not takes_table and self.debris_table is not None:
            raise ValueError(
                f"debris_table is used only with debris = 'table' or 'power-law' "
                f"(not {self.debris!r})"
            )
        if takes_table and self.debris_table is not None and not Path(self.debris_table).is_file():
            raise ValueError(f"debris_table {self.debris_table!r} is not a readable file")
        numeric = [k for k in ("f107", "f107a", "ap") if getattr(self, k) is not None]
        if self.space_weather_file is not None:
            if numeric or self.solar_activity not in (None, "record"):
                raise ValueError(
                    "space_weather_file is the record's source: it goes with solar_activity = "
                    "'record' (the default), not with a named level or f107/ap"
                )
            if not Path(self.space_weather_file).is_file():
                raise ValueError(
                    f"space_weather_file {self.space_weather_file!r} is not a readable file"
                )
        if numeric and self.solar_activity is not None:
            raise ValueError(
                f"give either solar_activity = {self.solar_activity!r} or {', '.join(numeric)}, "
                "not both"
            )
        if numeric and (self.f107 is None or self.ap is None):
            raise ValueError("f107 and ap go together: give both (f107a is optional)")
        return self

    @property
    def uses_record(self) -> bool:
        """The indices come from the space-weather record (no constant level, no f107/ap)."""
        return self.f107 is None and self.solar_activity in (None, "record")

    @property
    def solar_description(self) -> str:
        """How the solar activity was chosen, in words (for summaries)."""
        if self.uses_record:
            scale = f" × {self.solar_flux_scale:g}" if self.solar_flux_scale != 1.0 else ""
            return "record" + scale
        s = self.solar
        name = f"{self.solar_activity!r} level" if self.solar_activity else "explicit"
        return f"constant, {name}: F10.7 {s.f107:g}, F10.7a {s.f107a:g}, Ap {s.ap:g}"

    @property
    def solar(self) -> SolarActivity:
        """The constant indices: the named level's, or the given f107/f107a/ap
        (× solar_flux_scale). With the record, see :mod:`baretether.environment.solar`."""
        if self.f107 is not None and self.ap is not None:
            f107a = self.f107a if self.f107a is not None else self.f107
            level = SolarActivity(f107=self.f107, f107a=f107a, ap=self.ap)
        else:
            name = self.solar_activity if self.solar_activity != "record" else None
            if name is None:
                raise ValueError("the record has no single constant level")
            level = SOLAR_LEVELS[name]
        k = self.solar_flux_scale
        return SolarActivity(f107=k * level.f107, f107a=k * level.f107a, ap=level.ap)


class Numerics(_Section):
    """Integrator settings (manual §0.6.2.2, 'Numerical Parameters')."""

    integrator: Literal["dromo", "averaged", "circular"] = _field(
        "dromo",
        doc="'dromo' (full perturbed motion), 'averaged' (mean elements under orbit-averaged "
        "forces) or 'circular' (the averaged model from BETsMA's circular orbit, e = 0)",
    )
    step: float | None = _field(
        None,
        doc="Step: Δσ [rad] for dromo (default 0.4; the manual used 0.1); the longest Δt [s] "
        "for averaged and circular (default 432000, 5 days)",
        gt=0.0,
    )
    tolerance: float | None = _field(
        None,
        doc="Relative tolerance: for dromo, when given, an adaptive embedded scheme replaces "
        "fixed RK4; the averaged model's error control (default 1e-6)",
        ge=1e-14,
        le=1e-2,
    )
    stop: Literal["perigee", "time"] = _field(
        "perigee", doc="Stop at the final (perigee) altitude or after max_days"
    )
    max_days: float = _field(
        9131.25, unit="days", doc="Longest simulated time (default 25 years)", gt=0.0, le=36525.0
    )
    save_every: int | None = _field(
        None,
        doc="Save one point every N steps (default 5 for dromo, 1 otherwise)",
        ge=1,
        le=1_000_000,
    )

    @model_validator(mode="after")
    def _check(self) -> Numerics:
        if self.step is None:
            # Written into __dict__ so that the filled-in default does not count as user-set.
            self.__dict__["step"] = DEFAULT_STEP[self.integrator]
        if self.save_every is None:
            self.__dict__["save_every"] = DEFAULT_SAVE_EVERY[self.integrator]
        low, high = STEP_RANGE[self.integrator]
        if not low <= self.step <= high:
            unit = "rad (Δσ)" if self.integrator == "dromo" else "s (Δt)"
            raise ValueError(
                f"step = {self.step} is out of range for integrator = {self.integrator!r}: "
                f"allowed {low:g} to {high:g} {unit}"
            )
        return self


class OtherSystems(_Section):
    """Inputs of the power-system mass estimate (manual §0.6.2.2, 'Other Systems')."""

    bus_voltage_V: float = _field(50.0, unit="V", doc="Satellite bus voltage", gt=0.0, le=1e4)
    battery_charge_rate: float = _field(
        5.0, doc="Battery charge rate (dimensionless, manual §0.8.2)", gt=0.0, le=100.0
    )


class ParameterRange(_Section):
    """A grid of values of one varied tether parameter: min, max and step, in its unit."""

    min: float = Field(gt=0.0)
    max: float = Field(gt=0.0)
    step: float = Field(gt=0.0)

    @model_validator(mode="after")
    def _check(self) -> ParameterRange:
        if self.max < self.min:
            raise ValueError(f"max = {self.max} is below min = {self.min}")
        if (self.max - self.min) / self.step > 10_000:
            raise ValueError("more than 10000 grid points: use a larger step")
        return self

    def values(self) -> list[float]:
        """The grid values from min to max inclusive (the last one if within 1e-9 steps)."""
        n = math.floor((self.max - self.min) / self.step + 1e-9) + 1
        return [self.min + k * self.step for k in range(n)]


def _masses_section() -> type[BaseModel]:
    """[masses]: the coefficients of baretether.physics.masses.MassLaws, each overridable."""
    from dataclasses import fields as dataclass_fields

    from pydantic import create_model

    from baretether.physics.masses import MassLaws

    spec = {
        f.name: (
            float,
            _field(f.default, doc="mass-law coefficient (physics.masses)", ge=0.0, le=1e4),
        )
        for f in dataclass_fields(MassLaws)
    }
    return create_model("Masses", __base__=_Section, __doc__=_masses_section.__doc__, **spec)


Masses = _masses_section()


class Distribution(_Section):
    """One uncertain input: ``uniform``/``loguniform`` (min, max), ``normal`` (mean, std), or
    ``uniform-date`` (min, max as ISO 8601 date-times)."""

    distribution: Literal["uniform", "loguniform", "normal", "uniform-date"]
    min: float | str | None = None
    max: float | str | None = None
    mean: float | None = None
    std: float | None = Field(None, gt=0.0)

    @model_validator(mode="after")
    def _check(self) -> Distribution:
        if self.distribution == "normal":
            if self.mean is None or self.std is None:
                raise ValueError("distribution 'normal' needs mean and std")
        elif self.distribution == "uniform-date":
            for name in ("min", "max"):
                value = getattr(self, name)
                try:
                    datetime.fromisoformat(str(value).replace("z", "Z"))
                except ValueError:
                    raise ValueError(f"{name} = {value!r} must be an ISO 8601 date-time") from None
        else:
            if not isinstance(self.min, float | int) or not isinstance(self.max, float | int):
                raise ValueError(f"distribution {self.distribution!r} needs numeric min and max")
            if self.max <= self.min or (self.distribution == "loguniform" and self.min <= 0):
                raise ValueError("needs min < max (and min > 0 for 'loguniform')")
        return self


class Uncertainty(_Section):
    """[uncertainty]: the Monte Carlo inputs, each a distribution for a ``section.key``."""

    seed: int = _field(12345, doc="Random seed (the same seed gives the same sample)", ge=0)
    vary: dict[str, Distribution] = _field(
        default_factory=dict, doc='Distributions by mission key, e.g. "satellite.mass_kg"'
    )

    @field_validator("vary")
    @classmethod
    def _keys(cls, value: dict[str, Distribution]) -> dict[str, Distribution]:
        for key in value:
            section, _, name = key.partition(".")
            model = Mission.model_fields.get(section) if "Mission" in globals() else None
            if (
                not name
                or section in ("uncertainty",)
                or (
                    model is not None
                    and name not in section_model_of(model.annotation).model_fields
                )
            ):
                raise ValueError(f"{key!r} is not a mission key (section.key)")
        return value


OPTIMIZATION_KEYS = {"length": "length_km", "width": "width_cm", "thickness": "thickness_um"}


class Optimization(_Section):
    """BETsMA's optimization analysis: 0, 1 or 2 varied tether parameters (manual §0.6.2.1)."""

    parameters: list[Literal["length", "width", "thickness"]] = _field(
        default_factory=list, doc="Varied parameters: none, one or two of length/width/thickness"
    )
    length_km: ParameterRange | None = _field(None, unit="km", doc="Length grid")
    width_cm: ParameterRange | None = _field(None, unit="cm", doc="Width grid")
    thickness_um: ParameterRange | None = _field(None, unit="µm", doc="Thickness grid")
    target_cut_probability: float = _field(
        0.03, doc="Target cut probability N_c (the manual's 'risk', §0.8)", gt=0.0, lt=1.0
    )

    @model_validator(mode="after")
    def _check(self) -> Optimization:
        if len(self.parameters) > 2:
            raise ValueError(f"parameters = {self.parameters}: at most two may vary")
        if len(set(self.parameters)) != len(self.parameters):
            raise ValueError(f"parameters = {self.parameters} repeats a parameter")
        for name in self.parameters:
            key = OPTIMIZATION_KEYS[name]
            if getattr(self, key) is None:
                raise ValueError(
                    f"parameter {name!r} varies but has no range: add {key} = "
                    "{min = ..., max = ..., step = ...}"
                )
        return self


class Mission(BaseModel):
    """A whole mission file, resolved: every default filled in, every range checked."""

    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False)

    satellite: Satellite
    tether: Tether
    orbit: Orbit
    epoch: Epoch = Field(default_factory=Epoch)
    models: Models = Field(default_factory=Models)
    circuit: Circuit = Field(default_factory=Circuit)
    coating: Coating = Field(default_factory=Coating)
    numerics: Numerics = Field(default_factory=Numerics)
    other_systems: OtherSystems = Field(default_factory=OtherSystems)
    optimization: Optimization = Field(default_factory=Optimization)
    masses: Masses = Field(default_factory=Masses)  # type: ignore[valid-type]
    uncertainty: Uncertainty = Field(default_factory=Uncertainty)

    @model_validator(mode="after")
    def _check(self) -> Mission:
        self._resolve_orbit()
        self._check_electrical()
        self._check_solar_span()
        return self

    def _resolve_orbit(self) -> None:
        """The epoch and the initial elements of an orbit given by a TLE or a state vector
        (SGP4 to the epoch; TEME used as the project's GEI, see :mod:`baretether.tle`)."""
        orbit, source = self.orbit, self.orbit.start_source
        if source is None:
            if self.epoch.start is None:
                raise ValueError("epoch.start is missing (it may be left out with orbit.tle)")
            return
        if source == "state":
            if self.epoch.start is None:
                raise ValueError("epoch.start is missing: a state vector needs its date")
            r = [1e3 * x for x in orbit.position_km or ()]
            v = [1e3 * x for x in orbit.velocity_km_s or ()]
            if orbit.state_frame == "ecef":
                r, v = _earth_fixed_to_gei(r, v, self.epoch.start)
            orbit.set_elements(r, v)
            return
        from baretether.tle import parse_tle, read_tle_file, teme_state

        try:
            if source == "tle":
                tle = parse_tle(orbit.tle or [])
            else:
                tle = read_tle_file(orbit.tle_file or "", orbit.norad_id and str(orbit.norad_id))
        except ValueError as exc:
            raise ValueError(f"orbit.{source}: {exc}") from None
        if self.epoch.start is None:
            self.epoch.__dict__["start"] = tle.epoch
        try:
            r, v = teme_state(tle, self.epoch.start)
        except ValueError as exc:
            raise ValueError(f"orbit.{source}: {exc}") from None
        # the resolved mission carries the TLE itself (a run folder needs no catalogue file)
        orbit.__dict__.update(tle=[tle.line1, tle.line2], tle_file=None, norad_id=None)
        orbit.set_elements(r, v)

    def optimization_grid_problem(self) -> str | None:
        """What makes the optimization grid impossible (a thickness above a width), or None.
        Only the optimization uses the grid, so only it refuses a mission for it."""
        opt = self.optimization
        widths = (
            opt.width_cm.values()
            if "width" in opt.parameters and opt.width_cm
            else [self.tether.width_cm]
        )
        thicknesses = (
            opt.thickness_um.values()
            if "thickness" in opt.parameters and opt.thickness_um
            else [self.tether.thickness_um]
        )
        if max(thicknesses) * 1e-6 > min(widths) * 1e-2:
            return (
                f"optimization: the grid has a thickness {max(thicknesses)} µm larger than a "
                f"width {min(widths)} cm (a tape is thinner than it is wide)"
            )
        return None

    def _check_electrical(self) -> None:
        """Combinations of current model, cathodes and circuit that are not (yet) possible."""
        current, t, c = self.models.current, self.tether, self.circuit
        if t.hollow_cathodes == 0 and current != "lwt":
            raise ValueError(
                f"tether.hollow_cathodes = 0 needs models.current = 'lwt' (a floating tether "
                f"emits through its coating); models.current is {current!r}: give 1 or 2"
            )
        emitting = current == "lwt" or self.models.ion_collection
        if emitting and c.element == "power-supply":
            raise ValueError(
                "circuit.element = 'power-supply' is not yet supported with models.current = "
                "'lwt' or models.ion_collection = true: use 'none' or 'resistor'"
            )
        if emitting and (t.insulated_length_km > 0 or c.max_current_A is not None):
            raise ValueError(
                "tether.insulated_length_km and circuit.max_current_A are not yet supported with "
                "models.current = 'lwt' or models.ion_collection = true: give 0 and no cap"
            )
        target = self.orbit.target_altitude_km
        if (target is not None or c.keep_altitude_km is not None) and c.mode != "active":
            raise ValueError(
                "orbit.target_altitude_km and circuit.keep_altitude_km go with circuit.mode = "
                "'active' (a passive tether only descends)"
            )
        if target is not None and target <= self.orbit.initial_altitude_km:
            raise ValueError(
                f"orbit.target_altitude_km = {target} km must be above the initial altitude "
                f"({self.orbit.initial_altitude_km:g} km)"
            )
        if c.mode == "active":
            if current not in ("oml", "beyond-oml"):
                raise ValueError(
                    f"circuit.mode = 'active' goes with models.current = 'oml' or 'beyond-oml' "
                    f"(not {current!r})"
                )
            if t.insulated_length_km > 0 or c.max_current_A is not None or emitting:
                raise ValueError(
                    "circuit.mode = 'active' does not yet take tether.insulated_length_km, "
                    "circuit.max_current_A or models.ion_collection"
                )
            if self.numerics.integrator != "dromo":
                raise ValueError(
                    "circuit.mode = 'active' needs numerics.integrator = 'dromo' (the averaged "
                    "model follows a decaying orbit only)"
                )
        if emitting and current not in ("oml", "lwt"):
            raise ValueError(
                f"models.ion_collection = true goes with models.current = 'oml' or 'lwt' "
                f"(not {current!r})"
            )

    def _check_solar_span(self) -> None:
        """With the record, the epoch must lie in the span of the record + predictions +
        synthetic cycle; a user's space-weather file is read (and checked) here."""
        if not self.models.uses_record:
            return
        first, last = record_span()
        if self.models.space_weather_file is not None:
            from baretether.environment.solar import drivers_from_record_file

            try:
                drivers = drivers_from_record_file(self.models.space_weather_file)
            except SpaceWeatherError as exc:
                raise ValueError(f"models.space_weather_file: {exc}") from None
            first = drivers.first_day
        day = self.epoch.start.date()
        if not first <= day <= last:
            raise ValueError(
                f"epoch.start {day.isoformat()} is outside the solar-activity record's span "
                f"({first.isoformat()} to {last.isoformat()}: observed, predicted, then the "
                "synthetic cycle); give models.solar_activity = 'mean' (or 'low', 'high') or "
                "explicit models.f107 and models.ap for this epoch"
            )


# ------------------------------------------------------------------------------------------------
# Loading, overrides and writing


def load_mission(path: str | Path, overrides: Iterable[str] = ()) -> Mission:
    """Read, override and validate a mission file; any user error is a :class:`MissionError`."""
    path = Path(path)
    source = str(path)
    try:
        text = path.read_text(encoding="utf-8-sig")  # a byte-order mark is not an error
    except FileNotFoundError:
        raise MissionError(source, [Problem("", "file not found")]) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise MissionError(source, [Problem("", f"cannot be read ({exc})")]) from None
    return mission_from_toml(text, source=source, overrides=overrides, base_dir=path.parent)


def mission_from_toml(
    text: str,
    *,
    source: str = "<string>",
    overrides: Iterable[str] = (),
    base_dir: str | Path | None = None,
) -> Mission:
    """Validate a mission given as TOML text (see :func:`load_mission`)."""
    try:
        data = tomllib.loads(text.removeprefix("\ufeff"))
    except tomllib.TOMLDecodeError as exc:
        raise MissionError(source, [Problem("", f"is not valid TOML: {exc}")]) from None
    data = apply_overrides(data, overrides)
    return mission_from_dict(data, source=source, base_dir=base_dir)


def mission_from_dict(
    data: Mapping[str, Any], *, source: str = "<dict>", base_dir: str | Path | None = None
) -> Mission:
    """Validate a mission given as nested dictionaries (the parsed TOML)."""
    context = {"base_dir": str(base_dir) if base_dir is not None else None}
    try:
        return Mission.model_validate(data, context=context)
    except ValidationError as exc:
        raise MissionError(source, [_problem(err) for err in exc.errors()]) from None


def parse_override(item: str) -> tuple[list[str], Any]:
    """Split ``section.key=value`` into its key path and a TOML-typed value.

    The value is read as a TOML value (``3.5``, ``true``, ``[\"length\"]``,
    ``2013-01-01T00:00:00Z``); anything that is not valid TOML is taken as a bare string
    (``models.debris=nasa91``).
    """
    key, sep, raw = item.partition("=")
    path = [part.strip() for part in key.split(".")]
    if not sep or len(path) < 2 or not all(path):
        raise MissionError(
            "--set",
            [
                Problem(
                    key.strip(),
                    "must look like section.key=value (e.g. tether.length_km=3)",
                    item,
                    True,
                )
            ],
        )
    raw = raw.strip()
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw
    return path, value


def apply_overrides(data: Mapping[str, Any], overrides: Iterable[str]) -> dict[str, Any]:
    """A copy of ``data`` with each ``section.key=value`` override set (validated later)."""
    result = _deep_copy(data)
    for item in overrides:
        path, value = parse_override(item)
        node: dict[str, Any] = result
        for depth, part in enumerate(path[:-1]):
            child = node.setdefault(part, {})
            if not isinstance(child, dict):
                where = ".".join(path[: depth + 1])
                raise MissionError(
                    "--set", [Problem(where, "is a value, not a section", child, True)]
                )
            node = child
        node[path[-1]] = value
    return result


def mission_to_dict(mission: Mission) -> dict[str, Any]:
    """The resolved mission as plain TOML-ready dictionaries (None fields left out; an orbit
    given by a TLE or a state vector keeps it, not the elements derived from it)."""
    data = mission.model_dump(mode="python", exclude_none=True)
    for name in INTEGRATOR_DEFAULTS:  # follow the integrator unless the user set them
        if name not in mission.numerics.model_fields_set:
            data["numerics"].pop(name, None)
    if mission.orbit.start_source is not None:
        for name in ORBIT_ELEMENT_FIELDS:
            data["orbit"].pop(name, None)
    if mission.orbit.start_source != "state":
        data["orbit"].pop("state_frame", None)
    return data


def _earth_fixed_to_gei(r: list[float], v: list[float], when: datetime) -> tuple[Any, Any]:
    """An Earth-fixed state at ``when`` in GEI: r = R₃(−θ) r_E, v = R₃(−θ)(v_E + ω_E × r_E)."""
    import numpy as np

    from baretether.constants import EARTH_ROTATION_RAD_S
    from baretether.environment.time import ecef_to_gei, seconds_since_j2000

    t = seconds_since_j2000(when)
    r_e, v_e = np.asarray(r, dtype=float), np.asarray(v, dtype=float)
    v_inertial = v_e + np.cross([0.0, 0.0, EARTH_ROTATION_RAD_S], r_e)
    return np.asarray(ecef_to_gei(r_e, t)), np.asarray(ecef_to_gei(v_inertial, t))


def mission_to_toml(mission: Mission) -> str:
    """The resolved mission as a TOML document that loads back to an equal mission."""
    header = "# baretether mission, resolved: every default filled in\n\n"
    return header + tomli_w.dumps(mission_to_dict(mission))


def _deep_copy(data: Mapping[str, Any]) -> dict[str, Any]:
    return {k: _deep_copy(v) if isinstance(v, Mapping) else v for k, v in data.items()}


# ------------------------------------------------------------------------------------------------
# Turning pydantic's errors into short user messages


def _problem(err: Mapping[str, Any]) -> Problem:
    loc = tuple(str(part) for part in err.get("loc", ()))
    kind = err.get("type", "")
    ctx = err.get("ctx") or {}
    has_value = kind != "missing" and "input" in err
    value = err.get("input")
    unit = _unit_of(loc)
    suffix = f" ({unit})" if unit and unit != "UTC" else ""
    bounds = {
        "greater_than": ("must be >", "gt"),
        "greater_than_equal": ("must be ≥", "ge"),
        "less_than": ("must be <", "lt"),
        "less_than_equal": ("must be ≤", "le"),
    }
    if kind in bounds:
        words, key = bounds[kind]
        message = f"{words} {ctx.get(key)}{suffix}"
    elif kind == "missing":
        message = "is required" + (f" ({unit})" if unit else "")
    elif kind == "extra_forbidden":
        allowed = _allowed_keys(loc[:-1])
        close = difflib.get_close_matches(loc[-1], allowed, n=1) if loc else []
        hint = f"; did you mean {close[0]!r}?" if close else ""
        message = f"unknown key{hint} Allowed here: {', '.join(allowed)}"
    elif kind == "literal_error":
        message = "must be one of " + str(ctx.get("expected", ""))
    elif kind in ("float_type", "float_parsing", "finite_number"):
        message = f"must be a finite number{suffix}"
    elif kind in ("int_type", "int_parsing", "int_from_float"):
        message = "must be an integer"
    elif kind in ("bool_type", "bool_parsing"):
        message = "must be true or false"
    elif kind in ("string_type",):
        message = "must be a string"
    elif kind in ("model_type", "model_attributes_type", "dict_type"):
        message = "must be a table (a [section] or {key = value, ...})"
    elif kind in ("list_type",):
        message = "must be a list"
    elif kind == "value_error":
        message = str(ctx.get("error", err.get("msg", "")))
        has_value = False  # our own messages quote the values they talk about
    else:
        message = str(err.get("msg", kind))
    return Problem(".".join(loc), message, value, has_value)


def _model_at(loc: tuple[str, ...]) -> type[BaseModel] | None:
    model: type[BaseModel] | None = Mission
    for part in loc:
        if model is None or part not in model.model_fields:
            return None
        annotation = model.model_fields[part].annotation
        model = section_model_of(annotation)
    return model


def section_model_of(annotation: Any) -> type[BaseModel] | None:
    """The pydantic model (a mission section) inside a field's annotation (``X | None``,
    ``dict[str, X]``, ...), or None: the schema walk of error locations, ``show`` and the web
    form."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in getattr(annotation, "__args__", ()):
        found = section_model_of(arg)
        if found is not None:
            return found
    return None


def _allowed_keys(loc: tuple[str, ...]) -> list[str]:
    model = _model_at(loc)
    return list(model.model_fields) if model is not None else []


def _unit_of(loc: tuple[str, ...]) -> str:
    if not loc:
        return ""
    model = _model_at(loc[:-1])
    if model is None or loc[-1] not in model.model_fields:
        return ""
    extra = model.model_fields[loc[-1]].json_schema_extra
    return str(extra.get("unit", "")) if isinstance(extra, dict) else ""
