"""The project's own error for user input: one short message naming the file, the field, the value
and what is allowed. The CLI turns it into exit code 2 with no traceback."""

from __future__ import annotations

import reprlib
from dataclasses import dataclass
from datetime import date, datetime

_REPR = reprlib.Repr()
_REPR.maxlevel, _REPR.maxstring, _REPR.maxother = 3, 80, 80


@dataclass(frozen=True)
class Problem:
    """One thing wrong with an input: where (dotted path), the value found, what is allowed."""

    field: str
    message: str
    value: object = None
    has_value: bool = False

    def __str__(self) -> str:
        if not self.field:  # the file or text as a whole: its name already leads the line
            return self.message
        if self.has_value:
            return f"{self.field} = {_short_repr(self.value)}: {self.message}"
        return f"{self.field}: {self.message}"


class MissionError(ValueError):
    """A mission file (or an override of one) that cannot be accepted.

    ``source`` is the file name (or ``"--set"``, ``"<string>"``); ``problems`` lists every field at
    fault. ``str(error)`` is the message a user sees.
    """

    def __init__(self, source: str, problems: list[Problem]):
        self.source = source
        self.problems = list(problems)
        super().__init__(self._render())

    def _render(self) -> str:
        if len(self.problems) == 1:
            return f"{self.source}: {self.problems[0]}"
        lines = [f"{self.source}: {len(self.problems)} problems"]
        lines += [f"  - {p}" for p in self.problems]
        return "\n".join(lines)


def _short_repr(value: object, limit: int = 60) -> str:
    """``repr`` cut to ``limit`` characters; nested containers shown a few levels deep only
    (reprlib: a 3000-deep list is no RecursionError)."""
    if isinstance(value, (datetime, date)):  # as the file wrote it, not datetime.datetime(…)
        return value.isoformat()
    text = _REPR.repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."
