"""Not a timing: the before/after check of a restructuring (issue 41's "equal to the last bit").

``save FOLDER`` writes six cases (the manual's example with DROMO, the averaged and the circular
model; Cryosat and CBERS 2 averaged; a 150 Ω resistor averaged) as one ``.npz`` of history
columns and one ``.json`` summary each, and a 40-sample compliance study (the manual's example,
averaged, two drawn keys, seed 7, 2 workers) as ``cmp.json``. ``compare BEFORE AFTER`` prints
every column, summary or study that differs (the summaries' ``solar_source_file``, a path, is
left out; ``OLD=NEW`` arguments map renamed columns) and exits 1 if any does.

Run the first at the old commit (a ``git worktree``, with ``PYTHONPATH`` on its ``src``), the
second after the change: python benchmarks/same_numbers.py save /tmp/before ... compare."""

from __future__ import annotations

import json
import sys
import tempfile
import tomllib
from pathlib import Path

import numpy as np

AVERAGED = 'numerics.integrator="averaged"'
CASES = {
    "manual-dromo": ("betsma_manual", ['numerics.integrator="dromo"']),
    "manual-averaged": ("betsma_manual", [AVERAGED]),
    "manual-circular": ("betsma_manual", ['numerics.integrator="circular"']),
    "cryosat-averaged": ("cryosat", [AVERAGED]),
    "cbers2-averaged": ("tle", [AVERAGED]),
    "resistor-150": ("betsma_manual",
                     [AVERAGED, 'circuit.element="resistor"', "circuit.resistance_ohm=150.0"]),
}  # fmt: skip
IGNORED_KEYS = ("solar_source_file",)


def save(folder: Path) -> None:
    import tomli_w

    import baretether as bt
    from baretether.config import mission_to_toml
    from baretether.io.results import jsonable

    folder.mkdir(parents=True, exist_ok=True)
    for name, (example, overrides) in CASES.items():
        run = bt.deorbit(bt.example(example), overrides)
        np.savez(
            folder / f"{name}.npz", **{k: np.asarray(v) for k, v in run.result.columns.items()}
        )
        record = json.dumps(jsonable(run.summary.record), sort_keys=True, indent=1, default=str)
        (folder / f"{name}.json").write_text(record)
        print(f"{name}: {run.result.status}, {run.summary.deorbit_time_days:.6f} days", flush=True)
    data = tomllib.loads(mission_to_toml(bt.example("betsma_manual")))
    data["numerics"]["integrator"] = "averaged"
    vary = {
        "satellite.mass_kg": {"distribution": "normal", "mean": 500.0, "std": 20.0},
        "models.solar_flux_scale": {"distribution": "uniform", "min": 0.8, "max": 1.2},
    }
    data["uncertainty"] = {"seed": 7, "vary": vary}
    with tempfile.TemporaryDirectory() as project:
        study = bt.compliance(tomli_w.dumps(data), 40, project=project, workers=2)
    plain = json.loads(json.dumps({"rows": study.rows, "summary": study.summary}, default=str))
    (folder / "cmp.json").write_text(json.dumps(plain, sort_keys=True, indent=1))
    print(f"compliance: p_within_5_years {study.summary['p_within_5_years']}")


def compare(before: Path, after: Path, renamed: dict[str, str]) -> int:
    differences = 0
    for path in sorted(before.glob("*.npz")):
        old, new = np.load(path), np.load(after / path.name)
        names = {k: renamed.get(k, k) if renamed.get(k) in new.files else k for k in old.files}
        if set(names.values()) != set(new.files):
            print(f"{path.stem}: columns {sorted(set(names.values()) ^ set(new.files))}")
            differences += 1
        for k, n in names.items():
            if n in new.files and not np.array_equal(old[k], new[n], equal_nan=True):
                print(f"{path.stem}: column {k} differs")
                differences += 1
    for path in sorted(before.glob("*.json")):

        def kept(p: Path) -> list[str]:
            return [x for x in p.read_text().splitlines() if not any(k in x for k in IGNORED_KEYS)]

        if kept(path) != kept(after / path.name):
            print(f"{path.name} differs")
            differences += 1
    print(f"differences: {differences}")
    return 1 if differences else 0


if __name__ == "__main__":
    if len(sys.argv) >= 3 and sys.argv[1] == "save":
        save(Path(sys.argv[2]))
    elif len(sys.argv) >= 4 and sys.argv[1] == "compare":
        pairs = [a.split("=", 1) for a in sys.argv[4:] if "=" in a]
        sys.exit(compare(Path(sys.argv[2]), Path(sys.argv[3]), dict(pairs)))
    else:
        sys.exit(__doc__)
