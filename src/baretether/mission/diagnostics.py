"""The one registry of the force kernel's diagnostics: name, unit, meaning, how it averages.

:func:`baretether.mission.perturbations.evaluate` fills a vector of the quantities below at one
time and state; DROMO saves that vector with its history rows and the averaged model averages it
over the orbit and the day (:func:`baretether.mission.averaged_kernels.averaged_rates`). Both
integrators' column lists, the kernel indices (:data:`DIAG`) and the averaging loop come from
:data:`DIAGNOSTICS`, so a new output column is one row here and the line in ``evaluate`` that
computes it.

One name, one quantity: an averaged model's column holds the time average (over the orbit, in
mean anomaly, and over one day of Earth rotation) of the instantaneous quantity of the same name
in DROMO's history, except where :attr:`Diagnostic.averaging` says otherwise (a maximum over the
samples, or a plain mean over the samples where current flows). Quantities that do not average
(a position, a vector's components) are not in the averaged history; the averaged model's own
rate da/dt (:data:`AVERAGED_ONLY`) has a name of its own, distinct from DROMO's radial speed.
"""

from __future__ import annotations

from collections import namedtuple
from typing import Any, NamedTuple

# how a diagnostic enters the averaged model's history (codes read by the numba kernel)
AVG_NONE = 0
"""Not kept (no meaningful orbit average: a position, a vector's components)."""
AVG_MEAN = 1
"""The time-weighted mean over the orbit and the day."""
AVG_MAX = 2
"""The maximum over the samples."""
AVG_FLOW_MEAN = 3
"""The plain mean over the samples where current flows (``FLOW_MEAN_EMPTY`` when none)."""
AVG_FINITE_MEAN = 4
"""The plain mean over the samples where it is finite (inf when none)."""
FLOW_MEAN_EMPTY = 0.5
"""f_e where no current flows: a uniform current, the tether's midpoint (manual eq. 60)."""

AVERAGING_NAMES = {
    AVG_NONE: "not averaged",
    AVG_MEAN: "time-weighted mean",
    AVG_MAX: "maximum over the samples",
    AVG_FLOW_MEAN: "mean over the samples with current",
    AVG_FINITE_MEAN: "mean over the samples where finite",
}


class Diagnostic(NamedTuple):
    """One output quantity of the force kernel (its column name carries its unit)."""

    name: str
    unit: str
    meaning: str
    averaging: int = AVG_MEAN
    label: str = ""
    """How a figure's axis names it, with the unit it is shown in ("E_m [V/km]")."""
    scale: float = 1.0
    """Shown value = column value × scale (V/m → V/km: 1e3)."""


DIAGNOSTICS: tuple[Diagnostic, ...] = (
    Diagnostic(
        "E_m_V_m",
        "V/m",
        "motional field along the tether axis, u_t·((v − ω_E×r) × B)",
        label="E_m [V/km]",
        scale=1000.0,
    ),
    Diagnostic("n_e_m3", "m⁻³", "electron density (ionosphere)", label="n_e [m⁻³]"),
    Diagnostic("B_x_nT", "nT", "geomagnetic field, GEI x component", AVG_NONE, label="B_x [nT]"),
    Diagnostic("B_y_nT", "nT", "geomagnetic field, GEI y component", AVG_NONE, label="B_y [nT]"),
    Diagnostic("B_z_nT", "nT", "geomagnetic field, GEI z component", AVG_NONE, label="B_z [nT]"),
    Diagnostic("B_nT", "nT", "geomagnetic field magnitude |B|", label="|B| [nT]"),
    Diagnostic("i_av", "1", "length-averaged current over I* (normalized)", label="i_av"),
    Diagnostic(
        "I_av_A",
        "A",
        "length-averaged current, signed along the tether axis u_t",
        label="I_av [mA]",
        scale=1000.0,
    ),
    Diagnostic(
        "abs_I_av_A",
        "A",
        "magnitude of the length-averaged current |I_av|",
        label="|I_av| [mA]",
        scale=1000.0,
    ),
    Diagnostic(
        "I_max_A", "A", "largest current along the tape", AVG_MAX, label="I_max [mA]", scale=1000.0
    ),
    Diagnostic("V_max_V", "V", "largest anode bias along the tape", AVG_MAX, label="V_max [V]"),
    Diagnostic(
        "L_star_m",
        "m",
        "OML characteristic length L*",
        AVG_FINITE_MEAN,
        label="L* [km]",
        scale=0.001,
    ),
    Diagnostic(
        "anodic_length_m",
        "m",
        "length of the anodic (electron-collecting) segment",
        label="L_AB [km]",
        scale=0.001,
    ),
    Diagnostic(
        "f_e",
        "1",
        "centre of the current profile over the length (eq. 60)",
        AVG_FLOW_MEAN,
        label="f_e",
    ),
    Diagnostic(
        "current_moment_A_m2",
        "A m²",
        "first moment of the current about the centre of mass, ∫ (s − s_G) I ds (the Lorentz "
        "torque's, physics.attitude)",
        label="M_I [A m²]",
    ),
    Diagnostic(
        "air_density_kg_m3", "kg/m³", "air density (0 when drag is off)", label="ρ_air [kg/m³]"
    ),
    Diagnostic(
        "cut_rate_per_m_yr",
        "1/(m yr)",
        "fatal-impact rate per unit tape length",
        label="ṅ_c [1/(m yr)]",
    ),
    Diagnostic(
        "altitude_km", "km", "altitude above the spherical Earth", AVG_NONE, label="altitude [km]"
    ),
    Diagnostic("latitude_deg", "deg", "geocentric latitude", AVG_NONE, label="latitude [deg]"),
    Diagnostic("longitude_deg", "deg", "Earth-fixed longitude", AVG_NONE, label="longitude [deg]"),
    Diagnostic(
        "oml_efficiency", "1", "G, the collection's share of the OML current", label="G (OML share)"
    ),
    Diagnostic(
        "emitter_current_A",
        "A",
        "current through the emitter at the satellite, I_C",
        label="emitter current I_C [mA]",
        scale=1000.0,
    ),
    Diagnostic(
        "supply_power_W",
        "W",
        "power drawn from the power supply",
        label="power drawn from the supply [W]",
    ),
    Diagnostic(
        "harvested_power_W",
        "W",
        "power delivered to the satellite by the element",
        label="power harvested [W]",
    ),
    Diagnostic(
        "sunlit",
        "1",
        "1 in sunlight, 0 in the Earth's shadow (NaN: not computed)",
        label="sunlit fraction",
    ),
    Diagnostic(
        "emitter_on",
        "1",
        "the emitter's allowed fraction of full current (its schedule, times the attitude "
        "control's contactor)",
        label="emitter allowed",
    ),
    Diagnostic(
        "current_on_fraction",
        "1",
        "the emitter's fraction where current flows, else 0 (averaged: the time fraction)",
        label="current on",
    ),
    Diagnostic(
        "tape_temperature_K",
        "K",
        "tape temperature (LWT coating; 0 otherwise)",
        label="tape temperature [K] (lwt)",
    ),
    Diagnostic(
        "emitted_fraction",
        "1",
        "share of the current returned by coating or ions",
        label="share returned by coating/ions",
    ),
)
"""The force kernel's diagnostics, in the order of its vector."""

AVERAGED_ONLY: tuple[Diagnostic, ...] = (
    Diagnostic(
        "da_dt_m_s",
        "m/s",
        "rate of the mean semi-major axis, 2a²(f·v)/μ averaged",
        label="da/dt [m/s]",
    ),
)
"""Columns the averaged model adds after the averaged diagnostics."""

NAMES: tuple[str, ...] = tuple(d.name for d in DIAGNOSTICS)
N_DIAG = len(DIAGNOSTICS)
AVERAGING: tuple[int, ...] = tuple(d.averaging for d in DIAGNOSTICS)
"""The averaging codes, indexed as the kernel's vector (a tuple: numba reads it as a constant)."""


def _index(names: tuple[str, ...]) -> Any:
    """A named tuple of the positions of ``names``: ``DIAG.E_m_V_m`` is 0. Numba freezes a
    global named tuple into constants, so the kernels index by name at no cost."""
    return namedtuple("DiagnosticIndex", names)(*range(len(names)))


DIAG: Any = _index(NAMES)
"""Kernel indices by name: ``diag[DIAG.I_av_A]``."""

# the averaged model's field vector: one slot per diagnostic (AVG_NONE slots stay unused), then
# the averaged-only columns
F_DA_DT = N_DIAG
N_AVERAGED_FIELDS = N_DIAG + len(AVERAGED_ONLY)
AVERAGED_COLUMNS: tuple[tuple[str, int], ...] = tuple(
    (d.name, k) for k, d in enumerate(DIAGNOSTICS) if d.averaging != AVG_NONE
) + tuple((d.name, N_DIAG + k) for k, d in enumerate(AVERAGED_ONLY))
"""(column name, slot in the averaged field vector) of the averaged model's history."""


def describe(name: str) -> Diagnostic:
    """The registry entry of a history column (KeyError if it is not a diagnostic)."""
    for d in (*DIAGNOSTICS, *AVERAGED_ONLY):
        if d.name == name:
            return d
    raise KeyError(name)
