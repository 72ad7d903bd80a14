"""Entry point of the ``terradyn`` command.

Each module in :mod:`terradyn.cli.commands` defines ``register(subparsers)``,
which adds one sub-command whose parser sets ``handler=function(args)``.  A
handler returns an exit code (or None for 0).  Errors a user can cause
(``ValueError``, ``TypeError``, ``FileNotFoundError``, :class:`CommandError`)
are printed as one line and exit with code 2; nothing else is printed.
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys

from terradyn._version import __version__
from terradyn.cli import commands
from terradyn.cli.errors import CommandError

__all__ = ["CommandError", "build_parser", "main"]


def build_parser():
    """The argument parser with every sub-command registered."""
    parser = argparse.ArgumentParser(
        prog="terradyn",
        description="Resistive force theory (RFT) for granular media and dry cohesive powders.",
    )
    parser.add_argument("--version", action="version", version=f"terradyn {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    for info in sorted(pkgutil.iter_modules(commands.__path__), key=lambda i: i.name):
        module = importlib.import_module(f"{commands.__name__}.{info.name}")
        if hasattr(module, "register"):
            module.register(subparsers)
    return parser


def main(argv=None):
    """Run the command line; returns the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, "handler", None) is None:
        parser.print_help()
        return 0
    try:
        code = args.handler(args)
    except (CommandError, ValueError, TypeError, FileNotFoundError, IsADirectoryError) as error:
        message = str(error).splitlines()[0] if str(error) else type(error).__name__
        print(f"terradyn: error: {message}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("terradyn: interrupted", file=sys.stderr)
        return 130
    return 0 if code is None else int(code)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
