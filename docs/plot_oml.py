"""Draw the manual's Fig. 3 and Fig. 7 from the exact solver: i_av, φ_A, i_B, L_AB/L and f_e
against L/L* for several hollow-cathode drops φ_C. Writes docs/figures/oml_characteristics.png.

Run: .venv/bin/python docs/plot_oml.py
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from baretether.physics.oml import solve_bare_tether

OUT = Path(__file__).parent / "figures" / "oml_characteristics.png"


def main() -> None:
    xi = np.geomspace(0.05, 30.0, 300)
    drops = (0.0, 0.1, 0.3, 1.0)
    fig, axes = plt.subplots(2, 3, figsize=(13, 7.5), constrained_layout=True)
    panels = [
        ("i_av", r"$i_{av}$"),
        ("phi_A", r"$\varphi_A$"),
        ("i_B", r"$i_B$"),
        ("anodic_fraction", r"$L_{AB}/L$"),
        ("f_e", r"$f_e$"),
    ]
    for phi_C in drops:
        sols = [solve_bare_tether(x, phi_C) for x in xi]
        for ax, (attr, label) in zip(axes.flat, panels, strict=False):
            y = np.array([getattr(s, attr) if s.collecting else np.nan for s in sols])
            ax.plot(xi, y, label=rf"$\varphi_C = {phi_C:g}$")
            ax.set_xscale("log")
            ax.set_xlabel(r"$L/L^*$")
            ax.set_ylabel(label)
            ax.grid(True, which="both", alpha=0.3)
    axes.flat[0].plot(xi, 1 - 1 / xi, "k:", lw=1, label=r"$1 - 1/\xi$")
    axes.flat[0].plot(xi, 0.3 * xi**1.5, "k--", lw=1, label=r"$0.3\,\xi^{3/2}$")
    axes.flat[0].set_ylim(0, 1)
    axes.flat[4].axhline(9 / 14, color="k", ls="--", lw=1, label="9/14")
    axes.flat[4].axhline(0.5, color="k", ls=":", lw=1, label="1/2")
    for ax in axes.flat[:5]:
        ax.legend(fontsize=8)
    ratio = [
        (s.length_ratio / s.i_av) if s.collecting else np.nan
        for s in (solve_bare_tether(x) for x in xi)
    ]
    axes.flat[5].plot(xi, ratio)
    axes.flat[5].set_xscale("log")
    axes.flat[5].set_yscale("log")
    axes.flat[5].set_xlabel(r"$\xi = L/L^*$")
    axes.flat[5].set_ylabel(r"$\xi / i_{av}$ (paper Fig. 3), $\varphi_C = 0$")
    axes.flat[5].grid(True, which="both", alpha=0.3)
    fig.suptitle("Bare-tape current characteristics (exact solver; cf. BETsMA manual Figs. 3, 7)")
    OUT.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(OUT, dpi=110)
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
