"""The README's snippets run, and the numbers it quotes are the runs' (issue 30, item 5).

Source: the README itself. Every ``sh`` block's commands run in order in one fresh folder (with
the repository's ``examples/`` beside them, as in a clone), each through bash with the
installed ``baretether`` first on the PATH, then the ``python`` block as one script; a command
must exit 0. The README's own comments say what a snippet test changes:
``<!-- snippet-test: small "A" "B" -->`` runs B for A (a 200-sample study as 3 samples) and
``<!-- snippet-test: skip "PREFIX" (why) -->`` leaves out the commands (or Python lines) that
start with PREFIX (a server, an install, a file only the user has). Then the numbers the prose
quotes are compared with the runs' summaries to the digits printed.

Also: every repository path the README, the docs and the package's docstrings cite exists.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()
DIRECTIVE = re.compile(r"<!-- snippet-test: (small|skip) (.*?) -->")
QUOTED = re.compile(r'"((?:[^"\\]|\\.)*)"')


def directives() -> tuple[list[tuple[str, str]], list[str]]:
    """(the replacements, the skipped prefixes) the README declares."""
    small, skip = [], []
    for kind, rest in DIRECTIVE.findall(README):
        strings = [q.replace('\\"', '"') for q in QUOTED.findall(rest)]
        if kind == "small":
            assert len(strings) == 2, rest
            small.append((strings[0], strings[1]))
        else:
            skip.append(strings[0])
    return small, skip


def blocks(language: str) -> list[str]:
    return re.findall(rf"^```{language}\n(.*?)^```", README, flags=re.S | re.M)


def shell_commands(block: str) -> list[str]:
    """The block's commands: continuation lines joined, a here-document kept with its command,
    a trailing comment left out."""
    commands: list[str] = []
    lines = block.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i]
        i += 1
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        while line.endswith("\\"):
            line = line[:-1] + " " + lines[i].strip()
            i += 1
        heredoc = re.search(r"<<'?(\w+)'?", line)
        if heredoc:
            body = []
            while lines[i] != heredoc.group(1):
                body.append(lines[i])
                i += 1
            i += 1
            line = "\n".join([line, *body, heredoc.group(1)])
        else:
            line = re.sub(r"\s+#\s.*$", "", line)
        commands.append(line)
    return commands


def shrunk(text: str, small: list[tuple[str, str]]) -> str:
    for old, new in small:
        text = text.replace(old, new)
    return text


@pytest.fixture(scope="module")
def readme_runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, str]:
    """Run every snippet; returns each command's output (stdout and stderr), the Python
    block's under "python"."""
    small, skip = directives()
    folder = tmp_path_factory.mktemp("readme")
    (folder / "examples").symlink_to(ROOT / "examples")
    env = dict(os.environ, PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}")
    env["COLUMNS"] = "100"
    outputs: dict[str, str] = {}
    for block in blocks("sh"):
        for command in shell_commands(block):
            if any(command.startswith(prefix) for prefix in skip):
                continue
            command = shrunk(command, small)
            start = time.perf_counter()
            done = subprocess.run(
                ["bash", "-c", command], cwd=folder, env=env, capture_output=True, text=True
            )
            assert done.returncode == 0, f"{command}\n{done.stdout}\n{done.stderr}"
            outputs[command] = done.stdout + done.stderr
            print(f"{time.perf_counter() - start:6.1f} s  {command.splitlines()[0]}")
    (python,) = blocks("python")
    script = "\n".join(
        line for line in shrunk(python, small).splitlines()
        if not any(line.startswith(prefix) for prefix in skip)
    )  # fmt: skip
    done = subprocess.run(
        [sys.executable, "-c", script], cwd=folder, env=env, capture_output=True, text=True
    )
    assert done.returncode == 0, f"the README's Python block\n{done.stdout}\n{done.stderr}"
    outputs["python"] = done.stdout + done.stderr
    outputs["folder"] = str(folder)
    return outputs


def summary_of(outputs: dict[str, str], command: str) -> dict:
    """The summary.json of the run folder a command printed."""
    match = re.search(r"run folder: (\S+)", outputs[command])
    assert match, outputs[command]
    return json.loads((Path(outputs["folder"]) / match.group(1) / "summary.json").read_text())


def printed(value: float, text: str) -> str:
    """``value`` with as many decimals as ``text`` shows."""
    decimals = len(text.partition(".")[2])
    return f"{value:.{decimals}f}"


@pytest.mark.slow
def test_every_snippet_runs(readme_runs: dict[str, str]) -> None:
    small, skip = directives()
    assert small and skip  # the README's directives were read
    commands = [c for b in blocks("sh") for c in shell_commands(b)]
    ran = [c for c in commands if not any(c.startswith(p) for p in skip)]
    assert len(ran) >= 30 and len(readme_runs) == len(set(map(lambda c: shrunk(c, small), ran))) + 2
    assert "python" in readme_runs


@pytest.mark.slow
def test_the_quick_starts_numbers(readme_runs: dict[str, str]) -> None:
    """The README: "It ends with the key numbers: 161 days to 350 km (...) and 175 days to
    re-entry at 120 km (...), a 2.5 % cut probability, 1.6 A and 364 V" (the manual's example,
    as `baretether example` writes it, run by `baretether deorbit mission.toml`)."""
    quoted = re.search(
        r"key numbers: (\d+) days to (\d+) km \(.*?\) and (\d+) days to\s+re-entry at (\d+) km"
        r" \(.*?\), a\s+([\d.]+) % cut probability, ([\d.]+) A and (\d+) V at most",
        README,
        re.S,
    )
    assert quoted
    days, km, reentry_days, reentry_km, cut, amps, volts = quoted.groups()
    s = summary_of(readme_runs, "baretether deorbit mission.toml")
    assert printed(s["deorbit_time_days"], days) == days
    assert printed(s["target_perigee_altitude_km"], km) == km
    assert printed(s["reentry_time_days"], reentry_days) == reentry_days
    assert printed(s["reentry_altitude_km"], reentry_km) == reentry_km
    assert printed(100 * s["cut_probability"], cut) == cut
    assert printed(s["max_current_A"], amps) == amps
    assert printed(s["max_voltage_V"], volts) == volts


@pytest.mark.slow
def test_the_tle_examples_numbers(readme_runs: dict[str, str]) -> None:
    """The README: "baretether deorbit cbers2.toml   # 306 days to 300 km: 5-year rule met,
    25-year rule met"."""
    quoted = re.search(r"deorbit cbers2.toml\s+# (\d+) days to (\d+) km: 5-year rule (\w+), "
                       r"25-year rule (\w+)", README)  # fmt: skip
    assert quoted
    days, km, rule5, rule25 = quoted.groups()
    s = summary_of(readme_runs, "baretether deorbit cbers2.toml")
    assert printed(s["deorbit_time_days"], days) == days
    assert printed(s["target_perigee_altitude_km"], km) == km
    assert (rule5, rule25) == ("met", "met")
    assert s["lifetime"]["meets_5_year_rule"] and s["lifetime"]["meets_25_year_rule"]


@pytest.mark.slow
def test_the_rigid_tethers_numbers(readme_runs: dict[str, str]) -> None:
    """The README: "The first tumbles at day 10 ...; the second ... stays within 45°"."""
    quoted = re.search(r"The first tumbles at day (\d+).*?stays within (\d+)°", README, re.S)
    assert quoted
    day, bound = quoted.groups()
    rigid = [c for c in readme_runs if "models.attitude=" in c]
    free, switched = (summary_of(readme_runs, c)["attitude"] for c in rigid)
    assert free["tumbled"] and printed(free["tumble_time_days"], day) == day
    assert not switched["tumbled"]
    assert max(switched["max_inplane_deg"], switched["max_outofplane_deg"]) < float(bound)


CITED = re.compile(
    r"(?<![\w./-])((?:docs|tests|examples|benchmarks|src|\.ci)/[\w./-]*\w)(?![\w./*<{-])"
)
"""A repository path: a top-level folder of the repository, then the rest of the path (not a
pattern: none followed by ``*``, ``<`` or ``{``)."""


def test_cited_files_exist() -> None:
    """The README, the docs and the package's and tests' sources cite only files the
    repository holds (issue 30, item 5)."""
    texts = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]
    texts += sorted((ROOT / "src").rglob("*.py")) + sorted((ROOT / "tests").rglob("*.py"))
    texts += sorted((ROOT / "benchmarks").rglob("*.py")) + sorted((ROOT / "docs").rglob("*.py"))
    missing = set()
    for path in texts:
        for cited in CITED.findall(path.read_text()):
            cited = cited.rstrip(".")
            if not (ROOT / cited).exists():
                missing.add(f"{path.relative_to(ROOT)}: {cited}")
    assert sorted(missing) == []


def test_cited_physics_notes_sections_exist() -> None:
    """Every "physics-notes §N" the sources and docs cite is a section of docs/physics-notes.md."""
    notes = (ROOT / "docs" / "physics-notes.md").read_text()
    sections = set(re.findall(r"^## (\d+)\.", notes, flags=re.M))
    texts = [*sorted((ROOT / "src").rglob("*.py")), *sorted((ROOT / "docs").rglob("*.md"))]
    cited = {n for path in texts for n in re.findall(r"physics-notes §(\d+)", path.read_text())}
    assert cited and cited <= sections
