"""Optimisation past the grid: control depths as continuous variables.

The free control depths of a :class:`~terradyn.design.FootpadFamily` become
continuous variables in ``bounds`` (default: from the smallest to the largest
level), and :func:`scipy.optimize.differential_evolution` (seeded, vectorised
over its population) searches for the largest vertical force ``Fz`` at the
final depth, or the largest stress ``Fz / area``, at one intrusion angle or
averaged over several, optionally with the contact area held under a budget
(a constraint, handled by SciPy's feasibility rules).  The same objective is
evaluated on every grid member first; the best grid member seeds the search,
so the result is never worse than the grid, and the report says by how much
it is better.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import NonlinearConstraint, differential_evolution

from terradyn.checks import SolverError, check_choice
from terradyn.design.families import FootpadFamily
from terradyn.design.kernel import submersion_of, translation_force_curves
from terradyn.design.ranking import column, rows_at_angle
from terradyn.geometry.elements import Elements
from terradyn.kinematics import direction_from_intrusion_angle

__all__ = ["METRICS", "OptimizationResult", "evaluate", "grid_objective", "optimize"]

#: what can be maximised
METRICS = ("force", "stress")
_GRID_BATCH = 4096


@dataclass(frozen=True)
class OptimizationResult:
    """Best shape found past the grid, and the best grid shape for comparison.

    Attributes
    ----------
    metric : str
        ``"force"`` (mean Fz at the final depth [N]) or ``"stress"`` (mean
        Fz / area [Pa]).
    intrusion_angles : tuple of float
        Intrusion angles averaged over [rad].
    control_depths : numpy.ndarray, shape (n_free,)
        Best free control depths found [m].
    value : float
        Objective at ``control_depths`` [N or Pa].
    area : float
        Its contact area at the final depth [m^2].
    grid_index : int
        Best grid member (respecting the area budget), -1 if none fits.
    grid_control_depths : numpy.ndarray
        Its control depths [m].
    grid_value, grid_area : float
        Its objective [N or Pa] and contact area [m^2].
    improvement : float
        ``value / grid_value - 1`` (0 means no gain over the grid).
    area_budget : float or None
        [m^2].
    evaluations : int
        Objective evaluations by the optimiser (shapes).
    message : str
        SciPy's message.
    """

    metric: str
    intrusion_angles: tuple
    control_depths: np.ndarray
    value: float
    area: float
    grid_index: int
    grid_control_depths: np.ndarray
    grid_value: float
    grid_area: float
    improvement: float
    area_budget: float | None
    evaluations: int
    message: str

    @property
    def beats_grid(self):
        """True when the optimum is better than the best grid shape (by > 1e-9)."""
        return bool(self.improvement > 1e-9)


def contact_area(family, free_depths, *, max_depth=0.05):
    """Contact area of each shape at the final depth [m^2], shape (B,): the
    bottom-curve elements whose centres are below the surface.  Geometry
    only: no force is computed."""
    return _contact_area(family, family.elements_from_depths(free_depths), max_depth)


def _members(body, index):
    """The bodies ``index`` of a batch of 2D elements (the geometry of each shape
    does not depend on the batch it was built in)."""
    return Elements(
        body.centres[index], body.normals[index], body.areas[index],
        corners=body.corners[index], width=body.width, closed=body.closed,
    )  # fmt: skip


def _contact_area(family, body, max_depth):
    """:func:`contact_area` of built elements."""
    heights = body.centres[..., 1] - body.lowest_height()[..., None]
    bottom = np.arange(body.count) < family.n_elements
    return np.sum(body.areas * ((heights < float(max_depth)) & bottom), axis=1)


def evaluate(
    family, material, free_depths, *, intrusion_angles, max_depth=0.05, n_depths=101, metric="force"
):
    """Objective and contact area for a batch of (continuous) control depths.

    Parameters
    ----------
    family : FootpadFamily
    material : Material or stress law
    free_depths : array_like, shape (B, n_free)
        [m], positive.
    intrusion_angles : sequence of float
        Intrusion angles [rad]; the objective is averaged over them.
    max_depth : float
        Final depth of the lowest point [m].
    n_depths : int
        Depth samples (shadowing on; only the final depth enters).
    metric : {"force", "stress"}

    Returns
    -------
    value : numpy.ndarray, shape (B,)
        Mean Fz at the final depth [N] or mean Fz / area [Pa].
    area : numpy.ndarray, shape (B,)
        Contact area (bottom curve below the surface at the final depth) [m^2].
    """
    check_choice(metric, METRICS, "metric")
    return _evaluate_body(
        family, material, family.elements_from_depths(free_depths),
        intrusion_angles=intrusion_angles, max_depth=max_depth, n_depths=n_depths, metric=metric,
    )  # fmt: skip


def _evaluate_body(family, material, body, *, intrusion_angles, max_depth, n_depths, metric):
    """:func:`evaluate` of built elements."""
    depths = np.linspace(0.0, float(max_depth), int(n_depths))
    bottom = np.arange(body.count) < family.n_elements
    values = []
    area = None
    submersion = submersion_of(body, depths)
    for gamma in intrusion_angles:
        force, heights = translation_force_curves(
            body,
            material,
            direction_from_intrusion_angle(gamma),
            depths,
            submersion=submersion,
        )
        if area is None:
            area = np.sum(body.areas * ((heights < depths[-1]) & bottom), axis=1)
        fz = force[:, -1, 1]
        values.append(fz if metric == "force" else fz / area)
    return np.mean(values, axis=0), area


def _grid_evaluation(family, material, options):
    """:func:`evaluate` over every family member, in batches."""
    grid_value, grid_area = [], []
    for start in range(0, family.size, _GRID_BATCH):
        depths = family.control_depths(np.arange(start, min(family.size, start + _GRID_BATCH)))
        value, area = evaluate(family, material, depths, **options)
        grid_value.append(value)
        grid_area.append(area)
    return np.concatenate(grid_value), np.concatenate(grid_area)


def grid_objective(table, *, intrusion_angles, size, metric="force"):
    """The objective and contact area of every member from a sweep table.

    What :func:`optimize` would evaluate over the grid, read from a sweep of
    the same family, material and depths (its ``fz_N`` is Fz at the final
    depth, its ``area_m2`` the same contact area): the mean over the angles
    of Fz, or of Fz / area, in the arithmetic of :func:`evaluate`.

    Parameters
    ----------
    table : pyarrow.Table
        A sweep table (columns ``shape``, ``gamma_deg``, ``fz_N``, ``area_m2``).
    intrusion_angles : sequence of float
        Intrusion angles [rad], each a value of the table's ``gamma_deg``.
    size : int
        Family size: each angle's rows must hold every shape ``0 .. size - 1``.
    metric : {"force", "stress"}

    Returns
    -------
    value, area : numpy.ndarray, shape (size,)
        [N or Pa] and [m^2], in shape order.

    Raises
    ------
    ValueError
        If an angle's rows are not every shape once.
    """
    check_choice(metric, METRICS, "metric")
    shapes, fz, areas = (column(table, name) for name in ("shape", "fz_N", "area_m2"))
    values, area = [], None
    for gamma in np.atleast_1d(np.asarray(intrusion_angles, dtype=float)):
        rows = rows_at_angle(table, float(gamma))
        rows = rows[np.argsort(shapes[rows], kind="stable")]
        if not np.array_equal(shapes[rows], np.arange(size)):
            raise ValueError(
                f"table: expected every shape 0..{size - 1} once at "
                f"{np.degrees(gamma):g} deg, got {rows.size} rows"
            )
        if area is None:
            area = areas[rows]
        values.append(fz[rows] if metric == "force" else fz[rows] / area)
    return np.mean(values, axis=0), area


def optimize(
    family,
    material,
    *,
    intrusion_angles=(np.pi / 2,),
    metric="force",
    area_budget=None,
    bounds=None,
    max_depth=0.05,
    n_depths=101,
    seed=0,
    max_iterations=100,
    population_size=15,
    tolerance=1e-6,
    grid=None,
):
    """Largest force or stress over continuous control depths.

    Parameters
    ----------
    family : FootpadFamily
        Sets the columns, pinned points, width and discretisation; its levels
        give the default bounds and the grid compared against.
    material : Material or stress law
    intrusion_angles : sequence of float
        Intrusion angles [rad] (the objective is their mean).
    metric : {"force", "stress"}
    area_budget : float, optional
        Largest contact area allowed [m^2].
    bounds : (float, float), optional
        Range of every free depth [m]; default (min level, max level).
    max_depth : float
        Final depth [m].
    n_depths : int
        Depth samples.
    seed : int
        Seed of the optimiser (results are reproducible).
    max_iterations, population_size, tolerance
        Passed to :func:`scipy.optimize.differential_evolution` as its
        ``maxiter``, ``popsize`` and ``tol``.
    grid : (numpy.ndarray, numpy.ndarray), optional
        The objective [N or Pa] and contact area [m^2] of every family member,
        in index order, when they are already known: :func:`grid_objective`
        reads them from a sweep table of the same family, material, angles and
        depths (the sweep computes them with the same kernel, so they are the
        same numbers).  Default: evaluated here (:func:`evaluate`).

    Returns
    -------
    OptimizationResult

    Raises
    ------
    terradyn.checks.SolverError
        If no shape found meets ``area_budget``.

    Examples
    --------
    >>> import terradyn as td
    >>> family = td.design.default_family(columns=(0.02, 0.04), levels=(0.01, 0.02))
    >>> material = td.materials.get("li2013-generic")
    >>> best = optimize(family, material, max_iterations=5, population_size=5)
    >>> best.value >= best.grid_value * (1 - 1e-9)   # seeded with the best grid shape
    True
    """
    if not isinstance(family, FootpadFamily):
        raise TypeError(f"family: expected a FootpadFamily, got {type(family).__name__}")
    check_choice(metric, METRICS, "metric")
    gammas = tuple(float(g) for g in np.atleast_1d(np.asarray(intrusion_angles, dtype=float)))
    if not gammas or any(not np.isfinite(g) or abs(g) > np.pi / 2 + 1e-12 for g in gammas):
        raise ValueError(
            f"intrusion_angles: expected angles in [-90, 90] deg, got "
            f"{np.degrees(gammas).round(6).tolist()} deg"
        )
    max_depth = float(max_depth)
    if not np.isfinite(max_depth) or max_depth <= 0:
        raise ValueError(f"max_depth: expected a positive final depth [m], got {max_depth}")
    if bounds is None:
        bounds = (min(family.levels), max(family.levels))
    low, high = (float(b) for b in bounds)
    if not (0 < low < high):
        raise ValueError(f"bounds: expected 0 < low < high [m], got {bounds}")
    if area_budget is not None:
        area_budget = float(area_budget)
        if not np.isfinite(area_budget) or area_budget <= 0:
            raise ValueError(f"area_budget: expected a positive area [m^2], got {area_budget}")
    options = {
        "intrusion_angles": gammas,
        "max_depth": max_depth,
        "n_depths": n_depths,
        "metric": metric,
    }

    # the best grid member under the same objective (and budget)
    if grid is None:
        grid_value, grid_area = _grid_evaluation(family, material, options)
    else:
        grid_value, grid_area = (np.asarray(values, dtype=float) for values in grid)
        if grid_value.shape != (family.size,) or grid_area.shape != (family.size,):
            raise ValueError(
                f"grid: expected the objective and the area of all {family.size} members, "
                f"got shapes {grid_value.shape} and {grid_area.shape}"
            )
    feasible = np.isfinite(grid_value)
    if area_budget is not None:
        feasible &= grid_area <= area_budget
    grid_index = int(np.argmax(np.where(feasible, grid_value, -np.inf))) if feasible.any() else -1

    counter = {"evaluations": 0}
    built = {}  # the last population's elements: SciPy asks for the constraint of a
    # generation, then the objective of its feasible members, which reuse them

    def body_of(x):
        population = np.atleast_2d(np.asarray(x, dtype=float).T)
        rows = built.get("rows", {})
        index = [rows.get(row.tobytes()) for row in population]
        if None in index:
            body = family.elements_from_depths(population)
            built.update(body=body, rows={row.tobytes(): i for i, row in enumerate(population)})
            return body
        return _members(built["body"], np.asarray(index, dtype=np.int64))

    def objective(x):  # x: (n_free, S) or (n_free,)
        body = body_of(x)
        counter["evaluations"] += body.centres.shape[0]
        value, _ = _evaluate_body(family, material, body, **options)
        return -value if np.ndim(x) > 1 else -float(value[0])

    constraints = ()
    if area_budget is not None:

        def area_of(x):  # geometry only: no second force evaluation per generation
            area = _contact_area(family, body_of(x), max_depth)
            return area[None, :] if np.ndim(x) > 1 else area[:1]

        constraints = (NonlinearConstraint(area_of, -np.inf, area_budget),)
    x0 = None
    if grid_index >= 0:
        # inside the bounds after SciPy's rescaling too (rounding may push an end past 1)
        unit = np.clip((family.control_depths(grid_index) - low) / (high - low), 1e-12, 1 - 1e-12)
        x0 = low + unit * (high - low)
    solution = differential_evolution(
        objective,
        [(low, high)] * family.n_free,
        seed=seed,
        maxiter=int(max_iterations),
        popsize=int(population_size),
        tol=tolerance,
        polish=False,
        vectorized=True,
        updating="deferred",
        constraints=constraints,
        x0=x0,
    )
    best = np.asarray(solution.x, dtype=float)
    value, area = evaluate(family, material, best[None, :], **options)
    value, area = float(value[0]), float(area[0])
    if area_budget is not None and not area <= area_budget * (1 + 1e-9):
        raise SolverError(
            f"area_budget: no shape found with a contact area within {area_budget:.4g} m^2 "
            f"(the optimiser's best has {area:.4g} m^2: "
            f"{solution.message})"
        )
    if grid_index >= 0:
        reference = float(grid_value[grid_index])
        improvement = value / reference - 1.0 if reference != 0 else float("nan")
        grid_depths = family.control_depths(grid_index)
        reference_area = float(grid_area[grid_index])
    else:
        reference, improvement = float("nan"), float("nan")
        grid_depths, reference_area = np.full(family.n_free, np.nan), float("nan")
    return OptimizationResult(
        metric=metric,
        intrusion_angles=gammas,
        control_depths=best,
        value=value,
        area=area,
        grid_index=grid_index,
        grid_control_depths=grid_depths,
        grid_value=reference,
        grid_area=reference_area,
        improvement=improvement,
        area_budget=area_budget,
        evaluations=counter["evaluations"],
        message=str(solution.message),
    )
