"""The one place terradyn compiles code: :func:`compiled`, a thin wrapper of
:func:`numba.njit`.

Why a compiler at all: the core evaluates a stress law on up to millions of
elements per call, and even fully vectorised NumPy needs some 60 array passes
for the frame, the law and the masks of each element (measured in
``benchmarks/bench_core.py``).  A compiled loop does the same arithmetic in
one pass.  Each compiled function is the only implementation of what it
computes (the trig-free element frame of :mod:`terradyn.conventions`, the
Fourier sum of :mod:`terradyn.laws.fourier_kernel`, the 3D-RFT law in the
fixed frame of :mod:`terradyn.laws.rft3d_kernel`, and the fused stress loops
of :mod:`terradyn.forces` and :mod:`terradyn.evaluator`); the angle-based
definitions they are tested against (``conventions.intrusion_angles``,
``laws.fourier_terms.design_matrix``, ``laws.rft3d_reference.basis`` and
``local_alpha``) stay in NumPy.

Options, and why:

* ``error_model="numpy"``: division by zero gives inf/NaN as NumPy does,
  instead of raising; "NaN in, NaN out" holds as in the rest of the core.
* ``fastmath={"contract"}`` and nothing more: ``a * b + c`` may become one
  fused multiply-add (an IEEE 754 operation, rounded once), which made the 2D
  stress loop 25 % faster (measured); the other fast-math licences (no NaN,
  reassociation) are not given, so NaN tests are not optimised away and
  results equal the plain references of the tests to rounding.
* ``nogil=True``: the kernels can run in threads (Dask's threaded scheduler).
* Caching on disk, so that only the first call on a machine pays the compile
  time (about 2.5 s for all kernels together, measured).  numba invalidates a
  cached function only when *its own* source file changes, but the fused
  loops inline helpers from other modules; so terradyn keeps its cache in a
  folder named after a hash of every file that holds a compiled function
  (:data:`KERNEL_SOURCES`) and of the numba version: any edit to any kernel
  starts a fresh cache.  The folder is the first writable one of
  ``$NUMBA_CACHE_DIR/terradyn-<hash>``, ``terradyn/__pycache__/numba-<hash>``
  and ``<user cache>/terradyn/numba-<hash>``; where none is writable the
  kernels compile in every process instead of failing.  Outdated folders in
  the package's own ``__pycache__`` are removed; the shared ones are not.

Compilation is deferred: :func:`compiled` imports nothing and returns a
light proxy, so that ``import terradyn`` does not load numba (about 0.4 s).
The first call of a proxy imports numba and makes the dispatchers of the
function and of every compiled helper it calls (found through its globals,
transitively), with the options and the cache folder above; it then puts the
dispatchers in place of the proxies in the globals of the package's modules,
so that numba sees dispatchers when it types a function that calls a helper,
and later calls reach the dispatcher directly (a proxy still held elsewhere,
e.g. imported by name before, forwards to it).

One machine code per array layout, whatever the arrays' write flags: numba
types a read-only array (a frozen material's coefficients, an immutable body's
normals) apart from a writable one, and would compile a function once per
combination met (up to 8 of the fused 2D loop in the test suite, 66 signatures
in all, 42 s of compile on a fresh install, measured under load).  An argument
the function only reads (its source indexes it or asks its shape, and does
nothing else with it; an ``a[k]`` handed to a call counts as written, see
:func:`read_only_arguments`) is compiled as read-only, and writable arrays
passed there call the same code (numba converts writable to read-only safely;
the machine code is the same, only the typing differs).  Arguments that are
written, passed on or aliased keep their own types, unless the function
declares them inputs (``compiled(inputs=(...))``): a batch entry that hands
``matrices[k]`` to a per-pose kernel which only reads it, say.  A declared
input that is written after all fails numba's typing, and the function is
then compiled as called.

Literal constants: numba compiles a helper once per literal value it is called
with (``f(a, 0)`` and ``f(a, 10)`` are two compiles, as are ``True`` and
``False``), so the kernels pass values, not literal flags or column numbers,
to helpers that would otherwise be compiled several times.

``NUMBA_DISABLE_JIT=1`` runs the same functions as plain Python (slowly, and
Python raises ``ZeroDivisionError`` where the compiled code gives inf/NaN),
for debugging with pdb.
"""

from __future__ import annotations

import functools
import hashlib
import os
import shutil
import sys
import tempfile
import threading
from pathlib import Path

__all__ = ["KERNEL_SOURCES", "cache_directory", "compiled", "fingerprint", "read_only_arguments"]

#: the package files that hold compiled functions, relative to the package
#: (a test keeps the list complete)
KERNEL_SOURCES = (
    "jit.py",
    "conventions.py",
    "clipping.py",
    "forces.py",
    "laws/fourier_kernel.py",
    "laws/rft3d_kernel.py",
    "binning.py",
    "shadowing3d.py",
    "evaluator.py",
    "integrations/mujoco.py",
    "dynamics/legs.py",
    "dynamics/lander_kernel.py",
    "surface.py",
)

_PACKAGE = Path(__file__).resolve().parent


def fingerprint(root=_PACKAGE):
    """Hash [hex, 16 characters] of the kernel sources under ``root`` and of
    the numba version: the name of the cache folder."""
    import numba

    digest = hashlib.sha256(numba.__version__.encode())
    for name in KERNEL_SOURCES:
        digest.update(name.encode())
        digest.update((Path(root) / name).read_bytes())
    return digest.hexdigest()[:16]


def _candidates(name):
    folders = []
    if os.environ.get("NUMBA_CACHE_DIR"):
        folders.append(Path(os.environ["NUMBA_CACHE_DIR"]) / f"terradyn-{name}")
    folders.append(_PACKAGE / "__pycache__" / f"numba-{name}")
    base = os.environ.get("XDG_CACHE_HOME")
    if not base:
        try:
            base = Path.home() / ".cache"
        except RuntimeError:  # no home directory
            base = None
    if base:
        folders.append(Path(base) / "terradyn" / f"numba-{name}")
    return folders


def _writable(folder):
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError:
        return False
    return True


@functools.cache
def cache_directory():
    """The folder of terradyn's compiled-code cache (module notes), or None
    when no candidate folder is writable.  Older ``numba-*`` folders in the
    package's own ``__pycache__`` (left by edits or upgrades of this very
    install) are removed; shared folders elsewhere are left alone, since other
    installs may use them."""
    name = fingerprint()
    folder = next((folder for folder in _candidates(name) if _writable(folder)), None)
    own = _PACKAGE / "__pycache__"
    if folder is not None and folder.parent == own:
        for old in own.glob("numba-*"):
            if old != folder:
                shutil.rmtree(old, ignore_errors=True)
    return folder


def compiled(function=None, *, inline=False, inputs=()):
    """Compile ``function`` with the project's options (module notes), on its
    first call.

    Parameters
    ----------
    function : callable
        A function of scalars and NumPy arrays that numba can compile.
    inline : bool, optional
        Inline the function into every compiled caller at numba's level
        (``inline="always"``), for small helpers that must become part of
        their callers' loops: LLVM does not inline a helper taking tuples of
        floats by value, and a loop whose body calls one cannot be vectorised
        (module notes of :mod:`terradyn.laws.rft3d_kernel`).  Used as
        ``@compiled(inline=True)``.
    inputs : tuple of str, optional
        Names of arguments to compile as read-only arrays besides those found
        by :func:`read_only_arguments` (module notes): arguments the function
        hands on to helpers that only read them.

    Returns
    -------
    callable
        A proxy that, on its first call, makes the numba dispatcher (and those
        of the compiled helpers ``function`` calls) and then forwards to it;
        the dispatcher compiles on first call per argument types.
    """
    if function is None:
        return functools.partial(compiled, inline=inline, inputs=inputs)
    return _Deferred(function, inline=inline, inputs=inputs)


class _Deferred:
    """A function waiting to be handed to numba (see :func:`compiled`)."""

    def __init__(self, function, *, inline=False, inputs=()):
        functools.update_wrapper(self, function)
        self._function = function
        self._inline = inline
        self._inputs = tuple(inputs)
        self._dispatcher = None

    def __call__(self, *args, **kwargs):
        dispatcher = self._dispatcher
        if dispatcher is None:
            dispatcher = _materialise(self)
        return dispatcher(*args, **kwargs)

    @property
    def dispatcher(self):
        """The numba dispatcher (the plain function under ``NUMBA_DISABLE_JIT``)."""
        return self._dispatcher if self._dispatcher is not None else _materialise(self)

    def __repr__(self):
        state = "pending" if self._dispatcher is None else "ready"
        return f"<compiled function {self.__module__}.{self.__qualname__} ({state})>"


_LOCK = threading.RLock()


def _global_names(code):
    """Every global name ``code`` and the code objects nested in it load."""
    names = set(code.co_names)
    for constant in code.co_consts:
        if hasattr(constant, "co_names"):
            names |= _global_names(constant)
    return names


def _materialise(proxy):
    """Make the dispatchers of ``proxy`` and of the compiled helpers it calls,
    transitively, and put them in place of the proxies in the globals of the
    modules concerned; return the dispatcher of ``proxy``."""
    with _LOCK:
        if proxy._dispatcher is not None:
            return proxy._dispatcher
        pending, stack = {}, [proxy]
        while stack:
            current = stack.pop()
            if id(current) in pending:
                continue
            pending[id(current)] = current
            namespace = current._function.__globals__
            for name in _global_names(current._function.__code__):
                value = namespace.get(name)
                if isinstance(value, _Deferred) and value._dispatcher is None:
                    stack.append(value)
        for current in pending.values():
            current._dispatcher = _compile(
                current._function, inline=current._inline, inputs=current._inputs
            )
        namespaces = {
            id(p._function.__globals__): p._function.__globals__ for p in pending.values()
        }
        for name, module in list(sys.modules.items()):
            if name == "terradyn" or name.startswith("terradyn."):
                namespaces.setdefault(id(module.__dict__), module.__dict__)
        for namespace in namespaces.values():
            for name, value in list(namespace.items()):
                if isinstance(value, _Deferred) and value._dispatcher is not None:
                    namespace[name] = value._dispatcher
        return proxy._dispatcher


def _compile(function, *, inline=False, inputs=()):
    """The numba dispatcher of ``function`` with the project's options and cache."""
    import numba
    from numba.core import config

    options = {"nogil": True, "error_model": "numpy", "fastmath": {"contract"}}
    if inline:
        options["inline"] = "always"
    folder = cache_directory()
    if folder is None:
        return numba.njit(**options)(function)
    # numba picks a function's cache folder when it is decorated: point it at ours
    # for that moment only, so that other users of numba in the process keep theirs
    saved = config.CACHE_DIR
    config.CACHE_DIR = str(folder)
    try:
        return _reading_inputs(numba.njit(cache=True, **options)(function), inputs)
    except RuntimeError:  # numba found no usable cache location after all
        return _reading_inputs(numba.njit(**options)(function), inputs)
    finally:
        config.CACHE_DIR = saved


_ALLOWED_ATTRIBUTES = frozenset({"shape", "size", "ndim", "dtype"})


def read_only_arguments(function):
    """Positions of the arguments ``function`` only reads: in its source each
    use is an indexed load (``a[i]``, ``a[i, 0]``), ``a.shape``, ``a.size``,
    ``a.ndim``, ``a.dtype`` or ``len(a)``.  Anything else (a store, a call
    taking the array or ``a[k]``, an alias, a return) keeps the argument's own
    type.  (A view written after all, as ``row = a[k]; row[0] = 1``, is found
    by numba's typing: the function is then compiled as called.)"""
    import ast
    import inspect
    import textwrap

    try:
        tree = ast.parse(textwrap.dedent(inspect.getsource(function)))
    except (OSError, TypeError, SyntaxError):
        return frozenset()
    definition = next((node for node in ast.walk(tree) if isinstance(node, ast.FunctionDef)), None)
    if definition is None:
        return frozenset()
    names = [argument.arg for argument in definition.args.args]
    parents = {}
    for node in ast.walk(definition):
        for child in ast.iter_child_nodes(node):
            parents[child] = node
    used_otherwise = set()
    for node in ast.walk(definition):
        if not (isinstance(node, ast.Name) and node.id in names):
            continue
        parent = parents.get(node)
        if (
            isinstance(node.ctx, ast.Load)
            and (
                (isinstance(parent, ast.Subscript) and parent.value is node
                 and isinstance(parent.ctx, ast.Load) and not _view_passed_on(parent, parents))
                or (isinstance(parent, ast.Attribute) and parent.attr in _ALLOWED_ATTRIBUTES)
                or (isinstance(parent, ast.Call) and isinstance(parent.func, ast.Name)
                    and parent.func.id == "len" and node in parent.args)
            )
        ):  # fmt: skip
            continue
        used_otherwise.add(node.id)
    return frozenset(i for i, name in enumerate(names) if name not in used_otherwise)


def _view_passed_on(subscript, parents):
    """True if ``subscript`` (``a[k]``: perhaps a view) is handed to a call, which
    may write into it; ``a[i, j]`` counts as an element."""
    import ast

    if isinstance(subscript.slice, ast.Tuple):
        return False
    node, call = subscript, parents.get(subscript)
    while isinstance(call, ast.IfExp):  # f(a[k] if c else b)
        node, call = call, parents.get(call)
    return isinstance(call, ast.Call) and node in call.args


def _reading_inputs(dispatcher, declared=()):
    """``dispatcher`` made to compile its read-only arguments (found, or
    ``declared`` by name) as read-only arrays (module notes), or as it was when
    there are none."""
    import inspect

    names = list(inspect.signature(dispatcher.py_func).parameters)
    unknown = set(declared) - set(names)
    if unknown:
        raise ValueError(f"inputs: {sorted(unknown)} are not arguments of {names}")
    inputs = read_only_arguments(dispatcher.py_func) | {names.index(name) for name in declared}
    if not inputs:
        return dispatcher
    dispatcher.__class__ = _dispatcher_class(type(dispatcher))
    dispatcher._terradyn_inputs = inputs
    return dispatcher


def _module_attribute(module, name):
    """``module.name`` (how a dispatcher of :func:`_dispatcher_class` unpickles)."""
    import importlib

    return getattr(importlib.import_module(module), name)


@functools.cache
def _dispatcher_class(base):
    """A subclass of numba's dispatcher ``base`` whose ``compile`` types the
    read-only arguments as read-only arrays and lets the writable ones call the
    same code."""
    from numba.core import errors, sigutils, types

    class ReadingDispatcher(base):
        def compile(self, sig):
            args, return_type = sigutils.normalize_signature(sig)
            args = tuple(args)
            reading = tuple(
                argument.copy(readonly=True)
                if i in self._terradyn_inputs
                and isinstance(argument, types.Array)
                and argument.mutable
                else argument
                for i, argument in enumerate(args)
            )
            if reading == args:
                return super().compile(sig)
            try:
                entry = super().compile(reading if return_type is None else return_type(*reading))
            except errors.TypingError:  # a view of an argument is written after all
                return super().compile(sig)
            compiled = self.overloads.get(reading)
            try:  # the writable arrays' type codes call the same machine code
                self._insert([a._code for a in args], compiled.entry_point, compiled.objectmode)
            except AttributeError:  # another numba: compile as called
                return super().compile(sig)
            return entry

        def __reduce__(self):  # by name: the class is made at run time
            return _module_attribute, (self.py_func.__module__, self.py_func.__qualname__)

    ReadingDispatcher.__name__ = ReadingDispatcher.__qualname__ = f"Reading{base.__name__}"
    return ReadingDispatcher
