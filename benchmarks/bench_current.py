"""Time per call of the one current kernel (physics.current.tether_current_kernel), for each
current model and circuit element, over random (E_m, n_e) along a LEO orbit.

Run: python benchmarks/bench_current.py. Prints; asserts nothing.
"""

from __future__ import annotations

import math
import time

import numpy as np
from numba import njit

from baretether.physics.current import (
    Contactor,
    Element,
    Tape,
    characteristic_length,
    current_tables,
    tether_circuit,
    tether_current_kernel,
)
from baretether.physics.oml_table import lookup_oml

TAPE = Tape(length_m=2750.0, width_m=0.01, thickness_m=50e-6, conductivity_S_m=3.546e7)
CASES = {
    "short-circuit": ("short-circuit", Element(), 0.0),
    "oml (bare, hollow cathode)": ("oml", Element(), 0.0),
    "beyond-oml": ("beyond-oml", Element(), 0.0),
    "insulated (Parker-Murphy)": ("insulated", Element(), 0.0),
    "oml + 10 V supply (φ_C > 0)": ("oml", Element("power-supply", supply_voltage_V=10.0), 0.0),
    "oml + 100 V supply (φ_C < 0)": ("oml", Element("power-supply", supply_voltage_V=100.0), 0.0),
    "oml + 50 W supply": ("oml", Element("power-supply", supply_power_W=50.0), 0.0),
    "oml + 200 Ω resistor": ("oml", Element("resistor", resistance_ohm=200.0), 0.0),
    "oml + 0.5 A cap": ("oml", Element(max_current_A=0.5), 0.0),
    "oml + 500 m insulated segment": ("oml", Element(), 500.0),
    "lwt floating (2e-4 A/m emitted)": ("lwt", Element(), 0.0),
    "lwt + hollow cathode": ("lwt", Element(), 0.0),
}


@njit(cache=True)
def _lookup_only(E, n, tables, h_eff, sigma, length, drop) -> float:
    """The table look-up with its L*, as the kernel's bare OML case, without the kernel."""
    g = tables.oml_grid
    total = 0.0
    for k in range(E.size):
        L_star = characteristic_length(E[k], n[k], h_eff, sigma, 1.0)
        total += lookup_oml(
            tables.oml_anodic,
            tables.oml_root,
            g.x0,
            g.dx,
            g.z0,
            g.dz,
            length / L_star,
            drop / (E[k] * L_star),
        )[0]
    return total


@njit(cache=True)
def _loop(E, n, B, circuit, tables, emission) -> float:
    total = 0.0
    for k in range(E.size):
        total += tether_current_kernel(E[k], n[k], B[k], circuit, tables, 1.0, emission).current_A
    return total


def main() -> None:
    rng = np.random.default_rng(1)
    count = 200_000
    E = rng.uniform(0.02, 0.25, count)  # flowing, as most evaluations of a deorbit
    n = 10 ** rng.uniform(10.0, 12.3, count)
    B = rng.uniform(2e-5, 5e-5, count)
    tables = current_tables()
    print(f"{'case':34s} {'ns/call':>9s}")
    args = (E, n, tables, TAPE.h_eff_m, TAPE.conductivity_S_m, TAPE.length_m, 20.0)
    _lookup_only(E[:10], n[:10], *args[2:])
    best = math.inf
    for _ in range(3):
        t0 = time.perf_counter()
        _lookup_only(*args)
        best = min(best, time.perf_counter() - t0)
    print(f"{'(L* + table look-up, no kernel)':34s} {best / count * 1e9:9.0f}")
    for label, (model, element, insulated) in CASES.items():
        cathodes = 0 if "floating" in label else 1
        circuit = tether_circuit(
            model, TAPE, Contactor(cathodes, 20.0), element, insulated_length_m=insulated
        )
        emission = 2e-4 if model == "lwt" else 0.0
        _loop(E[:10], n[:10], B[:10], circuit, tables, emission)  # compile
        best = math.inf
        for _ in range(3):
            t0 = time.perf_counter()
            _loop(E, n, B, circuit, tables, emission)
            best = min(best, time.perf_counter() - t0)
        print(f"{label:34s} {best / count * 1e9:9.0f}")


if __name__ == "__main__":
    main()
