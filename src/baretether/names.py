"""The model and integrator names a mission file chooses from, each set defined once.

The schema's ``Literal`` types (:mod:`baretether.config`), the kernels' integer codes (a model's
position in its tuple) and the drivers' dispatch all read these tuples; nothing here imports
numpy, so that ``baretether validate`` stays fast.
"""

from __future__ import annotations

CURRENT_MODELS = ("short-circuit", "oml", "beyond-oml", "insulated", "lwt", "off")
"""Tether current models (physics.current; the kernel's ``model`` code is the index here).
``off``: the tape carries no current (a failed contactor; the attitude tests)."""
ATTITUDE_MODELS = ("vertical", "rigid")
"""The tether's attitude: fixed on the local vertical (BETsMA) or a rigid rod librating about
it (physics.attitude; DROMO only)."""
ATTITUDE_CONTROLS = ("none", "switch")
"""Attitude control by the current: none, or the contactor switched off while the libration
energy is high (Corsi & Iess, Acta Astronautica 48, 2001)."""
CIRCUIT_ELEMENTS = ("none", "power-supply", "resistor")
"""Circuit elements between the tether and its emitter (BETsMA v2.0; the kernel's code is the
index here)."""
MAGNETIC_MODELS = ("dipole", "eccentric-dipole", "igrf")
"""Geomagnetic field models (environment.magnetic, manual §0.4.2.1)."""
TOPSIDE_MODELS = ("iri", "nequick2")
"""Ionosphere topsides (environment.ionosphere; the kernel's code is the index here)."""
DEBRIS_MODELS = (
    "nasa91",
    "power-law",
    "table",
    "meteoroids",
    "nasa91+meteoroids",
    "power-law+meteoroids",
    "table+meteoroids",
)
"""Flux models: a debris model, meteoroids alone, or a debris model plus meteoroids."""
SOLAR_FORECASTS = ("predicted", "p05", "p50", "p95", "cycles")
"""What follows the record's observed days: CelesTrak's predictions then the mean cycle, or the
cycles of the 5/50/95 % amplitudes of the recorded ones (environment.solar_cycles)."""
INTEGRATORS = ("dromo", "averaged", "circular")
"""The deorbit integrators: DROMO, the averaged model, and its e = 0 case (BETsMA's circular)."""
AVERAGED_INTEGRATORS = ("averaged", "circular")
"""The integrators of the averaged model (mean elements under orbit- and day-averaged forces)."""
