"""The CLI's user error and its wording, at the bottom of :mod:`terradyn.cli`
(commands raise :class:`CommandError`, :mod:`terradyn.cli.main` prints it).

:func:`cli_message` rewrites the library's names of arguments and stored
fields into the command line's options (``keep_curves`` -> ``--curves``,
``inertia=True`` -> ``--inertia``), so that a message tells a user of the
command line what to change there.
"""

from __future__ import annotations

import re

__all__ = ["CommandError", "cli_message", "option_of_field"]


class CommandError(Exception):
    """A user error found by a command handler; printed as one line."""


#: fields of a sweep's record (its manifest) -> the option that sets them;
#: a field ``a.b.c`` takes the option of its longest listed prefix
FIELD_OPTIONS = {
    "gammas_rad": "--intrusion-angles-deg",
    "keep_curves": "--curves",
    "max_depth_m": "--depth-cm",
    "n_depths": "--depth-samples",
    "shadowing": "--no-shadowing",
    "material": "--material",
    "family.length_m": "--grid-length-cm",
    "family.depth_m": "--grid-depth-cm",
    "family.columns_m": "--columns-cm",
    "family.levels_m": "--levels-cm",
    "family.pinned_m": "--pin",
    "family.width_m": "--width-cm",
    "family.n_elements": "--elements",
    "chunk_size": "--chunk-size",
    "output": "-o/--output",
}

#: Python arguments named in library messages -> the command line's spelling
ARGUMENT_OPTIONS = {
    "inertia=True": "--inertia",
    "inertia=False": "--no-inertia",
}


def option_of_field(field):
    """The option that sets a stored field (``"keep_curves"`` -> ``"--curves"``);
    the field itself when no option sets it."""
    parts = str(field).split(".")
    for end in range(len(parts), 0, -1):
        option = FIELD_OPTIONS.get(".".join(parts[:end]))
        if option is not None:
            return option
    return str(field)


_DIFFERS = re.compile(r"(differs in )([^)]*)(\))")
_LEADING_FIELD = re.compile(r"^([a-z_]+): ")


def _options_of_list(match):
    fields = [item.strip() for item in match.group(2).split(", ") if item.strip()]
    options = list(dict.fromkeys(option_of_field(field) for field in fields))
    return f"{match.group(1)}{', '.join(options)}{match.group(3)}"


def cli_message(message):
    """``message`` with library field and argument names replaced by options.

    Examples
    --------
    >>> cli_message("output: folder x holds a different sweep (differs in keep_curves)")
    '-o/--output: folder x holds a different sweep (differs in --curves)'
    >>> cli_message("inertia dominates here; consider inertia=True")
    'inertia dominates here; consider --inertia'
    """
    text = _DIFFERS.sub(_options_of_list, str(message))
    leading = _LEADING_FIELD.match(text)
    if leading and leading.group(1) in ("output", "chunk_size"):
        text = FIELD_OPTIONS[leading.group(1)] + text[len(leading.group(1)) :]
    for argument, option in ARGUMENT_OPTIONS.items():
        text = text.replace(argument, option)
    return text
