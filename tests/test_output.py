"""The one writer: a typed result's JSON, figures, files and summary, written whole."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

import pytest

from ridecomfort_mj import output
from ridecomfort_mj.io import resultdir
from ridecomfort_mj.results import Result, value


@dataclass(frozen=True, eq=False)
class Ride(Result):
    json_name: ClassVar[str] = "ride.json"
    arc: float = value(unit="J", key="arc_J")
    fail_plot: bool = value(default=False)

    def plot(self, folder: Path) -> list[Path]:
        if self.fail_plot:
            raise RuntimeError("figure failed")
        p = folder / "ride.png"
        p.write_bytes(b"\x89PNG")
        return [p]

    def summary(self) -> str:
        return f"ARC {self.arc:.2f} J"


def test_writes_json_figures_and_summary(tmp_path, capsys):
    out = tmp_path / "r"
    names = output.write(Ride(0.5), out, command=["ridecomfort", "x"])
    assert names == ["ride.json", "ride.png"]
    assert Ride.from_json((out / "ride.json").read_text()) == Ride(0.5)
    assert json.loads((out / "ride.json").read_text())["arc_J"] == 0.5
    assert set(resultdir.verify(out)["files"]) == {"ride.json", "ride.png"}
    assert capsys.readouterr().out.strip() == "ARC 0.50 J"
    assert output.write(Ride(0.7), out, command=["x"], plots=False) == ["ride.json"]
    assert not (out / "ride.png").exists()  # the folder is replaced whole


def test_a_failure_leaves_the_old_result_whole(tmp_path, capsys):
    out = tmp_path / "r"
    output.write(Ride(0.5), out, command=["x"])
    with pytest.raises(RuntimeError, match="figure failed"):
        output.write(Ride(0.9, fail_plot=True), out, command=["x"])
    assert Ride.from_json((out / "ride.json").read_text()).arc == 0.5
    assert not [p for p in tmp_path.iterdir() if "staging" in p.name]  # no litter
