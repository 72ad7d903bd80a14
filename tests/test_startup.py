"""``import terradyn`` loads the core only: numba, scipy and matplotlib load on
first use, the other sub-packages on first attribute access."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

SOURCE = str(Path(__file__).resolve().parents[1] / "src")

CODE = """
import sys, terradyn as td
heavy = sorted(name for name in ("numba", "scipy", "matplotlib") if name in sys.modules)
print("heavy", heavy)
entry_points = [td.force_vs_depth, td.simulate, td.design.sweep, td.fitting.compare,
                td.fitting.validation, td.materials.get]
print("callable", [callable(point) for point in entry_points])
print("simulate", td.simulate.__module__, td.simulate.__name__)
print("modules", td.fitting.compare.__name__, td.fitting.validation.__name__)
print("all", sorted(set(td.__all__) - set(dir(td))))
"""


def _run(code):
    environment = dict(os.environ)
    environment["PYTHONPATH"] = os.pathsep.join(
        [SOURCE, *filter(None, [environment.get("PYTHONPATH")])]
    )
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=environment
    )
    assert result.returncode == 0, result.stderr
    return dict(line.split(" ", 1) for line in result.stdout.strip().splitlines())


def test_import_loads_neither_numba_nor_scipy_nor_matplotlib_and_entry_points_resolve():
    lines = _run(CODE)
    assert lines["heavy"] == "[]"
    assert lines["callable"] == "[True, True, True, False, False, True]"
    assert lines["simulate"] == "terradyn.stepping simulate"
    assert lines["modules"] == "terradyn.fitting.compare terradyn.fitting.validation"
    assert lines["all"] == "[]"  # every name of __all__ is listed by dir()


def test_unknown_attribute_names_the_module():
    code = (
        "import terradyn\n"
        "try:\n    terradyn.no_such_thing\n"
        "except AttributeError as error:\n    print('error', error)\n"
    )
    assert _run(code)["error"] == "module 'terradyn' has no attribute 'no_such_thing'"
