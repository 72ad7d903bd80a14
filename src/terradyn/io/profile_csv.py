"""2D profile outlines from CSV files: columns ``x_cm`` and ``z_cm``.

One point per row, in order around the outline (either orientation); lines
starting with ``#`` are comments.  Coordinates are converted to metres here.
The file is UTF-8 (a byte-order mark is accepted); coordinates beyond
:data:`terradyn.io.shapes.MAX_COORDINATE` after conversion are refused naming
the file and line.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from terradyn.conventions import CM
from terradyn.io.shapes import check_coordinates
from terradyn.io.text import read_text_strict

__all__ = ["read_profile_points"]


def read_profile_points(path):
    """Outline points of a profile CSV file [m], shape (n, 2).

    Raises
    ------
    FileNotFoundError
        If the file does not exist.
    ValueError
        For missing columns, non-numeric values or fewer than 3 points; the
        message names the file.
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"profile file {path} does not exist")
    numbered = [
        (number, line.strip())
        for number, line in enumerate(read_text_strict(path).splitlines(), start=1)
        if line.strip() and not line.lstrip().startswith("#")
    ]
    lines = [line for _, line in numbered]
    if not lines:
        raise ValueError(f"{path}: empty profile file; expected columns x_cm,z_cm")
    header = [name.strip() for name in lines[0].split(",")]
    if "x_cm" not in header or "z_cm" not in header:
        raise ValueError(f"{path}: expected columns x_cm and z_cm, got {header}")
    ix, iz = header.index("x_cm"), header.index("z_cm")
    points = []
    for number, line in numbered[1:]:
        cells = [cell.strip() for cell in line.split(",")]
        try:
            points.append((float(cells[ix]), float(cells[iz])))
        except (ValueError, IndexError):
            message = f"{path}:{number}: expected numbers x_cm, z_cm, got {line!r}"
            raise ValueError(message) from None
        check_coordinates([value * CM for value in points[-1]], where=f"{path}:{number}")
    array = np.array(points, dtype=float)
    if len(array) < 3 or not np.isfinite(array).all():
        raise ValueError(f"{path}: expected at least 3 finite points, got {len(array)}")
    return array * CM
