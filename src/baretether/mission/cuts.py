"""A drawn cut of the tape, as the averaged model takes it (a compliance sample's:
:mod:`baretether.studies.compliance`)."""

from __future__ import annotations

from typing import NamedTuple


class TetherCut(NamedTuple):
    """One drawn cut of the tape: it happens when the cut number accumulated since the previous
    cut (or the start) reaches ``hazard`` (an Exp(1) draw: the cut time of a Poisson process of
    rate ṅ_c), at ``position`` (0–1) of the conductive length then flying, counted from the
    satellite."""

    hazard: float
    position: float
