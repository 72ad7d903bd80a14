"""Issue 10, "Data loss": an output never replaces an input, another output, or a
file terradyn did not write; ``--overwrite`` replaces only what terradyn wrote.

Every test here failed on main before this change (checked by running this file
against the old source tree); each docstring says what happened there.
"""

from __future__ import annotations

import json
import os

import pytest

from terradyn.cli.main import main

MARKER_NAME = ".terradyn-output"  # terradyn.io.outputs.MARKER_NAME (imported lazily below,
# so that this file runs against the old source tree too)

SHAPE = "x_cm,z_cm\n0,0\n2,-1\n4,0\n"
SIMULATE = [
    "simulate-experiment", "demo-powder", "--attack-angles-deg", "0",
    "--intrusion-angles-deg", "90", "--repeats", "1", "--output-rate-hz", "20",
]  # fmt: skip


#: four cells: enough for a two-term fit, so that the old code got as far as writing
FITTABLE = [*SIMULATE, "--attack-angles-deg", "0,45", "--intrusion-angles-deg", "45,90"]
FIT = ["--bootstrap", "0", "--terms", "A[0,0],B[0,1]"]


def _files(folder):
    return {
        str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()
    }


def _one_error(capsys):
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("terradyn: error: "), err
    return err[0]


# ---------------------------------------------------------------- outputs vs inputs
def test_force_output_equal_to_the_shape_is_refused(tmp_path, capsys):
    """Old code: ``force --shape s.csv -o s.csv`` replaced the shape with the force table."""
    shape = tmp_path / "s.csv"
    shape.write_text(SHAPE)
    assert main(["force", "--shape", str(shape), "-o", str(shape)]) == 2
    line = _one_error(capsys)
    assert "-o/--output" in line and "--shape" in line and str(shape) in line
    assert shape.read_text() == SHAPE


def test_force_output_through_a_symlink_to_the_shape_is_refused(tmp_path, capsys):
    """Old code: an output that is a symlink to the shape overwrote the shape."""
    shape = tmp_path / "s.csv"
    shape.write_text(SHAPE)
    (tmp_path / "out").mkdir()
    link = tmp_path / "out" / "forces.csv"
    link.symlink_to(shape)
    assert main(["force", "--shape", str(shape), "-o", str(link)]) == 2
    assert "--shape" in _one_error(capsys)
    assert shape.read_text() == SHAPE and link.is_symlink()


def test_force_plot_equal_to_output_is_refused(tmp_path, capsys):
    """Old code: ``force -o p.png --plot p.png``: one output overwrote the other (exit 0)."""
    target = tmp_path / "p.png"
    assert main(["force", "-o", str(target), "--plot", str(target)]) == 2
    line = _one_error(capsys)
    assert "-o/--output" in line and "--plot" in line and str(target) in line
    assert list(tmp_path.iterdir()) == []


def test_fit_output_equal_to_the_dataset_manifest_is_refused(tmp_path, capsys):
    """Old code: ``fit plates/ -o plates/manifest.csv`` replaced the manifest with the law."""
    plates = tmp_path / "plates"
    assert main([*FITTABLE, "-o", str(plates)]) == 0
    before = _files(plates)
    capsys.readouterr()
    assert main(["fit", str(plates), "-o", str(plates / "manifest.csv"), *FIT]) == 2
    line = _one_error(capsys)
    assert "-o/--output" in line and "DATA" in line and "manifest.csv" in line
    assert _files(plates) == before


def test_fit_output_equal_to_a_trial_file_is_refused(tmp_path, capsys):
    """Old code: ``-o plates/<trial>.csv`` replaced a trial file of the dataset."""
    plates = tmp_path / "plates"
    assert main([*FITTABLE, "-o", str(plates)]) == 0
    trial = sorted(p for p in plates.glob("*.csv") if p.name != "manifest.csv")[0]
    before = _files(plates)
    capsys.readouterr()
    assert main(["fit", str(plates), "-o", str(trial), *FIT]) == 2
    assert trial.name in _one_error(capsys)
    assert _files(plates) == before


def test_check_outputs_names_both_options():
    """The shared check (new in issue 10): equal outputs are refused naming both options."""
    from terradyn.io.outputs import OutputError, check_outputs

    with pytest.raises(OutputError, match=r"^-o, --figure: both write a\.png; give each"):
        check_outputs({"-o": "a.png", "--figure": "./a.png", "--none": None})
    check_outputs({"-o": "a.png", "--figure": "b.png"}, {"--shape": "missing.csv"})


# ---------------------------------------------------------------- --overwrite
def test_overwrite_refuses_a_folder_terradyn_did_not_write(tmp_path, capsys):
    """Old code: ``simulate-experiment -o DIR --overwrite`` deleted every file in DIR."""
    folder = tmp_path / "mine"
    folder.mkdir()
    (folder / "thesis.tex").write_text("years of work")
    assert main([*SIMULATE, "-o", str(folder), "--overwrite"]) == 2
    line = _one_error(capsys)
    assert str(folder) in line and "not written by terradyn" in line
    assert _files(folder) == {"thesis.tex": b"years of work"}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mine"]


def test_overwrite_replaces_only_the_files_terradyn_wrote(tmp_path, capsys):
    """Old code: a file the user added to a dataset folder was deleted by --overwrite."""
    folder = tmp_path / "plates"
    assert main([*SIMULATE, "-o", str(folder)]) == 0
    (folder / "notes.txt").write_text("mine")
    assert main([*SIMULATE, "-o", str(folder), "--overwrite", "--seed", "3"]) == 0
    assert (folder / "notes.txt").read_text() == "mine"
    marker = json.loads((folder / MARKER_NAME).read_text())
    assert marker["command"] == "simulate-experiment" and "manifest.csv" in marker["files"]
    assert "version" in marker
    assert "notes.txt" not in json.loads((folder / MARKER_NAME).read_text())["files"]
    names = {p.name for p in folder.iterdir()}
    assert names == {*marker["files"], MARKER_NAME, "notes.txt"}
    assert not [p for p in tmp_path.rglob(".*tmp*")]


def test_overwrite_never_replaces_a_file_with_a_folder(tmp_path, capsys):
    """Old code: ``-o file.csv --overwrite`` replaced the file with a dataset folder."""
    target = tmp_path / "file.csv"
    target.write_text("a,b\n1,2\n")
    assert main([*SIMULATE, "-o", str(target), "--overwrite"]) == 2
    line = _one_error(capsys)
    assert "file.csv" in line and "never replaces a file with a folder" in line
    assert target.read_text() == "a,b\n1,2\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file.csv"]


def test_overwrite_of_the_current_folder_is_one_line_not_a_crash(tmp_path, capsys, monkeypatch):
    """Old code: ``-o . --overwrite`` crashed with a traceback (renaming the cwd)."""
    (tmp_path / "data.csv").write_text("mine")
    monkeypatch.chdir(tmp_path)
    assert main([*SIMULATE, "-o", ".", "--overwrite"]) == 2
    assert "not written by terradyn" in _one_error(capsys)
    assert _files(tmp_path) == {"data.csv": b"mine"}


def test_overwrite_of_the_current_folder_written_by_terradyn(tmp_path, capsys, monkeypatch):
    """Old code: the same crash in a dataset folder terradyn wrote (now: its files replaced)."""
    assert main([*SIMULATE, "-o", str(tmp_path / "d")]) == 0
    monkeypatch.chdir(tmp_path / "d")
    (tmp_path / "d" / "notes.txt").write_text("mine")
    assert main([*SIMULATE, "-o", ".", "--overwrite", "--seed", "4"]) == 0
    assert (tmp_path / "d" / "notes.txt").read_text() == "mine"
    assert (tmp_path / "d" / "manifest.csv").is_file()


# ---------------------------------------------------------------- report folders
def test_a_report_never_replaces_a_file_terradyn_did_not_write(tmp_path, capsys):
    """Old code: ``compare -o DIR`` replaced the user's own scaled_coefficients.csv."""
    folder = tmp_path / "cmp"
    folder.mkdir()
    (folder / "scaled_coefficients.csv").write_text("mine")
    assert main(["compare", "li2013-generic", "glass-beads", "-o", str(folder)]) == 2
    line = _one_error(capsys)
    assert "-o/--output" in line and "scaled_coefficients.csv" in line
    assert _files(folder) == {"scaled_coefficients.csv": b"mine"}
    (folder / "scaled_coefficients.csv").unlink()
    (folder / "notes.txt").write_text("mine")
    assert main(["compare", "li2013-generic", "glass-beads", "-o", str(folder)]) == 0
    from terradyn.cli.commands.compare import REPORT_FILES

    written = {p.name for p in folder.iterdir()} - {MARKER_NAME, "notes.txt"}
    assert written == set(REPORT_FILES)  # the names checked before drawing are those written
    assert main(["compare", "li2013-generic", "poppy-cp", "-o", str(folder)]) == 0  # its own
    assert (folder / "notes.txt").read_text() == "mine"


def test_report_temporaries_are_inside_the_folder_and_cleaned(tmp_path):
    """Old code: a killed ``fit --report rep`` left ``.rep.*.tmp`` beside the folder for good;
    now the temporary is inside the folder and the next run removes it."""
    from terradyn.io.outputs import output_folder

    report = tmp_path / "rep"
    with output_folder(report, command="fit") as temporary:
        (temporary / "a.txt").write_text("1")
    assert temporary.parent == report
    stale = report / ".terradyn-tmp-killed.tmp"
    stale.mkdir()
    (stale / "half.png").write_bytes(b"half")
    with output_folder(report, command="fit") as temporary:
        (temporary / "a.txt").write_text("2")
    assert sorted(p.name for p in report.iterdir()) == [MARKER_NAME, "a.txt"]
    assert (report / "a.txt").read_text() == "2"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rep"]


KILLED_IN_REPORT = """
import os, sys
from terradyn.cli.commands import fit
from terradyn.cli.main import main

def killed(folder, data, table, fit_result, settings):
    table.save(folder / "alpha_table.csv")  # the report half written (figures next) ...
    (folder / "raw_forces.png").write_bytes(b"half a figure")
    os._exit(9)  # ... when a kill -9 comes: no finally block runs

fit._write_report = killed
main(sys.argv[1:])
"""


def test_a_killed_fit_report_leaves_no_temporary_after_the_next_run(tmp_path, capsys):
    """Old code: a ``fit --report rep`` killed while writing left ``.rep.*.tmp`` beside
    the report, and it stayed there after the next, successful run."""
    import subprocess
    import sys
    from pathlib import Path

    plates = tmp_path / "plates"
    assert main([*FITTABLE, "-o", str(plates)]) == 0
    fit = ["fit", str(plates), "-o", str(tmp_path / "law.json"), "--report",
           str(tmp_path / "rep"), *FIT]  # fmt: skip
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).resolve().parents[1] / "src"))
    killed = subprocess.run(
        [sys.executable, "-c", KILLED_IN_REPORT, *fit], env=env, capture_output=True, check=False
    )
    assert killed.returncode == 9, killed.stderr
    assert main(fit) == 0, capsys.readouterr().err
    hidden = [str(p) for p in tmp_path.rglob(".*") if p.name != MARKER_NAME]
    assert hidden == []
    from terradyn.cli.commands.fit import REPORT_FILES

    written = {p.name for p in (tmp_path / "rep").iterdir()} - {MARKER_NAME}
    assert written == set(REPORT_FILES)  # the names checked before the fit are those written
    (tmp_path / "rep" / "mine.txt").write_text("mine")
    (tmp_path / "rep" / "residuals.png").unlink()
    (tmp_path / "rep" / "residuals.png").write_bytes(b"mine")  # not terradyn's any more
    marker = tmp_path / "rep" / MARKER_NAME
    marker.write_text(marker.read_text().replace("residuals.png", "elsewhere.png"))
    assert main(fit) == 2
    assert "residuals.png" in _one_error(capsys)
    assert (tmp_path / "rep" / "residuals.png").read_bytes() == b"mine"


def test_land_refuses_an_output_that_is_its_input(tmp_path, capsys):
    """Regression (issue 10): `land --figure` (or `--history-csv`) equal to the pad's
    profile CSV or to another output was written over; now one line, exit 2, nothing
    written."""
    from terradyn.cli.main import main

    profile = tmp_path / "pad.csv"
    profile.write_text("x_cm,z_cm\n0,0\n10,0\n10,1\n0,1\n", encoding="utf-8")
    before = profile.read_bytes()
    code = main(["land", "--pad", "profile", "--profile-csv", str(profile), "--mass-kg", "10",
                 "--speed-m-per-s", "0.5", "--history-csv", str(profile)])  # fmt: skip
    err = capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert "--history-csv" in err and "--profile-csv" in err
    assert profile.read_bytes() == before
    code = main(
        [
            "land",
            "--mass-kg",
            "10",
            "--speed-m-per-s",
            "0.5",
            "--history-csv",
            str(tmp_path / "h.png"),
            "--figure",
            str(tmp_path / "h.png"),
        ]
    )
    err = capsys.readouterr().err
    assert code == 2 and "--figure" in err and "--history-csv" in err
    assert not (tmp_path / "h.png").exists()
