"""Every error message a user can meet in the fitting chain, one parametrised test per module:
processing (alpha_table, plate_stress), the alpha table, the manifest reader, the fit CLI
options, report_folder and read_force_curve."""

from __future__ import annotations

import dataclasses
import math
import re

import numpy as np
import pytest

import terradyn as td
from terradyn.cli.lawarg import report_folder
from terradyn.cli.main import main
from terradyn.experiments import ExperimentFileError
from terradyn.experiments.curves import read_force_curve

# ---------------------------------------------------------------- processing


def _simulate(beta_deg, gamma_deg, **options):
    protocol = td.experiments.StudyProtocol(
        attack_angles=np.radians(beta_deg), intrusion_angles=np.radians(gamma_deg), repeats=1,
        **options,
    )  # fmt: skip
    return td.experiments.simulate_experiment(
        td.materials.get("demo-powder"), protocol=protocol, output_rate=50
    )


@pytest.fixture(scope="module")
def push():
    return _simulate([0], [90])  # trials b0_g90_rod, b0_g90_r1


@pytest.fixture(scope="module")
def drag():
    return _simulate([0], [0])  # drags at 3, 6, 9 cm


def _replace_rods(data, change):
    trials = tuple(change(t) if t.kind == "rod-only" else t for t in data.trials)
    return td.experiments.ExperimentDataset(trials, data.metadata)


def _half(trial):
    keep = trial.time.size // 2
    return dataclasses.replace(trial, time=trial.time[:keep], force=trial.force[:keep])


def _reversed_depth(trial):
    return dataclasses.replace(trial, measured_depth=trial.depths()[::-1].copy())


PROCESSING = {
    "data type": (
        lambda p, d: td.fitting.alpha_table("plates"), TypeError,
        r"data: expected an ExperimentDataset, got str",
    ),
    "depth window": (
        lambda p, d: td.fitting.alpha_table(p, depth_window=(0.10, 0.05)), ValueError,
        r"depth_window: expected 0 <= shallowest < deepest \[m\], got \(0\.1, 0\.05\)",
    ),
    "steady fraction": (
        lambda p, d: td.fitting.alpha_table(d, steady_fraction=0.0), ValueError,
        r"steady_fraction: expected a value in \(0, 1\], got 0\.0",
    ),
    "no rod": (
        lambda p, d: td.fitting.alpha_table(
            td.experiments.ExperimentDataset(p.plates(), p.metadata)), ValueError,
        r"trial 'b0_g90_r1': no rod-only run at its beta, gamma",
    ),
    "rod depth not increasing": (
        lambda p, d: td.fitting.alpha_table(_replace_rods(p, _reversed_depth)), ValueError,
        r"rod-only run 'b0_g90_rod': its depth does not increase",
    ),
    "not a plate trial": (
        lambda p, d: td.fitting.plate_stress(p, "b0_g90_rod"), ValueError,
        r"trial: 'b0_g90_rod' is a rod-only run, not a plate trial",
    ),
    "too few samples": (
        lambda p, d: td.fitting.alpha_table(p, depth_window=(0.20, 0.25)), ValueError,
        r"trial 'b0_g90_r1': 0 samples between depths 20 and 25 cm, need at least 10",
    ),
    "rod does not cover the window": (
        lambda p, d: td.fitting.alpha_table(_replace_rods(p, _half)), ValueError,
        r"trial 'b0_g90_r1': rod-only run\(s\) \['b0_g90_rod'\] do not cover its depth "
        r"window 3\.\.12 cm",
    ),
    "steady state too short": (
        lambda p, d: td.fitting.alpha_table(d, steady_fraction=1e-6), ValueError,
        r"trial 'b0_g0_d3cm_r1': fewer than 2 samples in its steady state",
    ),
    "rod does not cover the steady state": (
        lambda p, d: td.fitting.alpha_table(_replace_rods(d, _half)), ValueError,
        r"trial 'b0_g0_d3cm_r1': rod-only run\(s\) \['b0_g0_d3cm_rod'\] do not cover its "
        r"steady state",
    ),
    "one drag depth": (
        lambda p, d: td.fitting.alpha_table(td.experiments.ExperimentDataset(
            tuple(t for t in d.trials if t.trial_id.startswith("b0_g0_d3cm")), d.metadata)),
        ValueError,
        r"horizontal drag repeat 1 at beta = 0 deg: trials \['b0_g0_d3cm_r1'\] cover fewer "
        r"than two drag depths",
    ),
    "no plate trials": (
        lambda p, d: td.fitting.alpha_table(td.experiments.ExperimentDataset(p.rods())),
        ValueError, r"data: the dataset has no plate trials",
    ),
    "duplicate repeat": (
        lambda p, d: td.fitting.alpha_table(td.experiments.ExperimentDataset(
            (*p.trials, dataclasses.replace(p.plates()[0], trial_id="again")))),
        ValueError, r"plate trials 'b0_g90_r1' and 'again' are both repeat 1",
    ),
}  # fmt: skip


@pytest.mark.parametrize("case", list(PROCESSING))
def test_processing_errors(push, drag, case):
    call, error, pattern = PROCESSING[case]
    with pytest.raises(error, match=pattern):
        call(push, drag)


# ---------------------------------------------------------------- alpha table

_GOOD_HEADER = "beta_deg,gamma_deg,n_trials,alpha_x_repeats_N_cm3,alpha_z_repeats_N_cm3"


def _table(beta, gamma, repeats):
    return lambda tmp: td.fitting.AlphaTable(beta, gamma, repeats)


def _csv(text):
    def call(tmp):
        path = tmp / "alpha.csv"
        path.write_text(text)
        return td.fitting.read_alpha_table(path)

    return call


TABLE = {
    "shapes": (
        _table([0.0, 1.0], [0.0], {"alpha_x": [1, 2], "alpha_z": [1, 2]}),
        r"attack_angle, intrusion_angle: expected two \(c,\) arrays, got \(2,\) and \(1,\)",
    ),
    "unknown quantity": (
        _table([0.0], [1.0], {"alpha_x": [1], "alpha_z": [1], "slope": [1]}),
        r"repeats: unknown quantities \['slope'\]; expected \['alpha_x'",
    ),
    "missing alpha_z": (
        _table([0.0], [1.0], {"alpha_x": [1]}), r"repeats: missing 'alpha_z'",
    ),
    "shape mismatch": (
        _table([0.0, 1.0], [1.0, 1.0], {"alpha_x": [[1, 2], [3, 4]], "alpha_z": [1, 2]}),
        r"repeats\['alpha_z'\]: expected shape \(2, r\) like the others, got \(2, 1\)",
    ),
    "empty cell": (
        _table([0.0], [1.0], {"alpha_x": [[np.nan]], "alpha_z": [[np.nan]]}),
        r"repeats: every cell needs at least one repeat with alpha_x and alpha_z",
    ),
    "no header": (_csv("# terradyn alpha table, version 1\n"), r"alpha\.csv: no header line"),
    "missing column": (
        _csv("beta_deg,gamma_deg,alpha_x_repeats_N_cm3\n0,90,1\n"),
        r"alpha\.csv:1: missing column 'alpha_z_repeats_N_cm3'",
    ),
    "field count": (
        _csv(f"# terradyn alpha table, version 1\n{_GOOD_HEADER}\n0,90,1,0\n"),
        r"alpha\.csv:3: expected 5 fields, got 4",
    ),
    "non-numeric": (
        _csv(f"{_GOOD_HEADER}\n0,ninety,1,0,0.25\n"), r"alpha\.csv:2: non-numeric value",
    ),
    "no cells": (_csv(f"{_GOOD_HEADER}\n"), r"alpha\.csv: the table has no cells"),
}  # fmt: skip


@pytest.mark.parametrize("case", list(TABLE))
def test_alpha_table_errors(tmp_path, case):
    call, pattern = TABLE[case]
    with pytest.raises(ValueError, match=pattern):
        call(tmp_path)


def test_alpha_table_missing_file(tmp_path):
    with pytest.raises(FileNotFoundError, match=r"alpha table .*nope\.csv does not exist"):
        td.fitting.read_alpha_table(tmp_path / "nope.csv")


# ---------------------------------------------------------------- manifest reader

HEADER = "trial_id,file,kind,beta_deg,gamma_deg,speed_cm_s,plate_length_cm,plate_width_cm,repeat"
PLATE_ROW = "p1,p1.csv,plate,30,90,1,2.5,3.8,1"
ROD_ROW = "rod,rod.csv,rod-only,30,90,1,,,1"
TRIAL = "time_s,fx_N,fz_N\n0,0,0\n1,0,1\n"


def _manifest(header=HEADER, plate=PLATE_ROW, rod=ROD_ROW):
    return "\n".join(line for line in ("# synthetic: true", header, plate, rod) if line) + "\n"


MANIFEST = {
    "empty": ("# only a comment\n", None, r"empty manifest; expected a header line"),
    "missing column": (
        _manifest(header=HEADER.replace(",repeat", ""), plate=PLATE_ROW[:-2], rod=ROD_ROW[:-2]),
        2, r"missing column 'repeat'; header is",
    ),
    "missing speed": (
        _manifest(header=HEADER.replace("speed_cm_s", "velocity")), 2,
        r"missing column speed_<unit> \(unit one of",
    ),
    "two speed columns": (
        _manifest(header=HEADER + ",speed_m_s", plate=PLATE_ROW + ",0.01", rod=ROD_ROW + ",0.01"),
        2, r"more than one column for 'speed': \['speed_cm_s', 'speed_m_s'\]",
    ),
    "unknown unit": (
        _manifest(header=HEADER.replace("speed_cm_s", "speed_in_s")), 2,
        r"column 'speed_in_s': unknown unit 'in_s'; expected one of",
    ),
    "angle unit": (
        _manifest(header=HEADER + ",beta_rad", plate=PLATE_ROW + ",0.5", rod=ROD_ROW + ",0.5"), 2,
        r"column 'beta_rad': unknown unit; angles are given in _deg",
    ),
    "field count": (
        _manifest(plate="p1,p1.csv,plate,30,90,1,2.5,3.8"), 3, r"expected 9 fields, got 8",
    ),
    "unknown kind": (
        _manifest(plate=PLATE_ROW.replace("plate,", "disc,")), 3,
        r"column 'kind': unknown kind 'disc'; expected one of",
    ),
    "empty trial_id": (
        _manifest(plate=PLATE_ROW.replace("p1,", ",", 1)), 3, r"column 'trial_id': missing value",
    ),
    "empty file": (
        _manifest(plate=PLATE_ROW.replace("p1.csv", "")), 3, r"column 'file': missing value",
    ),
    "missing number": (
        _manifest(plate=PLATE_ROW.replace(",30,", ",,")), 3, r"column 'beta_deg': missing value",
    ),
    "non-numeric": (
        _manifest(plate=PLATE_ROW.replace(",30,", ",thirty,")), 3,
        r"column 'beta_deg': non-numeric value 'thirty'",
    ),
    "non-finite": (
        _manifest(plate=PLATE_ROW.replace(",30,", ",inf,")), 3,
        r"column 'beta_deg': non-finite value 'inf'",
    ),
    "beta range": (
        _manifest(plate=PLATE_ROW.replace(",30,", ",95,")), 3,
        r"column 'beta_deg': 95 is outside \(-90, 90\]",
    ),
    "gamma range": (
        _manifest(plate=PLATE_ROW.replace(",90,", ",100,")), 3,
        r"column 'gamma_deg': 100 is outside \[-90, 90\]",
    ),
    "repeat not an integer": (
        _manifest(plate=PLATE_ROW[:-1] + "1.5"), 3,
        r"column 'repeat': expected an integer, got '1\.5'",
    ),
    "speed not positive": (
        _manifest(plate=PLATE_ROW.replace(",90,1,", ",90,0,")), 3,
        r"column 'speed_cm_s': expected a positive speed",
    ),
    "plate without size": (
        _manifest(plate=PLATE_ROW.replace("2.5", "")), 3,
        r"a plate trial needs column plate_length_<unit> with a value",
    ),
    "plate size not positive": (
        _manifest(plate=PLATE_ROW.replace("3.8", "-1")), 3,
        r"column plate_width: expected a positive length",
    ),
    "drag without depth": (
        _manifest(plate=PLATE_ROW.replace(",90,", ",0,"), rod=ROD_ROW.replace(",90,", ",0,")), 3,
        r"a horizontal drag \(gamma_deg = 0\) needs drag_depth_<unit>",
    ),
    "depth on a push": (
        _manifest(header=HEADER + ",drag_depth_cm", plate=PLATE_ROW + ",3", rod=ROD_ROW + ","),
        3, r"drag_depth is only for horizontal drags \(gamma_deg = 0\)",
    ),
    "drag depth not positive": (
        _manifest(header=HEADER + ",drag_depth_cm",
                  plate=PLATE_ROW.replace(",90,", ",0,") + ",-3",
                  rod=ROD_ROW.replace(",90,", ",0,") + ",3"),
        3, r"column drag_depth: expected a positive depth",
    ),
    "half a window": (
        _manifest(header=HEADER + ",depth_min_cm", plate=PLATE_ROW + ",3", rod=ROD_ROW + ","),
        3, r"depth window: give both depth_min and depth_max, or neither",
    ),
    "inverted window": (
        _manifest(header=HEADER + ",depth_min_cm,depth_max_cm", plate=PLATE_ROW + ",9,3",
                  rod=ROD_ROW + ",,"),
        3, r"depth window: depth_min must be below depth_max, got 0\.09, 0\.03",
    ),
    "no trials": ("# synthetic: true\n" + HEADER + "\n", None, r"the manifest lists no trials"),
    "duplicate id": (
        _manifest(rod=ROD_ROW.replace("rod,rod.csv", "p1,rod.csv")), 4,
        r"duplicate trial_id 'p1' \(first at line 3\)",
    ),
    "duplicate file": (
        _manifest(rod=ROD_ROW.replace("rod.csv", "p1.csv")), 4,
        r"duplicate file 'p1\.csv' \(first at line 3\)",
    ),
    "duplicate trial": (
        _manifest(rod=ROD_ROW + "\n" + ROD_ROW.replace("rod,rod.csv", "rod2,rod2.csv")), 5,
        r"duplicate trial: rod-only repeat 1 at the same beta, gamma \(and drag depth\) as "
        r"line 4",
    ),
    "no rod": (
        _manifest(rod=ROD_ROW.replace(",30,", ",45,")), 3,
        r"plate trial 'p1' has no rod-only run at the same beta_deg, gamma_deg",
    ),
    "missing trial file": (
        _manifest(rod=ROD_ROW.replace("rod.csv", "gone.csv")), 4,
        r"trial file 'gone\.csv' does not exist",
    ),
}  # fmt: skip


@pytest.mark.parametrize("case", list(MANIFEST))
def test_manifest_errors(tmp_path, case):
    text, line, pattern = MANIFEST[case]
    folder = tmp_path / "d"
    folder.mkdir()
    (folder / "manifest.csv").write_text(text)
    for name in ("p1.csv", "rod.csv", "rod2.csv"):
        (folder / name).write_text(TRIAL)
    with pytest.raises(ExperimentFileError) as info:
        td.experiments.read(folder)
    message = str(info.value)
    where = "manifest.csv:" if line is None else f"manifest.csv:{line}:"
    assert where in message, message
    assert re.search(pattern, message), message


def test_missing_manifest(tmp_path):
    with pytest.raises(FileNotFoundError, match=r"no manifest\.csv \(the dataset's manifest\)"):
        td.experiments.read(tmp_path)


# ---------------------------------------------------------------- fit CLI options


@pytest.fixture(scope="module")
def plates(tmp_path_factory):
    return td.experiments.write(
        _simulate([0, 45], [45, 90]), tmp_path_factory.mktemp("fit") / "plates"
    )


FIT_OPTIONS = {
    "output is a folder": (["-o", "{tmp}"], r"-o/--output: .* is a folder; expected a \.json"),
    "missing data": (["{tmp}/nowhere", "-o", "{tmp}/law.json"], r"dataset folder .* does not"),
    "inverted window": (
        ["--depth-min-cm", "12", "--depth-max-cm", "3"],
        r"depth_window: expected 0 <= shallowest < deepest",
    ),
    "steady fraction": (["--steady-fraction", "0"], r"steady_fraction: expected a value in"),
    "bootstrap": (["--bootstrap", "-1"], r"bootstrap: expected a number of resamples >= 0"),
    "terms": (["--terms", "E[0,0]"], r"not of the form"),
    "report is a file": (
        ["--report", "{tmp}/file.txt", "--terms", "A[0,0],B[0,1],C[0,1]", "--bootstrap", "0"],
        r"--report/-o: .* exists and is not a",
    ),
}  # fmt: skip


@pytest.mark.parametrize("case", list(FIT_OPTIONS))
def test_fit_cli_option_errors(plates, tmp_path, capsys, case):
    options, pattern = FIT_OPTIONS[case]
    (tmp_path / "file.txt").write_text("not a folder")
    options = [o.replace("{tmp}", str(tmp_path)) for o in options]
    if not any(o.endswith("nowhere") for o in options):
        options = [str(plates), *options]
    if "-o" not in options:
        options += ["-o", str(tmp_path / "law.json")]
    before = sorted(p.name for p in tmp_path.iterdir())
    assert main(["fit", *options]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("terradyn: error: "), err
    assert re.search(pattern, err[0]), err[0]
    assert sorted(p.name for p in tmp_path.iterdir()) == before  # nothing written


def test_fit_cli_unknown_nan_policy(plates, tmp_path, capsys):
    # main returns the exit code of a parse error too (the message is one line)
    assert main(["fit", str(plates), "-o", str(tmp_path / "law.json"), "--nan", "ignore"]) == 2
    assert "invalid choice: 'ignore'" in capsys.readouterr().err


# ---------------------------------------------------------------- report_folder


def test_report_folder_refuses_a_file(tmp_path):
    path = tmp_path / "report"
    path.write_text("mine")
    refused = pytest.raises(ValueError, match=r"--report/-o: .*report exists and is not a folder")
    with refused, report_folder(path):
        pass  # pragma: no cover
    assert path.read_text() == "mine"


def test_report_folder_leaves_the_old_folder_on_an_error(tmp_path):
    path = tmp_path / "report"
    path.mkdir()
    (path / "kept.txt").write_text("old")
    with pytest.raises(RuntimeError, match="figure failed"), report_folder(path) as folder:
        (folder / "kept.txt").write_text("new")
        raise RuntimeError("figure failed")
    assert (path / "kept.txt").read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report"]


# ---------------------------------------------------------------- read_force_curve

CURVE = {
    "empty": ("# nothing\n", None, r"empty file; expected a header depth_cm,fx_N,fz_N"),
    "missing column": ("depth_cm,fx_N\n1,0\n2,0\n", 1, r"missing column fz_<unit>"),
    "unknown unit": ("depth_in,fx_N,fz_N\n1,0,0\n", 1, r"column 'depth_in': unknown unit 'in'"),
    "field count": ("depth_cm,fx_N,fz_N\n1,0,0\n2,0\n", 3, r"expected 3 fields, got 2"),
    "non-numeric": ("depth_cm,fx_N,fz_N\n1,x,0\n", 2, r"column 'fx_N': non-numeric value 'x'"),
    "missing value": ("depth_cm,fx_N,fz_N\n1,0,\n", 2, r"column 'fz_N': missing value"),
    "non-finite": ("depth_cm,fx_N,fz_N\nnan,0,1\n", 2, r"column 'depth_cm': non-finite value"),
    "one row": ("depth_cm,fx_N,fz_N\n1,0,0\n", None, r"expected at least 2 data rows, got 1"),
}  # fmt: skip


@pytest.mark.parametrize("case", list(CURVE))
def test_read_force_curve_errors(tmp_path, case):
    text, line, pattern = CURVE[case]
    path = tmp_path / "curve.csv"
    path.write_text(text)
    with pytest.raises(ExperimentFileError) as info:
        read_force_curve(path)
    message = str(info.value)
    assert ("curve.csv:" if line is None else f"curve.csv:{line}:") in message, message
    assert re.search(pattern, message), message


def test_read_force_curve_missing_file(tmp_path):
    with pytest.raises(FileNotFoundError, match=r"force curve .*nope\.csv does not exist"):
        read_force_curve(tmp_path / "nope.csv")


def test_good_force_curve_in_si(tmp_path):
    path = tmp_path / "curve.csv"
    path.write_text("# measured\ndepth_cm,fx_mN,fz_N\n1,500,2\n2,1000,4\n")
    depth, force = read_force_curve(path)
    np.testing.assert_allclose(depth, [0.01, 0.02])
    np.testing.assert_allclose(force, [[0.5, 2.0], [1.0, 4.0]])
    assert math.isclose(force[1, 1], 4.0)
