"""A self-contained HTML report of a run: inputs, key numbers and every figure (embedded)."""

from __future__ import annotations

import base64
import html
from pathlib import Path

from baretether.io.page_style import PAGE_STYLE
from baretether.io.results import read_result


def html_report(folder: Path, figures: list[Path]) -> str:
    """The report page of a run folder (figures embedded as base64 PNG)."""
    folder = Path(folder)
    _, summary = read_result(folder)  # ResultFileError when there is none
    mission_path = folder / "mission.toml"
    mission = mission_path.read_text() if mission_path.exists() else "(no mission.toml)"
    rows = "".join(
        f"<tr><th>{html.escape(str(k))}</th><td>{html.escape(_fmt(v))}</td></tr>"
        for k, v in summary.items()
        if not isinstance(v, dict | list)
    )
    nested = "".join(
        f"<h3>{html.escape(k)}</h3><table>"
        + "".join(
            f"<tr><th>{html.escape(str(a))}</th><td>{html.escape(_fmt(b))}</td></tr>"
            for a, b in v.items()
        )
        + "</table>"
        for k, v in summary.items()
        if isinstance(v, dict)
    )
    images = "".join(
        f'<figure><img alt="{html.escape(p.stem)}" src="data:image/png;base64,'
        f'{base64.b64encode(p.read_bytes()).decode()}"><figcaption>{html.escape(p.stem)}'
        f"</figcaption></figure>"
        for p in figures
        if p.suffix == ".png"
    )
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>baretether run {html.escape(folder.name)}</title>
<style>{PAGE_STYLE}</style></head><body>
<h1>baretether run {html.escape(folder.name)}</h1>
<h2>Key numbers</h2><table>{rows}</table>{nested}
<h2>Figures</h2>{images}
<h2>Mission (resolved)</h2><pre>{html.escape(mission)}</pre>
</body></html>
"""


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


def _fmt(value) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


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
        kinds = plot_types_of(data[0][1])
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
