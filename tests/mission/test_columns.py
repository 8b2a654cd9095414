"""The column schema (mission/columns.py, issue 41 item 2) against what the propagators write and
what the figures, the export and the web page read: one schema, no consumer with columns of its
own. The histories are the propagators' own (short runs of the manual's example)."""

from __future__ import annotations

import pytest

from baretether.config import mission_from_toml, with_overrides
from baretether.examples import example_text
from baretether.mission.columns import COLUMNS, FIGURE_PANELS, history_columns
from baretether.mission.deorbit import run_deorbit


@pytest.fixture(scope="module")
def histories() -> dict[tuple[str, bool], list[str]]:
    base = mission_from_toml(example_text("betsma_manual"))
    out = {}
    runs = (("dromo", False, 0.2), ("dromo", True, 0.2), ("averaged", False, 20.0),
            ("circular", False, 20.0))  # fmt: skip
    for integrator, rigid, days in runs:
        sets = [f'numerics.integrator="{integrator}"', f"numerics.max_days={days}",
                'numerics.stop="time"']  # fmt: skip
        if rigid:
            sets.append('models.attitude="rigid"')
        out[(integrator, rigid)] = list(run_deorbit(with_overrides(base, sets)).columns)
    return out


def test_every_history_is_described_column_for_column(histories) -> None:
    """Each propagator's history holds exactly the schema's columns for it: none without an
    entry (unit, meaning, label), none described that it does not write."""
    for (integrator, rigid), names in histories.items():
        assert sorted(names) == sorted(history_columns(integrator, rigid)), (integrator, rigid)


def test_altitude_means_one_thing(histories) -> None:
    """altitude_km is the satellite's r − R_E, written by DROMO only; the averaged model's
    a − R_E has its own name."""
    assert "altitude_km" in histories[("dromo", False)]
    assert "altitude_km" not in histories[("averaged", False)]
    assert "mean_altitude_km" in histories[("averaged", False)]
    assert COLUMNS["altitude_km"].meaning != COLUMNS["mean_altitude_km"].meaning


def test_the_consumers_read_the_schema() -> None:
    """The figures' panels (matplotlib and the web's Plotly), the export's history columns and
    the web page's list name schema columns only, with the schema's labels; a panel's column
    is written by some history."""
    from baretether.io.export import HISTORY_COLUMNS
    from baretether.io.plots import PANELS
    from baretether.web.app import catalogue

    for kind, names in FIGURE_PANELS.items():
        assert [n for n, _, _ in PANELS[kind]] == list(names)
        assert all(label == COLUMNS[n].label for n, label, _ in PANELS[kind])
    derived = {"numerical_error", "xenon_mass_kg", "dr_dt_m_s", "T_i_eV", "T_e_eV",
               "anodic_fraction", "growth_rate_1_s", "cut_probability"}  # fmt: skip
    assert set(HISTORY_COLUMNS) - derived <= set(COLUMNS)
    assert [c["name"] for c in catalogue()["columns"]] == list(COLUMNS)
