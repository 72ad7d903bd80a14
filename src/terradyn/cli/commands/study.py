"""``terradyn study``: the footpad design study end to end, on built-in defaults."""

from __future__ import annotations

import sys

from terradyn.cli.commands._design_options import (
    add_scheduler_options,
    add_strict_parser,
    check_scheduler,
    positive_int,
    progress_bar,
    warnings_as_lines,
)


def register(subparsers):
    parser = add_strict_parser(
        subparsers,
        "study",
        help="run the footpad design study (sweeps, findings, optimum, figures, summary)",
        description=__doc__.splitlines()[0].split(": ", 1)[1],
    )
    parser.add_argument(
        "-o",
        "--output",
        default="terradyn-study",
        metavar="DIR",
        help="study folder (default ./terradyn-study)",
    )
    parser.add_argument(
        "--material",
        default="demo-powder",
        help="main law (default demo-powder: SYNTHETIC, not cornstarch)",
    )
    parser.add_argument(
        "--comparison", default="glass-beads", help="comparison law (default glass-beads)"
    )
    parser.add_argument(
        "--workers",
        type=positive_int("--workers"),
        default=1,
        help="local worker processes for the sweeps (default 1)",
    )
    add_scheduler_options(parser)
    parser.add_argument(
        "--top",
        type=positive_int("--top"),
        default=3,
        help="extremes shown at each end (default 3)",
    )
    parser.add_argument("--no-optimize", action="store_true", help="skip the optimisation")
    parser.add_argument(
        "--robustness",
        action="store_true",
        help="also check every finding over interpolant x control levels x law x shadowing "
        "(24 combinations) and the winner along a blend of two laws (about 30 s more)",
    )
    parser.add_argument("--no-progress", action="store_true", help="no progress bars")
    parser.set_defaults(handler=run)


def run(args):
    # the figure process first: its imports (matplotlib, the plotting modules) overlap
    # this process's (the study's modules, about 1 s), and it is ready to draw the laws'
    # figure while the main sweep runs; stopped at once if the study stops early (leaving
    # the block on an error terminates it)
    from terradyn.plotting._process import FigureProcess

    with FigureProcess() as drawer:
        _run(args, drawer)


def _run(args, drawer):
    from terradyn.cli.lawarg import material_input
    from terradyn.design.sweeps import ChunkRecomputedWarning
    from terradyn.io.outputs import check_outputs
    from terradyn.study.runner import run_study

    check_outputs(
        {"-o/--output": args.output},
        {
            "--material": material_input(args.material),
            "--comparison": material_input(args.comparison),
        },
    )

    bars = {}

    def progress(stage, done, total):
        if args.no_progress:
            return
        if stage not in bars:
            bars[stage] = progress_bar(stage)
        bars[stage](done, total)

    from terradyn import materials

    # refused before anything runs, naming the option
    materials.resolve(args.material, argument="--material")
    materials.resolve(args.comparison, argument="--comparison")
    check_scheduler(args.scheduler, timeout=args.scheduler_timeout_s)
    print("terradyn study: running ...", file=sys.stderr)
    with warnings_as_lines(ChunkRecomputedWarning):
        result = run_study(
            args.output,
            material=args.material,
            comparison=args.comparison,
            k=args.top,
            workers=args.workers,
            scheduler=args.scheduler,
            run_optimizer=not args.no_optimize,
            robustness=args.robustness,
            progress=progress,
            figure_process=drawer,  # the figures drawn beside the sweeps and the optimiser
        )
    print(f"wrote {result.table_path}, {result.summary_path}, {result.html_path}")
    print(f"figures: {', '.join(str(p) for p in result.figures.values())}")
    for finding in result.findings:
        print(f"[{finding.status}] {finding.study} -- {finding.ours}")
    print(f"total {result.timings['total_s']:.1f} s")
