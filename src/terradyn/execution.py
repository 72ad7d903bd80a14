"""Running independent tasks in this process, in local worker processes, or on
a Dask distributed cluster: the layer that the design sweep (and later the
dynamics) share.  It knows nothing of what the tasks compute.

A task is ``(key, *arguments)``; each runs as ``function(payload, *arguments)``
and its result is handed to ``store(key, result)`` in this process as soon as
it finishes (in completion order, not submission order).  At most two tasks
per worker are in flight, so memory stays bounded whatever the number of
tasks.  Local workers are forked where the platform can (the payload is not
pickled again per task); on Dask the payload is scattered once to every
worker.  Local workers exit when the process that started them dies (even by
``kill -9``): on Linux the kernel sends them SIGKILL (``PR_SET_PDEATHSIG``),
and everywhere a daemon thread in each worker exits it once its parent is
gone.
"""

from __future__ import annotations

import concurrent.futures
import multiprocessing
import os
import signal
import sys
import threading
import time

__all__ = ["run_tasks"]


def run_tasks(function, payload, tasks, store, *, workers=1, scheduler=None):
    """Run ``function(payload, *arguments)`` for every task ``(key, *arguments)``.

    Parameters
    ----------
    function : callable
        A module-level function (it is pickled to reach worker processes).
    payload : object
        The first argument of every call (picklable for workers and Dask).
    tasks : sequence of tuple
        ``(key, *arguments)`` per task.
    store : callable
        ``store(key, result)``, called in this process as each task finishes.
    workers : int
        Local worker processes; 1 runs the tasks here, in order.
    scheduler : str or distributed.Client, optional
        A Dask distributed scheduler address (or a client) to run the tasks on;
        a client made from an address is closed at the end.
    """
    tasks = list(tasks)
    if scheduler is not None:
        _run_dask(function, payload, tasks, store, scheduler)
    elif workers > 1 and len(tasks) > 1:
        _run_processes(function, payload, tasks, store, workers)
    else:
        for key, *arguments in tasks:
            store(key, function(payload, *arguments))


#: how often a worker checks that its parent is alive [s]
PARENT_POLL_INTERVAL = 0.2


def _exit_with_parent(parent):
    """Worker initializer: exit as soon as the process ``parent`` is gone."""
    if sys.platform.startswith("linux"):
        import ctypes

        try:
            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(1, signal.SIGKILL, 0, 0, 0)  # PR_SET_PDEATHSIG = 1
        except (OSError, AttributeError):  # pragma: no cover - no prctl: the thread alone
            pass
    if os.getppid() != parent:  # died before the signal was armed
        os._exit(1)
    threading.Thread(
        target=_watch_parent, args=(parent,), name="terradyn-parent-watch", daemon=True
    ).start()


def _watch_parent(parent):
    while os.getppid() == parent:
        time.sleep(PARENT_POLL_INTERVAL)
    os._exit(1)


def _run_processes(function, payload, tasks, store, workers):
    method = "fork" if "fork" in multiprocessing.get_all_start_methods() else None
    context = multiprocessing.get_context(method)
    with concurrent.futures.ProcessPoolExecutor(
        workers, mp_context=context, initializer=_exit_with_parent, initargs=(os.getpid(),)
    ) as pool:
        pending = {}
        queue = list(tasks)
        limit = 2 * workers  # bounded in-flight results: bounded memory
        while queue or pending:
            while queue and len(pending) < limit:
                key, *arguments = queue.pop(0)
                pending[pool.submit(function, payload, *arguments)] = key
            done, _ = concurrent.futures.wait(
                pending, return_when=concurrent.futures.FIRST_COMPLETED
            )
            for future in done:
                key = pending.pop(future)
                store(key, future.result())


def _run_dask(function, payload, tasks, store, scheduler):
    from distributed import Client, as_completed

    own = not isinstance(scheduler, Client)
    client = Client(scheduler) if own else scheduler
    try:
        nworkers = max(1, len(client.scheduler_info().get("workers", {})))
        limit = 2 * nworkers
        queue = list(tasks)
        payload_future = client.scatter(payload, broadcast=True)
        pending = as_completed()
        key_of = {}

        def submit():
            key, *arguments = queue.pop(0)
            future = client.submit(function, payload_future, *arguments, pure=False)
            key_of[future.key] = key
            pending.add(future)

        for _ in range(min(limit, len(queue))):
            submit()
        for future in pending:
            result = future.result()
            store(key_of.pop(future.key), result)
            future.release()
            if queue:
                submit()
    finally:
        if own:
            client.close()
