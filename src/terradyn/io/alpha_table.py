"""The alpha-table file: an :class:`~terradyn.fitting.AlphaTable` as CSV.

CSV format (version 1), written atomically::

    # terradyn alpha table, version 1
    # <key>: <value>            (metadata: data_sha256, depth window, ...)
    beta_deg,gamma_deg,alpha_x_N_cm3,alpha_x_std_N_cm3,alpha_z_N_cm3,...,n_trials,
    alpha_x_repeats_N_cm3,alpha_z_repeats_N_cm3,intercept_x_repeats_Pa,...,
    alpha_x_standard_error_repeats_N_cm3,...,intercept_z_standard_error_repeats_Pa

Two columns (mean over repeats, ``_std`` over repeats) per quantity of
:data:`QUANTITIES`, then ``n_trials``, then one ``_repeats`` column per
quantity holding the values of each repeat separated by ``;``.  The
per-trial standard errors of the slope and intercept of each line fit
(``*_standard_error``) are stored per repeat like the slopes themselves.
Tables written before they existed read back without them.
"""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path

import numpy as np

from terradyn.conventions import N_PER_CM3
from terradyn.io.atomic import write_text_atomic

__all__ = ["QUANTITIES", "read_alpha_columns", "write_alpha_table"]

#: per-repeat quantities of a cell, with their CSV unit suffix and SI scale
QUANTITIES = {
    "alpha_x": ("N_cm3", N_PER_CM3),
    "alpha_z": ("N_cm3", N_PER_CM3),
    "intercept_x": ("Pa", 1.0),
    "intercept_z": ("Pa", 1.0),
    "r_squared_x": ("", 1.0),
    "r_squared_z": ("", 1.0),
    "alpha_x_standard_error": ("N_cm3", N_PER_CM3),
    "alpha_z_standard_error": ("N_cm3", N_PER_CM3),
    "intercept_x_standard_error": ("Pa", 1.0),
    "intercept_z_standard_error": ("Pa", 1.0),
}
HEADER_LINE = "# terradyn alpha table, version 1"


def _format(value):
    return "" if math.isnan(value) else f"{value:.10g}"


def write_alpha_table(table, path):
    """Write an alpha table as CSV (atomically).  Returns the path.

    Parameters
    ----------
    table : terradyn.fitting.AlphaTable
        Or anything with its ``attack_angle``, ``intrusion_angle`` [rad],
        ``repeats``, ``metadata``, ``trial_count``, ``mean(name)`` and
        ``std(name)`` (this module does not import the fitting layer).
    path : str or path-like
    """
    buffer = io.StringIO()
    buffer.write(HEADER_LINE + "\n")
    for key, value in table.metadata.items():
        buffer.write(f"# {key}: {value}\n")
    summary = ["beta_deg", "gamma_deg"]
    columns = []
    for name, (unit, scale) in QUANTITIES.items():
        suffix = f"_{unit}" if unit else ""
        summary += [f"{name}{suffix}", f"{name}_std{suffix}"]
        columns.append((name, f"{name}_repeats{suffix}", scale))
    header = [*summary, "n_trials", *(label for _, label, _ in columns)]
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(header)
    counts = table.trial_count
    for cell in range(len(table)):
        row = [
            _format(math.degrees(table.attack_angle[cell])),
            _format(math.degrees(table.intrusion_angle[cell])),
        ]
        for name, (_, scale) in QUANTITIES.items():
            row += [_format(table.mean(name)[cell] / scale), _format(table.std(name)[cell] / scale)]
        row.append(str(int(counts[cell])))
        for name, _, scale in columns:
            values = table.repeats.get(name)
            if values is None:
                row.append("")
            else:
                valid = values[cell][~np.isnan(table.repeats["alpha_x"][cell])]
                row.append(";".join(_format(v / scale) for v in valid))
        writer.writerow(row)
    return write_text_atomic(path, buffer.getvalue())


def read_alpha_columns(path):
    """Read an alpha table CSV written by :func:`write_alpha_table`.

    Returns
    -------
    attack_angle, intrusion_angle : numpy.ndarray, shape (c,)
        ``beta`` and ``gamma`` of each cell [rad].
    repeats : dict of str to numpy.ndarray, shape (c, r)
        Per-repeat values in SI units, NaN-padded (quantities absent from the
        file are left out).
    metadata : dict of str to str

    Raises
    ------
    ValueError
        ``<file>:<line>: ...`` for a missing column or a bad value.
    FileNotFoundError
        If the file does not exist.
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"alpha table {path} does not exist")
    lines = path.read_text(encoding="utf-8").splitlines()
    metadata = {}
    numbered = []
    for number, line in enumerate(lines, start=1):
        if line.startswith("#"):
            if ":" in line and not numbered:
                key, value = line[1:].split(":", 1)
                metadata[key.strip()] = value.strip()
            continue
        if line.strip():
            numbered.append((number, line))
    if not numbered:
        raise ValueError(f"{path}: no header line; expected an alpha table CSV")
    rows = list(csv.reader([line for _, line in numbered]))
    header = rows[0]
    needed = ["beta_deg", "gamma_deg"] + [
        f"{name}_repeats" + (f"_{unit}" if unit else "") for name, (unit, _) in QUANTITIES.items()
    ]
    for name in needed[:4]:
        if name not in header:
            raise ValueError(f"{path}:{numbered[0][0]}: missing column {name!r}")
    beta, gamma = [], []
    values = {name: [] for name in QUANTITIES}
    for (number, _), row in zip(numbered[1:], rows[1:], strict=True):
        if len(row) != len(header):
            raise ValueError(f"{path}:{number}: expected {len(header)} fields, got {len(row)}")
        record = dict(zip(header, row, strict=True))
        try:
            beta.append(math.radians(float(record["beta_deg"])))
            gamma.append(math.radians(float(record["gamma_deg"])))
            for (name, (_, scale)), column in zip(QUANTITIES.items(), needed[2:], strict=True):
                text = record.get(column, "")
                values[name].append(
                    [float(v) * scale if v else math.nan for v in text.split(";")] if text else []
                )
        except ValueError as error:
            raise ValueError(f"{path}:{number}: non-numeric value ({error})") from None
    if not beta:
        raise ValueError(f"{path}: the table has no cells")
    width = max(len(v) for v in values["alpha_x"])
    repeats = {}
    for name, cells in values.items():
        if all(not c for c in cells):
            continue
        padded = np.full((len(cells), width), np.nan)
        for i, cell in enumerate(cells):
            padded[i, : len(cell)] = cell
        repeats[name] = padded
    return np.array(beta), np.array(gamma), repeats, metadata
