"""A deorbit run's trajectory as a CCSDS Orbit Ephemeris Message (OEM, CCSDS 502.0-B-3), in
the KVN text form other tools read (GMAT, Orekit, STK).

The states are the run's written DROMO states (osculating position and velocity, rebuilt from
the history's osculating elements), in km and km/s, epochs in UTC: history.csv's rows, at
``numerics.history_rows_per_day`` (24 a day by default; 0 for every step, 16 an orbit;
mission.cadence). REF_FRAME is TEME: the project's
inertial frame ("GEI" in the mission's words) is the one SGP4 works in, the true equator and
mean equinox of date turned to Earth-fixed by GMST alone (:mod:`baretether.tle`,
:func:`baretether.environment.time.gei_to_ecef`), which is TEME's definition, so the states
are written in the frame they are in, untransformed. OBJECT_NAME and OBJECT_ID come from the
TLE the orbit started from (:func:`object_identity`). The averaged model's history holds mean
elements with no phase of its own: it is not a trajectory and is refused.
"""

from __future__ import annotations

import math
from datetime import UTC, datetime, timedelta
from pathlib import Path

import numpy as np

from baretether.config import mission_from_toml
from baretether.environment.time import elements_to_state
from baretether.io.results import read_history, read_summary

OEM_VERSION = "3.0"


def object_identity(mission, run_name: str) -> tuple[str, str, str | None]:
    """(OBJECT_NAME, OBJECT_ID, NORAD number) of a run's object: the name line of the TLE its
    orbit started from (else the run's name), and ``orbit.object_id``, the international
    designator CCSDS recommends for OBJECT_ID (given, or resolved from the TLE or the OMM file:
    else "UNKNOWN", an orbit from elements or a state)."""
    from baretether.tle import parse_tle

    given = mission.orbit.object_id
    if not mission.orbit.tle:
        return run_name, given or "UNKNOWN", None
    tle = parse_tle(mission.orbit.tle)
    return (
        tle.name or run_name,
        given or tle.international_designator or "UNKNOWN",
        tle.catalogue_number,
    )


class NotATrajectoryError(ValueError):
    """The run's history is not a trajectory (an averaged run): the message says why."""


def oem_text(folder: Path, created: datetime | None = None) -> str:
    """The OEM (KVN) of the run in ``folder``. Raises NotATrajectoryError for an averaged run."""
    folder = Path(folder)
    summary = read_summary(folder)
    if summary.get("integrator") != "dromo":
        raise NotATrajectoryError(
            f"{folder.name} ran the {summary.get('integrator')} model: its history is of mean "
            "elements, not a trajectory; an OEM needs a DROMO run (numerics.integrator = "
            '"dromo")'
        )
    mission = mission_from_toml((folder / "mission.toml").read_text())
    h = read_history(folder)
    start = mission.start.astimezone(UTC)
    rows = []
    for k in range(len(h["time_s"])):
        r, v = elements_to_state(
            float(h["semi_major_axis_km"][k]) * 1e3,
            float(h["eccentricity"][k]),
            math.radians(float(h["inclination_deg"][k])),
            math.radians(float(h["raan_deg"][k])),
            math.radians(float(h["arg_perigee_deg"][k])),
            math.radians(float(h["true_anomaly_deg"][k])),
        )
        when = start + timedelta(seconds=float(h["time_s"][k]))
        rows.append((when, np.asarray(r) / 1e3, np.asarray(v) / 1e3))
    rows = _increasing(rows)
    object_name, object_id, norad = object_identity(mission, folder.name)
    created = (created or datetime.now(UTC)).astimezone(UTC)
    lines = [
        f"CCSDS_OEM_VERS = {OEM_VERSION}",
        f"CREATION_DATE = {_time(created)}",
        "ORIGINATOR = baretether",
        "",
        "META_START",
        f"OBJECT_NAME = {object_name}",
        f"OBJECT_ID = {object_id}",
        "CENTER_NAME = EARTH",
        "REF_FRAME = TEME",
        "TIME_SYSTEM = UTC",
        f"START_TIME = {_time(rows[0][0])}",
        f"STOP_TIME = {_time(rows[-1][0])}",
        "META_STOP",
        "",
        "COMMENT position [km] and velocity [km/s], osculating, from a baretether DROMO run",
        *([f"COMMENT NORAD catalogue number {norad}"] if norad else []),
    ]
    for when, r, v in rows:
        lines.append(
            f"{_time(when)} {r[0]:.6f} {r[1]:.6f} {r[2]:.6f} {v[0]:.9f} {v[1]:.9f} {v[2]:.9f}"
        )
    return "\n".join(lines) + "\n"


def _increasing(rows: list) -> list:
    """The rows with strictly increasing epochs (an OEM's rule; the history's first saved row
    can repeat the initial time)."""
    out = [rows[0]]
    for row in rows[1:]:
        if row[0] > out[-1][0]:
            out.append(row)
    return out


def _time(when: datetime) -> str:
    return when.strftime("%Y-%m-%dT%H:%M:%S.%f")
