"""The compliance study: will the satellite re-enter within 5 years (ESA's Zero Debris approach,
the FCC's rule) and within 25 years (ISO 24113, IADC) after its end of life, and how sure is
that?

A Monte Carlo over what is not known (physics-notes §10):

- the mission's ``[uncertainty.vary]`` draws (the drag area, the mass, the start …), as
  :func:`baretether.studies.montecarlo.montecarlo_cases` draws them;
- the future solar cycles (``[uncertainty] solar_cycles``, default true here): each sample's
  cycles from the cycle in progress on, amplitude and length drawn from the record's spread
  (:func:`baretether.environment.solar_cycles.draw_cycles`), given to the run as
  ``models.solar_forecast = "cycles"``;
- the tape's cuts (``[uncertainty] cuts``, default true here): the lethal impacts are a Poisson
  process of rate ṅ_c along the sample's own trajectory, so a cut happens when the accumulated
  N_c = ∫ṅ_c dt since the previous cut reaches an Exp(1) draw; it falls uniformly along the
  conductive length (the fatal-impact rate per unit length is uniform, manual §0.4.4), and the
  piece between the cut and the satellite stays (:meth:`MissionContext.cut_tether`). CUTS_DRAWN
  cuts are drawn per sample (a fourth needs N_c ≥ 4 hazards: for N_c of a few % never seen).
- the models' own errors: a lognormal factor of median 1 per sample on the ionosphere's n_e
  (σ of ln n_e, ``plasma_density_sigma``, default 0.3) and on the thermosphere's ρ
  (``air_density_sigma``, default 0.15), the same factor over the whole run and for the natural
  decay of that sample (a per-sample factor is the simplest honest draw, physics-notes §11; the
  errors' correlation time, months, is shorter than most runs, so this spread is an upper one);
- the kit's failures, off unless stated (no published rates, physics-notes §11): the tape does
  not deploy with ``deployment_failure_probability`` (the sample is the natural decay), and each
  hollow cathode fails at an exponential time of ``emitter_failure_rate_per_year`` (with two the
  tape goes on with one, with none left it carries no current).

Each sample runs the tethered deorbit (the averaged model: DROMO missions are run averaged) and
the satellite's natural decay in the same drawn environment, to re-entry or to at least 25 years
and a day. The verdicts use exact (Clopper–Pearson) 90 % binomial intervals of the fraction that
re-enters in time: ``compliant`` when the interval's lower end ≥ 0.9 (STELA's "lifetime < 25
years with probability ≥ 0.9"), ``not compliant`` when its upper end < 0.9, else more samples
are needed. The interval is the exact binomial one (not Wilson's): it never covers less than
90 %, the side to err on for a compliance claim.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from dataclasses import replace
from typing import Any

import numpy as np

from baretether.config import Mission, with_overrides
from baretether.constants import JULIAN_YEAR_DAYS, SECONDS_PER_DAY
from baretether.mission.cuts import TetherCut
from baretether.mission.lifetime import LIFETIME_RULES_YEARS, end_years
from baretether.physics.survival import cut_probability_of
from baretether.studies import sequential as sq
from baretether.studies.engine import Case, CaseOutcome, case_mission, completed, stream
from baretether.studies.montecarlo import (
    CHECKED_SAMPLES,
    MAX_SAMPLES,
    check_samples,
    drawn_keys,
    montecarlo_cases,
)
from baretether.studies.study import (
    Prepared,
    Study,
    StudyFacts,
    StudyRequest,
    StudyTable,
    percent,
)

REQUIRED_PROBABILITY = 0.9
"""A rule is met with probability ≥ 0.9 (STELA's criterion, CNES)."""
CONFIDENCE = 0.90
"""The binomial interval's confidence."""
CUTS_DRAWN = 3
COLLISION_LIMIT = 1e-3
"""The expected-collision figure the ledger is weighed against (Zero Debris' 1e-3)."""
MIN_SPAN_DAYS = 25.0 * JULIAN_YEAR_DAYS + 1.0
"""A compliance run lasts at least 25 years and a day: the 25-year rule must be decided."""
COMPLIANCE_ROW_KEYS = (
    "deorbit_time_days",
    "reentry_time_days",
    "status",
    "expected_cuts_to_reentry",
    "cut_probability_to_reentry",
    "cuts",
    "deployment_failed",
    "emitter_failures",
    "first_cut_days",
    "kept_length_km",
    "expected_collisions_1cm",
    "expected_collisions_10cm",
    "natural_deorbit_time_days",
    "natural_reentry_time_days",
    "natural_status",
    "natural_expected_collisions_1cm",
    "natural_expected_collisions_10cm",
)
"""A compliance sample's numbers (its table row, after the drawn inputs)."""
DEFAULT_PLASMA_DENSITY_SIGMA = 0.3
"""σ of ln n_e drawn by default: IRI-family models reproduce the topside n_e to a few tens of
percent, 20–50 % being the usual quoted range (physics-notes §11): 0.3, the middle."""
DEFAULT_AIR_DENSITY_SIGMA = 0.15
"""σ of ln ρ drawn by default: NRLMSIS-class models carry 15–20 % (1σ) against
accelerometer-derived densities (physics-notes §11): 0.15, the low end (a per-sample factor is
fully correlated over the run: a conservative spread for the run's mean density)."""
LATE_CAUSES = ("deployment", "emitter", "cut", "slow decay")
"""Why a sample re-entered late (in this order: the first that applies)."""
STUDY_STEP_S = 10.0 * SECONDS_PER_DAY
"""The averaged model's longest step in a study (the default is 5 days): the seven comparison
cases move by −0.70 … +0.48 % (docs/validation.md), far less than a drawn solar cycle moves a
sample, and a 25-year sample costs 30 % less (steps of days are then set by the 10-day limit)."""
STEP_NOTE = (
    "the averaged model steps at most 10 days in a compliance study (the 5-day default moves "
    "the comparison cases by less than 0.7 %)"
)
INTEGRATOR_NOTE = "DROMO missions are run with the averaged model in a compliance study"
SMALL_STEP_S = SECONDS_PER_DAY
"""A step the user gave below a day is kept, with a note of its cost (a 1-hour cap made each
sample's natural decay ~100 s instead of ~1 s, on the web page whose tabs share the form)."""


def study_mission(mission: Mission) -> tuple[Mission, list[str]]:
    """The base mission of a compliance study and what was changed for it: the averaged model
    (the only one with drawn cuts, and decades in seconds), a span of at least 25 years and
    a day, and (when the step is the integrator's default) steps of at most STUDY_STEP_S."""
    changes, notes = [], []
    if mission.models.attitude == "rigid":
        changes += mission.vertical_overrides()
        notes.append(
            "the rigid tether's libration is DROMO's: the study's averaged model keeps the "
            "tether on the vertical (run the mission with DROMO to see its attitude)"
        )
    if mission.numerics.integrator == "dromo":
        changes.append('numerics.integrator="averaged"')
        notes.append(INTEGRATOR_NOTE)
        if not mission.numerics.is_default("step"):  # DROMO's Δσ [rad] is no averaged Δt [s]
            changes.append(f"numerics.step={STUDY_STEP_S!r}")
            notes.append(
                f"numerics.step = {mission.numerics.step:g} is DROMO's Δσ [rad]: the averaged "
                f"model steps at most {STUDY_STEP_S / SECONDS_PER_DAY:g} days instead"
            )
    if mission.numerics.max_days < MIN_SPAN_DAYS:
        changes.append(f"numerics.max_days={MIN_SPAN_DAYS!r}")
        notes.append(
            f"numerics.max_days raised from {mission.numerics.max_days:g} to "
            f"{MIN_SPAN_DAYS:g} days (the 25-year rule must be decided)"
        )
    if mission.uncertainty.solar_cycles is not False and not mission.models.uses_record:
        notes.append(
            "the solar activity is a constant level, not the record: no future cycles drawn"
        )
    m = with_overrides(mission, changes, source="compliance study")
    if m.numerics.is_default("step") and m.numerics.step < STUDY_STEP_S:
        m = with_overrides(m, [f"numerics.step={STUDY_STEP_S!r}"], source="compliance study")
        notes.append(STEP_NOTE)
    elif m.numerics.step < SMALL_STEP_S:  # kept as given: the user's choice, but say its cost
        notes.append(
            f"numerics.step = {m.numerics.step:g} s caps the averaged model's step (the study's "
            f"is {STUDY_STEP_S / SECONDS_PER_DAY:g} days): each sample's decades of natural "
            "decay take that many more steps; leave it unset for the study's"
        )
    return m, notes


def draws_cycles(mission: Mission) -> bool:
    """Whether the study draws the solar cycles (default true; only with the record)."""
    wanted = mission.uncertainty.solar_cycles
    return (wanted is None or wanted) and mission.models.uses_record


def draws_cuts(mission: Mission) -> bool:
    """Whether the study draws the tape's cuts (default true)."""
    return mission.uncertainty.cuts is None or mission.uncertainty.cuts


def model_error_sigmas(mission: Mission) -> dict[str, float]:
    """σ of ln n_e and of ln ρ the study draws (``[uncertainty]``, else the defaults)."""
    u = mission.uncertainty
    ne = DEFAULT_PLASMA_DENSITY_SIGMA if u.plasma_density_sigma is None else u.plasma_density_sigma
    rho = DEFAULT_AIR_DENSITY_SIGMA if u.air_density_sigma is None else u.air_density_sigma
    return {"models.electron_density_scale": ne, "models.air_density_scale": rho}


def compliance_cases(mission: Mission, samples: int) -> list[Case]:
    """``samples`` cases: the ``[uncertainty.vary]`` draws and each sample's solar cycles of
    :func:`~baretether.studies.montecarlo.montecarlo_cases`, plus each sample's cuts, kit
    failures and model errors (module doc), each from its own stream of (seed, case, what)."""
    cases = montecarlo_cases(mission, samples, cycles=draws_cycles(mission))
    u, seed = mission.uncertainty, mission.uncertainty.seed
    sigmas = {key: s for key, s in model_error_sigmas(mission).items() if s > 0.0}
    for k, case in enumerate(cases):
        draws: dict[str, Any] = {}
        inputs, overrides = dict(case.inputs), list(case.overrides)
        if draws_cuts(mission):
            rng = stream(seed, case.index, "cuts")
            draws["cuts"] = tuple(
                (round(float(rng.exponential()), 9), round(float(rng.uniform()), 9))
                for _ in range(CUTS_DRAWN)
            )
        if u.deployment_failure_probability > 0.0:
            failed = (
                stream(seed, case.index, "deployment").uniform() < u.deployment_failure_probability
            )
            draws["deployment_failed"] = bool(failed)
            inputs["deployment_failed"] = int(failed)
        if u.emitter_failure_rate_per_year > 0.0 and mission.tape.hollow_cathodes > 0:
            rng = stream(seed, case.index, "emitters")
            mean_days = JULIAN_YEAR_DAYS / u.emitter_failure_rate_per_year
            days = sorted(
                round(float(rng.exponential(mean_days)), 6)
                for _ in range(mission.tape.hollow_cathodes)
            )
            draws["emitter_failures_days"] = tuple(d for d in days if d < mission.numerics.max_days)
            inputs["first_emitter_failure_days"] = days[0]
        for key, sigma in sigmas.items():  # a lognormal factor of median 1
            factor = round(math.exp(sigma * float(stream(seed, case.index, key).normal())), 9)
            overrides.append(f"{key}={factor!r}")
            inputs[key.removeprefix("models.")] = factor
        cases[k] = replace(case, overrides=tuple(overrides), inputs=inputs, draws=draws)
    return cases


def run_compliance_case(mission: Mission, case: Case, keep_history: bool = False) -> CaseOutcome:
    """One sample: the tethered deorbit with its cuts and the natural decay, in the sample's
    environment. A top-level function of picklable arguments (process pools, Dask)."""
    from baretether.mission.deorbit import run_deorbit, run_natural
    from baretether.mission.summary import collision_ledger

    m = case_mission(mission, case)
    cuts = [TetherCut(hazard, position) for hazard, position in case.draws.get("cuts", ())]
    failures = case.draws.get("emitter_failures_days", ())
    deployed = not case.draws.get("deployment_failed", False)
    if deployed:
        tethered = completed(run_deorbit(m, cuts=cuts, emitter_failures_days=failures))
    else:  # the tape stays stowed: the satellite's natural decay
        tethered = completed(run_natural(m))
        tethered.notes.insert(0, "the tape did not deploy (drawn): the natural decay")
    ledger = collision_ledger(m, tethered, tethered=deployed)
    flown_days = tethered.handover.get("time_days", float(tethered.columns["time_days"][-1]))
    first_cut = tethered.cuts[0] if tethered.cuts else None
    row: dict[str, Any] = {"case": case.index, **case.inputs}
    row.update(
        {
            "deorbit_time_days": tethered.deorbit_time_days,
            "reentry_time_days": tethered.reentry_time_days,
            "status": tethered.status,
            "expected_cuts_to_reentry": tethered.expected_cuts_to_reentry,
            "cut_probability_to_reentry": cut_probability_of(tethered.expected_cuts_to_reentry),
            "cuts": len(tethered.cuts),
            "deployment_failed": not deployed,
            "emitter_failures": sum(1 for d in failures if d <= flown_days) if deployed else 0,
            "first_cut_days": first_cut["time_days"] if first_cut else None,
            "kept_length_km": tethered.cuts[-1]["kept_length_km"] if first_cut else None,
            "expected_collisions_1cm": ledger["expected_collisions_1cm"],
            "expected_collisions_10cm": ledger["expected_collisions_10cm"],
            **natural_decay_row(m),
        }
    )
    return CaseOutcome(case, row, tethered.columns if keep_history else None)


NATURAL_DECAYS_KEPT = 4096
"""Natural decays a process remembers (:func:`natural_decay_row`; five numbers each)."""

_natural_rows: OrderedDict[str, dict[str, Any]] = OrderedDict()


def natural_decay_row(m: Mission) -> dict[str, Any]:
    """A sample's natural decay (``natural_*`` of its row): the satellite alone in the sample's
    environment, remembered in this process by the mission without its tether. The natural
    decay does not depend on the tape (no current, no tether area: the same run, bit for bit,
    as the tetherless mission's), so the candidates of a requirement search, whose samples
    draw the same environments (same seed), share it: each candidate pays only its tethered
    flights (the natural decay was ~80 % of a sample of the manual's example: 25 years of
    decay from 800 km against 0.2 years tethered)."""
    from baretether.mission.deorbit import run_natural
    from baretether.mission.summary import collision_ledger

    alone = m.model_copy(update={"tether": None})
    key = alone.model_dump_json()
    row = _natural_rows.get(key)
    if row is None:
        natural = completed(run_natural(alone))
        ledger = collision_ledger(alone, natural, tethered=False)
        row = {
            "natural_deorbit_time_days": natural.deorbit_time_days,
            "natural_reentry_time_days": natural.reentry_time_days,
            "natural_status": natural.status,
            "natural_expected_collisions_1cm": ledger["expected_collisions_1cm"],
            "natural_expected_collisions_10cm": ledger["expected_collisions_10cm"],
        }
        _natural_rows[key] = row
        while len(_natural_rows) > NATURAL_DECAYS_KEPT:
            _natural_rows.popitem(last=False)
    else:
        _natural_rows.move_to_end(key)
    return dict(row)


def binomial_interval(successes: int, trials: int, confidence: float = CONFIDENCE):
    """The exact (Clopper–Pearson) two-sided interval of a binomial proportion:
    [B⁻¹(α/2; k, n − k + 1), B⁻¹(1 − α/2; k + 1, n − k)], α = 1 − confidence, B⁻¹ the beta
    distribution's quantile (Clopper & Pearson, Biometrika 26, 1934); 0 and 1 at the ends."""
    from scipy.stats import beta

    k, n = int(successes), int(trials)
    alpha = 1.0 - confidence
    lower = 0.0 if k == 0 else float(beta.ppf(alpha / 2.0, k, n - k + 1))
    upper = 1.0 if k == n else float(beta.ppf(1.0 - alpha / 2.0, k + 1, n - k))
    return lower, upper


def verdict(interval: tuple[float, float], required: float = REQUIRED_PROBABILITY) -> str:
    """``compliant`` (lower end ≥ required), ``not compliant`` (upper end < required), else
    ``undecided: more samples``."""
    lower, upper = interval
    if lower >= required:
        return "compliant"
    if upper < required:
        return "not compliant"
    return "undecided: more samples"


def reentry_years(rows: list[dict[str, Any]], prefix: str = "") -> np.ndarray:
    """Each sample's re-entry time [years], tethered (``prefix`` "") or natural ("natural_");
    ∞ where it did not re-enter within the run."""
    return end_years(rows, prefix)


def _side(years: np.ndarray, confidence: float = CONFIDENCE) -> dict[str, Any]:
    """The rule probabilities, intervals (of ``confidence``), verdicts and re-entry percentiles
    of one side."""
    n = years.size
    out: dict[str, Any] = {"interval_confidence": confidence}
    for rule in LIFETIME_RULES_YEARS:
        k = int(np.sum(years <= rule))
        interval = binomial_interval(k, n, confidence)
        name = f"{rule:g}_years"
        out[f"p_within_{name}"] = k / n
        out[f"p_within_{name}_interval"] = list(interval)
        out[f"verdict_{name}"] = verdict(interval)
    # a sample's own value (no interpolation: ∞, not re-entered, stays ∞ → None)
    quantiles = np.percentile(years, (5, 25, 50, 75, 95), method="inverted_cdf")
    out["reentry_years_percentiles"] = {
        f"p{p}": (float(v) if math.isfinite(v) else None)
        for p, v in zip((5, 25, 50, 75, 95), quantiles, strict=True)
    }
    out["fraction_reentered"] = float(np.mean(np.isfinite(years)))
    return out


def compliance_statistics(rows: list[dict[str, Any]], batch: int | None = None) -> dict[str, Any]:
    """The study's summary (module doc): samples, the rule probabilities with their intervals
    and verdicts, re-entry percentiles [years] (None: beyond the run's span), the fraction of
    samples cut, the late samples by cause, the collision ledger, and the same for the natural
    decay under ``natural``. ``batch``: a sequential study's, whose intervals are those of its
    look (:mod:`baretether.studies.sequential`, described under ``sequential``)."""
    n = len(rows)
    confidence = CONFIDENCE
    if batch:
        confidence = 1.0 - sq.look_alpha(sq.look_of(n, batch))
    tethered = _side(reentry_years(rows, ""), confidence)
    natural = _side(reentry_years(rows, "natural_"), confidence)
    out: dict[str, Any] = {"samples": n, **tethered}
    if batch:
        out["sequential"] = sq.method_record(n, batch)
    out["fraction_cut"] = float(np.mean([r["cuts"] > 0 for r in rows]))
    years = reentry_years(rows, "")
    for rule in LIFETIME_RULES_YEARS:
        causes = [late_cause(r) for r, y in zip(rows, years, strict=True) if y > rule]
        out[f"late_by_cause_{rule:g}_years"] = {c: causes.count(c) / n for c in LATE_CAUSES}
    out["mean_expected_cuts_to_reentry"] = float(
        np.mean([r["expected_cuts_to_reentry"] for r in rows])
    )
    for prefix, side in (("", out), ("natural_", natural)):
        for size in ("1cm", "10cm"):
            mean = float(np.mean([r[f"{prefix}expected_collisions_{size}"] for r in rows]))
            side[f"expected_collisions_{size}"] = mean
            side[f"expected_collisions_{size}_below_limit"] = mean < COLLISION_LIMIT
    out["collision_limit"] = COLLISION_LIMIT
    out["natural"] = natural
    return out


def drawn_words(mission: Mission) -> str:
    """What the study draws per sample, in words (a note of its summary)."""
    u = mission.uncertainty
    parts = [f"{name} (σ of ln {sigma:g})"
             for name, sigma in zip(("n_e", "ρ"), model_error_sigmas(mission).values(),
                                    strict=True) if sigma > 0]  # fmt: skip
    if draws_cycles(mission):
        parts.insert(0, "the solar cycles not yet peaked")
    if draws_cuts(mission):
        parts.append("the tape's cuts")
    parts.append(
        f"a deployment failure (p = {u.deployment_failure_probability:g}) and cathode failures "
        f"({u.emitter_failure_rate_per_year:g} per year each)"
    )
    return "drawn per sample: " + ", ".join(parts)


def late_cause(row: dict[str, Any]) -> str:
    """Why a sample that re-entered late did (:data:`LATE_CAUSES`): its tape did not deploy, a
    hollow cathode failed, the tape was cut, or none of these: its decay was slow."""
    if row.get("deployment_failed"):
        return "deployment"
    if row.get("emitter_failures"):
        return "emitter"
    if row.get("cuts"):
        return "cut"
    return "slow decay"


def prepare_compliance(mission: Mission, samples: int | str) -> Prepared:
    """The study's base mission (:func:`study_mission`) and its ``samples`` cases; ``"auto"``:
    up to :data:`~baretether.studies.sequential.MAX_SAMPLES`, run in batches until both rules
    are decided (:mod:`baretether.studies.sequential`)."""
    auto = samples == "auto"
    if not auto:
        if not isinstance(samples, int) or isinstance(samples, bool):
            raise ValueError(f"samples = {samples!r}: a whole number, or 'auto'")
        check_samples(samples)
    m, notes = study_mission(mission)
    notes.append(drawn_words(m))
    if auto:
        notes.append(
            f"sequential: batches of {sq.BATCH} samples until both rules are decided (at most "
            f"{sq.MAX_SAMPLES}), the error spent over the looks (a wrong verdict ≤ "
            f"{sq.ALPHA / 2:g} per rule)"
        )
    cases = compliance_cases(m, sq.MAX_SAMPLES if auto else int(samples))
    checked = min(CHECKED_SAMPLES, sq.BATCH) if auto else CHECKED_SAMPLES
    return Prepared(m, cases, drawn_keys(m, cases), checked, notes, sq.BATCH if auto else None)


def summary_statistics(rows: list[dict[str, Any]], facts: StudyFacts) -> dict[str, Any]:
    """:func:`compliance_statistics` (at the sequential look's confidence for a sequential
    study) and the study's notes."""
    if not rows:
        return {"samples": 0, "notes": list(facts.notes)}
    statistics = compliance_statistics(rows, facts.batch)
    return {**statistics, "notes": list(facts.notes)}


def rules_decided(rows: list[dict[str, Any]], batch: int) -> bool:
    """Whether a sequential study can stop (:mod:`baretether.studies.sequential`): both rules
    decided at this look, or the most samples drawn."""
    if len(rows) >= sq.MAX_SAMPLES:
        return True
    s = compliance_statistics(rows, batch)
    return all(not s[f"verdict_{rule:g}_years"].startswith("undecided")
               for rule in LIFETIME_RULES_YEARS)  # fmt: skip


def _rule(side: dict[str, Any], years: str) -> str:
    lo, hi = side[f"p_within_{years}_years_interval"]
    p = side[f"p_within_{years}_years"]
    return (
        f"{percent(p, 1)} % ({percent(lo, 1)}–{percent(hi, 1)} %): {side[f'verdict_{years}_years']}"
    )


def _percentiles(side: dict[str, Any]) -> str:
    q = side["reentry_years_percentiles"]
    if q["p5"] is None:
        return "none re-entered within the run"

    def word(v: float | None) -> str:
        return "later" if v is None else f"{v:.2f}"

    return f"{word(q['p50'])} ({word(q['p5'])}–{word(q['p95'])}) years"


def compliance_table(
    summary: dict[str, Any], rows: list[dict[str, Any]], keys: list[str]
) -> StudyTable:
    """Each rule's probability, interval and verdict, tethered and natural; the re-entry
    percentiles; the cuts; the collision ledger."""
    s = summary
    title = f"compliance study: {len(rows)} of {s.get('total_cases', len(rows))} cases"
    if s.get("sequential"):
        q = s["sequential"]
        title = (f"compliance study: {len(rows)} samples (sequential: {q['looks']} looks of "
                 f"{q['batch']}, at most {q['max_samples']}; intervals at "
                 f"{100 * q['confidence_at_this_look']:.2f} %)")  # fmt: skip
    columns = [("quantity", "left"), ("value", "right"), ("natural decay", "right")]
    if not s.get("samples"):
        return StudyTable(title, columns[:2], [], notes=list(s.get("notes", [])))
    natural = s["natural"]
    limit = s["collision_limit"]

    def collisions(side: dict[str, Any], size: str) -> str:
        word = "below" if side[f"expected_collisions_{size}_below_limit"] else "above"
        return f"{side[f'expected_collisions_{size}']:.2e} ({word} {limit:g})"

    cells = [
        [f"re-entry within {y} years (90 % interval)", _rule(s, y), _rule(natural, y)]
        for y in ("5", "25")
    ]
    cells += [
        ["re-entry time, median (5–95 %)", _percentiles(s), _percentiles(natural)],
        ["samples re-entered", f"{percent(s['fraction_reentered'], 1)} %",
         f"{percent(natural['fraction_reentered'], 1)} %"],
        ["samples whose tape was cut", f"{percent(s['fraction_cut'], 1)} %", ""],
    ]  # fmt: skip
    for y in ("5", "25"):
        late = s.get(f"late_by_cause_{y}_years", {})
        words = ", ".join(f"{c} {percent(v, 1)} %" for c, v in late.items() if v > 0) or "none"
        cells.append([f"late for {y} years, by cause", words, ""])
    for size, label in (("1cm", "≥ 1 cm"), ("10cm", "≥ 10 cm")):
        cells.append(
            [f"expected collisions {label}", collisions(s, size), collisions(natural, size)]
        )
    cells.append(["samples", str(s["samples"]), ""])
    return StudyTable(title, columns, cells, notes=list(s.get("notes", [])))


def compliance_listing(summary: dict[str, Any]) -> str:
    """The two verdicts."""
    if not summary.get("samples"):
        return ""
    return f"5 y: {summary['verdict_5_years']}, 25 y: {summary['verdict_25_years']}"


COMPLIANCE = Study(
    prefix="cmp",
    label="compliance study",
    short_label="compliance",
    unit="samples",
    prepare=prepare_compliance,
    row_keys=COMPLIANCE_ROW_KEYS,
    statistics=summary_statistics,
    table=compliance_table,
    listing=compliance_listing,
    figures=("reentry_cdf", "histograms"),
    summary_in_show=False,
    statement=True,
    decided=rules_decided,
    runner=run_compliance_case,
    request=StudyRequest(
        "samples",
        "samples",
        f"a whole number, or auto: batches of {sq.BATCH} until both rules are decided (at most "
        f"{sq.MAX_SAMPLES})",
        most=MAX_SAMPLES,
        auto=True,
    ),
)
