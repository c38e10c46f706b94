"""The command line: help texts, exit codes, the bench command."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from ridecomfort_mj.cli import build_parser, main


def _subcommands():
    parser = build_parser()
    action = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    return action.choices


def test_top_level_help_lists_every_subcommand():
    out = subprocess.run(
        [sys.executable, "-m", "ridecomfort_mj.cli", "--help"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    for name in _subcommands():
        assert name in out
    for expected in ("demo", "transmissibility", "simulate", "metrics", "bench", "render", "study"):
        assert expected in _subcommands(), expected


@pytest.mark.parametrize("name", sorted(_subcommands()))
def test_every_subcommand_has_a_help_text(name, capsys):
    with pytest.raises(SystemExit) as e:
        main([name, "--help"])
    assert e.value.code == 0
    out = capsys.readouterr().out
    assert "usage:" in out and len(out) > 200


def test_bad_arguments_exit_2_with_a_one_line_reason(capsys):
    with pytest.raises(SystemExit) as e:
        main(["no-such-command"])
    assert e.value.code == 2
    assert main(["bench", "--duration", "-1", "--out", "/tmp/x"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith("ridecomfort bench: error: --duration must be a finite number > 0")


def test_command_registry_matches_every_command_module():
    """main.COMMANDS lists each module's command with the help text it registers."""
    import importlib

    main_module = importlib.import_module("ridecomfort_mj.cli.main")
    action = next(a for a in build_parser()._actions if a.__class__.__name__ == "_SubParsersAction")
    registered = {c.dest: c.help for c in action._choices_actions}
    assert registered == main_module.COMMANDS


@pytest.mark.parametrize("argv", [["--version"], ["--help"], []])
def test_version_and_help_import_no_heavy_module(argv):
    """--version and --help import no command module: no numpy, MuJoCo, matplotlib,
    python-control, dask or rendering (a fresh interpreter, as the `ridecomfort` script)."""
    code = (
        "import sys\n"
        "from ridecomfort_mj.cli import main\n"
        "try:\n"
        f"    main({argv!r})\n"
        "except SystemExit:\n"
        "    pass\n"
        "heavy = ('numpy', 'mujoco', 'matplotlib', 'control', 'dask', 'scipy',\n"
        "         'ridecomfort_mj.render', 'ridecomfort_mj.passenger', 'ridecomfort_mj.cli.simulate')\n"
        "print(sorted(m for m in sys.modules if m.split('.')[0] in heavy or m in heavy))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout
    assert out.strip().splitlines()[-1] == "[]"


@pytest.mark.parametrize(
    "argv, expected",
    [
        (["simulat"], "(did you mean 'simulate'?)"),
        (["metrics", "x.csv", "--out", "o", "--method", "ff"], "(did you mean 'fft'?)"),
        (["evaluate", "x.csv", "--out", "o", "--format", "tdm"], "(did you mean 'tdms'?)"),
    ],
)
def test_mistyped_choice_says_did_you_mean(argv, expected, capsys):
    with pytest.raises(SystemExit) as e:
        main(argv)
    assert e.value.code == 2
    assert capsys.readouterr().err.strip().splitlines()[-1].endswith(expected)


def test_no_suggestion_when_nothing_is_close(capsys):
    with pytest.raises(SystemExit):
        main(["zzzzzz"])
    assert "did you mean" not in capsys.readouterr().err


def test_simulated_time_bar_shows_simulated_seconds_and_an_eta():
    """The simulate/transmissibility bar: the library's step counts as simulated seconds."""
    import io

    from ridecomfort_mj.cli import _common

    buf = io.StringIO()
    bar = _common.ProgressBar("simulate", duration=10.0, file=buf, disable=False)
    bar(0, 2000, "car steps")
    bar(1000, 2000, "car steps")
    text = buf.getvalue()
    assert "50%" in text and "5/10 s simulated" in text and "<" in text  # elapsed<remaining
    bar.finish()
    assert "10/10 s simulated" in buf.getvalue() and bar.bar is None
    steps = _common.ProgressBar("sine runs", None, file=io.StringIO(), disable=False)
    steps(300, 1200, "sine-run steps")
    assert "300/1200 sine-run steps" in steps.file.getvalue()
    steps.close()
    stages = _common.ProgressBar("study", total=3, file=io.StringIO(), disable=False)
    stages.stage("car run")
    stages.stage("design")
    # two of three stages started, the stage now running named (tqdm's own layout is not
    # asserted: a tqdm release may change it)
    assert (stages.bar.n, stages.bar.total) == (2, 3) and "design" in stages.file.getvalue()
    stages.close()


def test_work_bar_counts_weighted_parts_and_names_the_part():
    """The demo's bar: each part's share scaled by its weight, the earlier parts done."""
    import io

    from ridecomfort_mj.cli import _common

    buf = io.StringIO()
    bar = _common.ProgressBar(
        "demo", parts=[("set-up", 10.0), ("ride", 30.0), ("video", 60.0)], file=buf, disable=False
    )
    bar.at("set-up")
    assert bar.bar.n == 0 and "set-up" in buf.getvalue()
    bar.part("ride")(250, 1000, "car steps")  # a quarter of the ride
    assert bar.bar.n == 10.0 + 7.5 and "ride 250/1000 car steps" in buf.getvalue()
    bar.at("video", 0.5, "video 1/2")
    assert bar.bar.n == 70.0 and "video 1/2" in buf.getvalue()
    bar.finish()
    assert bar.bar is None and "100%" in buf.getvalue()
    with pytest.raises(ValueError, match="weight of part 'x' must be >= 0"):
        _common.ProgressBar("demo", parts=[("x", -1.0)])


def test_passenger_help_names_no_issue_number(capsys):
    with pytest.raises(SystemExit):
        main(["simulate", "--help"])
    out = " ".join(capsys.readouterr().out.split())
    assert "--passenger PRESET|FILE" in out and "issue" not in out
    assert "reproduces results made before the presets existed" in out


def test_bogus_mujoco_gl_is_set_aside_before_a_command_module_imports_mujoco():
    """simulate's module imports the passenger (and MuJoCo) at import: an invalid MUJOCO_GL
    must be set aside before the lazy registry imports it."""
    import os

    env = {**os.environ, "MUJOCO_GL": "bogus"}
    res = subprocess.run(
        [sys.executable, "-m", "ridecomfort_mj.cli", "simulate", "--help"],
        capture_output=True,
        text=True,
        env=env,
    )
    assert res.returncode == 0, res.stderr
    assert "usage: ridecomfort simulate" in res.stdout


def _leaf_parsers(parser, prefix=()):
    """(argv prefix, parser) of every command, the study sub-commands included."""
    subs = [a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction"]
    if not subs:
        yield prefix, parser
        return
    for name, p in subs[0].choices.items():
        yield from _leaf_parsers(p, (*prefix, name))


def test_every_command_taking_one_passenger_takes_the_seat_adjustments():
    """`--lumbar-preload` and `--lumbar-actuation` go wherever `--passenger PRESET|FILE` is
    taken (issue 19; a merge had left them on the --neck-deflection commands only, so
    `study control --lumbar-actuation literal` was refused), and they reach the passenger's
    seat. `study sweep-effort` and `study presets` take lists of presets instead."""
    from ridecomfort_mj.cli.options import passenger_parameters_from_args

    checked = []
    for prefix, p in _leaf_parsers(build_parser()):
        options = {s for a in p._actions for s in a.option_strings}
        if "--passenger" not in options or prefix in (("study", "sweep-effort"),):
            continue
        assert {"--lumbar-preload", "--lumbar-actuation"} <= options, prefix
        required = [
            w
            for a in p._actions
            if a.required
            for w in ([a.option_strings[0], "x"] if a.option_strings else ["x"])
        ]
        args = p.parse_args(
            [*required, "--passenger", "initial_settle", "--lumbar-actuation", "literal"]
        )
        assert passenger_parameters_from_args(args).seat.lumbar_actuation == "literal", prefix
        checked.append(prefix)
    assert ("study", "control") in checked and ("transmissibility",) in checked


def test_every_command_taking_one_passenger_takes_the_step_rule():
    """`--step-rule limit|margin` (issue 21) goes wherever `--passenger PRESET|FILE` is
    taken and reaches the passenger's parameters (default: the preset's, "limit"); a
    non-default rule is no preset any more, so studies record the parameters."""
    from ridecomfort_mj.cli.options import passenger_parameters_from_args, passenger_spec_from_args

    checked = []
    for prefix, p in _leaf_parsers(build_parser()):
        options = {s for a in p._actions for s in a.option_strings}
        if "--passenger" not in options or prefix in (("study", "sweep-effort"),):
            continue
        assert "--step-rule" in options, prefix
        required = [
            w
            for a in p._actions
            if a.required
            for w in ([a.option_strings[0], "x"] if a.option_strings else ["x"])
        ]
        default = p.parse_args(required)
        assert passenger_parameters_from_args(default).step_rule == "limit", prefix
        assert isinstance(passenger_spec_from_args(default), str), prefix
        margin = p.parse_args([*required, "--step-rule", "margin"])
        assert passenger_parameters_from_args(margin).step_rule == "margin", prefix
        assert passenger_spec_from_args(margin).step_rule == "margin", prefix
        checked.append(prefix)
    assert ("demo",) in checked and ("study", "control") in checked and ("simulate",) in checked


@pytest.mark.parametrize("rule", ["limit", "margin"])
def test_the_step_rule_reaches_the_scene_run(tmp_path, rule):
    """`simulate --mode scene --step-rule R`: the saved run's step is the rule's."""
    from ridecomfort_mj import passenger

    out = tmp_path / "sim"
    argv = ["simulate", "--mode", "scene", "--duration", "0.2", "--out", str(out), "--no-plots"]
    assert main([*argv, "--step-rule", rule]) == 0
    meta = json.loads((out / "run.json").read_text())
    want = passenger.passenger_timestep(passenger.passenger_preset(), rule=rule)
    assert want == {"limit": 1e-3, "margin": 5e-4}[rule]
    assert _find(meta, "timestep") == [want]


def _find(d, key):
    if isinstance(d, dict):
        return [v for k, v in d.items() if k == key] + [
            x for v in d.values() for x in _find(v, key)
        ]
    if isinstance(d, list):
        return [x for v in d for x in _find(v, key)]
    return []


def test_study_control_states_the_pull_through_air_share_under_the_literal_reading():
    """Issue 19: every output using the literal F_cL states the share of time it would pull
    through air, also when it is 0 (the default's lumbar pad never opens on class B); the
    contact reading prints it only when the actuator does act through air."""
    from ridecomfort_mj.studies.control_results import contact_lines

    closed = {
        "static_force_N": 40.0,
        "contact_share": 1.0,
        "min_force_N": 3.1,
        "actuator": "F_cL",
        "actuator_through_air_share": 0.0,
        "actuator_pull_through_air_share": 0.0,
    }
    opened = dict(closed, actuator_through_air_share=0.5, actuator_pull_through_air_share=0.25)

    def res(actuation, lumbar):
        return {
            "backrest_pads": {"lumbar": {"actuation": actuation}},
            "seat_contacts": {"active": {"backrest_lumbar": lumbar}},
        }

    assert contact_lines(res("literal", closed))[-1] == (
        "    F_cL acts through air 0.0 % of the time, pulls through air 0.0 %"
    )
    assert len(contact_lines(res("contact", closed))) == 1
    assert contact_lines(res("contact", opened))[-1].endswith("pulls through air 25.0 %")


def test_flags_are_aligned_and_old_spellings_still_work(capsys):
    """One spelling per option across commands; the old ones are hidden aliases for one
    release that say where the option went."""
    from ridecomfort_mj.cli.main import build_parser

    parser = build_parser()
    a = parser.parse_args(["sweep", "--road-seed", "3", "--road", "A,B", "--out", "x"])
    assert a.seed == 3 and a.road == "A,B"
    err = capsys.readouterr().err
    assert "--road-seed is now --seed" in err and "--road is now --roads" in err
    a = parser.parse_args(["study", "weights", "--road-class", "C", "--no-plot", "--out", "x"])
    assert a.road_class == "C" and a.no_plots is True
    a = parser.parse_args(["study", "weights", "--out", "x"])
    assert a.road_class == "B" and a.no_plots is False and a.seed == 0
    a = parser.parse_args(["study", "standards", "--road", "D", "--out", "x"])
    assert a.road_class == "D"
    for argv in (["sweep", "--help"], ["study", "weights", "--help"]):
        with pytest.raises(SystemExit):
            parser.parse_args(argv)
        text = capsys.readouterr().out
        assert "--road-seed" not in text and "--road-class" not in text and "--no-plot " not in text
