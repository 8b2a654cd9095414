"""Make the README's figures from the bundled example mission: one of each diagnostic type of a
DROMO deorbit, and the optimization module's design figures. Anyone can run it:

    .venv/bin/python docs/make_figures.py        (about a minute the first time)

It writes docs/figures/example_<type>.png and docs/figures/example_design_*.png.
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
        for args in (
            ["deorbit", str(mission), "--project", project],
            ["optimize", str(mission), "--project", project],
        ):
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
    print(f"wrote the figures to {OUT}")


if __name__ == "__main__":
    main()
