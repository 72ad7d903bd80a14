"""terradyn force --uncertainty N: interval columns from the material's ensemble, shaded
bands in the figure, and a one-line error for a material without an ensemble."""

from __future__ import annotations

import csv
import dataclasses

import numpy as np
import pytest

import terradyn as td
from terradyn.bands import force_bands
from terradyn.cli.commands.force import builtin_shape
from terradyn.cli.main import main
from terradyn.ensemble import LawEnsemble


def _rows(path):
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


@pytest.fixture
def law_json(tmp_path, demo_powder):
    rng = np.random.default_rng(1)
    values = demo_powder.law.values * (
        1 + 0.1 * rng.standard_normal((50, demo_powder.law.values.size))
    )
    material = dataclasses.replace(
        demo_powder, name="my-powder", ensemble=LawEnsemble(demo_powder.law.terms, values, seed=1)
    )
    path = tmp_path / "law.json"
    td.materials.save(material, path)
    return path


def test_interval_columns_and_bands_figure(capsys, tmp_path, law_json):
    out, png = tmp_path / "f.csv", tmp_path / "f.png"
    argv = ["force", "--shape", "wedge", "--material", str(law_json), "--intrusion-angle-deg",
            "60", "--steps", "11", "--width-cm", "3.8", "--uncertainty", "40", "-o", str(out),
            "--plot", str(png)]  # fmt: skip
    assert main(argv) == 0, capsys.readouterr().err
    rows = _rows(out)
    names = [f"{q}_{p}" for q in ("fx_N", "fz_N", "moment_N_m") for p in ("p05", "p50", "p95")]
    assert list(rows[0])[:5] == ["depth_m", "fx_N", "fz_N", "moment_N_m", "submerged_area_m2"]
    assert list(rows[0])[5:] == names
    material = td.materials.load(law_json)
    body = builtin_shape("wedge", width=0.038)
    depths = np.array([float(r["depth_m"]) for r in rows])
    bands = force_bands(body, material, depths=depths, intrusion_angle=np.radians(60), samples=40)
    np.testing.assert_allclose([float(r["fz_N_p95"]) for r in rows], bands.high[:, 1], rtol=1e-9)
    np.testing.assert_allclose([float(r["fx_N_p05"]) for r in rows], bands.low[:, 0], rtol=1e-9,
                               atol=1e-12)  # fmt: skip
    last = rows[-1]
    assert float(last["fz_N_p05"]) < float(last["fz_N_p50"]) < float(last["fz_N_p95"])
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_without_ensemble_is_one_line_exit_2(capsys, tmp_path):
    out = tmp_path / "f.csv"
    code = main(["force", "--uncertainty", "20", "-o", str(out)])
    err = capsys.readouterr().err
    assert code == 2
    assert "--uncertainty" in err and "li2013-generic" in err
    assert len(err.strip().splitlines()) == 1
    assert not out.exists()


def test_bad_count(capsys, tmp_path):
    code = main(["force", "--uncertainty", "0", "-o", str(tmp_path / "f.csv")])
    assert code == 2
    assert "--uncertainty" in capsys.readouterr().err
