"""Long-lived and housekeeping commands: ``serve`` (the web page) and ``cache``."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.table import Table

from baretether.cli.common import DEFAULT_PROJECT, app, console, err, fail


@app.command(short_help="Start the web interface.")
def serve(
    port: Annotated[int, typer.Option("--port", min=1, max=65535)] = 8050,
    host: Annotated[
        str, typer.Option("--host", help="Interface (default: this machine only).")
    ] = "127.0.0.1",
    project: Annotated[Path, typer.Option("--project")] = DEFAULT_PROJECT,
) -> None:
    """Start the web interface (Optimization and Deorbiting tabs) on http://HOST:PORT."""
    try:
        import uvicorn

        from baretether.web.app import create_app
    except ImportError:
        fail("the web interface needs its extra: pip install 'baretether[web]'")
    err.print(f"baretether web interface on http://{host}:{port} (project {project})")
    try:
        # Ctrl-C: uvicorn stops serving, then the app's shutdown cancels the jobs (running
        # deorbits keep what they computed) and waits for them
        uvicorn.run(create_app(project, host=host), host=host, port=port, log_level="warning")
    except KeyboardInterrupt:  # a second Ctrl-C during that wait
        err.print("stopped")
        raise typer.Exit(code=130) from None


cache_app = typer.Typer(help="The cache of environment tables and compiled kernels.")
app.add_typer(cache_app, name="cache")


@cache_app.command("info")
def cache_info() -> None:
    """Where the cache is, its size against its limit, and its entries (least recently used
    first)."""
    import datetime as dt

    from baretether.cache import cache_dir, cache_entries, limit_bytes

    entries = cache_entries()
    total = sum(e["bytes"] for e in entries)
    table = Table(
        title=f"{cache_dir()}: {total / 1e6:.1f} MB of {limit_bytes() / 1e6:.0f} MB",
        title_justify="left",
        show_edge=False,
    )
    table.add_column("kind", justify="left")
    table.add_column("size", justify="right")
    table.add_column("last used", justify="right")
    for e in entries:
        used = dt.datetime.fromtimestamp(e["used"]).strftime("%Y-%m-%d %H:%M")
        table.add_row(e["kind"], f"{e['bytes'] / 1e6:.1f} MB", used)
    console.print(table)
    console.print("limit: $BARETETHER_CACHE_LIMIT_MB; least recently used entries go first")


@cache_app.command("clear")
def cache_clear(
    kind: Annotated[
        str | None,
        typer.Option(
            "--kind", help="Only entries of this kind (as `cache info` names them, e.g. numba)."
        ),
    ] = None,
) -> None:
    """Remove the cache's entries; they are rebuilt when next needed (the environment tables in
    about a minute, the compiled kernels in a few)."""
    from baretether.cache import cache_entries, clear_cache

    kinds = sorted({e["kind"] for e in cache_entries()})
    if kind is not None and kind not in kinds:
        fail(f"--kind {kind!r}: the cache holds {', '.join(kinds) or 'nothing'}")
    count, freed = clear_cache(kind)
    err.print(f"removed {count} entries, {freed / 1e6:.1f} MB")
