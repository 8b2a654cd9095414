"""The studies over a mission: the optimization grid and the Monte Carlo distributions."""

from __future__ import annotations

import math
from datetime import datetime
from typing import Literal

from pydantic import Field, model_validator

from baretether.config.fields import Section, field


class ParameterRange(Section):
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


class Distribution(Section):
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


class Uncertainty(Section):
    """[uncertainty]: the Monte Carlo inputs, each a distribution for a ``section.key``."""

    seed: int = field(12345, doc="Random seed (the same seed gives the same sample)", ge=0)
    vary: dict[str, Distribution] = field(
        default_factory=dict, doc='Distributions by mission key, e.g. "satellite.mass_kg"'
    )
    solar_cycles: bool | None = field(
        None,
        doc="Draw each sample's future solar cycles (amplitude, length) from the record's "
        "spread; default: yes in a compliance study, no in a Monte Carlo",
    )
    cuts: bool | None = field(
        None,
        doc="Draw each sample's tape cuts along its trajectory (a compliance study; default yes)",
    )
    deployment_failure_probability: float = field(
        0.0,
        doc="The probability the tape does not deploy (the sample is the satellite's natural "
        "decay); no published rate for EDT kits: default 0, state yours (physics-notes §11)",
        ge=0.0,
        le=1.0,
    )
    emitter_failure_rate_per_year: float = field(
        0.0,
        unit="1/yr",
        doc="Each hollow cathode's failure rate (an exponential time; with two the tape goes on "
        "with one, with none no current); no published rate: default 0, state yours",
        ge=0.0,
        le=100.0,
    )
    plasma_density_sigma: float | None = field(
        None,
        doc="σ of ln n_e: a lognormal factor (median 1) per sample on the ionosphere model's "
        "electron density, its model error; default in a compliance study 0.3 (IRI's topside: "
        "20–50 %, physics-notes §11); 0: off",
        ge=0.0,
        le=2.0,
    )
    air_density_sigma: float | None = field(
        None,
        doc="σ of ln ρ: a lognormal factor (median 1) per sample on the thermosphere model's "
        "air density, tethered and natural alike; default in a compliance study 0.15 "
        "(NRLMSIS-class: 15–20 % 1σ, physics-notes §11); 0: off",
        ge=0.0,
        le=2.0,
    )


OPTIMIZATION_KEYS = {"length": "length_km", "width": "width_cm", "thickness": "thickness_um"}


class Optimization(Section):
    """BETsMA's optimization analysis: 0, 1 or 2 varied tether parameters (manual §0.6.2.1)."""

    parameters: list[Literal["length", "width", "thickness"]] = field(
        default_factory=list, doc="Varied parameters: none, one or two of length/width/thickness"
    )
    length_km: ParameterRange | None = field(None, unit="km", doc="Length grid")
    width_cm: ParameterRange | None = field(None, unit="cm", doc="Width grid")
    thickness_um: ParameterRange | None = field(None, unit="µm", doc="Thickness grid")
    target_cut_probability: float = field(
        0.03,
        doc="Target cut probability 1 − e^(−N_c) of the chosen design (the manual's 'risk', "
        "§0.8, given as N_c: the two differ by 1.5 % at 3 %)",
        gt=0.0,
        lt=1.0,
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
