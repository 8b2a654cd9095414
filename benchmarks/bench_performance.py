"""Start-up and DROMO speed on TEMPEST's case and the manual's example (issue 19), in one run.

Run: python benchmarks/bench_performance.py [--accuracy] [--averaged]. Prints; asserts nothing.
(``--accuracy`` or ``--averaged`` alone runs only that part.)
Caches are warm (run a deorbit once first, or this script's first whole-process run warms them).
Times are the best of ``REPEATS`` (the machine is shared: the median is printed too).

- whole process: ``baretether --help``, ``validate`` and ``deorbit`` as a user runs them;
- import: ``import baretether.mission.deorbit`` in a fresh interpreter;
- first call: the first ``run_deorbit`` in a process minus the second (loading the compiled
  kernels and the cached tables);
- in-process: ms per simulated day of the second ``run_deorbit``;
- force evaluations per second along the case's orbit, and what each part of one costs;
- ``--accuracy``: deorbit time and N_c against a tight reference (RK4, Δσ = 0.0125) for fixed
  steps and adaptive tolerances, with the cost of each (error per cost);
- ``--averaged``: the averaged model (issue 15): the cases of mission.comparison warm, a
  one-year eccentric case, the 25-year circular case of issue 14 and CBERS 2's natural decay
  over 25 years. ``--averaged`` alone skips the rest.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from baretether.environment.magnetic import synthesis_workspace
from baretether.studies.comparison import CASES as COMPARISON_CASES
from baretether.studies.comparison import TEMPEST as TEMPEST_CASE

ROOT = Path(__file__).resolve().parent.parent
MANUAL = ROOT / "examples" / "betsma_manual.toml"
TEMPEST = list(TEMPEST_CASE)  # issue 19's case (baretether.studies.comparison)
CASES = {"TEMPEST case": TEMPEST, "manual example": []}
REPEATS = 5
TEMPEST_S_PER_DAY = 0.316  # issue 19: TEMPEST -O2 on this machine kind, wall time per day


def _cli() -> list[str]:
    """The console script a user runs (``python -m baretether.cli`` if it is not installed)."""
    script = Path(sys.executable).parent / "baretether"
    return [str(script)] if script.exists() else [sys.executable, "-m", "baretether.cli"]


def _sets(overrides: list[str]) -> list[str]:
    return [a for o in overrides for a in ("--set", o)]


def _timed(cmd: list[str], repeats: int = REPEATS) -> tuple[float, float]:
    """(best, median) wall time [s] of a command."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True, cwd=ROOT)
        times.append(time.perf_counter() - t0)
    return min(times), statistics.median(times)


IN_PROCESS = """
import sys, time
t0 = time.perf_counter()
from baretether.config import mission_from_toml
from baretether.mission.deorbit import run_deorbit
t_import = time.perf_counter() - t0
from pathlib import Path
mission = mission_from_toml(Path(sys.argv[1]).read_text(), overrides=sys.argv[2:])
t0 = time.perf_counter(); first = run_deorbit(mission); t_first = time.perf_counter() - t0
t0 = time.perf_counter(); second = run_deorbit(mission); t_second = time.perf_counter() - t0
print(t_import, t_first, t_second, second.deorbit_time_days)
"""


def whole_process(project: Path) -> dict[str, float]:
    print("whole process (warm caches), best / median of", REPEATS)
    days = {}
    for label, cmd in (
        ("baretether --help", [*_cli(), "--help"]),
        ("baretether validate", [*_cli(), "validate", str(MANUAL)]),
    ):
        best, median = _timed(cmd)
        print(f"  {label:36s} {best:6.2f} s / {median:6.2f} s")
    for label, overrides in CASES.items():
        cmd = [*_cli(), "deorbit", str(MANUAL), *_sets(overrides), "--project", str(project)]
        subprocess.run(cmd, check=True, capture_output=True, cwd=ROOT)  # warm the caches
        best, median = _timed(cmd, repeats=REPEATS if overrides else 2)
        days[label] = best
        print(f"  {'deorbit, ' + label:36s} {best:6.2f} s / {median:6.2f} s")
    return days


def in_process() -> dict[str, float]:
    print("in-process (a fresh interpreter per case)")
    out = {}
    for label, overrides in CASES.items():
        text = subprocess.run(
            [sys.executable, "-c", IN_PROCESS, str(MANUAL), *overrides],
            check=True,
            capture_output=True,
            text=True,
            cwd=ROOT,
        ).stdout.split()
        t_import, t_first, t_second, days = map(float, text[-4:])
        out[label] = days
        print(
            f"  {label}: import {t_import:.2f} s, first call {t_first - t_second:+.2f} s "
            f"over the second, second {t_second:.2f} s for {days:.1f} days = "
            f"{1e3 * t_second / days:.1f} ms/simulated day"
        )
    return out


def force_evaluations() -> None:
    import numpy as np
    from numba import njit

    from baretether.config import mission_from_toml
    from baretether.environment.atmosphere import air_density
    from baretether.environment.ionosphere import electron_density
    from baretether.environment.magnetic import igrf_point
    from baretether.mission import diagnostics as dg
    from baretether.mission import dromo as dr
    from baretether.mission import dromo_state as ds
    from baretether.mission import perturbations as pt
    from baretether.mission.context import MissionContext
    from baretether.physics.current import tether_current_kernel

    mission = mission_from_toml(MANUAL.read_text(), overrides=TEMPEST)
    ctx = MissionContext.build(mission, window_days=40.0)
    sigma, y, L_c, V_c = ds.state_to_dromo(*ctx.initial_state())
    hist = np.zeros((20002, ds.N_HIST))
    stop = dr.StopRules(False, ctx.stop_radius_m, ctx.stop_rising, 1e30, ctx.window_end, 1.0, 1.0)
    control = dr.StepControl(0.0, 20000, 1, True)
    units = dr.DromoUnits(L_c, V_c, ctx.t0)
    n = dr.propagate(
        sigma, y, 0.1, 0, control, units, ctx.params, ctx.env, stop, hist, ds.new_watch()
    )[4]
    ts = np.ascontiguousarray(hist[:n, ds.HIST_T])
    rs = np.ascontiguousarray(hist[:n, ds.HIST_R : ds.HIST_R + 3])
    vs = np.ascontiguousarray(hist[:n, ds.HIST_V : ds.HIST_V + 3])
    acc, diag = np.empty((n, 3)), np.empty((n, dg.N_DIAG))
    pt.evaluate_batch(ts, rs, vs, ctx.params, ctx.env, acc, diag)
    em, ne = diag[:, dg.DIAG.E_m_V_m].copy(), diag[:, dg.DIAG.n_e_m3].copy()
    lat, lon = np.radians(diag[:, dg.DIAG.latitude_deg]), np.radians(diag[:, dg.DIAG.longitude_deg])
    alt = diag[:, dg.DIAG.altitude_km] * 1e3

    @njit
    def field(env, ts, rs, nmax):
        work, total = synthesis_workspace(), 0.0
        for k in range(ts.size):  # the Earth-fixed position is close enough for timing
            total += igrf_point(rs[k, 0], rs[k, 1], rs[k, 2], ts[k], env.mag_epochs,
                                env.mag_g, env.mag_h, nmax, work)[0]  # fmt: skip
        return total

    @njit
    def plasma(env, ts, lat, lon, alt):
        return sum(
            [electron_density(env.ion, ts[k], lat[k], lon[k], alt[k]) for k in range(ts.size)]
        )

    @njit
    def air(env, ts, lat, lon, alt):
        return sum([air_density(env.atm, ts[k], lat[k], lon[k], alt[k]) for k in range(ts.size)])

    @njit
    def current(env, em, ne):
        total = 0.0
        for k in range(em.size):
            total += tether_current_kernel(em[k], ne[k], 3e-5, env.circuit, env.current_tables,
                                           1.0, 0.0).current_A  # fmt: skip
        return total

    parts = {
        "whole evaluation": lambda: pt.evaluate_batch(ts, rs, vs, ctx.params, ctx.env, acc, diag),
        "IGRF-14, degree 13": lambda: field(ctx.env, ts, rs, ctx.params.igrf_degree),
        "n_e (PyIRI grid)": lambda: plasma(ctx.env, ts, lat, lon, alt),
        "ρ (MSIS tables)": lambda: air(ctx.env, ts, lat, lon, alt),
        "current (OML, 1 HC)": lambda: current(ctx.env, em, ne),
    }
    print(f"force evaluation along the TEMPEST case's orbit ({n} states), best of {REPEATS}")
    for label, call in parts.items():
        call()
        best = min(_seconds(call) for _ in range(REPEATS))
        extra = f"  ({n / best:.3g} evaluations/s)" if label == "whole evaluation" else ""
        print(f"  {label:22s} {1e9 * best / n:6.0f} ns{extra}")


def _seconds(call) -> float:
    t0 = time.perf_counter()
    call()
    return time.perf_counter() - t0


ACCURACY_CASES = {
    "TEMPEST's case": COMPARISON_CASES["60°, TEMPEST's case (drag and J2)"],
    "manual example": COMPARISON_CASES["manual example (e = 0.005, 71°)"],
    "e = 0.04, 1000 km apogee": COMPARISON_CASES["manual example, e = 0.04, 1000 km apogee"],
    "retrograde, drag and J2, to 300 km": COMPARISON_CASES["retrograde 98°, 700 km, drag and J2"],
    "hollow cathode in sunlight only": ("betsma_manual", ("circuit.emitter_sunlight_only=true",)),
}
"""The cases of the error-per-cost table: issue 19's, the manual's, an eccentric orbit, a
decay ending deep in the atmosphere, and an emitter switching at every shadow crossing."""


def accuracy_per_cost(cases: list[str] | None = None) -> None:
    """Deorbit time and N_c against RK4 at Δσ = 0.0125, for fixed steps and tolerances."""
    from baretether.config import mission_from_toml
    from baretether.examples import example_text
    from baretether.mission.deorbit import run_deorbit

    for label in cases or list(ACCURACY_CASES):
        example, overrides = ACCURACY_CASES[label]
        print(f"accuracy per cost, {label} (reference: RK4, Δσ = 0.0125)")

        def run(extra: list[str], example=example, overrides=overrides):
            mission = mission_from_toml(example_text(example), overrides=[*overrides, *extra])
            t0 = time.perf_counter()
            result = run_deorbit(mission)
            return result.deorbit_time_days, result.cut_probability, time.perf_counter() - t0

        run(["numerics.step=0.4"])  # compile and load once
        ref_days, ref_nc, _ = run(["numerics.step=0.0125"])
        settings = [f"numerics.step={h}" for h in (0.4, 0.3, 0.2, 0.1)]
        settings += [f"numerics.tolerance={t}" for t in (1e-7, 1e-8)]
        for setting in settings:
            days, nc, seconds = run([setting])
            print(
                f"  {setting:26s} t_d error {abs(days - ref_days) / ref_days:8.1e}  "
                f"N_c error {abs(nc - ref_nc) / ref_nc:8.1e}  {1e3 * seconds / days:6.1f} ms/day"
                f"  ({ref_days:.2f} days)"
            )


def averaged_timings() -> None:
    """Warm in-process wall times of the averaged model (each case run twice, the second
    timed)."""
    from baretether.config import mission_from_toml
    from baretether.examples import example_text
    from baretether.mission.deorbit import run_deorbit, run_natural
    from baretether.studies.comparison import CASES as COMPARISON
    from baretether.studies.comparison import LONG_MISSION, case_mission

    def timed(call) -> tuple[float, object]:
        call()
        t0 = time.perf_counter()
        result = call()
        return time.perf_counter() - t0, result

    print("averaged model, warm, in-process")
    for name in COMPARISON:
        mission = case_mission(name, "averaged")
        seconds, result = timed(lambda m=mission: run_deorbit(m))
        print(f"  {name:45s} {seconds:6.2f} s for {result.deorbit_time_days:7.1f} days")
    eccentric = mission_from_toml(
        MANUAL.read_text(),
        overrides=[
            'numerics.integrator="averaged"',
            "orbit.apogee_altitude_km=1200.0",
            "orbit.eccentricity=0.05",
            "satellite.mass_kg=5000.0",
            "models.drag=true",
            "models.j2=true",
            'numerics.stop="time"',
            "numerics.max_days=365.25",
        ],
    )
    seconds, result = timed(lambda: run_deorbit(eccentric))
    print(f"  one year, e = 0.05, 1200 km apogee, 5000 kg: {seconds:.2f} s ({result.status})")
    long_case = mission_from_toml(MANUAL.read_text(), overrides=list(LONG_MISSION))
    seconds, result = timed(lambda: run_deorbit(long_case))
    days = result.deorbit_time_days
    print(f"  25-year circular case (issue 14): {seconds:.2f} s, {days:.0f} days")
    cbers = mission_from_toml(example_text("tle"))
    seconds, result = timed(lambda: run_natural(cbers))
    print(f"  CBERS 2 natural decay: {seconds:.2f} s for {result.deorbit_time_days:.0f} days")


def main() -> None:
    import platform

    if sys.argv[1:] == ["--averaged"]:
        averaged_timings()
        return
    if sys.argv[1:] == ["--accuracy"]:
        accuracy_per_cost()
        return

    print(f"{platform.node()} · {platform.processor() or platform.machine()} · "
          f"Python {platform.python_version()} · {time.strftime('%Y-%m-%d %H:%M')}")  # fmt: skip
    with tempfile.TemporaryDirectory() as folder:
        wall = whole_process(Path(folder))
    days = in_process()
    for label, seconds in wall.items():
        per_day = seconds / days[label]
        print(
            f"  {label}: whole process {1e3 * per_day:.1f} ms/simulated day = "
            f"{TEMPEST_S_PER_DAY / per_day:.1f}× TEMPEST's {TEMPEST_S_PER_DAY} s/day"
        )
    force_evaluations()
    if "--accuracy" in sys.argv:
        accuracy_per_cost()
    if "--averaged" in sys.argv:
        averaged_timings()


if __name__ == "__main__":
    main()
