"""The diagnostics registry (mission/diagnostics.py) against what the integrators write.

Sources: the definition of the averaged model's fields (its module doc: the time-weighted mean
over N_ANOMALY × N_ROTATION samples in eccentric anomaly and Earth rotation, dM/dE = 1 − e cos E),
recomputed here in plain Python from the force kernel's instantaneous values; and the
registry's own promise that one name means one quantity in both integrators' histories.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from baretether.config import mission_from_toml
from baretether.constants import SECONDS_PER_DAY
from baretether.environment.magnetic import synthesis_workspace
from baretether.environment.sun import in_sunlight
from baretether.examples import example_text
from baretether.mission import averaged as av
from baretether.mission import averaged_kernels as avk
from baretether.mission import diagnostics as dg
from baretether.mission import perturbations as pt
from baretether.mission.context import MissionContext
from baretether.mission.deorbit import run_deorbit


def test_registry_names_are_unique_and_indexed_in_order() -> None:
    names = [d.name for d in (*dg.DIAGNOSTICS, *dg.AVERAGED_ONLY)]
    assert len(names) == len(set(names))
    assert [getattr(dg.DIAG, name) for name in dg.NAMES] == list(range(dg.N_DIAG))
    assert all(d.unit and d.meaning for d in (*dg.DIAGNOSTICS, *dg.AVERAGED_ONLY))
    assert dg.describe("abs_I_av_A").averaging == dg.AVG_MEAN
    with pytest.raises(KeyError):
        dg.describe("not_a_column")


@pytest.fixture(scope="module")
def averaged_sample():
    """The averaged fields at the start of the manual's example (drag on, so every field is
    exercised) and the same samples evaluated one by one."""
    mission = mission_from_toml(example_text("betsma_manual"), overrides=["models.drag=true"])
    ctx = MissionContext.build(mission, window_days=2.0)
    p = ctx.params._replace(j2=False)
    y = av.initial_state(ctx, circular=False)
    env = ctx.env._replace(schedule=ctx.env.schedule._replace(averaged=True))
    fields = np.zeros(avk.N_FIELDS)
    work, diag = synthesis_workspace(), np.zeros(dg.N_DIAG)
    avk.averaged_rates(ctx.t0, y, p, False, env, work, diag, fields, True)
    orbit = avk.mean_orbit(y)
    samples, weights = [], []
    r, v = np.empty(3), np.empty(3)
    for j in range(avk.N_ROTATION):
        t = ctx.t0 + j * SECONDS_PER_DAY / avk.N_ROTATION
        for k in range(avk.N_ANOMALY):
            E = 2 * math.pi * (k + j / avk.N_ROTATION) / avk.N_ANOMALY
            w = (1.0 - orbit.e * math.cos(E)) / (avk.N_ANOMALY * avk.N_ROTATION)
            avk.orbit_point(orbit, E, False, r, v)
            d = np.zeros(dg.N_DIAG)
            pt.evaluate(t, r.copy(), v.copy(), p, work, env, d)
            d[dg.DIAG.sunlit] = 1.0 if in_sunlight(r, t) else 0.0
            samples.append(d)
            weights.append(w)
    return fields, np.array(samples), np.array(weights)


def test_averaged_fields_are_what_the_registry_says(averaged_sample) -> None:
    fields, samples, w = averaged_sample
    flowing = samples[:, dg.DIAG.I_av_A] != 0.0
    assert flowing.any() and (samples[:, dg.DIAG.air_density_kg_m3] > 0).all()
    for k, d in enumerate(dg.DIAGNOSTICS):
        x = samples[:, k]
        if d.averaging == dg.AVG_MEAN:
            expected = float(np.sum(w * x))
        elif d.averaging == dg.AVG_MAX:
            expected = float(np.max(x))
        elif d.averaging == dg.AVG_FLOW_MEAN:
            expected = float(np.mean(x[flowing]))
        elif d.averaging == dg.AVG_FINITE_MEAN:
            expected = float(np.mean(x[np.isfinite(x)]))
        else:
            continue
        assert fields[k] == pytest.approx(expected, rel=1e-12, abs=1e-300), d.name


def test_one_name_one_quantity_in_both_histories() -> None:
    """DROMO's instantaneous columns and the averaged model's averages carry the same names;
    the averaged history holds exactly the registry's averaged columns, no vector components."""
    text = example_text("betsma_manual")
    short = ["numerics.max_days=0.3"]
    dromo = run_deorbit(mission_from_toml(text, overrides=short)).columns
    averaged = run_deorbit(
        mission_from_toml(text, overrides=[*short, 'numerics.integrator="averaged"'])
    ).columns
    assert set(dg.NAMES) <= set(dromo)
    assert {name for name, _ in dg.AVERAGED_COLUMNS} <= set(averaged)
    assert not {"B_x_nT", "B_y_nT", "B_z_nT", "radial_speed_m_s"} & set(averaged)
    assert "da_dt_m_s" not in dromo
    # |I_av| and the on fraction are what their names say, row by row
    assert np.array_equal(dromo["abs_I_av_A"], np.abs(dromo["I_av_A"]))
    flows = (dromo["I_av_A"] != 0.0) * dromo["emitter_on"]
    assert np.array_equal(dromo["current_on_fraction"], flows)
    b = np.sqrt(dromo["B_x_nT"] ** 2 + dromo["B_y_nT"] ** 2 + dromo["B_z_nT"] ** 2)
    assert np.allclose(dromo["B_nT"], b, rtol=1e-12)
    # the averaged mean current magnitude bounds the signed mean (equal where I_av > 0 always)
    assert np.all(averaged["abs_I_av_A"] >= np.abs(averaged["I_av_A"]) * (1 - 1e-12))
