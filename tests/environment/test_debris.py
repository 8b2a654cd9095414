"""Flux models (baretether.environment.debris).

Sources: physics-notes §3 (NASA-91 magnitude check: 800 km, 71°, 2013, S = 120 → F(≥1 mm) ≈ 8e-3
m⁻² yr⁻¹; the two Ψ(i) values seen in public codes, 45° → 0.990 and 52° → 1.030); the model's own
structure (growth rates q = 2 %/yr to 2011 and q′ = 4 %/yr after, solar-cycle factor Φ(h, S), the
H(d) bump peaking at √10 for d = 10^0.78 cm). No printed NASA-91 value from a primary source could
be reached here (no network): this gap is reported in the issue note.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from baretether.environment.debris import (
    NASA91,
    CombinedFlux,
    FluxTableError,
    GrunMeteoroids,
    PowerLawFlux,
    PowerLawParameters,
    build_flux_model,
    fit_power_law,
    load_flux_table,
    nasa91_size_factor,
    read_master_file,
    weighted_flux_grid,
)

I71 = math.radians(71.0)


def _f(model, d, h=800e3, i=I71, t=2013.0):
    return model.cumulative_flux(np.atleast_1d(np.asarray(d, dtype=float)), h, i, t)


def test_nasa91_magnitude_from_notes() -> None:
    assert _f(NASA91(120.0), 1e-3)[0] == pytest.approx(8e-3, rel=0.1)


def test_nasa91_growth_with_year() -> None:
    m = NASA91(140.0)
    d = 1e-3  # F₁-dominated (F₂ is 1e-4 of it): the ratio is the g₁ growth
    assert (_f(m, d, t=2001.0) / _f(m, d, t=2000.0))[0] == pytest.approx(1.02, rel=1e-3)
    assert (_f(m, d, t=2016.0) / _f(m, d, t=2015.0))[0] == pytest.approx(1.04, rel=1e-3)


def test_nasa91_never_negative_from_1900_to_2100() -> None:
    """Issue 38 item 3: NASA-91's g₂ = 1 + 0.05 (t − 1988) is negative before 1968 (Kessler's
    growth laws start from the 1988 population); the model holds 1988's flux for earlier years,
    so every size's flux is positive over the whole mission range, 1900–2100, and constant
    before 1988."""
    m = NASA91(140.0)
    d = np.array([1e-4, 1e-3, 1e-2, 0.1, 1.0])  # 0.1 mm … 1 m: F₂ dominates the large sizes
    for year in np.arange(1900.0, 2100.5, 5.0):
        assert np.all(_f(m, d, t=year) > 0.0), year
    assert np.array_equal(_f(m, d, t=1900.0), _f(m, d, t=1988.0))
    assert np.array_equal(_f(m, d, t=1960.0), _f(m, d, t=1988.0))
    assert np.all(_f(m, d, t=1989.0) > _f(m, d, t=1988.0))


def test_nasa91_solar_cycle() -> None:
    """More solar flux heats the atmosphere and cleans low orbits: Φ(h, S) falls with S, and
    the effect fades with altitude (Φ → 1)."""
    low, high = NASA91(70.0), NASA91(250.0)
    assert _f(high, 1e-3, h=400e3)[0] < 0.5 * _f(low, 1e-3, h=400e3)[0]
    assert _f(high, 1e-3, h=2000e3)[0] == pytest.approx(_f(low, 1e-3, h=2000e3)[0], rel=0.01)


def test_nasa91_h_bump_and_monotonic() -> None:
    m = NASA91(140.0)
    d = np.geomspace(1e-5, 1.0, 400)
    f = _f(m, d)
    assert np.all(np.diff(f) < 0.0)
    # below 1 mm the F₁ law d^-2.5 rules (H ≈ 1, F₂ negligible); at 2 cm H lifts it by ≥ 20 %
    shape = _f(m, [1e-4, 1e-3, 2e-2]) * np.array([1e-4, 1e-3, 2e-2]) ** 2.5
    assert shape[1] / shape[0] == pytest.approx(1.0, rel=2e-3)
    assert shape[2] / shape[1] > 1.2
    assert nasa91_size_factor(np.array([10**0.78]))[0] == pytest.approx(math.sqrt(10.0))
    assert nasa91_size_factor(np.array([1e-2, 1e4])) == pytest.approx([1.0, 1.0], abs=1e-3)


def test_nasa91_psi_against_public_codes() -> None:
    m = NASA91(140.0)
    ref = _f(m, 1e-3, i=math.radians(50.0))[0] / 1.02
    assert _f(m, 1e-3, i=math.radians(45.0))[0] / ref == pytest.approx(0.990, abs=1e-3)
    assert _f(m, 1e-3, i=math.radians(52.0))[0] / ref == pytest.approx(1.030, abs=5e-3)


def test_grun_meteoroids() -> None:
    g = GrunMeteoroids()
    d = np.geomspace(1e-6, 1e-1, 200)
    f = _f(g, d, h=800e3)
    assert np.all(np.diff(f) < 0.0)
    # 1 AU flux (ECSS formula) times shielding and focusing; far away both tend to 1
    far = _f(g, 1e-3, h=1e12)[0]
    m_g = 2500.0 * math.pi * 1e-9 / 6.0 * 1e3
    bare = 3.15576e7 * (
        (2.2e3 * m_g**0.306 + 15) ** -4.38
        + 1.3e-9 * (m_g + 1e11 * m_g**2 + 1e27 * m_g**4) ** -0.36
        + 1.3e-16 * (m_g + 1e6 * m_g**2) ** -0.85
    )
    assert far == pytest.approx(bare, rel=1e-5)
    # at 800 km the Earth blocks part of the sky: shielding (1 + cos η)/2 < 1
    assert _f(g, 1e-3, h=800e3)[0] < 2.0 * far


def test_combined_and_factory() -> None:
    both = build_flux_model("nasa91+meteoroids", solar_flux_sfu=140.0)
    assert isinstance(both, CombinedFlux)
    d = np.array([1e-4, 1e-3])
    assert np.allclose(_f(both, d), _f(NASA91(140.0), d) + _f(GrunMeteoroids(), d))
    scaled = build_flux_model("nasa91", scale=2.0)
    assert np.allclose(_f(scaled, d), 2.0 * _f(NASA91(140.0), d))
    with pytest.raises(ValueError):
        build_flux_model("ordem")


@pytest.mark.parametrize(
    "name", ["nasa91", "meteoroids", "nasa91+meteoroids", "power-law", "cycle", "scaled"]
)
def test_weighted_grid_is_the_sum_point_by_point(name: str) -> None:
    """The cut-rate table's quadrature on an (altitude, year) grid (the factored NASA-91 and
    Grün forms, their sums and scalings, and the point-by-point fallback) equals
    Σ_k w_k F(δ_k, h, i, t) evaluated one point at a time, the definition (to rounding), over
    altitudes 200–2000 km and years 1980–2110 (across NASA-91's held ends and 2011's break)."""
    models = {
        "cycle": NASA91(solar_flux_sfu=lambda year: 120.0 + 60.0 * math.sin(year)),
        "scaled": build_flux_model("nasa91+meteoroids", scale=2.0),
    }
    model = models.get(name) or build_flux_model(name, solar_flux_sfu=140.0)
    d = np.geomspace(1e-4, 2e-2, 7)
    w = np.linspace(1.0, 2.0, d.size)
    alts, years = np.linspace(200e3, 2000e3, 7), np.linspace(1980.0, 2110.0, 9)
    grid = weighted_flux_grid(model, d, w, alts, I71, years)
    expected = [[w @ model.cumulative_flux(d, h, I71, y) for y in years] for h in alts]
    assert grid.shape == (alts.size, years.size)
    assert np.allclose(grid, expected, rtol=1e-13, atol=0.0)


def test_power_law_fit_recovers_parameters() -> None:
    truth = PowerLawParameters(n0=3.2, n1=2.4, delta_star_m=1.2e-3, flux_star=5e-3)
    table = PowerLawFlux(
        np.array([800e3]), np.array([3.2]), np.array([2.4]), np.array([1.2e-3]), np.array([5e-3])
    )
    fit = fit_power_law(table, 800e3, I71, 2013.0)
    assert fit.n0 == pytest.approx(3.2, rel=1e-6) and fit.n1 == pytest.approx(2.4, rel=1e-6)
    assert fit.delta_star_m == pytest.approx(truth.delta_star_m, rel=0.05)
    assert fit.flux(np.array([3e-3]))[0] == pytest.approx(truth.flux(np.array([3e-3]))[0], rel=1e-6)


def test_power_law_csv(tmp_path: Path) -> None:
    path = tmp_path / "pl.csv"
    path.write_text(
        "# n0,n1 against altitude\naltitude_km,n0,n1,delta_star_m,flux_star_m2_yr\n"
        "600,3.0,2.5,1e-3,2e-2\n1000,3.4,2.9,1.4e-3,1e-2\n"
    )
    pl = PowerLawFlux.from_csv(path)
    p = pl.parameters(800e3)
    assert p.n0 == pytest.approx(3.2) and p.flux_star == pytest.approx(math.sqrt(2e-4))
    path.write_text("altitude_km,n0,n1,delta_star_m,flux_star_m2_yr\n600,1.5,2.5,1e-3,2e-2\n")
    with pytest.raises(FluxTableError, match="line 2"):
        PowerLawFlux.from_csv(path)


def test_csv_table_loglog_interpolation(tmp_path: Path) -> None:
    """A table sampled from power laws is interpolated exactly (log-log linear in d and h)."""
    path = tmp_path / "flux.csv"
    lines = ["# test table", "altitude_km,diameter_m,flux_m2_yr"]
    for h in (600.0, 900.0):
        for d in (1e-4, 1e-3, 1e-2, 1e-1):
            lines.append(f"{h},{d},{1e-2 * (h / 600.0) ** 2 * (d / 1e-3) ** -3}")
    path.write_text("\n".join(lines) + "\n")
    table = load_flux_table(path)
    for h in (600e3, 750e3, 900e3):
        for d in (3e-4, 5e-3, 0.5):  # 0.5 m: beyond the table, the end slope continues
            exact = 1e-2 * (h / 600e3) ** 2 * (d / 1e-3) ** -3
            assert _f(table, d, h=h)[0] == pytest.approx(exact, rel=1e-10)


def test_csv_table_with_inclinations(tmp_path: Path) -> None:
    path = tmp_path / "flux.csv"
    rows = ["altitude_km,inclination_deg,diameter_m,flux_m2_yr"]
    for incl, scale in ((60.0, 1.0), (90.0, 3.0)):
        for h in (700.0, 900.0):
            rows += [f"{h},{incl},1e-3,{scale * 1e-2}", f"{h},{incl},1e-2,{scale * 1e-5}"]
    path.write_text("\n".join(rows) + "\n")
    table = load_flux_table(path)
    assert _f(table, 1e-3, i=math.radians(75.0))[0] == pytest.approx(
        math.exp(0.5 * math.log(1e-2) + 0.5 * math.log(3e-2))
    )


def test_master_manifest(tmp_path: Path) -> None:
    header = "# MASTER-8 cumulative diameter distribution\n# Diameter [m]  Expl  Coll  Total\n"
    for h, scale in ((700, 1.0), (900, 2.0)):
        body = "".join(
            f"{d:.4e} 0.0 0.0 {scale * 1e-2 * (d / 1e-3) ** -2.5:.6e}\n"
            for d in (1e-5, 1e-4, 1e-3, 1e-2, 1e-1, 1.0)
        )
        (tmp_path / f"m{h}.dia").write_text(header + body)
    (tmp_path / "manifest.csv").write_text("altitude_km,file\n700,m700.dia\n900,m900.dia\n")
    table = load_flux_table(tmp_path / "manifest.csv")
    assert _f(table, 1e-3, h=700e3)[0] == pytest.approx(1e-2, rel=1e-5)
    assert _f(table, 1e-3, h=900e3)[0] == pytest.approx(2e-2, rel=1e-5)
    assert read_master_file(tmp_path / "m700.dia").shape == (6, 2)


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("altitude_km,diameter_m\n800,1e-3\n", "header lacks flux_m2_yr"),
        ("altitude_km,diameter_m,flux_m2_yr\n800,1e-3,abc\n", "line 2: not a number"),
        ("altitude_km,diameter_m,flux_m2_yr\n800,1e-3,1\n800,1e-2\n", "line 3: 2 fields"),
        ("altitude_km,diameter_m,flux_m2_yr\n800,-1e-3,1\n", "line 2: diameter"),
        ("# only comments\n", "empty"),
        ("altitude_km,diameter_m,flux_m2_yr\n", "no data rows"),
        ("altitude_km,diameter_m,flux_m2_yr\n800,1e-3,1\n", "at least two diameters"),
    ],
)
def test_malformed_csv(tmp_path: Path, text: str, words: str) -> None:
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(FluxTableError, match=words) as info:
        load_flux_table(path)
    assert "bad.csv" in str(info.value)


@pytest.mark.parametrize(
    ("body", "words"),
    [
        ("# h\n1e-3 x 2\n", "line 2: not numbers"),
        ("# h\n1e-3\n1e-2\n", "line 2: needs a diameter and a flux"),
        ("# h\n1e-3 1.0\n", "at least two data rows"),
        ("# h\n-1e-3 1.0\n1e-2 0.5\n", "line 2: diameter"),
    ],
)
def test_malformed_master(tmp_path: Path, body: str, words: str) -> None:
    (tmp_path / "m.dia").write_text(body)
    with pytest.raises(FluxTableError, match=words):
        read_master_file(tmp_path / "m.dia")
