"""The plate-experiment reader: a good folder, and every refusal (file and line named)."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

import terradyn as td
from terradyn.experiments import DroppedRowsWarning, ExperimentFileError

MANIFEST = (
    "# synthetic: true\n"
    "trial_id,file,kind,beta_deg,gamma_deg,speed_cm_s,plate_length_cm,plate_width_cm,repeat\n"
    "p1,p1.csv,plate,30,90,1,2.5,3.8,1\n"
    "rod,rod.csv,rod-only,30,90,1,,,1\n"
)
# hand-made: Fz = 2 + 10 t [N], Fx = -t [N]; time in ms in the rod file
PLATE = "time_s,fx_N,fz_N\n0.0,0.0,2.0\n0.5,-0.5,7.0\n1.0,-1.0,12.0\n1.5,-1.5,17.0\n"
ROD = "time_ms,fx_N,fz_mN\n0,0,0\n1000,-0.1,200\n2000,-0.2,400\n"


def write_folder(folder, manifest=MANIFEST, plate=PLATE, rod=ROD, extra=None):
    folder.mkdir(exist_ok=True)
    (folder / "manifest.csv").write_text(manifest)
    (folder / "p1.csv").write_text(plate)
    (folder / "rod.csv").write_text(rod)
    for name, text in (extra or {}).items():
        (folder / name).write_text(text)
    return folder


def refused(folder, file_name, line, fragment, **options):
    with pytest.raises(ExperimentFileError) as info:
        td.experiments.read(folder, **options)
    message = str(info.value)
    where = f"{file_name}:{line}:" if line is not None else f"{file_name}:"
    assert where in message, message
    assert re.search(fragment, message), message
    return message


def test_reads_a_good_folder_in_si_units(tmp_path):
    data = td.experiments.read(write_folder(tmp_path / "d"))
    assert len(data.trials) == 2 and data.synthetic
    plate, rod = data.trial("p1"), data.trial("rod")
    assert plate.kind == "plate" and rod.kind == "rod-only"
    assert plate.attack_angle == pytest.approx(math.radians(30))
    assert plate.intrusion_angle == pytest.approx(math.pi / 2)
    assert plate.speed == pytest.approx(0.01)  # 1 cm/s
    assert plate.plate_area == pytest.approx(0.025 * 0.038)
    np.testing.assert_allclose(rod.time, [0.0, 1.0, 2.0])  # ms -> s
    np.testing.assert_allclose(rod.force[:, 1], [0.0, 0.2, 0.4])  # mN -> N
    # depth from time: 0 + 1 cm/s * sin(90 deg) * t
    np.testing.assert_allclose(plate.depths(), [0.0, 0.005, 0.01, 0.015])
    assert data.rods_for(plate) == (rod,)
    assert len(data.sha256) == 64
    with pytest.raises(ValueError, match="read-only"):
        plate.force[0, 0] = 1.0


def test_hash_changes_with_any_byte(tmp_path):
    first = td.experiments.read(write_folder(tmp_path / "a")).sha256
    second = td.experiments.read(write_folder(tmp_path / "b", plate=PLATE + "2.0,-2,22\n")).sha256
    assert first != second


def test_depth_column_is_used_and_converted(tmp_path):
    plate = "time_s,fx_N,fz_N,depth_mm\n0,0,1,10\n1,0,2,20\n2,0,3,30\n"
    data = td.experiments.read(write_folder(tmp_path / "d", plate=plate))
    np.testing.assert_allclose(data.trial("p1").depths(), [0.01, 0.02, 0.03])


def test_missing_trial_column(tmp_path):
    folder = write_folder(tmp_path / "d", plate="time_s,fx_N\n0,1\n1,2\n")
    refused(folder, "p1.csv", 1, r"missing column fz_<unit>")


def test_missing_manifest_column(tmp_path):
    manifest = MANIFEST.replace(",repeat\n", "\n").replace(",1\n", "\n")
    refused(write_folder(tmp_path / "d", manifest=manifest), "manifest.csv", 2, "'repeat'")


def test_non_numeric_value(tmp_path):
    plate = PLATE.replace("7.0", "seven")
    refused(write_folder(tmp_path / "d", plate=plate), "p1.csv", 3, r"non-numeric value 'seven'")


def test_non_numeric_manifest_value(tmp_path):
    manifest = MANIFEST.replace("plate,30,90", "plate,thirty,90")
    refused(write_folder(tmp_path / "d", manifest=manifest), "manifest.csv", 3, "'beta_deg'")


def test_non_finite_value(tmp_path):
    plate = PLATE.replace("12.0", "inf")
    refused(write_folder(tmp_path / "d", plate=plate), "p1.csv", 4, "non-finite")


def test_non_monotonic_time(tmp_path):
    plate = "time_s,fx_N,fz_N\n0,0,1\n1,0,2\n1,0,3\n2,0,4\n"
    refused(write_folder(tmp_path / "d", plate=plate), "p1.csv", 4, "not strictly increasing")


def test_unknown_unit_in_trial_file(tmp_path):
    plate = PLATE.replace("fz_N", "fz_lbf")
    refused(write_folder(tmp_path / "d", plate=plate), "p1.csv", 1, r"unknown unit 'lbf'")


def test_unknown_unit_in_manifest(tmp_path):
    manifest = MANIFEST.replace("speed_cm_s", "speed_furlong_s")
    refused(write_folder(tmp_path / "d", manifest=manifest), "manifest.csv", 2, "unknown unit")


def test_angle_in_radians_is_an_unknown_unit(tmp_path):
    manifest = MANIFEST.replace("beta_deg", "beta_rad")
    refused(write_folder(tmp_path / "d", manifest=manifest), "manifest.csv", 2, "beta")


def test_plate_trial_without_rod_only_run(tmp_path):
    manifest = MANIFEST.replace("rod,rod.csv,rod-only,30,90", "rod,rod.csv,rod-only,0,90")
    refused(write_folder(tmp_path / "d", manifest=manifest), "manifest.csv", 3, "no rod-only run")


def test_duplicate_trial_id(tmp_path):
    manifest = MANIFEST + "p1,p2.csv,plate,30,90,1,2.5,3.8,2\n"
    folder = write_folder(tmp_path / "d", manifest=manifest, extra={"p2.csv": PLATE})
    refused(folder, "manifest.csv", 5, r"duplicate trial_id 'p1' \(first at line 3\)")


def test_duplicate_file(tmp_path):
    manifest = MANIFEST + "p2,p1.csv,plate,30,90,1,2.5,3.8,2\n"
    refused(write_folder(tmp_path / "d", manifest=manifest), "manifest.csv", 5, "duplicate file")


def test_duplicate_trial_same_angles_and_repeat(tmp_path):
    manifest = MANIFEST + "p2,p2.csv,plate,30,90,1,2.5,3.8,1\n"
    folder = write_folder(tmp_path / "d", manifest=manifest, extra={"p2.csv": PLATE})
    refused(folder, "manifest.csv", 5, "duplicate trial: plate repeat 1")


def test_unknown_kind(tmp_path):
    manifest = MANIFEST.replace("rod-only", "rod_only")
    refused(write_folder(tmp_path / "d", manifest=manifest), "manifest.csv", 4, "unknown kind")


def test_missing_trial_file(tmp_path):
    folder = write_folder(tmp_path / "d")
    (folder / "rod.csv").unlink()
    refused(folder, "manifest.csv", 4, "'rod.csv' does not exist")


def test_angle_out_of_range(tmp_path):
    manifest = MANIFEST.replace("plate,30,90", "plate,30,120")
    refused(
        write_folder(tmp_path / "d", manifest=manifest), "manifest.csv", 3, r"outside \[-90, 90\]"
    )


def test_drag_needs_its_depth(tmp_path):
    manifest = MANIFEST.replace(",30,90,", ",30,0,")
    refused(write_folder(tmp_path / "d", manifest=manifest), "manifest.csv", 3, "drag_depth")


def test_wrong_field_count(tmp_path):
    plate = PLATE + "2.0,1\n"
    refused(write_folder(tmp_path / "d", plate=plate), "p1.csv", 6, "expected 3 fields, got 2")


def test_half_a_depth_window(tmp_path):
    manifest = MANIFEST.replace(",repeat\n", ",repeat,depth_min_cm\n").replace(",1\n", ",1,3\n")
    refused(write_folder(tmp_path / "d", manifest=manifest), "manifest.csv", 3, "both")


def test_nan_rows_are_dropped_with_a_warning_listing_them(tmp_path):
    plate = "time_s,fx_N,fz_N\n0,0,1\n0.5,,2\n1,0,3\nnan,0,4\n2,0,5\n"
    folder = write_folder(tmp_path / "d", plate=plate)
    with pytest.warns(DroppedRowsWarning, match=r"p1.csv: dropped 2 row\(s\) .* lines 3, 5"):
        data = td.experiments.read(folder)
    trial = data.trial("p1")
    np.testing.assert_allclose(trial.time, [0.0, 1.0, 2.0])
    np.testing.assert_allclose(trial.force[:, 1], [1.0, 3.0, 5.0])
    assert trial.dropped_lines == (3, 5)


def test_nan_rows_refused_on_request(tmp_path):
    plate = "time_s,fx_N,fz_N\n0,0,1\n0.5,NaN,2\n1,0,3\n"
    refused(write_folder(tmp_path / "d", plate=plate), "p1.csv", 3, "missing value", nan="refuse")


def test_bad_nan_option_and_missing_folder(tmp_path):
    with pytest.raises(ValueError, match="nan: expected one of"):
        td.experiments.read(tmp_path, nan="ignore")
    with pytest.raises(FileNotFoundError, match="does not exist"):
        td.experiments.read(tmp_path / "nowhere")
    with pytest.raises(FileNotFoundError, match="manifest"):
        td.experiments.read(tmp_path)


def test_comments_and_blank_lines_keep_line_numbers(tmp_path):
    plate = "# logger v2\n\ntime_s,fx_N,fz_N\n0,0,1\n1,0,x\n"
    refused(write_folder(tmp_path / "d", plate=plate), "p1.csv", 5, "non-numeric value 'x'")


@pytest.mark.parametrize(
    ("plate", "line", "fragment"),
    [
        # an extra field in an unused position: loadtxt(usecols=...) would accept it
        (PLATE + "2.0,-2.0,22.0,9\n", 6, "expected 3 fields, got 4"),
        # a missing field of an unused (ignored) column
        ("time_s,fx_N,fz_N,torque_Nm\n0,0,1,0\n1,0,2\n2,0,3,0\n", 3, "expected 4 fields, got 3"),
        # inline '#' text: loadtxt(comments='#') would strip it
        (PLATE + "2.0,-2.0,22.0 # sensor saturated\n", 6, "non-numeric value"),
    ],
)
def test_fast_path_does_not_accept_malformed_rows(tmp_path, plate, line, fragment):
    refused(write_folder(tmp_path / "d", plate=plate), "p1.csv", line, fragment)


def test_clean_files_take_the_fast_path_with_the_careful_paths_values(tmp_path, monkeypatch):
    from terradyn.experiments import reader

    folder = write_folder(tmp_path / "d", plate="# logger\n" + PLATE.replace("\n0.5", "\n\n0.5"))
    taken = []
    fast = reader._read_clean

    def spy(*args):
        result = fast(*args)
        taken.append(result is not None)
        return result

    monkeypatch.setattr(reader, "_read_clean", spy)
    quick = td.experiments.read(folder)
    assert taken == [True, True]
    monkeypatch.setattr(reader, "_read_clean", lambda *args: None)  # careful path only
    careful = td.experiments.read(folder)
    for a, b in zip(quick.trials, careful.trials, strict=True):
        np.testing.assert_array_equal(a.time, b.time)
        np.testing.assert_array_equal(a.force, b.force)
    np.testing.assert_allclose(quick.trial("p1").force[:, 1], [2.0, 7.0, 12.0, 17.0])
