"""The design commands: sweep, optimize, study; their errors are one line, exit 2."""

import json
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

from terradyn.cli.main import main

SMALL = ["--columns-cm", "2,3,4", "--levels-cm", "1,2,3"]  # 27 shapes


def _files(folder):
    return {p: p.read_bytes() for p in sorted(Path(folder).rglob("*")) if p.is_file()}


def test_sweep_command_writes_the_contract_table(tmp_path, capsys):
    out = tmp_path / "sweep"
    code = main(["sweep", *SMALL, "-o", str(out), "--csv", "--chunk-size", "10", "--no-progress"])
    assert code == 0
    table = pq.read_table(out / "sweep.parquet")
    for name in ("shape", "gamma_deg", "fz_N", "fx_N", "area_m2", "stress_Pa"):
        assert name in table.column_names
    assert table.num_rows == 27 * 3
    assert sorted(set(table.column("gamma_deg").to_pylist())) == [20.0, 45.0, 90.0]
    assert (out / "sweep.csv").read_text().splitlines()[0].startswith('"shape","gamma_deg","fz_N"')
    printed = capsys.readouterr().out
    assert "81 rows" in printed and "3 computed, 0 reused" in printed
    # the listed best shape per angle is the table's
    rows = np.flatnonzero(table.column("gamma_deg").to_numpy() == 90.0)
    best = int(
        table.column("shape").to_numpy()[rows][np.argmax(table.column("fz_N").to_numpy()[rows])]
    )
    assert f"gamma 90 deg: most force {best} (" in printed
    # resume
    assert main(["sweep", *SMALL, "-o", str(out), "--no-progress"]) == 0
    assert "0 computed, 3 reused" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (["--levls-cm", "1,2"], "unrecognized arguments: --levls-cm"),
        (["--intrusion-angles-deg", "20,95"], "[-90, 90]"),
        (["--intrusion-angles-deg", "-91"], "[-90, 90]"),
        (["--depth-cm", "0"], "--depth-cm"),
        (["--depth-cm", "-2"], "--depth-cm"),
        (["--levels-cm", "0,1"], "--levels-cm"),
        (["--levels-cm", "1,5"], "levels"),
        (["--pin", "2.5:1"], "pinned"),
        (["--workers", "0"], "--workers"),
    ],
)
def test_sweep_bad_input_is_one_line_exit_2_and_writes_nothing(
    tmp_path, capsys, arguments, message
):
    out = tmp_path / "nothing"
    try:
        code = main(["sweep", *SMALL, "-o", str(out), "--no-progress", *arguments])
    except SystemExit as stop:  # argparse-level errors
        code = stop.code
    assert code == 2
    error = capsys.readouterr().err.strip()
    assert len(error.splitlines()) == 1 and message in error, error
    assert error.startswith("terradyn: error:")
    assert not out.exists()


def test_sweep_into_a_folder_with_a_different_sweep(tmp_path, capsys):
    out = tmp_path / "sweep"
    assert main(["sweep", *SMALL, "-o", str(out), "--no-progress"]) == 0
    before = _files(out)
    capsys.readouterr()
    code = main(["sweep", *SMALL, "-o", str(out), "--no-progress", "--material", "glass-beads"])
    assert code == 2
    error = capsys.readouterr().err.strip()
    assert len(error.splitlines()) == 1 and "different sweep" in error
    assert _files(out) == before


def test_optimize_command(tmp_path, capsys):
    result = tmp_path / "best.json"
    code = main(
        [
            "optimize",
            *SMALL,
            "--intrusion-angles-deg",
            "45",
            "--max-iterations",
            "5",
            "--population-size",
            "5",
            "-o",
            str(result),
        ]
    )
    assert code == 0
    record = json.loads(result.read_text())
    assert record["value"] >= record["grid_value"] * (1 - 1e-9)
    assert len(record["control_depths_cm"]) == 3
    assert "best grid shape" in capsys.readouterr().out
    try:
        code = main(["optimize", *SMALL, "--metric", "volume"])
    except SystemExit as stop:
        code = stop.code
    assert code == 2


def test_study_command_refuses_a_foreign_folder(tmp_path, capsys):
    (tmp_path / "mine.txt").write_text("keep me")
    assert main(["study", "-o", str(tmp_path), "--no-progress"]) == 2
    assert "not empty" in capsys.readouterr().err
    assert [p.name for p in tmp_path.iterdir()] == ["mine.txt"]


def test_sweep_command_on_a_dask_scheduler_equals_the_local_run(tmp_path):
    distributed = pytest.importorskip("distributed")
    local, remote = tmp_path / "local", tmp_path / "dask"
    assert main(["sweep", *SMALL, "-o", str(local), "--chunk-size", "7", "--no-progress"]) == 0
    with distributed.LocalCluster(
        n_workers=1, processes=False, threads_per_worker=1, dashboard_address=None
    ) as cluster:
        code = main(
            [
                "sweep",
                *SMALL,
                "-o",
                str(remote),
                "--chunk-size",
                "7",
                "--no-progress",
                "--scheduler",
                cluster.scheduler_address,
            ]
        )
    assert code == 0
    assert pq.read_table(remote / "sweep.parquet").equals(pq.read_table(local / "sweep.parquet"))
    assert (
        main(["sweep", *SMALL, "-o", str(tmp_path / "w"), "--workers", "2", "--no-progress"]) == 0
    )
    assert pq.read_table(tmp_path / "w" / "sweep.parquet").equals(
        pq.read_table(local / "sweep.parquet")
    )
