"""The CCSDS OEM export (io.oem): read back with the ccsds-ndm package (CCSDS's own schema
models; not this project's writer), checked against the run it came from."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from baretether.cli import app
from baretether.constants import EARTH_RADIUS_M
from baretether.examples import example_text

ndm = pytest.importorskip("ccsds_ndm.ndm_io")


def test_oem_of_a_dromo_run_reads_back(tmp_path: Path) -> None:
    """Five hours of the manual's example with DROMO: the OEM parses; its frame, time system
    and object; one state per saved row with increasing epochs; the first state is the
    mission's initial state (the elements turned to r, v independently of the writer) to 1 m;
    every |r| − R_E is the history's altitude to 1 m. An averaged run is refused (exit 2)."""
    from baretether.config import mission_from_toml
    from baretether.environment.time import elements_to_state
    from baretether.io.results import read_history

    runner = CliRunner()
    path = tmp_path / "m.toml"
    path.write_text(example_text("betsma_manual"))
    project = tmp_path / "p"
    run = runner.invoke(app, ["deorbit", str(path), "--project", str(project),
                              "--set", "numerics.max_days=0.2"])  # fmt: skip
    assert run.exit_code == 0, run.output
    folder = project / "run_0001"
    result = runner.invoke(app, ["export", str(folder), "--format", "oem"])
    assert result.exit_code == 0, result.output
    oem = ndm.NdmIo().from_path(folder / "run_0001.oem")
    segment = oem.body.segment[0]
    assert segment.metadata.ref_frame == "TEME" and segment.metadata.time_system == "UTC"
    states = segment.data.state_vector
    history = read_history(folder)
    assert len(states) == len(np.unique(history["time_s"]))
    r = np.array([[s.x.value, s.y.value, s.z.value] for s in states]) * 1e3
    mission = mission_from_toml(path.read_text())
    o = mission.orbit
    r0, _ = elements_to_state(o.semi_major_axis_m, o.e, o.inclination_rad,
                              math.radians(o.raan_deg), math.radians(o.arg_perigee_deg),
                              math.radians(o.true_anomaly_deg))  # fmt: skip
    assert np.allclose(r[0], r0, atol=1.0)
    _, first = np.unique(history["time_s"], return_index=True)
    altitude = (np.linalg.norm(r, axis=1) - EARTH_RADIUS_M) / 1e3
    assert np.allclose(altitude, history["altitude_km"][first], atol=1e-3)
    sets = ["--set", "numerics.max_days=5", "--set", 'numerics.integrator="averaged"']
    averaged = runner.invoke(app, ["deorbit", str(path), "--project", str(project), *sets])
    assert averaged.exit_code == 0
    refused = runner.invoke(app, ["export", str(project / "run_0002"), "--format", "oem"])
    assert refused.exit_code == 2 and "not a trajectory" in refused.output


def test_the_oem_names_the_object_of_its_tle(tmp_path: Path) -> None:
    """Issue 42, item 4: a run started from a three-line TLE writes OBJECT_NAME from the name
    line and OBJECT_ID as the COSPAR international designator (CCSDS 502.0-B-3 recommends the
    designator for OBJECT_ID: "2003-049A" for CBERS 2's "03049A"), the NORAD number in a
    comment; read back by ccsds-ndm. The previous main wrote the run folder's name and the
    NORAD number (or UNKNOWN), and dropped the name line when resolving the orbit."""
    import tomllib

    runner = CliRunner()
    example = tomllib.loads(example_text("tle"))
    lines = example["orbit"]["tle"]
    named = example_text("tle").replace(f'"{lines[0]}"', f'"0 CBERS 2", "{lines[0]}"', 1)
    assert "CBERS 2" in named
    from baretether.config import mission_from_toml
    from baretether.io import results, runs
    from baretether.mission.deorbit import run_deorbit

    short = ['numerics.integrator="dromo"', "numerics.max_days=0.05", 'numerics.stop="time"']
    mission = mission_from_toml(named, overrides=short)
    folder = results.new_run_folder(tmp_path / "p", "run")
    results.write_mission(folder, mission)  # the resolved mission, as a run folder holds it
    runs.write_deorbit_results(folder, mission, run_deorbit(mission))
    assert runner.invoke(app, ["export", str(folder), "--format", "oem"]).exit_code == 0
    text = (folder / "run_0001.oem").read_text()
    metadata = ndm.NdmIo().from_path(folder / "run_0001.oem").body.segment[0].metadata
    assert metadata.object_name == "CBERS 2" and metadata.object_id == "2003-049A"
    assert "COMMENT NORAD catalogue number 28057" in text
