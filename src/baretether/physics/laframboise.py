"""Beyond-OML reduction factor G = I/I_OML for a cylinder, from Laframboise's numerical results.

Laframboise (1966), "Theory of spherical and cylindrical Langmuir probes in a collisionless,
Maxwellian plasma at rest", UTIAS Report No. 100, Table 6c, gives the attracted-species current to
a cylinder of radius R (in Debye lengths) normalized to its random thermal current, for biases
η = eΦ/kT up to 25 (the values below as tabulated in the ``langmuir`` package by Marholm &
Darian, ``tables.py``, 'laframboise cylinder'). Its R = 0 row is the OML current
2√(η/π) + e^η erfc(√η); the test checks that.

We take G(R) = I(R, η=25)/I(0, η=25), the reduction at the highest bias tabulated. A tether's bias
is far higher (eΦ/kT ~ 10³), where the OML range R_max grows with bias (Sanmartín & Estes,
Phys. Plasmas 6, 1999), so this G is a *conservative* (low) estimate of the current beyond OML.
The manual's own fit (BETsMA, eq. lost in extraction; it follows Sanjurjo-Rivo et al., J. Aerosp.
Eng. 28(6), 2015, at eΦ/kT_i = 1000) could not be recovered. A tape of width w collects like a
cylinder of radius w/4 (Sanmartín & Estes 1999); R here is w/(4 λ_De). G = 1 for R ≤ 1
(Laframboise's R = 1 row equals OML to four digits); R > 100 is clamped to the R = 100 value.
"""

from __future__ import annotations

from functools import cache

import numpy as np

RADIUS_DEBYE = np.array(
    [0.0, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 10.0, 20.0, 30.0, 40.0, 50.0, 100.0]
)
CURRENT_AT_ETA_25 = np.array(
    [
        5.7526,
        5.7525,
        5.711,
        5.607,
        5.462,
        5.291,
        4.926,
        4.565,
        3.384,
        2.576,
        2.262,
        2.092,
        1.983,
        1.747,
    ]
)
"""Laframboise Table 6c, normalized current at η = 25, for each R/λ_D above."""
ETA_MAX = 25.0


@cache
def _reduction_interpolant():
    """The monotone (PCHIP) interpolant of G(R); scipy is imported only when a beyond-OML tether
    needs it (start-up time, issue 19)."""
    from scipy.interpolate import PchipInterpolator

    return PchipInterpolator(
        RADIUS_DEBYE, np.minimum(CURRENT_AT_ETA_25 / CURRENT_AT_ETA_25[0], 1.0)
    )


def oml_reduction_factor(radius_over_debye: float) -> float:
    """G = I/I_OML ∈ (0, 1] for a cylinder of radius R = ``radius_over_debye`` Debye lengths."""
    return float(oml_reduction_factors(np.array([radius_over_debye]))[0])


def oml_reduction_factors(radius_over_debye: np.ndarray) -> np.ndarray:
    """:func:`oml_reduction_factor` at many radii (one interpolant call)."""
    r = np.clip(np.asarray(radius_over_debye, dtype=float), 0.0, RADIUS_DEBYE[-1])
    return np.asarray(_reduction_interpolant()(r), dtype=float)
