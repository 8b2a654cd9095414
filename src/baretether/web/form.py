"""The mission form of the web page: its sections and fields, each from the mission schema
(:mod:`baretether.config`): type, unit, default, allowed range, doc, a label for people and
whether it is an advanced field (folded on the page until opened or set)."""

from __future__ import annotations

import re
import typing
from typing import Any

from baretether.config import Mission

SECTIONS_BOTH = ("satellite", "tether", "orbit", "epoch", "models", "circuit")
SECTIONS_OPTIMIZE = (*SECTIONS_BOTH, "optimization")
"""The Optimization tab's sections."""
SECTIONS_DEORBIT = (*SECTIONS_BOTH, "coating", "numerics", "attitude", "other_systems", "masses")
"""The Deorbiting tab's sections."""
SECTIONS_STUDY = (*SECTIONS_DEORBIT, "uncertainty")
"""The Studies tab's sections (a scan, a Monte Carlo, a compliance study): the deorbit's and
the Monte Carlo inputs."""
LABELS = {
    # where the doc's first phrase is not a name for the field (the key stays its tooltip)
    "satellite.drag_history_file": "Drag history file (element sets)",
    "satellite.drag_history_norad_id": "NORAD number in the drag history",
    "tether.material": "Conductor material",
    "tether.hollow_cathodes": "Hollow cathodes",
    "tether.inert_length_ratio": "Inert length / conductive length",
    "tether.insulation_thickness_um": "Insulating film thickness",
    "tether.deployment": "Deployment direction",
    "tether.anode_radius_m": "Spherical anode radius",
    "orbit.final_altitude_km": "Final perigee altitude",
    "orbit.target_altitude_km": "Reboost target altitude",
    "orbit.apogee_altitude_km": "Initial apogee altitude",
    "orbit.altitude_km": "Initial altitude (circular orbit)",
    "orbit.tle": "Two-line element set",
    "orbit.tle_file": "TLE catalogue file",
    "orbit.omm_file": "OMM file (CelesTrak CSV, JSON, XML)",
    "orbit.norad_id": "NORAD catalogue number",
    "orbit.state_frame": "Frame of the state vector",
    "orbit.object_id": "International designator (COSPAR)",
    "epoch.start": "Start (ISO 8601)",
    "models.debris_table": "Debris flux table file",
    "models.solar_activity": "Solar activity",
    "models.solar_forecast": "Solar forecast after the record",
    "models.solar_cycle_amplitudes_sfu": "Future cycles' peak F10.7",
    "models.solar_cycle_lengths_years": "Future cycles' lengths",
    "models.space_weather_file": "Space-weather file (CelesTrak)",
    "models.electron_temperature_K": "Electron temperature T_e",
    "models.ion_temperature_K": "Ion temperature T_i",
    "circuit.element": "Circuit element",
    "circuit.mode": "Circuit mode",
    "circuit.max_current_A": "Emitter current cap",
    "circuit.emitter_duty_cycle": "Emitter duty cycle",
    "circuit.emitter_sunlight_only": "Emitter in sunlight only",
    "circuit.keep_altitude_km": "Altitude kept (active mode)",
    "coating.richardson_factor": "Richardson constant factor",
    "coating.photoemission_A_m2": "Photoemission current density",
    "numerics.integrator": "Integrator",
    "numerics.step": "Step (Δσ for DROMO [rad]; longest Δt [s] averaged)",
    "numerics.stop": "Stop at",
    "numerics.save_every": "Save every N steps",
    "numerics.history_rows_per_day": "History rows a day (0: every saved row)",
    "attitude.tip_mass_kg": "Tip mass",
    "attitude.initial_inplane_deg": "Initial in-plane angle θ",
    "attitude.initial_outofplane_deg": "Initial out-of-plane angle φ",
    "attitude.initial_inplane_rate": "Initial in-plane rate dθ/dM",
    "attitude.initial_outofplane_rate": "Initial out-of-plane rate dφ/dM",
    "attitude.control": "Attitude control",
    "attitude.switch_angle_deg": "Switch threshold angle",
    "attitude.switch_energy_fraction": "Switch threshold energy fraction",
    "uncertainty.seed": "Random seed",
    "uncertainty.vary": "Uncertain inputs (a distribution per mission key)",
    "uncertainty.solar_cycles": "Draw the future solar cycles",
    "uncertainty.cuts": "Draw the tape's cuts",
    "uncertainty.deployment_failure_probability": "Deployment failure probability",
    "uncertainty.emitter_failure_rate_per_year": "Hollow-cathode failure rate",
    "uncertainty.plasma_density_sigma": "σ of ln n_e (ionosphere model error)",
    "uncertainty.air_density_sigma": "σ of ln ρ (thermosphere model error)",
}
"""Labels written here; the others are the doc's first phrase (up to a bracket, a colon, a
semicolon or a sentence's end)."""

ADVANCED_SECTIONS = ("numerics", "masses", "other_systems", "coating", "attitude")
"""Sections folded as a whole: integrator settings, mass-law coefficients, the bus, the LWT
coating, the rigid tether."""

ADVANCED = {
    # material constants, the inert segment, insulation, alternative orbit inputs, model details
    *(f"tether.{k}" for k in ("material", "density_kg_m3", "conductivity_S_m", "inert_length_ratio",
                               "inert_density_kg_m3", "inert_width_cm", "inert_thickness_um",
                               "insulated_length_km", "insulation_thickness_um",
                               "insulation_density_kg_m3", "deployment", "anode_radius_m")),
    *(f"satellite.{k}" for k in ("drag_history_file", "drag_history_norad_id")),
    *(f"orbit.{k}" for k in ("tle", "tle_file", "omm_file", "norad_id", "position_km",
                              "velocity_km_s", "state_frame", "object_id", "target_altitude_km",
                              "raan_deg",
                              "arg_perigee_deg", "true_anomaly_deg")),
    *(f"models.{k}" for k in ("ion_collection", "ion_mass_amu", "debris_table", "f107", "f107a",
                               "ap", "debris_flux_scale", "solar_flux_scale",
                               "solar_cycle_amplitudes_sfu", "solar_cycle_lengths_years",
                               "space_weather_file", "topside", "electron_temperature_K",
                               "ion_temperature_K")),
    *(f"circuit.{k}" for k in ("max_current_A", "emitter_duty_cycle", "emitter_period_s",
                                "emitter_sunlight_only", "keep_altitude_km")),
}  # fmt: skip
"""Fields folded inside their section ("more ..."): rarely changed from their defaults."""


KEY_UNITS = (("_kg_per_kW", "kg/kW"), ("_Wh_per_kg", "Wh/kg"), ("_kg", "kg"), ("_sccm", "sccm"))
"""Unit suffixes of the mass-law keys, most specific first."""


def field_label(section: str, name: str, doc: str, unit: str) -> str:
    """A field's label: :data:`LABELS`' or the doc's first phrase, then its unit in brackets
    ("Hollow-cathode potential drop |ΔV_HC| [V]"); a mass-law coefficient by its key."""
    key = f"{section}.{name}"
    if key in LABELS:
        text = LABELS[key]
    elif section == "masses" or not doc:  # the key's words, its unit suffix as the unit
        for suffix, suffix_unit in KEY_UNITS:
            if name.endswith(suffix):
                name, unit = name.removesuffix(suffix), unit or suffix_unit
                break
        text = name.replace("hc_", "hollow-cathode ").replace("_", " ").capitalize()
    else:
        text = re.split(r" \(|; |: |\. ", doc, maxsplit=1)[0]
    return f"{text} [{unit}]" if unit else text


def form_schema() -> dict[str, Any]:
    """Sections and fields of the mission form: type, unit, default, allowed values, doc,
    label and whether the field is advanced."""
    from pydantic import BaseModel

    from baretether.config import section_model_of

    sections = {}
    for section, info in Mission.model_fields.items():
        model = section_model_of(info.annotation)
        assert model is not None
        fields = []
        for name, f in model.model_fields.items():
            extra = f.json_schema_extra if isinstance(f.json_schema_extra, dict) else {}
            annotation = f.annotation
            kind, choices = _kind(annotation)
            sub = section_model_of(annotation)
            default = None if f.is_required() else f.get_default(call_default_factory=True)
            if isinstance(default, BaseModel):
                default = default.model_dump()
            spec = {
                "name": name,
                "label": field_label(
                    section, name, f.description or "", str(extra.get("unit", ""))
                ),
                "advanced": section in ADVANCED_SECTIONS or f"{section}.{name}" in ADVANCED,
                "kind": "range" if sub and kind != "vary" else kind,
                "choices": choices,
                "unit": extra.get("unit", ""),
                "doc": f.description or "",
                "required": f.is_required(),
                "default": default,
                "allowed": _allowed(f),
            }
            if kind == "vary":  # a distribution per mission key: the entry's own fields
                spec["entry"] = _entry_fields(sub)
            fields.append(spec)
        sections[section] = fields
    return {
        "sections": sections,
        "optimize": SECTIONS_OPTIMIZE,
        "deorbit": SECTIONS_DEORBIT,
        "study": SECTIONS_STUDY,
        "numeric_keys": numeric_keys(),
    }


def _entry_fields(model: Any) -> list[dict[str, Any]]:
    """The fields of one entry of a mapping field ([uncertainty.vary]'s distribution): name,
    kind, choices, whether required."""
    entry = []
    for name, f in model.model_fields.items():
        kind, choices = _kind(f.annotation)
        entry.append({"name": name, "kind": kind, "choices": choices, "required": f.is_required()})
    return entry


def numeric_keys() -> list[str]:
    """Every mission key holding a number (``section.key``): what a scan scans and a Monte
    Carlo draws (the page's list of keys)."""
    from baretether.config import section_model_of

    keys = []
    for section, info in Mission.model_fields.items():
        model = section_model_of(info.annotation)
        if model is None or section == "uncertainty":
            continue
        for name, f in model.model_fields.items():
            if _kind(f.annotation)[0] == "number":
                keys.append(f"{section}.{name}")
    return keys


def _allowed(field) -> str:
    """The field's range as text (e.g. '> 0, ≤ 100'), from its pydantic constraints."""
    words = []
    for item in field.metadata:
        for attr, sign in (("gt", ">"), ("ge", "≥"), ("lt", "<"), ("le", "≤")):
            value = getattr(item, attr, None)
            if value is not None:
                words.append(f"{sign} {value:g}")
    return ", ".join(words)


def _kind(annotation) -> tuple[str, list]:
    origin = typing.get_origin(annotation)
    args = typing.get_args(annotation)
    if origin is dict:  # a section per key ([uncertainty.vary])
        return "vary", []
    if origin is typing.Literal:
        return "choice", list(args)
    if origin is list:
        literal = bool(args) and typing.get_origin(args[0]) is typing.Literal
        inner = typing.get_args(args[0]) if literal else ()
        # a list of given choices (checkboxes), or a free list (TLE lines, a vector) as JSON
        return ("multi", list(inner)) if inner else ("list", [])
    if args:  # Optional[...] / unions
        for arg in args:
            if arg is not type(None):
                return _kind(arg)
    if annotation is bool:
        return "bool", []
    if annotation in (int, float):
        return "number", []
    return "text", []
