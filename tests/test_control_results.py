"""The active-seat studies' typed results (studies/control_results.py): JSON round trip,
the files' established keys, the figures and the report, the console text."""

from __future__ import annotations

import dataclasses
import json
from typing import Any, ClassVar

import numpy as np
import pytest

from ridecomfort_mj import output
from ridecomfort_mj.results import Result, side, value
from ridecomfort_mj.studies import control_results as C

#: control.json's keys of `study control --duration 2 --no-effort-budget` on main before
#: the study moved out of cli/ (issue 20), less the delay-crossover and bump keys (the
#: short run below skips both) and `parameter_files` (the command adds it).
CONTROL_KEYS = {
    "R_per_N2", "absorbed_power_w_active", "absorbed_power_w_passive", "actuators",
    "arc_active", "arc_early_window_s", "arc_passive", "arc_reduction_by_direction",
    "arc_reduction_full_state_pct", "arc_reduction_other_observer_pct", "arc_reduction_pct",
    "arc_reduction_pct_5s", "arc_terms_active", "arc_terms_passive", "backrest_pads",
    "bs6841_vdv_active", "bs6841_vdv_passive", "cg_heave_acc_peak_m_s2", "comfort_change_pct",
    "comfort_units", "comfort_weights", "command", "design", "design_kind", "design_time_s",
    "detectable", "duration_s", "effort_budget", "head_a_w_z_active", "head_a_w_z_passive",
    "iso_a_v_active", "iso_a_v_passive", "iso_a_w_x_active", "iso_a_w_x_passive",
    "iso_a_w_z_active", "iso_a_w_z_passive", "iso_vdv_z_active", "iso_vdv_z_passive",
    "kalman_slowest_pole", "linearize_time_s", "lqr_slowest_pole", "mean_power_w", "noise",
    "observer", "observer_convergence_10pct_s", "observer_convergence_s",
    "observer_convergence_threshold", "observer_is_extension", "open_loop_slowest_pole",
    "other_observer", "parameters", "passenger_parameters", "passenger_preset",
    "passenger_q0", "peak_force_n", "peak_power_w", "real_time_factor_active",
    "real_time_factor_passive", "return_difference_min", "return_difference_min_at_hz",
    "return_difference_min_lqr", "rms_force_n", "rms_power_w", "road", "seat",
    "seat_contacts", "speed_m_s", "stabilizable", "tyre_contact_lost",
    "tyre_min_normal_force_n", "vdi2057_k_active", "vdi2057_k_passive", "versions",
}  # fmt: skip

FIGURES = {
    "fig40_linear_vs_nonlinear.png",
    "fig41_observer.png",
    "fig42_arc.png",
    "fig43_arc_terms.png",
    "fig44_directions.png",
    "fig45_arc_deflections.png",
    "fig46_non_arc_deflections.png",
    "fig47_power_force.png",
    "fig49_car.png",
}


@dataclasses.dataclass(frozen=True, eq=False)
class _Toy(Result):
    json_name: ClassVar[str] = "toy.json"
    rest: ClassVar[str | None] = "other"
    arc: float = value(unit="s", key="arc_s")
    other: dict[str, Any] = dataclasses.field(default_factory=dict)
    runs: Any = side("the runs")


def test_flat_result_keeps_untyped_keys_and_skips_side_fields():
    r = _Toy(arc=0.5, other={"nested": {"a": [1, None]}, "flag": True}, runs=object())
    d = r.to_dict()
    assert d == {"arc_s": 0.5, "nested": {"a": [1, None]}, "flag": True}  # no runs
    back = _Toy.from_json(r.to_json())
    assert back == r and back.runs is None and back.arc == 0.5
    assert back.other == {"nested": {"a": [1, None]}, "flag": True}
    assert _Toy(arc=0.5) != _Toy(arc=0.25)
    with pytest.raises(C.ParameterError, match=r"missing keys \['arc_s'\]"):
        _Toy.from_dict({"flag": True})


@pytest.fixture(scope="module")
def short_control():
    return C.control("A", 1.5, crossover_delay=False, check_bump=False)


def test_control_result_round_trip_keys_and_files(short_control, tmp_path):
    r = short_control
    assert C.ControlResult.from_json(r.to_json()) == r
    d = r.to_dict()
    assert set(d) == CONTROL_KEYS | {"parameter_files"}
    # typed numbers are the file's numbers, with their units
    assert d["arc_reduction_pct"] == r.arc_reduction
    assert r.arc_reduction == pytest.approx(100 * (r.arc_passive - r.arc_active) / r.arc_passive)
    assert C.ControlResult.field_units()["arc_passive"] == "s"
    assert C.ControlResult.field_units()["peak_force"] == "N"
    written = output.write(r, tmp_path / "o", command=["test"], staged=False, echo=None)
    assert written[0] == "control.json"
    files = set(written)
    assert {"linearization.json", "frequency_response.json", "report.html"} <= files
    assert FIGURES <= files
    back = C.ControlResult.from_json((tmp_path / "o" / "control.json").read_text())
    assert back == r and back.plot(tmp_path) == [] and back.runs is None
    lin = json.loads((tmp_path / "o" / "linearization.json").read_text())
    assert set(lin["terms"]) == {"L5S1_axial", "L5S1_shear", "L5S1_rotary"} | {
        "L4L5_axial",
        "L4L5_shear",
        "L4L5_rotary",
    }
    # the HTML report shows control.json's ARC
    html = (tmp_path / "o" / "report.html").read_text()
    assert f"{r.arc_passive:.4g}" in html and f"{r.arc_active:.4g}" in html


def test_control_summary_states_the_trade_off_and_the_forces(short_control):
    text = short_control.summary()
    first = text.splitlines()[0]
    assert first.startswith("Trade-off: ARC") and f"{short_control.arc_active:.4g}" in first
    for lab in ("hip", "lumbar", "thorax"):
        assert f"peak force {short_control.peak_force[lab]:8.2f} N" in text
    assert "observer spec: convergence" in text and "delay of" not in text  # no crossover


def test_running_energies_sum_to_the_running_arc(short_control):
    # Figs. 43-44 plot the six weighted energies; their sum is Fig. 42's running ARC
    from ridecomfort_mj.metrics import arc as A

    run = short_control.runs["active"]
    e = A.running_energies(run.t, run.signals, run.q0)
    _, arc = run.arc_running()
    np.testing.assert_allclose(sum(e.values()), arc, rtol=1e-12)
    assert arc[-1] == pytest.approx(short_control.arc_active, rel=1e-12)
