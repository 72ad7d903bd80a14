"""Options shared by the design commands (sweep, optimize, study).

Lengths are in cm and angles in degrees here, at the edge, and converted to
SI on the way in.  Bad values are one-line errors with exit code 2 (the
parsers made by :func:`add_strict_parser` also refuse unknown options that
way).
"""

from __future__ import annotations

import argparse
import contextlib
import sys
import warnings

import numpy as np

from terradyn.conventions import CM

__all__ = [
    "add_family_options",
    "add_intrusion_options",
    "add_strict_parser",
    "family_from_args",
    "progress_bar",
    "warnings_as_lines",
]


class _StrictParser(argparse.ArgumentParser):
    """A sub-command parser whose errors are one line and exit 2."""

    def parse_known_args(self, args=None, namespace=None):
        namespace, extras = super().parse_known_args(args, namespace)
        if extras:
            self.error(f"unrecognized arguments: {' '.join(extras)}")
        return namespace, extras

    def error(self, message):
        sys.stderr.write(f"terradyn: error: {self.prog.split()[-1]}: {message}\n")
        raise SystemExit(2)


def add_strict_parser(subparsers, name, **kwargs):
    """``subparsers.add_parser`` with :class:`_StrictParser` as the class."""
    previous = subparsers._parser_class
    subparsers._parser_class = _StrictParser
    try:
        return subparsers.add_parser(name, **kwargs)
    finally:
        subparsers._parser_class = previous


def _number_list(text, name):
    try:
        values = [float(part) for part in str(text).replace(" ", "").split(",") if part]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected comma-separated numbers, got {text!r}"
        ) from None
    if not values or not np.all(np.isfinite(values)):
        raise argparse.ArgumentTypeError(f"expected finite numbers, got {text!r}")
    return values


def angle_list(text):
    """``"20,45,90"`` -> [20.0, 45.0, 90.0], each in [-90, 90] deg."""
    values = _number_list(text, "--intrusion-angles-deg")
    bad = [v for v in values if abs(v) > 90]
    if bad:
        raise argparse.ArgumentTypeError(f"expected intrusion angles in [-90, 90] deg, got {bad}")
    return values


def positive_cm(name, *, unit="cm", quantity="length"):
    def parse(text):
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number [{unit}], got {text!r}") from None
        if not np.isfinite(value) or value <= 0:
            raise argparse.ArgumentTypeError(f"expected a positive {quantity} [{unit}], got {text}")
        return value

    return parse


def cm_list(name):
    def parse(text):
        values = _number_list(text, name)
        if any(v <= 0 for v in values):
            raise argparse.ArgumentTypeError(f"expected positive lengths [cm], got {text}")
        return values

    return parse


def pin(text):
    """``"3:1.5"`` -> (3.0, 1.5): column x [cm] and depth [cm]."""
    try:
        x, depth = (float(p) for p in str(text).split(":"))
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected X_CM:DEPTH_CM such as 3:1.5, got {text!r}"
        ) from None
    return x, depth


def positive_int(name):
    def parse(text):
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
        if value < 1:
            raise argparse.ArgumentTypeError(f"expected a positive integer, got {value}")
        return value

    return parse


def add_family_options(parser):
    """Options of a footpad family (defaults: the study's family)."""
    group = parser.add_argument_group("footpad family (defaults: the powder study's 7776 shapes)")
    group.add_argument(
        "--grid-length-cm",
        type=positive_cm("--grid-length-cm"),
        default=6.0,
        help="length of the top edge / grid [cm] (default 6)",
    )
    group.add_argument(
        "--grid-depth-cm",
        type=positive_cm("--grid-depth-cm"),
        default=3.0,
        help="depth of the grid [cm] (default 3)",
    )
    group.add_argument(
        "--columns-cm",
        type=cm_list("--columns-cm"),
        default=[1, 2, 3, 4, 5],
        help="x of the interior control columns [cm] (default 1,2,3,4,5)",
    )
    group.add_argument(
        "--levels-cm",
        type=cm_list("--levels-cm"),
        default=[0.5, 1.0, 1.5, 2.0, 2.5, 3.0],
        help="depths a free column may take [cm] (default 0.5,1,...,3)",
    )
    group.add_argument(
        "--pin",
        type=pin,
        action="append",
        default=[],
        metavar="X_CM:DEPTH_CM",
        help="hold the column at X_CM at DEPTH_CM (repeatable)",
    )
    group.add_argument(
        "--width-cm",
        type=positive_cm("--width-cm"),
        default=1.0,
        help="out-of-plane width [cm] (default 1)",
    )
    group.add_argument(
        "--elements",
        type=positive_int("--elements"),
        default=64,
        help="elements along the bottom curve (default 64)",
    )


def family_from_args(args):
    """The :class:`~terradyn.design.FootpadFamily` of the parsed options."""
    from terradyn.design import FootpadFamily

    return FootpadFamily(
        length=args.grid_length_cm * CM,
        depth=args.grid_depth_cm * CM,
        columns=tuple(x * CM for x in args.columns_cm),
        levels=tuple(d * CM for d in args.levels_cm),
        pinned=tuple((x * CM, d * CM) for x, d in args.pin),
        width=args.width_cm * CM,
        n_elements=args.elements,
    )


def add_intrusion_options(parser, *, intrusion_angles_deg="20,45,90"):
    """Angles, final depth, depth samples and the law."""
    parser.add_argument(
        "--intrusion-angles-deg",
        type=angle_list,
        default=angle_list(intrusion_angles_deg),
        help=f"intrusion angles [deg], comma-separated (default {intrusion_angles_deg}); a "
        "list that starts with a negative angle is written --intrusion-angles-deg=-30,45",
    )
    parser.add_argument(
        "--depth-cm",
        type=positive_cm("--depth-cm"),
        default=5.0,
        help="final depth of the lowest point [cm] (default 5)",
    )
    parser.add_argument(
        "--depth-samples",
        type=positive_int("--depth-samples"),
        default=101,
        help="depth samples from 0 to the final depth (default 101)",
    )
    parser.add_argument(
        "--material",
        default="demo-powder",
        help="material preset or JSON file (default demo-powder, SYNTHETIC)",
    )


@contextlib.contextmanager
def warnings_as_lines(*categories):
    """Print each warning as it comes as one line ``terradyn: warning: ...`` on stderr
    (a recomputed sweep chunk, for example), not Python's two-line form; warnings
    of ``categories`` are always shown."""

    def show(message, category, filename, lineno, file=None, line=None):
        text = str(message).splitlines()[0] if str(message) else category.__name__
        print(f"terradyn: warning: {text}", file=sys.stderr)

    with warnings.catch_warnings():
        warnings.showwarning = show
        for category in categories:
            warnings.simplefilter("always", category)
        yield


def progress_bar(label):
    """A ``progress(done, total)`` callback drawing a tqdm bar on stderr."""
    from tqdm import tqdm

    state = {}

    def update(done, total):
        bar = state.get("bar")
        if bar is None:
            bar = state["bar"] = tqdm(
                total=total,
                desc=label,
                unit="chunk",
                file=sys.stderr,
                initial=done,
                mininterval=0.2,
            )
        else:
            bar.update(done - bar.n)
        if done >= total:
            bar.close()

    return update
