"""Two-line element sets: checked line by line with clear errors, and the satellite's state at a
date by SGP4 (the ``sgp4`` package: Vallado's reference implementation, WGS-72 as the TLEs are
fitted with).

Frames. SGP4 gives positions in TEME (the true equator and the mean equinox of the TLE's epoch).
The project's inertial frame is turned into the Earth-fixed one by the Greenwich mean sidereal
angle alone (:func:`baretether.environment.time.gei_to_ecef`), which is TEME's own definition of
its rotation to the pseudo-Earth-fixed frame (Vallado et al., *Revisiting Spacetrack Report #3*,
AIAA 2006-6753, §'TEME'), so the TEME state is used as it is. What that neglects: polar motion
(≤ 0.3″, ~10 m), and the difference between the equinoxes of the TLE's epoch and of later dates
within one run (precession, 50″ a year), which moves the Sun and the inertial axes by less than
0.01° a year — far below what the averaged environment resolves.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from datetime import UTC, datetime, timedelta
from pathlib import Path
from typing import Any

import numpy as np

from baretether.user_files import read_text

LINE_LENGTH = 69
SGP4_ERRORS = {
    1: "the mean eccentricity left [0, 1)",
    2: "the mean motion went negative",
    3: "the perturbed eccentricity left [0, 1)",
    4: "the semi-latus rectum went negative",
    5: "the epoch elements are sub-orbital",
    6: "the satellite has decayed",
}
"""sgp4's error codes (sgp4.api.SGP4_ERRORS), worded for a mission engineer."""


@dataclass(frozen=True)
class TwoLineElements:
    """A checked TLE: its two lines (and the name line of a three-line set, if any)."""

    line1: str
    line2: str
    name: str | None = None

    @property
    def catalogue_number(self) -> str:
        """The NORAD catalogue number (columns 3–7, Alpha-5 letters kept)."""
        return self.line1[2:7].strip()

    @property
    def international_designator(self) -> str | None:
        """The COSPAR international designator as CCSDS writes it (``OBJECT_ID``: launch year,
        launch number, piece, "1998-067A") from columns 10–17 ("98067A"; two-digit years 57–99
        are 19xx, as the epoch's); None when the TLE leaves them blank."""
        return cospar_designator(self.line1[9:17])

    @property
    def epoch(self) -> datetime:
        """The TLE's epoch (UTC): two-digit year (57–99: 19xx) and fractional day of year."""
        year = int(self.line1[18:20])
        year += 1900 if year >= 57 else 2000
        day = float(self.line1[20:32])
        start = datetime(year, 1, 1, tzinfo=UTC)
        # microseconds: the TLE gives the day to 1e-8 (≈ 1 ms)
        return start + timedelta(microseconds=round((day - 1.0) * 86400e6))


def cospar_designator(field: str) -> str | None:
    """A TLE's (or sgp4's ``intldesg``) designator "03049A" as CCSDS writes it, "2003-049A"
    (two-digit years 57–99 are 19xx); None when it is blank or not one."""
    field = field.strip()
    if len(field) < 6 or not field[:5].isdigit():
        return None
    year = int(field[:2])
    return f"{year + (1900 if year >= 57 else 2000)}-{field[2:5]}{field[5:]}"


def checksum(line: str) -> int:
    """The TLE checksum: the sum of the digits of columns 1–68, minus signs counting 1, mod 10."""
    return sum(int(c) if c.isdigit() else 1 if c == "-" else 0 for c in line[:68]) % 10


def parse_tle(lines: list[str] | tuple[str, ...] | str) -> TwoLineElements:
    """Check a TLE (two lines, or three with a name line first; or one text of them) and return
    it. Raises ValueError naming the line, the column and what was expected."""
    if isinstance(lines, str):
        lines = lines.splitlines()
    rows = [str(line).rstrip() for line in lines if str(line).strip()]
    name = None
    if len(rows) == 3:
        name = rows[0].removeprefix("0 ").strip()
        rows = rows[1:]
    if len(rows) != 2:
        raise ValueError(f"a TLE has 2 lines (or 3 with a name line first), got {len(rows)}")
    for number, line in enumerate(rows, start=1):
        if len(line) != LINE_LENGTH:
            raise ValueError(
                f"line {number} has {len(line)} characters; a TLE line has {LINE_LENGTH}: {line!r}"
            )
        if line[0] != str(number) or line[1] != " ":
            raise ValueError(f"line {number} must start with '{number} ', got {line[:2]!r}")
        if not line[68].isdigit():
            raise ValueError(f"line {number}: column 69 must be the checksum digit")
        if checksum(line) != int(line[68]):
            raise ValueError(
                f"line {number}: its checksum digit (column 69) is {line[68]}, but its columns "
                f"1–68 give {checksum(line)} (a mistyped or truncated TLE)"
            )
    if rows[0][2:7] != rows[1][2:7]:
        raise ValueError(
            f"the lines are of different satellites: {rows[0][2:7].strip()!r} and "
            f"{rows[1][2:7].strip()!r}"
        )
    _check_epoch_field(rows[0])
    tle = TwoLineElements(rows[0], rows[1], name)
    _satrec(tle)  # sgp4's own reading of the fields
    return tle


def _check_epoch_field(line1: str) -> None:
    """Columns 19–32 of line 1: a two-digit year and a day of that year in [1, days + 1)
    (sgp4 takes day 400 as a date in the next year without a word)."""
    try:
        year, day = int(line1[18:20]), float(line1[20:32])
    except ValueError:
        raise ValueError(
            f"line 1: columns 19–32 must be the epoch (YYDDD.DDDDDDDD), got {line1[18:32]!r}"
        ) from None
    year += 1900 if year >= 57 else 2000
    days = 366 if year % 4 == 0 and (year % 100 != 0 or year % 400 == 0) else 365
    if not 1.0 <= day < days + 1.0:
        raise ValueError(
            f"line 1: the epoch's day of year is {day:g}; {year} has days 1 to {days} "
            f"(columns 21–32 must be in [1, {days + 1}))"
        )


def read_tle_file(path: str | Path, catalogue_number: str | None = None) -> TwoLineElements:
    """The TLE of ``catalogue_number`` in a NORAD catalogue file (two- or three-line sets), or
    the file's only TLE. Raises ValueError (unreadable file, number absent, several TLEs and no
    number given)."""
    text = read_text(path, "element-set file")  # guarded: a regular file, size-capped
    rows = [line.rstrip() for line in text.splitlines() if line.strip()]
    sets = []
    for k, line in enumerate(rows):
        if line.startswith("1 ") and k + 1 < len(rows) and rows[k + 1].startswith("2 "):
            named = k > 0 and not rows[k - 1].startswith(("1 ", "2 "))
            sets.append([rows[k - 1], line, rows[k + 1]] if named else [line, rows[k + 1]])
    if not sets:
        raise ValueError(f"{path} holds no TLE (lines starting '1 ' and '2 ')")
    if catalogue_number is None:
        if len(sets) > 1:
            raise ValueError(f"{path} holds {len(sets)} TLEs: give orbit.norad_id to choose one")
        return parse_tle(sets[0])
    wanted = str(catalogue_number).strip().lstrip("0")
    for lines in sets:
        if lines[-2][2:7].strip().lstrip("0") == wanted:
            return parse_tle(lines)
    raise ValueError(f"{path} holds no TLE of catalogue number {catalogue_number}")


def _satrec(tle: TwoLineElements):
    from sgp4.api import WGS72, Satrec

    sat = Satrec.twoline2rv(tle.line1, tle.line2, WGS72)
    if sat.error:
        raise ValueError(f"sgp4 cannot use this TLE: {SGP4_ERRORS.get(sat.error, sat.error)}")
    return sat


def teme_state(tle: TwoLineElements, when: datetime) -> tuple[np.ndarray, np.ndarray]:
    """(r [m], v [m/s]) in TEME at ``when`` (UTC) by SGP4. Raises ValueError when SGP4 fails
    (e.g. the satellite has decayed before that date)."""
    source = f"this TLE (epoch {tle.epoch:%Y-%m-%dT%H:%M:%SZ})"
    return satellite_state(_satrec(tle), when, source)


@dataclass(frozen=True)
class ElementSet:
    """One element set of an object's history: its catalogue number, its epoch (UTC) and the
    SGP4 state at that epoch (TEME, taken as GEI: module doc) [m, m/s]."""

    catalogue_number: str
    epoch: datetime
    position_m: tuple[float, float, float]
    velocity_m_s: tuple[float, float, float]


def read_element_history(path: str | Path, catalogue_number: str | None = None) -> list[ElementSet]:
    """The element sets of one object in ``path``: TLEs (two- or three-line sets) or CelesTrak's
    OMM as CSV, JSON or XML (read by sgp4.omm), sorted by epoch (a repeated epoch keeps the set
    listed last). With several objects in the file, ``catalogue_number`` chooses one. Raises
    ValueError with one line for: an unreadable file, no element set, mixed objects (and no
    number given), fewer than two epochs, an object already decayed at an epoch."""
    return _history(_sets_of_one_object(path, catalogue_number, omm_only=False), str(path))


def tle_history(lines: Sequence[str], source: str = "element sets") -> list[ElementSet]:
    """The history of the TLE ``lines`` (line pairs of one object, in epoch order), checked as
    :func:`read_element_history` checks a file; ``source`` names them in errors."""
    try:
        sats = _tle_satrecs("\n".join(lines))
    except ValueError as exc:
        raise ValueError(f"{source}: {exc}") from None
    if not sats:
        raise ValueError(f"{source} holds no element set (TLE line pairs)")
    if len({n.lstrip("0") for n, _ in sats}) > 1:
        raise ValueError(f"{source} mixes objects: one object's element sets are fitted")
    return _history(sats, source)


def _history(sats: list[tuple[str, Any]], path: str) -> list[ElementSet]:
    """The element sets of ``sats`` (one object), each SGP4's state at its own epoch, sorted by
    epoch (a catalogue's history may list them in any order); of sets with the same epoch (to
    the second: a re-issued set) the one listed last is kept."""
    by_epoch: dict[int, ElementSet] = {}
    for k, (number, sat) in enumerate(sats):
        code, r_km, v_km_s = sat.sgp4(sat.jdsatepoch, sat.jdsatepochF)
        epoch = _jd_datetime(sat.jdsatepoch, sat.jdsatepochF)
        if code:
            raise ValueError(
                f"{path}: element set {k + 1} (epoch {epoch:%Y-%m-%d}): SGP4 fails at its own "
                f"epoch: {SGP4_ERRORS.get(code, code)}"
            )
        r = tuple(1e3 * x for x in r_km)
        v = tuple(1e3 * x for x in v_km_s)
        by_epoch[round(epoch.timestamp())] = ElementSet(number, epoch, r, v)
    history = [by_epoch[key] for key in sorted(by_epoch)]
    if len(history) < 2:
        raise ValueError(
            f"{path}: one epoch of object {history[0].catalogue_number}; a fit needs two or more"
        )
    return history


def omm_satellite(path: str | Path, catalogue_number: str | None = None) -> tuple[Any, datetime]:
    """(sgp4 satellite, epoch) of the latest element set of one object in a CelesTrak OMM file
    (CSV, JSON or XML; ``catalogue_number`` chooses the object when it holds several). Raises
    ValueError as :func:`read_element_history` does."""
    sats = [sat for _, sat in _sets_of_one_object(path, catalogue_number, omm_only=True)]
    sat = max(sats, key=lambda s: s.jdsatepoch + s.jdsatepochF)
    return sat, _jd_datetime(sat.jdsatepoch, sat.jdsatepochF)


def _sets_of_one_object(
    path: str | Path, catalogue_number: str | None, omm_only: bool
) -> list[tuple[str, Any]]:
    """(catalogue number, sgp4 satellite) of every element set of one object in a file: OMM
    (CSV, JSON, XML) or, unless ``omm_only``, TLEs; ``catalogue_number`` chooses the object.
    ValueError: unreadable, empty, no set of that object, several objects and no number."""
    text = read_text(path, "element-set file")  # guarded: a regular file, size-capped
    try:
        sats = [(str(sat.satnum), sat) for sat in _omm_satrecs(path, text)]
        if not sats and not omm_only:
            sats = _tle_satrecs(text)
    except ValueError as exc:
        raise ValueError(f"{path}: {exc}") from None
    if not sats:
        kinds = "OMM (CSV with NORAD_CAT_ID, JSON or XML)" + ("" if omm_only else " or TLE lines")
        raise ValueError(f"{path} holds no element set: it must be {kinds}")
    numbers = sorted({n.lstrip("0") for n, _ in sats})
    if catalogue_number is not None:
        wanted = str(catalogue_number).strip().lstrip("0")
        sats = [(n, s) for n, s in sats if n.lstrip("0") == wanted]
        if not sats:
            raise ValueError(f"{path} holds no element set of object {catalogue_number}")
    elif len(numbers) > 1:
        raise ValueError(
            f"{path} mixes {len(numbers)} objects ({', '.join(numbers[:5])}"
            f"{'…' if len(numbers) > 5 else ''}): give the catalogue number of one "
            "(--norad, orbit.norad_id)"
        )
    return sats


def satellite_state(sat: Any, when: datetime, source: str) -> tuple[np.ndarray, np.ndarray]:
    """(r [m], v [m/s]) in TEME at ``when`` (UTC) of an sgp4 satellite; ValueError naming
    ``source`` when SGP4 fails."""
    from sgp4.api import jday

    when = when.astimezone(UTC)
    seconds = when.second + when.microsecond * 1e-6
    jd, fraction = jday(when.year, when.month, when.day, when.hour, when.minute, seconds)
    code, r_km, v_km_s = sat.sgp4(jd, fraction)
    if code:
        raise ValueError(
            f"SGP4 fails at {when:%Y-%m-%dT%H:%M:%SZ} from {source}: {SGP4_ERRORS.get(code, code)}"
        )
    return np.array(r_km) * 1e3, np.array(v_km_s) * 1e3


def _tle_satrecs(text: str) -> list:
    """(catalogue number, sgp4 satellite) of each checked TLE of a text, in order."""
    from sgp4.api import WGS72, Satrec

    rows = [line.rstrip() for line in text.splitlines() if line.strip()]
    sats: list[tuple[str, Satrec]] = []
    for k, line in enumerate(rows):
        if line.startswith("1 ") and k + 1 < len(rows) and rows[k + 1].startswith("2 "):
            try:
                tle = parse_tle([line, rows[k + 1]])
            except ValueError as exc:
                raise ValueError(f"element set {len(sats) + 1}: {exc}") from None
            sats.append((tle.catalogue_number, Satrec.twoline2rv(line, rows[k + 1], WGS72)))
    return sats


def _omm_satrecs(path: str | Path, text: str) -> list:
    """sgp4 satellites of an OMM file (CSV with a NORAD_CAT_ID column, JSON, XML); [] when the
    text is none of these."""
    import io
    import json
    from xml.etree.ElementTree import ParseError

    from sgp4 import omm
    from sgp4.api import Satrec

    stripped = text.lstrip()
    if not stripped:
        return []
    try:
        if stripped.startswith(("[", "{")):
            data = json.loads(text)
            records = data if isinstance(data, list) else [data]
            if not all(isinstance(r, dict) for r in records):
                raise ValueError("its JSON must be an OMM object or a list of OMM objects")
        elif stripped.startswith("<"):
            if "<!DOCTYPE" in text or "<!ENTITY" in text:  # an OMM has no DTD: no entity bombs
                raise ValueError("its XML declares a DTD or entities, which an OMM never does")
            records = list(omm.parse_xml(io.StringIO(text)))
        elif "NORAD_CAT_ID" in stripped.splitlines()[0]:
            records = list(omm.parse_csv(io.StringIO(text)))
        else:
            return []
        sats = []
        for fields in records:
            sat = Satrec()
            omm.initialize(sat, {k: str(v) for k, v in fields.items()})
            sats.append(sat)
        return sats
    except RecursionError:
        raise ValueError("not a readable OMM file (nested too deeply)") from None
    except ParseError as exc:
        raise ValueError(f"not a readable OMM file (XML: {exc})") from None
    except KeyError as exc:
        raise ValueError(f"not a readable OMM file (no field {exc})") from None
    except (ValueError, TypeError, AttributeError) as exc:
        raise ValueError(f"not a readable OMM file ({_short(exc)})") from None


def _short(exc: BaseException) -> str:
    """An exception's message cut to one short line (never a file's content at length)."""
    text = " ".join(str(exc).split())
    return text if len(text) <= 100 else text[:97] + "..."


def _jd_datetime(jd: float, fraction: float) -> datetime:
    """The UTC date-time of a Julian date (whole part and fraction)."""
    return datetime(2000, 1, 1, 12, tzinfo=UTC) + timedelta(days=(jd - 2451545.0) + fraction)
