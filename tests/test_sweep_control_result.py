"""``study sweep-r|sweep-preload|sweep-comfort`` as typed results (studies.control_sweeps):
the JSON round trip, the keys the files have always had, the comfort recommendation."""

from __future__ import annotations

import json

import pytest

from ridecomfort_mj import output
from ridecomfort_mj.errors import ParameterError
from ridecomfort_mj.studies import control_sweeps as CS

#: sweep_r.json's keys before the typed result (the command wrote them by hand)
OLD_KEYS = {
    "rows",
    "failed_runs",
    "study",
    "road",
    "observer",
    "versions",
    "parameters",
    "passenger_preset",
    "command",
}


@pytest.mark.parametrize(
    "name, values, match",
    [
        ("sweep_r", [0.0], "--R-values must be > 0"),
        ("sweep_preload", [-5.0], "--preloads-n must be > 0 N"),
        ("sweep_comfort", [-1.0], "--rhos must be >= 0"),
        ("sweep_x", [1.0], "allowed are sweep_r, sweep_preload, sweep_comfort"),
    ],
)
def test_bad_values_fail_before_the_ride(name, values, match):
    with pytest.raises(ParameterError, match=match):
        CS.run(name, values, duration=-1.0)  # the ride would fail on the duration


def test_r_sweep_result_round_trips_and_keeps_the_old_keys(tmp_path):
    """Two R on road A, 2 s, in this process: a larger R penalizes the force more (Eq.
    86-87), so its peak force and its ARC reduction are smaller."""
    r = CS.run("sweep_r", [1e-4, 1e-3], roads=["A"], duration=2.0, crossover=False)
    assert type(r) is CS.ControlSweepResult and r.json_name == "sweep_r.json"
    assert CS.ControlSweepResult.from_json(r.to_json()) == r
    written = output.write(r, tmp_path, command=["ridecomfort", "t"], staged=False, echo=None)
    assert written == ["sweep_r.json", "sweep_r.csv", "sweep_r_pareto.png"]
    d = json.loads((tmp_path / "sweep_r.json").read_text())
    assert set(d) == OLD_KEYS and d["command"] == "study sweep_r" and d["road"] == "A"
    a, b = r.rows
    assert b["peak_force_n"]["hip"] < a["peak_force_n"]["hip"]
    assert 0 < b["arc_reduction_pct"] < a["arc_reduction_pct"]
    lines = r.summary().splitlines()
    assert len(lines) == 2 and lines[0].startswith("road ISO 8608 class A")
    assert "R   1e-04: ARC" in lines[0] and "R   1e-03: ARC" in lines[1]


def test_comfort_result_recommends_by_the_rule():
    """The recommendation is recommend()'s rule applied to the rows (written under the
    old keys recommended / recommendation_rule)."""
    rows = [
        {"rho": 0.0, "arc_reduction_pct": 30.0, "comfort_change_pct": {"iso_a_w_z": 5.0}},
    ]
    r = CS.ComfortSweepResult(
        rows=rows,
        failed_runs=[],
        study=None,
        road="B",
        observer="spec",
        versions={},
        parameters={},
        passenger_preset=None,
        command="study sweep_comfort",
    )
    assert r.recommended is None and "iso_a_w_z" in r.recommendation_rule
    assert set(r.to_dict()) == OLD_KEYS | {"recommended", "recommendation_rule"}
    assert CS.ComfortSweepResult.from_json(r.to_json()) == r
    assert r.json_name == "sweep_comfort.json"
