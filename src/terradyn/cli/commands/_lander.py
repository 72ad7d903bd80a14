"""``terradyn land --legs N``: a free rigid lander on compliant legs, its
dispersions and its figures (the single-leg paths stay in land.py)."""

from __future__ import annotations

import csv
import io
import json
import warnings

import numpy as np

from terradyn.checks import SolverError
from terradyn.cli.errors import CommandError, cli_message
from terradyn.conventions import CM

#: default pad diameter of a lander's legs [cm] (--diameter-cm)
LANDER_PAD_DIAMETER_CM = 40.0
#: --terrain: a pad rebounding by less than this keeps the depth of the bed it met [m]
#: (HeightField release_gap; docs/landing.md "Landing on a heightfield")
TERRAIN_RELEASE_GAP = 2e-3


def _positive(value, option, *, allow_zero=False):
    if value is None:
        return None
    if not np.isfinite(value) or value < 0 or (value == 0 and not allow_zero):
        expected = ">= 0" if allow_zero else "a positive number"
        raise CommandError(f"{option}: expected {expected}, got {value:g}")
    return float(value)


def _lander(args, pad):
    from terradyn.dynamics import CompliantLeg, Lander, symmetric_lander

    stiffness = _positive(args.leg_stiffness_n_per_m, "--leg-stiffness-n-per-m")
    damping = _positive(args.leg_damping_kg_per_s, "--leg-damping-kg-per-s")
    if stiffness is not None and damping is None:
        raise CommandError("--leg-damping-kg-per-s: required with --leg-stiffness-n-per-m "
                           "(a compliant leg needs damping > 0)")  # fmt: skip
    if stiffness is None and damping is not None:
        raise CommandError("--leg-damping-kg-per-s: only with --leg-stiffness-n-per-m")
    crush = _positive(args.crush_force_n, "--crush-force-n")
    stroke = _positive(args.stroke_cm, "--stroke-cm", allow_zero=True) * CM
    if crush is not None and stroke == 0:
        raise CommandError("--stroke-cm: a crushable stroke (--crush-force-n) needs a length > 0")
    span = _positive(args.span_m, "--span-m")
    mass = _positive(args.mass_kg, "--mass-kg")
    height = _positive(args.centre_height_m, "--centre-height-m")
    length = _positive(args.leg_length_m, "--leg-length-m")
    if not np.isfinite(args.splay_deg) or not 0 <= args.splay_deg < 60:
        raise CommandError(f"--splay-deg: expected an angle in [0, 60) degrees, got "
                           f"{args.splay_deg:g}")  # fmt: skip
    leg = CompliantLeg(pad, stiffness=stiffness, damping=damping or 0.0, crush_force=crush,
                       stroke=stroke)  # fmt: skip
    lander = symmetric_lander(legs=args.legs, span=span, mass=mass, footpad=pad, leg=leg,
                              centre_height=height, leg_length=length,
                              splay=np.radians(args.splay_deg))  # fmt: skip
    offset = args.centre_offset_m
    if not np.isfinite(offset):
        raise CommandError(f"--centre-offset-m: expected a finite number, got {offset}")
    if offset:  # the centre of mass moves toward +x: the legs move the other way
        shift = np.array([offset, 0.0, 0.0])
        lander = Lander(mass=lander.mass, inertia=lander.inertia, legs=lander.legs,
                        attachments=lander.attachments - shift, axes=lander.axes,
                        lengths=lander.lengths)  # fmt: skip
    if lander.support_margin() <= 0:
        raise CommandError(
            f"--centre-offset-m {offset:g}: the centre of mass is outside the polygon of the "
            f"{args.legs} legs (span {span:g} m); it would tip over at rest"
        )
    return lander


def _attitude(args):
    from scipy.spatial.transform import Rotation

    for option in ("roll_deg", "pitch_deg"):
        value = getattr(args, option)
        if not np.isfinite(value) or abs(value) >= 60:
            raise CommandError(f"--{option.replace('_', '-')}: expected an angle in (-60, 60) "
                               f"degrees, got {value:g}")  # fmt: skip
    return Rotation.from_euler("xy", np.radians([args.roll_deg, args.pitch_deg])).as_matrix()


def _surface(args, material, caught):
    from terradyn.surface import PlaneSurface

    slope = args.slope_deg
    if not np.isfinite(slope) or not 0 <= slope < 60:
        raise CommandError(f"--slope-deg: expected an angle in [0, 60) degrees, got {slope:g}")
    if not np.isfinite(args.downhill_azimuth_deg):
        raise CommandError("--downhill-azimuth-deg: expected a finite angle in degrees")
    repose = material.repose_angle
    if repose is not None and np.radians(slope) > repose:
        caught.append(
            f"--slope-deg {slope:g}: steeper than the angle of repose of {material.name!r} "
            f"({np.degrees(repose):.3g} deg): the quasi-static bed would avalanche"
        )
    if slope == 0:
        return None
    return PlaneSurface(slope=np.radians(slope), downhill_azimuth=np.radians(
        args.downhill_azimuth_deg))  # fmt: skip


def _terrain(args, material):
    """The --terrain heightfield (None without it); bad files: one line."""
    if args.terrain is None:
        if args.terrain_spacing_m is not None or args.time_step_s is not None:
            raise CommandError("--terrain-spacing-m/--time-step-s: only with --terrain")
        return None
    from terradyn.io.terrain import read_terrain

    if args.slope_deg != 0:
        raise CommandError("--slope-deg: not with --terrain (the grid carries its slopes)")
    spacing = None if args.terrain_spacing_m is None else _positive(args.terrain_spacing_m,
                                                                    "--terrain-spacing-m")
    try:
        field = read_terrain(args.terrain, spacing=spacing,
                             repose_angle=getattr(material, "repose_angle", None))
    except FileNotFoundError:
        raise CommandError(f"--terrain: {args.terrain} does not exist") from None
    except (ValueError, MemoryError) as error:
        message = str(error).splitlines()[0].replace("pass spacing [m]", "give --terrain-spacing-m")
        raise CommandError(f"--terrain: {message}") from None
    field.release_gap = TERRAIN_RELEASE_GAP
    return field


def _centre(terrain):
    xmin, xmax, ymin, ymax = terrain.extent
    return (0.5 * (xmin + xmax), 0.5 * (ymin + ymax))


def _check_on_terrain(lander, attitude, terrain):
    """The pads over the grid's centre must lie inside the grid, with room for a berm."""
    xmin, xmax, ymin, ymax = terrain.extent
    centre = np.array(_centre(terrain))
    joints = (lander.joints @ attitude.T)[:, :2] + centre
    reach = max(float(np.max(np.linalg.norm(leg.footpad.corners.reshape(-1, 3)[:, :2], axis=1)))
                for leg in lander.legs)  # fmt: skip
    margin = reach + 2 * max(terrain.spacing)
    if (joints[:, 0].min() - margin < xmin or joints[:, 0].max() + margin > xmax
            or joints[:, 1].min() - margin < ymin or joints[:, 1].max() + margin > ymax):
        raise CommandError(
            f"--terrain: the pads over the grid's centre reach beyond the grid "
            f"(x {xmin:g}..{xmax:g} m, y {ymin:g}..{ymax:g} m); use a larger grid or a "
            "smaller --span-m"
        )  # fmt: skip


def _check_legs_reach(lander, attitude, surface):
    """Every leg must point down to the ground at the start."""
    axes = lander.axes @ attitude.T
    upward = np.flatnonzero(axes[:, 2] >= -0.05)
    if len(upward):
        raise CommandError(
            f"--pitch-deg/--roll-deg/--splay-deg: leg {int(upward[0])} does not reach the ground "
            f"(its axis points {'up' if axes[upward[0], 2] > 0 else 'sideways'})"
        )
    if surface is not None:  # on a slope: the uphill pads must reach the ground before the body
        joints = lander.joints @ attitude.T
        heights = surface.height_at(joints[:, :2])
        gap = np.max(heights - joints[:, 2]) - np.min(heights - joints[:, 2])
        if gap > lander.lengths.min():
            raise CommandError(
                f"--slope-deg {np.degrees(surface.slope):g}: the pads are {gap:.3g} m apart in "
                f"height, more than the {lander.lengths.min():.3g} m legs: the body would hit "
                "the slope first; use a smaller slope or longer legs (--leg-length-m)"
            )


def touchdown_velocity(speed, angle_deg):
    """The touchdown velocity [m/s] of ``--speed-m-per-s`` and ``--angle-deg``
    (from the vertical, toward +x), or one line naming the bad option."""
    if not np.isfinite(speed) or speed < 0:
        raise CommandError(f"--speed-m-per-s: expected a speed >= 0, got {speed}")
    if not np.isfinite(angle_deg) or not -90 < angle_deg < 90:
        raise CommandError(f"--angle-deg: expected an angle in (-90, 90) degrees, got {angle_deg}")
    angle = np.radians(angle_deg)
    return np.array([speed * np.sin(angle), 0.0, -speed * np.cos(angle)])


def _write_history(path, result):
    from terradyn.io.atomic import write_text_atomic

    n = result.sinkages.shape[0]
    header = ["time_s", "x_m", "y_m", "z_m", "tilt_deg"]
    for i in range(n):
        header += [f"leg{i}_force_N", f"leg{i}_fx_N", f"leg{i}_fy_N", f"leg{i}_fz_N",
                   f"leg{i}_depth_m", f"leg{i}_stroke_m"]  # fmt: skip
    columns = [result.times, *result.positions.T, np.degrees(result.tilts)]
    for i in range(n):
        columns += [result.leg_axial_forces[:, i], *result.leg_forces[:, i].T,
                    result.leg_depths[:, i], result.leg_strokes[:, i]]  # fmt: skip
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(header)
    writer.writerows([[repr(float(v)) for v in row] for row in np.column_stack(columns)])
    write_text_atomic(path, buffer.getvalue())


def run_lander(args, *, pad_of, material_of, report):
    """The --legs path of ``terradyn land``."""
    from terradyn.dynamics import dispersions, land
    from terradyn.gravity import surface_gravity

    if args.compare:
        raise CommandError("--compare: not with --legs (one lander at a time)")
    if args.animation is not None and args.animation.suffix.lower() != ".gif":
        raise CommandError(f"--animation: expected a .gif file, got {args.animation.name!r}")
    if args.animation is not None:
        try:
            import PIL  # noqa: F401
        except ImportError:
            raise CommandError("--animation: needs the pillow package (pip install pillow)") \
                from None
    if args.dispersions is not None and args.uncertainty is not None:
        raise CommandError("--uncertainty: not with --dispersions (which draws laws itself)")
    if args.dispersions is not None and (args.history_csv or args.animation):
        raise CommandError("--history-csv/--animation: one landing only, not with --dispersions")
    if args.pad == "disk" and args.diameter_cm is None:
        args.diameter_cm = LANDER_PAD_DIAMETER_CM
    caught = []
    with warnings.catch_warnings(record=True) as records:
        warnings.simplefilter("always")
        pad, label = pad_of(args)
    caught.extend(str(record.message) for record in records)
    material = material_of(args)
    if args.uncertainty is not None and material.ensemble is None:
        raise CommandError(
            f"--uncertainty: material {material.name!r} has no ensemble to draw laws from "
            "(fit it with a bootstrap: terradyn fit), or leave out --uncertainty"
        )
    gravity = surface_gravity(args.gravity)
    try:
        lander = _lander(args, pad)
    except ValueError as error:
        raise CommandError(str(error)) from None
    attitude = _attitude(args)
    terrain = _terrain(args, material)
    surface = _surface(args, material, caught) if terrain is None else terrain
    if terrain is not None:
        _check_on_terrain(lander, attitude, terrain)
    _check_legs_reach(lander, attitude, None if terrain is not None else surface)
    velocity = touchdown_velocity(args.speed_m_per_s, args.angle_deg)
    tip = args.tip_angle_deg
    if not np.isfinite(tip) or not 0 < tip < 90:
        raise CommandError(f"--tip-angle-deg: expected an angle in (0, 90) degrees, got {tip:g}")
    max_time = _positive(args.max_time_s, "--max-time-s")
    options = dict(gravity=gravity, inertia=args.inertia, max_time=max_time,
                   tip_angle=np.radians(tip))  # fmt: skip
    single = {}
    if terrain is not None:
        single = dict(position=_centre(terrain), step=_positive(args.time_step_s, "--time-step-s")
                      if args.time_step_s is not None else None)  # fmt: skip
    if terrain is not None and (args.dispersions is not None or args.uncertainty is not None):
        raise CommandError("--terrain: one landing only, not with --dispersions/--uncertainty")
    if args.dispersions is not None:
        from terradyn.cli.commands._design_options import check_scheduler

        check_scheduler(args.scheduler, timeout=args.scheduler_timeout_s)
        with warnings.catch_warnings(record=True) as records:
            warnings.simplefilter("always")
            result = dispersions(
                lander, material, count=args.dispersions, seed=args.seed, velocity=velocity,
                slope=np.radians(args.slope_deg),
                downhill_azimuth=np.radians(args.downhill_azimuth_deg),
                workers=args.workers, scheduler=args.scheduler, **options,
            )  # fmt: skip
        caught.extend(cli_message(str(record.message)) for record in records)
        if args.figure is not None:
            from terradyn.plotting.landing import plot_dispersions, save_figure

            save_figure(plot_dispersions(result), args.figure)
        summary = result.summary()
        summary.update(legs=args.legs, mass_kg=args.mass_kg, material=material.name,
                       pad=label, warnings=list(dict.fromkeys(caught)))  # fmt: skip
        report(caught)
        if args.json:
            print(json.dumps(summary, allow_nan=False))
            return 0
        low, high = result.tip_interval
        p05, p50, p95 = result.sinkage_quantiles()
        print(f"cases          {result.count} (seed {result.seed})")
        print(f"P(tip)         {result.tip_probability:.3g} (95% interval {low:.3g} .. {high:.3g})")
        print(f"max sinkage    {p50 * 100:.3f} cm (5-95%: {p05 * 100:.3f} .. {p95 * 100:.3f} cm)")
        return 0
    with warnings.catch_warnings(record=True) as records:
        warnings.simplefilter("always")
        try:
            result = land(lander, material, velocity=velocity, attitude=attitude,
                          surface=surface, **options, **single)  # fmt: skip
        except SolverError as error:
            raise CommandError(f"--legs {args.legs}: {error}; check the speed, --mass-kg and "
                               "the legs") from None  # fmt: skip
    caught.extend(cli_message(str(record.message)) for record in records)
    summary = result.summary()
    if args.uncertainty is not None:
        members = dispersions(
            lander, material, count=args.uncertainty, seed=args.seed, velocity=velocity,
            slope=np.radians(args.slope_deg), downhill_azimuth=np.radians(
                args.downhill_azimuth_deg), vertical_speed_sigma=0.0, horizontal_speed_sigma=0.0,
            attitude_sigma=0.0, angular_rate_sigma=0.0, slope_sigma=0.0, workers=args.workers,
            scheduler=args.scheduler, **options,
        )  # fmt: skip
        low, high = np.quantile(members.sinkages, [0.05, 0.95], axis=0)
        summary["sinkage_m_interval"] = [[float(a), float(b)] for a, b in zip(low, high,
                                                                              strict=True)]
        summary["tip_probability_over_laws"] = members.tip_probability
    if args.history_csv is not None:
        _write_history(args.history_csv, result)
    if args.figure is not None:
        from terradyn.plotting.landing import plot_landing, save_figure

        save_figure(plot_landing(result), args.figure)
    if args.animation is not None:
        from terradyn.plotting.landing import animate_landing

        animate_landing(result, args.animation, surface=surface)
    summary.update(legs=args.legs, pad=label, mass_kg=args.mass_kg, span_m=args.span_m,
                   speed_m_s=args.speed_m_per_s, angle_deg=args.angle_deg,
                   slope_deg=args.slope_deg, material=material.name,
                   warnings=list(dict.fromkeys(caught)))  # fmt: skip
    report(caught)
    if args.json:
        print(json.dumps(summary, allow_nan=False))
        return 0
    print(f"lander         {args.legs} legs, {args.mass_kg:g} kg, span {args.span_m:g} m, "
          f"pads {label}")  # fmt: skip
    print(f"material       {material.name} at g = {gravity:g} m/s^2, slope {args.slope_deg:g} deg")
    print("sinkage        " + ", ".join(f"{v * 100:.2f}" for v in result.sinkages) + " cm")
    if "sinkage_m_interval" in summary:
        print("  5-95%        " + ", ".join(f"{a * 100:.2f}..{b * 100:.2f}"
                                             for a, b in summary["sinkage_m_interval"]) + " cm")
    print("peak force     " + ", ".join(f"{v:.4g}" for v in result.peak_forces) + " N")
    print("stroke used    " + ", ".join(f"{v * 100:.2f}" for v in result.strokes_used) + " cm")
    state = ("tipped over (" + str(result.tip_reason) + ")" if result.tipped
             else "at rest" if result.at_rest else "moving at the end")  # fmt: skip
    print(f"outcome        {state} at t = {result.end_time:.3g} s, tilt "
          f"{np.degrees(result.final_tilt):.2f} deg")  # fmt: skip
    print(f"peak decel.    {result.peak_deceleration:.4g} m/s^2")
    return 0
