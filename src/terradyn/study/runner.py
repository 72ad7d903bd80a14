"""The footpad design study end to end: sweeps, findings, optimum, figures, summary.

:func:`run_study` is what ``terradyn study`` runs.  On its defaults it sweeps
the default family (7776 shapes, gamma = 20, 45, 90 deg, to 5 cm, shadowing
on) with the SYNTHETIC demo powder law (``demo-powder``: invented
coefficients, not cornstarch, not a measurement) and, for comparison, with
glass beads (the Li 2013 generic law times 0.33 N/cm^3, Treers et al. 2021);
checks the powder study's findings against the table; optimises the control
depths past the grid; and writes into the output folder::

    sweep.parquet, manifest.json, chunks/     the main sweep (a sweep folder)
    comparison/sweep.parquet, ...             the comparison sweep
    figures/*.png                             the study's figures
    summary.md, report.html                   the summary (HTML self-contained)

Re-running on the same folder reuses the finished sweep chunks; a folder
holding a different sweep is refused before anything is written, and so is a
folder where a file the study writes (``summary.md``, ``report.html``,
``figures/*.png``) exists and was not written by terradyn (the study marks
what it writes with ``.terradyn-output``, in the folder and in ``figures/``;
see :mod:`terradyn.io.outputs`).
"""

from __future__ import annotations

import contextlib
import shutil
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from terradyn.design.families import FootpadFamily, default_family
from terradyn.design.optimisation import grid_objective, optimize
from terradyn.design.ranking import column, pareto_front, rows_at_angle
from terradyn.design.shape_classes import ClassRule, shape_classes
from terradyn.design.sweep_metrics import reused_geometry
from terradyn.design.sweeps import DEFAULT_INTRUSION_ANGLES, SweepSpec, check_folder, sweep
from terradyn.io.outputs import check_replaceable, output_folder
from terradyn.plotting._process import FigureProcess, draw_figures
from terradyn.plotting.core import law_grids
from terradyn.study.findings import rank_correlation, study_findings, table_classes
from terradyn.study.report import (
    Block,
    angle_blocks,
    findings_block,
    render_html,
    render_markdown,
    robustness_blocks,
    sensitivity_blocks,
)
from terradyn.study.ties import TieRule

__all__ = ["StudyResult", "run_study"]

DEFAULT_MATERIAL = "demo-powder"
DEFAULT_COMPARISON = "glass-beads"
#: the figures of figures/ (PNG) and the summary files, in the order they are written
FIGURE_NAMES = (
    "laws",
    "sample_shapes",
    "intrusion",
    "force_depth",
    "force_vs_area",
    "stress_vs_area",
    "gallery",
    "materials",
)
#: the order in which the figure process starts them: slowest first (measured)
DRAWING_ORDER = (
    "force_vs_area",
    "laws",
    "stress_vs_area",
    "materials",
    "gallery",
    "sample_shapes",
    "force_depth",
    "intrusion",
)
#: the figure that ``robustness=True`` adds
ROBUSTNESS_FIGURE_NAMES = ("winner_blend",)
#: the figures that need no table (the first of FIGURE_NAMES), queued before the main sweep
_LAW_FIGURE_NAMES = ("laws",)
SUMMARY_NAMES = ("summary.md", "report.html")
#: the study's figure of one intrusion and its force curves used gamma = 70 deg
CURVE_GAMMA_DEG = 70.0
#: laws drawn from a fitted material's ensemble for the study's intervals (the
#: sweep's ``*_p05/_p50/_p95`` columns, the bands of ``force_depth.png``)
STUDY_UNCERTAINTY = 200


def describe_material(material):
    """One honest line on a material: synthetic ones say so."""
    synthetic = bool(dict(material.provenance).get("synthetic", False))
    if synthetic:
        return (
            f"{material.name}: synthetic demo powder (invented coefficients that mimic the "
            f"powder study's qualitative findings; not a measured medium); {material.citation}"
        )
    return f"{material.name}: {material.notes}; {material.citation}"


@dataclass(frozen=True)
class StudyResult:
    """Paths and results of :func:`run_study`."""

    directory: Path
    table_path: Path
    comparison_path: Path
    summary_path: Path
    html_path: Path
    figures: dict
    findings: list
    optimization: object
    timings: dict = field(default_factory=dict)


def _rows(table, gamma_deg):
    """Rows at one value of the table's ``gamma_deg`` column [deg]."""
    return rows_at_angle(table, np.radians(gamma_deg))


def _sample_shapes(table, family):
    """Three shapes to draw: most stress, least force (lowest angle), most force
    (highest angle); others fill in when these coincide."""
    gammas = sorted(set(column(table, "gamma_deg").tolist()))
    shapes, fz, stress = column(table, "shape"), column(table, "fz_N"), column(table, "stress_Pa")
    low, high = _rows(table, gammas[0]), _rows(table, gammas[-1])
    chosen = [
        int(shapes[high[np.nanargmax(stress[high])]]),
        int(shapes[low[np.nanargmin(fz[low])]]),
        int(shapes[high[np.nanargmax(fz[high])]]),
    ]
    out = []
    for index in [*chosen, family.size // 2, family.size // 3, 1]:
        if index not in out:
            out.append(index)
    return out[:3]


def run_study(
    output="terradyn-study",
    *,
    material=DEFAULT_MATERIAL,
    comparison=DEFAULT_COMPARISON,
    family=None,
    intrusion_angles=DEFAULT_INTRUSION_ANGLES,
    max_depth=0.05,
    n_depths=101,
    k=3,
    workers=1,
    scheduler=None,
    run_optimizer=True,
    robustness=False,
    progress=None,
    figure_process=False,
):
    """Run the whole study and write its folder.

    Parameters
    ----------
    output : str or Path
        Study folder (created; a folder holding a different study is refused).
    material, comparison : str, Path or Material
        Main and comparison laws (preset name or material JSON file).
    family : FootpadFamily, optional
        Default: :func:`~terradyn.design.default_family`.
    intrusion_angles : sequence of float
        Intrusion angles [rad] in [-pi/2, pi/2] (default 20, 45 and 90 deg).
    max_depth : float
        Final depth [m].
    n_depths : int
        Depth samples.
    k : int
        How many extremes to show at each end.
    workers : int
        Local processes for the sweeps.
    scheduler : str or distributed.Client, optional
        Dask scheduler for the sweeps.
    run_optimizer : bool
        Run the optimisation past the grid.
    robustness : bool
        Also evaluate every finding over interpolant x control levels x law x
        shadowing (:func:`terradyn.study.robustness.run_robustness`) and the
        winner along a blend of two laws, with its figure.
    progress : callable, optional
        ``progress(stage, done, total)``; stages are "sweep", "comparison"
        (and "robustness").
    figure_process : bool or FigureProcess
        Draw the figures in a second process while the sweeps, the findings
        and the optimiser run here (the laws' figure from the start, into a
        temporary folder of the system's until the figures folder exists;
        the main table's from the end of the main sweep on); then both
        processes draw what is left (:mod:`terradyn.plotting._process`; the
        same files).  A :class:`~terradyn.plotting._process.FigureProcess`
        already started is used and left open for its owner to close
        (``terradyn study`` starts one first, so that its imports overlap
        this process's); a study that fails stops it.  Off by default,
        since a spawned process imports the caller's ``__main__`` module.

    Returns
    -------
    StudyResult
    """
    clock = time.perf_counter()
    timings = {}
    family = default_family() if family is None else family
    if not isinstance(family, FootpadFamily):
        raise TypeError(f"family: expected a FootpadFamily, got {type(family).__name__}")
    from terradyn import materials

    main_material = materials.resolve(material)
    other_material = materials.resolve(comparison)
    gammas = np.asarray(intrusion_angles, dtype=float)
    # a fitted law's ensemble gives the main sweep its intervals (presets have none)
    uncertainty = None if main_material.ensemble is None else STUDY_UNCERTAINTY
    spec = SweepSpec(
        family, main_material, intrusion_angles=gammas, max_depth=max_depth, n_depths=n_depths,
        uncertainty=uncertainty,
    )  # fmt: skip
    other_spec = SweepSpec(
        family, other_material, intrusion_angles=gammas, max_depth=max_depth, n_depths=n_depths
    )
    directory = Path(output)
    comparison_dir = directory / "comparison"
    check_folder(spec, directory)  # all checked before anything is written
    check_folder(other_spec, comparison_dir)
    check_replaceable(directory, SUMMARY_NAMES)
    figure_names = FIGURE_NAMES + (ROBUSTNESS_FIGURE_NAMES if robustness else ())
    check_replaceable(directory / "figures", [f"{name}.png" for name in figure_names])

    def stage(name):
        if progress is None:
            return None
        return lambda done, total: progress(name, done, total)

    given = isinstance(figure_process, FigureProcess)
    drawer = figure_process if given else (FigureProcess() if figure_process else None)
    # the laws' figure needs no table: queued now, into a folder of the system's (the study
    # folder must stay as the sweep finds it until the sweep has started it)
    early = _early_folder() if drawer is not None else None
    # the three sweeps of one family share each chunk's geometry (released after the third)
    reuse = contextlib.ExitStack()
    reuse.enter_context(reused_geometry())
    try:
        law_jobs = _law_figure_jobs(main_material, other_material)
        if early is not None:
            drawer.submit(law_jobs, early.name)
        start = time.perf_counter()
        main = sweep(
            spec, output=directory, workers=workers, scheduler=scheduler, progress=stage("sweep")
        )
        sweeps_s = time.perf_counter() - start
        table = main.table
        gammas_list = [float(g) for g in np.round(np.degrees(gammas), 9)]
        figure_dir = directory / "figures"
        # the folder exists now (a sweep refuses a non-empty folder it did not write)
        with output_folder(figure_dir, command="study") as temporary:
            try:
                figures_start = time.perf_counter()
                table_jobs = _figure_jobs(spec, table, k=k)
                if drawer is not None:  # drawn there during the rest of the study
                    queued = table_jobs if early is not None else law_jobs + table_jobs
                    drawer.submit(_slowest_first(queued), temporary)
                jobs = law_jobs + table_jobs
                figures_s = time.perf_counter() - figures_start

                start = time.perf_counter()
                other = sweep(
                    other_spec, output=comparison_dir, workers=workers, scheduler=scheduler,
                    progress=stage("comparison"),
                )  # fmt: skip
                other_table = other.table
                shadowless = _shadowless_sweep(spec)
                reuse.close()
                timings["sweeps_s"] = sweeps_s + time.perf_counter() - start

                figures_start = time.perf_counter()
                comparison_jobs = _comparison_figure_jobs(spec, table, other_table, other_material)
                if drawer is not None:
                    drawer.submit(comparison_jobs, temporary)
                jobs += comparison_jobs
                figures_s += time.perf_counter() - figures_start

                findings, classes, other_classes, robust, best = _analyse(
                    spec, table, other_table, shadowless.table, other_material, gammas=gammas,
                    robustness=robustness, run_optimizer=run_optimizer, workers=workers,
                    stage=stage, timings=timings,
                )  # fmt: skip

                figures_start = time.perf_counter()
                blend_jobs = _robustness_jobs(robust)
                if drawer is None:
                    draw_figures(jobs + blend_jobs, temporary)
                else:  # both processes draw what is left
                    drawer.submit(blend_jobs, temporary)
                    drawer.wait()
                    for name in _LAW_FIGURE_NAMES if early is not None else ():  # drawn early
                        shutil.copyfile(Path(early.name) / f"{name}.png", temporary / f"{name}.png")
                jobs += blend_jobs
                figures_s += time.perf_counter() - figures_start
            except BaseException:  # stop drawing before the folder is cleaned up
                if drawer is not None:
                    drawer.abort()
                raise
        drawn = {name for name, *_ in jobs}
        paths = {name: figure_dir / f"{name}.png" for name in figure_names if name in drawn}
        timings["figures_s"] = figures_s
    except BaseException:  # a study that fails stops its figure jobs (a given process too)
        if drawer is not None:
            drawer.abort()
        raise
    finally:
        reuse.close()
        if drawer is not None and not given:
            drawer.close()
        if early is not None:
            early.cleanup()

    blocks = _blocks(
        spec=spec,
        other_spec=other_spec,
        table=table,
        other_table=other_table,
        findings=findings,
        best=best,
        paths=paths,
        k=k,
        gammas_list=gammas_list,
        main_result=main,
        other_result=other,
        timings=timings,
        clock=clock,
        classes=classes,
        other_classes=other_classes,
        robustness=robust,
    )
    summary_path, html_path = (directory / name for name in SUMMARY_NAMES)
    with output_folder(directory, command="study") as temporary:
        (temporary / summary_path.name).write_text(
            render_markdown(blocks, base=directory), encoding="utf-8"
        )
        (temporary / html_path.name).write_text(
            render_html(blocks, title="terradyn footpad study"), encoding="utf-8"
        )
    timings["total_s"] = time.perf_counter() - clock
    return StudyResult(
        directory,
        directory / "sweep.parquet",
        comparison_dir / "sweep.parquet",
        summary_path,
        html_path,
        paths,
        findings,
        best,
        timings,
    )


def _analyse(spec, table, other_table, shadowless, other_material, *, gammas, robustness,
             run_optimizer, workers, stage, timings):  # fmt: skip
    """What the study reads from its tables: findings (with the shape classes of
    both tables), the robustness run (or None) and the optimum past the grid (or
    None); stage times go into ``timings``."""
    start = time.perf_counter()
    classes = table_classes(table, family=spec.family)
    same_rows = np.array_equal(column(table, "shape"), column(other_table, "shape"))
    other_classes = classes if same_rows else table_classes(other_table, family=spec.family)
    findings = study_findings(
        table,
        shadowless=shadowless,
        comparison=other_table,
        comparison_name=other_material.name,
        classes=classes,
    )
    timings["findings_s"] = time.perf_counter() - start
    robust = None
    if robustness:
        from terradyn.study.robustness import run_robustness

        robust = run_robustness(
            spec.material,
            family=spec.family,
            comparison=other_material,
            intrusion_angles=gammas,
            max_depth=spec.max_depth,
            n_depths=spec.n_depths,
            workers=workers,
            progress=stage("robustness"),
        )
        timings["robustness_s"] = robust.seconds

    best = None
    if run_optimizer:
        start = time.perf_counter()
        best = _optimise(spec, table)
        timings["optimize_s"] = time.perf_counter() - start

    return findings, classes, other_classes, robust, best


def _shadowless_sweep(spec):
    """The study's third sweep: the main law without shadowing at the extreme
    angles (in memory)."""
    gammas = np.asarray(spec.intrusion_angles, dtype=float)
    return sweep(
        SweepSpec(
            spec.family,
            spec.material,
            intrusion_angles=np.unique([gammas.min(), gammas.max()]),
            max_depth=spec.max_depth,
            n_depths=spec.n_depths,
            shadowing=False,
        )
    )


def _optimise(spec, table):
    """The optimisation past the grid: the largest Fz at each angle with a contact
    area at most the grid's median; ``{gamma_deg: OptimizationResult}``.  The
    grid's objective is read from the sweep table (same kernel, same numbers)."""
    budget = float(np.median(column(table, "area_m2")))
    best = {}
    for gamma, gamma_deg in zip(spec.intrusion_angles, spec.intrusion_angles_deg, strict=True):
        grid = grid_objective(table, intrusion_angles=(float(gamma),), size=spec.family.size)
        best[gamma_deg] = optimize(
            spec.family,
            spec.material,
            intrusion_angles=(float(gamma),),
            metric="force",
            area_budget=budget,
            max_depth=spec.max_depth,
            n_depths=spec.n_depths,
            seed=0,
            max_iterations=60,
            grid=grid,
        )
    return best


def _force_curves(spec, samples, labels, intrusion_angle):
    """Force-depth curves of the sample shapes: ``{label: (depths, fx, fz)}``, and
    ``{label: ForceBands}`` when the sweep draws from the ensemble (else {})."""
    from terradyn.geometry.elements import Elements
    from terradyn.translation import force_vs_depth

    curves = {}
    bands = {}
    depths = spec.depths
    for index, label in zip(samples, labels, strict=True):
        batch = spec.family.elements([index])
        body = Elements(
            batch.centres[0],
            batch.normals[0],
            batch.areas[0],
            corners=batch.corners[0],
            width=batch.width,
        )
        history = force_vs_depth(body, spec.material, intrusion_angle=intrusion_angle,
                                 depths=depths, uncertainty=spec.uncertainty)  # fmt: skip
        curves[label] = (depths, history.force[:, 0], history.force[:, 1])
        if history.bands is not None:
            bands[label] = history.bands
    return curves, bands


def _slowest_first(jobs):
    """``jobs`` in :data:`DRAWING_ORDER` (two processes drawing from one queue
    finish together when the slow figures start first)."""
    return sorted(jobs, key=lambda job: DRAWING_ORDER.index(job[0]))


def _early_folder():
    """A temporary folder of the system's for the figures drawn before the
    study's folder may hold them, or None where none can be made (they are
    then queued with the others)."""
    try:
        return tempfile.TemporaryDirectory(prefix="terradyn-study-")
    except OSError:
        return None


def _law_figure_jobs(main_material, other_material):
    """The figure of the two laws (``laws``), which needs no table, as a job
    list; the laws are evaluated here (this process has their compiled code;
    the figure process then loads none)."""
    laws, options = [main_material, other_material], {"mode": "shape", "resolution": 61}
    values = law_grids(laws, **options)
    jobs = [("laws", "plot_laws", (laws,), {"difference": True, "values": values, **options})]
    assert tuple(name for name, *_ in jobs) == _LAW_FIGURE_NAMES
    return jobs


def _figure_jobs(spec, table, *, k):
    """The study's figures of the main table (all but ``laws`` and
    ``materials``) as jobs of :mod:`terradyn.plotting._process` (name,
    plotting function, arguments), in :data:`FIGURE_NAMES` order.  The
    figures take plain arrays: plotting sits below the study and knows no
    table."""
    family = spec.family
    gammas_list = [float(g) for g in np.round(spec.intrusion_angles_deg, 9)]
    samples = _sample_shapes(table, family)
    sample_classes = shape_classes(family, family.control_depths(samples))
    labels = [f"shape {i} ({c})" for i, c in zip(samples, sample_classes, strict=True)]
    curve_gamma = np.radians(CURVE_GAMMA_DEG)
    curves, bands = _force_curves(spec, samples, labels, curve_gamma)
    names = ["shape", "area_m2", "fz_N", "stress_Pa"]
    names += [n for n in ("fz_N_p05", "fz_N_p95") if n in table.column_names]  # intervals
    columns = {name: column(table, name) for name in names}
    rows = {gamma_deg: _rows(table, gamma_deg) for gamma_deg in gammas_list}
    fronts = {
        gamma_deg: pareto_front(table, intrusion_angle=np.radians(gamma_deg), force="fz_N")
        for gamma_deg in gammas_list
    }
    jobs = [
        ("sample_shapes", "plot_shapes", (family, samples), {"labels": labels}),
        (
            "intrusion",
            "plot_intrusion",
            (family, samples[-1]),
            {"intrusion_angle": curve_gamma, "max_depth": spec.max_depth},
        ),
        (
            "force_depth",
            "plot_force_depth",
            (curves,),
            {"intrusion_angle": curve_gamma, "bands": bands},
        ),
        (
            "force_vs_area",
            "plot_force_vs_area",
            (columns, family),
            {"rows": rows, "fronts": fronts, "k": k},
        ),
        ("stress_vs_area", "plot_stress_vs_area", (columns,), {"rows": rows, "k": k}),
        ("gallery", "plot_gallery", (columns, family), {"rows": rows, "k": k}),
    ]
    assert tuple(name for name, *_ in jobs) == FIGURE_NAMES[len(_LAW_FIGURE_NAMES) : -1]
    return jobs


def _comparison_figure_jobs(spec, table, other_table, other_material):
    """The figure of both tables (``materials``: Fz of every shape under the two
    laws), as a job list."""
    gammas_list = [float(g) for g in np.round(spec.intrusion_angles_deg, 9)]
    fz, other_fz = column(table, "fz_N"), column(other_table, "fz_N")
    pairs = {
        gamma_deg: (fz[_rows(table, gamma_deg)], other_fz[_rows(other_table, gamma_deg)])
        for gamma_deg in gammas_list
    }
    names = (spec.material.name, other_material.name)
    return [("materials", "plot_material_comparison", (pairs,), {"names": names})]


def _robustness_jobs(robust):
    """The figure of the winner along the law blend (``robustness=True``)."""
    if robust is None or not robust.blends:
        return []
    panels = {b.gamma_deg: _blend_panel(b, robust.blend_forces[b.gamma_deg]) for b in robust.blends}
    return [("winner_blend", "plot_winner_blend", (panels,), {})]


def _blend_panel(blend, forces, samples=201):
    """Plain arrays of one blend for the figure (plotting knows no result types)."""
    t = np.linspace(0.0, 1.0, samples)
    piece = np.searchsorted(blend.starts, t, side="right") - 1
    return {
        "ratio": blend.ratio_at(t),
        "force": _envelope(blend, forces, t, piece),
        "classes": [blend.classes[p] for p in piece],
        "changes": blend.class_change_ratios,
        "names": blend.names,
        "ratios": blend.ratios,
    }


def _envelope(blend, forces, t, piece):
    """The winner's normalised Fz at each ``t`` (``forces``: fz_a, fz_b, shapes)."""
    fz_a, fz_b, shapes = forces
    rows = np.searchsorted(shapes, np.asarray(blend.winners)[piece])
    return (1 - t) * fz_a[rows] + t * fz_b[rows]


def _blocks(
    *,
    spec,
    other_spec,
    table,
    other_table,
    findings,
    best,
    paths,
    k,
    gammas_list,
    main_result,
    other_result,
    timings,
    clock,
    classes=None,
    other_classes=None,
    robustness=None,
):
    family = spec.family
    blocks = [Block("heading", "terradyn footpad design study", 1)]
    blocks.append(
        Block(
            "text",
            (
                "Reduced-order RFT sweep of 2D footpad profiles in the manner of the powder RFT "
                "study "
                "(Kerimoglu, Marteau, Soto, Goldman; arXiv 2412.05801). Everything below is "
                "computed "
                "from the tables in this folder."
            ),
        )
    )
    blocks.append(Block("heading", "Setup", 2))
    blocks.append(Block("text", f"Main law: {describe_material(spec.material)}."))
    blocks.append(Block("text", f"Comparison law: {describe_material(other_spec.material)}."))
    blocks.append(
        Block(
            "text",
            (
                f"Family: {family.size} shapes; grid {family.length * 100:g} cm long and "
                f"{family.depth * 100:g} cm deep; free control columns at x = "
                f"{', '.join(f'{x * 100:g}' for x in family.columns)} cm, each at one of the "
                "depths "
                f"{', '.join(f'{d * 100:g}' for d in family.levels)} cm; ends pinned to the top "
                "edge; "
                f"bottom curve by PCHIP; {family.n_elements} + {family.top_elements} elements per "
                f"shape; out-of-plane width {family.width * 100:g} cm (forces are per footpad of "
                f"that width)."
            ),
        )
    )
    blocks.append(
        Block(
            "text",
            (
                f"Intrusion: beta = 0 held, from first contact to {spec.max_depth * 100:g} cm "
                f"({spec.n_depths} depth samples), gamma = "
                f"{', '.join(f'{g:g}' for g in gammas_list)} "
                f"deg, shadowing {'on' if spec.shadowing else 'off'}. Contact area: bottom-curve "
                f"surface below the free surface at the final depth; stress = Fz / area."
            ),
        )
    )
    blocks.append(
        Block(
            "text",
            (
                f"Sweep chunks: {main_result.chunks_total} ({main_result.chunks_skipped} reused "
                "from an "
                f"earlier run); comparison {other_result.chunks_total} "
                f"({other_result.chunks_skipped} reused). Shape classes from the geometry of each "
                f"bottom curve ({ClassRule().describe()}). Ties: {TieRule().describe()}."
            ),
        )
    )
    blocks.append(Block("heading", "Findings of the study, checked against our table", 2))
    if dict(spec.material.provenance).get("synthetic", False):
        blocks.append(
            Block(
                "text",
                "The main law is synthetic: its coefficients were invented to mimic the study's "
                "qualitative findings about the material, so agreement on the material finding "
                "is by construction; the shape findings are a consistency check of the model, "
                "not an independent confirmation.",
            )
        )
    blocks.append(findings_block(findings, robustness=robustness))
    if robustness is not None:
        blocks += robustness_blocks(robustness)
        blocks += sensitivity_blocks(robustness.blends, figure=paths.get("winner_blend"))
    blocks.append(Block("heading", f"Extremes per angle ({spec.material.name})", 2))
    blocks += angle_blocks(table, intrusion_angles=spec.intrusion_angles, k=k, classes=classes)
    blocks.append(Block("heading", f"Extremes per angle ({other_spec.material.name})", 2))
    blocks += angle_blocks(
        other_table,
        intrusion_angles=spec.intrusion_angles,
        k=1,
        title_suffix=f" ({other_spec.material.name})",
        classes=other_classes,
    )
    parts = []
    for g in gammas_list:
        a = column(table, "fz_N")[_rows(table, g)]
        b = column(other_table, "fz_N")[_rows(other_table, g)]
        parts.append(f"{g:g} deg: {rank_correlation(a, b):+.2f}")
    blocks.append(
        Block(
            "text",
            (
                f"Rank correlation (Spearman) of Fz over all shapes between {spec.material.name} "
                "and "
                f"{other_spec.material.name}: " + "; ".join(parts) + "."
            ),
        )
    )
    if best:
        blocks.append(Block("heading", "Optimisation past the grid", 2))
        budget = next(iter(best.values())).area_budget
        blocks.append(
            Block(
                "text",
                f"Differential evolution (seed 0, vectorised, seeded with the best grid shape) "
                f"over continuous control depths in [{min(family.levels) * 100:g}, "
                f"{max(family.levels) * 100:g}] cm, maximising Fz at {spec.max_depth * 100:g} cm "
                f"at each gamma with contact area <= {budget * 1e4:.4g} cm² (the median "
                f"contact area of the grid).",
            )
        )
        rows = []
        for gamma_deg, result in best.items():
            gain = result.improvement if abs(result.improvement) > 1e-9 else 0.0
            rows.append(
                [
                    f"{gamma_deg:g}",
                    ", ".join(f"{d * 100:.3f}" for d in result.control_depths),
                    f"{result.value:.5g}",
                    f"{result.area * 1e4:.4g}",
                    f"{result.grid_index}",
                    f"{result.grid_value:.5g}",
                    f"{gain * 100:+.2f}%",
                    "yes" if result.beats_grid else "no",
                    f"{result.evaluations}",
                ]
            )
        header = [
            "gamma [deg]",
            "best depths [cm]",
            "Fz [N]",
            "area [cm²]",
            "best grid shape",
            "grid Fz [N]",
            "gain",
            "beats the grid",
            "evaluations",
        ]
        blocks.append(Block("table", (header, rows)))
    blocks.append(Block("heading", "Figures", 2))
    captions = {
        "laws": (
            f"The two laws, alpha_z and alpha_x over beta and gamma, each divided by its own "
            f"alpha_z(0, 90 deg) ({spec.material.name}: "
            f"{spec.material.alpha(0.0, np.pi / 2)[1] / 1e6:.3g} N/cm³, "
            f"{other_spec.material.name}: {other_spec.material.alpha(0.0, np.pi / 2)[1] / 1e6:.3g}"
            " N/cm³), and their difference (the powder study's Figs. 3-4)"
        ),
        "sample_shapes": "Sample shapes with their control points (one panel each)",
        "intrusion": f"One intrusion drawn (gamma = {CURVE_GAMMA_DEG:g} deg, as in the study)",
        "force_depth": f"Force against depth of the three sample shapes at {CURVE_GAMMA_DEG:g} deg",
        "force_vs_area": "Fz at the final depth against contact area, extremes marked and drawn",
        "stress_vs_area": "Stress against contact area",
        "gallery": "Best and worst shapes by force and by stress",
        "materials": "Fz of every shape under the two laws",
        "winner_blend": "Winning shape class along the blend of two laws",
    }
    for name, path in paths.items():
        if name == "winner_blend":  # shown with the sensitivity table
            continue
        blocks.append(Block("figure", (captions.get(name, name), path)))
    blocks.append(Block("heading", "Run time", 2))
    elapsed = time.perf_counter() - clock
    blocks.append(
        Block(
            "text",
            (
                f"Sweeps {timings.get('sweeps_s', 0):.1f} s, optimisation "
                f"{timings.get('optimize_s', 0):.1f} s, figures {timings.get('figures_s', 0):.1f} "
                "s; "
                f"{elapsed:.1f} s up to writing this page."
            ),
        )
    )
    return blocks
