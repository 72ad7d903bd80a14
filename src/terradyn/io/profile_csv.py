"""2D profile outlines from CSV files: columns ``x_cm`` and ``z_cm``.

One point per row, in order around the outline (either orientation); lines
starting with ``#`` are comments.  Coordinates are converted to metres here.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from terradyn.conventions import CM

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
    lines = [
        line.strip()
        for line in path.read_text(encoding="utf-8").splitlines()
        if line.strip() and not line.lstrip().startswith("#")
    ]
    if not lines:
        raise ValueError(f"{path}: empty profile file; expected columns x_cm,z_cm")
    header = [name.strip() for name in lines[0].split(",")]
    if "x_cm" not in header or "z_cm" not in header:
        raise ValueError(f"{path}: expected columns x_cm and z_cm, got {header}")
    ix, iz = header.index("x_cm"), header.index("z_cm")
    points = []
    for number, line in enumerate(lines[1:], start=2):
        cells = [cell.strip() for cell in line.split(",")]
        try:
            points.append((float(cells[ix]), float(cells[iz])))
        except (ValueError, IndexError):
            message = f"{path}: data row {number}: expected numbers x_cm, z_cm, got {line!r}"
            raise ValueError(message) from None
    array = np.array(points, dtype=float)
    if len(array) < 3 or not np.isfinite(array).all():
        raise ValueError(f"{path}: expected at least 3 finite points, got {len(array)}")
    return array * CM
