"""The dataset writer: what it writes reads back unchanged, what cannot is refused,
and a failed swap leaves the user's old folder in place."""

from __future__ import annotations

import dataclasses
import math
import os
from pathlib import Path

import numpy as np
import pytest

import terradyn as td


@pytest.fixture(scope="module")
def small(demo_powder):
    protocol = td.experiments.StudyProtocol(
        attack_angles=[0.0], intrusion_angles=[math.pi / 2], repeats=1
    )
    return td.experiments.simulate_experiment(demo_powder, protocol=protocol, output_rate=50)


def renamed(data, names, metadata=None):
    trials = [dataclasses.replace(t, trial_id=n, file=f"{n}.csv")
              for t, n in zip(data.trials, names, strict=True)]  # fmt: skip
    return td.experiments.ExperimentDataset(tuple(trials), metadata or data.metadata)


def test_trial_ids_with_commas_and_quotes_read_back(small, tmp_path):
    data = renamed(small, ['rod, "dry"', "plate,1"])
    again = td.experiments.read(td.experiments.write(data, tmp_path / "d"))
    assert [t.trial_id for t in again.trials] == ['rod, "dry"', "plate,1"]
    assert [t.file for t in again.trials] == ['rod, "dry".csv', "plate,1.csv"]
    np.testing.assert_allclose(again.trials[1].force, data.trials[1].force, rtol=1e-5)


@pytest.mark.parametrize(
    ("metadata", "names", "fragment"),
    [
        ({"synthetic": "true", "a:b": "x"}, None, r"metadata: key 'a:b' cannot be written"),
        ({"synthetic": "true", "bad\nkey": "x"}, None, r"metadata: key 'bad\\nkey'"),
        ({"synthetic": "true", "note": "two\nlines"}, None, r"metadata\['note'\]: value"),
        ({"synthetic": "true", "note": " padded"}, None, r"metadata\['note'\]: value"),
        (None, ["rod", "plate\n2"], r"trial 'plate\\n2' has trial_id"),
        (None, ["rod", "#plate"], r"trial '#plate' has trial_id"),
    ],
)
def test_what_cannot_be_read_back_is_refused_before_writing(
    small, tmp_path, metadata, names, fragment
):
    data = renamed(small, names or ["rod", "plate"], metadata)
    with pytest.raises(ValueError, match=fragment):
        td.experiments.write(data, tmp_path / "d")
    assert list(tmp_path.iterdir()) == []


def test_a_failed_swap_restores_the_old_folder(small, tmp_path, monkeypatch):
    # the rule changed with issue 10: --overwrite replaces only what terradyn wrote, so the
    # folder is one terradyn wrote (with the user's file added); a move that fails midway
    # puts the old files back, and the user's file survives both runs
    from terradyn.io import outputs

    folder = td.experiments.write(small, tmp_path / "d")
    before = {p.name: p.read_bytes() for p in folder.iterdir()}
    (folder / "mine.txt").write_text("the user's data")
    real = os.replace
    moved_in = []

    def failing(source, target):
        if Path(source).parent.name.endswith(".tmp"):  # a new file into place
            moved_in.append(source)
            if len(moved_in) == 2:
                raise OSError("disk full")
        return real(source, target)

    monkeypatch.setattr(outputs.os, "replace", failing)
    with pytest.raises(OSError, match="disk full"):
        td.experiments.write(renamed(small, ["rod-b", "plate-b"]), folder, overwrite=True)
    assert (folder / "mine.txt").read_text() == "the user's data"
    assert {p.name: p.read_bytes() for p in folder.iterdir() if p.name != "mine.txt"} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["d"]  # no temporary left
    monkeypatch.setattr(outputs.os, "replace", real)
    td.experiments.write(renamed(small, ["rod-b", "plate-b"]), folder, overwrite=True)
    assert (folder / "mine.txt").read_text() == "the user's data"
    assert sorted(p.name for p in folder.iterdir()) == [
        ".terradyn-output", "manifest.csv", "mine.txt", "plate-b.csv", "rod-b.csv"
    ]  # fmt: skip
