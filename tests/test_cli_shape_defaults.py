"""One set of shape defaults for ``terradyn force`` and ``terradyn validate`` (issue 10):
validating force's own output with the same shape gives R^2 = 1; a shape CSV is sampled
by default (a triangle is no longer 3 elements)."""

from __future__ import annotations

import csv

import numpy as np
import pytest

import terradyn as td
from terradyn.cli.commands import validate as validate_command
from terradyn.cli.main import main

TRIANGLE_CSV = "x_cm,z_cm\n-3,0\n0,-3\n3,0\n"


@pytest.fixture
def recorded(monkeypatch):
    """The ValidationResult of each validate run (its R^2 unrounded)."""
    results = []
    original = validate_command.validate_forces

    def recording(*args, **kwargs):
        results.append(original(*args, **kwargs))
        return results[-1]

    monkeypatch.setattr(validate_command, "validate_forces", recording)
    return results


@pytest.mark.parametrize(
    ("force_shape", "validate_shape", "gamma"),
    [
        (["--shape", "SHAPE"], ["--shape-csv", "SHAPE"], "90"),
        (["--shape", "SHAPE"], ["--shape-csv", "SHAPE"], "45"),
        (["--shape", "plate"], ["--plate-length-cm", "2.5"], "60"),
    ],
)
def test_validating_forces_own_output_gives_r_squared_one(
    tmp_path, capsys, recorded, force_shape, validate_shape, gamma
):
    # before: force took width 1 cm, one element per side and a closed outline; validate
    # 3.8 cm, 60 elements and an open polyline: R^2 = -17 on force's own curve
    shape = tmp_path / "triangle.csv"
    shape.write_text(TRIANGLE_CSV)
    curve = tmp_path / "f.csv"
    force_shape = [str(shape) if item == "SHAPE" else item for item in force_shape]
    validate_shape = [str(shape) if item == "SHAPE" else item for item in validate_shape]
    common = ["--material", "li2013-generic", "--intrusion-angle-deg", gamma]
    assert main(["force", *force_shape, *common, "--depth-cm", "4", "-o", str(curve)]) == 0
    assert main(["validate", str(curve), *validate_shape, *common]) == 0
    (result,) = recorded
    for name in ("fx", "fz"):
        if name == "fx" and gamma == "90":
            continue  # Fx = 0 throughout: R^2 is not defined
        assert abs(result.r_squared[name] - 1.0) < 1e-9, result.r_squared
    assert "R^2 = 1.0000" in capsys.readouterr().out


def test_force_samples_a_csv_triangle_by_default(tmp_path, capsys):
    # before: 3 elements whose centres sit 1.5 cm above the apex: Fz = 0 until 1.5 cm
    shape = tmp_path / "triangle.csv"
    shape.write_text(TRIANGLE_CSV)
    out = tmp_path / "f.csv"
    args = ["force", "--shape", str(shape), "--depth-cm", "0.5", "--steps", "2", "-o", str(out)]
    assert main(args) == 0
    assert "of 146 elements" in capsys.readouterr().out
    with open(out, newline="") as handle:
        fz = float(list(csv.DictReader(handle))[-1]["fz_N"])
    points = np.array([[-3.0, 0.0], [0.0, -3.0], [3.0, 0.0]]) * 0.01
    fine = td.geometry.outline(points, width=0.038, element_size=1e-5)
    law = td.materials.get("li2013-generic")
    reference = td.force_vs_depth(fine, law, intrusion_angle=np.pi / 2, depths=[0.005])
    reference = float(reference.force[0, 1])
    assert reference > 0.5
    assert fz == pytest.approx(reference, rel=0.01)


def test_shape_options_are_checked(tmp_path, capsys):
    shape = tmp_path / "triangle.csv"
    shape.write_text(TRIANGLE_CSV)
    base = ["force", "--shape", str(shape), "-o", str(tmp_path / "f.csv")]
    assert main([*base, "--elements", "2"]) == 2
    assert "--elements: expected at least 3 for a closed profile, got 2" in capsys.readouterr().err
    assert main([*base, "--element-size-mm", "0"]) == 2
    assert "--element-size-mm: expected a positive length" in capsys.readouterr().err
    assert main([*base, "--element-size-mm", "10"]) == 0
    assert "of 16 elements" in capsys.readouterr().out
