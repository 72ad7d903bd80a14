"""Findings computed from a sweep table, and their comparison with the study.

Every statement of the study summary is built here from the table (nothing
is written by hand): which shapes give the most and least force and stress at
each intrusion angle, what kind of shape they are, how force relates to
contact area, and whether each of the powder study's findings (Kerimoglu et
al., ``reference/literature.md`` section 1 "findings") holds in our table.

Shape classes, from the free control depths ``d_1 .. d_m`` (with the pinned
ends at depth 0):

* ``flat``: all free depths equal;
* ``wedge``: a single valley (depths non-decreasing, then non-increasing)
  whose deepest point is one column: a sharp bottom;
* ``bowl``: a single valley whose deepest level spans two or more columns: a
  flat bottom with sloped sides;
* ``wavy``: anything else (at least one interior rise between two dips: a
  curvy profile).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.stats import spearmanr

from terradyn.design.ranking import column, extremes, pareto_front, rows_at_angle

__all__ = ["SHAPE_CLASSES", "Finding", "classify_shapes", "study_findings", "summarize_angle"]

SHAPE_CLASSES = ("flat", "wedge", "bowl", "wavy")


def classify_shapes(free_depths, *, tolerance=1e-12):
    """Class of each shape from its free control depths.

    Parameters
    ----------
    free_depths : array_like, shape (B, m)
        Depths [any unit].

    Returns
    -------
    numpy.ndarray of str, shape (B,)

    Examples
    --------
    >>> classify_shapes([[1, 1, 1], [1, 3, 2], [1, 3, 3], [3, 1, 3], [1, 1, 2]]).tolist()
    ['flat', 'wedge', 'bowl', 'wavy', 'wedge']
    """
    d = np.atleast_2d(np.asarray(free_depths, dtype=float))
    steps = np.diff(d, axis=1)
    rising = steps > tolerance
    falling = steps < -tolerance
    flat = ~rising.any(axis=1) & ~falling.any(axis=1)
    # single valley: no rise after the first fall
    first_fall = np.where(falling.any(axis=1), np.argmax(falling, axis=1), d.shape[1])
    after = np.arange(steps.shape[1])[None, :] >= first_fall[:, None]
    unimodal = ~np.any(rising & after, axis=1)
    deepest = np.abs(d - d.max(axis=1, keepdims=True)) <= tolerance
    strict = deepest.sum(axis=1) == 1
    out = np.full(len(d), "wavy", dtype=object)
    out[unimodal] = "bowl"
    out[unimodal & strict] = "wedge"
    out[flat] = "flat"
    return out.astype(str)


@dataclass(frozen=True)
class Finding:
    """One finding of the study checked against our table.

    Attributes
    ----------
    study : str
        What the study found (paraphrased from literature.md section 1).
    ours : str
        What our table shows, with the numbers that decide it.
    agrees : bool or None
        Whether it agrees (None: not decidable from this table).
    """

    study: str
    ours: str
    agrees: bool | None


@dataclass(frozen=True)
class AngleSummary:
    """Extremes and statistics at one intrusion angle (rows index the table);
    ``gamma_deg`` is the angle as the table's column gives it [deg]."""

    gamma_deg: float
    top_force: np.ndarray
    bottom_force: np.ndarray
    top_stress: np.ndarray
    bottom_stress: np.ndarray
    pareto: np.ndarray
    force_area_spearman: float
    classes: dict = field(default_factory=dict)  # row -> class


def _controls(table):
    names = [n for n in table.column_names if n.startswith("control_")]
    names.sort(key=lambda n: int(n.split("_")[1]))
    return np.stack([column(table, n) for n in names], axis=1)


def _rows(table, gamma_deg):
    """Rows at one value of the table's ``gamma_deg`` column [deg]."""
    return rows_at_angle(table, np.radians(gamma_deg))


def summarize_angle(table, intrusion_angle, *, k=3):
    """Extremes, Pareto front and force-area rank correlation at one
    intrusion angle [rad]."""
    rows = rows_at_angle(table, intrusion_angle)
    top_f, bottom_f = extremes(table, by="fz_N", k=k, intrusion_angle=intrusion_angle)
    top_s, bottom_s = extremes(table, by="stress_Pa", k=k, intrusion_angle=intrusion_angle)
    front = pareto_front(table, intrusion_angle=intrusion_angle)
    fz, area = column(table, "fz_N")[rows], column(table, "area_m2")[rows]
    rho = float(spearmanr(area, fz).statistic) if len(rows) > 2 else float("nan")
    chosen = np.unique(np.concatenate([top_f, bottom_f, top_s, bottom_s, front]))
    kinds = classify_shapes(_controls(table)[chosen])
    return AngleSummary(
        float(np.round(np.degrees(intrusion_angle), 9)),
        top_f,
        bottom_f,
        top_s,
        bottom_s,
        front,
        rho,
        dict(zip(chosen.tolist(), kinds.tolist(), strict=True)),
    )


def _percentile_of(values, value):
    return 100.0 * float(np.mean(values <= value))


def study_findings(table, *, shadowless=None, comparison=None, comparison_name="comparison"):
    """The powder study's findings, each checked against the table.

    Parameters
    ----------
    table : pyarrow.Table
        The sweep (shadowing on).
    shadowless : pyarrow.Table, optional
        The same sweep without shadowing (for the shadowing finding).
    comparison : pyarrow.Table, optional
        The same sweep for a second material (for the material finding).
    comparison_name : str

    Returns
    -------
    list of Finding
    """
    gammas = sorted(set(column(table, "gamma_deg").tolist()))
    controls = _controls(table)
    classes = classify_shapes(controls)
    fz, stress, area = (column(table, n) for n in ("fz_N", "stress_Pa", "area_m2"))
    findings = []

    # 1. flat bottom: largest stress at every gamma
    parts, agree = [], True
    for g in gammas:
        rows = _rows(table, g)
        best = rows[np.nanargmax(stress[rows])]
        parts.append(f"{g:g} deg: shape {int(column(table, 'shape')[best])} ({classes[best]})")
        agree &= classes[best] == "flat"
    findings.append(
        Finding(
            "A flat bottom gives the largest stress (force per area) at every gamma.",
            "Largest stress: " + "; ".join(parts) + ".",
            bool(agree),
        )
    )

    # 2. flat bottom: largest force at 45 deg
    near45 = [g for g in gammas if abs(g - 45.0) <= 1e-6]
    if near45:
        rows = _rows(table, 45.0)
        best = rows[np.nanargmax(fz[rows])]
        flat_rows = rows[classes[rows] == "flat"]
        best_flat = flat_rows[np.argmax(fz[flat_rows])] if flat_rows.size else None
        text = (
            f"Largest force at 45 deg: shape {int(column(table, 'shape')[best])} ({classes[best]}, "
        )
        text += f"{fz[best]:.4g} N)"
        if best_flat is not None:
            text += (
                f"; best flat shape {int(column(table, 'shape')[best_flat])}: {fz[best_flat]:.4g} N"
            )
        findings.append(
            Finding(
                "A flat bottom gives the largest force at gamma = 45 deg.",
                text + ".",
                bool(classes[best] == "flat"),
            )
        )
    else:
        findings.append(
            Finding(
                "A flat bottom gives the largest force at gamma = 45 deg.",
                "No 45 deg rows in this sweep.",
                None,
            )
        )

    # 3. curvy, larger-area shapes: largest force at 90 and 20 deg
    for target in (90.0, 20.0):
        present = [g for g in gammas if abs(g - target) <= 1e-6]
        claim = f"Curvy shapes of larger area give the largest force at gamma = {target:g} deg."
        if not present:
            findings.append(Finding(claim, f"No {target:g} deg rows in this sweep.", None))
            continue
        rows = _rows(table, target)
        best = rows[np.nanargmax(fz[rows])]
        pct = _percentile_of(area[rows], area[best])
        curvy = classes[best] in ("wavy", "bowl")
        text = (
            f"Largest force at {target:g} deg: shape {int(column(table, 'shape')[best])} "
            f"({classes[best]}), contact area at the {pct:.0f}th percentile of all shapes"
        )
        findings.append(Finding(claim, text + ".", bool(curvy and pct >= 50.0)))

    # 4. sharp wedges: smallest force
    parts, agree = [], True
    for g in gammas:
        rows = _rows(table, g)
        worst = rows[np.nanargmin(fz[rows])]
        parts.append(f"{g:g} deg: shape {int(column(table, 'shape')[worst])} ({classes[worst]})")
        agree &= classes[worst] == "wedge"
    findings.append(
        Finding(
            "Sharp wedges give the smallest force.",
            "Smallest force: " + "; ".join(parts) + ".",
            bool(agree),
        )
    )

    # 5. shadowing lowers force at near-horizontal intrusion
    claim = "Shadowing lowers the force at near-horizontal intrusion."
    if shadowless is not None:
        low, high = min(gammas), max(gammas)
        other = column(shadowless, "fz_N")
        drops = {}
        for g in (low, high):
            rows = _rows(table, g)
            ref_rows = _rows(shadowless, g)
            if not np.array_equal(
                column(table, "shape")[rows], column(shadowless, "shape")[ref_rows]
            ):
                raise ValueError(
                    "shadowless: its shapes do not match the table's row for row at "
                    f"{g:g} deg; give the same family's sweep without shadowing"
                )
            change = (fz[rows] - other[ref_rows]) / np.where(
                other[ref_rows] != 0, other[ref_rows], 1
            )
            drops[g] = (float(np.mean(change < -1e-9)) * 100, float(np.median(change)) * 100)
        text = (
            f"Shapes whose Fz drops with shadowing: {drops[low][0]:.0f}% at {low:g} deg "
            f"(median change {drops[low][1]:+.1f}%), {drops[high][0]:.0f}% at {high:g} deg "
            f"(median change {drops[high][1]:+.1f}%)"
        )
        findings.append(Finding(claim, text + ".", bool(drops[low][0] > drops[high][0])))
    else:
        findings.append(Finding(claim, "No sweep without shadowing was run.", None))

    # 6. material: powder resists horizontal intrusion relatively more
    claim = (
        "The powder resists horizontal intrusion relatively more than non-cohesive granular "
        "media (checked on the law used here, which for the demo powder is synthetic)."
    )
    if comparison is not None:

        def horizontal_share(t):
            g = min(gammas)
            rows = _rows(t, g)
            return float(np.median(np.abs(column(t, "fx_N")[rows]) / column(t, "fz_N")[rows]))

        ours, theirs = horizontal_share(table), horizontal_share(comparison)
        text = (
            f"Median |Fx| / Fz at {min(gammas):g} deg: {ours:.3f} here, {theirs:.3f} for "
            f"{comparison_name}"
        )
        findings.append(Finding(claim, text + ".", bool(ours > theirs)))
    return findings
