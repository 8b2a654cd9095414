"""Results, run folders and plots."""

from pathlib import Path

DEFAULT_PROJECT = Path("baretether-runs")
"""The project folder holding numbered runs when none is named (``--project``)."""
