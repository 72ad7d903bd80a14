"""Entry point of the ``terradyn`` command.

Each module in :mod:`terradyn.cli.commands` defines ``register(subparsers)``,
which adds one sub-command whose parser sets ``handler=function(args)``.
Only the module of the command being run is imported (``terradyn --help``
imports none): the others appear in the help from the table
:data:`terradyn.cli.commands.COMMANDS`.  A
handler returns an exit code (or None for 0).  Errors a user can cause
(``ValueError``, ``TypeError``, ``FileNotFoundError``, :class:`CommandError`)
are printed as one line and exit with code 2; nothing else is printed
(:func:`main` lists the failures it catches).
"""

from __future__ import annotations

import contextlib
import importlib
import os
import sys

from terradyn._version import __version__
from terradyn.checks import SolverError
from terradyn.cli import commands
from terradyn.cli.errors import CommandError, cli_message
from terradyn.cli.options import (
    OneLineParser,
    add_memory_budget_option,
    check_finite_numbers,
    join_negative_values,
)
from terradyn.memory import BUDGET_VARIABLE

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
    parser = OneLineParser(
        prog="terradyn",
        description="Resistive force theory (RFT) for granular media and dry cohesive powders.",
    )
    parser.add_argument("--version", action="version", version=f"terradyn {__version__}")
    subparsers = parser.add_subparsers(
        dest="command", metavar="COMMAND", parser_class=OneLineParser
    )
    for name, (module_name, help_line) in commands.COMMANDS.items():
        if command is None or name == command:
            module = importlib.import_module(f"{commands.__name__}.{module_name}")
            module.register(subparsers)
            if name in commands.SIZED_COMMANDS:
                add_memory_budget_option(subparsers.choices[name])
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


def _os_message(error):
    """One line for an ``OSError``: the path(s) it names and the reason."""
    reason = error.strerror or str(error) or type(error).__name__
    paths = [str(p) for p in (error.filename, error.filename2) if p is not None]
    if not paths:
        return str(error) or reason
    return f"{' -> '.join(paths)}: {reason}"


def _one_line(error):
    text = str(error)
    message = text.splitlines()[0] if text.strip() else type(error).__name__
    return cli_message(message)


@contextlib.contextmanager
def _memory_budget(args):
    """Set the memory budget of ``--memory-budget-gb`` for this run (and for the
    worker processes it starts, which inherit the environment)."""
    budget = getattr(args, "memory_budget_gb", None)
    if budget is None:
        yield
        return
    previous = os.environ.get(BUDGET_VARIABLE)
    os.environ[BUDGET_VARIABLE] = repr(float(budget))
    try:
        yield
    finally:
        if previous is None:
            os.environ.pop(BUDGET_VARIABLE, None)
        else:
            os.environ[BUDGET_VARIABLE] = previous


def _quiet_broken_pipe():
    """The reader of stdout went away (``terradyn materials | head -1``): point
    stdout at devnull so that the final flush at exit does not fail again (the
    recipe of the Python documentation, "Note on SIGPIPE")."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):  # stdout is not a real file (tests)
        pass


def main(argv=None):
    """Run the command line; returns the exit code.

    Every expected failure is one line on stderr, ``terradyn: error: ...``,
    naming the option or file, with exit code 2: a bad option or value, a bad
    input file, a size over the memory budget, an operating-system error
    (``OSError``: missing, unreadable or unwritable path, full disk, unreachable
    scheduler), ``MemoryError``, ``RecursionError`` and a solver that failed
    (:class:`terradyn.checks.SolverError`).  Ctrl-C exits with 130; a closed
    output pipe (``| head``) ends the run quietly with exit code 1.
    """
    argv = sys.argv[1:] if argv is None else list(argv)
    command = _command_of(argv)
    parser = build_parser(command)
    try:
        args = parser.parse_args(join_negative_values(parser, argv, command))
        check_finite_numbers(parser, command, args)
    except SystemExit as stop:  # a parse error (one line, printed) or --help / --version
        return 0 if stop.code is None else stop.code
    if getattr(args, "handler", None) is None:
        parser.print_help()
        return 0
    prefix = "terradyn: error: "
    try:
        with _memory_budget(args):
            code = args.handler(args)
    except KeyboardInterrupt:
        print("terradyn: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        _quiet_broken_pipe()
        return 1
    except (CommandError, ValueError, TypeError, SolverError) as error:
        message = _one_line(error)
    except OSError as error:
        message = cli_message(_os_message(error).splitlines()[0])
    except MemoryError:
        message = (
            f"{command}: out of memory; use smaller sizes (the memory budget, "
            "--memory-budget-gb, is checked for the sizes it knows)"
        )
    except RecursionError:
        message = f"{command}: input nested too deeply (recursion limit reached)"
    else:
        return 0 if code is None else int(code)
    print(prefix + message, file=sys.stderr)
    return 2


def entry_point():
    """The ``terradyn`` program (the console script and ``python -m
    terradyn``): :func:`main` on the process's arguments, then the heap
    frozen for the interpreter's exit.

    ``gc.freeze()`` moves every object to the collector's permanent
    generation, so the collections the interpreter runs as it shuts down do
    not walk the heap of numba, matplotlib and pyarrow once more: the exit of
    ``terradyn study`` (from the return of :func:`main` to the end of the
    process) took 0.52-0.57 s without and 0.06-0.08 s with it (measured, two
    runs each).  Nothing is skipped: exit handlers run, files are closed and
    flushed, and every output was written before (all writes are atomic).
    Only here, at the end of a process: :func:`main` called from Python
    (tests, notebooks) leaves the collector alone.
    """
    import gc

    code = main()
    gc.freeze()
    return code


if __name__ == "__main__":  # pragma: no cover
    sys.exit(entry_point())
