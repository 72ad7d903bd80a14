"""The environment of the benchmarks that time whole ``terradyn`` processes."""

from __future__ import annotations

import os
from pathlib import Path

SOURCE = Path(__file__).resolve().parents[1] / "src"


def installed_environment():
    """``os.environ`` as a user's installation runs: with its bytecode cache
    (some shells of this project's machines set PYTHONDONTWRITEBYTECODE, which
    recompiles every module at every start) and this checkout's ``src`` first
    on ``PYTHONPATH``."""
    environment = dict(os.environ)
    if environment.pop("PYTHONDONTWRITEBYTECODE", None):
        print("(PYTHONDONTWRITEBYTECODE was set; measured without it, as installs run)")
    environment["PYTHONPATH"] = os.pathsep.join(
        [str(SOURCE), *filter(None, [environment.get("PYTHONPATH")])]
    )
    return environment
