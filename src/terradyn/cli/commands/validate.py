"""``terradyn validate``: a measured force-depth curve against the RFT prediction."""

from __future__ import annotations

import csv
import io
import math

from terradyn import geometry, materials
from terradyn.cli.commands._shape_options import add_shape_options, user_shape, width
from terradyn.cli.errors import CommandError
from terradyn.cli.lawarg import material_input, report_folder
from terradyn.cli.options import DefaultsHelpFormatter
from terradyn.conventions import CM
from terradyn.experiments.curves import read_force_curve
from terradyn.fitting.validation import validate_forces
from terradyn.io.outputs import check_outputs, check_replaceable
from terradyn.io.shapes import read_points

#: the files of ``-o DIR``: the prediction table and the figure
REPORT_FILES = ("prediction.csv", "validation.png")


def register(subparsers):
    parser = subparsers.add_parser(
        "validate",
        help="compare a measured force-depth curve with the RFT prediction",
        description="Read a measured curve (CSV depth_cm,fx_N,fz_N; depth of the body's lowest "
        "point, Fx along the horizontal direction of travel), predict it with "
        "terradyn.force_vs_depth for the given body, law and gamma, and report RMSE, "
        "normalised error (RMSE / max |measured|) and R^2 for Fx and Fz. With -o, write the "
        "figure (measured solid, predicted dashed) and the predicted curve.",
        formatter_class=DefaultsHelpFormatter,
    )
    parser.add_argument("measured", metavar="CSV", help="measured force-depth curve")
    parser.add_argument("--material", required=True, help="preset name or material JSON")
    parser.add_argument("--intrusion-angle-deg", type=float, required=True, help="intrusion angle")
    shape = parser.add_mutually_exclusive_group(required=True)
    shape.add_argument("--shape-csv", help="body points, header x_cm,z_cm (or x_m,z_m)")
    shape.add_argument("--plate-length-cm", type=float, help="a flat plate of this length")
    add_shape_options(parser)
    parser.add_argument(
        "--attack-angle-deg",
        type=float,
        default=0.0,
        help="attack angle: the body is turned counter-clockwise by beta [deg] (as in force)",
    )
    parser.add_argument("--no-shadowing", action="store_true", help="turn shadowing off")
    parser.add_argument("-o", "--output", metavar="DIR", help="folder for figure and CSV")
    parser.set_defaults(handler=run)


def _body(args):
    if not math.isfinite(args.attack_angle_deg):
        raise CommandError(
            f"--attack-angle-deg: expected a finite number, got {args.attack_angle_deg}"
        )
    beta = math.radians(args.attack_angle_deg)
    if args.plate_length_cm is not None:
        length = args.plate_length_cm * CM
        return geometry.plate(length=length, width=width(args), attack_angle=beta)
    return user_shape(read_points(args.shape_csv), args).transformed(angle=beta)


def _prediction_csv(result):
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(
        ["depth_cm", "fx_measured_N", "fz_measured_N", "fx_predicted_N", "fz_predicted_N"]
    )
    for depth, measured, predicted in zip(
        result.depth, result.measured, result.predicted, strict=True
    ):
        writer.writerow([f"{depth / CM:.6g}", *(f"{v:.6g}" for v in (*measured, *predicted))])
    return buffer.getvalue()


def run(args):
    if not math.isfinite(args.intrusion_angle_deg) or not -90 <= args.intrusion_angle_deg <= 90:
        raise ValueError(
            f"--intrusion-angle-deg: expected an angle in [-90, 90], got {args.intrusion_angle_deg}"
        )
    check_outputs(
        {"-o/--output": args.output},
        {
            "CSV": args.measured,
            "--material": material_input(args.material),
            "--shape-csv": args.shape_csv,
        },
    )
    if args.output:  # refused before anything is computed
        check_replaceable(args.output, REPORT_FILES, option="-o/--output")
    law = materials.resolve(args.material, argument="--material")
    body = _body(args)
    depth, force = read_force_curve(args.measured)
    result = validate_forces(
        body,
        law,
        depth=depth,
        force=force,
        intrusion_angle=math.radians(args.intrusion_angle_deg),
        shadowing=not args.no_shadowing,
    )
    if args.output:
        from terradyn.plotting import fitting as figures
        from terradyn.plotting._backend import save

        table, figure = REPORT_FILES
        with report_folder(args.output, command="validate", option="-o/--output") as folder:
            (folder / table).write_text(_prediction_csv(result), encoding="utf-8")
            title = f"{args.measured} vs {law.name}, gamma = {args.intrusion_angle_deg:g} deg"
            save(figures.plot_validation(result, title=title).figure, folder / figure)
    for name in ("fx", "fz"):
        print(
            f"{name}: RMSE = {result.rmse[name]:.4g} N, normalised error = "
            f"{result.normalised_error[name]:.4g}, R^2 = {result.r_squared[name]:.4f}"
        )
    if args.output:
        print(f"wrote {args.output}")
