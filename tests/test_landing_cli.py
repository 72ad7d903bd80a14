"""``terradyn land``: the README contract, outputs, --compare and one-line errors."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from terradyn.cli.main import main

SRC = str(Path(__file__).resolve().parents[1] / "src")


def _closed_form(m, g, area, v0, alpha=1.0e6):
    k = alpha * g / 9.81 * area  # li2013-generic: alpha_z(0, 90 deg) = 1 N/cm^3 at 9.81
    return (m * g + np.sqrt((m * g) ** 2 + k * m * v0**2)) / k


def test_json_contract(capsys):
    # li2013-generic was measured on Earth: carried to the Moon, its gravity is flagged
    # (issue 11 item 3, terradyn.gravity.at_gravity)
    code = main(
        [
            "land",
            "--pad",
            "disk",
            "--diameter-cm",
            "30",
            "--mass-kg",
            "100",
            "--speed-m-per-s",
            "0.5",
            "--gravity",
            "moon",
            "--material",
            "li2013-generic",
            "--no-inertia",
            "--json",
        ]
    )
    out = capsys.readouterr().out
    assert code == 0
    data = json.loads(out)
    assert out.count("\n") == 1
    area = 48 / 2 * 0.15**2 * np.sin(2 * np.pi / 48)  # default disk: 48-gon bottom
    assert data["sinkage_m"] == pytest.approx(_closed_form(100.0, 1.62, area, 0.5), rel=1e-7)
    assert data["peak_force_N"] > 0 and data["stop_time_s"] > 0
    assert data["warnings"] == [
        "gravity 1.62 m/s^2 differs from the measured 9.81 m/s^2 of li2013-generic"
    ]


def test_fast_landing_reports_the_froude_warning(capsys):
    main(
        [
            "land",
            "--diameter-cm",
            "30",
            "--mass-kg",
            "100",
            "--speed-m-per-s",
            "2",
            "--gravity",
            "moon",
            "--json",
        ]
    )
    captured = capsys.readouterr()
    data = json.loads(captured.out)
    # first the gravity of the Earth-measured law carried to the Moon (issue 11), then Fr
    assert data["warnings"][0] == (
        "gravity 1.62 m/s^2 differs from the measured 9.81 m/s^2 of li2013-generic"
    )
    assert "Fr = v^2/(g L) = 8.25" in data["warnings"][1]
    assert "terradyn: warning:" in captured.err


def test_histories_and_figure(tmp_path, capsys):
    history, figure = tmp_path / "h.csv", tmp_path / "f.png"
    code = main(
        [
            "land",
            "--diameter-cm",
            "20",
            "--mass-kg",
            "50",
            "--speed-m-per-s",
            "0.3",
            "--history-csv",
            str(history),
            "--figure",
            str(figure),
        ]
    )
    assert code == 0
    assert "sinkage" in capsys.readouterr().out
    lines = history.read_text().splitlines()
    assert lines[0].split(",")[:2] == ["time_s", "x_m"]
    assert len(lines) > 100
    assert figure.read_bytes()[:4] == b"\x89PNG"


def test_revolved_profile_csv(tmp_path, capsys):
    path = tmp_path / "flat.csv"
    path.write_text("# a flat 30 cm pad, 1 cm thick\nx_cm,z_cm\n-15,0\n15,0\n15,1\n-15,1\n")
    main(
        [
            "land",
            "--pad",
            "profile",
            "--profile-csv",
            str(path),
            "--mass-kg",
            "100",
            "--speed-m-per-s",
            "0.5",
            "--gravity",
            "moon",
            "--json",
        ]
    )
    data = json.loads(capsys.readouterr().out)
    # revolved panels have the exact circle area pi R^2
    expected = _closed_form(100.0, 1.62, np.pi * 0.15**2, 0.5)
    assert data["sinkage_m"] == pytest.approx(expected, rel=1e-7)


def test_compare_table_and_figure(tmp_path, capsys):
    table, figure = tmp_path / "t.csv", tmp_path / "c.png"
    code = main(
        [
            "land",
            "--compare",
            "--diameters-cm",
            "20,30",
            "--mass-kg",
            "100",
            "--speeds-m-per-s",
            "0.3",
            "--gravities",
            "earth,moon",
            "--table-csv",
            str(table),
            "--figure",
            str(figure),
            "--json",
        ]
    )
    assert code == 0
    rows = json.loads(capsys.readouterr().out)["rows"]
    assert len(rows) == 4
    assert len(table.read_text().splitlines()) == 5
    assert figure.stat().st_size > 0
    by = {(r["pad"], r["gravity_m_s2"]): r["sinkage_m"] for r in rows}
    assert by[("disk 30 cm", 9.81)] < by[("disk 20 cm", 9.81)]  # a larger pad sinks less


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--mass-kg", "1"], "--diameter-cm: required"),
        (["--mass-kg", "1", "--diameter-cm", "10", "--gravity", "pluto"], "unknown body"),
        (["--mass-kg", "1", "--diameter-cm", "10", "--inertia"], "--density-kg-per-m3"),
        (["--mass-kg", "1", "--diameter-cm", "10", "--material", "mud"], "--material"),
        (["--mass-kg", "0", "--diameter-cm", "10"], "mass"),
        (["--mass-kg", "1", "--diameter-cm", "10", "--angle-deg", "95"], "--angle-deg"),
        (["--mass-kg", "1", "--diameter-cm", "10", "--diameters-cm", "5"], "only with --compare"),
        (["--mass-kg", "1", "--compare"], "--compare: give footpads"),
        (["--mass-kg", "1", "--pad", "mesh", "--mesh", "nowhere.stl"], "does not exist"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(argv, message, capsys):
    assert main(["land", *argv]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err


def test_bad_profile_csv(tmp_path, capsys):
    path = tmp_path / "bad.csv"
    path.write_text("x,z\n0,0\n1,0\n1,1\n")
    assert main(["land", "--pad", "profile", "--profile-csv", str(path), "--mass-kg", "1"]) == 2
    assert "x_cm and z_cm" in capsys.readouterr().err


def test_subprocess_and_no_matplotlib_on_import():
    env = dict(os.environ, PYTHONPATH=SRC)
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "terradyn",
            "land",
            "--pad",
            "disk",
            "--diameter-cm",
            "25",
            "--mass-kg",
            "80",
            "--speed-m-per-s",
            "0.4",
            "--gravity",
            "mars",
            "--json",
        ],
        capture_output=True,
        text=True,
        env=env,
        check=True,
    )
    assert {"sinkage_m", "peak_force_N", "stop_time_s"} <= set(json.loads(out.stdout))
    check = subprocess.run(
        [sys.executable, "-c", "import sys, terradyn; print('matplotlib' in sys.modules)"],
        capture_output=True,
        text=True,
        env=env,
        check=True,
    )
    assert check.stdout.strip() == "False"
