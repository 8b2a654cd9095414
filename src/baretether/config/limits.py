"""The mission file's ranges (the model names are in :mod:`baretether.names`)."""

from __future__ import annotations

from datetime import UTC, datetime

EPOCH_MIN = datetime(1900, 1, 1, tzinfo=UTC)
EPOCH_MAX = datetime(2100, 1, 1, tzinfo=UTC)
"""Mission start range: from IGRF-14's first epoch (1900) to 2100. After IGRF-14's last epoch
(2030) the field continues its secular variation to 2035 and is held after
(:mod:`baretether.environment.magnetic`); the solar-activity record's synthetic cycle reaches
2130 (a run on the record must start within it, :func:`baretether.config.resolve`)."""

ALTITUDE_MIN_KM = 100.0
ALTITUDE_MAX_KM = 2000.0
"""Altitude range: NASA-91 and the IRI topside are defined up to 2000 km."""

MIN_THICKNESS_UM = 1.0
"""The thinnest tape the current model holds for: its ohmic law takes the bulk conductivity,
right for a film much thicker than the conductor's electron mean free path (about 15–40 nm in
aluminium at room temperature); below it a thin film conducts less (Fuchs–Sondheimer size effect)
and the OML current along the tape is not the model's."""
