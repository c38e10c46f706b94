"""The typed-result base: JSON round trips under the files' keys, units, refusals."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field

import numpy as np
import pytest

from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.results import Result, side, value


@dataclass(frozen=True, eq=False)
class Inner(Result):
    rms: float = value(unit="m/s^2", key="rms_mps2")
    label: str = value(default="seat")


@dataclass(frozen=True, eq=False)
class Outer(Result):
    t: np.ndarray = value(unit="s")
    inner: Inner = value()
    by_road: dict[str, Inner] = value()
    pair: tuple[float, float] = value(unit="Hz")
    many: tuple[int, ...] = value(unit="1")
    maybe: float | None = value(unit="J", default=None)
    extra: list[str] = field(default_factory=list, metadata={"unit": ""})


def sample() -> Outer:
    return Outer(
        t=np.linspace(0.0, 1.0, 5),
        inner=Inner(rms=0.25),
        by_road={"A": Inner(0.1, "head"), "B": Inner(math.nan)},
        pair=(0.5, 80.0),
        many=(1, 2, 3),
        extra=["x"],
    )


def test_round_trip_restores_types_and_values():
    r = sample()
    back = Outer.from_json(r.to_json())
    assert back == r
    assert isinstance(back.t, np.ndarray) and back.t.dtype == float
    assert isinstance(back.inner, Inner) and isinstance(back.by_road["A"], Inner)
    assert isinstance(back.pair, tuple) and isinstance(back.many, tuple)
    assert math.isnan(back.by_road["B"].rms)


def test_written_under_the_files_keys():
    d = json.loads(sample().to_json())
    assert d["inner"] == {"rms_mps2": 0.25, "label": "seat"}
    assert d["t"] == [0.0, 0.25, 0.5, 0.75, 1.0]


def test_a_changed_value_is_not_equal():
    r = sample()
    d = r.to_dict()
    d["t"][2] = 0.51
    assert Outer.from_dict(d) != r


def test_unknown_and_missing_keys_are_refused_by_name():
    d = sample().to_dict()
    d["arc_J"] = 1.0
    with pytest.raises(ParameterError, match=r"unknown keys \['arc_J'\]"):
        Outer.from_dict(d)
    with pytest.raises(ParameterError, match="missing keys"):
        Inner.from_dict({"label": "x"})


def test_units_listed_by_field():
    assert Outer.field_units()["pair"] == "Hz"
    assert Inner.field_units() == {"rms": "m/s^2", "label": ""}


@dataclass(frozen=True, eq=False)
class Flat(Result):
    rest = "other"
    speed: float = value(unit="m/s", key="speed_m_s")
    note: str | None = value(default=None, omit_none=True)
    other: dict = field(default_factory=dict)
    runs: object = side("the runs, for the figures")


def test_rest_side_and_omit_none():
    r = Flat.from_json('{"speed_m_s": 25.0, "seat": "rr"}')
    assert (r.speed, r.other, r.note, r.runs) == (25.0, {"seat": "rr"}, None, None)
    assert r.to_dict() == {"speed_m_s": 25.0, "seat": "rr"}  # note left out, runs not written
    with_runs = Flat(25.0, other={"seat": "rr"}, runs=object())
    assert with_runs == r  # a side field is not compared
    assert Flat(25.0, note="x").to_dict() == {"speed_m_s": 25.0, "note": "x"}
    assert Flat(25.0, other={"seat": "fl"}) != r
    with pytest.raises(ParameterError, match="missing keys"):
        Flat.from_dict({"seat": "rr"})
