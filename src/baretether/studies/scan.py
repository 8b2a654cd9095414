"""The scan: a deorbit for every point of a grid over one or two mission keys (BETsMA's
parametric studies), its table of cases and its figures (the curve over one key, the map over
two)."""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from typing import Any

from baretether.config import Mission
from baretether.studies.engine import ROW_KEYS, Case
from baretether.studies.study import (
    Prepared,
    Study,
    StudyFacts,
    StudyRequest,
    StudyTable,
    percent,
)

MAX_RANGE_VALUES = 1000


def parse_range(spec: str) -> tuple[str, list[float]]:
    """``section.key=START:STOP:STEP`` → (key, values), inclusive of STOP. Raises ValueError
    naming the spec and what it must look like."""
    key, sep, rng = spec.partition("=")
    try:
        start, stop, step = (float(x) for x in rng.split(":"))
    except ValueError:
        raise ValueError(f"{spec!r}: must look like section.key=START:STOP:STEP") from None
    if not all(math.isfinite(x) for x in (start, stop, step)):
        raise ValueError(f"{spec!r}: START, STOP and STEP must be finite numbers")
    if not sep or "." not in key or step <= 0 or stop < start:
        raise ValueError(
            f"{spec!r}: must look like section.key=START:STOP:STEP with STEP > 0 and STOP ≥ START"
        )
    n = int((stop - start) / step + 1e-9) + 1
    if n > MAX_RANGE_VALUES:
        raise ValueError(f"{spec!r}: {n} values; at most {MAX_RANGE_VALUES}")
    return key.strip(), [start + k * step for k in range(n)]


def grid_cases(params: list[tuple[str, list[float]]]) -> list[Case]:
    """The one- or two-parameter grid (cartesian product) of ``params``; each case's overrides
    are its grid values only (the base mission carries the rest)."""
    keys = [k for k, _ in params]
    cases = []
    for index, values in enumerate(itertools.product(*(v for _, v in params))):
        overrides = tuple(f"{k}={v!r}" for k, v in zip(keys, values, strict=True))
        cases.append(Case(index, overrides, dict(zip(keys, values, strict=True))))
    return cases


ParamSpec = str | tuple[str, Sequence[float]]
"""A scanned key: ``"section.key=START:STOP:STEP"`` or ``(key, values)``."""


def prepare_scan(
    mission: Mission, params: Sequence[ParamSpec] | Mapping[str, Sequence[float]] | str
) -> Prepared:
    """The grid's cases over one or two keys (ranges or explicit values)."""
    if isinstance(params, str):  # one key given as a string, not its characters
        params = [params]
    items = list(params.items()) if isinstance(params, Mapping) else list(params)
    parsed = [parse_range(p) if isinstance(p, str) else (p[0], list(p[1])) for p in items]
    if not 1 <= len(parsed) <= 2:
        raise ValueError(f"scan over {len(parsed)} keys: one or two")
    cases = grid_cases(parsed)
    return Prepared(mission, cases, [k for k, _ in parsed], len(cases), [])


def scan_statistics(rows: list[dict[str, Any]], facts: StudyFacts) -> dict[str, Any]:
    """A scan's summary holds its table: each case's inputs and numbers."""
    names = ["case", *facts.keys, *ROW_KEYS]
    return {"cases": [{n: r.get(n) for n in names} for r in rows]}


STATUS_WORDS = {"time-limit": "t limit"}
"""A case's status in the scan table (80 columns): the time limit shortened; the others as
written, "reentered" (cases.csv keeps the status itself)."""
KEY_UNIT_WORDS = {
    "deg": "deg", "km": "km", "kg": "kg", "cm": "cm", "um": "µm", "days": "days", "V": "V",
    "W": "W", "A": "A", "m2": "m²", "ohm": "Ω", "s": "s", "eV": "eV",
}  # fmt: skip
"""Unit suffixes of scanned keys, shown as the header's unit ("inclination [deg]")."""
MAX_TABLE_ROWS = 40
"""Cases in a scan's table (all are in cases.csv)."""
CASE_COLUMNS = (
    ("t_d\n[days]", lambda r: f"{r['deorbit_time_days']:.1f}"),
    (
        "t_re\n[days]",
        lambda r: "—" if r["reentry_time_days"] is None else f"{r['reentry_time_days']:.1f}",
    ),
    ("P_cut\n[%]", lambda r: percent(r["cut_probability"])),
    ("m_T/M\n[%]", lambda r: percent(r["tether_system_mass_ratio"])),
    ("I_max\n[A]", lambda r: f"{r['max_current_A']:.2f}"),
    ("V_max\n[V]", lambda r: f"{r['max_voltage_V']:.0f}"),
    ("status", lambda r: STATUS_WORDS.get(r["status"], str(r["status"]))),
)


def key_header(key: str) -> str:
    """A scanned key's column header: its name, then its unit ("inclination\n[deg]")."""
    name = key.rpartition(".")[2]
    stem, _, unit = name.rpartition("_")
    return f"{stem}\n[{KEY_UNIT_WORDS[unit]}]" if unit in KEY_UNIT_WORDS else name


def scan_table(summary: dict[str, Any], rows: list[dict[str, Any]], keys: list[str]) -> StudyTable:
    """The table of cases: inputs and numbers, with units (the first MAX_TABLE_ROWS)."""
    columns = [("case", "right"), *((key_header(k), "right") for k in keys)]
    columns += [(header, "right") for header, _ in CASE_COLUMNS]
    cells = []
    for row in rows[:MAX_TABLE_ROWS]:
        inputs = [f"{row[k]:g}" if isinstance(row[k], float) else str(row[k]) for k in keys]
        cells.append([str(row["case"]), *inputs, *(f(row) for _, f in CASE_COLUMNS)])
    caption = (
        f"first {MAX_TABLE_ROWS} cases; all are in cases.csv"
        if len(rows) > MAX_TABLE_ROWS
        else None
    )
    title = f"scan: {len(rows)} of {summary.get('total_cases', len(rows))} cases"
    return StudyTable(title, columns, cells, caption, wide=True)


def scan_listing(summary: dict[str, Any]) -> str:
    """The span of deorbit times of the finished cases."""
    values = [c["deorbit_time_days"] for c in summary.get("cases") or []]
    return f"{min(values):.1f}–{max(values):.1f}" if values else ""


SCAN = Study(
    prefix="scan",
    label="scan",
    short_label="scan",
    unit="cases",
    prepare=prepare_scan,
    row_keys=ROW_KEYS,
    statistics=scan_statistics,
    table=scan_table,
    listing=scan_listing,
    figures=("scan_curve", "scan_map", "histograms"),
    request=StudyRequest(
        "ranges",
        "keys scanned",
        "section.key=START:STOP:STEP, STOP included (e.g. tether.length_km=2:5:0.5); one or "
        "two keys (a curve, or a map over both)",
        most=2,
    ),
)
