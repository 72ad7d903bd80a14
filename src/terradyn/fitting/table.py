"""The :class:`AlphaTable`: stress-per-depth slopes on the (beta, gamma) grid.

One row per (beta, gamma) cell; the per-repeat values are kept (as
``(cells, repeats)`` arrays padded with NaN) so that the Fourier fit can
bootstrap over trials.  Means and standard deviations (``ddof = 1``; NaN for a
single repeat) are computed from them.

Sign convention of the slopes: ``alpha_z`` is ``Fz / (A depth)`` and
``alpha_x`` is ``-Fx / (A depth)`` (Fx along the horizontal direction of
travel), so ``alpha_z > 0`` supports and ``alpha_x > 0`` is drag, as in the
Li law.  The intercepts use the same signs: a positive intercept is a
cohesive stress resisting the motion [Pa].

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
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

import numpy as np

from terradyn.conventions import N_PER_CM3
from terradyn.io.atomic import write_text_atomic

__all__ = ["QUANTITIES", "AlphaTable", "read_alpha_table", "write_alpha_table"]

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
_HEADER_LINE = "# terradyn alpha table, version 1"


def _readonly(values, ndim):
    array = np.array(values, dtype=float)
    if ndim == 2 and array.ndim == 1:
        array = array[:, None]
    array.setflags(write=False)
    return array


def _nanstd(values):
    count = np.sum(~np.isnan(values), axis=1)
    mean = np.nanmean(values, axis=1)
    squares = np.nansum((values - mean[:, None]) ** 2, axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(count > 1, np.sqrt(squares / np.maximum(count - 1, 1)), np.nan)


@dataclass(frozen=True)
class AlphaTable:
    """Slopes of stress against depth per (beta, gamma) cell, per repeat.

    Parameters
    ----------
    attack_angle, intrusion_angle : numpy.ndarray, shape (c,)
        ``beta`` and ``gamma`` of each cell [rad].
    repeats : Mapping of str to numpy.ndarray, shape (c, r)
        Per-repeat ``alpha_x``, ``alpha_z`` [N/m^3], ``intercept_x``,
        ``intercept_z`` [Pa], ``r_squared_x``, ``r_squared_z`` [-] and the
        standard errors of each trial's line fit ``alpha_x_standard_error``,
        ``alpha_z_standard_error`` [N/m^3], ``intercept_x_standard_error``,
        ``intercept_z_standard_error`` [Pa] (see :data:`QUANTITIES`),
        NaN-padded where a cell has fewer repeats.
        Only ``alpha_x`` and ``alpha_z`` are required.
    metadata : Mapping
        Where the table comes from (``data_sha256``, the depth window, ...).
    """

    attack_angle: np.ndarray
    intrusion_angle: np.ndarray
    repeats: Mapping = field(repr=False)
    metadata: Mapping = field(default_factory=dict)

    def __post_init__(self):
        beta = _readonly(self.attack_angle, 1)
        gamma = _readonly(self.intrusion_angle, 1)
        if beta.ndim != 1 or gamma.shape != beta.shape:
            raise ValueError(
                f"attack_angle, intrusion_angle: expected two (c,) arrays, got {beta.shape} "
                f"and {gamma.shape}"
            )
        unknown = set(self.repeats) - set(QUANTITIES)
        if unknown:
            raise ValueError(
                f"repeats: unknown quantities {sorted(unknown)}; expected {list(QUANTITIES)}"
            )
        for required in ("alpha_x", "alpha_z"):
            if required not in self.repeats:
                raise ValueError(f"repeats: missing {required!r}")
        repeats = {}
        shape = None
        for name in QUANTITIES:
            if name not in self.repeats:
                continue
            values = _readonly(self.repeats[name], 2)
            shape = values.shape if shape is None else shape
            if values.shape != shape or values.shape[0] != beta.size:
                raise ValueError(
                    f"repeats[{name!r}]: expected shape ({beta.size}, r) like the others, "
                    f"got {values.shape}"
                )
            repeats[name] = values
        counts = np.sum(~np.isnan(repeats["alpha_x"]), axis=1)
        if np.any(counts == 0) or np.any(
            np.isnan(repeats["alpha_x"]) != np.isnan(repeats["alpha_z"])
        ):
            raise ValueError(
                "repeats: every cell needs at least one repeat with alpha_x and alpha_z"
            )
        object.__setattr__(self, "attack_angle", beta)
        object.__setattr__(self, "intrusion_angle", gamma)
        object.__setattr__(self, "repeats", MappingProxyType(repeats))
        object.__setattr__(self, "metadata", MappingProxyType(dict(self.metadata)))

    def __len__(self):
        return self.attack_angle.size

    @property
    def trial_count(self):
        """Number of repeats per cell, shape (c,) int."""
        return np.sum(~np.isnan(self.repeats["alpha_x"]), axis=1)

    def mean(self, name):
        """Mean over repeats of a quantity, shape (c,) (NaN if absent)."""
        if name not in self.repeats:
            return np.full(len(self), np.nan)
        return np.nanmean(self.repeats[name], axis=1)

    def std(self, name):
        """Sample standard deviation (``ddof=1``) over repeats, shape (c,)."""
        if name not in self.repeats:
            return np.full(len(self), np.nan)
        return _nanstd(self.repeats[name])

    @property
    def alpha_x(self):
        """Mean ``alpha_x`` per cell [N/m^3]."""
        return self.mean("alpha_x")

    @property
    def alpha_z(self):
        """Mean ``alpha_z`` per cell [N/m^3]."""
        return self.mean("alpha_z")

    @property
    def alpha_x_std(self):
        """Standard deviation of ``alpha_x`` over repeats [N/m^3]."""
        return self.std("alpha_x")

    @property
    def alpha_z_std(self):
        """Standard deviation of ``alpha_z`` over repeats [N/m^3]."""
        return self.std("alpha_z")

    @property
    def intercept_x(self):
        """Mean intercept of ``-Fx/A`` against depth (cohesive offset) [Pa]."""
        return self.mean("intercept_x")

    @property
    def intercept_z(self):
        """Mean intercept of ``Fz/A`` against depth (cohesive offset) [Pa]."""
        return self.mean("intercept_z")

    def save(self, path):
        """Write as CSV, atomically; see :func:`write_alpha_table`."""
        return write_alpha_table(self, path)


def _format(value):
    return "" if math.isnan(value) else f"{value:.10g}"


def write_alpha_table(table, path):
    """Write an :class:`AlphaTable` as CSV (atomically).  Returns the path."""
    buffer = io.StringIO()
    buffer.write(_HEADER_LINE + "\n")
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


def read_alpha_table(path):
    """Read an alpha table CSV written by :func:`write_alpha_table`.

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
    return AlphaTable(np.array(beta), np.array(gamma), repeats, metadata)
