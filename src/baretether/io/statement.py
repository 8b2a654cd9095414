"""The compliance statement: a compliance study's folder as one self-contained HTML document an
operator can attach to a disposal plan (issue 38, item 7).

It holds the mission and its file, the models with their versions and the data files with their
dates, the method (what is drawn and how, the samples, the interval), the verdicts with their
intervals, the re-entry percentiles, the re-entry CDF tethered against natural, the late samples
by cause, the collision ledger against its limit, the assumptions and limits, and how to
reproduce it. Every number is summary.json's, marked ``data-key`` (its path in the summary) and
``data-value`` (its value) so a reader, or a test, can check it against the file.
"""

from __future__ import annotations

import base64
import html
import json
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from baretether.io.page_style import PAGE_STYLE
from baretether.io.results import read_result

ASSUMPTIONS = (
    "Each sample is flown with the averaged model (mean elements under orbit- and "
    "day-averaged forces) to the hand-over altitude and with DROMO from there to re-entry; "
    "its natural decay the same way, in the same drawn environment.",
    "Re-entry is the (perigee) altitude orbit.reentry_altitude_km; the rules count the years "
    "from the mission's start to it.",
    "Below the tape's target altitude the tape keeps collecting unless "
    "tether.below_final_altitude = 'passive'; air drag is on below it.",
    "The solar cycles after the record are drawn from the recorded cycles' spread (normal "
    "fits of five amplitudes and lengths); the Waldmeier effect and the correlation of "
    "consecutive cycles are not modelled.",
    "The model errors are one lognormal factor per sample on n_e and on the air density, "
    "held over the whole run: the real errors decorrelate over months.",
    "Kit failures are drawn only at the rates the mission states (no published rates for "
    "electrodynamic tether kits).",
    "The debris flux is the mission's model (NASA-91 by default, held at 1988 before it); the "
    "collision ledger counts objects ≥ 1 cm and ≥ 10 cm on the satellite and the tape.",
)


def _at(summary: dict[str, Any], path: str) -> Any:
    """The summary's value at ``path`` ("a.b.c"; list items as a.0)."""
    value: Any = summary
    for part in path.split("."):
        value = value[int(part)] if isinstance(value, list) else value[part]
    return value


def _number(summary: dict[str, Any], path: str, text: str | None = None) -> str:
    """A number of the summary at ``path`` (:func:`_at`), marked for checking."""
    value = _at(summary, path)
    shown = text if text is not None else _format(value)
    return (
        f'<span class="n" data-key="{html.escape(path)}" '
        f'data-value="{html.escape(json.dumps(value))}">{html.escape(shown)}</span>'
    )


def _format(value: Any) -> str:
    if value is None:
        return "—"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def _percent(summary: dict[str, Any], path: str) -> str:
    return _number(summary, path, f"{100 * _at(summary, path):.1f} %")


def _side_rows(s: dict[str, Any], prefix: str) -> str:
    """The rules' rows of one side (``prefix``: "" tethered, "natural." natural)."""
    rows = ""
    for years in ("5", "25"):
        key = f"{prefix}p_within_{years}_years"
        rows += (
            f"<tr><th>re-entry within {years} years</th><td>{_percent(s, key)}</td>"
            f"<td>{_percent(s, key + '_interval.0')} – {_percent(s, key + '_interval.1')}</td>"
            f"<td>{_number(s, f'{prefix}verdict_{years}_years')}</td></tr>"
        )
    return rows


def _percentile_rows(s: dict[str, Any]) -> str:
    rows = ""
    for p in ("p5", "p25", "p50", "p75", "p95"):
        cells = ""
        for side in ("", "natural."):
            key = f"{side}reentry_years_percentiles.{p}"
            later = _at(s, key) is None
            shown = _number(s, key, "beyond the run") if later else _number(s, key) + " years"
            cells += f"<td>{shown}</td>"
        rows += f"<tr><th>{p[1:]} %</th>{cells}</tr>"
    return rows


def _late_rows(s: dict[str, Any]) -> str:
    rows = ""
    for years in ("5", "25"):
        late = s.get(f"late_by_cause_{years}_years", {})
        cells = "".join(
            f"<td>{_percent(s, f'late_by_cause_{years}_years.{cause}')}</td>" for cause in late
        )
        rows += f"<tr><th>late for {years} years</th>{cells}</tr>"
    head = "".join(f"<th>{html.escape(c)}</th>" for c in s.get("late_by_cause_5_years", {}))
    return f"<tr><th></th>{head}</tr>{rows}"


def _ledger_rows(s: dict[str, Any]) -> str:
    rows = ""
    for size, words in (("1cm", "≥ 1 cm"), ("10cm", "≥ 10 cm")):
        cells = ""
        for side in ("", "natural."):
            below = (s["natural"] if side else s)[f"expected_collisions_{size}_below_limit"]
            cells += (
                f"<td>{_number(s, f'{side}expected_collisions_{size}', None)} "
                f"({'below' if below else 'above'} the limit)</td>"
            )
        rows += f"<tr><th>expected collisions {words}</th>{cells}</tr>"
    return rows


def _method(s: dict[str, Any]) -> str:
    seq = s.get("sequential")
    interval = (
        f"exact (Clopper–Pearson) binomial intervals of confidence "
        f"{_percent(s, 'interval_confidence')}; a rule is compliant when the lower end reaches "
        "0.9 (STELA's criterion), not compliant when the upper end is below it"
    )
    if seq:
        sequential = (
            f"Sequential: batches of {_number(s, 'sequential.batch')} samples until both rules "
            f"were decided (at most {_number(s, 'sequential.max_samples')}); "
            f"{_number(s, 'sequential.looks')} looks, "
            f"{_number(s, 'sequential.samples_used')} samples used; {html.escape(seq['method'])}."
        )
    else:
        sequential = "A fixed sample (no look before the end)."
    notes = "".join(f"<li>{html.escape(n)}</li>" for n in s.get("notes", []))
    return f"<p>{_number(s, 'samples')} samples, {interval}.</p><p>{sequential}</p><ul>{notes}</ul>"


def _models(folder: Path, s: dict[str, Any]) -> str:
    from baretether.config import mission_from_toml
    from baretether.environment.solar import load_record

    rows = "".join(
        f"<tr><th>{html.escape(k)}</th><td>{_number(s, f'versions.{k}')}</td></tr>"
        for k in s.get("versions", {})
    )
    data = ""
    try:
        m = mission_from_toml((folder / "mission.toml").read_text(encoding="utf-8"))
        models = m.models
        record = load_record(models.space_weather_file)
        data = (
            f"<tr><th>solar and geomagnetic indices</th><td>{html.escape(record.source)} "
            f"(updated {html.escape(record.updated)})</td></tr>"
            f"<tr><th>geomagnetic field</th><td>{html.escape(models.magnetic)}: IGRF-14 "
            "(ppigrf's IGRF14.shc, epochs 1900–2030)</td></tr>"
            f"<tr><th>ionosphere</th><td>PyIRI, topside {html.escape(models.topside)}</td></tr>"
            "<tr><th>thermosphere</th><td>NRLMSIS 2.1 (pymsis)</td></tr>"
            f"<tr><th>debris</th><td>{html.escape(models.debris)}</td></tr>"
        )
    except (OSError, ValueError) as exc:  # the statement names what it could not read
        data = (
            f"<tr><th>models</th><td>mission.toml not readable: {html.escape(str(exc))}</td></tr>"
        )
    return f"<table>{rows}{data}</table>"


def compliance_statement(folder: Path) -> str:
    """The statement of a compliance study's folder (module doc)."""
    folder = Path(folder)
    _, s = read_result(folder)
    from baretether.studies.registry import STUDIES

    study = STUDIES.get(str(s.get("kind")))
    if study is None or not study.statement or not s.get("samples"):
        raise ValueError(f"{folder} is not a study with a statement (and samples)")
    mission = (folder / "mission.toml").read_text(encoding="utf-8")
    log = (folder / "run.log").read_text(encoding="utf-8") if (folder / "run.log").exists() else ""
    command = log.splitlines()[0] if log else "(no run.log)"
    figure = folder / "reentry_cdf.png"
    image = (
        f'<img alt="re-entry CDF" src="data:image/png;base64,'
        f'{base64.b64encode(figure.read_bytes()).decode()}">'
        if figure.exists()
        else "<p>(reentry_cdf.png not drawn)</p>"
    )
    seed = next((ln for ln in mission.splitlines() if ln.strip().startswith("seed")), "seed = ?")
    assumptions = "".join(f"<li>{html.escape(a)}</li>" for a in ASSUMPTIONS)
    written = datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC")
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>Compliance statement: {html.escape(folder.name)}</title>
<style>{PAGE_STYLE}</style></head><body>
<h1 id="statement-title">Compliance statement: {html.escape(folder.name)}</h1>
<p>Post-mission disposal by an electrodynamic tether: will the satellite re-enter within 5 years
(ESA Zero Debris, FCC) and within 25 years (ISO 24113, IADC), with probability ≥ 0.9? Written
{html.escape(written)} by baretether {_number(s, "versions.baretether")} from the study's
summary.json ({_number(s, "finished_cases")} of {_number(s, "total_cases")} cases drawn,
complete: {_number(s, "complete")}).</p>
<h2>Verdicts</h2>
<table id="verdicts"><tr><th></th><th>probability</th><th>interval</th><th>verdict</th></tr>
<tr><th colspan="4">with the tether</th></tr>{_side_rows(s, "")}
<tr><th colspan="4">natural decay (the satellite alone)</th></tr>{_side_rows(s, "natural.")}
</table>
<h2>Time to re-entry</h2>
<table id="percentiles"><tr><th>percentile</th><th>with the tether</th><th>natural decay</th></tr>
{_percentile_rows(s)}</table>
<p>Re-entered within the run: {_percent(s, "fraction_reentered")} with the tether,
{_percent(s, "natural.fraction_reentered")} naturally (— : beyond the run's span).</p>
{image}
<h2>Late samples by cause</h2><table id="late">{_late_rows(s)}</table>
<p>Samples whose tape was cut: {_percent(s, "fraction_cut")}; mean expected cuts to re-entry
{_number(s, "mean_expected_cuts_to_reentry")}.</p>
<h2>Collision ledger (limit {_number(s, "collision_limit")})</h2>
<table id="ledger"><tr><th></th><th>with the tether</th><th>natural decay</th></tr>
{_ledger_rows(s)}</table>
<h2>Method</h2>{_method(s)}
<h2>Models and data</h2>{_models(folder, s)}
<h2>Assumptions and limits</h2><ul>{assumptions}</ul>
<h2>How to reproduce</h2>
<p>baretether {_number(s, "versions.baretether")}; the run's command (run.log):</p>
<pre>{html.escape(command)}</pre>
<p>The sample is fixed by the mission's <code>{html.escape(seed.strip())}</code> (case k's
draws do not depend on the number of samples); <code>--resume</code> continues a folder.</p>
<h2>Mission ({html.escape(folder.name)}/mission.toml)</h2><pre>{html.escape(mission)}</pre>
</body></html>
"""
