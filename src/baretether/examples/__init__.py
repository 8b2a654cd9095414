"""Bundled example mission files (read with ``importlib.resources``)."""

from __future__ import annotations

from importlib import resources

EXAMPLES = ("betsma_manual", "cryosat", "tle")
"""The bundled examples: the BETsMA manual's worked example (§0.8), the paper's Cryosat, and a
real satellite started from its TLE (CBERS 2)."""


def example_text(name: str) -> str:
    """The text of a bundled example mission file. Raises ValueError for an unknown name."""
    if name not in EXAMPLES:
        raise ValueError(f"example {name!r}: must be one of {', '.join(EXAMPLES)}")
    return resources.files("baretether.examples").joinpath(f"{name}.toml").read_text("utf-8")
