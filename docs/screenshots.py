"""Screenshots of the web interface's two tabs, from the example mission, for the docs.

Run: .venv/bin/python docs/screenshots.py   (needs Debian's chromium and the 'web' and
playwright packages). Writes docs/web_optimization.png, docs/web_deorbiting.png and
docs/web_batch.png (a three-case scan over the tether length, circular model, opened from the
run list: its figure and its table of cases).
"""

from __future__ import annotations

import socket
import tempfile
import threading
import time
from pathlib import Path

import uvicorn
from playwright.sync_api import sync_playwright

from baretether.web.app import create_app

DOCS = Path(__file__).parent
ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


def main() -> None:
    with tempfile.TemporaryDirectory() as folder, socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
        s.close()
        server = uvicorn.Server(
            uvicorn.Config(
                create_app(Path(folder)), host="127.0.0.1", port=port, log_level="warning"
            )
        )
        threading.Thread(target=server.run, daemon=True).start()
        while not server.started:
            time.sleep(0.1)
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path="/usr/bin/chromium", args=ARGS)
            page = browser.new_page(viewport={"width": 1400, "height": 1000})
            page.goto(f"http://127.0.0.1:{port}")
            page.wait_for_selector('#form-optimize [name="tether.width_cm"]')
            page.click("#run-optimize")
            page.wait_for_selector(
                "#plots-optimize #plot-design-diagram .main-svg", timeout=300_000
            )
            page.screenshot(path=str(DOCS / "web_optimization.png"))
            page.click("#tab-deorbit")
            page.click('#form-deorbit details[data-section="numerics"] summary')  # folded
            page.select_option('#form-deorbit [name="numerics.integrator"]', '"circular"')
            page.fill('#form-deorbit [name="numerics.step"]', "3600")
            page.dispatch_event('#form-deorbit [name="numerics.step"]', "change")
            page.click("#run-deorbit")
            page.wait_for_selector("#plots-deorbit #plot-electrical .main-svg", timeout=300_000)
            page.screenshot(path=str(DOCS / "web_deorbiting.png"))
            scan_folder(Path(folder))
            page.reload()
            page.locator("a.batch").first.click()
            page.wait_for_function(
                "document.querySelector('#compliance-view img') && "
                "document.querySelector('#compliance-view img').naturalWidth > 0"
            )
            page.locator("#compliance-view").screenshot(path=str(DOCS / "web_batch.png"))
            browser.close()
        server.should_exit = True
    print("wrote docs/web_optimization.png, docs/web_deorbiting.png and docs/web_batch.png")


def scan_folder(project: Path) -> None:
    """A small scan in the project (the API's, as `baretether scan` makes it)."""
    from baretether import api

    api.scan(
        api.example("betsma_manual"),
        ["tether.length_km=2:4:1"],
        ['numerics.integrator="circular"', "numerics.step=3600.0"],
        project=project,
    )


if __name__ == "__main__":
    main()
