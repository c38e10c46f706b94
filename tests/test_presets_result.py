"""``study presets`` as a typed result: the passengers it selects and its JSON round trip."""

from __future__ import annotations

import json

import pytest

from ridecomfort_mj import output
from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.studies import presets as S


def test_passengers_presets_then_lumbar_preloads():
    got = S.passengers(["initial_settle", " "], ["60", ""])
    assert got[0] == "initial_settle"
    assert got[1].seat.backrest_lumbar_preload == 60.0  # the settled default, moved pad
    with pytest.raises(ParameterError, match="unknown passenger preset 'nope'"):
        S.passengers(["nope"])
    with pytest.raises(ParameterError, match="'x' is not a number of newtons"):
        S.passengers([], ["x"])
    with pytest.raises(ParameterError, match="select no passenger"):
        S.passengers([], [])
    with pytest.raises(ParameterError, match="--duration must be > 0 s"):
        S.run(["initial_settle"], duration=0.0)


def test_presets_result_round_trips_and_keeps_its_keys(tmp_path):
    """A short run (0.5 s per road): the result reads back equal, presets.json keeps the
    keys it had (rows, versions, command) and the pad's static force is its 40 N preset."""
    r = S.run(["initial_settle_lumbar_40N"], duration=0.5)
    assert S.PresetsResult.from_json(r.to_json()) == r
    written = output.write(r, tmp_path / "p", command=["ridecomfort", "test"], echo=None)
    assert written == ["presets.json", "presets.md"]
    d = json.loads((tmp_path / "p" / "presets.json").read_text())
    assert set(d) == {"rows", "versions", "command"}
    (row,) = d["rows"]
    assert row["equilibrium"]["backrest_pads"]["lumbar"]["static_force_N"] == pytest.approx(40.0)
    assert r.summary() == (tmp_path / "p" / "presets.md").read_text()
