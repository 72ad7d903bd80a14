"""``terradyn step``: one gait cycle of a C leg or a flat foot; force, moment
about the hip and power over the phase (docs/legs.md)."""

from __future__ import annotations

import argparse
import csv
import io
import math
import sys
import warnings
from pathlib import Path

from terradyn.cli.errors import CommandError, cli_message
from terradyn.cli.lawarg import material_input
from terradyn.cli.options import count_type, figure_path
from terradyn.conventions import CM

LEGS = ("c", "flat")


def register(subparsers):
    parser = subparsers.add_parser(
        "step",
        help="one gait cycle of a C leg or a flat foot: force over the phase",
        description="Turn a C-shaped (RHex-style) leg once about its hip, or move a flat foot "
        "down, back, up and forward once, through the medium; write force, moment about the "
        "hip and power at every phase as CSV, print the mean force and the work per cycle.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    parser.add_argument(
        "--leg", choices=LEGS, default="c",
        help="c: a circular arc turning about the hip at one end; flat: a horizontal plate "
        "stepping down, pushing back and swinging forward",
    )  # fmt: skip
    parser.add_argument(
        "--material",
        default="li2013-generic",
        help="preset (terradyn materials lists them) or material JSON file",
    )
    parser.add_argument("--width-cm", type=float, default=1.0, help="leg or foot width (along y)")
    parser.add_argument("--radius-cm", type=float, default=2.0, help="c: arc radius")
    parser.add_argument(
        "--arc-angle-deg", type=float, default=180.0,
        help="c: central angle of the arc (180: half circle, leg length 2 radius); negative: "
        "the arc bulges backward at mid-stance",
    )  # fmt: skip
    parser.add_argument(
        "--hip-height-cm", type=float, default=None,
        help="height of the hip above the surface (default: c 2.5 cm, flat 10 cm)",
    )  # fmt: skip
    parser.add_argument("--length-cm", type=float, default=3.0, help="flat: foot length (x)")
    parser.add_argument("--depth-cm", type=float, default=2.0, help="flat: depth of the push")
    parser.add_argument("--stroke-cm", type=float, default=5.0, help="flat: length of the push")
    parser.add_argument(
        "--clearance-cm", type=float, default=1.0,
        help="flat: height of the swing above the surface",
    )  # fmt: skip
    parser.add_argument("--frequency-hz", type=float, default=1.0, help="cycles per second (> 0)")
    parser.add_argument(
        "--hip-speed-cm-per-s", type=float, default=0.0,
        help="forward speed of the hip along +x (0: a leg turning or stepping in place)",
    )  # fmt: skip
    parser.add_argument(
        "--phases", type=count_type("--phases", minimum=4), default=360,
        help="evenly spaced phases over the cycle",
    )  # fmt: skip
    parser.add_argument(
        "--elements", type=count_type("--elements"), default=None,
        help="elements along the leg (default: c 30, flat 20)",
    )  # fmt: skip
    parser.add_argument(
        "--dimension", type=int, choices=(2, 3), default=2,
        help="2: the leg in the x-z plane (2D RFT, as Li et al. 2013); 3: its extrusion along "
        "y (3D core: the material's 3D law, or its 2D law through the Treers projection)",
    )  # fmt: skip
    parser.add_argument(
        "--shadowing", action="store_true",
        help="c: screen elements behind other parts of the leg (off by default, as Li et al. "
        "2013; see docs/legs.md)",
    )  # fmt: skip
    parser.add_argument(
        "--inertia", action="store_true",
        help="--dimension 3: add the dynamic-RFT inertial stress (needs the material's density "
        "and inertia coefficient)",
    )  # fmt: skip
    parser.add_argument("-o", "--output", required=True, help="output CSV file, one row per phase")
    parser.add_argument(
        "--figure", type=figure_path, default=None,
        help="also write a figure of force, moment and power here (png, pdf, svg)",
    )  # fmt: skip
    parser.set_defaults(handler=run)


def _positive(value, option):
    if not value > 0:
        raise CommandError(f"{option}: expected a positive value, got {value:g}")
    return value


def _check(args):
    """Every value checked before anything is imported or read (also the sizes of the
    other leg: a bad value is never ignored); returns the hip height [m]."""
    for option, value in (("--width-cm", args.width_cm), ("--radius-cm", args.radius_cm),
                          ("--length-cm", args.length_cm), ("--depth-cm", args.depth_cm),
                          ("--stroke-cm", args.stroke_cm), ("--clearance-cm", args.clearance_cm),
                          ("--frequency-hz", args.frequency_hz)):  # fmt: skip
        _positive(value, option)
    arc = args.arc_angle_deg
    if not 0 < abs(arc) < 360:
        raise CommandError(f"--arc-angle-deg: expected 0 < |angle| < 360 (a C leg), got {arc:g}")
    if args.inertia and args.dimension != 3:
        raise CommandError("--inertia: the 2D core has no inertial term; add --dimension 3")
    if args.leg == "flat":
        return 10 * CM if args.hip_height_cm is None else args.hip_height_cm * CM
    hip_height = 2.5 * CM if args.hip_height_cm is None else args.hip_height_cm * CM
    length = 2 * args.radius_cm * CM * math.sin(math.radians(abs(arc)) / 2)
    if length <= hip_height:
        raise CommandError(
            f"--hip-height-cm: the hip at {hip_height / CM:g} cm is higher than the leg is "
            f"long ({length / CM:.4g} cm): the leg never reaches the surface"
        )
    return hip_height


def _cycle(args, material, hip_height):
    from terradyn.dynamics import gait

    width = args.width_cm * CM
    frequency = args.frequency_hz
    hip_speed = args.hip_speed_cm_per_s * CM
    if args.leg == "c":
        radius, arc = args.radius_cm * CM, args.arc_angle_deg
        leg = gait.c_leg(
            radius=radius, width=width, arc_angle=math.radians(arc),
            n_elements=args.elements or 30, dimension=args.dimension,
        )  # fmt: skip
        cycle = gait.c_leg_cycle(
            leg, material, hip_height=hip_height, angular_speed=2 * math.pi * frequency,
            hip_speed=hip_speed, phases=args.phases, shadowing=args.shadowing,
            inertia=args.inertia,
        )  # fmt: skip
        what = (f"C leg r = {radius / CM:g} cm, arc {arc:g} deg, hip {hip_height / CM:g} cm "
                "above the surface")  # fmt: skip
        return cycle, what
    cycle = gait.flat_foot_cycle(
        material, length=args.length_cm * CM, width=width, depth=args.depth_cm * CM,
        stroke=args.stroke_cm * CM, clearance=args.clearance_cm * CM, hip_height=hip_height,
        period=1.0 / frequency, hip_speed=hip_speed, phases=args.phases,
        dimension=args.dimension, n_elements=args.elements or 20, inertia=args.inertia,
    )  # fmt: skip
    what = (f"flat foot {args.length_cm:g} cm, push {args.stroke_cm:g} cm at "
            f"{args.depth_cm:g} cm depth")  # fmt: skip
    return cycle, what


def _table(cycle):
    import numpy as np

    three = cycle.dimension == 3
    header = ["phase_deg", "time_s", "hip_x_m", "hip_z_m", "depth_m", "fx_N"]
    columns = [np.degrees(cycle.phase), cycle.time, cycle.hip[:, 0], cycle.hip[:, -1],
               cycle.depth, cycle.force[:, 0]]  # fmt: skip
    if three:
        header += ["fy_N", "fz_N", "moment_x_N_m", "moment_y_N_m", "moment_z_N_m"]
        columns += [cycle.force[:, 1], cycle.force[:, 2], *cycle.moment.T]
    else:
        header += ["fz_N", "moment_N_m"]
        columns += [cycle.force[:, 1], cycle.moment]
    header += ["power_W", "submerged_area_m2"]
    columns += [cycle.power, cycle.area]
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(header)
    for row in zip(*columns, strict=True):
        writer.writerow([f"{value + 0.0:.10g}" for value in row])
    return buffer.getvalue()


def run(args):
    import numpy as np

    from terradyn import materials
    from terradyn.checks import SolverError
    from terradyn.io.atomic import write_text_atomic
    from terradyn.io.outputs import check_outputs

    hip_height = _check(args)
    output = Path(args.output)
    if output.is_dir():
        raise CommandError(f"-o: {output} is a folder; expected a CSV file path")
    if args.figure and args.figure.is_dir():
        raise CommandError(f"--figure: {args.figure} is a folder; expected a figure file path")
    check_outputs(
        {"-o/--output": output, "--figure": args.figure},
        {"--material": material_input(args.material)},
    )
    material = materials.resolve(args.material, argument="--material")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        cycle, what = _cycle(args, material, hip_height)
    for message in dict.fromkeys(str(w.message) for w in caught):
        print(f"terradyn: warning: {cli_message(message)}", file=sys.stderr)
    if not (np.isfinite(cycle.force).all() and np.isfinite(cycle.power).all()):
        raise SolverError(
            "step: the forces overflow (not finite); check the sizes and the material"
        )
    text = _table(cycle)
    if args.figure:
        from terradyn.io.atomic import atomic_path
        from terradyn.plotting._backend import bounding_box, pyplot
        from terradyn.plotting.gait import cycle_figure

        figure = cycle_figure(cycle.phase, cycle.force, cycle.moment, cycle.power,
                              title=f"{what}, in {material.name}").figure  # fmt: skip
        try:
            with atomic_path(args.figure) as temporary:  # in the format its suffix names
                figure.savefig(temporary, dpi=120, format=args.figure.suffix.lstrip(".").lower(),
                               bbox_inches=bounding_box(figure))  # fmt: skip
        finally:
            pyplot().close(figure)
    write_text_atomic(output, text)
    mean = cycle.mean_force
    print(
        f"{what}: mean thrust {mean[0]:.6g} N, mean lift {mean[-1]:.6g} N, peak "
        f"{cycle.peak_force:.6g} N, work per cycle {cycle.work:.6g} J -> {output}"
    )
