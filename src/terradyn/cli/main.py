"""Entry point of the ``terradyn`` command.

Each module in :mod:`terradyn.cli.commands` defines ``register(subparsers)``,
which adds one sub-command whose parser sets ``handler=function(args)``.
Only the module of the command being run is imported (``terradyn --help``
imports none): the others appear in the help from the table
:data:`terradyn.cli.commands.COMMANDS`.  A
handler returns an exit code (or None for 0).  Errors a user can cause
(``ValueError``, ``TypeError``, ``FileNotFoundError``, :class:`CommandError`)
are printed as one line and exit with code 2; nothing else is printed.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from terradyn._version import __version__
from terradyn.cli import commands
from terradyn.cli.errors import CommandError

__all__ = ["CommandError", "build_parser", "main"]


def build_parser(command=None):
    """The argument parser.

    Parameters
    ----------
    command : str, optional
        Register only this sub-command's full parser (importing its module);
        the others get a placeholder carrying their help line.  None registers
        every sub-command.
    """
    parser = argparse.ArgumentParser(
        prog="terradyn",
        description="Resistive force theory (RFT) for granular media and dry cohesive powders.",
    )
    parser.add_argument("--version", action="version", version=f"terradyn {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, (module_name, help_line) in commands.COMMANDS.items():
        if command is None or name == command:
            module = importlib.import_module(f"{commands.__name__}.{module_name}")
            module.register(subparsers)
        else:
            subparsers.add_parser(name, help=help_line, add_help=False)
    return parser


def _command_of(argv):
    """The sub-command named in ``argv`` ("" for none): the first token that is
    not an option (the top-level parser has only ``--help`` and ``--version``)."""
    for token in argv:
        if not token.startswith("-"):
            return token
    return ""


def main(argv=None):
    """Run the command line; returns the exit code."""
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = build_parser(_command_of(argv))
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
