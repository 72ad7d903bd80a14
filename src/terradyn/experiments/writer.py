"""Write an :class:`ExperimentDataset` as a folder in the format of ``docs/experiments.md``.

The folder is written through :func:`terradyn.io.outputs.output_folder`: the
files are written into a temporary folder inside it and moved into place at
the end, so a failed write leaves nothing half-written, and when a move fails
the old files are put back.  The folder carries terradyn's marker
(``.terradyn-output``); ``overwrite`` replaces only the files that marker
lists (files terradyn did not write are kept), and a non-empty folder
without the marker is refused, as is a file in the folder's place.  The manifest is
written with :mod:`csv` (fields with commas or quotes are quoted); what the
reader cannot read back unchanged is refused before anything is written:
metadata keys with ``:`` or line breaks, metadata values with line breaks,
keys or values with surrounding whitespace, and trial ids or file names with
line breaks, surrounding whitespace or a leading ``#``.
"""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path

import numpy as np

from terradyn.experiments.reader import MANIFEST_NAME
from terradyn.io.outputs import MARKER_NAME, TEMPORARY_PREFIX, folder_content, output_folder

__all__ = ["write"]

_MANIFEST_COLUMNS = (
    "trial_id", "file", "kind", "beta_deg", "gamma_deg", "speed_cm_s", "plate_length_cm",
    "plate_width_cm", "repeat", "start_depth_cm", "drag_depth_cm", "depth_min_cm", "depth_max_cm",
)  # fmt: skip
_LINE_BREAKS = ("\n", "\r")


def _g(value, digits=10):
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return ""
    return f"{value:.{digits}g}"


def _check_text(dataset):
    """Refuse what the manifest cannot hold so that read() gives it back unchanged."""
    for key, value in dataset.metadata.items():
        key, value = str(key), str(value)
        if not key or ":" in key or any(c in key for c in _LINE_BREAKS) or key != key.strip():
            raise ValueError(
                f"dataset.metadata: key {key!r} cannot be written; expected a non-empty key "
                "without ':', line breaks or surrounding spaces"
            )
        if any(c in value for c in _LINE_BREAKS) or value != value.strip():
            raise ValueError(
                f"dataset.metadata[{key!r}]: value {value!r} cannot be written; expected one "
                "line without surrounding spaces"
            )
    for trial in dataset.trials:
        for what, text in (("trial_id", trial.trial_id), ("file", trial.file)):
            text = str(text)
            if (any(c in text for c in _LINE_BREAKS) or text != text.strip()
                    or text.startswith("#")):  # fmt: skip
                raise ValueError(
                    f"dataset: trial {trial.trial_id!r} has {what} {text!r}; expected one line "
                    "without surrounding spaces or a leading '#'"
                )


def _manifest_text(dataset):
    buffer = io.StringIO()
    for key, value in dataset.metadata.items():
        buffer.write(f"# {key}: {value}\n")
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(_MANIFEST_COLUMNS)
    for trial in dataset.trials:
        low, high = trial.depth_window if trial.depth_window else (None, None)
        cm = 100.0
        writer.writerow([
            trial.trial_id,
            trial.file or f"{trial.trial_id}.csv",
            trial.kind,
            _g(math.degrees(trial.attack_angle)),
            _g(math.degrees(trial.intrusion_angle)),
            _g(trial.speed * cm),
            _g(trial.plate_length * cm),
            _g(trial.plate_width * cm),
            str(trial.repeat),
            _g(trial.start_depth * cm) if not trial.is_drag else "",
            _g(None if trial.drag_depth is None else trial.drag_depth * cm),
            _g(None if low is None else low * cm),
            _g(None if high is None else high * cm),
        ])  # fmt: skip
    return buffer.getvalue()


def _trial_text(trial, *, synthetic=False):
    columns = [trial.time, trial.force[:, 0], trial.force[:, 1]]
    header = "time_s,fx_N,fz_N"
    formats = ["%.9g", "%.6g", "%.6g"]
    if trial.measured_depth is not None:
        columns.append(trial.measured_depth * 100.0)
        header += ",depth_cm"
        formats.append("%.7g")
    buffer = io.StringIO()
    if synthetic:
        buffer.write("# synthetic: true (virtual experiment made by terradyn; not a measurement)\n")
    np.savetxt(buffer, np.column_stack(columns), fmt=formats, delimiter=",", header=header,
               comments="")  # fmt: skip
    return buffer.getvalue()


def write(dataset, folder, *, overwrite=False, progress=None):
    """Write a dataset folder: ``manifest.csv`` plus one CSV per trial.

    Parameters
    ----------
    dataset : ExperimentDataset
    folder : str or path
        Target folder; it must not exist (or be empty) unless ``overwrite``.
    overwrite : bool
        Replace the files of a folder terradyn wrote before (the files its
        ``.terradyn-output`` marker lists; other files are kept).
    progress : callable, optional
        Wraps the iterable of trials (for example ``tqdm.tqdm``).

    Returns
    -------
    pathlib.Path
        The folder.

    Raises
    ------
    FileExistsError
        If ``folder`` exists, is not empty and ``overwrite`` is False.
    terradyn.io.outputs.OutputError
        With ``overwrite``: if ``folder`` is a file, or a non-empty folder
        without terradyn's marker.
    ValueError
        For metadata or trial ids that the manifest cannot hold (see the
        module docstring) or a trial file name that cannot be used.
    """
    folder = Path(folder)
    if folder.exists() and not overwrite and (not folder.is_dir() or folder_content(folder)):
        raise FileExistsError(f"folder: {folder} exists and is not empty (use overwrite)")
    _check_text(dataset)
    names = set()
    for trial in dataset.trials:
        name = trial.file or f"{trial.trial_id}.csv"
        if (name in names or Path(name).name != name or name in (MANIFEST_NAME, MARKER_NAME)
                or name.startswith(TEMPORARY_PREFIX)):  # fmt: skip
            raise ValueError(f"dataset: trial {trial.trial_id!r} has an unusable file {name!r}")
        names.add(name)
    with output_folder(
        folder, command="simulate-experiment", option="folder", replace=True
    ) as temporary:
        trials = dataset.trials if progress is None else progress(dataset.trials)
        for trial in trials:
            (temporary / (trial.file or f"{trial.trial_id}.csv")).write_text(
                _trial_text(trial, synthetic=dataset.synthetic), encoding="utf-8"
            )
        (temporary / MANIFEST_NAME).write_text(_manifest_text(dataset), encoding="utf-8")
    return folder
