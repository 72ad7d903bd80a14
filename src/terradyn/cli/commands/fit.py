"""``terradyn fit``: plate experiments to a fitted Fourier law (Material JSON)."""

from __future__ import annotations

import json
import sys
import warnings
from pathlib import Path

import numpy as np

from terradyn import experiments, fitting, materials
from terradyn.cli.lawarg import report_folder
from terradyn.cli.options import DefaultsHelpFormatter
from terradyn.conventions import CM, N_PER_CM3
from terradyn.fitting.processing import (
    DEFAULT_DEPTH_WINDOW,
    DEFAULT_MIN_DEPTH_SPAN,
    DEFAULT_STEADY_FRACTION,
    INTERCEPTS,
)
from terradyn.io.outputs import check_outputs, check_replaceable

#: the files of ``--report DIR``, in the order written
REPORT_FILES = (
    "alpha_table.csv",
    "fit_summary.txt",
    "trials.csv",
    "provenance.json",
    "raw_forces.png",
    "stress_vs_depth.png",
    "alpha_maps.png",
    "residuals.png",
    "coefficients.png",
)


def register(subparsers):
    parser = subparsers.add_parser(
        "fit",
        help="fit a stress law to plate-intrusion experiments",
        description="Read a plate-experiment folder (manifest.csv + trial CSVs, see "
        "docs/experiments.md), compute the alpha table (rod-only runs subtracted, divided by the "
        "plate area, straight lines of stress against depth) and fit a Fourier law by least "
        "squares with standard errors and bootstrap intervals. Writes the law as Material JSON "
        "(usable by 'terradyn force --material').",
        formatter_class=DefaultsHelpFormatter,
    )
    parser.add_argument("data", metavar="DATA", help="dataset folder")
    parser.add_argument("-o", "--output", required=True, help="material JSON to write")
    parser.add_argument("--report", metavar="DIR", help="folder for the alpha table and figures")
    parser.add_argument(
        "--terms", default="full", help="'full' (18 terms), 'li2013' (9) or names 'A[0,0],B[0,1]'"
    )
    parser.add_argument("--name", default="fitted-law", help="name of the fitted material")
    parser.add_argument(
        "--depth-min-cm",
        type=float,
        default=DEFAULT_DEPTH_WINDOW[0] / CM,
        help="shallowest centre depth",
    )
    parser.add_argument(
        "--depth-max-cm",
        type=float,
        default=DEFAULT_DEPTH_WINDOW[1] / CM,
        help="deepest centre depth",
    )
    parser.add_argument(
        "--min-depth-span-cm",
        type=float,
        default=DEFAULT_MIN_DEPTH_SPAN / CM,
        help="least depth a trial's samples in its window must cover; shorter windows are "
        "refused and listed in the report",
    )
    parser.add_argument(
        "--steady-fraction",
        type=float,
        default=DEFAULT_STEADY_FRACTION,
        help="steady part of horizontal drags",
    )
    parser.add_argument("--bootstrap", type=int, default=1000, help="bootstrap resamples")
    parser.add_argument(
        "--bootstrap-method",
        choices=fitting.BOOTSTRAP_METHODS,
        default="auto",
        help="resample whole trials within cells, or the residuals of the Fourier fit; auto: "
        "residuals when a cell has one trial",
    )
    parser.add_argument(
        "--cohesive-offset",
        choices=fitting.COHESIVE_OFFSET_RULES,
        default="auto",
        help="what enters the saved law: auto = the estimate only when its interval excludes 0, "
        "fit = the estimate whenever positive, zero = 0 (the estimate is reported in every case)",
    )
    parser.add_argument(
        "--intercept",
        choices=INTERCEPTS,
        default="fit",
        help="lines of stress against depth with an intercept, or through the origin (zero: "
        "stress = slope * depth; no cohesive offset is estimated)",
    )
    parser.add_argument(
        "--no-rod",
        action="store_true",
        help="the data have no rod-only runs: do not subtract any (recorded in the provenance)",
    )
    parser.add_argument("--seed", type=int, default=0, help="bootstrap seed")
    parser.add_argument(
        "--nan", choices=experiments.NAN_POLICIES, default="drop", help="rows with missing values"
    )
    parser.set_defaults(handler=run)


def _terms(text):
    if text in ("full", "li2013"):
        return text
    # split on commas outside brackets: 'A[0,0],B[0,1]'
    names, depth, current = [], 0, ""
    for char in text:
        depth += {"[": 1, "]": -1}.get(char, 0)
        if char == "," and depth == 0:
            names.append(current)
            current = ""
        else:
            current += char
    names.append(current)
    names = [name.strip() for name in names]
    if not all(names):
        raise ValueError(f"--terms: empty item in {text!r}; expected names such as A[0,0],B[0,1]")
    _check_terms_size(names)
    return names


def _check_terms_size(names):
    """The harmonic table of the terms against the memory budget."""
    from terradyn.laws.fourier_terms import check_table_size, parse_term

    try:
        parsed = [parse_term(name) for name in names]
    except ValueError as error:
        raise ValueError(f"--terms: {error}") from None
    check_table_size(parsed, name="--terms")


def _number(value, spec, width=0):
    return f"{value:{width}{spec}}" if np.isfinite(value) else f"{'n/a':>{width}s}"


def _summary(fit):
    bootstrap = {
        "trials": "bootstrap over trials (whole trials resampled within cells)",
        "residuals": "residual bootstrap (residuals of the Fourier fit resampled over cells)",
        "none": "no bootstrap",
    }[fit.bootstrap_method]
    low_c, high_c = fit.cohesive_offset_interval
    lines = [
        f"cells: {len(fit.table)}, trials: {int(fit.table.trial_count.sum())}, "
        f"terms: {len(fit.terms)}",
        *fit.table.accounting(),
        f"R^2 = {_number(fit.r_squared, '.5f')} (x {_number(fit.r_squared_x, '.5f')}, "
        f"z {_number(fit.r_squared_z, '.5f')}); RMSE = {fit.rmse / N_PER_CM3:.5f} N/cm^3",
        f"intervals: {bootstrap}",
        f"cohesive offset = {_number(fit.cohesive_offset, '.4g')} Pa "
        f"(std err {_number(fit.cohesive_offset_error, '.4g')} Pa, CI {_number(low_c, '.4g')} "
        f"to {_number(high_c, '.4g')} Pa; extra depth c / alpha_z(0, 90 deg)); "
        f"in the material: {fit.material.cohesive_offset:.4g} Pa",
        f"cohesive offset decision: {fit.cohesive_offset_reason}",
        *(f"note: {note}" for note in fit.notes),
        f"{'term':9s} {'N/cm^3':>10s} {'std err':>10s} {'CI low':>10s} {'CI high':>10s}",
    ]
    for term in fit.terms:
        low, high = fit.confidence_intervals[term]
        lines.append(
            f"{term:9s} {_number(fit.coefficients[term] / N_PER_CM3, '.5f', 10)} "
            f"{_number(fit.standard_errors[term] / N_PER_CM3, '.5f', 10)} "
            f"{_number(low / N_PER_CM3, '.5f', 10)} {_number(high / N_PER_CM3, '.5f', 10)}"
        )
    return "\n".join(lines)


def _ledger_csv(table):
    import csv
    import io

    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["trial_id", "kind", "status", "reason"])
    for entry in table.ledger:
        writer.writerow([entry.trial_id, entry.kind, entry.status, entry.reason])
    return buffer.getvalue()


def _write_report(folder, data, table, fit, settings):
    from terradyn.plotting import fitting as figures
    from terradyn.plotting._backend import save

    table_file, summary, trials, provenance, raw, stress, maps, residuals, coefficients = (
        REPORT_FILES
    )
    table.save(folder / table_file)
    (folder / summary).write_text(_summary(fit) + "\n", encoding="utf-8")
    (folder / trials).write_text(_ledger_csv(table), encoding="utf-8")
    (folder / provenance).write_text(
        json.dumps(dict(fit.material.provenance), indent=2) + "\n", encoding="utf-8"
    )
    plates = [t for t in data.plates() if not t.is_drag] or list(data.plates())
    # the trial shown: the first plate trial at the cell closest to beta = 0, gamma = 90 deg;
    # the stress figure shows up to four attack angles at its intrusion angle
    shown = min(plates, key=lambda t: (abs(t.attack_angle), abs(t.intrusion_angle - np.pi / 2)))
    save(figures.plot_trial_forces(data, shown.trial_id).figure, folder / raw)
    save(
        figures.plot_stress_lines(
            data,
            table,
            intrusion_angle=shown.intrusion_angle,
            **settings,
        ).figure,
        folder / stress,
    )
    save(figures.plot_alpha_maps(table, fit.material).figure, folder / maps)
    save(figures.plot_residuals(fit).figure, folder / residuals)
    save(figures.plot_coefficients(fit).figure, folder / coefficients)


def run(args):
    terms = _terms(args.terms)  # checked before the data are read
    output = Path(args.output)
    if output.is_dir():
        raise ValueError(f"-o/--output: {output} is a folder; expected a .json file path")
    if args.report and Path(args.report).is_dir():  # refused before the data are read
        check_replaceable(args.report, REPORT_FILES, option="--report/-o")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", experiments.DroppedRowsWarning)
        data = experiments.read(args.data, nan=args.nan, require_rods=not args.no_rod)
    for warning in caught:
        print(f"terradyn: warning: {warning.message}", file=sys.stderr)
    folder = Path(args.data)
    dataset_files = [folder, folder / experiments.MANIFEST_NAME]
    dataset_files += [folder / trial.file for trial in data.trials if trial.file]
    check_outputs({"-o/--output": output, "--report": args.report}, {"DATA": dataset_files})
    # the same settings for the fit and for the report's stress figure
    settings = {
        "depth_window": (args.depth_min_cm * CM, args.depth_max_cm * CM),
        "steady_fraction": args.steady_fraction,
        "subtract_rod": not args.no_rod,
    }
    table = fitting.alpha_table(
        data, **settings, min_depth_span=args.min_depth_span_cm * CM, intercept=args.intercept
    )
    fit = fitting.fit_law(
        table,
        terms,
        bootstrap=args.bootstrap,
        seed=args.seed,
        name=args.name,
        cohesive_offset=args.cohesive_offset,
        bootstrap_method=args.bootstrap_method,
    )
    if args.report:
        with report_folder(args.report, command="fit") as folder:
            _write_report(folder, data, table, fit, settings)
            materials.save(fit.material, output)
    else:
        materials.save(fit.material, output)
    print(_summary(fit))
    print(f"wrote {output}" + (f" and report {args.report}" if args.report else ""))
