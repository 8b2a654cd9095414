"""baretether: mission analysis for de-orbiting satellites with bare electrodynamic tape tethers.

The public API (:mod:`baretether.api`, imported on first use):

- :func:`deorbit`, :func:`optimize`: run a mission (a Mission, a TOML path or TOML text, plus
  ``--set``-style overrides) into a result with ``.summary``, ``.history`` (pandas), ``.plot()``
  and ``.save()``; :func:`scan`, :func:`montecarlo`: batches of cases into a folder, with
  ``.table`` (pandas), ``.summary`` and ``.plot()``.
- :func:`load_mission`, :func:`example`, :class:`Mission`: read and validate a mission.
- :class:`MissionError`: what a bad mission raises (field, value, what is allowed).
"""

__version__ = "0.1.0"

__all__ = [
    "BatchRun",
    "DeorbitRun",
    "DesignRun",
    "Mission",
    "MissionError",
    "__version__",
    "compliance",
    "deorbit",
    "example",
    "fit_drag",
    "load_mission",
    "mission_from_toml",
    "mission_to_toml",
    "montecarlo",
    "optimize",
    "scan",
]

_LAZY = {
    "BatchRun": "baretether.api",
    "scan": "baretether.api",
    "montecarlo": "baretether.api",
    "compliance": "baretether.api",
    "fit_drag": "baretether.api",
    "DeorbitRun": "baretether.api",
    "DesignRun": "baretether.api",
    "deorbit": "baretether.api",
    "optimize": "baretether.api",
    "example": "baretether.api",
    "load_mission": "baretether.api",
    "Mission": "baretether.config",
    "mission_from_toml": "baretether.config",
    "mission_to_toml": "baretether.config",
    "MissionError": "baretether.errors",
}


def __getattr__(name: str):
    """The public names, imported on first use: ``import baretether`` (and ``baretether
    --help``) need not load pydantic (PEP 562; start-up time, issue 19)."""
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'baretether' has no attribute {name!r}")
