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


def plot_design(result, stem_dir: Path) -> list[Path]:
    """The manual's Figs. 12–14 for an optimization: Π and m_c/M_s·t_d against L/h^{2/3} for
    each width, and the design diagram (t_d, m_c/M_s, N_c over L/h^{2/3} and w)."""
    import numpy as np

    t = result.table
    opt = result.optimum
    h_um = opt.get("thickness_um", float(result.thicknesses_um[0]))
    sel = t["thickness_um"] == h_um
    x_opt = opt.get("optimal_L_over_h23")
    paths: list[Path] = []
    for key, label, name in (
        ("Pi", r"$\Pi = N_c\, m_c/M_s$", "design_pi"),
        ("mass_ratio_x_time", r"$m_c/M_s \times t_d$ [days]", "design_mass_time"),
    ):
        fig, ax = plt.subplots(figsize=(7.5, 4.8), constrained_layout=True)
        for w in result.widths_cm:
            rows = sel & (t["width_cm"] == w)
            ax.plot(t["L_over_h23"][rows], t[key][rows], label=f"w = {w:g} cm")
        if x_opt:
            ax.axvline(x_opt, color="k", ls="--", lw=1, label="optimum")
        ax.set_xlabel(r"$L/h^{2/3}$ [m$^{1/3}$]" + f"   (h = {h_um:g} µm)")
        ax.set_ylabel(label)
        ax.set_yscale("log")
        ax.grid(True, which="both", alpha=0.3)
        if len(result.widths_cm) <= 16:
            ax.legend(fontsize=7, ncol=2)
        paths += _save(fig, stem_dir / name)
    if len(result.widths_cm) > 1 and len(result.lengths_km) > 1:
        xs = np.unique(t["L_over_h23"][sel])
        ws = result.widths_cm
        grid = {
            k: np.array(
                [
                    [t[k][sel & (t["width_cm"] == w) & (t["L_over_h23"] == x)][0] for x in xs]
                    for w in ws
                ]
            )
            for k in ("deorbit_time_days", "conductive_mass_ratio", "cut_probability")
        }

        def levels(values: np.ndarray) -> np.ndarray:
            """Log-spaced levels over the lower 80 % of the values (the long tail of short
            tethers would otherwise take every level)."""
            finite = values[np.isfinite(values) & (values > 0)]
            lo, hi = np.min(finite), np.percentile(finite, 80)
            return np.unique(np.round(np.geomspace(lo * 1.05, hi, 7), 3))

        fig, ax = plt.subplots(figsize=(8, 5.5), constrained_layout=True)
        c1 = ax.contour(
            xs, ws, grid["deorbit_time_days"], levels=levels(grid["deorbit_time_days"]), colors="C0"
        )
        ax.clabel(c1, fmt="%.0f d", fontsize=7)
        c2 = ax.contour(
            xs, ws, 100 * grid["conductive_mass_ratio"], levels=8, colors="C2", linestyles="dotted"
        )
        ax.clabel(c2, fmt="%.2f %%", fontsize=7)
        nc = 100 * grid["cut_probability"]
        c3 = ax.contour(xs, ws, nc, levels=levels(nc), colors="C3", linestyles="dashed")
        ax.clabel(c3, fmt="N_c %.2g %%", fontsize=7)
        target = opt.get("target_cut_probability")
        if target:
            ax.contour(xs, ws, grid["cut_probability"], levels=[target], colors="k", linewidths=2)
        if x_opt:
            ax.axvline(x_opt, color="k", ls="--", lw=1)
        if "width_cm" in opt and x_opt:
            ax.plot([x_opt], [opt["width_cm"]], "ko")
        ax.set_xlabel(r"$L/h^{2/3}$ [m$^{1/3}$]")
        ax.set_ylabel("width w [cm]")
        ax.set_title("Design diagram: deorbit time (solid), m_c/M_s (dotted), N_c (dashed)")
        paths += _save(fig, stem_dir / "design_diagram")
    return paths
