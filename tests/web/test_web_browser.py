"""End-to-end tests of the web interface in a real headless browser (Debian's chromium driven by
Playwright): the form for the example mission (labelled from the schema, advanced fields folded),
an optimization and a circular-model deorbit with their plots and numbers, a field error shown
beside its field, two tabs computing at once, a saved run reopened, a compliance folder's view
and a scan's table of cases; the server has a token, the page is opened by its ``/?token=``
link as `serve` prints it. Skipped when chromium or playwright is missing (.ci/run installs
both)."""

from __future__ import annotations

import json
import os
import shutil
import socket
import threading
import time
from pathlib import Path

import pytest

playwright_api = pytest.importorskip("playwright.sync_api")
uvicorn = pytest.importorskip("uvicorn")
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
TOKEN = "browser-test-token-0123456789"
pytestmark = pytest.mark.skipif(not os.path.exists(CHROMIUM), reason="needs Debian's chromium")
ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    from baretether.web.app import create_app

    project = tmp_path_factory.mktemp("web") / "project"
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    app = create_app(project, token=TOKEN)  # as `serve` runs it: the page opens by its link
    config = uvicorn.Config(app, host="127.0.0.1", port=port, log_level="warning")
    srv = uvicorn.Server(config)
    thread = threading.Thread(target=srv.run, daemon=True)
    thread.start()
    for _ in range(100):
        if srv.started:
            break
        time.sleep(0.1)
    yield f"http://127.0.0.1:{port}/?token={TOKEN}", project
    srv.should_exit = True
    thread.join(timeout=10)


@pytest.fixture(scope="module")
def browser():
    with playwright_api.sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, headless=True, args=ARGS)
        yield b
        b.close()


def _field(page, tab: str, name: str):
    return page.locator(f'#form-{tab} [name="{name}"]')


def _unfold(page, tab: str, section: str) -> None:
    """Open a section's folded advanced fields (the numerics are folded unless set)."""
    details = page.locator(f'#form-{tab} details[data-section="{section}"]')
    if details.get_attribute("open") is None:
        details.locator("summary").click()


def test_optimize_deorbit_errors_and_reopen(server, browser, tmp_path: Path) -> None:
    url, project = server
    page = browser.new_page(viewport={"width": 1400, "height": 1000})
    page.goto(url)
    page.wait_for_selector('#form-optimize [name="tether.width_cm"]')
    page.click("#load-example")
    # an invalid value shows its error beside the field
    _field(page, "optimize", "tether.width_cm").fill("-1")
    page.click("#run-optimize")
    error = page.locator('#form-optimize [data-error="tether.width_cm"]')
    error.wait_for(state="visible")
    page.wait_for_function(
        "document.querySelector('#form-optimize [data-error=\"tether.width_cm\"]')"
        ".textContent.length > 0"
    )
    assert "> 0" in error.text_content()
    _field(page, "optimize", "tether.width_cm").fill("1")
    # the optimization
    page.click("#run-optimize")
    cell = page.locator('#result-optimize [data-key="optimal_L_over_h23"]')
    cell.wait_for(timeout=180_000)
    assert float(cell.text_content()) > 1e5
    page.wait_for_selector("#plots-optimize #plot-design-pi .main-svg", timeout=60_000)
    page.wait_for_selector("#plots-optimize #plot-design-pareto .main-svg", timeout=60_000)
    page.screenshot(path=str(tmp_path / "optimization.png"), full_page=True)
    # the deorbit, circular model, in the other tab
    page.click("#tab-deorbit")
    # fields are labelled from the schema's docs, the key in the tooltip; the advanced ones
    # (material constants, the inert segment, insulation, numerics) folded until opened
    label = page.locator('#form-deorbit label[data-key="tether.hc_potential_drop_V"]')
    assert label.text_content().startswith("Hollow-cathode potential drop")
    assert label.text_content().endswith("[V]") or "[V]" in label.text_content()
    assert label.get_attribute("title").startswith("tether.hc_potential_drop_V: ")
    assert _field(page, "deorbit", "tether.length_km").is_visible()
    assert not _field(page, "deorbit", "tether.inert_length_ratio").is_visible()
    assert not _field(page, "deorbit", "numerics.integrator").is_visible()
    _unfold(page, "deorbit", "numerics")
    _field(page, "deorbit", "numerics.integrator").select_option('"circular"')
    _field(page, "deorbit", "numerics.step").fill("3600")
    _field(page, "deorbit", "numerics.step").dispatch_event("change")
    page.click("#run-deorbit")
    days = page.locator('#result-deorbit [data-key="deorbit_time_days"]')
    days.wait_for(timeout=180_000)
    assert float(days.text_content()) > 10.0
    for kind in ("elements", "electrical", "mass"):
        page.wait_for_selector(f"#plots-deorbit #plot-{kind} .main-svg", timeout=60_000)
    page.screenshot(path=str(tmp_path / "deorbiting.png"), full_page=True)
    # a saved run reopens after a reload
    page.reload()
    page.wait_for_selector("#runs .reopen")
    page.locator("#runs .reopen", has_text="run_0001").click()
    page.locator('#result-deorbit [data-key="deorbit_time_days"]').wait_for(timeout=60_000)
    assert (project / "run_0001" / "history.csv").exists()
    # and compares with itself: an overlay figure appears
    page.locator('#runs .pick[value="run_0001"]').check()
    page.click("#compare")
    page.wait_for_selector("#plot-compare .main-svg", timeout=60_000)
    # ranges and units are shown beside the labels
    assert "> 0" in page.locator("#form-deorbit").inner_text()
    page.close()


def test_two_tabs_at_once(server, browser) -> None:
    url, _ = server
    pages = [browser.new_page() for _ in range(2)]
    for k, page in enumerate(pages):
        page.goto(url)
        page.wait_for_selector('#form-optimize [name="tether.width_cm"]')
        page.click("#tab-deorbit")
        _unfold(page, "deorbit", "numerics")
        _field(page, "deorbit", "numerics.integrator").select_option('"circular"')
        _field(page, "deorbit", "numerics.step").fill("3600")
        _field(page, "deorbit", "tether.length_km").fill(str(2.5 + 0.5 * k))
        _field(page, "deorbit", "tether.length_km").dispatch_event("change")
    for page in pages:
        page.click("#run-deorbit")
    values, names = [], []
    for page in pages:
        cell = page.locator('#result-deorbit [data-key="deorbit_time_days"]')
        cell.wait_for(timeout=180_000)
        values.append(float(cell.text_content()))
        names.append(page.inner_text("#run-title-deorbit"))
    assert values[0] > values[1] > 0  # the longer tether deorbits faster
    # issue 42, item 2: the two runs compared side by side, numbers and figure
    page = pages[0]
    page.reload()
    page.wait_for_selector("#runs .reopen")
    for name in names:
        page.locator(f'#runs .pick[value="{name}"]').check()
    page.click("#compare")
    row = page.locator('#compare-table tr[data-key="deorbit_time_days"]')
    row.wait_for(timeout=60_000)
    cells = [float(c) for c in row.locator("td").all_text_contents()]
    header = page.locator("#compare-table tr").first.inner_text().split("\t")[1:]
    assert sorted(header) == sorted(names)  # one column per ticked run (the list's order)
    shown = dict(zip(header, cells, strict=True))
    assert [shown[n] for n in names] == pytest.approx(values, rel=1e-3)
    page.wait_for_selector("#plot-compare .main-svg", timeout=60_000)
    for page in pages:
        page.close()


def test_compliance_view(server, browser) -> None:
    """A compliance folder (written by the one batch writer from ten samples) is listed with its
    verdicts and opens the Compliance view: the rules' table, tethered beside natural, and the
    re-entry figure (the image loads)."""
    from baretether.config import mission_from_toml
    from baretether.examples import example_text
    from baretether.io import results, runs
    from baretether.studies.registry import STUDIES

    url, project = server
    folder = results.new_run_folder(project, "cmp")
    results.write_mission(folder, mission_from_toml(example_text("betsma_manual")))
    rows = [
        {"case": k, "deorbit_time_days": 200.0 + k, "reentry_time_days": 230.0 + k,
         "status": "reentered", "expected_cuts_to_reentry": 0.02,
         "cut_probability_to_reentry": 0.0198, "cuts": int(k == 0), "first_cut_days": None,
         "kept_length_km": None, "expected_collisions_1cm": 1e-3,
         "expected_collisions_10cm": 1e-4, "natural_deorbit_time_days": 9132.25,
         "natural_reentry_time_days": None, "natural_status": "time-limit",
         "natural_expected_collisions_1cm": 1e-2, "natural_expected_collisions_10cm": 1e-3}
        for k in range(10)
    ]  # fmt: skip
    runs.write_batch_results(folder, STUDIES["cmp"], [], rows, 10, True)
    (folder / "cases").mkdir()
    for row in rows:  # the rows as the case writer leaves them
        (folder / "cases" / f"case_{row['case']:04d}.json").write_text(json.dumps(row))
    page = browser.new_page(viewport={"width": 1400, "height": 1000})
    page.goto(url)
    page.wait_for_selector("a.study")
    page.click("a.study")
    page.wait_for_selector("#study-title")
    view = page.inner_text("#study-view")
    assert f"compliance study: {folder.name} (10 of 10 samples)" in view
    assert "undecided: more samples" in view and "not compliant" in view
    assert "natural decay" in page.locator("#study-table tr").first.inner_text()
    page.wait_for_function(
        "document.querySelector('#study-view img') && "
        "document.querySelector('#study-view img').naturalWidth > 0"
    )
    page.wait_for_selector(f"#cases-{folder.name}")  # and its table of cases
    assert page.locator(f"#cases-{folder.name} tr").count() == 11  # the header and 10 cases
    # issue 38, item 7: the view shows the compliance statement, the document report writes
    statement = page.frame_locator("#study-statement")
    assert "Compliance statement" in statement.locator("#statement-title").inner_text()
    page.close()


def test_the_compliance_statement_renders_and_every_number_is_the_summarys(
    tmp_path, browser
) -> None:
    """Issue 38, item 7: `baretether report cmp_NNNN` writes the compliance statement
    (report.html, self-contained); rendered in Chromium, every marked number (data-key: its
    path in summary.json) holds summary.json's value, and a percentage shows it to 0.1 %."""
    from typer.testing import CliRunner

    from baretether.cli import app
    from baretether.config import mission_from_toml
    from baretether.examples import example_text
    from baretether.io import results, runs
    from baretether.studies.registry import STUDIES

    folder = results.new_run_folder(tmp_path / "project", "cmp")
    results.write_mission(folder, mission_from_toml(example_text("betsma_manual")))
    rows = [
        {"case": k, "deorbit_time_days": 200.0 + k, "reentry_time_days": 230.0 + 90 * k,
         "status": "reentered", "expected_cuts_to_reentry": 0.02,
         "cut_probability_to_reentry": 0.0198, "cuts": int(k == 3), "deployment_failed": k == 9,
         "emitter_failures": 0, "first_cut_days": None, "kept_length_km": None,
         "expected_collisions_1cm": 1e-3, "expected_collisions_10cm": 1e-4,
         "natural_deorbit_time_days": 9132.25, "natural_reentry_time_days": None,
         "natural_status": "time-limit", "natural_expected_collisions_1cm": 1e-2,
         "natural_expected_collisions_10cm": 1e-3}
        for k in range(10)
    ]  # fmt: skip
    runs.write_batch_results(folder, STUDIES["cmp"], [], rows, 10, True, notes=["a note"])
    result = CliRunner().invoke(app, ["report", str(folder)])
    assert result.exit_code == 0, result.output
    summary = json.loads((folder / "summary.json").read_text())
    page = browser.new_page()
    page.goto((folder / "report.html").as_uri())
    assert "Compliance statement" in page.inner_text("#statement-title")
    for section in (
        "Verdicts",
        "Time to re-entry",
        "Late samples by cause",
        "Collision ledger",
        "Method",
        "Models and data",
        "Assumptions and limits",
        "How to reproduce",
    ):
        assert page.locator("h2", has_text=section).count() == 1, section  # fmt: skip
    marked = page.eval_on_selector_all(
        "span.n", "els => els.map(e => [e.dataset.key, e.dataset.value, e.textContent])"
    )
    assert len(marked) > 40
    for key, value, text in marked:
        expected = summary
        for part in key.split("."):
            expected = expected[int(part)] if isinstance(expected, list) else expected[part]
        assert json.loads(value) == expected, key
        if text.endswith(" %"):
            assert text == f"{100 * expected:.1f} %", key
    assert page.locator("img").evaluate("i => i.naturalWidth") > 0  # the CDF, embedded
    page.close()


def test_batch_view(server, browser) -> None:
    """A scan folder (the one batch writer, five cases over the tether length) is listed and
    opens its figures and its table of cases: the inputs and numbers of every case."""
    from baretether.config import mission_from_toml
    from baretether.examples import example_text
    from baretether.io import results, runs
    from baretether.studies.registry import STUDIES

    url, project = server
    folder = results.new_run_folder(project, "scan")
    results.write_mission(folder, mission_from_toml(example_text("betsma_manual")))
    (folder / "cases").mkdir()
    rows = [
        {"case": k, "tether.length_km": 2.0 + 0.5 * k, "status": "reentered",
         "deorbit_time_days": 200.0 - 20 * k, "reentry_time_days": 210.0 - 20 * k,
         "cut_probability": 0.02 + 0.002 * k}
        for k in range(5)
    ]  # fmt: skip
    runs.write_batch_results(folder, STUDIES["scan"], ["tether.length_km"], rows, 5, True)
    for row in rows:  # the rows as the case writer leaves them
        (folder / "cases" / f"case_{row['case']:04d}.json").write_text(json.dumps(row))
    page = browser.new_page(viewport={"width": 1400, "height": 1000})
    page.goto(url)
    page.wait_for_selector("a.study")
    page.locator("a.study", has_text=folder.name).click()
    page.wait_for_selector(f"#cases-{folder.name}")
    assert page.inner_text("#study-title") == f"scan: {folder.name} (5 of 5 cases)"
    table = page.locator(f"#cases-{folder.name}")
    assert table.locator("tr").count() == 6
    assert "tether.length_km" in table.locator("tr").first.inner_text()
    assert "\t160\t" in table.locator("tr").nth(3).inner_text()  # case 2: 200 − 40 days
    page.wait_for_function(
        "[...document.querySelectorAll('#study-view img')].length >= 2 && "
        "[...document.querySelectorAll('#study-view img')].every(i => i.naturalWidth > 0)"
    )
    page.close()


def test_rigid_tether_run(server, browser) -> None:
    """A rigid tether's run (the manual's example tumbles at day 10): the page says TUMBLED
    first, lists the libration numbers and draws the libration figure."""
    from baretether.config import mission_from_toml, with_overrides
    from baretether.examples import example_text
    from baretether.io import results, runs
    from baretether.mission.deorbit import run_deorbit

    url, project = server
    mission = with_overrides(
        mission_from_toml(example_text("betsma_manual")),
        ['models.attitude="rigid"', 'numerics.stop="time"', "numerics.max_days=12.0"],
    )
    folder = results.new_run_folder(project, "run")
    results.write_mission(folder, mission)
    runs.write_deorbit_results(folder, mission, run_deorbit(mission))
    page = browser.new_page(viewport={"width": 1400, "height": 1000})
    page.goto(url)
    page.wait_for_selector("#runs .reopen")
    page.locator("#runs .reopen", has_text=folder.name).click()
    page.wait_for_selector("#tumbled-deorbit")
    assert "TUMBLED at day 10." in page.inner_text("#tumbled-deorbit")
    cell = page.locator('#result-deorbit [data-key="attitude.max_inplane_deg"]')
    assert float(cell.text_content()) > 90.0
    page.wait_for_selector("#plots-deorbit #plot-libration .main-svg", timeout=60_000)
    page.close()


def _wait_title(page, words: str, timeout: int = 300_000) -> str:
    page.wait_for_function(
        f"document.querySelector('#study-title') && "
        f"document.querySelector('#study-title').textContent.includes({json.dumps(words)})",
        timeout=timeout,
    )
    return page.inner_text("#study-title")


def test_studies_run_from_the_page(server, browser, tmp_path: Path) -> None:
    """Issue 42, item 1: the Studies tab runs a scan, a Monte Carlo and a compliance study from
    the page (the mission's form with [uncertainty] labelled from the schema, the study's own
    inputs from the registry's request forms), follows their progress and opens their views
    (the study's table and figures, its cases; the compliance statement). A refused request
    names its field beside the input. On the previous main the page had no Studies tab and
    POST /api/jobs refused every kind but deorbit and optimize."""
    url, project = server
    page = browser.new_page(viewport={"width": 1400, "height": 1000})
    page.goto(url)
    page.wait_for_selector('#form-optimize [name="tether.width_cm"]')
    page.click("#tab-study")
    label = page.locator('#form-study label[data-key="uncertainty.deployment_failure_probability"]')
    assert label.text_content().startswith("Deployment failure probability")
    _unfold(page, "study", "numerics")
    _field(page, "study", "numerics.integrator").select_option('"circular"')
    _field(page, "study", "numerics.step").fill("3600")
    _field(page, "study", "numerics.stop").select_option('"time"')  # 60 days of each case
    _field(page, "study", "numerics.max_days").fill("60")
    _field(page, "study", "numerics.max_days").dispatch_event("change")
    # a scan over the tape's length: a range without its key is refused, beside the input
    page.select_option("#study-kind", "scan")
    row = page.locator(".scan-range").first
    row.locator('[data-part="start"]').fill("2")
    page.click("#run-study")
    error = page.locator('#request-study [data-error="request.params"]')
    page.wait_for_function(
        "document.querySelector('#request-study [data-error=\"request.params\"]')"
        ".textContent.length > 0"
    )
    assert "section.key=START:STOP:STEP" in error.text_content()
    row.locator(".range-key").fill("tether.length_km")
    row.locator('[data-part="stop"]').fill("3")
    row.locator('[data-part="step"]').fill("1")
    page.click("#run-study")
    title = _wait_title(page, "(2 of 2 cases)")
    assert title.startswith("scan: scan_")
    name = title.split()[1]
    assert page.locator(f"#cases-{name} tr").count() == 3  # the header and two cases
    page.wait_for_function(
        "[...document.querySelectorAll('#study-view img')].length >= 1 && "
        "[...document.querySelectorAll('#study-view img')].every(i => i.naturalWidth > 0)"
    )
    page.locator("#study-view").screenshot(path=str(tmp_path / "scan.png"))
    # a Monte Carlo over the satellite's mass, entered in [uncertainty]'s table
    page.click("#form-study .vary-add")
    vary = page.locator("#form-study .vary-row").first
    vary.locator(".vary-key").fill("satellite.mass_kg")
    vary.locator('[data-part="distribution"]').select_option("uniform")
    vary.locator('[data-part="min"]').fill("900")
    vary.locator('[data-part="max"]').fill("1100")
    vary.locator('[data-part="max"]').dispatch_event("change")
    page.select_option("#study-kind", "mc")
    page.fill("#study-samples", "3")
    page.click("#run-study")
    title = _wait_title(page, "(3 of 3 cases)")
    assert title.startswith("Monte Carlo: mc_")
    cases = page.locator(f"#cases-{title.split()[2]}")
    assert "satellite.mass_kg" in cases.locator("tr").first.inner_text()
    # a compliance study of three samples: its verdicts and the statement to sign (the
    # averaged model at its default step: a 1-hour cap makes each natural decay ~100 s)
    _field(page, "study", "numerics.step").fill("")
    _field(page, "study", "numerics.stop").select_option('"perigee"')
    _field(page, "study", "numerics.max_days").fill("")
    _field(page, "study", "numerics.max_days").dispatch_event("change")
    page.select_option("#study-kind", "cmp")
    page.fill("#study-samples", "3")
    page.click("#run-study")
    title = _wait_title(page, "(3 of 3 samples)")
    assert title.startswith("compliance study: cmp_")
    assert "natural decay" in page.locator("#study-table tr").first.inner_text()
    statement = page.frame_locator("#study-statement")
    assert "Compliance statement" in statement.locator("#statement-title").inner_text()
    assert (project / title.split()[2] / "summary.json").exists()  # an ordinary study folder
    page.close()


def test_a_design_requirement_from_the_page(server, browser) -> None:
    """Issue 42, item 1: the Optimization tab's design search: a requirement ("reentry_years
    <=5", flown by the averaged model) returns the lightest design meeting it, shown beside the
    optimum; a refused requirement names what is allowed beside its input."""
    url, _ = server
    page = browser.new_page(viewport={"width": 1400, "height": 1000})
    page.goto(url)
    page.wait_for_selector('#form-optimize [name="tether.width_cm"]')
    page.locator(".requirement").first.fill("lifetime<5")
    page.click("#run-optimize")
    page.wait_for_function(
        "document.querySelector('#request-optimize [data-error=\"request.require\"]')"
        ".textContent.length > 0"
    )
    assert "reentry_years" in page.inner_text('#request-optimize [data-error="request.require"]')
    page.locator(".requirement").first.fill("reentry_years<=5")
    page.click("#run-optimize")
    status = page.locator('#result-optimize [data-key="requirement.status"]')
    status.wait_for(timeout=300_000)
    assert status.text_content() == "met"
    design = page.inner_text('#result-optimize [data-key="requirement.design.overrides"]')
    assert "tether.length_km=" in design and "tether.width_cm=" in design
    mass = page.inner_text('#result-optimize [data-key="requirement.design.tether_system_mass_kg"]')
    assert float(mass) > 0
    page.close()


def test_an_uploaded_file_fills_the_form_and_nothing_is_missing(server, browser) -> None:
    """Issue 42: after uploading a mission file that leaves a choice unset (the TLE example's
    solar activity), its select says "(default)" (the previous main showed "—", read as
    "nothing"), the orbit's TLE is in the form, and the page requests nothing that is not
    there (the previous main logged a 404: the browser's icon request)."""
    from importlib import resources

    url, _ = server
    page = browser.new_page(viewport={"width": 1400, "height": 1000})
    missing: list[str] = []
    page.on("response", lambda r: missing.append(r.url) if r.status == 404 else None)
    page.goto(url)
    page.wait_for_selector('#form-optimize [name="tether.width_cm"]')
    example = resources.files("baretether.examples").joinpath("tle.toml")
    page.set_input_files("#upload", str(example))
    page.wait_for_function(
        "document.querySelector('#form-optimize [name=\"orbit.tle\"]').value.includes('28057')"
    )
    select = page.locator('#form-optimize [name="models.solar_activity"]')
    assert select.evaluate("s => s.options[s.selectedIndex].textContent") == "(default)"
    page.wait_for_timeout(500)
    assert not missing, missing
    page.close()
