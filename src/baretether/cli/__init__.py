"""The ``baretether`` command line (typer + rich): thin shells over :mod:`baretether.api`.

One module per command group: ``missions`` (example, validate), ``deorbit`` (deorbit,
optimize), ``batch`` (scan, montecarlo), ``folders`` (runs, show, plot, report, export),
``service`` (serve, cache); ``common`` holds the app, the shared options and user errors. User
errors (a bad mission file, a bad ``--set``) print one short message and exit with code 2;
anything else that goes wrong is a bug and keeps its traceback.
"""

from __future__ import annotations

from typing import Annotated

import typer

from baretether import __version__
from baretether.cli.common import app, console

# isort: off
# the command modules register their commands; `--help` lists them in this order
from baretether.cli import missions, deorbit, batch, folders, service  # noqa: F401
# isort: on

__all__ = ["app", "main"]


def _print_version(value: bool) -> None:
    """``--version``: printed while the options are parsed, before a command is required."""
    if value:
        console.print(f"baretether {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: Annotated[
        bool,
        typer.Option(
            "--version", help="Print the version and exit.", is_eager=True, callback=_print_version
        ),
    ] = False,
) -> None:
    """Mission analysis for de-orbiting satellites with bare electrodynamic tape tethers."""


def main() -> None:
    """Console-script entry point."""
    app()


if __name__ == "__main__":  # pragma: no cover
    main()
