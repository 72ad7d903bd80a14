"""Reading text and JSON inputs strictly: UTF-8 (a byte-order mark accepted),
every refusal naming the file.

``json`` lets a key given twice in one object pass (the last one wins) and
reads ``NaN`` and ``Infinity``; :func:`loads_strict` refuses both, and JSON
nested too deeply to read, with one error naming the source.
"""

from __future__ import annotations

import json
from pathlib import Path

__all__ = ["loads_strict", "read_text_strict"]


def read_text_strict(path, *, error=ValueError):
    """The text of a UTF-8 file, a leading byte-order mark (BOM) dropped.

    Parameters
    ----------
    path : path-like
    error : type, optional
        The exception class (a ``ValueError`` subclass) of the refusal.

    Raises
    ------
    error
        ``"<path>: not a UTF-8 text file (byte 0x.. at offset n)"``.
    OSError
        If the file cannot be read.
    """
    path = Path(path)
    data = path.read_bytes()
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as failure:
        raise error(
            f"{path}: not a UTF-8 text file (byte 0x{data[failure.start]:02x} at offset "
            f"{failure.start})"
        ) from None


def loads_strict(text, *, source="JSON", error=ValueError, constants=False):
    """``json.loads`` that refuses duplicate keys, ``NaN``/``Infinity`` and
    nesting too deep to read.

    Parameters
    ----------
    text : str
    source : str
        The file (or other source) named in the message.
    error : type, optional
        The exception class (a ``ValueError`` subclass) of the refusal.
    constants : bool, optional
        Read ``NaN`` and ``Infinity`` as floats (for a caller that refuses
        them itself, naming the field).

    Raises
    ------
    error
        ``"<source>: ..."``.

    Examples
    --------
    >>> loads_strict('{"a": 1}')
    {'a': 1}
    >>> loads_strict('{"a": 1, "a": 2}', source="x.json")
    Traceback (most recent call last):
    ...
    ValueError: x.json: key 'a' appears twice in one object; expected each key once
    """

    def pairs(items):
        result = {}
        for key, value in items:
            if key in result:
                raise error(f"{source}: key {key!r} appears twice in one object; "
                            "expected each key once")  # fmt: skip
            result[key] = value
        return result

    def constant(name):
        raise error(f"{source}: {name} is not a JSON number; expected a finite number")

    try:
        hook = None if constants else constant
        return json.loads(text, object_pairs_hook=pairs, parse_constant=hook)
    except json.JSONDecodeError as failure:
        raise error(f"{source}: not valid JSON ({failure.msg} at line {failure.lineno})") from None
    except RecursionError:
        raise error(f"{source}: JSON nested too deeply to read") from None
