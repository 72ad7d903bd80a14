"""Datasets stay in their folder (issue 10), extraction experiments, data without rod runs."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import terradyn as td
from terradyn.cli.main import main
from terradyn.experiments import ExperimentFileError

HEADER = "trial_id,file,kind,beta_deg,gamma_deg,speed_cm_s,plate_length_cm,plate_width_cm,repeat\n"
PLATE = "time_s,fx_N,fz_N\n0.0,0.0,2.0\n0.5,-0.5,7.0\n1.0,-1.0,12.0\n1.5,-1.5,17.0\n"
ROD = "time_s,fx_N,fz_N\n0,0,0\n2,-0.1,0.2\n"
SECRET = "root:x:0:0:SECRET-TOKEN-4242"


def folder_with(tmp_path, rows, *, files=None):
    folder = tmp_path / "plates"
    folder.mkdir()
    (folder / "manifest.csv").write_text(HEADER + "".join(rows))
    (folder / "p1.csv").write_text(PLATE)
    (folder / "rod.csv").write_text(ROD)
    for name, text in (files or {}).items():
        (folder / name).write_text(text)
    return folder


@pytest.fixture
def outside(tmp_path):
    """A foreign file outside the dataset folder whose first line is a secret."""
    path = tmp_path / "elsewhere" / "passwd"
    path.parent.mkdir()
    path.write_text(SECRET + "\nsecond line\n")
    return path


def refused(folder, line, fragment):
    with pytest.raises(ExperimentFileError) as info:
        td.experiments.read(folder)
    message = str(info.value)
    assert f"manifest.csv:{line}:" in message, message
    assert fragment in message, message
    assert "SECRET" not in message, message
    return message


ROD_ROW = "rod,rod.csv,rod-only,0,90,1,,,1\n"


def test_an_absolute_path_is_refused_naming_the_line(tmp_path, outside):
    folder = folder_with(tmp_path, [f"p1,{outside},plate,0,90,1,2.5,3.8,1\n", ROD_ROW])
    refused(folder, 2, "is an absolute path")


def test_dot_dot_out_of_the_folder_is_refused(tmp_path, outside):
    folder = folder_with(tmp_path, ["p1,../elsewhere/passwd,plate,0,90,1,2.5,3.8,1\n", ROD_ROW])
    refused(folder, 2, "resolves outside the dataset folder")


def test_a_symlink_out_never_has_its_content_quoted(tmp_path, outside):
    # today the reader follows the link and refuses the foreign header, quoting its first line
    folder = folder_with(tmp_path, ["p1,link.csv,plate,0,90,1,2.5,3.8,1\n", ROD_ROW])
    (folder / "link.csv").symlink_to(outside)
    refused(folder, 2, "resolves outside the dataset folder")
    # the same through the CLI: one line, exit 2, no secret
    assert main(["fit", str(folder), "-o", str(tmp_path / "law.json")]) == 2


def test_a_symlinked_manifest_out_is_refused_unread(tmp_path, outside):
    folder = tmp_path / "plates"
    folder.mkdir()
    (folder / "manifest.csv").symlink_to(outside)
    with pytest.raises(ExperimentFileError) as info:
        td.experiments.read(folder)
    assert "outside the dataset folder" in str(info.value)
    assert "SECRET" not in str(info.value)


def test_the_cli_refusal_does_not_quote_the_foreign_file(tmp_path, outside, capsys):
    folder = folder_with(tmp_path, ["p1,link.csv,plate,0,90,1,2.5,3.8,1\n", ROD_ROW])
    (folder / "link.csv").symlink_to(outside)
    capsys.readouterr()
    assert main(["fit", str(folder), "-o", str(tmp_path / "law.json")]) == 2
    err = capsys.readouterr().err
    assert "SECRET" not in err and "outside the dataset folder" in err
    assert not (tmp_path / "law.json").exists()


def test_the_same_file_written_twice_is_a_duplicate(tmp_path):
    folder = folder_with(tmp_path, ["p1,./p1.csv,plate,0,90,1,2.5,3.8,1\n",
                                    "p2,p1.csv,plate,0,90,1,2.5,3.8,2\n", ROD_ROW])  # fmt: skip
    message = refused(folder, 3, "duplicate file 'p1.csv'")
    assert "the same file as './p1.csv'" in message


def test_a_symlink_inside_the_folder_is_followed_and_compared_resolved(tmp_path):
    folder = folder_with(tmp_path, ["p1,alias.csv,plate,0,90,1,2.5,3.8,1\n",
                                    "p2,p1.csv,plate,0,90,1,2.5,3.8,2\n", ROD_ROW])  # fmt: skip
    (folder / "alias.csv").symlink_to(folder / "p1.csv")
    refused(folder, 3, "duplicate file 'p1.csv'")
    # listed once, a link that stays inside is read
    (folder / "manifest.csv").write_text(HEADER + "p1,alias.csv,plate,0,90,1,2.5,3.8,1\n" + ROD_ROW)
    assert len(td.experiments.read(folder).plates()) == 1


# ------------------------------------------------------------ extraction (gamma < 0)


def test_the_reader_accepts_extraction_and_refuses_beyond_minus_90(tmp_path):
    # a plate pulled up at gamma = -90 deg from 10 cm: depth = 0.1 - 0.01 t [m]
    rows = ["p1,p1.csv,plate,0,-90,1,2.5,3.8,1,10\n", "rod,rod.csv,rod-only,0,-90,1,,,1,10\n"]
    folder = tmp_path / "up"
    folder.mkdir()
    (folder / "manifest.csv").write_text(HEADER.strip() + ",start_depth_cm\n" + "".join(rows))
    (folder / "p1.csv").write_text(PLATE)
    (folder / "rod.csv").write_text(ROD)
    data = td.experiments.read(folder)
    plate = data.trial("p1")
    assert plate.intrusion_angle == pytest.approx(-math.pi / 2)
    np.testing.assert_allclose(plate.depths(), [0.1, 0.095, 0.09, 0.085])
    (folder / "manifest.csv").write_text(
        HEADER.strip() + ",start_depth_cm\n" + rows[0].replace(",-90,", ",-91,") + rows[1]
    )
    with pytest.raises(ExperimentFileError, match=r"-91 is outside \[-90, 90\]"):
        td.experiments.read(folder)


def test_virtual_round_trip_with_extraction_cells(tmp_path):
    material = td.materials.get("demo-powder")
    protocol = td.experiments.StudyProtocol(
        attack_angles=np.radians([-60, -30, 0, 30, 60, 90]),
        intrusion_angles=np.radians([-90, -45, 0, 45, 90]),
    )
    data = td.experiments.simulate_experiment(
        material, protocol=protocol, output_rate=25, noise=0.0, repeat_scatter=0.0
    )
    td.experiments.write(data, tmp_path / "plates")
    table = td.fitting.alpha_table(td.experiments.read(tmp_path / "plates"))
    extraction = table.intrusion_angle < 0
    assert extraction.sum() == 12 and len(table) == 30
    ax, az = material.alpha(table.attack_angle, table.intrusion_angle)
    np.testing.assert_allclose(table.alpha_z, az, atol=1e-3 * 1e6 * 0.01)  # 1e-5 N/cm^3
    np.testing.assert_allclose(table.alpha_x, ax, atol=1e-3 * 1e6 * 0.01)
    up = (np.abs(table.intrusion_angle + math.pi / 2) < 1e-9) & (table.attack_angle == 0.0)
    assert table.alpha_z[up][0] < 0  # a flat plate pulled straight up: the medium holds it down
    fit = td.fitting.fit_law(table, "full", bootstrap=0)
    assert fit.r_squared > 0.999999
    for term in fit.terms:
        assert fit.coefficients[term] == pytest.approx(
            material.law.coefficient(term), abs=1e-4 * 1e6
        ), term


# ------------------------------------------------------------ --no-rod


def test_data_without_rod_runs_need_no_rod_explicitly(tmp_path, capsys):
    folder = folder_with(tmp_path, ["p1,p1.csv,plate,0,90,1,2.5,3.8,1\n"])
    with pytest.raises(ExperimentFileError, match="--no-rod"):
        td.experiments.read(folder)
    assert len(td.experiments.read(folder, require_rods=False).plates()) == 1
    # CLI: a tiny folder with one long trial, fitted without rods
    long = tmp_path / "long"
    long.mkdir()
    (long / "manifest.csv").write_text(HEADER + "p1,p1.csv,plate,0,90,1,2.5,3.8,1\n"
                                       "p2,p2.csv,plate,0,90,1,2.5,3.8,2\n")  # fmt: skip
    time = np.arange(0, 15.0, 0.1)
    for name, scale in (("p1", 1.0), ("p2", 1.05)):
        fz = scale * 2.5e5 * 0.025 * 0.038 * 0.01 * time  # alpha_z = 0.25 N/cm^3
        rows = "".join(f"{t:.3f},0,{f:.6g}\n" for t, f in zip(time, fz, strict=True))
        (long / f"{name}.csv").write_text("time_s,fx_N,fz_N\n" + rows)
    table = td.fitting.alpha_table(
        td.experiments.read(long, require_rods=False), subtract_rod=False
    )
    assert table.metadata["rod_subtracted"] == "false"
    assert table.alpha_z[0] == pytest.approx(2.5e5 * 1.025, rel=1e-6)
    law = tmp_path / "law.json"
    assert main(["fit", str(long), "-o", str(law), "--terms", "A[0,0]"]) == 2  # rods required
    capsys.readouterr()
    assert main(["fit", str(long), "-o", str(law), "--terms", "A[0,0]", "--no-rod",
                 "--bootstrap", "50"]) == 0  # fmt: skip
    provenance = json.loads(law.read_text())["provenance"]
    assert provenance["rod_subtracted"] == "false"
    assert "--no-rod" in provenance["rod_subtraction"]
    assert provenance["terms"] == ["A[0,0]"]


def test_a_utf8_byte_order_mark_is_accepted_in_the_manifest_and_the_trials(tmp_path):
    """Regression (issue 10): a UTF-8 BOM (as spreadsheet programs write it) made the
    manifest's header unreadable; it is accepted in the manifest and in trial files."""
    import shutil

    import terradyn as td

    source = td.experiments.DEMO_PLATES
    folder = tmp_path / "plates"
    shutil.copytree(source, folder)
    for path in [folder / "manifest.csv", *sorted(folder.glob("b0_g90_*.csv"))]:
        path.write_bytes(b"\xef\xbb\xbf" + path.read_bytes())
    with_bom = td.experiments.read(folder)
    plain = td.experiments.read(source)
    assert len(with_bom.trials) == len(plain.trials)
    trial = next(t for t in with_bom.trials if t.trial_id.startswith("b0_g90"))
    same = next(t for t in plain.trials if t.trial_id == trial.trial_id)
    assert np.array_equal(trial.force, same.force)
