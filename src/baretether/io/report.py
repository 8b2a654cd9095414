"""A self-contained HTML report of a run: its result in words and units, every number, every
figure (embedded) and its inputs."""

from __future__ import annotations

import base64
import html
from pathlib import Path

from baretether.io.page_style import PAGE_STYLE
from baretether.io.results import read_result


def html_report(folder: Path, figures: list[Path]) -> str:
    """The report page of a run folder, for people: its result in words with units (a
    deorbit's status, times, verdicts, cut probability and masses, as the CLI prints them:
    :func:`baretether.io.summary_text.deorbit_rows`), its warnings and notes, every number of
    its summary with its unit (the key as the row's tooltip), the figures (embedded PNG) and
    the resolved mission."""
    from baretether.io.summary_text import deorbit_rows, quantity_rows

    folder = Path(folder)
    name, summary = read_result(folder)  # ResultFileError when there is none
    mission_path = folder / "mission.toml"
    mission = mission_path.read_text() if mission_path.exists() else "(no mission.toml)"
    esc = html.escape
    kind = "optimization" if name == "optimum.json" else _kind_words(summary)
    headline = ""
    if "status" in summary and "integrator" in summary:  # a deorbit: the CLI's table
        try:
            rows = deorbit_rows(summary)
        except (KeyError, TypeError, ValueError):  # an older or edited summary: the numbers
            rows = []
        headline = "".join(f"<tr><th>{esc(k)}</th><td>{esc(str(v))}</td></tr>" for k, v in rows)
        headline = f"<h2>Result</h2><table>{headline}</table>" if headline else ""
    said = "".join(
        f"<li>{esc(str(line))}</li>" for key in ("warnings", "notes")
        for line in summary.get(key, []) or []
    )  # fmt: skip
    said = f"<h2>Warnings and notes</h2><ul>{said}</ul>" if said else ""
    numbers = "".join(
        f'<tr title="{esc(key)}"><th>{esc(quantity)}</th><td class="n">{esc(value)}</td>'
        f"<td>{esc(unit)}</td></tr>"
        for quantity, value, unit, key in quantity_rows(summary)
    )
    images = "".join(
        f'<figure><img alt="{esc(p.stem)}" src="data:image/png;base64,'
        f'{base64.b64encode(p.read_bytes()).decode()}"><figcaption>{esc(_figure_words(p.stem))}'
        f"</figcaption></figure>"
        for p in figures
        if p.suffix == ".png"
    )
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>baretether run {esc(folder.name)}</title>
<style>{PAGE_STYLE}</style></head><body>
<h1>baretether run {esc(folder.name)}: {esc(kind)}</h1>
{headline}{said}
<h2>Every number</h2><p>The summary's numbers (summary.json), each with its unit; a row's
tooltip is its key.</p><table>{numbers}</table>
<h2>Figures</h2>{images}
<h2>Inputs: the mission (resolved)</h2><pre>{esc(mission)}</pre>
</body></html>
"""


def _kind_words(summary: dict) -> str:
    """What a run is, in words ("deorbit (DROMO)", "natural decay (averaged)", a study's
    label)."""
    from baretether.studies.registry import STUDIES

    study = STUDIES.get(str(summary.get("kind")))
    if study is not None:
        return study.label
    what = "natural decay" if summary.get("run") == "natural decay" else "deorbit"
    integrator = summary.get("integrator")
    return f"{what} ({integrator})" if integrator else what


def _figure_words(stem: str) -> str:
    """A figure's caption from its file name ("design_pi" → "design pi")."""
    return stem.replace("_", " ").replace("-", " ")


def report_page(folder: Path, figures: list[Path]) -> str:
    """A folder's report: a compliance study's statement (:mod:`baretether.io.statement`, a
    document to sign), else :func:`html_report`."""
    _, summary = read_result(Path(folder))
    from baretether.studies.registry import STUDIES

    study = STUDIES.get(str(summary.get("kind")))
    if study is not None and study.statement and summary.get("samples"):
        from baretether.io.statement import compliance_statement

        return compliance_statement(Path(folder))
    return html_report(folder, figures)


def write_report(folder: Path) -> Path:
    """Draw a run's figures (every kind, for a deorbit) and write its report.html; returns its
    path. Raises io.results.ResultFileError when the folder has no readable result. The one
    writer of reports: ``baretether report`` and the web page's download both call it."""
    from baretether._fs import write_text_atomic
    from baretether.io.plots import plot_many, plot_types_of
    from baretether.io.results import read_history, read_summary

    folder = Path(folder)
    figures = sorted(folder.glob("*.png"))
    history = folder / "history.csv"
    if history.exists() and (folder / "summary.json").exists():
        data = [(folder.name, read_history(folder), read_summary(folder))]
        kinds = plot_types_of(data[0][1], data[0][2])
        # a figure drawn after the history was written is reused, not drawn again
        age = history.stat().st_mtime
        stale = [
            k for k in kinds
            if not (folder / f"{k}.png").exists() or (folder / f"{k}.png").stat().st_mtime < age
        ]  # fmt: skip
        plot_many(data, [(kind, folder / kind) for kind in stale])
        figures = [folder / f"{kind}.png" for kind in kinds]
        figures += sorted(p for p in folder.glob("design*.png"))
    return write_text_atomic(folder / "report.html", report_page(folder, figures))
