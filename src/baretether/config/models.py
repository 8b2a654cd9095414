"""Which environment and current models a mission uses, and the solar activity they see."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, ValidationInfo, field_validator, model_validator

from baretether.config.fields import Section, field, file_path
from baretether.environment.solar_cycles import FutureCycles
from baretether.environment.solar_levels import SOLAR_LEVELS, SolarActivity
from baretether.names import (
    ATTITUDE_MODELS,
    CURRENT_MODELS,
    DEBRIS_MODELS,
    MAGNETIC_MODELS,
    SOLAR_FORECASTS,
    TOPSIDE_MODELS,
)
from baretether.physics.plasma import DEFAULT_ELECTRON_TEMPERATURE_K, DEFAULT_ION_TEMPERATURE_K


class Models(Section):
    """Which environment and current models to use, and the solar activity they see."""

    magnetic: Literal[MAGNETIC_MODELS] = field(  # type: ignore[valid-type]
        "igrf", doc="Geomagnetic field model (manual §0.4.2.1; IGRF-14 from ppigrf)"
    )
    current: Literal[CURRENT_MODELS] = field(  # type: ignore[valid-type]
        "oml",
        doc="Tether current model (manual §0.4.3; 'lwt': a low-work-function coated tape that "
        "emits electrons, BETsMA v2.0)",
    )
    attitude: Literal[ATTITUDE_MODELS] = field(  # type: ignore[valid-type]
        "vertical",
        doc="Tether attitude: 'vertical' (fixed on the local vertical, BETsMA) or 'rigid' (a "
        "rigid rod librating under gravity gradient and Lorentz torques; dromo only)",
    )
    ion_collection: bool = field(
        False, doc="OML ion collection on the cathodic segment (physics-notes §8)"
    )
    ion_mass_amu: float = field(
        16.0, unit="u", doc="Ion mass for ion collection (default O⁺)", ge=1.0, le=300.0
    )
    debris: Literal[DEBRIS_MODELS] = field(  # type: ignore[valid-type]
        "nasa91", doc="Debris/meteoroid flux model (physics-notes §3)"
    )
    debris_table: str | None = field(
        None,
        file="debris table",
        doc="Flux table for debris = 'table' (CSV, or a manifest of MASTER-8 files), or the "
        "(n0, n1, δ*, F*) table for 'power-law' (without one: fitted to NASA-91)",
    )
    drag: bool = field(True, doc="Air drag on satellite and tether (manual eq. 12)")
    j2: bool = field(True, doc="J2 perturbation (manual eq. 13)")
    solar_activity: Literal["record", "low", "mean", "high"] | None = field(
        None,
        doc="'record' (default: the recorded daily indices, then predictions, then a synthetic "
        "cycle) or a constant named level (see baretether.environment.solar)",
    )
    f107: float | None = field(
        None,
        unit="sfu",
        doc="Daily F10.7 solar flux (with ap, instead of solar_activity)",
        ge=50.0,
        le=400.0,
    )
    f107a: float | None = field(
        None, unit="sfu", doc="81-day average F10.7; default: f107", ge=50.0, le=400.0
    )
    ap: float | None = field(None, doc="Daily Ap geomagnetic index (with f107)", ge=0.0, le=400.0)
    debris_flux_scale: float = field(
        1.0, doc="Factor on the debris/meteoroid flux (Monte Carlo uncertainty)", ge=0.0, le=100.0
    )
    solar_flux_scale: float = field(
        1.0, doc="Factor on every F10.7 (Monte Carlo uncertainty)", gt=0.0, le=5.0
    )
    electron_density_scale: float = field(
        1.0,
        doc="Factor on the ionosphere model's electron density n_e (its model error: a "
        "compliance study draws it, uncertainty.plasma_density_sigma)",
        gt=0.0,
        le=10.0,
    )
    air_density_scale: float = field(
        1.0,
        doc="Factor on the thermosphere model's air density ρ (its model error: a compliance "
        "study draws it, uncertainty.air_density_sigma)",
        gt=0.0,
        le=10.0,
    )
    solar_forecast: Literal[SOLAR_FORECASTS] = field(  # type: ignore[valid-type]
        "predicted",
        doc="With the record, what follows its last observed day: 'predicted' (CelesTrak's "
        "predictions, then the mean recorded cycle) or the cycles of the 5/50/95 % amplitude "
        "of the recorded ones, 'p05' (low activity: the longest deorbit), 'p50', 'p95', or "
        "'cycles' (solar_cycle_amplitudes_sfu and solar_cycle_lengths_years)",
    )
    solar_cycle_amplitudes_sfu: list[Annotated[float, Field(ge=50.0, le=400.0)]] = field(
        default_factory=list,
        unit="sfu",
        doc="With solar_forecast = 'cycles': the peak smoothed F10.7 of each cycle from the one "
        "in progress (begun 2019-12) on; the last repeats",
    )
    solar_cycle_lengths_years: list[Annotated[float, Field(ge=5.0, le=20.0)]] = field(
        default_factory=list,
        unit="years",
        doc="With solar_forecast = 'cycles': each cycle's length, minimum to minimum",
    )
    space_weather_file: str | None = field(
        None,
        file="space-weather file",
        doc="A newer CelesTrak space-weather file (SW-All.txt or SW-All.csv) for the record "
        "(default: the copy shipped with the package)",
    )
    topside: Literal[TOPSIDE_MODELS] = field(  # type: ignore[valid-type]
        "iri", doc="Ionosphere topside: IRI-2016's formula on PyIRI's peak, or PyIRI's own"
    )
    electron_temperature_K: float = field(
        DEFAULT_ELECTRON_TEMPERATURE_K,
        unit="K",
        doc="T_e for beyond-oml and insulated (PyIRI has none; see physics.plasma)",
        ge=100.0,
        le=20000.0,
    )
    ion_temperature_K: float = field(
        DEFAULT_ION_TEMPERATURE_K,
        unit="K",
        doc="T_i (reported; see physics.plasma)",
        ge=100.0,
        le=20000.0,
    )

    @field_validator("debris_table", "space_weather_file")
    @classmethod
    def _resolve_table(cls, value: str | None, info: ValidationInfo) -> str | None:
        return file_path(value, info)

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
        numeric = [k for k in ("f107", "f107a", "ap") if getattr(self, k) is not None]
        if self.space_weather_file is not None and (
            numeric or self.solar_activity not in (None, "record")
        ):
            raise ValueError(
                "space_weather_file is the record's source: it goes with solar_activity = "
                "'record' (the default), not with a named level or f107/ap"
            )
        if self.solar_forecast != "predicted" and not self.uses_record:
            raise ValueError(
                f"solar_forecast = {self.solar_forecast!r} is the record's future: it goes with "
                "solar_activity = 'record' (the default), not with a named level or f107/ap"
            )
        n_a, n_t = len(self.solar_cycle_amplitudes_sfu), len(self.solar_cycle_lengths_years)
        if self.solar_forecast == "cycles" and (n_a == 0 or n_a != n_t):
            raise ValueError(
                "solar_forecast = 'cycles' needs solar_cycle_amplitudes_sfu and "
                f"solar_cycle_lengths_years of one length (given {n_a} and {n_t} values)"
            )
        if self.solar_forecast != "cycles" and (n_a or n_t):
            raise ValueError(
                "solar_cycle_amplitudes_sfu and solar_cycle_lengths_years go with "
                f"solar_forecast = 'cycles' (not {self.solar_forecast!r})"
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
    def future_cycles(self) -> FutureCycles | None:
        """The given cycles of solar_forecast = 'cycles' (None otherwise)."""
        if self.solar_forecast != "cycles":
            return None
        return FutureCycles(
            tuple(self.solar_cycle_amplitudes_sfu), tuple(self.solar_cycle_lengths_years)
        )

    @property
    def uses_record(self) -> bool:
        """The indices come from the space-weather record (no constant level, no f107/ap)."""
        return self.f107 is None and self.solar_activity in (None, "record")

    @property
    def solar_description(self) -> str:
        """How the solar activity was chosen, in words (for summaries)."""
        if self.uses_record:
            scale = f" × {self.solar_flux_scale:g}" if self.solar_flux_scale != 1.0 else ""
            future = {"predicted": "", "cycles": ", given cycles"}.get(
                self.solar_forecast, f", {self.solar_forecast} cycles"
            )
            return "record" + future + scale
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
