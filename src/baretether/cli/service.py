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
    token: Annotated[
        str | None,
        typer.Option(
            "--token",
            envvar="BARETETHER_TOKEN",
            help="The token every request must carry (default: a new random one, printed).",
        ),
    ] = None,
    no_token: Annotated[
        bool,
        typer.Option("--no-token", help="No token (only on a loopback address; not advised)."),
    ] = False,
    max_queued: Annotated[
        int, typer.Option("--max-queued", help="Jobs that may wait at once (then 429).", min=1)
    ] = 20,
    workers: Annotated[
        int, typer.Option("--workers", help="Jobs computing at once, each in its process.", min=1)
    ] = 1,
    job_timeout: Annotated[
        float, typer.Option("--job-timeout", help="A job's time limit [s].", min=1.0)
    ] = 3600.0,
    job_memory_mb: Annotated[
        int, typer.Option("--job-memory-mb", help="A job's address-space limit [MiB].", min=512)
    ] = 8192,
    max_project_mb: Annotated[
        float,
        typer.Option(
            "--max-project-mb",
            help="No new job past this project size [MB]; a running job that passes it stops.",
            min=1,
        ),
    ] = 4096.0,
) -> None:
    """Start the web interface (Optimization and Deorbiting tabs) on http://HOST:PORT; print
    its URL with the token (every request but /health needs it). Jobs compute in processes of
    their own (--workers at once), never in the server's."""
    try:
        import uvicorn

        from baretether.web.app import create_app
        from baretether.web.auth import new_token
        from baretether.web.middleware import LOOPBACK_HOSTS
        from baretether.web.worker import JobLimits
    except ImportError:
        fail("the web interface needs its extra: pip install 'baretether[web]'")
    if no_token and token is not None:
        fail("--no-token and --token (or BARETETHER_TOKEN) exclude each other: give one of them")
    if no_token and host not in LOOPBACK_HOSTS:
        fail(f"--no-token is refused with --host {host}: anyone who reaches it could run jobs")
    if token is not None and len(token) < 16:
        fail("--token: at least 16 characters (or leave it out for a random one)")
    secret = None if no_token else (token or new_token())
    if no_token:
        err.print("[yellow]warning:[/] no token: every local user can use this server")
    if host not in LOOPBACK_HOSTS:
        err.print(f"[yellow]warning:[/] --host {host}: the server is reachable from other machines")
    address = f"http://{host}:{port}/" + (f"?token={secret}" if secret else "")
    err.print(f"baretether web interface on {address} (project {project})", soft_wrap=True)
    try:
        # Ctrl-C: uvicorn stops serving, then the app's shutdown cancels the jobs (running
        # deorbits keep what they computed) and waits for them
        limits = JobLimits(timeout_s=job_timeout, memory_mb=job_memory_mb)
        app_ = create_app(
            project, host=host, token=secret, max_queued=max_queued, workers=workers,
            limits=limits, budget_mb=max_project_mb,
        )  # fmt: skip
        uvicorn.run(app_, host=host, port=port, log_level="warning")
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
