"""The web server stays responsive while every worker computes (issue 31, item 2).

Run: python benchmarks/bench_web.py. Starts the server on a free loopback port (a thread, as
`serve` runs it, with a token), submits one long deorbit per worker (a slow decay for ten
years: they compute until cancelled), then times 200 GET / and 200 GET /api/jobs/ID while they
run; prints p50, p99 and max; cancels the jobs. Prints; asserts nothing.
"""

from __future__ import annotations

import json
import socket
import tempfile
import threading
import time
import urllib.request
from pathlib import Path

TOKEN = "bench-token-0123456789abcdef"


def main(workers: int = 1) -> None:
    import uvicorn

    from baretether.web.app import create_app

    with tempfile.TemporaryDirectory() as tmp:
        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            port = s.getsockname()[1]
        app = create_app(Path(tmp) / "project", token=TOKEN, workers=workers)
        server = uvicorn.Server(
            uvicorn.Config(app, host="127.0.0.1", port=port, log_level="warning")
        )
        threading.Thread(target=server.run, daemon=True).start()
        while not server.started:
            time.sleep(0.05)
        base = f"http://127.0.0.1:{port}"

        def call(path: str, body: dict | None = None) -> dict | str:
            data = json.dumps(body).encode() if body is not None else None
            request = urllib.request.Request(
                base + path, data=data, method="POST" if data else "GET"
            )
            request.add_header("Authorization", f"Bearer {TOKEN}")
            request.add_header("Content-Type", "application/json")
            with urllib.request.urlopen(request, timeout=30) as reply:
                text = reply.read().decode()
            return (
                json.loads(text) if reply.headers.get_content_type() == "application/json" else text
            )

        mission = call("/api/example")
        mission["orbit"]["apogee_altitude_km"] = 1400.0
        mission["tether"]["length_km"] = 0.5
        mission["numerics"].update(max_days=3650.0, stop="time")
        jobs = [
            call("/api/jobs", {"kind": "deorbit", "mission": mission})["job"]
            for _ in range(workers)
        ]
        # until every job has simulated a day: the children are propagating (not importing)
        while not all(call(f"/api/jobs/{j}").get("days", 0.0) > 1.0 for j in jobs):
            time.sleep(0.2)
        for label, path in (("GET /", "/"), ("GET /api/jobs/ID", f"/api/jobs/{jobs[0]}")):
            times = []
            for _ in range(200):
                t0 = time.perf_counter()
                call(path)
                times.append(1e3 * (time.perf_counter() - t0))
            times.sort()
            print(f"{label:18s} while {workers} worker(s) compute: p50 {times[100]:6.1f} ms  "
                  f"p99 {times[197]:6.1f} ms  max {times[-1]:6.1f} ms")  # fmt: skip
        days = call(f"/api/jobs/{jobs[0]}")["days"]
        print(f"(the job had simulated {days:.0f} days)")
        for j in jobs:
            call(f"/api/jobs/{j}/cancel", {})
        server.should_exit = True
        app.state.jobs.shutdown()


if __name__ == "__main__":
    main()
