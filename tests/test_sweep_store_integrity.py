"""Issue 10, "Sweep store integrity": chunk checksums verified on resume, temporary
files cleaned on every run, no manifest after a run that computed nothing, and local
workers that exit when their parent dies.

Every test here failed on main before this change (checked by running this file
against the old source tree); each docstring says what happened there.
"""

from __future__ import annotations

import os
import signal
import struct
import subprocess
import sys
import time
import warnings
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

import terradyn as td
from terradyn.design import FootpadFamily, SweepSpec, sweep

SRC = str(Path(__file__).resolve().parents[1] / "src")
POWDER = td.materials.get("demo-powder")


@pytest.fixture()
def spec():
    family = FootpadFamily(columns=(0.02, 0.03, 0.04), levels=(0.01, 0.02, 0.03))
    return SweepSpec(family, POWDER, intrusion_angles=np.radians([20, 90]))


def _flip_a_value_byte(path, values):
    """Flip the lowest byte of the first of ``values`` stored verbatim in ``path``
    (the file stays readable Parquet: one value changes, as a flipped bit on disk)."""
    data = bytearray(path.read_bytes())
    offset = data.find(struct.pack("<d", float(values[0])))
    assert offset >= 0, "the value is not stored verbatim in the chunk file"
    data[offset] ^= 0x01
    path.write_bytes(bytes(data))


def test_a_flipped_byte_in_a_chunk_is_recomputed_and_said(spec, tmp_path):
    """Old code: the corrupt chunk was reused on resume (exit 0, one wrong value)."""
    folder = tmp_path / "run"
    first = sweep(spec, output=folder, chunk_size=4)
    chunk = folder / "chunks" / "chunk-000002.parquet"
    _flip_a_value_byte(chunk, pq.read_table(chunk).column("fz_N").to_numpy())
    assert not pq.read_table(chunk).equals(first.table.slice(16, 8))  # readable, but wrong
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        again = sweep(spec, output=folder)
    assert (again.chunks_computed, again.chunks_skipped) == (1, 6)
    assert again.table.equals(first.table)
    messages = [str(w.message) for w in caught if "recomputed" in str(w.message)]
    assert len(messages) == 1
    assert "chunk 2 (shapes 8 to 11)" in messages[0] and "SHA-256" in messages[0]


def test_a_flipped_byte_in_a_curves_file_is_recomputed(tmp_path):
    """Old code: a curves chunk was checked for its rows only, never its values."""
    family = FootpadFamily(columns=(0.02, 0.04), levels=(0.01, 0.02))
    spec = SweepSpec(family, POWDER, intrusion_angles=np.radians([90]), keep_curves=True)
    folder = tmp_path / "run"
    first = sweep(spec, output=folder, chunk_size=2)
    curves = folder / "chunks" / "curves-000001.parquet"
    fz = pq.read_table(curves).column("fz_N").to_numpy()
    _flip_a_value_byte(curves, fz[fz != 0])
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        again = sweep(spec, output=folder)
    assert again.chunks_computed == 1 and again.curves.equals(first.curves)
    assert any("curves-000001.parquet" in str(w.message) for w in caught)


def test_temporaries_of_a_killed_assembly_are_removed_on_resume(spec, tmp_path):
    """Old code: ``.sweep.parquet.*.tmp`` (a kill during assembly) stayed, also after
    a successful resume."""
    folder = tmp_path / "run"
    sweep(spec, output=folder, chunk_size=4)
    stale = [folder / ".sweep.parquet.k1ll3d.tmp", folder / ".manifest.json.x7y8z9.tmp"]
    for path in stale:
        path.write_bytes(b"half")
    foreign = folder / ".my-notes.tmp"  # not terradyn's pattern: kept
    foreign.write_text("mine")
    result = sweep(spec, output=folder)
    assert result.chunks_computed == 0
    assert not any(path.exists() for path in stale)
    assert foreign.read_text() == "mine"


def test_a_run_that_fails_before_computing_leaves_no_manifest(spec, tmp_path, monkeypatch):
    """Old code: a MemoryError in the first chunk left ``manifest.json``, and the next
    run on the folder (other parameters) was refused as "a different sweep"."""
    from terradyn.design import sweeps

    def out_of_memory(*args):
        raise MemoryError("Unable to allocate 80 GiB")

    folder = tmp_path / "run"
    monkeypatch.setattr(sweeps, "chunk_columns", out_of_memory)
    with pytest.raises(MemoryError):
        sweep(spec, output=folder, chunk_size=4)
    assert not folder.exists()
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(MemoryError):
        sweep(spec, output=empty, chunk_size=4)
    assert list(empty.iterdir()) == []
    monkeypatch.undo()
    smaller = SweepSpec(spec.family, POWDER, intrusion_angles=np.radians([45]))
    result = sweep(smaller, output=folder, chunk_size=9)
    assert result.chunks_computed == 3 and result.table.num_rows == 27


WORKERS = """
import os, sys, time
from terradyn.execution import run_tasks

def task(path, index):
    with open(path, "a") as handle:
        handle.write(f"{os.getpid()}\\n")
    time.sleep(60)
    return index

run_tasks(task, sys.argv[1], [(0, 0), (1, 1)], lambda key, result: None, workers=2)
"""


def _alive(pid):
    try:
        status = Path(f"/proc/{pid}/status").read_text()
    except FileNotFoundError:
        return False
    return "\nState:\tZ" not in status  # a zombie has exited


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_workers_exit_when_their_parent_is_killed(tmp_path):
    """Old code: after ``kill -9`` of the parent, its worker processes kept running."""
    pids = tmp_path / "pids"
    env = dict(os.environ, PYTHONPATH=SRC)
    parent = subprocess.Popen([sys.executable, "-c", WORKERS, str(pids)], env=env)
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            if pids.exists() and len(pids.read_text().split()) == 2:
                break
            time.sleep(0.05)
        workers = [int(p) for p in pids.read_text().split()]
        assert len(workers) == 2 and all(_alive(p) for p in workers)
    finally:
        parent.send_signal(signal.SIGKILL)
        parent.wait(timeout=10)
    deadline = time.monotonic() + 5
    while time.monotonic() < deadline and any(_alive(p) for p in workers):
        time.sleep(0.05)
    alive = [p for p in workers if _alive(p)]
    for pid in alive:  # do not leave them behind on failure
        os.kill(pid, signal.SIGKILL)
    assert alive == [], "workers still running 5 s after their parent was killed"


def test_the_sweep_command_says_which_chunk_it_recomputes(tmp_path, capsys):
    """Old code: ``terradyn sweep`` resumed over a corrupt chunk without a word."""
    from terradyn.cli.main import main

    folder = tmp_path / "run"
    command = ["sweep", "-o", str(folder), "--columns-cm", "2,4", "--levels-cm", "1,2",
               "--intrusion-angles-deg", "90", "--chunk-size", "2", "--no-progress"]  # fmt: skip
    assert main(command) == 0
    chunk = folder / "chunks" / "chunk-000001.parquet"
    _flip_a_value_byte(chunk, pq.read_table(chunk).column("fz_N").to_numpy())
    capsys.readouterr()
    assert main(command) == 0
    captured = capsys.readouterr()
    lines = [line for line in captured.err.splitlines() if "warning" in line]
    assert len(lines) == 1 and lines[0].startswith("terradyn: warning: sweep folder")
    assert "chunk 1 (shapes 2 to 3) is recomputed" in lines[0]
    assert "1 computed, 1 reused" in captured.out
