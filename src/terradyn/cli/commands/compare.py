"""``terradyn compare``: two stress laws side by side."""

from __future__ import annotations

import csv
import io

from terradyn import materials
from terradyn.cli.lawarg import material_input, report_folder
from terradyn.cli.options import DefaultsHelpFormatter
from terradyn.fitting.compare import horizontal_vertical_ratio, scaled_coefficients
from terradyn.io.outputs import check_outputs, check_replaceable

#: the files of ``-o DIR``: the table, the law maps, the law shapes, the coefficients
REPORT_FILES = ("scaled_coefficients.csv", "law_maps.png", "law_shapes.png", "coefficients.png")


def register(subparsers):
    parser = subparsers.add_parser(
        "compare",
        help="compare two stress laws (ratios, scaled coefficients, heatmaps)",
        description="Print each law's horizontal-to-vertical ratio alpha_x(90 deg, 0) / "
        "alpha_z(0, 90 deg) and its Fourier coefficients scaled by alpha_z(0, 90 deg); with -o "
        "write heatmaps of both laws and their difference, a scaled-coefficient bar chart "
        "and a CSV.",
        formatter_class=DefaultsHelpFormatter,
    )
    parser.add_argument("first", metavar="MATERIAL", help="preset name or material JSON")
    parser.add_argument("second", metavar="MATERIAL", help="preset name or material JSON")
    parser.add_argument("-o", "--output", metavar="DIR", help="folder for figures and CSV")
    parser.set_defaults(handler=run)


def _table(first, second):
    a, b = scaled_coefficients(first), scaled_coefficients(second)
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["term", f"{first.name}_scaled", f"{second.name}_scaled"])
    for term in a:
        writer.writerow([term, f"{a[term]:.6g}", f"{b[term]:.6g}"])
    writer.writerow(
        [
            "horizontal_vertical_ratio",
            f"{horizontal_vertical_ratio(first):.6g}",
            f"{horizontal_vertical_ratio(second):.6g}",
        ]
    )
    return buffer.getvalue()


def run(args):
    check_outputs(
        {"-o/--output": args.output},
        {
            "first MATERIAL": material_input(args.first),
            "second MATERIAL": material_input(args.second),
        },
    )
    if args.output:  # refused before any figure is drawn
        check_replaceable(args.output, REPORT_FILES, option="-o/--output")
    first = materials.resolve(args.first, argument="first MATERIAL")
    second = materials.resolve(args.second, argument="second MATERIAL")
    text = _table(first, second)
    if args.output:
        from terradyn.plotting import fitting as figures
        from terradyn.plotting._backend import save

        table, maps, shapes, coefficients = REPORT_FILES
        with report_folder(args.output, command="compare", option="-o/--output") as folder:
            (folder / table).write_text(text, encoding="utf-8")
            save(figures.plot_law_comparison(first, second).figure, folder / maps)
            save(figures.plot_law_comparison(first, second, mode="shape").figure, folder / shapes)
            save(figures.plot_scaled_coefficients([first, second]).figure, folder / coefficients)
    for material in (first, second):
        print(
            f"{material.name}: alpha_x(90,0)/alpha_z(0,90) = "
            f"{horizontal_vertical_ratio(material):.4f}"
        )
    print(text.rstrip())
    if args.output:
        print(f"wrote {args.output}")
