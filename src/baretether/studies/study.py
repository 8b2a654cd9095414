"""The one Study type: everything the folders, the CLI, the plots and the web page need to know
about a kind of batch, so none of them branches on the kind's name.

A study prepares its cases from a mission and a request (a scan's ranges, a sample count), runs
each with its runner through the one batch engine (:func:`baretether.studies.engine.run_cases`),
and turns the finished rows into its summary (statistics), its table (for any shell to render)
and its figures (named in :data:`baretether.io.plots.BATCH_FIGURES`). The registry is
:mod:`baretether.studies.registry`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, NamedTuple

from baretether.config import Mission
from baretether.studies.engine import Case, CaseRunner, run_case


class Prepared(NamedTuple):
    """A study's cases, ready to run."""

    mission: Mission
    """The base mission (a study may change it: the compliance study's averaged model)."""
    cases: list[Case]
    keys: list[str]
    """The table's input columns (the scanned or drawn keys)."""
    checked: int
    """How many of the first cases are validated before any runs."""
    notes: list[str]
    """What the study changed or left out, for its summary."""
    batch: int | None = None
    """A sequential study's batch (:mod:`baretether.studies.sequential`): the cases run in
    batches of this many until :attr:`Study.decided` says so; None: all of them."""


class StudyFacts(NamedTuple):
    """What a study's statistics may use besides the rows."""

    keys: Sequence[str]
    deadline_years: float | None
    notes: Sequence[str]
    batch: int | None = None
    """The sequential batch (:attr:`Prepared.batch`), None for a fixed sample."""


@dataclass(frozen=True)
class StudyTable:
    """A study's table as plain text cells (the CLI renders it with rich, the web as HTML)."""

    title: str
    columns: list[tuple[str, str]]
    """(header, justification: "left" or "right"); a header's unit on its second line."""
    rows: list[list[str]]
    caption: str | None = None
    notes: list[str] = field(default_factory=list)
    wide: bool = False
    """A table of cases (many narrow columns), not one of quantities."""


@dataclass(frozen=True)
class StudyRequest:
    """What a study asks for besides the mission (its ``prepare``'s request), for a shell's
    form: ``kind`` "ranges" (a list of 1 to ``most`` ``section.key=START:STOP:STEP``) or
    "samples" (a whole number from 1 to ``most``, or "auto" when ``auto``)."""

    kind: str
    label: str
    """What the input is, for people ("keys scanned", "samples")."""
    help: str
    """How to give it (one line)."""
    most: int
    auto: bool = False
    """"auto" is accepted: a sequential study's own stopping rule."""


@dataclass(frozen=True)
class Study:
    """One kind of batch (module doc)."""

    prefix: str
    """Its folders' prefix (``scan_NNNN``) and its name in summaries (``kind``)."""
    label: str
    """What it is called in titles ("compliance study")."""
    short_label: str
    """Its name in the list of runs ("compliance")."""
    unit: str
    """What its cases are called ("cases", "samples")."""
    prepare: Callable[[Mission, Any], Prepared]
    """(base mission, request) → its cases; raises ValueError for a refused request."""
    row_keys: tuple[str, ...]
    """A finished case's numbers, after its inputs (cases.csv's columns)."""
    statistics: Callable[[list[dict[str, Any]], StudyFacts], dict[str, Any]]
    """The summary's own part, from the finished rows (none yet, too)."""
    table: Callable[[dict[str, Any], list[dict[str, Any]], list[str]], StudyTable]
    """(summary, rows, keys) → its table."""
    listing: Callable[[dict[str, Any]], str]
    """(summary) → its one-line result in the list of runs."""
    figures: tuple[str, ...]
    """Its figures (io.plots.BATCH_FIGURES names), the preferred one first."""
    summary_in_show: bool = True
    """``show`` prints the summary's numbers (with units) before the study's table (not for a
    summary of nested sides: the compliance study's table is the whole of it)."""
    statement: bool = False
    """Its report is a document to sign (the compliance statement, :mod:`baretether.io.
    statement`), which the page shows in the study's view."""
    decided: Callable[[list[dict[str, Any]], int], bool] | None = None
    """(rows, batch) → whether a sequential study can stop (:attr:`Prepared.batch`)."""
    request: StudyRequest = StudyRequest("samples", "samples", "a whole number ≥ 1", 100_000)
    """Its request's form (:class:`StudyRequest`)."""
    runner: CaseRunner = run_case
    """Runs one case (a top-level function: it travels to process pools and Dask workers); it
    is given the *base* mission and applies the case itself
    (:func:`baretether.studies.engine.case_mission`)."""


def percent(value: float, digits: int = 2) -> str:
    """A fraction as a percentage's digits (0.0249 → "2.49")."""
    return f"{100 * value:.{digits}f}"
