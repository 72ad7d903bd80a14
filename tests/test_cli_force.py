"""The core CLI: terradyn materials, force and plot-law, with every user error."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from terradyn.cli.main import main


def run(capsys, *argv):
    code = main(list(argv))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def read_csv(path):
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


def test_materials_lists_every_preset_with_source(capsys):
    code, out, _ = run(capsys, "materials")
    assert code == 0
    for name in ("li2013-generic", "poppy-lp", "poppy-cp", "glass-beads", "demo-powder"):
        assert name in out
    assert "Science 339:1408" in out


def test_force_plate_straight_down_matches_hand_calculation(capsys, tmp_path):
    # 2.5 cm plate x 3.8 cm width at 5 cm under the generic law (1 N/cm^3):
    # Fz = 1e6 N/m^3 * (0.025 * 0.038) m^2 * 0.05 m = 47.5 N (Li 2013, A+B sum = 1)
    out_csv = tmp_path / "plate.csv"
    code, out, err = run(
        capsys,
        "force",
        "--shape",
        "plate",
        "--width-cm",
        "3.8",
        "--intrusion-angle-deg",
        "90",
        "--depth-cm",
        "5",
        "-o",
        str(out_csv),
    )
    assert code == 0, err
    rows = read_csv(out_csv)
    assert len(rows) == 101
    assert float(rows[-1]["depth_m"]) == pytest.approx(0.05)
    assert float(rows[-1]["fz_N"]) == pytest.approx(47.5, rel=1e-9)
    assert abs(float(rows[-1]["fx_N"])) < 1e-9
    assert "Fz = 47.5 N" in out


def test_force_from_csv_shape_in_cm_with_plot(capsys, tmp_path):
    shape = tmp_path / "square.csv"
    shape.write_text("x_cm,z_cm\n0,0\n2,0\n2,2\n0,2\n")
    out_csv, png = tmp_path / "f.csv", tmp_path / "f.png"
    code, _, err = run(
        capsys,
        "force",
        "--shape",
        str(shape),
        "--intrusion-angle-deg",
        "90",
        "--depth-cm",
        "3",
        "--width-cm",
        "1",
        "-o",
        str(out_csv),
        "--plot",
        str(png),
    )
    assert code == 0, err
    # only the 2 cm bottom leads when pushed straight down: Fz = 1e6 * (0.02*0.01) * 0.03 = 6 N
    assert float(read_csv(out_csv)[-1]["fz_N"]) == pytest.approx(6.0, rel=1e-9)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_force_with_material_json(capsys, tmp_path):
    import terradyn as td

    path = tmp_path / "beads.json"
    td.materials.save(td.materials.get("li2013-generic", zeta=0.33), path)
    out_csv = tmp_path / "f.csv"
    code, _, err = run(
        capsys, "force", "--material", str(path), "--width-cm", "3.8", "-o", str(out_csv)
    )
    assert code == 0, err
    assert float(read_csv(out_csv)[-1]["fz_N"]) == pytest.approx(0.33 * 47.5, rel=1e-9)


def test_no_shadowing_changes_u_profile_sideways(capsys, tmp_path):
    on, off = tmp_path / "on.csv", tmp_path / "off.csv"
    assert (
        run(capsys, "force", "--shape", "u-profile", "--intrusion-angle-deg", "0", "-o", str(on))[0]
        == 0
    )
    assert (
        run(
            capsys,
            "force",
            "--shape",
            "u-profile",
            "--intrusion-angle-deg",
            "0",
            "--no-shadowing",
            "-o",
            str(off),
        )[0]
        == 0
    )
    # without shadowing the inner face of the trailing arm drags too: more drag (Fx more negative)
    assert float(read_csv(off)[-1]["fx_N"]) < float(read_csv(on)[-1]["fx_N"]) < 0


def test_plot_law_writes_png(capsys, tmp_path):
    png = tmp_path / "law.png"
    code, _out, err = run(capsys, "plot-law", "poppy-cp", "-o", str(png), "--resolution", "11")
    assert code == 0, err
    assert png.read_bytes()[:4] == b"\x89PNG"


BAD = [
    (["--intrusion-angle-deg", "95"], "--intrusion-angle-deg: expected a value in [-90, 90]"),
    (["--intrusion-angle-deg", "nan"], "--intrusion-angle-deg: expected a finite number"),
    (["--depth-cm", "0"], "--depth-cm: expected a positive depth"),
    (["--width-cm", "-1"], "--width-cm: expected a positive width"),
    (["--steps", "1"], "--steps: expected at least 2"),
    (["--shape", "hexagon"], "--shape: unknown shape 'hexagon'"),
    (["--material", "sand"], "--material: 'sand' is neither a JSON file nor one of"),
    (["--material", "missing.json"], "material file missing.json does not exist"),
]


@pytest.mark.parametrize(("extra", "message"), BAD)
def test_force_bad_input_is_one_line_exit_2_no_file(capsys, tmp_path, extra, message):
    out_csv = tmp_path / "out.csv"
    code, _out, err = run(capsys, "force", *extra, "-o", str(out_csv))
    assert code == 2
    assert message in err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert not out_csv.exists()
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ("x,z\n0,0\n1,1\n", "expected 'x_<unit>,z_<unit>'"),
        ("x_in,z_in\n0,0\n1,1\n", "unknown or mixed units"),
        ("x_cm,z_mm\n0,0\n1,1\n", "unknown or mixed units"),
        ("x_cm,z_cm\n0,0\n1,abc\n", "shape.csv:3: non-numeric value"),
        ("x_cm,z_cm\n0,0\n1\n", "shape.csv:3: expected 2 values"),
        ("x_cm,z_cm\n0,0\n1,inf\n", "shape.csv:3: non-finite value"),
        ("x_cm,z_cm\n", "no points after the header"),
        ("", "empty shape file"),
        ("x_cm,z_cm\n0,0\n1,0\n", "a closed outline needs at least 3 points"),
        ("x_cm,z_cm\n0,0\n1,1\n1,0\n0,1\n", "the outline intersects itself"),
        ("x_cm,z_cm\n0,0\n1,0\n1,0\n0,1\n", "zero-length segments between points [(1, 2)]"),
    ],
)
def test_force_bad_shape_file(capsys, tmp_path, content, message):
    shape = tmp_path / "shape.csv"
    shape.write_text(content)
    out_csv = tmp_path / "out.csv"
    code, _, err = run(capsys, "force", "--shape", str(shape), "-o", str(out_csv))
    assert code == 2
    assert message in err
    assert not out_csv.exists()


def test_bad_material_json_named_field(capsys, tmp_path):
    path = tmp_path / "bad.json"
    path.write_text(
        json.dumps(
            {
                "name": "x",
                "law": "fourier2d",
                "units": "N/in^3",
                "coefficients": {"A": {"0,0": 1.0}},
            }
        )
    )
    code, _, err = run(capsys, "force", "--material", str(path), "-o", str(tmp_path / "o.csv"))
    assert code == 2
    assert "field 'units': unknown unit 'N/in^3'" in err


def test_output_folder_refused(capsys, tmp_path):
    code, _, err = run(capsys, "force", "-o", str(tmp_path))
    assert code == 2 and "is a folder" in err


def test_python_dash_m_runs(tmp_path):
    import os
    import subprocess
    import sys
    from pathlib import Path

    env = dict(os.environ, PYTHONPATH=str(Path(__file__).resolve().parents[1] / "src"))
    result = subprocess.run(
        [sys.executable, "-m", "terradyn", "--help"],
        capture_output=True,
        text=True,
        env=env,
        check=False,
    )
    assert result.returncode == 0
    for command in ("materials", "force", "plot-law"):
        assert command in result.stdout


def test_import_does_not_import_matplotlib():
    import subprocess
    import sys

    code = "import sys, terradyn; print('matplotlib' in sys.modules)"
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    )
    assert result.stdout.strip() == "False"
    assert np.isfinite(1.0)
