"""The initial orbit: elements, or a TLE, a catalogue file or a state vector (turned into elements
by :func:`baretether.config.resolve`)."""

from __future__ import annotations

import math
from typing import Any, Literal

from pydantic import ValidationInfo, field_validator, model_validator

from baretether.config.fields import Section, field, file_path
from baretether.config.limits import ALTITUDE_MAX_KM, ALTITUDE_MIN_KM
from baretether.constants import EARTH_RADIUS_M

_ANGLE: dict[str, Any] = {"unit": "deg", "ge": 0.0, "lt": 360.0}
DEFAULT_REENTRY_ALTITUDE_KM = 120.0
"""Where a lifetime ends (physics-notes §11): below about 120 km an object is gone within hours."""


ORBIT_ELEMENT_FIELDS = (
    "altitude_km",
    "apogee_altitude_km",
    "eccentricity",
    "inclination_deg",
    "raan_deg",
    "arg_perigee_deg",
    "true_anomaly_deg",
)
"""The initial elements, given or derived from a TLE or a state vector."""


class Orbit(Section):
    """Initial orbit: circular (``altitude_km``) or elliptical (``apogee_altitude_km`` and
    ``eccentricity``), and the final altitude that ends the deorbit."""

    altitude_km: float | None = field(
        None,
        unit="km",
        doc="Initial altitude of a circular orbit",
        ge=ALTITUDE_MIN_KM,
        le=ALTITUDE_MAX_KM,
    )
    apogee_altitude_km: float | None = field(
        None,
        unit="km",
        doc="Initial apogee altitude r_a − R_E of an elliptical orbit",
        ge=ALTITUDE_MIN_KM,
        le=ALTITUDE_MAX_KM,
    )
    eccentricity: float | None = field(
        None, doc="Initial eccentricity (with apogee_altitude_km)", ge=0.0, lt=1.0
    )
    final_altitude_km: float = field(
        350.0,
        unit="km",
        doc="The tape's target: the (perigee) altitude ending BETsMA's deorbit, its "
        "deorbit_time_days (manual §0.6.2.2); every run then goes on to reentry_altitude_km",
        ge=ALTITUDE_MIN_KM,
        le=ALTITUDE_MAX_KM,
    )
    reentry_altitude_km: float | None = field(
        None,
        unit="km",
        doc="Re-entry: the (perigee) altitude ending every run, the end point of the lifetime "
        "rules (reentry_time_days); default 120 km (or the final altitude when lower): below "
        "it an object is gone within hours, and lifetime tools end a lifetime there "
        "(physics-notes §11)",
        ge=80.0,
        le=ALTITUDE_MAX_KM,
    )
    target_altitude_km: float | None = field(
        None,
        unit="km",
        doc="Reboost target (circuit.mode = 'active'): the run stops when the mean altitude "
        "a − R_E reaches it",
        ge=ALTITUDE_MIN_KM,
        le=ALTITUDE_MAX_KM,
    )
    inclination_deg: float | None = field(None, unit="deg", doc="Inclination i", ge=0.0, le=180.0)
    raan_deg: float = field(0.0, doc="Right ascension of the ascending node Ω", **_ANGLE)
    arg_perigee_deg: float = field(0.0, doc="Argument of perigee ω", **_ANGLE)
    true_anomaly_deg: float = field(0.0, doc="True anomaly ν", **_ANGLE)
    tle: list[str] | None = field(
        None,
        doc="A two-line element set (two lines, or three with a name): the orbit is SGP4's "
        "state at the epoch (which defaults to the TLE's)",
    )
    tle_file: str | None = field(
        None,
        file="element-set file",
        doc="A NORAD catalogue file holding the satellite's TLE (with norad_id if several)",
    )
    omm_file: str | None = field(
        None,
        file="element-set file",
        doc="CelesTrak OMM (CSV, JSON or XML) holding the satellite's element sets (with "
        "norad_id if several objects; the latest set of the object is used)",
    )
    norad_id: int | None = field(
        None, doc="Catalogue number of the satellite in tle_file or omm_file", ge=1
    )
    object_id: str | None = field(
        None,
        doc="The object's international (COSPAR) designator, e.g. 2003-049A: the OEM's "
        "OBJECT_ID; default: the TLE's or the OMM file's when the orbit starts from one",
    )
    position_km: list[float] | None = field(
        None, unit="km", doc="Initial position (with velocity_km_s, state_frame and epoch.start)"
    )
    velocity_km_s: list[float] | None = field(None, unit="km/s", doc="Initial velocity")
    state_frame: Literal["gei", "teme", "ecef"] = field(
        "gei",
        doc="Frame of position_km/velocity_km_s: 'gei' or 'teme' (the same here: the inertial "
        "frame turned to Earth-fixed by GMST, see baretether.tle), or 'ecef' (Earth-fixed)",
    )

    @field_validator("tle_file", "omm_file")
    @classmethod
    def _resolve_omm(cls, value: str | None, info: ValidationInfo) -> str | None:
        return file_path(value, info)

    @property
    def start_source(self) -> str | None:
        """'tle', 'tle_file', 'omm_file' or 'state' when the orbit comes from one (None: from
        elements)."""
        if self.tle is not None:
            return "tle"
        if self.tle_file is not None:
            return "tle_file"
        if self.omm_file is not None:
            return "omm_file"
        if self.position_km is not None or self.velocity_km_s is not None:
            return "state"
        return None

    @model_validator(mode="after")
    def _check(self) -> Orbit:
        sources = [
            name
            for name, given in (
                ("tle", self.tle is not None),
                ("tle_file", self.tle_file is not None),
                ("omm_file", self.omm_file is not None),
                (
                    "position_km/velocity_km_s",
                    self.position_km is not None or self.velocity_km_s is not None,
                ),
            )
            if given
        ]
        if len(sources) > 1:
            raise ValueError(f"give one start of the orbit, not {' and '.join(sources)}")
        if sources:
            # given and not the default (a form or a resolved file fills Ω, ω, ν with 0)
            elements = [
                name
                for name in ORBIT_ELEMENT_FIELDS
                if name in self.model_fields_set
                and getattr(self, name) != type(self).model_fields[name].default
            ]
            if elements:
                raise ValueError(
                    f"orbit.{sources[0]} gives the orbit: leave out {', '.join(elements)}"
                )
            if self.norad_id is not None and self.tle_file is None and self.omm_file is None:
                raise ValueError("norad_id goes with tle_file or omm_file")
            if self.start_source == "state":
                for name in ("position_km", "velocity_km_s"):
                    value = getattr(self, name)
                    if value is None or len(value) != 3:
                        raise ValueError(f"{name} must be a list of 3 numbers (x, y, z)")
            return self  # the elements are derived with the epoch (config.resolve)
        if self.inclination_deg is None:
            raise ValueError(
                "inclination_deg is missing (or give the orbit by tle, tle_file or "
                "position_km/velocity_km_s)"
            )
        return self.check_elements()

    def check_elements(self) -> Orbit:
        """The checks of the initial elements and the final altitude against them."""
        if (self.altitude_km is None) == (self.apogee_altitude_km is None):
            raise ValueError(
                "give exactly one of altitude_km (circular orbit) or apogee_altitude_km "
                "(with eccentricity)"
            )
        if self.altitude_km is not None and self.eccentricity not in (None, 0.0):
            raise ValueError(
                f"eccentricity = {self.eccentricity} goes with apogee_altitude_km; an orbit given "
                "by altitude_km is circular"
            )
        if self.apogee_altitude_km is not None and self.eccentricity is None:
            raise ValueError("apogee_altitude_km needs eccentricity")
        if self.final_altitude_km >= self.initial_altitude_km:
            raise ValueError(
                f"final_altitude_km = {self.final_altitude_km} km must be below the initial "
                f"altitude {self.initial_altitude_km} km"
            )
        if (
            self.reentry_altitude_km is not None
            and self.reentry_altitude_km > self.final_altitude_km
        ):
            raise ValueError(
                f"reentry_altitude_km = {self.reentry_altitude_km} km must not be above "
                f"final_altitude_km = {self.final_altitude_km} km (the tape's target comes first)"
            )
        if self.perigee_altitude_km <= self.final_altitude_km:
            raise ValueError(
                f"the initial perigee altitude {self.perigee_altitude_km:.1f} km (from "
                f"eccentricity = {self.eccentricity}) must be above final_altitude_km = "
                f"{self.final_altitude_km} km"
            )
        return self

    @property
    def reentry_km(self) -> float:
        """The re-entry altitude [km]: the given one, else 120 km or the final altitude when
        that is lower (:data:`DEFAULT_REENTRY_ALTITUDE_KM`)."""
        if self.reentry_altitude_km is not None:
            return self.reentry_altitude_km
        return min(DEFAULT_REENTRY_ALTITUDE_KM, self.final_altitude_km)

    @property
    def e(self) -> float:
        """Initial eccentricity (0 for a circular orbit)."""
        return self.eccentricity or 0.0

    def with_state(self, r_m: Any, v_m_s: Any) -> Orbit:
        """A copy of this orbit with the elements of a GEI state (a TLE's or a state vector's,
        at the epoch), checked as given elements are; the source (TLE, state) is kept, and
        written instead of the elements (:func:`baretether.config.mission_to_dict`)."""
        from baretether.environment.time import state_to_elements

        a, e, i, raan, argp, nu = state_to_elements(r_m, v_m_s)
        if not (0.0 <= e < 1.0 and a > 0.0):
            raise ValueError(f"the orbit's initial state is not a bound orbit (e = {e:.3f})")
        apogee_km = (a * (1.0 + e) - EARTH_RADIUS_M) / 1e3
        if not ALTITUDE_MIN_KM <= apogee_km <= ALTITUDE_MAX_KM:
            raise ValueError(
                f"the initial apogee altitude {apogee_km:.1f} km is outside "
                f"{ALTITUDE_MIN_KM:g}–{ALTITUDE_MAX_KM:g} km"
            )
        values = {
            "apogee_altitude_km": apogee_km,
            "eccentricity": e,
            "inclination_deg": math.degrees(i),
            "raan_deg": math.degrees(raan) % 360.0,
            "arg_perigee_deg": math.degrees(argp) % 360.0,
            "true_anomaly_deg": math.degrees(nu) % 360.0,
        }
        return self.model_copy(update=values).check_elements()

    @property
    def initial_altitude_km(self) -> float:
        """Initial (apogee) altitude [km]."""
        value = self.altitude_km if self.altitude_km is not None else self.apogee_altitude_km
        assert value is not None
        return value

    @property
    def semi_major_axis_m(self) -> float:
        """a = r_a / (1 + e) (manual §0.6.2.2)."""
        return (EARTH_RADIUS_M + self.initial_altitude_km * 1e3) / (1.0 + self.e)

    @property
    def perigee_altitude_km(self) -> float:
        return (self.semi_major_axis_m * (1.0 - self.e) - EARTH_RADIUS_M) / 1e3

    @property
    def final_altitude_m(self) -> float:
        return self.final_altitude_km * 1e3

    @property
    def inclination(self) -> float:
        """The initial inclination [deg] (a resolved orbit always has one)."""
        if self.inclination_deg is None:
            raise ValueError("the orbit is not resolved: no inclination yet (config.resolve)")
        return self.inclination_deg

    @property
    def inclination_rad(self) -> float:
        return math.radians(self.inclination)

    @property
    def prograde(self) -> bool:
        """Prograde (i < 90°): tether deployed upward; retrograde: downward (manual Fig. 1)."""
        return self.inclination < 90.0
