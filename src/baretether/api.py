"""The Python API: what the CLI does, for notebooks and scripts (re-exported by ``baretether``).

    import baretether as bt
    run = bt.deorbit(bt.example("betsma_manual"), overrides=["tether.length_km=3"])
    # or bt.deorbit("mission.toml"), or bt.deorbit(toml_text); bt.load_mission(...) validates
    run.summary["deorbit_time_days"], run.history["altitude_km"]   # a dict, a pandas DataFrame
    run.plot("electrical")                                          # a matplotlib Figure
    run.save("baretether-runs")                                     # a run folder, as the CLI's

Missions come as a :class:`~baretether.config.Mission`, a path to a TOML file or TOML text,
plus ``overrides`` in the CLI's ``--set`` form (``"section.key=value"``). Errors are
exceptions: :class:`~baretether.errors.MissionError` for a bad mission (it names the field, the
value and what is allowed), ``ValueError`` for a bad argument. Units are those of the column and
key names (SI inside; ``_km``, ``_deg``, ``_days`` where named).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from baretether.config import Mission, mission_from_toml, mission_to_toml
from baretether.config import load_mission as _load_file
from baretether.examples import EXAMPLES, example_text

if TYPE_CHECKING:
    import pandas as pd
    from matplotlib.figure import Figure

    from baretether.design.optimize import DesignResult
    from baretether.mission.result import DeorbitResult

__all__ = ["DeorbitRun", "DesignRun", "deorbit", "example", "load_mission", "optimize"]


def load_mission(source: Mission | str | Path, overrides: Sequence[str] = ()) -> Mission:
    """A validated mission from a Mission (overrides applied to it), a TOML file's path, or TOML
    text. Raises MissionError naming what is wrong."""
    if isinstance(source, Mission):
        if not overrides:
            return source
        return mission_from_toml(mission_to_toml(source), overrides=list(overrides))
    if isinstance(source, Path) or (isinstance(source, str) and "\n" not in source):
        return _load_file(Path(source), list(overrides))
    return mission_from_toml(source, overrides=list(overrides))


def example(name: str = "betsma_manual") -> Mission:
    """A bundled example mission (:data:`baretether.examples.EXAMPLES`)."""
    if name not in EXAMPLES:
        raise ValueError(f"example {name!r}: must be one of {', '.join(EXAMPLES)}")
    return mission_from_toml(example_text(name))


@dataclass
class DeorbitRun:
    """A finished (or interrupted) deorbit: its mission, result and summary."""

    mission: Mission
    result: DeorbitResult
    summary: dict[str, Any] = field(repr=False)
    """The run's key numbers, as in summary.json (keys name their units)."""

    @property
    def history(self) -> pd.DataFrame:
        """The history, one row per saved state, one column per quantity (unit in the name)."""
        import pandas as pd

        return pd.DataFrame(self.result.columns)

    def plot(self, kind: str = "elements") -> Figure:
        """One of the CLI's figures (``io.plots.PLOT_TYPES``) as a matplotlib Figure."""
        from baretether.io.plots import runs_figure
        from baretether.io.results import jsonable

        return runs_figure([("run", self.result.columns, jsonable(self.summary))], kind)

    def save(self, project: str | Path = "baretether-runs", figures: Sequence[str] = ()) -> Path:
        """Write the run into a new numbered folder of ``project`` (the CLI's layout: mission,
        history, summary, run.log, and the figures asked for); returns the folder."""
        from baretether.io import results
        from baretether.io.runs import write_deorbit_results

        folder = results.new_run_folder(Path(project), "run")
        results.write_mission(folder, self.mission)
        results.append_log(folder, "deorbit (Python API)")
        write_deorbit_results(folder, self.mission, self.result, figures, self.summary)
        return folder


def deorbit(
    source: Mission | str | Path,
    overrides: Sequence[str] = (),
    progress: Callable[[float], None] | None = None,
) -> DeorbitRun:
    """Simulate the deorbit (the mission's integrator); ``progress`` receives the simulated
    days as they pass. Ctrl-C stops it and returns what was computed (status "interrupted")."""
    from baretether.io.runs import deorbit_record
    from baretether.mission.deorbit import run_deorbit

    m = load_mission(source, overrides)
    result = run_deorbit(m, progress=progress)
    return DeorbitRun(m, result, deorbit_record(m, result))


@dataclass
class DesignRun:
    """An optimization (BETsMA's module): the design table and the optimum."""

    mission: Mission
    result: DesignResult

    @property
    def optimum(self) -> dict[str, Any]:
        """The chosen tape (length_km, width_cm, thickness_um) and its numbers."""
        return dict(self.result.optimum)

    @property
    def table(self) -> pd.DataFrame:
        """Every evaluated design, one row each."""
        import pandas as pd

        return pd.DataFrame(self.result.table)


def optimize(
    source: Mission | str | Path, overrides: Sequence[str] = (), risk: float | None = None
) -> DesignRun:
    """Find the tape minimizing Π = N_c · m_c/M_s on the mission's grid (``risk``: the target cut
    probability, default the mission's). Raises ValueError when no design can be made."""
    from baretether.design.optimize import optimize as run_optimize

    m = load_mission(source, overrides)
    problem = m.optimization_grid_problem()
    if problem:
        raise ValueError(problem)
    result = run_optimize(m, risk=risk)
    if "optimal_L_over_h23" not in result.optimum:
        raise ValueError(f"optimization failed: {result.optimum.get('error')}")
    return DesignRun(m, result)
