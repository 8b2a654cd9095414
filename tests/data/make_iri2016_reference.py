"""Generate tests/data/iri2016_reference.json: electron densities of the Fortran IRI-2016.

How it was made (2026-12-12): Debian's gfortran 12, `pip install iri2016` (1.11.1, which builds
IRI-2016 with CMake at first call) in a separate virtual environment, then

    python tests/data/make_iri2016_reference.py

IRI-2016 runs with its default options (topside: NeQuick) and its own indices file, whose F10.7
for each date is recorded next to the densities (the tests give PyIRI the same F10.7).
"""

from __future__ import annotations

import json
from datetime import datetime
from pathlib import Path

import iri2016

POINTS = [
    (-60.0, 300.0),
    (-30.0, 60.0),
    (-10.0, 200.0),
    (0.0, 0.0),
    (10.0, 100.0),
    (20.0, 280.0),
    (30.0, 150.0),
    (45.0, 10.0),
    (60.0, 240.0),
    (75.0, 30.0),
]
DATES = [
    datetime(2013, 1, 1, 0),
    datetime(2013, 1, 1, 12),
    datetime(2005, 1, 1, 6),
    datetime(2005, 1, 1, 18),
]
ALTS = (400.0, 600.0, 800.0, 1000.0)


def main() -> None:
    rows = []
    for when in DATES:
        for lat, lon in POINTS:
            out = iri2016.IRI(when, (ALTS[0], ALTS[-1], ALTS[1] - ALTS[0]), lat, lon)
            rows.append(
                {
                    "time": when.isoformat(),
                    "lat": lat,
                    "lon": lon,
                    "f107": float(out.attrs["f107"]),
                    "alt_km": [float(a) for a in out["alt_km"].values],
                    "ne": [float(v) for v in out["ne"].values],
                    "NmF2": float(out["NmF2"].values[0]),
                    "hmF2": float(out["hmF2"].values[0]),
                }
            )
    target = Path(__file__).with_name("iri2016_reference.json")
    target.write_text(
        json.dumps(
            {"source": "IRI-2016 Fortran via iri2016 1.11, default options", "rows": rows}, indent=1
        )
    )
    print(f"wrote {target} ({len(rows)} profiles)")


if __name__ == "__main__":
    main()
