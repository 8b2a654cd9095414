"""The whole mission: its sections and the checks across them (validation only: nothing is read
from files here; :func:`baretether.config.resolve` does that)."""

from __future__ import annotations

from datetime import datetime

from pydantic import BaseModel, ConfigDict, Field, model_validator

from baretether.config.attitude import Attitude
from baretether.config.circuit import Circuit, Coating
from baretether.config.fields import section_model_of
from baretether.config.limits import MIN_THICKNESS_UM
from baretether.config.models import Models
from baretether.config.numerics import Numerics
from baretether.config.orbit import Orbit
from baretether.config.sections import Epoch, Masses, OtherSystems, Satellite, Tether
from baretether.config.study import Optimization, Uncertainty

NO_TETHER = (
    "the mission has no [tether] section: it is the satellite alone, whose natural decay "
    "`baretether deorbit` runs; add a [tether] (length_km, width_cm, thickness_um) to fly a tape"
)
"""What a tape-flying command says of a satellite-only mission."""


class Mission(BaseModel):
    """A whole mission file: every default filled in, every range checked. The missions the
    loaders return (:func:`baretether.config.mission_from_toml` and the others) are also
    resolved (:func:`baretether.config.resolve`): an orbit given by a TLE or a state vector has
    its elements and epoch, and the files it names have been read and checked."""

    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False, frozen=True)

    satellite: Satellite
    tether: Tether | None = None
    """The tape; a mission without it is the satellite alone (its natural decay: issue 44,
    item 5). Code that flies the tape reads :attr:`tape`, which names the missing section."""
    orbit: Orbit
    epoch: Epoch = Field(default_factory=Epoch)
    models: Models = Field(default_factory=Models)
    circuit: Circuit = Field(default_factory=Circuit)
    coating: Coating = Field(default_factory=Coating)
    numerics: Numerics = Field(default_factory=Numerics)
    other_systems: OtherSystems = Field(default_factory=OtherSystems)
    optimization: Optimization = Field(default_factory=Optimization)
    masses: Masses = Field(default_factory=Masses)
    uncertainty: Uncertainty = Field(default_factory=Uncertainty)
    attitude: Attitude = Field(default_factory=Attitude)

    @model_validator(mode="after")
    def _check(self) -> Mission:
        source = self.orbit.start_source
        if self.epoch.start is None and source in (None, "state"):
            if source == "state":
                raise ValueError("epoch.start is missing: a state vector needs its date")
            raise ValueError("epoch.start is missing (it may be left out with orbit.tle)")
        self._check_electrical()
        self._check_uncertainty_keys()
        self._check_attitude()
        if source is None:
            self.check_with_elements()
        return self

    @property
    def tape(self) -> Tether:
        """The mission's tether; a satellite-only mission (no ``[tether]``) raises
        :class:`~baretether.errors.MissionError` naming the section: only its natural decay
        can be run (``deorbit`` runs it)."""
        if self.tether is None:
            from baretether.errors import MissionError, Problem

            raise MissionError("mission", [Problem("tether", NO_TETHER)])
        return self.tether

    def tape_mass_problem(self) -> str | None:
        """A tape heavier than its satellite is not a deorbit kit (and the dynamics, which move
        the satellite's mass M_S alone, do not hold for it): the message naming both masses, or
        None. Checked where the tape flies (:meth:`baretether.mission.context.MissionContext.
        build` and ``baretether validate``), not by the schema: the satellite's natural decay
        flies no tape and is never refused for one (issue 44, item 5)."""
        t = self.tether
        if t is None:
            return None
        inert = t.inert_mass_kg
        tape = t.conductive_mass_kg + inert + t.insulation_mass_kg
        if tape < self.satellite.mass_kg:
            return None
        return (
            f"satellite.mass_kg = {self.satellite.mass_kg:g} kg: the tape ({tape:.3g} kg: "
            f"{t.conductive_mass_kg:.3g} kg conductive, {inert:.3g} kg inert) is heavier "
            "than the satellite it should deorbit (a natural decay, deorbit --natural, flies "
            "no tape)"
        )

    def _check_attitude(self) -> None:
        """The rigid rod librates within an orbit: the averaged models cannot carry it."""
        if self.models.attitude == "rigid" and self.numerics.integrator != "dromo":
            raise ValueError(
                f"models.attitude = 'rigid' needs numerics.integrator = 'dromo' (not "
                f"{self.numerics.integrator!r}): the libration is not orbit-averaged; the "
                "averaged models keep the vertical tether and its growth-rate indicator"
            )
        a = self.attitude
        moved = a.initial_inplane_deg or a.initial_outofplane_deg or a.initial_inplane_rate
        moved = moved or a.initial_outofplane_rate or a.control != "none" or a.tip_mass_kg
        if moved and self.models.attitude != "rigid":
            raise ValueError(
                "the [attitude] inputs act only with models.attitude = 'rigid' (it is "
                f"{self.models.attitude!r})"
            )

    def vertical_overrides(self) -> list[str]:
        """The overrides that make this mission's tether the vertical one (models.attitude and
        every [attitude] input back to its default): for the averaged models, which cannot
        carry the rigid rod (a compliance study, the natural decay beside a run)."""
        if self.models.attitude == "vertical":
            return []
        defaults = Attitude()
        changed = [
            f"attitude.{name}={getattr(defaults, name)!r}"
            for name in type(defaults).model_fields
            if getattr(self.attitude, name) != getattr(defaults, name)
        ]
        return ['models.attitude="vertical"', *(c.replace("'", '"') for c in changed)]

    def _check_uncertainty_keys(self) -> None:
        for key in self.uncertainty.vary:
            section, _, name = key.partition(".")
            model = type(self).model_fields.get(section)
            found = section_model_of(model.annotation) if model is not None else None
            keys = found.model_fields if found is not None else {}
            if not name or section == "uncertainty" or (model is not None and name not in keys):
                raise ValueError(f"uncertainty.vary: {key!r} is not a mission key (section.key)")

    @property
    def start(self) -> datetime:
        """The mission's start (UTC); a resolved mission always has one (an orbit given by a TLE
        takes the TLE's epoch)."""
        if self.epoch.start is None:
            raise ValueError("the mission is not resolved: no epoch.start yet (config.resolve)")
        return self.epoch.start

    def check_with_elements(self) -> None:
        """The checks that need the initial elements (after :func:`baretether.config.resolve`
        for an orbit given by a TLE or a state vector)."""
        target = self.orbit.target_altitude_km
        if target is not None and target <= self.orbit.initial_altitude_km:
            raise ValueError(
                f"orbit.target_altitude_km = {target} km must be above the initial altitude "
                f"({self.orbit.initial_altitude_km:g} km)"
            )

    def optimization_grid_problem(self) -> str | None:
        """What makes the optimization grid impossible (a thickness above a width), or None.
        Only the optimization uses the grid, so only it refuses a mission for it."""
        opt = self.optimization
        widths = (
            opt.width_cm.values()
            if "width" in opt.parameters and opt.width_cm
            else [self.tape.width_cm]
        )
        thicknesses = (
            opt.thickness_um.values()
            if "thickness" in opt.parameters and opt.thickness_um
            else [self.tape.thickness_um]
        )
        if min(thicknesses) < MIN_THICKNESS_UM:
            return (
                f"optimization: the grid has a thickness {min(thicknesses)} µm below "
                f"{MIN_THICKNESS_UM:g} µm, the thinnest tape the current model holds for (its "
                "ohmic law takes the bulk conductivity)"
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
        if t is None:  # the satellite alone: no tape, no circuit flies
            return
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
