"""Screenshots of the web interface's two tabs, from the example mission, for the docs.

Run: .venv/bin/python docs/screenshots.py   (needs Debian's chromium and the 'web' and
playwright packages). Writes docs/web_optimization.png and docs/web_deorbiting.png.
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
            page.select_option('#form-deorbit [name="numerics.integrator"]', '"circular"')
            page.fill('#form-deorbit [name="numerics.step"]', "3600")
            page.dispatch_event('#form-deorbit [name="numerics.step"]', "change")
            page.click("#run-deorbit")
            page.wait_for_selector("#plots-deorbit #plot-electrical .main-svg", timeout=300_000)
            page.screenshot(path=str(DOCS / "web_deorbiting.png"))
            browser.close()
        server.should_exit = True
    print("wrote docs/web_optimization.png and docs/web_deorbiting.png")


if __name__ == "__main__":
    main()
