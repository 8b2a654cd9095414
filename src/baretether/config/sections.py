"""The satellite, the tether, the epoch, the other systems and the mass laws' sections."""

from __future__ import annotations

from datetime import UTC, date, datetime, time
from typing import Any, Literal

from pydantic import BaseModel, field_validator, model_validator

from baretether.config.fields import Section, field, file_path
from baretether.config.limits import EPOCH_MAX, EPOCH_MIN, MIN_THICKNESS_UM
from baretether.constants import SATELLITE_AREA_TO_MASS_M2_KG
from baretether.materials import (
    CONDUCTIVE_MATERIALS,
    KAPTON_DENSITY_KG_M3,
    PEEK_DENSITY_KG_M3,
    ConductiveMaterial,
)
from baretether.physics.plasma import DEFAULT_ANODE_RADIUS_M


class Satellite(Section):
    """The host satellite."""

    mass_kg: float = field(unit="kg", doc="Satellite mass M_S", gt=0, le=1e5)
    frontal_area_m2: float | None = field(
        None,
        unit="m²",
        doc="Satellite frontal area for air drag; default A/M = 0.01 m²/kg (manual eq. 12)",
        gt=0,
        le=1e4,
    )
    frontal_area_sigma: float | None = field(
        None,
        doc="σ of ln(frontal_area_m2), lognormal: the drag fit's uncertainty (baretether "
        "fit-drag prints it); with it a run reports a 90 % re-entry window",
        ge=0.0,
        le=2.0,
    )
    drag_history_file: str | None = field(
        None,
        file="element-set file",
        doc="Element sets (TLEs, or OMM as CSV/JSON/XML) of the satellite itself: when "
        "frontal_area_m2 is not given, it is fitted to their decay (baretether fit-drag)",
    )
    drag_history_norad_id: int | None = field(
        None, doc="The object of drag_history_file when it holds several", ge=1, le=999_999_999
    )

    @field_validator("drag_history_file")
    @classmethod
    def _resolve_history(cls, value: str | None, info: Any) -> str | None:
        return file_path(value, info)

    @property
    def area_m2(self) -> float:
        """Frontal area [m²], the given one or the manual's A/M = 0.01 m²/kg default."""
        if self.frontal_area_m2 is not None:
            return self.frontal_area_m2
        return SATELLITE_AREA_TO_MASS_M2_KG * self.mass_kg


class Tether(Section):
    """The conductive bare tape, its contactor and the inert segment (manual §0.3, Fig. 1)."""

    length_km: float = field(unit="km", doc="Conductive length L", gt=0, le=100)
    width_cm: float = field(unit="cm", doc="Tape width w", gt=0, le=100)
    thickness_um: float = field(
        unit="µm",
        doc="Tape thickness h; at least 1 µm: the tape's ohmic current model takes the bulk "
        "conductivity, which holds for films much thicker than a conductor's electron mean free "
        "path (tens of nm for aluminium; thinner films conduct less, Fuchs–Sondheimer)",
        ge=MIN_THICKNESS_UM,
        le=1e4,
    )
    material: str = field(
        "aluminium",
        doc="Conductor: a built-in name ('aluminium') or 'custom' with density and conductivity",
    )
    density_kg_m3: float | None = field(
        None, unit="kg/m³", doc="Conductor density (material = 'custom' only)", gt=0, le=3e4
    )
    conductivity_S_m: float | None = field(
        None, unit="S/m", doc="Conductor conductivity (material = 'custom' only)", gt=0, le=1e9
    )
    hollow_cathodes: Literal[0, 1, 2] = field(
        1,
        doc="Hollow cathodes: 1 (current one way only), 2 (one at each end, either way) or 0 "
        "(a floating low-work-function tether, current = 'lwt')",
    )
    hc_potential_drop_V: float = field(
        20.0, unit="V", doc="Hollow-cathode potential drop |ΔV_HC| (manual §0.8.1)", ge=0, le=1e4
    )
    inert_length_ratio: float = field(
        0.2,
        doc="Inert (non-conductive) length over conductive length L_i/L (manual §0.8.2)",
        ge=0,
        le=100,
    )
    inert_density_kg_m3: float = field(
        PEEK_DENSITY_KG_M3,
        unit="kg/m³",
        doc="Inert tether density (PEEK, manual §0.8.2)",
        gt=0,
        le=3e4,
    )
    inert_width_cm: float | None = field(
        None, unit="cm", doc="Inert tape width; default: the conductive width", gt=0, le=100
    )
    inert_thickness_um: float | None = field(
        None, unit="µm", doc="Inert tape thickness; default: the conductive thickness", gt=0, le=1e4
    )
    insulated_length_km: float = field(
        0.0,
        unit="km",
        doc="Insulated part of the conductive length, at the satellite end: EMF and ohmic drop, "
        "no collection (physics-notes §8)",
        ge=0,
        le=100,
    )
    insulation_thickness_um: float = field(
        25.0, unit="µm", doc="Insulating film on each face of the insulated part", gt=0, le=1e3
    )
    insulation_density_kg_m3: float = field(
        KAPTON_DENSITY_KG_M3,
        unit="kg/m³",
        doc="Insulating film density (default: Kapton HN, DuPont datasheet)",
        gt=0,
        le=3e4,
    )
    deployment: Literal["auto", "up", "down"] = field(
        "auto",
        doc="Direction of the tether from the satellite: 'auto' = up for prograde, down for "
        "retrograde orbits (manual Fig. 1); the other way round for a thrusting tether",
    )
    below_final_altitude: Literal["collecting", "passive"] = field(
        "collecting",
        doc="The tape below orbit.final_altitude_km, on the way to re-entry: 'collecting' (it "
        "goes on carrying current, as a kit does: nothing in it switches off at an altitude) or "
        "'passive' (no current: only its drag)",
    )
    anode_radius_m: float = field(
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
        return self.tape_masses_kg(self.length_m, self.width_m, self.thickness_m)[2]

    def tape_masses_kg(
        self, length_m: float, width_m: float, thickness_m: float
    ) -> tuple[float, float, float]:
        """(conductive, inert, insulation) masses [kg] of this tether made with a conductive tape
        L × w × h (the optimizer's grid; the mission's own tape by the properties): m_c = ρ L w h,
        the inert tape m_i = ρ_i L_i w_i h_i with L_i = ratio × L and w_i, h_i the conductive
        tape's unless given (manual §0.3), and the insulating film on both faces of the
        insulated part, edges neglected."""
        conductive = self.conductor.density_kg_m3 * length_m * width_m * thickness_m
        inert_w = self.inert_width_cm * 1e-2 if self.inert_width_cm is not None else width_m
        inert_h = (
            self.inert_thickness_um * 1e-6 if self.inert_thickness_um is not None else thickness_m
        )
        inert = self.inert_density_kg_m3 * (self.inert_length_ratio * length_m) * inert_w * inert_h
        film = 2.0 * self.insulation_thickness_um * 1e-6 * width_m
        insulation = self.insulation_density_kg_m3 * film * self.insulated_length_m
        return conductive, inert, insulation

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
        return self.tape_masses_kg(self.length_m, self.width_m, self.thickness_m)[0]

    @property
    def inert_mass_kg(self) -> float:
        """Mass of the inert tape m_i = ρ_i L_i w_i h_i (manual §0.3)."""
        return self.tape_masses_kg(self.length_m, self.width_m, self.thickness_m)[1]


class Epoch(Section):
    """Start of the mission."""

    start: datetime | None = field(
        None,
        unit="UTC",
        doc="Start of the deorbit, ISO 8601 (UTC unless an offset is given), 1900–2099; with "
        "orbit.tle, the TLE's epoch by default",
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
                f"{value:%Y-%m-%dT%H:%M:%SZ} is outside the supported span: must be from "
                f"{EPOCH_MIN:%Y-%m-%d} (IGRF-14's first epoch) to before {EPOCH_MAX:%Y-%m-%d}"
            )
        return value


class OtherSystems(Section):
    """Inputs of the power-system mass estimate (manual §0.6.2.2, 'Other Systems')."""

    bus_voltage_V: float = field(50.0, unit="V", doc="Satellite bus voltage", gt=0.0, le=1e4)
    battery_charge_rate: float = field(
        5.0, doc="Battery charge rate (dimensionless, manual §0.8.2)", gt=0.0, le=100.0
    )


def _masses_section() -> type[BaseModel]:
    """[masses]: the coefficients of baretether.physics.masses.MassLaws, each overridable."""
    from dataclasses import fields as dataclass_fields

    from pydantic import create_model

    from baretether.physics.masses import MassLaws

    spec = {
        f.name: (
            float,
            field(f.default, doc="mass-law coefficient (physics.masses)", ge=0.0, le=1e4),
        )
        for f in dataclass_fields(MassLaws)
    }
    # a model built from the dataclass: mypy cannot follow the keyword fields
    return create_model(  # type: ignore[call-overload]
        "Masses", __base__=Section, __doc__=_masses_section.__doc__, **spec
    )


Masses: Any = _masses_section()
"""[masses]: the coefficients of :class:`baretether.physics.masses.MassLaws`."""
