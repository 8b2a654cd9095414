"""baretether: mission analysis for de-orbiting satellites with bare electrodynamic tape tethers.

The public API grows with the package; today:

- :func:`load_mission`, :class:`Mission`: read and validate a mission file.
- :func:`baretether.physics.oml.solve_bare_tether`: the normalized bare-tether current problem.
"""

from baretether.config import Mission, load_mission, mission_from_toml, mission_to_toml
from baretether.errors import MissionError

__version__ = "0.1.0"

__all__ = [
    "Mission",
    "MissionError",
    "__version__",
    "load_mission",
    "mission_from_toml",
    "mission_to_toml",
]
