"""The registry of studies: the folders, the CLI, the plots and the web page dispatch on it.

Adding a kind of study: its module in ``studies/`` (its cases, runner, statistics, table and
figures as a :class:`~baretether.studies.study.Study`) and its line here; a new figure also
gets its function in :data:`baretether.io.plots.BATCH_FIGURES` (docs/architecture.md).
"""

from __future__ import annotations

from baretether.studies.compliance import COMPLIANCE
from baretether.studies.montecarlo import MONTECARLO
from baretether.studies.scan import SCAN
from baretether.studies.study import Study

STUDIES: dict[str, Study] = {s.prefix: s for s in (SCAN, MONTECARLO, COMPLIANCE)}
"""Every study by its folder prefix."""


def study_of(prefix: str) -> Study:
    """The study of a folder prefix or summary ``kind`` (ValueError naming the choices)."""
    try:
        return STUDIES[prefix]
    except KeyError:
        raise ValueError(f"study {prefix!r}: must be one of {', '.join(STUDIES)}") from None
