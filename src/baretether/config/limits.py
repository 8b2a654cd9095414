"""The mission file's ranges (the model names are in :mod:`baretether.names`)."""

from __future__ import annotations

from datetime import UTC, datetime

EPOCH_MIN = datetime(1900, 1, 1, tzinfo=UTC)
EPOCH_MAX = datetime(2030, 1, 1, tzinfo=UTC)
"""Mission start range: the span of the IGRF-14 coefficients (1900–2030) that ``ppigrf`` ships."""

ALTITUDE_MIN_KM = 100.0
ALTITUDE_MAX_KM = 2000.0
"""Altitude range: NASA-91 and the IRI topside are defined up to 2000 km."""
