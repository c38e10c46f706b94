"""The options of evaluate, metrics, sweep and study presets/standards/weights come from the
settings of the library's configurations (issue 20): their flags are the ones users have
(old spellings hidden), the defaults of the command line are the library's defaults, and
what an option says reaches the configuration."""

from __future__ import annotations

import argparse

import pytest

from ridecomfort_mj.cli.main import build_parser
from ridecomfort_mj.cli.options import from_args
from ridecomfort_mj.metrics.iso2631_5 import SpinalHistory
from ridecomfort_mj.studies import evaluation, presets, standards, sweep, weights

PASSENGER = {"--passenger", "--lumbar-preload", "--lumbar-actuation", "--step-rule"}
EXECUTOR = {"--scheduler", "--serial", "--workers", "--dask"}
EXECUTOR |= {"--tls-ca", "--tls-cert", "--tls-key", "--dask-config"}
STUDY = EXECUTOR | {"--seed", "--retry-failed", "--no-progress", "--runs", "--out"}
HISTORY = {"--start-age", "--exposure-years", "--days-per-year", "--sex"}
RATING = {"--exposure-hours", "--method", "--f-max", "--strict", "--no-plots"}
#: Every flag each command had before its options became settings (hidden old ones too).
FLAGS = {
    ("evaluate",): RATING
    | HISTORY
    | PASSENGER
    | {"--map", "--units", "--window", "--fs", "--format", "--drive", "--neck-deflection"}
    | {"--seat-params", "--no-plot", "--out", "--force"},
    ("metrics",): RATING | HISTORY | {"--no-plot", "--out", "--force"},
    ("sweep",): EXECUTOR
    | PASSENGER
    | {"--speed", "--roads", "--road", "--seat", "--backrest", "--vary", "--vehicle"}
    | {"--seat-params", "--duration", "--seed", "--road-seed", "--mode", "--metric"}
    | {"--retry-failed", "--out"},
    ("study", "presets"): {"--presets", "--lumbar-preloads", "--duration", "--out", "--force"},
    ("study", "standards"): STUDY
    | PASSENGER
    | {"--duration", "--speed", "--road", "--road-class", "--variant", "--vdi-form"}
    | {"--no-arc", "--vehicle", "--seat-params"},
    ("study", "weights"): STUDY
    | PASSENGER
    | {"--duration", "--speed", "--road", "--road-class", "--stepper", "--no-plots"}
    | {"--no-plot", "--neck-deflection", "--vehicle", "--seat-params"},
}
#: The old spellings, hidden (sweep's --road is --roads now).
HIDDEN = {
    ("evaluate",): {"--no-plot"},
    ("metrics",): {"--no-plot"},
    ("sweep",): {"--road", "--road-seed"},
    ("study", "presets"): set(),
    ("study", "standards"): {"--road-class"},
    ("study", "weights"): {"--road-class", "--no-plot"},
}


def _parser(prefix):
    p = build_parser()
    for name in prefix:
        sub = next(a for a in p._actions if isinstance(a, argparse._SubParsersAction))
        p = sub.choices[name]
    return p


@pytest.mark.parametrize("prefix", sorted(FLAGS))
def test_the_flags_are_the_ones_users_have(prefix):
    p = _parser(prefix)
    flags = {s for a in p._actions for s in a.option_strings} - {"-h", "--help"}
    assert flags == FLAGS[prefix]
    hidden = {a.option_strings[0] for a in p._actions if a.help == argparse.SUPPRESS}
    assert hidden == HIDDEN[prefix]


def test_the_command_line_defaults_are_the_library_defaults():
    """No option given: the configuration the command builds is the library's default."""
    args = _parser(("study", "weights")).parse_args(["--out", "x"])
    assert from_args(weights.WeightsParameters, args) == weights.WeightsParameters()
    args = _parser(("study", "standards")).parse_args(["--out", "x"])
    assert from_args(standards.StandardsParameters, args) == standards.StandardsParameters()
    args = _parser(("study", "presets")).parse_args(["--out", "x"])
    assert from_args(presets.PresetsOptions, args) == presets.PresetsOptions()
    assert presets.PresetsOptions().passengers() == list(presets.DEFAULT_PRESETS)
    args = _parser(("sweep",)).parse_args(["--out", "x"])
    assert from_args(sweep.SweepSpec, args) == sweep.SweepSpec()
    args = _parser(("evaluate",)).parse_args(["r.csv", "--out", "x"])
    cfg = from_args(evaluation.EvaluateConfig, args)
    assert cfg == evaluation.EvaluateConfig(files=("r.csv",))
    assert from_args(SpinalHistory, args) == SpinalHistory()


def test_what_the_options_say_reaches_the_configuration(capsys):
    argv = ["--speed", "10:20:5", "--road", "a,B", "--backrest", "0,20", "--out", "x"]
    argv += ["--vary", "vehicle.total_mass=1200,1500", "--mode", "scene", "--duration", "4"]
    args = _parser(("sweep",)).parse_args(argv)
    spec = from_args(sweep.SweepSpec, args).validate()
    assert (spec.speed, spec.road, spec.backrest_deg) == ((10.0, 15.0, 20.0), ("A", "B"), (0, 20))
    assert spec.fields == (("vehicle.total_mass", (1200.0, 1500.0)),)
    assert (spec.mode, spec.duration) == ("scene", 4.0)
    assert "--road is now --roads" in capsys.readouterr().err
    argv = ["--road-class", "D", "--no-arc", "--variant", "standard", "--speed", "20", "--out", "x"]
    p = from_args(standards.StandardsParameters, _parser(("study", "standards")).parse_args(argv))
    assert (p.road_class, p.arc, p.variant, p.speed) == ("D", False, "standard", 20.0)
    args = _parser(("metrics",)).parse_args(
        ["r.csv", "--out", "x", "--no-plot", "--method", "iir", "--exposure-years", "3"]
    )
    cfg = from_args(evaluation.EvaluateConfig, args, files=("r.csv",))
    assert (cfg.plots, cfg.method) == (False, "iir")
    assert from_args(SpinalHistory, args).keywords()["years"] == 3


def test_a_swept_axis_given_as_text_is_parsed_and_named_by_its_option():
    """The Python API takes an axis as the option's text too; a bad one is named by its
    option (the command's one-line error)."""
    assert sweep.SweepSpec(seat="fl, rr").seat == ("fl", "rr")
    with pytest.raises(sweep.StudyInputError, match="--backrest '5:0:1'"):
        sweep.SweepSpec(backrest_deg="5:0:1")
    with pytest.raises(sweep.StudyInputError, match=r"write GROUP\.FIELD=V1,V2"):
        sweep.SweepSpec(fields=("vehicle.total_mass",))
