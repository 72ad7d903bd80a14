"""The command line's error boundary (issue 10): every expected failure is one
line on stderr naming the option or file, exit code 2, no traceback, nothing
written; sizes are checked against the memory budget before they are allocated;
inputs are read strictly (finite after unit scaling, duplicate JSON keys, empty
list items, BOM, encodings) and negative list values parse."""

from __future__ import annotations

import errno
import json
import sys
import tempfile
import time

import pytest

from terradyn.cli.main import main

SMALL = ["--columns-cm", "2,3,4", "--levels-cm", "1,2,3"]  # 27 shapes


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def one_line_error(code, err, *needles):
    assert code == 2, err
    assert err.count("\n") == 1 and err.startswith("terradyn: error: "), err
    assert "Traceback" not in err
    for needle in needles:
        assert needle in err, err
    return err


# ------------------------------------------------------------------ OSError


def test_unwritable_folder_is_one_line_naming_the_path(capsys, tmp_path, monkeypatch):
    # a read-only folder (simulated: the tests may run as root, who writes anyway)
    def refuse(*args, dir=None, **kwargs):
        raise PermissionError(errno.EACCES, "Permission denied", str(dir))

    monkeypatch.setattr(tempfile, "mkstemp", refuse)
    code, _, err = run(capsys, "force", "-o", tmp_path / "out.csv")
    one_line_error(code, err, str(tmp_path), "Permission denied")
    assert list(tmp_path.iterdir()) == []


def test_output_below_a_file_is_one_line_naming_the_path(capsys, tmp_path):
    (tmp_path / "a.txt").write_text("x\n")
    code, _, err = run(capsys, "force", "-o", tmp_path / "a.txt" / "out.csv")
    one_line_error(code, err, str(tmp_path / "a.txt"))


def _full_disk(monkeypatch):
    from pathlib import Path

    def full(self, *args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(Path, "write_text", full)


def test_full_disk_is_one_line(capsys, tmp_path, monkeypatch):
    _full_disk(monkeypatch)
    code, _, err = run(capsys, "force", "-o", tmp_path / "out.csv")
    one_line_error(code, err, "No space left on device")
    assert list(tmp_path.iterdir()) == []


def test_full_disk_names_the_output(capsys, tmp_path, monkeypatch):
    _full_disk(monkeypatch)
    code, _, err = run(capsys, "force", "-o", tmp_path / "out.csv")
    one_line_error(code, err, "out.csv")


# ------------------------------------------- resource limits, solvers, signals


def test_memory_error_is_one_line(capsys, tmp_path, monkeypatch):
    import terradyn.cli.commands.force as force

    def exhausted(*args, **kwargs):
        raise MemoryError

    monkeypatch.setattr(force, "force_vs_depth", exhausted)
    code, _, err = run(capsys, "force", "-o", tmp_path / "out.csv")
    one_line_error(code, err, "out of memory", "--memory-budget-gb")
    assert list(tmp_path.iterdir()) == []


def test_deeply_nested_json_is_one_line_naming_the_file(capsys, tmp_path):
    deep = tmp_path / "deep.json"
    deep.write_text("[" * 100_000 + "]" * 100_000)
    code, _, err = run(capsys, "force", "--material", deep, "-o", tmp_path / "out.csv")
    one_line_error(code, err, "deep.json", "nested too deeply")
    assert not (tmp_path / "out.csv").exists()


def test_touchdown_solver_failure_names_the_speed(capsys):
    code, _, err = run(
        capsys, "land", "--mass-kg", "10", "--diameter-cm", "20", "--speed-m-per-s", "1e6"
    )
    one_line_error(code, err, "--speed-m-per-s", "integration failed")


def test_touchdown_failure_is_a_solver_error():
    from terradyn.checks import SolverError

    assert issubclass(SolverError, RuntimeError)  # callers catching RuntimeError still do


def test_unreachable_area_budget_is_refused(capsys, tmp_path):
    out = tmp_path / "best.json"
    code, _, err = run(
        capsys, "optimize", *SMALL, "--area-budget-cm2", "0.001", "--max-iterations", "2",
        "--population-size", "2", "-o", out,
    )  # fmt: skip
    one_line_error(code, err, "--area-budget-cm2", "no shape found")
    assert not out.exists()


def test_broken_pipe_ends_quietly(capsys, monkeypatch):
    class Closed:
        def write(self, text):
            raise BrokenPipeError(errno.EPIPE, "Broken pipe")

        def flush(self):
            raise BrokenPipeError(errno.EPIPE, "Broken pipe")

    monkeypatch.setattr(sys, "stdout", Closed())
    code = main(["materials"])
    monkeypatch.undo()
    assert code == 1
    assert capsys.readouterr().err == ""


def test_keyboard_interrupt_exits_130(capsys, tmp_path, monkeypatch):
    import terradyn.cli.commands.force as force

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(force, "force_vs_depth", interrupted)
    code, _, err = run(capsys, "force", "-o", tmp_path / "out.csv")
    assert code == 130 and err == "terradyn: interrupted\n"


def test_unreachable_scheduler_is_one_line_and_quick(capsys, tmp_path):
    out = tmp_path / "sweep"
    start = time.perf_counter()
    code, _, err = run(
        capsys, "sweep", *SMALL, "-o", out, "--no-progress",
        "--scheduler", "tcp://127.0.0.1:1", "--scheduler-timeout-s", "1",
    )  # fmt: skip
    one_line_error(code, err, "--scheduler", "cannot connect", "127.0.0.1:1")
    assert time.perf_counter() - start < 15
    assert not out.exists()


# ------------------------------------------------------------ memory budget


@pytest.mark.parametrize(
    ("argv", "option"),
    [
        (["force", "-o", "{tmp}/f.csv", "--steps", "1e11"], "--steps"),
        (["plot-law", "-o", "{tmp}/law.png", "--resolution", "100000"], "--resolution"),
        (["fit", "{tmp}/nowhere", "-o", "{tmp}/law.json", "--terms", "A[100000,100000]"],
         "--terms"),
        (["sweep", "--elements", "1e8", "-o", "{tmp}/sweep", "--no-progress"], "--elements"),
    ],
)  # fmt: skip
def test_sizes_over_the_budget_are_refused_up_front(capsys, tmp_path, argv, option):
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    code, _, err = run(capsys, *argv)
    one_line_error(code, err, option, "memory budget of 4 GB")
    assert list(tmp_path.iterdir()) == []  # nothing started, no sweep manifest


def test_the_budget_option_and_variable(capsys, tmp_path, monkeypatch):
    from terradyn.memory import BUDGET_VARIABLE, MemoryBudgetError, check_size

    out = tmp_path / "f.csv"
    code, _, err = run(capsys, "force", "-o", out, "--steps", "1e6", "--memory-budget-gb", "0.01")
    one_line_error(code, err, "--steps", "memory budget of 10 MB")
    assert BUDGET_VARIABLE not in __import__("os").environ  # restored after the run
    monkeypatch.setenv(BUDGET_VARIABLE, "0.01")
    with pytest.raises(MemoryBudgetError, match=r"steps: needs about 25\.6 MB"):
        check_size(25.6e6, name="steps")
    assert check_size(1e6, name="steps") == 1e6
    assert not out.exists()


def test_huge_harmonics_in_a_material_file_are_refused(tmp_path):
    import terradyn as td
    from terradyn.memory import MemoryBudgetError

    path = tmp_path / "huge.json"
    document = {
        "name": "huge", "law": "fourier2d", "units": "N/cm^3",
        "coefficients": {"A": {"0,0": 0.2, "100000,100000": 0.1}},
    }  # fmt: skip
    path.write_text(json.dumps(document))
    with pytest.raises(MemoryBudgetError, match=r"huge.json: field 'coefficients'"):
        td.materials.load(path)


# ----------------------------------------------------- finite after scaling


def _material(tmp_path, raw):
    path = tmp_path / "m.json"
    path.write_bytes(raw if isinstance(raw, bytes) else raw.encode())
    return path


_MATERIAL = (
    '{"name": "m", "law": "fourier2d", "units": "N/cm^3", '
    '"coefficients": {"A": {"0,0": %s, "1,0": 0.169}, "B": {"0,1": 0.358}}}'
)


def test_coefficient_that_overflows_in_si_is_refused(capsys, tmp_path):
    path = _material(tmp_path, _MATERIAL % "1e308")
    out = tmp_path / "out.csv"
    code, _, err = run(capsys, "force", "--material", path, "-o", out)
    one_line_error(code, err, "m.json", "coefficients.A.0,0", "not finite in N/m^3")
    assert not out.exists()


def test_huge_coordinate_in_a_shape_csv_names_file_and_line(capsys, tmp_path):
    shape = tmp_path / "s.csv"
    shape.write_text("x_cm,z_cm\n0,0\n1e200,0\n1,1\n")
    code, _, err = run(capsys, "force", "--shape", shape, "-o", tmp_path / "out.csv")
    one_line_error(code, err, "s.csv:3")
    assert not (tmp_path / "out.csv").exists()


def test_huge_coordinate_in_a_profile_csv_names_file_and_line(tmp_path):
    from terradyn.io.profile_csv import read_profile_points

    path = tmp_path / "p.csv"
    path.write_text("x_cm,z_cm\n0,0\n1,0\n0,1e200\n")
    with pytest.raises(ValueError, match=r"p\.csv:4: coordinate"):
        read_profile_points(path)


def test_duplicate_json_key_is_refused_naming_it(capsys, tmp_path):
    raw = _MATERIAL % "0.2"
    raw = raw.replace('"units": "N/cm^3"', '"units": "N/cm^3", "units": "N/m^3"')
    path = _material(tmp_path, raw)
    code, _, err = run(capsys, "force", "--material", path, "-o", tmp_path / "out.csv")
    one_line_error(code, err, "m.json", "'units' appears twice")


def test_json_bom_is_accepted(capsys, tmp_path):
    path = _material(tmp_path, b"\xef\xbb\xbf" + (_MATERIAL % "0.206").encode())
    code, _, err = run(capsys, "force", "--material", path, "-o", tmp_path / "out.csv")
    assert code == 0, err


def test_csv_bom_is_accepted(capsys, tmp_path):
    shape = tmp_path / "s.csv"
    shape.write_bytes(b"\xef\xbb\xbfx_cm,z_cm\n0,0\n3,0\n3,1\n0,1\n")
    code, _, err = run(capsys, "force", "--shape", shape, "-o", tmp_path / "out.csv")
    assert code == 0, err


def test_profile_csv_bom_is_accepted(tmp_path):
    from terradyn.io.profile_csv import read_profile_points

    path = tmp_path / "p.csv"
    path.write_bytes(b"\xef\xbb\xbfx_cm,z_cm\n0,0\n1,0\n0,1\n")
    assert read_profile_points(path).shape == (3, 2)


@pytest.mark.parametrize("kind", ["shape", "material"])
def test_non_utf8_file_is_named(capsys, tmp_path, kind):
    path = tmp_path / ("s.csv" if kind == "shape" else "m.json")
    path.write_bytes(b"x_cm,z_cm\n0,0\n\xff\xfe,1\n")
    code, _, err = run(capsys, "force", f"--{kind}", path, "-o", tmp_path / "out.csv")
    one_line_error(code, err, path.name, "not a UTF-8 text file")


# ----------------------------------------------------------------- lists


@pytest.mark.parametrize(
    ("command", "option", "value"),
    [
        ("sweep", "--intrusion-angles-deg", "45,,90"),
        ("sweep", "--levels-cm", "1,2,"),
        ("optimize", "--columns-cm", ",2,3"),
        ("simulate-experiment", "--attack-angles-deg", "0,,30"),
        ("land", "--speeds-m-per-s", "1,,2"),
    ],
)
def test_empty_list_items_are_refused_naming_the_option(capsys, tmp_path, command, option, value):
    argv = {
        "sweep": ["sweep", "-o", tmp_path / "s", "--no-progress"],
        "optimize": ["optimize"],
        "simulate-experiment": ["simulate-experiment", "demo-powder", "-o", tmp_path / "d"],
        "land": ["land", "--compare", "--mass-kg", "10", "--diameters-cm", "20"],
    }[command]
    code, _, err = run(capsys, *argv, option, value)
    one_line_error(code, err, option)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("spelling", ["separate", "equals"])
def test_negative_values_in_list_options_parse(capsys, tmp_path, spelling):
    out = tmp_path / "s"
    angles = ["--intrusion-angles-deg", "-30,45"]
    if spelling == "equals":
        angles = ["--intrusion-angles-deg=-30,45"]
    code, stdout, err = run(capsys, "sweep", *SMALL, *angles, "-o", out, "--no-progress")
    assert code == 0, err
    assert "gamma -30 deg" in stdout and "gamma 45 deg" in stdout


def test_negative_scalar_in_exponent_form_parses(capsys, tmp_path):
    code, _, err = run(capsys, "force", "-o", tmp_path / "f.csv", "--attack-angle-deg", "-1e1")
    assert code == 0, err


# --------------------------------------------------- messages name options


def test_resume_refusal_names_the_cli_options(capsys, tmp_path):
    out = tmp_path / "s"
    assert run(capsys, "sweep", *SMALL, "-o", out, "--no-progress")[0] == 0
    code, _, err = run(capsys, "sweep", *SMALL, "-o", out, "--no-progress", "--curves",
                       "--intrusion-angles-deg", "30")  # fmt: skip
    one_line_error(code, err, "--curves", "--intrusion-angles-deg", "-o/--output")
    assert "keep_curves" not in err and "gammas_rad" not in err


def test_cli_message_maps_nested_fields():
    from terradyn.cli.errors import cli_message

    text = cli_message(
        "output: folder f holds a different sweep (differs in family.levels_m, "
        "material.coefficients.A.0,0, material.name); use another folder"
    )
    assert "(differs in --levels-cm, --material)" in text


def test_inertia_warning_suggests_the_option(capsys):
    code, out, err = run(
        capsys, "land", "--diameter-cm", "30", "--mass-kg", "100", "--speed-m-per-s", "2",
        "--gravity", "moon", "--json",
    )  # fmt: skip
    assert code == 0
    assert "--inertia" in err and "inertia=True" not in err
    assert "inertia=True" not in json.loads(out)["warnings"][0]


def test_the_program_entry_point_returns_main_s_code_then_freezes_the_heap(monkeypatch):
    # the console script and `python -m terradyn` freeze the heap for a quick exit;
    # main() called from Python does not (the freeze is recorded here, not done)
    import gc

    from terradyn.cli import main as cli_main

    frozen = []
    monkeypatch.setattr(gc, "freeze", lambda: frozen.append(True))
    monkeypatch.setattr(sys, "argv", ["terradyn", "no-such-command"])
    assert cli_main.entry_point() == 2
    assert frozen == [True]
    frozen.clear()
    assert main(["no-such-command"]) == 2 and frozen == []
