"""Bad input to the CLI: exit code 2, one line on stderr naming the field and the rule, no
traceback, nothing written (issue 7). None of these runs a simulation: every error is found
while loading and validating the scenario or parsing the arguments."""

import textwrap

import pytest

from drake_admittance import cli

# (YAML text, words the one-line message must contain: the dotted field and the rule)
BAD_SCENARIOS = {
    "unknown top-level field": ("durashun: 3\n", ["durashun", "unknown field"]),
    "unknown nested field": (
        "human:\n  episodes:\n    - {start: 1.0, bogus: 2}\n",
        ["human.episodes[0].bogus", "unknown field"],
    ),
    "wrong type nested": ("controller:\n  period: abc\n", ["controller.period", "number"]),
    "wrong type in a list of records": (
        "human:\n  episodes:\n    - {start: soon}\n",
        ["human.episodes[0].start", "number"],
    ),
    "scalar for a list": ("human:\n  motion:\n    amplitudes: 3\n", ["amplitudes", "list"]),
    "int for a bool": (
        "controller:\n  active_dofs: [1, 0, 0, true, 0, 0]\n",
        ["controller.active_dofs[0]", "true or false"],
    ),
    "float for an int": ("sensor:\n  delay_ticks: 1.5\n", ["sensor.delay_ticks", "integer"]),
    "negative duration": ("duration: -1.0\n", ["duration", "positive"]),
    "nan duration": ("duration: .nan\n", ["duration", "positive"]),
    "zero inertia": (
        "controller:\n  nominal_inertia: [0.05, 0.05, 0.05, 0.0, 0.5, 0.5]\n",
        ["controller.nominal_inertia", "positive"],
    ),
    "weights not summing to 1": (
        "controller:\n  weights: [0, 0, 0, 0.5, 0, 0]\n",
        ["controller.weights", "sum to 1"],
    ),
    "delta at or above T-bar": (
        "controller:\n  min_energy: 4.0\n  max_energy: 4.0\n",
        ["controller.min_energy", "below max_energy"],
    ),
    "five-vector": (
        "sensor:\n  noise_std: [0, 0, 0, 0.02, 0.02]\n",
        ["sensor.noise_std", "6 values"],
    ),
    "negative seed": ("sensor:\n  seed: -1\n", ["sensor.seed", "integer"]),
    "zero wrench limit": (
        "controller:\n  wrench_limit: [10, 10, 10, 0, 100, 100]\n",
        ["controller.wrench_limit", "positive"],
    ),
    "unknown fault kind": (
        "faults:\n  events:\n    - {kind: gremlin, start: 1.0}\n",
        ["faults.events[0].kind", "one of"],
    ),
    "negative fault duration": (
        "faults:\n  events:\n    - {kind: nan, start: 1.0, duration: -0.1}\n",
        ["faults.events[0].duration", "non-negative"],
    ),
    "a negative loop lag": ("robot:\n  stability_limit: {z: {lag: -0.02}}\n",
                            ["robot.stability_limit.z.lag", "positive"]),
    "YAML syntax error": ("duration: [1\n", ["line", "column"]),
    "not a mapping": ("- 1\n- 2\n", ["mapping"]),
}


def _simulate(argv, capsys):
    code = cli.main(["simulate", "--quiet", *argv])
    captured = capsys.readouterr()
    return code, captured.err.strip().splitlines()


@pytest.mark.parametrize("case", BAD_SCENARIOS)
def test_bad_scenario_file_exits_2_with_one_line_naming_the_field(case, tmp_path, capsys):
    text, words = BAD_SCENARIOS[case]
    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
    out = tmp_path / "out"
    code, lines = _simulate(["--scenario", str(bad), "--out", str(out)], capsys)
    assert code == 2
    assert len(lines) == 1, lines
    assert lines[0].startswith("drake-admittance simulate: error: ")
    for w in words:
        assert w in lines[0], (w, lines[0])
    assert "Traceback" not in lines[0]
    assert not out.exists()


def test_good_overrides_of_the_same_fields_load(tmp_path):
    """The checks above reject the value, not the field: valid values of the same fields
    (and Drake's string-to-float reading of 1e-3) load."""
    from drake_admittance.scenario import load_scenario

    good = tmp_path / "good.yaml"
    good.write_text(
        textwrap.dedent(
            """\
            duration: 1.5
            controller:
              period: 1e-3
              weights: [0, 0, 0, 1, 0, 0]
              wrench_limit: [5, 5, 5, 50, 50, 50]
            human:
              episodes:
                - {start: 1.0}
            faults:
              events:
                - {kind: nan, start: 1.0, duration: 0.01}
            """
        )
    )
    s = load_scenario(good)
    assert s.duration == 1.5 and s.controller.period == 1e-3
    assert s.faults.events[0].kind == "nan" and s.controller.wrench_limit[3] == 50


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["--duration", "-1"], ["duration", "positive"]),
        (["--duration", "nan"], ["duration", "positive"]),
        (["--duration", "inf"], ["duration", "positive"]),
        (["--duration", "abc"], ["--duration", "invalid float"]),
        (["--seed", "-3"], ["sensor.seed"]),
        (["--seed", "1.5"], ["--seed", "invalid int"]),
        (["--scenario", "no-such-scenario"], ["no-such-scenario", "not a file"]),
        (["--no-such-flag"], ["unrecognized arguments", "--no-such-flag"]),
    ],
)
def test_bad_simulate_arguments_exit_2_with_one_line(argv, words, tmp_path, capsys):
    out = tmp_path / "out"
    try:
        code, lines = _simulate([*argv, "--out", str(out)], capsys)
    except SystemExit as e:  # argparse's own errors
        code, lines = e.code, capsys.readouterr().err.strip().splitlines()
    assert code == 2
    assert len(lines) == 1, lines
    for w in words:
        assert w in lines[0], (w, lines[0])
    assert not out.exists()


def test_every_subcommand_is_built():
    """A subcommand whose module is missing is a broken build, not a reason to skip."""
    assert sorted(cli._available()) == sorted(cli.SUBCOMMANDS)
    assert {"simulate", "tune", "compare", "sweep", "bench"} <= set(cli.SUBCOMMANDS)


@pytest.mark.parametrize("name", sorted(cli.SUBCOMMANDS))
def test_every_subcommand_rejects_an_unknown_flag_in_one_line(name, capsys):
    with pytest.raises(SystemExit) as e:
        cli.main([name, "--definitely-not-a-flag"])
    lines = capsys.readouterr().err.strip().splitlines()
    assert e.value.code == 2
    # the first problem argparse finds: the unknown flag, or a missing required argument
    assert len(lines) == 1 and lines[0].startswith("drake-admittance"), lines
    assert "error: " in lines[0] and "Traceback" not in lines[0]


def test_unknown_subcommand_is_one_line(capsys):
    with pytest.raises(SystemExit) as e:
        cli.main(["simulat"])
    lines = capsys.readouterr().err.strip().splitlines()
    assert e.value.code == 2 and len(lines) == 1 and "invalid choice" in lines[0]


OTHER_SUBCOMMANDS_BAD = [
    ("compare", ["--duration", "-1"]),
    ("compare", ["--duration", "nan"]),
    ("compare", ["--workers", "0"]),
    ("compare", ["--scenario", "BAD_YAML"]),
    ("sweep", ["--stiffness", "abc"]),
    ("sweep", ["--threshold", "nan"]),
    ("sweep", ["--workers", "0"]),
    ("sweep", ["--thresholds-from", "MISSING_FILE"]),
    ("sweep", ["--thresholds-from", "BAD_YAML"]),
    ("compare", ["--from-json", "GARBAGE_NPZ"]),
    ("bench", ["--ticks", "-5"]),
    ("bench", ["--ticks", "abc"]),
    ("tune", ["MISSING_FILE"]),
    ("tune", ["GARBAGE_NPZ"]),
    ("tune", ["BAD_YAML"]),
    ("identify", ["--scenario", "BAD_YAML"]),
    ("identify", ["--ratio-factor", "nan"]),
    ("identify", ["--workers", "0"]),
    ("control", ["--nice", "21"]),
    ("control", ["--rt-priority", "100"]),
]


@pytest.mark.parametrize(("name", "argv"), OTHER_SUBCOMMANDS_BAD)
def test_other_subcommands_reject_bad_arguments_in_one_line(name, argv, tmp_path, capsys):
    """Every subcommand follows the same contract."""
    assert name in cli._available(), f"no {name} subcommand in this build"
    bad = tmp_path / "bad.yaml"
    bad.write_text("human:\n  episodes:\n    - {start: soon}\n")
    garbage = tmp_path / "run.npz"
    garbage.write_bytes(b"not a zip archive")
    files = {"BAD_YAML": bad, "GARBAGE_NPZ": garbage, "MISSING_FILE": tmp_path / "none.npz"}
    argv = [str(files.get(a, a)) for a in argv]
    out = tmp_path / "out"
    if name not in ("bench", "tune"):
        argv = [*argv, "--out", str(out)]
    try:
        code = cli.main([name, *argv])
    except SystemExit as e:
        code = e.code
    lines = capsys.readouterr().err.strip().splitlines()
    assert code == 2
    assert len(lines) == 1 and "error" in lines[0], lines
    assert "Traceback" not in lines[0]
    assert not out.exists()


@pytest.mark.slow
@pytest.mark.parametrize(
    "argv",
    [
        ["simulate", "--duration", "-1", "--quiet"],
        ["tune", "/nonexistent/run.npz"],
    ],
)
def test_python_dash_m_entry_point_keeps_the_contract(argv, tmp_path):
    """``python -m drake_admittance.cli`` (not only the console script): exit 2, one line —
    an InputError raised by a command must not escape as a traceback."""
    import subprocess
    import sys

    assert argv[0] in cli._available(), f"no {argv[0]} subcommand in this build"
    r = subprocess.run(
        [sys.executable, "-m", "drake_admittance.cli", *argv],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=120,
    )
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 2, r.stderr
    assert len(lines) == 1 and "Traceback" not in r.stderr, lines


@pytest.mark.slow
def test_simulate_out_that_is_a_file_is_one_line(tmp_path, capsys):
    """An unusable ``--out`` (an existing file) is bad input too, not a traceback."""
    out = tmp_path / "a_file"
    out.write_text("")
    code, lines = _simulate(["--duration", "0.02", "--out", str(out)], capsys)
    assert code == 2 and len(lines) == 1 and "a_file" in lines[0], lines


@pytest.mark.parametrize("argv", [["--nice", "-1"], ["--rt-priority", "-3"]])
def test_hardware_sim_rejects_a_bad_priority_in_one_line(argv, capsys):
    """hardware-sim shares control's priority options and their checks (nothing started)."""
    code = cli.main(["hardware-sim", *argv, "--duration", "1"])
    lines = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(lines) == 1 and argv[0] in lines[0], lines
