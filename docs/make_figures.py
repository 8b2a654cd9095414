"""Make the README's figures from the bundled example mission: one of each diagnostic type of a
DROMO deorbit, and the optimization module's design figures. Anyone can run it:

    .venv/bin/python docs/make_figures.py        (about a minute the first time)

It writes docs/figures/example_<type>.png, docs/figures/example_design_*.png and
docs/figures/libration.png (the example with a rigid tether, 20 days, without and with the switch
control) and docs/figures/resistor_pareto.png (the example with a resistor, a resistance grid).
"""

from __future__ import annotations

import shutil
import tempfile
from pathlib import Path

from typer.testing import CliRunner

from baretether.cli import app

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "figures"


def main() -> None:
    runner = CliRunner()
    mission = ROOT / "examples" / "betsma_manual.toml"
    with tempfile.TemporaryDirectory() as project:
        rigid = ["--set", 'models.attitude="rigid"', "--set", 'numerics.stop="time"',
                 "--set", "numerics.max_days=20.0"]  # fmt: skip
        for args in (
            ["deorbit", str(mission), "--project", project],
            ["optimize", str(mission), "--project", project],
            ["deorbit", str(mission), "--project", project, *rigid],
            ["deorbit", str(mission), "--project", project, *rigid,
             "--set", 'attitude.control="switch"'],
            ["optimize", str(mission), "--project", project, "--set",
             'circuit.element="resistor"', "--set", "circuit.resistance_ohm=150.0",
             "--grid", "circuit.resistance_ohm=50:450:100"],
        ):  # fmt: skip
            result = runner.invoke(app, args)
            if result.exit_code:
                raise SystemExit(result.output)
        run = Path(project) / "run_0001"
        result = runner.invoke(app, ["plot", str(run)])
        if result.exit_code:
            raise SystemExit(result.output)
        OUT.mkdir(parents=True, exist_ok=True)
        for png in run.glob("*.png"):
            shutil.copy(png, OUT / f"example_{png.name}")
        for png in (Path(project) / "opt_0001").glob("design*.png"):
            shutil.copy(png, OUT / f"example_{png.name}")
        tumbling, switched = (str(Path(project) / name) for name in ("run_0002", "run_0003"))
        result = runner.invoke(app, ["plot", tumbling, switched, "--type", "libration"])
        if result.exit_code:
            raise SystemExit(result.output)
        shutil.copy(Path(project) / "run_0002" / "libration_compare.png", OUT / "libration.png")
        shutil.copy(Path(project) / "opt_0002" / "design_pareto.png", OUT / "resistor_pareto.png")
    print(f"wrote the figures to {OUT}")


if __name__ == "__main__":
    main()
