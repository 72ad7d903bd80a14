"""Measured force-depth curves of any intruder (for ``terradyn validate``).

A CSV with a header ``depth_<unit>,fx_<unit>,fz_<unit>`` (for example
``depth_cm,fx_N,fz_N``; other columns are ignored, ``#`` lines are comments).
``depth`` is the depth of the body's lowest point below the free surface;
``Fx``, ``Fz`` are the forces of the medium on the body, x along the
horizontal direction of travel, z up.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from terradyn.experiments.reader import _fail, _number, _numbered_rows, _unit_columns
from terradyn.experiments.units import FORCE_UNITS, LENGTH_UNITS

__all__ = ["read_force_curve"]


def read_force_curve(path):
    """Read a measured force-depth curve.

    Returns
    -------
    depth : numpy.ndarray, shape (k,)
        [m]
    force : numpy.ndarray, shape (k, 2)
        (Fx, Fz) [N]

    Raises
    ------
    ExperimentFileError
        ``<file>:<line>: ...`` for a missing column, unknown unit,
        non-numeric or missing value, or fewer than 2 rows.
    FileNotFoundError
        If the file does not exist.
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"force curve {path} does not exist")
    _, rows = _numbered_rows(path)
    if not rows:
        _fail(path, None, "empty file; expected a header depth_cm,fx_N,fz_N")
    header_line = rows[0][0]
    header = [name.strip() for name in rows[0][1].split(",")]
    columns = [
        _unit_columns(path, header_line, header, "depth", LENGTH_UNITS, required=True),
        _unit_columns(path, header_line, header, "fx", FORCE_UNITS, required=True),
        _unit_columns(path, header_line, header, "fz", FORCE_UNITS, required=True),
    ]
    values = []
    for number, line in rows[1:]:
        fields = line.split(",")
        if len(fields) != len(header):
            _fail(path, number, f"expected {len(header)} fields, got {len(fields)}")
        values.append([_number(path, number, fields[i], header[i]) * s for i, s in columns])
    if len(values) < 2:
        _fail(path, None, f"expected at least 2 data rows, got {len(values)}")
    table = np.array(values)
    return table[:, 0], table[:, 1:]
