"""terradyn.jit: the compiled-code cache follows every kernel source, and a
machine with nowhere to write a cache still runs."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import numpy as np
import pytest

import terradyn as td
from terradyn import jit

PACKAGE = Path(td.__file__).resolve().parent


def test_every_file_with_a_compiled_function_is_fingerprinted():
    # a kernel file missing from KERNEL_SOURCES would keep stale cached code after an edit
    users = {
        path.relative_to(PACKAGE).as_posix()
        for path in PACKAGE.rglob("*.py")
        if re.search(r"^@compiled\b", path.read_text(encoding="utf-8"), re.MULTILINE)
    }
    assert users, "no compiled functions found: the pattern is wrong"
    assert users <= set(jit.KERNEL_SOURCES), sorted(users - set(jit.KERNEL_SOURCES))


def test_an_edit_to_a_helper_changes_the_cache_folder(tmp_path):
    # the fused 2D loop (forces.py) inlines first_order_alpha (laws/fourier_kernel.py): editing the
    # helper alone must move the cache, since numba only watches the caller's file
    for name in jit.KERNEL_SOURCES:
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(PACKAGE / name, tmp_path / name)
    before = jit.fingerprint(tmp_path)
    assert before == jit.fingerprint(PACKAGE)
    helper = tmp_path / "laws" / "fourier_kernel.py"
    helper.write_text(helper.read_text(encoding="utf-8") + "\n# edited\n", encoding="utf-8")
    assert jit.fingerprint(tmp_path) != before
    assert jit.cache_directory() is None or jit.fingerprint(PACKAGE) in str(jit.cache_directory())


def test_no_writable_cache_folder_still_compiles(monkeypatch, tmp_path):
    blocked = tmp_path / "file"
    blocked.write_text("a file, not a folder")
    monkeypatch.setattr(jit, "_candidates", lambda name: [blocked / "cache"])
    jit.cache_directory.cache_clear()
    try:
        assert jit.cache_directory() is None

        @jit.compiled
        def double(values):
            return values * 2.0

        np.testing.assert_array_equal(double(np.arange(3.0)), [0.0, 2.0, 4.0])
    finally:
        jit.cache_directory.cache_clear()


def test_compiled_code_is_saved_in_the_fingerprint_folder():
    folder = jit.cache_directory()
    if folder is None:  # nowhere writable on this machine: nothing to check
        return
    assert jit.fingerprint() in folder.name
    td.element_stresses([[0.0, -1.0]], [[0.0, -1.0]], [0.1], td.materials.get("li2013-generic"))
    saved = {path.name for path in folder.rglob("*.nbi")}
    assert any(name.startswith("forces._first_order_stress_loop") for name in saved), saved
    assert any(name.startswith("conventions") for name in saved), saved


@jit.compiled
def _helper_of_test(value):
    return value + 1.0


@jit.compiled
def _caller_of_test(values):
    total = 0.0
    for value in values:
        total += _helper_of_test(value)
    return total


def test_a_compiled_function_calling_a_compiled_helper_compiles_both_on_first_call():
    # the proxies defer numba; the outer one's first call must hand numba the helper's
    # dispatcher (numba cannot type a proxy), and the module's names become dispatchers
    namespace = globals()
    caller, helper = namespace["_caller_of_test"], namespace["_helper_of_test"]
    assert isinstance(caller, jit._Deferred)
    assert caller(np.arange(3.0)) == 6.0
    assert namespace["_caller_of_test"] is caller.dispatcher
    assert namespace["_helper_of_test"] is helper.dispatcher
    assert not isinstance(helper.dispatcher, jit._Deferred)
    assert helper(1.0) == 2.0


@jit.compiled(inline=True)
def _pair_of_test(value):
    return (value, 2.0 * value)


@jit.compiled
def _sum_of_pairs_of_test(values):
    total = 0.0
    for i in range(values.shape[0]):
        first, second = _pair_of_test(values[i])
        total += first + second
    return total


def test_an_inline_helper_is_compiled_into_its_caller_and_callable_alone():
    assert _sum_of_pairs_of_test(np.arange(4.0)) == 18.0
    helper = globals()["_pair_of_test"]
    assert helper.targetoptions.get("inline") == "always"
    assert helper(1.5) == (1.5, 3.0)


@jit.compiled
def _weighted_sum_of_test(values, weights, out):
    for i in range(values.shape[0]):
        out[0] += values[i] * weights[i]


@jit.compiled
def _fill_of_test(row, value):
    for j in range(row.shape[0]):
        row[j] = value


@jit.compiled
def _fill_rows_of_test(values, out):
    for k in range(out.shape[0]):
        _fill_of_test(out[k], values[k, 0])  # a view of out, written by the helper


@jit.compiled
def _first_column_of_test(values, out):
    for k in range(out.shape[0]):
        row = out[k]  # a view of out by another name: the rule cannot see it written
        row[0] = values[k]


def _read_only(values):
    values = np.array(values, dtype=float)
    values.flags.writeable = False
    return values


def test_read_only_and_writable_inputs_share_one_compiled_signature():
    # numba types read-only arrays apart: without terradyn's rule, these four calls
    # would compile four times (the fused 2D loop was compiled 8 times in the suite)
    assert jit.read_only_arguments(_weighted_sum_of_test._function) == {0, 1}
    values, weights = np.arange(3.0), np.ones(3)
    frozen, fixed = _read_only(values), _read_only(weights)
    for args in [(values, weights), (frozen, weights), (values, fixed), (frozen, fixed)]:
        out = np.zeros(1)
        _weighted_sum_of_test(*args, out)
        assert out[0] == 3.0
    dispatcher = globals()["_weighted_sum_of_test"]
    assert len(dispatcher.signatures) == 1
    assert [t.mutable for t in dispatcher.signatures[0]] == [False, False, True]
    import pickle

    assert pickle.loads(pickle.dumps(dispatcher)) is dispatcher  # by name


def test_an_argument_whose_view_is_written_keeps_its_type():
    # handed to a call: kept as called, by the rule
    assert jit.read_only_arguments(_fill_rows_of_test._function) == {0}
    assert jit.read_only_arguments(_fill_of_test._function) == frozenset()
    out = np.zeros((3, 2))
    _fill_rows_of_test(_read_only([[1.0], [2.0], [3.0]]), out)
    np.testing.assert_array_equal(out, [[1, 1], [2, 2], [3, 3]])
    # written through an alias: the rule misjudges it, numba's typing refuses, and the
    # function is compiled as called
    assert jit.read_only_arguments(_first_column_of_test._function) == {0, 1}
    out = np.zeros((3, 2))
    _first_column_of_test(np.arange(3.0), out)
    np.testing.assert_array_equal(out[:, 0], [0.0, 1.0, 2.0])
    assert [t.mutable for t in globals()["_first_column_of_test"].signatures[0]] == [True, True]


@jit.compiled
def _row_total_of_test(row):
    total = 0.0
    for j in range(row.shape[0]):
        total += row[j]
    return total


@jit.compiled(inputs=("values",))
def _row_totals_of_test(values, out):
    for k in range(values.shape[0]):
        out[k] = _row_total_of_test(values[k])  # a view handed on: an input by declaration


@jit.compiled(inputs=("out",))
def _declared_but_written_of_test(values, out):
    for k in range(values.shape[0]):
        out[k] = values[k]


def test_declared_inputs_compile_once_for_read_only_and_writable_arrays():
    # the rule alone would keep `values` as called (its rows are handed to a call), and
    # a frozen and a writable batch would compile twice, the helper twice with them
    assert jit.read_only_arguments(_row_totals_of_test._function) == frozenset()
    values = np.arange(6.0).reshape(3, 2)
    for batch in (values, _read_only(values)):
        out = np.zeros(3)
        _row_totals_of_test(batch, out)
        np.testing.assert_array_equal(out, [1.0, 5.0, 9.0])
    dispatcher, helper = globals()["_row_totals_of_test"], globals()["_row_total_of_test"]
    assert len(dispatcher.signatures) == 1 and not dispatcher.signatures[0][0].mutable
    # the helper: compiled once with read-only rows, or not at all when the caller's
    # machine code came from the cache
    assert len(helper.signatures) <= 1
    assert all(not signature[0].mutable for signature in helper.signatures)
    # an input declared by mistake and written: compiled as called, still correct
    out = np.zeros(3)
    _declared_but_written_of_test(np.arange(3.0), out)
    np.testing.assert_array_equal(out, [0.0, 1.0, 2.0])


def test_declared_inputs_must_name_arguments():
    misnamed = jit.compiled(inputs=("nothing",))(lambda values: values[0])
    with pytest.raises(ValueError, match="nothing"):
        misnamed(np.zeros(1))
