"""Property test: whatever TOML document or value reaches the loader, it either loads or raises
the project's own MissionError — never anything else (hypothesis)."""

from __future__ import annotations

import contextlib
import tomllib
from datetime import UTC, date, datetime, timedelta, timezone

import tomli_w
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from baretether.config import Mission, mission_from_dict, mission_from_toml
from baretether.errors import MissionError
from baretether.examples import example_text

BASE = tomllib.loads(example_text("betsma_manual"))
SECTIONS = list(Mission.model_fields)
KEYS = sorted({k for section in BASE.values() for k in section} | {"bogus", "min", "max", "step"})

scalars = st.one_of(
    st.booleans(),
    st.integers(min_value=-(2**63), max_value=2**63 - 1),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=20),
    st.sampled_from(["nasa91", "igrf", "dromo", "circular", "custom", "table", "length", "mean"]),
    st.datetimes(
        min_value=datetime(1, 1, 2),
        max_value=datetime(9999, 12, 30),
        timezones=st.sampled_from(
            [None, UTC, timezone(timedelta(hours=-12)), timezone(timedelta(hours=14))]
        ),
    ),
    st.dates(min_value=date(1, 1, 1)),
)
values = st.recursive(
    scalars,
    lambda children: st.one_of(
        st.lists(children, max_size=4),
        st.dictionaries(st.sampled_from(KEYS), children, max_size=4),
    ),
    max_leaves=10,
)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(section=st.sampled_from([*SECTIONS, "bogus"]), key=st.sampled_from(KEYS), value=values)
def test_any_single_value_change(section: str, key: str, value: object) -> None:
    data = {k: dict(v) for k, v in BASE.items()}
    data.setdefault(section, {})
    if isinstance(data[section], dict):
        data[section][key] = value
    try:
        mission_from_dict(data)
    except MissionError as exc:
        assert str(exc)


@settings(max_examples=200, deadline=None)
@given(
    doc=st.dictionaries(
        st.sampled_from([*SECTIONS, "x"]),
        st.dictionaries(st.sampled_from(KEYS), values, max_size=6),
        max_size=8,
    )
)
def test_random_documents(doc: dict) -> None:
    try:
        text = tomli_w.dumps(doc)
    except (TypeError, ValueError):
        return  # not representable as TOML at all (e.g. a mixed list); nothing to feed
    try:
        mission_from_toml(text)
    except MissionError as exc:
        assert str(exc)


@settings(max_examples=200, deadline=None)
@given(text=st.text(max_size=200))
def test_random_text(text: str) -> None:
    with contextlib.suppress(MissionError):
        mission_from_toml(text)


@settings(max_examples=200, deadline=None)
@given(key=st.text(max_size=30), value=st.text(max_size=30))
def test_random_overrides(key: str, value: str) -> None:
    with contextlib.suppress(MissionError):
        mission_from_toml(example_text("betsma_manual"), overrides=[f"{key}={value}"])
