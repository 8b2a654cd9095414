"""Screenshots of the web interface's three tabs, from the example mission, for the docs.

Run: .venv/bin/python docs/screenshots.py   (needs Debian's chromium and the 'web' and
playwright packages). Writes docs/web_optimization.png, docs/web_deorbiting.png,
docs/web_studies.png (the Studies tab set for a three-case scan over the tether length, circular
model), docs/web_batch.png (that scan's view once run from the page: its figures and its table of
cases) and docs/web_compliance.png (a three-sample compliance study's view, run from the page).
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
            studies(page)
            browser.close()
        server.should_exit = True
    print("wrote docs/web_optimization.png, web_deorbiting.png, web_studies.png, web_batch.png "
          "and web_compliance.png")  # fmt: skip


def wait_for_view(page, words: str) -> None:
    """Until the study's view is open with ``words`` in its title and its figures loaded."""
    page.wait_for_function(
        "document.querySelector('#study-title') && "
        f"document.querySelector('#study-title').textContent.includes('{words}') && "
        "[...document.querySelectorAll('#study-view img')].every(i => i.naturalWidth > 0)",
        timeout=600_000,
    )


def studies(page) -> None:
    """The Studies tab: a two-case scan over the tape's length run from the page (its form,
    its inputs and its view), then a three-sample compliance study (its verdicts beside the
    natural decay and the statement)."""
    page.click("#tab-study")
    numerics = page.locator('#form-study details[data-section="numerics"]')
    if numerics.get_attribute("open") is None:  # open already when the mission sets one
        numerics.locator("summary").click()
    page.select_option('#form-study [name="numerics.integrator"]', '"circular"')
    page.select_option("#study-kind", "scan")
    row = page.locator(".scan-range").first
    row.locator(".range-key").fill("tether.length_km")
    for part, value in (("start", "2"), ("stop", "4"), ("step", "1")):
        row.locator(f'[data-part="{part}"]').fill(value)
    page.screenshot(path=str(DOCS / "web_studies.png"))  # the form and the study's inputs
    page.click("#run-study")
    wait_for_view(page, "(3 of 3 cases)")
    page.locator("#study-view").screenshot(path=str(DOCS / "web_batch.png"))
    page.fill('#form-study [name="numerics.step"]', "")  # the averaged model's own step
    page.dispatch_event('#form-study [name="numerics.step"]', "change")
    page.select_option("#study-kind", "cmp")
    page.fill("#study-samples", "3")
    page.click("#run-study")
    wait_for_view(page, "(3 of 3 samples)")
    page.locator("#study-view").screenshot(path=str(DOCS / "web_compliance.png"))


if __name__ == "__main__":
    main()
