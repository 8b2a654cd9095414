"""Figures of a run (matplotlib, Agg backend: no screen needed), written as PNG and SVG."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from baretether.io.atomic import write_bytes_atomic
from baretether.physics.masses import MassBudget


def _save(fig, stem: Path) -> list[Path]:
    import io

    paths = []
    for ext in ("png", "svg"):
        buffer = io.BytesIO()
        fig.savefig(buffer, format=ext, dpi=110)
        paths.append(write_bytes_atomic(stem.with_suffix(f".{ext}"), buffer.getvalue()))
    plt.close(fig)
    return paths


def plot_mass_budget(budget: MassBudget, stem: Path) -> list[Path]:
    """Bar chart of the subsystem masses, kg on top of each bar (manual Figs. 4 and 17)."""
    items = [
        ("conductive\ntether", budget.conductive_tether),
        ("inert\ntether", budget.inert_tether),
        ("deployer", budget.deployer),
        ("hollow\ncathode", budget.hollow_cathode),
        ("power\nsystem", budget.power_system),
        ("total", budget.total),
    ]
    fig, ax = plt.subplots(figsize=(7.5, 4.2), constrained_layout=True)
    labels, values = zip(*items, strict=True)
    bars = ax.bar(labels, values, color=["C0", "C1", "C2", "C3", "C4", "0.4"])
    for bar, value in zip(bars, values, strict=True):
        ax.annotate(
            f"{value:.2f}",
            (bar.get_x() + bar.get_width() / 2, bar.get_height()),
            ha="center",
            va="bottom",
            fontsize=9,
        )
    ax.set_ylabel("mass [kg]")
    ax.set_title(
        f"Tether system mass: {budget.total:.2f} kg = {100 * budget.fraction:.2f} % "
        f"of the {budget.satellite:g} kg satellite"
    )
    ax.grid(True, axis="y", alpha=0.3)
    return _save(fig, stem)
