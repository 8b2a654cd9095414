"""The studies' registry and its consumers (issue 41, items 1 and 6): every study is complete,
nothing outside studies/ branches on a study's name, and a new kind of study is one module and
one registry line away from the API, the run folders, `runs`, `show`, `plot` and the web page."""

from __future__ import annotations

import ast
import json
import pickle
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

import baretether
from baretether.config import Mission
from baretether.io.plots import BATCH_FIGURES
from baretether.io.runs import CASE_ROW_KEYS
from baretether.studies import registry
from baretether.studies.engine import Case, CaseOutcome, case_mission
from baretether.studies.study import Prepared, Study, StudyFacts, StudyTable

PACKAGE = Path(baretether.__file__).parent


def test_every_study_is_complete() -> None:
    """Each registered study: a unique prefix, row keys holding what every case row must hold
    (io.runs.CASE_ROW_KEYS), figures the plots can draw, and a runner that travels to process
    pools (picklable by reference)."""
    assert set(registry.STUDIES) == {"scan", "mc", "cmp"}
    for prefix, study in registry.STUDIES.items():
        assert study.prefix == prefix and registry.study_of(prefix) is study
        assert set(CASE_ROW_KEYS) - {"case"} <= set(study.row_keys)
        assert study.figures and all(name in BATCH_FIGURES for name in study.figures)
        assert pickle.loads(pickle.dumps(study.runner)) is study.runner
    with pytest.raises(ValueError, match="must be one of scan, mc, cmp"):
        registry.study_of("opt")


def _branches_on_a_prefix(path: Path, prefixes: set[str]) -> list[int]:
    """Lines of a module that compare with a study's prefix (``kind == "cmp"``, ``kind in
    ("scan", "mc")``) or key a table by one (``{"scan": ...}``): dispatch on the name."""
    tree = ast.parse(path.read_text())
    names: list[ast.AST] = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Compare):
            names += [node.left, *node.comparators]
        elif isinstance(node, ast.Dict):
            names += [key for key in node.keys if key is not None]
    lines = []
    for node in names:
        for const in ast.walk(node):
            if isinstance(const, ast.Constant) and const.value in prefixes:
                lines.append(const.lineno)
    return lines


def test_nothing_outside_studies_branches_on_a_study_name() -> None:
    """Outside studies/, no module compares a kind with a study's prefix or keys a table by
    one: storage, display, plots and the web dispatch on the registry (an API function or a
    command may still name its own study). The page (index.html) holds no prefix at all."""
    prefixes = set(registry.STUDIES)
    found = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        rel = path.relative_to(PACKAGE.parent).as_posix()
        # the package root maps the API's names to their module ("scan" is a function there)
        if not rel.startswith("baretether/studies/") and rel != "baretether/__init__.py":
            lines = _branches_on_a_prefix(path, prefixes)
            if lines:
                found[rel] = lines
    assert found == {}
    page = (PACKAGE / "web" / "index.html").read_text()
    assert not any(f'"{p}_' in page or f'"{p}"' in page for p in prefixes)


# A new kind of study, written as a user of the registry would: one module's worth of code.


def _toy_runner(mission: Mission, case: Case, keep_history: bool = False) -> CaseOutcome:
    """No deorbit: the case's number of days is its mass (enough for the plumbing)."""
    mass = case_mission(mission, case).satellite.mass_kg
    row = {"case": case.index, **case.inputs, "deorbit_time_days": mass,
           "reentry_time_days": mass + 10.0, "cut_probability": 0.0,
           "status": "reentered"}  # fmt: skip
    return CaseOutcome(case, row, None)


def _toy_prepare(mission: Mission, masses: list[float]) -> Prepared:
    cases = [
        Case(k, (f"satellite.mass_kg={m!r}",), {"satellite.mass_kg": m})
        for k, m in enumerate(masses)
    ]
    return Prepared(mission, cases, ["satellite.mass_kg"], len(cases), ["a toy"])


def _toy_statistics(rows: list[dict[str, Any]], facts: StudyFacts) -> dict[str, Any]:
    return {"heaviest_kg": max((r["deorbit_time_days"] for r in rows), default=None)}


def _toy_table(summary: dict[str, Any], rows: list[dict[str, Any]], keys: list[str]) -> StudyTable:
    return StudyTable("toy", [("quantity", "left"), ("value", "right")],
                      [["heaviest", f"{summary['heaviest_kg']:g} kg"]])  # fmt: skip


TOY = Study(
    prefix="toy",
    label="toy study",
    short_label="toy",
    unit="cases",
    prepare=_toy_prepare,
    row_keys=("deorbit_time_days", "reentry_time_days", "cut_probability", "status"),
    statistics=_toy_statistics,
    table=_toy_table,
    listing=lambda s: f"heaviest {s.get('heaviest_kg')} kg",
    figures=("histograms",),
    runner=_toy_runner,
)


@pytest.fixture()
def toy_registered(monkeypatch: pytest.MonkeyPatch):
    monkeypatch.setitem(registry.STUDIES, "toy", TOY)
    return TOY


def test_a_new_study_needs_only_its_module_and_a_registry_line(
    toy_registered: Study, tmp_path: Path
) -> None:
    """The toy study above, registered: the API runs it through the one batch path into a
    toy_NNNN folder (plan, case rows, cases.csv with its row keys, summary with its statistics
    and notes, its figure); `runs` lists it with its listing, `show` prints its table, `plot`
    draws its figures, and the web page's catalogue and run list offer it."""
    from fastapi.testclient import TestClient

    from baretether import api
    from baretether.cli import app
    from baretether.web.app import create_app

    project = tmp_path / "project"
    run = api.run_study("toy", api.example(), [400.0, 600.0], project=project)
    assert run.folder.name == "toy_0001" and run.complete
    summary = json.loads((run.folder / "summary.json").read_text())
    assert (summary["kind"], summary["heaviest_kg"]) == ("toy", 600.0)
    header = (run.folder / "cases.csv").read_text().splitlines()[0]
    assert header == (
        "case,satellite.mass_kg,deorbit_time_days,reentry_time_days,cut_probability,status"
    )
    assert (run.folder / "histograms.png").exists()
    cli = CliRunner()
    listed = cli.invoke(app, ["runs", "--project", str(project)])
    assert listed.exit_code == 0 and "toy_0001" in listed.output and "heaviest" in listed.output
    shown = cli.invoke(app, ["show", str(run.folder)])
    assert shown.exit_code == 0 and "600 kg" in shown.output
    drawn = cli.invoke(app, ["plot", str(run.folder), "--out", str(tmp_path / "figures")])
    assert drawn.exit_code == 0 and (tmp_path / "figures" / "histograms.png").exists()
    client = TestClient(create_app(project), base_url="http://127.0.0.1")
    lists = client.get("/api/catalogue").json()
    (toy,) = [s for s in lists["studies"] if s["prefix"] == "toy"]
    assert {k: toy[k] for k in ("label", "unit", "figures", "statement")} == {
        "label": "toy study", "unit": "cases", "figures": ["histograms"], "statement": False
    }  # fmt: skip
    assert toy["request"]["kind"] == "samples"  # the Study's default request: the page's form
    assert [r["name"] for r in client.get("/api/runs").json()] == ["toy_0001"]
    cases = client.get("/api/runs/toy_0001/cases").json()
    assert cases["table"]["rows"] == [["heaviest", "600 kg"]]
