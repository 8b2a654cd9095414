"""The design paper's Cryosat case (720 km, 92°, one cathode): f_τ and the other daily-averaged
profiles (paper Fig. 4) and the Π map (paper Fig. 5). Writes docs/figures/cryosat_*.png.

Run: .venv/bin/python docs/plot_cryosat.py
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from baretether.config import mission_from_toml
from baretether.design.optimize import optimize
from baretether.examples import example_text

OUT = Path(__file__).parent / "figures"


def main() -> None:
    result = optimize(mission_from_toml(example_text("cryosat")))
    p = result.profiles
    h = p.altitudes_m / 1e3
    fig, axes = plt.subplots(1, 3, figsize=(12, 4), constrained_layout=True)
    axes[0].plot(np.sqrt(p.mean_E_m2) * 1e3, h)
    axes[0].set_xlabel(r"$\langle E_m^2\rangle^{1/2}$ [V/km] (current flowing)")
    axes[1].plot(p.l_cube_root, h)
    axes[1].set_xlabel(r"$\langle l^{1/3}\rangle$ [m$^{1/3}$]")
    axes[2].plot(p.f_tau, h)
    axes[2].set_xlabel(r"$f_\tau$ (fraction of time the current flows)")
    for ax in axes:
        ax.set_ylabel("altitude [km]")
        ax.grid(True, alpha=0.3)
    fig.suptitle("Cryosat (720 km, 92°, one cathode): daily-averaged profiles (paper Fig. 4)")
    OUT.mkdir(parents=True, exist_ok=True)
    fig.savefig(OUT / "cryosat_profiles.png", dpi=110)
    t = result.table
    fig, ax = plt.subplots(figsize=(7.5, 4.8), constrained_layout=True)
    for w in result.widths_cm[::2]:
        sel = t["width_cm"] == w
        ax.plot(t["s_cube_root"][sel], t["Pi"][sel], label=f"w = {w:g} cm")
    ax.set_xlabel(r"$s^{1/3} = L/h^{2/3}$ [m$^{1/3}$]")
    ax.set_ylabel(r"$\Pi = N_c\, m_c/M_s$")
    ax.set_yscale("log")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    ax.set_title("Cryosat: Π for a range of w and s (paper Fig. 5)")
    fig.savefig(OUT / "cryosat_pi.png", dpi=110)
    print(f"f_tau from {p.f_tau.min():.3f} to {p.f_tau.max():.3f} (paper: 0.53-0.54)")
    print(f"wrote {OUT / 'cryosat_profiles.png'} and {OUT / 'cryosat_pi.png'}")


if __name__ == "__main__":
    main()
