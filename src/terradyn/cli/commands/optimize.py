"""``terradyn optimize``: control depths as continuous variables (differential evolution)."""

from __future__ import annotations

import json

import numpy as np

from terradyn.checks import SolverError
from terradyn.cli.commands._design_options import (
    add_family_options,
    add_intrusion_options,
    add_strict_parser,
    check_design_size,
    family_from_args,
    positive_cm,
    positive_int,
)
from terradyn.cli.errors import CommandError
from terradyn.conventions import CM

#: shapes of the grid evaluated at once (terradyn.design.optimisation)
_GRID_BATCH = 4096


def register(subparsers):
    parser = add_strict_parser(
        subparsers,
        "optimize",
        help="optimise footpad control depths past the grid",
        description=__doc__.splitlines()[0].split(": ", 1)[1],
    )
    add_family_options(parser)
    add_intrusion_options(parser, intrusion_angles_deg="90")
    parser.add_argument(
        "--metric",
        choices=("force", "stress"),
        default="force",
        help="maximise mean Fz (force) or mean Fz / area (stress)",
    )
    parser.add_argument(
        "--area-budget-cm2",
        type=positive_cm("--area-budget-cm2", unit="cm^2", quantity="area"),
        default=None,
        help="largest contact area allowed [cm^2]",
    )
    parser.add_argument("--seed", type=int, default=0, help="optimiser seed (default 0)")
    parser.add_argument(
        "--max-iterations",
        type=positive_int("--max-iterations"),
        default=100,
        help="generations of differential evolution at most (default 100)",
    )
    parser.add_argument(
        "--population-size",
        type=positive_int("--population-size"),
        default=15,
        help="population per free depth, SciPy's popsize (default 15)",
    )
    parser.add_argument(
        "-o", "--output", default=None, metavar="FILE.json", help="also write the result as JSON"
    )
    parser.set_defaults(handler=run)


def run(args):
    from terradyn import materials
    from terradyn.cli.lawarg import material_input
    from terradyn.design import optimize
    from terradyn.io.atomic import write_text_atomic
    from terradyn.io.outputs import check_outputs

    check_outputs({"-o/--output": args.output}, {"--material": material_input(args.material)})
    family = family_from_args(args)
    check_design_size(
        family, args, shapes_at_once=max(args.population_size * family.n_free, _GRID_BATCH)
    )
    material = materials.resolve(args.material, argument="--material")
    budget = None if args.area_budget_cm2 is None else args.area_budget_cm2 * 1e-4
    try:
        result = optimize(
            family,
            material,
            intrusion_angles=tuple(np.radians(args.intrusion_angles_deg)),
            metric=args.metric,
            area_budget=budget,
            max_depth=args.depth_cm * CM,
            n_depths=args.depth_samples,
            seed=args.seed,
            max_iterations=args.max_iterations,
            population_size=args.population_size,
        )
    except SolverError as error:
        if args.area_budget_cm2 is None:
            raise
        raise CommandError(
            f"--area-budget-cm2 {args.area_budget_cm2:g}: {str(error).split(': ', 1)[-1]}"
        ) from None
    unit, scale = ("N", 1.0) if args.metric == "force" else ("kPa", 1e3)
    depths = ", ".join(f"{d / CM:.3f}" for d in result.control_depths)
    grid = ", ".join(f"{d / CM:g}" for d in result.grid_control_depths)
    print(f"material: {material.name} ({material.notes})")
    print(
        f"best: control depths [{depths}] cm, {args.metric} {result.value / scale:.5g} {unit}, "
        f"area {result.area * 1e4:.4g} cm^2"
    )
    print(
        f"best grid shape {result.grid_index}: [{grid}] cm, "
        f"{result.grid_value / scale:.5g} {unit}, area {result.grid_area * 1e4:.4g} cm^2"
    )
    verdict = "beats" if result.beats_grid else "does not beat"
    print(
        f"the optimum {verdict} the grid by {result.improvement * 100:+.3f}% "
        f"({result.evaluations} shape evaluations; {result.message})"
    )
    if args.output is not None:
        record = {
            "metric": result.metric,
            "gammas_deg": [float(g) for g in np.degrees(result.intrusion_angles)],
            "material": material.name,
            "control_depths_cm": (result.control_depths / CM).tolist(),
            "value": result.value,
            "area_m2": result.area,
            "grid_index": result.grid_index,
            "grid_control_depths_cm": (result.grid_control_depths / CM).tolist(),
            "grid_value": result.grid_value,
            "improvement": result.improvement,
            "area_budget_m2": result.area_budget,
            "seed": args.seed,
            "family": family.to_dict(),
        }
        write_text_atomic(args.output, json.dumps(record, indent=2) + "\n")
        print(f"wrote {args.output}")
