"""The study's findings over the choices the powder study leaves open.

:func:`run_robustness` evaluates every finding of
:func:`terradyn.study.findings.study_findings` over

* the interpolant of the bottom curve: PCHIP and the clipped not-a-knot cubic
  spline (``FootpadFamily(interpolant=...)``; the study does not name its
  spline),
* the control levels: the family's levels (default 0.5 .. 3 cm) and the same
  levels shifted to start at 0 (default 0 .. 2.5 cm; both readings of "six of
  the 0.25 cm grid's depths"),
* the law: the main law, ``li2013-generic`` and ``poppy-lp``,
* shadowing on and off,

24 combinations by default, and says for each finding in how many it holds,
holds within ties, and which factors alone flip it.  The material finding is
judged against the comparison law swept on the same geometry and shadowing;
the shadowing finding compares shadowing on with off, so it is evaluated on
the "on" combinations only.

Each combination is one sweep (the default sweep takes about 0.5 s), plus one
comparison sweep per geometry and shadowing: 32 sweeps by default.  The law's
linearity is used where it pays, in :mod:`terradyn.study.sensitivity` (a
continuum of blended laws from two sweeps).
"""

from __future__ import annotations

import itertools
import time
from dataclasses import dataclass, field, replace

import numpy as np

from terradyn.design.sweeps import DEFAULT_INTRUSION_ANGLES, SweepSpec, sweep
from terradyn.study.findings import status_of, study_findings, table_classes
from terradyn.study.sensitivity import blend_winners, wall_ratio
from terradyn.study.ties import DEFAULT_TIES

__all__ = ["FACTORS", "RobustnessResult", "law_blends", "run_robustness"]

#: the factors of the robustness table, in the order of a combination
FACTORS = ("interpolant", "levels", "law", "shadowing")
DEFAULT_LAWS = ("li2013-generic", "poppy-lp")

_VERDICT = {"reproduced": "yes", "reproduced within ties": "tie", "contradicted": "no"}


@dataclass(frozen=True)
class RobustnessResult:
    """Verdicts of every finding over every combination.

    Attributes
    ----------
    factors : dict of str -> tuple of str
        Labels of each factor's values.
    combinations : list of tuple of str
        One label per factor, for each combination.
    keys : tuple of str
        The findings (``Finding.key``), the columns of ``verdicts``.
    claims : dict of str -> str
        What the study found, per key.
    verdicts : list of list of str
        Per combination and finding: ``yes`` (holds), ``tie`` (holds within
        ties), ``no``, ``-`` (not checked).
    tie_rule : str
    seconds : float
        Wall time of the run [s].
    sweeps : int
        Sweeps run.
    blends : list of WinnerBlend
        The winner along the blend of the main law and the first other law
        (shadowing on, the family as given).
    blend_forces : dict
        ``gamma_deg -> (fz_a, fz_b, shapes)`` normalised forces of that blend (figures).
    """

    factors: dict
    combinations: list
    keys: tuple
    claims: dict
    verdicts: list
    tie_rule: str
    seconds: float
    sweeps: int
    blends: list = field(default_factory=list)
    blend_forces: dict = field(default_factory=dict)

    def _matrix(self):
        return np.array(self.verdicts, dtype=object).reshape(len(self.combinations), -1)

    def summary(self):
        """Per finding: counts, status and the factors that flip it."""
        matrix = self._matrix()
        combos = np.array(self.combinations, dtype=object).reshape(len(self.combinations), -1)
        out = {}
        for j, key in enumerate(self.keys):
            verdicts = matrix[:, j]
            checked = verdicts != "-"
            holds = int(np.sum(verdicts == "yes"))
            ties = int(np.sum(np.isin(verdicts, ("yes", "tie"))))
            total = int(checked.sum())
            flips = []
            for f, factor in enumerate(FACTORS):
                others = [g for g in range(len(FACTORS)) if g != f]
                groups = {}
                for i in np.flatnonzero(checked):
                    groups.setdefault(tuple(combos[i, others]), set()).add(
                        verdicts[i] in ("yes", "tie")
                    )
                if any(len(v) > 1 for v in groups.values()):
                    flips.append(factor)
            if total == 0:
                status = "not checked"
            elif holds == total:
                status = "reproduced"
            elif ties == total:
                status = "reproduced within ties"
            elif ties == 0:
                status = "contradicted"
            else:
                status = "depends on " + ", ".join(flips or ["several factors together"])
            failing = [
                "/".join(combos[i])
                for i in np.flatnonzero(checked & ~np.isin(verdicts, ("yes", "tie")))
            ]
            fails_in = "; ".join(failing[:4]) + (
                f"; ... ({len(failing)})" if len(failing) > 4 else ""
            )
            out[key] = {
                "holds": holds,
                "within_ties": ties,
                "checked": total,
                "status": status,
                "flips": tuple(flips),
                "fails_in": fails_in or "none",
            }
        return out

    def statuses(self):
        """Per finding: its status with the counts, e.g. ``reproduced (24/24)``."""
        return {
            key: f"{row['status']} (holds in {row['holds']}, within ties in {row['within_ties']}"
            f" of {row['checked']})"
            for key, row in self.summary().items()
        }


def _shifted_levels(levels):
    low = levels[0]
    return tuple(float(v - low) for v in levels)


def _label(levels):
    return f"{levels[0] * 100:g}..{levels[-1] * 100:g} cm"


def law_blends(table_a, table_b, *, material_a, material_b, classes, gammas_deg=(90.0, 20.0)):
    """The winner along the blend of two laws' sweeps of one family (shadowing alike).

    Returns
    -------
    blends : list of WinnerBlend
    forces : dict of float -> (numpy.ndarray, numpy.ndarray, numpy.ndarray)
        Normalised Fz of every shape under each law, and the shape numbers, per
        angle (rows in table order).
    """
    from terradyn.design.ranking import column, rows_at_angle

    if material_a.cohesive_offset or material_b.cohesive_offset:
        raise ValueError(
            "material_a, material_b: a blend is linear in the forces only without a cohesive "
            f"offset; got {material_a.cohesive_offset} and {material_b.cohesive_offset} Pa"
        )
    half = np.pi / 2
    scale_a = float(material_a.law.alpha(0.0, half)[1])
    scale_b = float(material_b.law.alpha(0.0, half)[1])
    ratios = (wall_ratio(material_a), wall_ratio(material_b))
    classes = np.asarray(classes)
    blends, forces = [], {}
    for gamma in gammas_deg:
        rows_a = rows_at_angle(table_a, np.radians(gamma))
        rows_b = rows_at_angle(table_b, np.radians(gamma))
        shapes = column(table_a, "shape")[rows_a]
        if not np.array_equal(shapes, column(table_b, "shape")[rows_b]):
            raise ValueError("table_b: its shapes do not match table_a's row for row")
        fz_a = column(table_a, "fz_N")[rows_a] / scale_a
        fz_b = column(table_b, "fz_N")[rows_b] / scale_b
        blend = blend_winners(
            fz_a,
            fz_b,
            classes=classes[rows_a],
            ratios=ratios,
            names=(material_a.name, material_b.name),
            gamma_deg=gamma,
        )
        # report shape numbers, not row positions
        blends.append(replace(blend, winners=tuple(int(shapes[w]) for w in blend.winners)))
        forces[float(gamma)] = (fz_a, fz_b, shapes)
    return blends, forces


def run_robustness(
    material,
    *,
    family,
    comparison,
    laws=DEFAULT_LAWS,
    intrusion_angles=DEFAULT_INTRUSION_ANGLES,
    max_depth=0.05,
    n_depths=101,
    ties=DEFAULT_TIES,
    workers=1,
    progress=None,
):
    """Every finding over interpolant x control levels x law x shadowing.

    Parameters
    ----------
    material : Material
        The main law.
    family : FootpadFamily
        The family as studied (its interpolant and levels are the first values).
    comparison : Material
        The comparison law of the material finding.
    laws : sequence of str or Material
        The other laws (default ``li2013-generic``, ``poppy-lp``).
    intrusion_angles : sequence of float
        [rad].
    max_depth : float
        [m].
    n_depths : int
    ties : TieRule
    workers : int
        Local processes per sweep.
    progress : callable, optional
        ``progress(done, total)`` over the sweeps.

    Returns
    -------
    RobustnessResult
    """
    from terradyn import materials

    clock = time.perf_counter()
    others = [materials.resolve(law) for law in laws]
    all_laws = [material, *others]
    interpolants = (family.interpolant, "cubic" if family.interpolant == "pchip" else "pchip")
    level_sets = (tuple(family.levels), _shifted_levels(family.levels))
    if level_sets[1] == level_sets[0]:
        raise ValueError("family: its levels already start at 0; nothing to shift")
    total = len(interpolants) * len(level_sets) * (len(all_laws) + 1) * 2
    done = 0
    combinations, verdicts, keys, claims = [], [], None, {}
    blends, blend_forces = [], {}

    def run(spec):
        nonlocal done
        table = sweep(spec, workers=workers).table
        done += 1
        if progress is not None:
            progress(done, total)
        return table

    for interpolant, levels in itertools.product(interpolants, level_sets):
        variant = replace(
            family, interpolant=interpolant, levels=levels, top_contact=min(levels) == 0
        )

        def spec(law, shadowing, variant=variant):
            return SweepSpec(
                variant,
                law,
                intrusion_angles=intrusion_angles,
                max_depth=max_depth,
                n_depths=n_depths,
                shadowing=shadowing,
            )

        compared = {s: run(spec(comparison, s)) for s in (True, False)}
        classes = None
        for law in all_laws:
            tables = {s: run(spec(law, s)) for s in (True, False)}
            if classes is None:
                classes = table_classes(tables[True], family=variant)
            if variant == family and law is material and others:
                first = run(spec(others[0], True))
                blends, blend_forces = law_blends(
                    tables[True],
                    first,
                    material_a=material,
                    material_b=others[0],
                    classes=classes,
                )
            for shadowing in (True, False):
                findings = study_findings(
                    tables[shadowing],
                    shadowless=tables[False] if shadowing else None,
                    comparison=compared[shadowing],
                    comparison_name=comparison.name,
                    classes=classes,
                    ties=ties,
                )
                if keys is None:
                    keys = tuple(f.key for f in findings)
                    claims = {f.key: f.study for f in findings}
                combinations.append(
                    (interpolant, _label(levels), law.name, "on" if shadowing else "off")
                )
                verdicts.append(
                    [_VERDICT.get(status_of(f.agrees, f.within_ties), "-") for f in findings]
                )
    factors = {
        "interpolant": interpolants,
        "levels": tuple(_label(v) for v in level_sets),
        "law": tuple(law.name for law in all_laws),
        "shadowing": ("on", "off"),
    }
    return RobustnessResult(
        factors,
        combinations,
        keys,
        claims,
        verdicts,
        ties.describe(ensemble=False).capitalize(),
        time.perf_counter() - clock,
        done,
        blends,
        blend_forces,
    )
