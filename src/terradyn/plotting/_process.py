"""Figures drawn by this process and a second one, from one queue of jobs.

A figure job is ``(name, function, args, kwargs)``: ``function`` is the name
of a function of :mod:`terradyn.plotting.design` that returns a figure, saved
as ``<folder>/<name>.png`` by its ``save_figure``.  The same code draws a
figure in either process, so the files are the same.

:class:`FigureProcess` starts a second process (``spawn``: a fresh
interpreter, safe whatever threads this one runs; it imports the core of
terradyn, :mod:`terradyn.plotting.design` and matplotlib, about 0.8 s, and
loads the compiled law sum the law figures use, about 1 s, then takes jobs).
Jobs go into one queue as soon as their data exist
(:meth:`FigureProcess.submit`); the second process takes them one at a time
while this one computes, and :meth:`FigureProcess.wait` makes this process
draw whatever is still queued before waiting for the job the second process
is drawing.  The study submits the figures of its main table right after
the main sweep, so they are drawn during the comparison sweep, the findings
and the optimiser; once those are done, both processes draw.  Jobs are
submitted in the order they should start (the slowest first, so that the
two processes finish together).

The command line uses it; library callers of
:func:`terradyn.study.runner.run_study` draw in their own process unless
they ask (``figure_process=True``), since a spawned process imports the
caller's ``__main__`` module, which a script without an
``if __name__ == "__main__"`` guard would run again.  When the second
process cannot be started or dies, or a job cannot be pickled, its jobs are
drawn here.
"""

from __future__ import annotations

import os
import pickle
import queue
import traceback
from pathlib import Path

__all__ = ["FigureProcess", "FigureProcessError", "draw_figures"]

#: how often [s] wait() looks whether the second process is still alive
_POLL_S = 0.2


def draw_figures(jobs, folder):
    """Draw and save the figures of ``jobs`` into ``folder``; their names."""
    from terradyn.plotting import design as figures_module

    folder = Path(folder)
    for name, function, args, kwargs in jobs:
        figure = getattr(figures_module, function)(*args, **kwargs)
        figures_module.save_figure(figure, folder / f"{name}.png")
    return [name for name, *_ in jobs]


def _serve(jobs, results):
    """The second process: import the plotting stack, then draw each job taken
    from ``jobs`` until None comes, putting ``(number, status, value)`` into
    ``results``.  Ctrl-C is left to the first process, which stops this one."""
    import signal
    import threading

    own_process = threading.current_thread() is threading.main_thread()
    if own_process:
        signal.signal(signal.SIGINT, signal.SIG_IGN)
    from terradyn.plotting import design as figures_module

    figures_module._warm_up()  # the imports that take the time, done ahead
    while True:
        message = jobs.get()
        if message is None:
            if own_process:  # every file is written and every reply sent: skip the
                results.close()  # interpreter's teardown of matplotlib (0.5 s, measured)
                results.join_thread()
                os._exit(0)
            return
        number, payload = message
        try:
            job, folder = pickle.loads(payload)
            reply = (number, "ok", draw_figures([job], folder))
        except BaseException as error:  # sent back and raised in the first process
            reply = (number, "error", (error, traceback.format_exc()))
        try:
            results.put(pickle.dumps(reply))
        except Exception:  # an exception that cannot be pickled: send its text
            results.put(pickle.dumps((number, "error", (None, reply[2][1]))))


class FigureProcessError(RuntimeError):
    """A figure failed in the second process (the message holds its traceback)."""


class FigureProcess:
    """Draw figure jobs in a second process and in this one (module notes).

    ``submit(jobs, folder)`` queues jobs and returns at once; ``wait()`` draws
    the jobs still queued here, waits for the second process's, and returns
    the names drawn since the last ``wait()`` in the order submitted, raising
    a figure's own exception if drawing failed.  Use as a context manager:
    leaving it stops the process.  ``context``: a multiprocessing context
    (default ``spawn``; ``multiprocessing.dummy`` serves the jobs in a thread).
    """

    def __init__(self, *, context=None):
        self._process = None
        self._submitted = {}  # number -> (job, folder), since the last wait()
        self._count = 0
        try:
            import multiprocessing

            if context is None:
                context = multiprocessing.get_context("spawn")
            self._jobs, self._results = context.Queue(), context.Queue()
            self._process = context.Process(target=_serve, args=(self._jobs, self._results))
            self._process.daemon = True
            self._process.start()
        except Exception:  # no second process here: draw in this one
            self._process = None

    def submit(self, jobs, folder):
        """Queue ``jobs`` to be drawn into ``folder``; returns at once."""
        for job in jobs:
            number, self._count = self._count, self._count + 1
            self._submitted[number] = (job, Path(folder))
            if self._process is None:
                continue
            try:
                payload = pickle.dumps((job, Path(folder)))
            except Exception:  # drawn here at wait()
                continue
            self._jobs.put((number, payload))

    def wait(self):
        """Draw what is still queued here, then wait for the second process;
        the names drawn since the last ``wait()``, in the order submitted."""
        submitted, self._submitted = self._submitted, {}
        done = {}
        if self._process is not None:
            while True:  # what the second process has not taken yet
                try:  # a short timeout: the second process may hold the queue's lock a moment
                    number, _ = self._jobs.get(timeout=0.05)
                except queue.Empty:
                    break
                done[number] = _draw_here(submitted[number])
            self._collect(submitted, done)
        for number in sorted(set(submitted) - set(done)):  # no second process, or it died
            done[number] = _draw_here(submitted[number])
        return [done[number] for number in sorted(done)]

    def _collect(self, submitted, done):
        """Results of the second process until every job is done; a job it
        was drawing when it died is left to the caller."""
        while len(done) < len(submitted):
            try:
                number, status, value = pickle.loads(self._results.get(timeout=_POLL_S))
            except queue.Empty:
                if not self._process.is_alive():
                    self._stop(terminate=True)
                    return
                continue
            if status == "ok":
                done[number] = value[0]
                continue
            error, text = value
            if error is None:
                raise FigureProcessError(text)
            raise error from FigureProcessError(text)

    def _stop(self, *, terminate=False):
        process, self._process = self._process, None
        if process is None:
            return
        terminate = terminate and hasattr(process, "terminate")  # a thread ends on None
        if not terminate:
            try:
                self._jobs.put(None)
            except Exception:
                terminate = True
        if not terminate:
            process.join(timeout=10)
        if process.is_alive():
            process.terminate()
            process.join(timeout=5)
        for channel in (self._jobs, self._results):
            close = getattr(channel, "close", None)
            if close is not None:
                close()
            cancel = getattr(channel, "cancel_join_thread", None)
            if cancel is not None and terminate:
                cancel()

    def close(self):
        """Stop the process once it has finished its jobs."""
        self._stop()

    def abort(self):
        """Stop the process now (a job it is drawing is dropped)."""
        self._submitted = {}
        self._stop(terminate=True)

    def __enter__(self):
        return self

    def __exit__(self, kind, value, trace):
        self._stop(terminate=kind is not None)
        return False


def _draw_here(entry):
    job, folder = entry
    return draw_figures([job], folder)[0]
