"""Shape files: CSV of (x, z) points whose header names the unit.

Accepted headers: ``x_m,z_m``, ``x_cm,z_cm`` or ``x_mm,z_mm`` (both columns in
the same unit; other columns are refused).  Lines starting with ``#`` are
comments.  Points are returned in metres.  The file is UTF-8 (a byte-order
mark is accepted); a coordinate whose size in metres exceeds
:data:`MAX_COORDINATE` (1000 km: past it, squares and forces overflow or lose
all precision) is refused naming the file and line.
"""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path

import numpy as np

from terradyn.io.text import read_text_strict

__all__ = ["LENGTH_UNITS", "MAX_COORDINATE", "check_coordinates", "read_points"]

#: length units a file may use, with their value in metres
LENGTH_UNITS = {"m": 1.0, "cm": 0.01, "mm": 0.001}

#: the largest coordinate a shape file may hold, after unit conversion [m]
MAX_COORDINATE = 1.0e6


def check_coordinates(values, *, where):
    """Refuse coordinates [m] that are not finite or larger than :data:`MAX_COORDINATE`.

    Raises
    ------
    ValueError
        ``"<where>: ..."`` with the offending value.
    """
    for value in values:
        if not math.isfinite(value) or abs(value) > MAX_COORDINATE:
            raise ValueError(
                f"{where}: coordinate {value:g} m is not finite or beyond "
                f"+-{MAX_COORDINATE:g} m after unit conversion; check the unit in the header"
            )


def read_points(path):
    """Read an (n, 2) array of (x, z) points [m] from a shape CSV.

    Raises
    ------
    ValueError
        Naming the file and line: a header that is not ``x_<unit>,z_<unit>``,
        an unknown unit, a row with the wrong number of fields, a non-numeric
        or non-finite value, a coordinate beyond :data:`MAX_COORDINATE`, no
        points at all, or a file that is not UTF-8 text.
    FileNotFoundError
        If the file does not exist.
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"shape file {path} does not exist")
    text = read_text_strict(path)
    rows = [
        (number, row)
        for number, row in enumerate(csv.reader(io.StringIO(text, newline="")), start=1)
        if row and not row[0].lstrip().startswith("#")
    ]
    if not rows:
        raise ValueError(f"{path}: empty shape file; expected a header x_cm,z_cm or x_m,z_m")
    number, header = rows[0]
    header = [name.strip() for name in header]
    if len(header) != 2 or not header[0].startswith("x_") or not header[1].startswith("z_"):
        raise ValueError(
            f"{path}:{number}: header {','.join(header)!r}; expected 'x_<unit>,z_<unit>' "
            f"with unit one of {list(LENGTH_UNITS)}"
        )
    units = {name.split("_", 1)[1] for name in header}
    if len(units) != 1 or next(iter(units)) not in LENGTH_UNITS:
        raise ValueError(
            f"{path}:{number}: unknown or mixed units in header {','.join(header)!r}; "
            f"expected both columns in one of {list(LENGTH_UNITS)}"
        )
    scale = LENGTH_UNITS[units.pop()]
    points = []
    for number, row in rows[1:]:
        if len(row) != 2:
            raise ValueError(f"{path}:{number}: expected 2 values (x, z), got {len(row)}")
        try:
            values = [float(field) for field in row]
        except ValueError:
            raise ValueError(f"{path}:{number}: non-numeric value in {row}") from None
        if not all(math.isfinite(v) for v in values):
            raise ValueError(f"{path}:{number}: non-finite value in {row}")
        check_coordinates([v * scale for v in values], where=f"{path}:{number}")
        points.append(values)
    if not points:
        raise ValueError(f"{path}: no points after the header")
    return np.array(points) * scale
