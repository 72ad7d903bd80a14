"""Plate-intrusion experiments: the data format, reading, writing, virtual runs.

A dataset is a folder with ``manifest.csv`` (one row per trial) and one CSV
per trial (``time_s,fx_N,fz_N`` and optionally ``depth_cm``); see
``docs/experiments.md``.

>>> import terradyn as td
>>> data = td.experiments.read(td.experiments.DEMO_PLATES)   # the SYNTHETIC demo
>>> data.synthetic, len(data.plates()), len(data.rods())
(True, 108, 36)
"""

from pathlib import Path

from terradyn.experiments.dataset import KINDS, ExperimentDataset, Trial
from terradyn.experiments.reader import (
    MANIFEST_NAME,
    NAN_POLICIES,
    DroppedRowsWarning,
    ExperimentFileError,
    read,
)
from terradyn.experiments.virtual import StudyProtocol, simulate_experiment
from terradyn.experiments.writer import write

#: the shipped SYNTHETIC demo dataset (made from the "demo-powder" preset; not cornstarch)
DEMO_PLATES = Path(__file__).resolve().parent.parent / "data" / "demo_plates"

__all__ = [
    "DEMO_PLATES",
    "KINDS",
    "MANIFEST_NAME",
    "NAN_POLICIES",
    "DroppedRowsWarning",
    "ExperimentDataset",
    "ExperimentFileError",
    "StudyProtocol",
    "Trial",
    "read",
    "simulate_experiment",
    "write",
]
