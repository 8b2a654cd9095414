"""The mission file: schema (pydantic v2), TOML in and out, ``--set`` overrides, validation and
resolution.

A mission file is TOML with the sections ``[satellite]``, ``[tether]``, ``[orbit]``, ``[epoch]``,
``[models]``, ``[circuit]``, ``[coating]``, ``[numerics]``, ``[other_systems]``, ``[masses]``,
``[optimization]``, ``[uncertainty]`` and ``[attitude]``; together they hold every input of BETsMA's
optimization and deorbiting modules (manual §0.6.2) and of the studies over them. Keys carry
their unit in their name (``length_km``, ``hc_potential_drop_V``); inside the code everything is
SI, through the ``*_m``/``*_s`` properties of the sections.

Every field has a range; unknown keys are errors (a typo must not be silently ignored). All user
errors come out as one :class:`~baretether.errors.MissionError`.

Two steps, kept apart: *validation* (the schema: :mod:`.sections`, :mod:`.orbit`,
:mod:`.models`, :mod:`.circuit`, :mod:`.numerics`, :mod:`.study`, :mod:`.mission`) reads no
file; *resolution* (:func:`resolve`) reads what the mission names (TLEs, catalogue and
space-weather files), runs SGP4 and converts frames, and returns a new Mission. The loaders
(:mod:`.toml_io`) do both; validated models are frozen.
"""

from baretether.config.attitude import Attitude
from baretether.config.circuit import Circuit, Coating
from baretether.config.fields import section_model_of
from baretether.config.limits import ALTITUDE_MAX_KM, ALTITUDE_MIN_KM, EPOCH_MAX, EPOCH_MIN
from baretether.config.mission import Mission
from baretether.config.models import Models
from baretether.config.numerics import DEFAULT_SAVE_EVERY, DEFAULT_STEP, STEP_RANGE, Numerics
from baretether.config.orbit import ORBIT_ELEMENT_FIELDS, Orbit
from baretether.config.resolve import resolve
from baretether.config.sections import Epoch, Masses, OtherSystems, Satellite, Tether
from baretether.config.study import (
    OPTIMIZATION_KEYS,
    Distribution,
    Optimization,
    ParameterRange,
    Uncertainty,
)
from baretether.config.toml_io import (
    apply_overrides,
    load_mission,
    mission_from_dict,
    mission_from_toml,
    mission_to_dict,
    mission_to_toml,
    parse_override,
    with_overrides,
)

__all__ = [
    "ALTITUDE_MAX_KM",
    "ALTITUDE_MIN_KM",
    "DEFAULT_SAVE_EVERY",
    "DEFAULT_STEP",
    "EPOCH_MAX",
    "EPOCH_MIN",
    "OPTIMIZATION_KEYS",
    "ORBIT_ELEMENT_FIELDS",
    "STEP_RANGE",
    "Attitude",
    "Circuit",
    "Coating",
    "Distribution",
    "Epoch",
    "Masses",
    "Mission",
    "Models",
    "Numerics",
    "Optimization",
    "Orbit",
    "OtherSystems",
    "ParameterRange",
    "Satellite",
    "Tether",
    "Uncertainty",
    "apply_overrides",
    "load_mission",
    "mission_from_dict",
    "mission_from_toml",
    "mission_to_dict",
    "mission_to_toml",
    "parse_override",
    "resolve",
    "section_model_of",
    "with_overrides",
]
