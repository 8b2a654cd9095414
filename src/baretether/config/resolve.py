"""Resolution: what a validated mission names, read and converted, into a new Mission.

Validation (the schema, :mod:`baretether.config.mission`) checks what the mission file says and
reads nothing. :func:`resolve` then does the work that needs files, SGP4 or a frame conversion:

- the orbit: a TLE (given, or from a catalogue file) is propagated by SGP4 to the epoch (which
  defaults to the TLE's), a state vector (GEI/TEME, or Earth-fixed turned to GEI) becomes the
  initial elements; the checks that need the elements run then;
- the files: the debris table and a user's space-weather file must be readable, and the
  space-weather file is parsed (its span bounds the epoch);
- the epoch against the solar-activity record's span.

It never changes the mission it is given: it returns a new one (``model_copy(update=...)``).
Errors come out as :class:`~baretether.errors.MissionError` naming the field.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from datetime import datetime
from functools import lru_cache
from typing import Any

from baretether.config.fields import file_fields
from baretether.config.mission import Mission
from baretether.config.orbit import Orbit
from baretether.environment.solar_levels import SpaceWeatherError, record_span
from baretether.errors import MissionError, Problem
from baretether.user_files import UserFileError, check_file


def resolve(mission: Mission, source: str = "<mission>") -> Mission:
    """The mission with its orbit's elements and epoch derived and its files checked (module
    doc); ``source`` names the mission in error messages."""
    try:
        mission = _resolve_orbit(mission)
        mission.check_with_elements()
    except _FieldError as exc:
        raise MissionError(source, [Problem(exc.field, exc.message)]) from None
    except ValueError as exc:
        raise MissionError(source, [Problem("orbit", str(exc))]) from None
    problems = _file_problems(mission)
    if not problems:
        problems = _drag_history_problems(mission) + _debris_table_problems(mission)
        problems += _solar_span_problems(mission)
    if problems:
        raise MissionError(source, problems)
    return mission


class _FieldError(ValueError):
    def __init__(self, field: str, message: str):
        super().__init__(message)
        self.field, self.message = field, message


def _resolve_orbit(mission: Mission) -> Mission:
    """The epoch and the initial elements of an orbit given by a TLE or a state vector (SGP4 to
    the epoch; TEME used as the project's GEI, see :mod:`baretether.tle`)."""
    orbit, source = mission.orbit, mission.orbit.start_source
    if source is None:
        return mission
    if source == "state":
        r: Any = [1e3 * x for x in orbit.position_km or ()]
        v: Any = [1e3 * x for x in orbit.velocity_km_s or ()]
        if orbit.state_frame == "ecef":
            r, v = earth_fixed_to_gei(r, v, mission.start)
        return mission.model_copy(update={"orbit": _with_state(orbit, r, v, "orbit")})
    if source == "omm_file":
        return _resolve_omm(mission)
    from baretether.tle import parse_tle, read_tle_file, teme_state

    try:
        if source == "tle":
            tle = parse_tle(orbit.tle or [])
        else:
            norad = str(orbit.norad_id) if orbit.norad_id is not None else None
            tle = read_tle_file(orbit.tle_file or "", norad)
    except ValueError as exc:
        raise _FieldError(f"orbit.{source}", str(exc)) from None
    epoch = mission.epoch
    start = epoch.start if epoch.start is not None else tle.epoch
    if epoch.start is None:
        epoch = epoch.model_copy(update={"start": start})
    try:
        r, v = teme_state(tle, start)
    except ValueError as exc:
        raise _FieldError(f"orbit.{source}", str(exc)) from None
    # the resolved mission carries the TLE itself (a run folder needs no catalogue file)
    # (with its name line, when it has one: the OEM's OBJECT_NAME)
    lines = [tle.line1, tle.line2] if tle.name is None else [tle.name, tle.line1, tle.line2]
    carried = orbit.model_copy(
        update={"tle": lines, "tle_file": None, "norad_id": None,
                "object_id": orbit.object_id or tle.international_designator}
    )  # fmt: skip
    return mission.model_copy(
        update={"orbit": _with_state(carried, r, v, f"orbit.{source}"), "epoch": epoch}
    )


def _resolve_omm(mission: Mission) -> Mission:
    """An orbit from an OMM file: SGP4 from the object's latest element set to the epoch (which
    defaults to the set's); the resolved mission carries the state it gave (TEME), so a run
    folder needs no OMM file."""
    from baretether.tle import cospar_designator, omm_satellite, satellite_state

    orbit = mission.orbit
    norad = str(orbit.norad_id) if orbit.norad_id is not None else None
    try:
        sat, set_epoch = omm_satellite(orbit.omm_file or "", norad)
        epoch = mission.epoch
        start = epoch.start if epoch.start is not None else set_epoch
        r, v = satellite_state(sat, start, f"the OMM element set of {set_epoch:%Y-%m-%d}")
    except ValueError as exc:
        raise _FieldError("orbit.omm_file", str(exc)) from None
    if epoch.start is None:
        epoch = epoch.model_copy(update={"start": start})
    carried = orbit.model_copy(
        update={
            "omm_file": None,
            "norad_id": None,
            "position_km": [float(x) / 1e3 for x in r],
            "velocity_km_s": [float(x) / 1e3 for x in v],
            "state_frame": "teme",
            # the object's designator (the OEM's OBJECT_ID), which the state alone loses
            "object_id": orbit.object_id or cospar_designator(sat.intldesg),
        }
    )
    return mission.model_copy(
        update={"orbit": _with_state(carried, r, v, "orbit.omm_file"), "epoch": epoch}
    )


def _with_state(orbit: Orbit, r: Any, v: Any, field: str) -> Orbit:
    """``orbit.with_state``, its refusal named by ``field``."""
    try:
        return orbit.with_state(r, v)
    except ValueError as exc:
        raise _FieldError(field, str(exc)) from None


def earth_fixed_to_gei(r: list[float], v: list[float], when: datetime) -> tuple[Any, Any]:
    """An Earth-fixed state at ``when`` in GEI: r = R₃(−θ) r_E, v = R₃(−θ)(v_E + ω_E × r_E)."""
    import numpy as np

    from baretether.constants import EARTH_ROTATION_RAD_S
    from baretether.environment.time import ecef_to_gei, seconds_since_j2000

    t = seconds_since_j2000(when)
    r_e, v_e = np.asarray(r, dtype=float), np.asarray(v, dtype=float)
    v_inertial = v_e + np.cross([0.0, 0.0, EARTH_ROTATION_RAD_S], r_e)
    return np.asarray(ecef_to_gei(r_e, t)), np.asarray(ecef_to_gei(v_inertial, t))


def _file_problems(mission: Mission) -> list[Problem]:
    """Every file the mission still names (tables, histories) checked by the guarded reader
    without opening it: a regular file within its size cap (and, on a server, inside the
    project); the message never says more about a path the reader refuses."""
    problems = []
    for dotted, kind in file_fields(Mission):
        section, key = dotted.split(".")
        path = getattr(getattr(mission, section), key)
        if path is None:
            continue
        try:
            check_file(path, kind)
        except UserFileError as exc:
            problems.append(Problem(dotted, str(exc)))
    return problems


def _drag_history_problems(mission: Mission) -> list[Problem]:
    """A drag history is read now (its element sets checked, SGP4 at each epoch: milliseconds),
    so a mission that validates has a history the drag fit can use."""
    s = mission.satellite
    if s.drag_history_file is None:
        return []
    from baretether.tle import read_element_history

    norad = str(s.drag_history_norad_id) if s.drag_history_norad_id is not None else None
    try:
        _read_once(s.drag_history_file, read_element_history, s.drag_history_file, norad)
    except ValueError as exc:
        return [Problem("satellite.drag_history_file", str(exc))]
    return []


def _debris_table_problems(mission: Mission) -> list[Problem]:
    """A debris table is read now (a few kB), so a mission that validates can be flown: a table
    that is not one is refused here, naming the line, not at the first cut-rate evaluation."""
    models = mission.models
    if models.debris_table is None:
        return []
    from baretether.environment.debris import build_flux_model

    try:
        _read_once(models.debris_table, build_flux_model, models.debris, models.debris_table)
    except ValueError as exc:  # FluxTableError, and the guarded reader's refusals
        return [Problem("models.debris_table", str(exc))]
    return []


def _read_once(path: str, reader: Callable[..., Any], *args: str | None) -> None:
    """``reader(*args)`` for its check, once per version of the file ``path``: every case of a
    batch resolves its mission again (``with_overrides``) and must not parse the same file
    again. :func:`_file_problems` has checked the file (kind, size, confinement) before, on
    every resolve: only the parse is skipped."""
    info = os.stat(path)
    _parsed_ok(reader, args, (info.st_mtime_ns, info.st_size))


@lru_cache(maxsize=32)
def _parsed_ok(reader: Callable[..., Any], args: tuple[str | None, ...], stamp: tuple) -> None:
    reader(*args)  # raises for a bad file (not cached: the mission is refused anyway)


def _solar_span_problems(mission: Mission) -> list[Problem]:
    """With the record, the epoch must lie in the span of the record + predictions + synthetic
    cycle; a user's space-weather file is read (and checked) here."""
    models = mission.models
    if not models.uses_record:
        return []
    first, last = record_span()
    if models.space_weather_file is not None:
        from baretether.environment.solar import drivers_from_record_file

        try:
            drivers = drivers_from_record_file(models.space_weather_file)
        except SpaceWeatherError as exc:
            return [Problem("models.space_weather_file", str(exc))]
        first = drivers.first_day
    day = mission.start.date()
    if first <= day <= last:
        return []
    return [
        Problem(
            "epoch.start",
            f"{day.isoformat()} is outside the solar-activity record's span "
            f"({first.isoformat()} to {last.isoformat()}: observed, predicted, then the "
            "synthetic cycle); give models.solar_activity = 'mean' (or 'low', 'high') or "
            "explicit models.f107 and models.ap for this epoch",
        )
    ]
