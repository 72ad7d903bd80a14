"""Sweep folders: resume, refusal of a different sweep, kill -9 and resume."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

import terradyn as td
from terradyn.design import FootpadFamily, SweepSpec, sweep

SRC = str(Path(__file__).resolve().parents[1] / "src")
POWDER = td.materials.get("demo-powder")


def _snapshot(folder):
    return {
        p: (p.stat().st_mtime_ns, p.read_bytes())
        for p in sorted(Path(folder).rglob("*"))
        if p.is_file()
    }


@pytest.fixture()
def spec():
    family = FootpadFamily(columns=(0.02, 0.03, 0.04), levels=(0.01, 0.02, 0.03))
    return SweepSpec(family, POWDER, intrusion_angles=np.radians([20, 90]))


def test_resume_recomputes_only_missing_chunks(spec, tmp_path):
    folder = tmp_path / "run"
    first = sweep(spec, output=folder, chunk_size=4)
    assert first.chunks_total == 7 and first.chunks_computed == 7
    for index in (2, 5):
        (folder / "chunks" / f"chunk-{index:06d}.parquet").unlink()
    (folder / "sweep.parquet").unlink()
    stale = folder / "chunks" / ".chunk-000003.parquet.abc.tmp"
    stale.write_bytes(b"half a file")
    again = sweep(spec, output=folder)  # chunk size taken from the manifest
    assert (again.chunks_computed, again.chunks_skipped) == (2, 5)
    assert again.table.equals(first.table)
    assert not stale.exists()
    shapes = again.table.column("shape").to_numpy()
    np.testing.assert_array_equal(shapes, np.repeat(np.arange(27), 2))  # none lost or doubled


def test_a_folder_with_a_different_sweep_is_refused_and_untouched(spec, tmp_path):
    folder = tmp_path / "run"
    sweep(spec, output=folder, chunk_size=4)
    before = _snapshot(folder)
    other = SweepSpec(
        spec.family, td.materials.get("glass-beads"), intrusion_angles=spec.intrusion_angles
    )
    with pytest.raises(ValueError, match="different sweep"):
        sweep(other, output=folder)
    deeper = SweepSpec(spec.family, POWDER, intrusion_angles=spec.intrusion_angles, max_depth=0.06)
    with pytest.raises(ValueError, match="max_depth_m"):
        sweep(deeper, output=folder)
    with pytest.raises(ValueError, match="chunk_size"):
        sweep(spec, output=folder, chunk_size=5)
    assert _snapshot(folder) == before


def test_a_folder_in_use_by_another_run_is_refused_until_that_run_dies(spec, tmp_path):
    # another process holds the folder's lock and has a chunk file in flight: a second run
    # must neither compute into the folder nor remove that file as stale; once the other
    # process is killed (kill -9), its lock is gone with it and the folder can be used
    folder = tmp_path / "busy"
    sweep(spec, output=folder, chunk_size=4)
    in_flight = folder / "chunks" / ".chunk-000000.parquet.tmp"
    in_flight.write_bytes(b"being written")
    holder = subprocess.Popen(
        [sys.executable, "-c",
         "import sys, time; from filelock import FileLock; "
         "lock = FileLock(sys.argv[1]); lock.acquire(); print('held', flush=True); time.sleep(60)",
         str(folder / ".sweep.lock")],
        stdout=subprocess.PIPE, text=True,
    )  # fmt: skip
    try:
        assert holder.stdout.readline().strip() == "held"
        with pytest.raises(ValueError, match="in use by another terradyn run"):
            sweep(spec, output=folder)
        assert in_flight.read_bytes() == b"being written"
    finally:
        holder.send_signal(signal.SIGKILL)
        holder.wait(timeout=10)
        holder.stdout.close()
    result = sweep(spec, output=folder)
    assert result.chunks_computed == 0 and not in_flight.exists()


def test_a_non_empty_folder_without_manifest_is_refused(spec, tmp_path):
    (tmp_path / "notes.txt").write_text("mine")
    with pytest.raises(ValueError, match="not empty"):
        sweep(spec, output=tmp_path)
    assert [p.name for p in tmp_path.iterdir()] == ["notes.txt"]


def test_killed_sweep_resumes_to_the_uninterrupted_table(tmp_path):
    folder = tmp_path / "killed"
    command = [
        sys.executable,
        "-m",
        "terradyn",
        "sweep",
        "-o",
        str(folder),
        "--levels-cm",
        "0.5,1,2,3",
        "--intrusion-angles-deg",
        "20,45,90",
        "--chunk-size",
        "16",
        "--no-progress",
    ]  # 4^5 = 1024 shapes in 64 chunks (each a file written atomically)
    env = dict(os.environ, PYTHONPATH=SRC)
    process = subprocess.Popen(
        command, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    chunks = folder / "chunks"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        if chunks.exists() and len(list(chunks.glob("chunk-*.parquet"))) >= 8:
            break
        time.sleep(0.005)
    process.send_signal(signal.SIGKILL)
    process.wait()
    finished = len(list(chunks.glob("chunk-*.parquet")))
    assert 8 <= finished < 64, f"the sweep was not killed midway ({finished} chunks)"
    assert not (folder / "sweep.parquet").exists()

    family = FootpadFamily(levels=(0.005, 0.01, 0.02, 0.03))
    spec = SweepSpec(family, POWDER, intrusion_angles=np.radians([20, 45, 90]))
    resumed = sweep(spec, output=folder)
    assert resumed.chunks_skipped == finished  # chunk files appear whole (atomic writes)
    assert resumed.chunks_computed + resumed.chunks_skipped == 64
    uninterrupted = sweep(spec, chunk_size=1024)
    assert resumed.table.equals(uninterrupted.table)
    assert pq.read_table(folder / "sweep.parquet").equals(uninterrupted.table)
