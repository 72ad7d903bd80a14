"""``terradyn.checks.check_choice``: the one wording of "expected one of" errors."""

from __future__ import annotations

import numpy as np
import pytest

import terradyn as td
from terradyn.checks import check_choice


def test_a_valid_choice_comes_back():
    assert check_choice("pchip", ("cubic", "pchip"), "method") == "pchip"
    assert check_choice("plate", {"plate": 1, "rod-only": 2}, "kind") == "plate"


def test_the_message_names_the_argument_the_choices_in_order_and_what_came():
    with pytest.raises(ValueError) as caught:
        check_choice("linear", ("cubic", "pchip"), "method")
    assert str(caught.value) == "method: expected one of ['cubic', 'pchip'], got 'linear'"
    with pytest.raises(ValueError) as caught:
        check_choice("lbf", ["N", "kN"], "column 'force_lbf'", what="unit")
    assert str(caught.value) == (
        "column 'force_lbf': unknown unit 'lbf'; expected one of ['N', 'kN']"
    )


def test_a_place_and_an_error_class_for_file_errors():
    class FileProblemError(ValueError):
        pass

    with pytest.raises(FileProblemError) as caught:
        check_choice(None, ["a"], "field 'law'", what="law", where="m.json", error=FileProblemError)
    assert str(caught.value) == "m.json: field 'law': unknown law None; expected one of ['a']"


def test_an_array_is_not_a_choice():
    with pytest.raises(ValueError, match=r"name: expected one of \['a', 'b'\], got array"):
        check_choice(np.array(["a", "b"]), ["a", "b"], "name")


def test_the_modules_use_it():
    with pytest.raises(ValueError) as caught:
        td.materials.get("cornstarch")
    names = list(td.materials.names())
    assert str(caught.value) == f"material: unknown name 'cornstarch'; expected one of {names}"
    with pytest.raises(ValueError, match=r"^nan: expected one of \["):
        td.experiments.read(td.experiments.DEMO_PLATES, nan="keep")
