"""terradyn.jit: the compiled-code cache follows every kernel source, and a
machine with nowhere to write a cache still runs."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import numpy as np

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
