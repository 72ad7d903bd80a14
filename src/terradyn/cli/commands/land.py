"""``terradyn land``: touchdown of a lander leg; ``--compare`` for several pads;
``--legs N`` for a free rigid lander on N compliant legs (``--dispersions`` for
Monte Carlo cases)."""

from __future__ import annotations

import argparse
import csv
import io
import json
import warnings
from pathlib import Path

import numpy as np

from terradyn import geometry, materials
from terradyn.checks import SolverError
from terradyn.cli.commands._design_options import add_scheduler_options
from terradyn.cli.errors import CommandError, cli_message
from terradyn.cli.lawarg import material_input
from terradyn.cli.options import count_type, number_list
from terradyn.conventions import CM
from terradyn.dynamics import LanderLeg, touchdown
from terradyn.gravity import surface_gravity
from terradyn.io.atomic import write_text_atomic
from terradyn.io.outputs import check_outputs

PADS = ("disk", "sphere", "cone", "box", "mesh", "profile", "study")
PROFILE_MODES = ("revolve", "extrude")
HISTORY_COLUMNS = (
    "time_s",
    "x_m",
    "y_m",
    "z_m",
    "vx_m_s",
    "vy_m_s",
    "vz_m_s",
    "depth_m",
    "fx_N",
    "fy_N",
    "fz_N",
)
TABLE_COLUMNS = (
    "pad",
    "gravity_m_s2",
    "speed_m_s",
    "sinkage_m",
    "peak_force_N",
    "peak_deceleration_m_s2",
    "stop_time_s",
    "stopped",
)


def _numbers(text):
    try:
        return number_list(text, option="list")
    except ValueError as error:
        raise argparse.ArgumentTypeError(str(error).split(": ", 1)[-1]) from None


def register(subparsers):
    parser = subparsers.add_parser(
        "land",
        help="touchdown of a lander leg on granular ground (RFT, 3D)",
        description="Integrate a lander leg's touchdown until it stops sinking and report "
        "sinkage, peak force and stopping time.  With --compare, run several footpads at "
        "several gravities and speeds.",
    )
    pad = parser.add_argument_group("footpad")
    pad.add_argument("--pad", choices=PADS, default="disk", help="footpad shape (default disk)")
    pad.add_argument("--diameter-cm", type=float, help="disk, sphere or cone base diameter")
    pad.add_argument("--thickness-cm", type=float, default=1.0, help="disk thickness (1)")
    pad.add_argument("--height-cm", type=float, help="cone or box height")
    pad.add_argument("--length-cm", type=float, help="box length (x)")
    pad.add_argument("--width-cm", type=float, help="box width (y)")
    pad.add_argument("--mesh", type=Path, help="mesh file (STL, OBJ, PLY) for --pad mesh")
    pad.add_argument(
        "--mesh-unit",
        choices=("m", "cm", "mm"),
        default=None,
        help="length unit of the --mesh file's coordinates; required for files that do not "
        "carry one (STL, OBJ, PLY)",
    )
    pad.add_argument(
        "--profile-csv",
        type=Path,
        action="append",
        help="2D outline CSV (x_cm,z_cm) for --pad profile; repeat with --compare",
    )
    pad.add_argument(
        "--profile-mode",
        choices=PROFILE_MODES,
        default="revolve",
        help="revolve the profile about x = 0 or extrude it (default revolve)",
    )
    pad.add_argument(
        "--extrude-width-cm", type=float, help="prism width for --profile-mode extrude"
    )
    pad.add_argument(
        "--shape-id", type=int, default=None,
        help="--pad study: a shape of the design study's family (0..7775, as in sweep.parquet)",
    )  # fmt: skip
    pad.add_argument(
        "--optimum-json", type=Path, default=None,
        help="--pad study: the optimiser's result (terradyn optimize -o FILE.json) instead of "
        "--shape-id; --diameter-cm sizes the pad, --profile-mode revolves or extrudes it",
    )  # fmt: skip
    leg = parser.add_argument_group("leg and touchdown")
    leg.add_argument("--mass-kg", type=float, required=True, help="mass carried by the leg")
    leg.add_argument("--speed-m-per-s", type=float, default=1.0, help="touchdown speed (1)")
    leg.add_argument(
        "--angle-deg",
        type=float,
        default=0.0,
        help="angle of the velocity from the downward vertical, toward +x (0)",
    )
    leg.add_argument(
        "--gravity",
        default="earth",
        help="earth, mars, moon, titan, europa, enceladus or a value in m/s^2",
    )
    leg.add_argument("--crush-force-n", type=float, help="crushable stroke yield force")
    leg.add_argument("--stroke-cm", type=float, default=0.0, help="crushable stroke length")
    leg.add_argument(
        "--uncertainty",
        type=count_type("--uncertainty", minimum=2),
        default=None,
        metavar="N",
        help="land on N laws drawn from the material's ensemble (seed --seed) and report the "
        "5-95%% sinkage interval (sinkage_m_interval; per leg with --legs)",
    )
    lander = parser.add_argument_group("lander (--legs)")
    lander.add_argument(
        "--legs", type=count_type("--legs"), default=None,
        help="a free rigid lander (6 DOF) of mass --mass-kg on this many equal compliant legs "
        "(3 or 4); without it, one leg",
    )  # fmt: skip
    lander.add_argument("--span-m", type=float, default=4.0,
                        help="diameter of the circle through the pads (4)")  # fmt: skip
    lander.add_argument("--centre-height-m", type=float,
                        help="height of the centre of mass above the pads (span / 4)")  # fmt: skip
    lander.add_argument("--centre-offset-m", type=float, default=0.0,
                        help="horizontal offset of the centre of mass toward +x (0)")  # fmt: skip
    lander.add_argument("--leg-length-m", type=float,
                        help="free length of each leg (centre height)")  # fmt: skip
    lander.add_argument("--splay-deg", type=float, default=0.0,
                        help="angle of each leg outward from the vertical (0)")  # fmt: skip
    lander.add_argument("--leg-stiffness-n-per-m", type=float,
                        help="axial spring stiffness of each leg (default rigid)")  # fmt: skip
    lander.add_argument("--leg-damping-kg-per-s", type=float,
                        help="axial damping of each leg, N s/m (with a stiffness)")  # fmt: skip
    lander.add_argument("--slope-deg", type=float, default=0.0, help="ground slope (0)")
    lander.add_argument("--downhill-azimuth-deg", type=float, default=0.0,
                        help="direction the ground descends toward, from +x (0)")  # fmt: skip
    lander.add_argument("--pitch-deg", type=float, default=0.0,
                        help="initial pitch of the lander about y (0)")  # fmt: skip
    lander.add_argument("--roll-deg", type=float, default=0.0,
                        help="initial roll of the lander about x (0)")  # fmt: skip
    lander.add_argument("--tip-angle-deg", type=float, default=45.0,
                        help="tilt beyond which the lander has tipped over (45)")  # fmt: skip
    lander.add_argument("--max-time-s", type=float, default=20.0,
                        help="give up after this long (20)")  # fmt: skip
    lander.add_argument("--animation", type=Path,
                        help="write a side-view animation (GIF, needs pillow)")  # fmt: skip
    lander.add_argument(
        "--dispersions", type=count_type("--dispersions"), default=None, metavar="N",
        help="run N Monte Carlo cases (velocity, attitude, slope and, with an ensemble, the law) "
        "and report P(tip) and the sinkage distribution",
    )  # fmt: skip
    lander.add_argument("--seed", type=int, default=0, help="seed of the draws (0)")
    lander.add_argument("--workers", type=count_type("--workers"), default=1,
                        help="local worker processes for --dispersions (1)")  # fmt: skip
    add_scheduler_options(lander)
    terrain = parser.add_argument_group("terrain (--legs)")
    terrain.add_argument(
        "--terrain", type=Path, default=None, metavar="FILE",
        help="land on a heightfield read from a grid file (CSV, .npy, GeoTIFF; docs/terrain.md) "
        "that craters and piles up under the pads; the lander comes down over the grid's "
        "centre",
    )  # fmt: skip
    terrain.add_argument("--terrain-spacing-m", type=float, default=None,
                         help="node spacing of the --terrain grid (required for .npy; "
                         "overrides the file's)")  # fmt: skip
    terrain.add_argument("--time-step-s", type=float, default=None,
                         help="fixed integration step on --terrain (0.001)")  # fmt: skip
    medium = parser.add_argument_group("medium")
    medium.add_argument(
        "--material",
        default="li2013-generic",
        help="built-in material name or a material JSON file",
    )
    medium.add_argument(
        "--inertia",
        action=argparse.BooleanOptionalAction,
        default=False,
        help="add the dynamic-RFT inertial term (default --no-inertia)",
    )
    medium.add_argument("--density-kg-per-m3", type=float, help="bulk density (for --inertia)")
    medium.add_argument("--inertia-coefficient", type=float, help="lambda (for --inertia)")
    out = parser.add_argument_group("output")
    out.add_argument("--json", action="store_true", help="print one JSON object")
    out.add_argument("--history-csv", type=Path, help="write the histories as CSV")
    out.add_argument("--figure", type=Path, help="write a figure (png, pdf, svg)")
    compare = parser.add_argument_group("comparison (--compare)")
    compare.add_argument(
        "--compare", action="store_true", help="run every footpad at every gravity and speed"
    )
    compare.add_argument("--diameters-cm", type=_numbers, help="disk diameters, e.g. 10,20,30")
    compare.add_argument(
        "--gravities",
        default="earth,mars,moon",
        help="comma-separated names or values (earth,mars,moon)",
    )
    compare.add_argument("--speeds-m-per-s", type=_numbers, help="comma-separated speeds")
    compare.add_argument("--table-csv", type=Path, help="write the comparison table as CSV")
    parser.set_defaults(handler=run)


def _need(args, *names):
    for name in names:
        value = getattr(args, name)
        option = "--" + name.replace("_", "-")
        if value is None:
            raise CommandError(f"{option}: required for --pad {args.pad}")
        if not np.isfinite(value) or value <= 0:
            raise CommandError(f"{option}: expected a positive number, got {value}")
    return [getattr(args, name) * CM for name in names]


def _profile_pad(path, args):
    from terradyn.io.profile_csv import read_profile_points

    points = read_profile_points(path)
    if args.profile_mode == "revolve":
        outline = geometry.outline(points, width=1.0, n_elements=96)
        return geometry.revolve(outline, n_around=48)
    (width,) = _need(args, "extrude_width_cm")
    return geometry.extrude(geometry.outline(points, width=width, n_elements=96), n_width=4)


def _optimum_depths(path):
    """The free control depths [m] of an optimiser result file, checked to belong
    to the study's default family (the only one a shape id or depths refer to)."""
    import json

    from terradyn.design.families import default_family
    from terradyn.io.text import read_text_strict

    try:
        record = json.loads(read_text_strict(path))
        depths = np.asarray(record["control_depths_cm"], dtype=float) * CM
        family = record["family"]
    except FileNotFoundError:
        raise CommandError(f"--optimum-json: {path} does not exist") from None
    except (ValueError, KeyError, TypeError) as error:
        raise CommandError(
            f"--optimum-json: {path} is not a result of terradyn optimize ({error})"
        ) from None
    default = default_family()
    expected = {"length_m": default.length, "depth_m": default.depth,
                "columns_m": list(default.columns), "levels_m": list(default.levels)}  # fmt: skip
    for key, value in expected.items():
        if not np.allclose(np.asarray(family.get(key, np.nan), dtype=float), value):
            raise CommandError(
                f"--optimum-json: {path} was optimised over another family ({key} = "
                f"{family.get(key)!r}, the study's is {value!r}); --pad study takes the "
                "study's family only"
            )
    return depths


def _study_pad(args):
    from terradyn.design.footpad import pad_from_shape

    if (args.shape_id is None) == (args.optimum_json is None):
        raise CommandError("--pad study: give one of --shape-id and --optimum-json")
    (diameter,) = _need(args, "diameter_cm")
    shape = args.shape_id if args.optimum_json is None else _optimum_depths(args.optimum_json)
    kind = "revolved" if args.profile_mode == "revolve" else "extruded"
    width = None
    if kind == "extruded" and args.extrude_width_cm is not None:
        (width,) = _need(args, "extrude_width_cm")
    try:
        pad = pad_from_shape(shape, kind=kind, length=diameter, width=width)
    except (TypeError, ValueError) as error:
        option = "--shape-id" if args.optimum_json is None else "--optimum-json"
        raise CommandError(f"{option}: {error}") from None
    name = f"shape {args.shape_id}" if args.optimum_json is None else args.optimum_json.stem
    return pad, f"{name} ({kind}, {args.diameter_cm:g} cm)"


def _pad(args):
    if args.pad == "disk":
        (diameter,) = _need(args, "diameter_cm")
        thickness = args.thickness_cm * CM
        if not thickness > 0:
            raise CommandError(
                f"--thickness-cm: expected a positive number, got {args.thickness_cm}"
            )
        return geometry.disk(
            diameter=diameter, thickness=thickness
        ), f"disk {args.diameter_cm:g} cm"
    if args.pad == "sphere":
        (diameter,) = _need(args, "diameter_cm")
        return geometry.sphere(radius=diameter / 2), f"sphere {args.diameter_cm:g} cm"
    if args.pad == "cone":
        diameter, height = _need(args, "diameter_cm", "height_cm")
        return geometry.cone(radius=diameter / 2, height=height), f"cone {args.diameter_cm:g} cm"
    if args.pad == "box":
        length, width, height = _need(args, "length_cm", "width_cm", "height_cm")
        return geometry.solid_box(length=length, width=width, height=height), "box"
    if args.pad == "mesh":
        if args.mesh is None:
            raise CommandError("--mesh: required for --pad mesh")
        from terradyn.io.mesh_file import MeshUnitError, read_mesh

        try:
            return read_mesh(args.mesh, length_unit=args.mesh_unit), args.mesh.name
        except MeshUnitError as error:
            raise CommandError(f"--mesh-unit: {str(error).removeprefix('length_unit: ')}") from None
    if args.pad == "study":
        return _study_pad(args)
    if not args.profile_csv:
        raise CommandError("--profile-csv: required for --pad profile")
    if len(args.profile_csv) > 1:
        raise CommandError("--profile-csv: give one profile (several only with --compare)")
    path = args.profile_csv[0]
    return _profile_pad(path, args), f"{path.stem} ({args.profile_mode})"


def _material(args):
    import dataclasses

    material = materials.resolve(args.material, argument="--material")

    changes = {}
    if args.density_kg_per_m3 is not None:
        changes["density"] = args.density_kg_per_m3
    if args.inertia_coefficient is not None:
        changes["inertia_coefficient"] = args.inertia_coefficient
    material = dataclasses.replace(material, **changes) if changes else material
    if args.inertia:
        for field, option in (("density", "--density-kg-per-m3"),
                              ("inertia_coefficient", "--inertia-coefficient")):  # fmt: skip
            if getattr(material, field) is None:
                raise CommandError(
                    f"{option}: --inertia needs the {field.replace('_', ' ')}; material "
                    f"{material.name!r} has none"
                )
    return material


def check_ensemble(args, material):
    """--uncertainty needs laws to draw: one line naming the option."""
    if args.uncertainty is not None and material.ensemble is None:
        raise CommandError(
            f"--uncertainty: material {material.name!r} has no ensemble to draw laws from "
            "(fit it with a bootstrap: terradyn fit), or leave out --uncertainty"
        )


def _leg(args, pad):
    crush = args.crush_force_n
    stroke = args.stroke_cm * CM
    return LanderLeg(mass=args.mass_kg, footpad=pad, crush_force=crush, stroke=stroke)


def _land(args, pad, material, gravity, speed, caught):
    from terradyn.cli.commands._lander import touchdown_velocity

    with warnings.catch_warnings(record=True) as records:
        warnings.simplefilter("always")
        try:
            result = touchdown(
                _leg(args, pad),
                material,
                velocity=touchdown_velocity(speed, args.angle_deg),
                gravity=gravity,
                inertia=args.inertia,
                uncertainty=args.uncertainty,
                seed=args.seed,
            )
        except SolverError as error:
            raise CommandError(
                f"--speed-m-per-s {speed:g}: {error}; check the speed, --mass-kg and the pad"
            ) from None
    caught.extend(cli_message(str(record.message)) for record in records)
    return result


def _write_history(path, result):
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(HISTORY_COLUMNS)
    table = np.column_stack(
        [result.times, result.positions, result.velocities, result.depths, result.forces]
    )
    writer.writerows([[repr(float(value)) for value in row] for row in table])
    write_text_atomic(path, buffer.getvalue())


def _report_warnings(caught):
    import sys

    for message in dict.fromkeys(caught):
        print(f"terradyn: warning: {message}", file=sys.stderr)


def _check_outputs(args):
    """Refuse outputs that are inputs (the mesh, a profile, the material file) or each
    other, before anything is computed."""
    check_outputs(
        {"--history-csv": args.history_csv, "--figure": args.figure, "--table-csv": args.table_csv,
         "--animation": args.animation},
        {"--mesh": args.mesh, "--profile-csv": list(args.profile_csv or []),
         "--material": material_input(args.material), "--terrain": args.terrain},
    )  # fmt: skip


def run(args):
    _check_outputs(args)
    if args.legs is not None:
        from terradyn.cli.commands._lander import run_lander

        return run_lander(args, pad_of=_pad, material_of=_material, report=_report_warnings)
    for option in ("animation", "dispersions", "terrain", "terrain_spacing_m", "time_step_s"):
        if getattr(args, option) is not None:
            raise CommandError(f"--{option.replace('_', '-')}: only with --legs")
    if args.slope_deg != 0:
        raise CommandError("--slope-deg: only with --legs")
    if args.compare:
        return _run_compare(args)
    for option in ("diameters_cm", "speeds_m_per_s", "table_csv"):
        if getattr(args, option) is not None:
            flag = "--" + option.replace("_", "-")
            raise CommandError(f"{flag}: only with --compare")
    caught = []
    with warnings.catch_warnings(record=True) as records:  # plausibility of a read mesh
        warnings.simplefilter("always")
        pad, label = _pad(args)
    caught.extend(str(record.message) for record in records)
    material = _material(args)
    check_ensemble(args, material)
    gravity = surface_gravity(args.gravity)
    result = _land(args, pad, material, gravity, args.speed_m_per_s, caught)
    if args.history_csv is not None:
        _write_history(args.history_csv, result)
    if args.figure is not None:
        from terradyn.plotting.landing import plot_touchdown, save_figure

        save_figure(plot_touchdown(result), args.figure)
    summary = result.summary()
    summary.update(
        pad=label,
        mass_kg=args.mass_kg,
        speed_m_s=args.speed_m_per_s,
        angle_deg=args.angle_deg,
        material=material.name,
        warnings=list(dict.fromkeys(caught)),
    )
    _report_warnings(caught)
    if args.json:
        print(json.dumps(summary, allow_nan=False))
        return 0
    print(f"pad            {label}")
    print(
        f"material       {material.name} at g = {result.gravity:g} m/s^2"
        f" ({'with' if result.inertia else 'no'} inertial term)"
    )
    print(f"sinkage        {result.sinkage * 100:.3f} cm")
    if result.sinkage_interval is not None:
        low, high = result.sinkage_interval
        print(f"  5-95%        {low * 100:.3f} .. {high * 100:.3f} cm ({args.uncertainty} laws)")
    print(f"peak force     {result.peak_force:.4g} N")
    print(f"peak decel.    {result.peak_deceleration:.4g} m/s^2")
    print(f"stop time      {result.stop_time:.4g} s" + ("" if result.stopped else " (not stopped)"))
    if args.crush_force_n is not None:
        print(f"stroke used    {result.stroke_used * 100:.3f} cm")
    print(f"Froude number  {result.froude:.3g}")
    return 0


def _run_compare(args):
    pads = []
    for diameter in args.diameters_cm or []:
        if not np.isfinite(diameter) or diameter <= 0:
            raise CommandError(f"--diameters-cm: expected positive diameters, got {diameter}")
        pads.append(
            (
                geometry.disk(diameter=diameter * CM, thickness=args.thickness_cm * CM),
                f"disk {diameter:g} cm",
            )
        )
    for path in args.profile_csv or []:
        pads.append((_profile_pad(path, args), f"{path.stem} ({args.profile_mode})"))
    if not pads:
        raise CommandError("--compare: give footpads with --diameters-cm and/or --profile-csv")
    names = [name.strip() for name in args.gravities.split(",")]
    if not all(names):
        raise CommandError(f"--gravities: empty item in {args.gravities!r}; expected names or "
                           "values such as earth,mars,3.7")  # fmt: skip
    gravities = [(name, surface_gravity(name)) for name in names]
    speeds = args.speeds_m_per_s or [args.speed_m_per_s]
    material = _material(args)
    check_ensemble(args, material)
    from tqdm import tqdm

    rows, caught = [], []
    jobs = [(p, g, s) for p in pads for g in gravities for s in speeds]
    for (pad, label), (_, g), speed in tqdm(jobs, desc="touchdowns", disable=None):
        result = _land(args, pad, material, g, speed, caught)
        rows.append(
            {
                "pad": label,
                "gravity_m_s2": g,
                "speed_m_s": speed,
                "sinkage_m": result.sinkage,
                "peak_force_N": result.peak_force,
                "peak_deceleration_m_s2": result.peak_deceleration,
                "stop_time_s": result.stop_time,
                "stopped": result.stopped,
            }
        )
    if args.table_csv is not None:
        buffer = io.StringIO()
        writer = csv.DictWriter(buffer, fieldnames=TABLE_COLUMNS, lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)
        write_text_atomic(args.table_csv, buffer.getvalue())
    if args.figure is not None:
        from terradyn.plotting.landing import plot_sinkage_comparison, save_figure

        save_figure(plot_sinkage_comparison(rows), args.figure)
    _report_warnings(caught)
    if args.json:
        print(
            json.dumps(
                {
                    "rows": rows,
                    "material": material.name,
                    "mass_kg": args.mass_kg,
                    "warnings": list(dict.fromkeys(caught)),
                },
                allow_nan=False,
            )
        )
        return 0
    width = max(len(row["pad"]) for row in rows)
    print(f"{'pad':{width}s}  g [m/s^2]  v [m/s]  sinkage [cm]  peak force [N]  stop [s]")
    for row in rows:
        print(
            f"{row['pad']:{width}s}  {row['gravity_m_s2']:9.3g}  {row['speed_m_s']:7.3g}  "
            f"{row['sinkage_m'] * 100:12.3f}  {row['peak_force_N']:14.4g}  "
            f"{row['stop_time_s']:8.4g}"
        )
    return 0
