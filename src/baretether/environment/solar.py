"""Named solar-activity levels and the indices they stand for.

The three levels are the long-term solar and geomagnetic activity levels that ECSS-E-ST-10-04C
(Space environment, 2008, Table 8-1, "long-term solar and geomagnetic activity levels") gives
for thermosphere models; values as recalled from that table (not re-checked against a printed
copy here):

========  ======  =======  ====
level     F10.7   F10.7a   Ap
========  ======  =======  ====
low        65       65      0
mean      140      140     15
high      250      250     45
========  ======  =======  ====

F10.7 in solar flux units (1 sfu = 1e-22 W m⁻² Hz⁻¹), F10.7a its 81-day average, Ap the daily
planetary geomagnetic index. A named level is constant over the whole mission; give ``f107``/``ap``
in the mission file for a specific value.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class SolarActivity:
    """Solar and geomagnetic indices used by the ionosphere, atmosphere and debris models."""

    f107: float
    f107a: float
    ap: float


SOLAR_LEVELS: dict[str, SolarActivity] = {
    "low": SolarActivity(f107=65.0, f107a=65.0, ap=0.0),
    "mean": SolarActivity(f107=140.0, f107a=140.0, ap=15.0),
    "high": SolarActivity(f107=250.0, f107a=250.0, ap=45.0),
}
