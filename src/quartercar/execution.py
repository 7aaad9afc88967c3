"""Running independent cases on every core: a thin layer over :mod:`concurrent.futures`.

Studies and sweeps describe each case as a picklable argument of a top-level function; this module
maps the function over the cases with any :class:`concurrent.futures.Executor` (a local process
pool by default, a ``dask.distributed`` client's executor on a cluster) and shows progress.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import sys
import threading
import warnings
from collections import Counter
from collections.abc import Callable, Iterable
from concurrent.futures import Executor, ProcessPoolExecutor, as_completed
from contextlib import contextmanager, nullcontext

from .errors import InputError

__all__ = [
    "local_executor",
    "single_threaded_worker",
    "map_cases",
    "imap_cases",
    "available_cores",
    "executor_for",
    "dask_executor",
    "warnings_noted",
    "Stopped",
    "StoppablePool",
]


def available_cores() -> int:
    """Cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


class Stopped(KeyboardInterrupt):
    """The run was asked to stop (Ctrl-C or SIGTERM); ``signum`` says which (the exit code is 128 + it)."""

    def __init__(self, signum: int = signal.SIGINT):
        super().__init__(signal.Signals(signum).name)
        self.signum = int(signum)


def single_threaded_worker() -> None:
    """Make this process use one thread for BLAS and FFTs (the pool already uses every core;
    nested threads would only compete: measured 1.03x instead of ~1.9x from 1 to 2 workers).

    A worker process leaves Ctrl-C to its parent (a terminal sends it to the whole process group): the parent
    stops the pool and says so once, where each worker would print its own traceback."""
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.SIG_IGN)
    for name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[name] = "1"
    from threadpoolctl import threadpool_limits

    from .metrics import spectra

    threadpool_limits(1)
    spectra.FFT_WORKERS = 1


class StoppablePool(ProcessPoolExecutor):
    """A process pool that, left by an exception (a stop, an error), ends its workers at once instead of waiting
    for their cases: nothing of ours is left running and the command returns within a second or two."""

    def __exit__(self, exc_type, exc, tb):
        if exc_type is None:
            return super().__exit__(exc_type, exc, tb)
        self.terminate()
        return False

    def terminate(self, grace_s: float = 2.0) -> None:
        processes = list((getattr(self, "_processes", None) or {}).values())
        self.shutdown(wait=False, cancel_futures=True)
        for process in processes:
            if process.is_alive():
                process.terminate()
        for process in processes:
            process.join(grace_s)
            if process.is_alive():  # pragma: no cover - a worker that ignores SIGTERM
                process.kill()
                process.join(grace_s)


def local_executor(workers: int | None = None) -> ProcessPoolExecutor:
    """A process pool of ``workers`` (default: every core), started with ``spawn``, one thread each.

    ``spawn`` (not ``fork``) because the parent may hold threads (BLAS, numba) that a fork would
    copy mid-flight; each worker imports quartercar once and then runs many cases. Left by an exception
    (Ctrl-C, SIGTERM, an error), it ends its workers at once (:class:`StoppablePool`).
    """
    return StoppablePool(
        max_workers=workers or available_cores(),
        mp_context=multiprocessing.get_context("spawn"),
        initializer=single_threaded_worker,
    )


def executor_for(workers: int | None = None):
    """A context with a local process pool of ``workers`` (default: every core), or None (this process) for 1."""
    count = workers or available_cores()
    return local_executor(count) if count > 1 else nullcontext(None)


@contextmanager
def dask_executor(scheduler: str | None = None, workers: int | None = None):
    """A ``dask.distributed`` executor: of the cluster at ``scheduler``, or of a local cluster of ``workers``.

    Workers of a local cluster run one thread each (like :func:`local_executor`). quartercar must be
    installed on a remote cluster's workers; for clusters beyond one machine, secure the connection with
    distributed's TLS settings (``distributed.security.Security``).
    """
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError:
        raise InputError('--executor dask needs Dask: pip install ".[dask]"') from None
    cluster = None
    if scheduler:
        client = Client(scheduler)
    else:
        cluster = LocalCluster(n_workers=workers or None, threads_per_worker=1, processes=True)
        client = Client(cluster)
        client.run(single_threaded_worker)
    executor = client.get_executor()
    try:
        yield executor
    except BaseException:
        # stopped or failed: the cases still queued or running are cancelled; a local cluster is then closed
        # (its worker processes end), a remote one is left running for its other users. Distributed logs each
        # cancelled future it was gathering as an error with its traceback: expected here, and not the user's
        import logging

        for name in ("distributed", "tornado.application"):
            logging.getLogger(name).setLevel(logging.CRITICAL)
        executor.shutdown(wait=False)
        raise
    finally:
        client.close(timeout=5)
        if cluster is not None:
            cluster.close(timeout=5)


def map_cases(
    function: Callable,
    cases: Iterable,
    executor: Executor | None = None,
    progress: bool | None = False,
    description: str = "cases",
) -> list:
    """``[function(case) for case in cases]``, in order, on ``executor`` (None: in this process).

    Parameters
    ----------
    progress : bool or None
        A progress bar with ETA on stderr (None: only when stderr is a terminal).
    """
    cases = list(cases)
    bar = None
    if progress or (progress is None and sys.stderr.isatty()):
        from tqdm import tqdm

        bar = tqdm(total=len(cases), desc=description, unit="case", file=sys.stderr)
    results = [None] * len(cases)
    for i, result in imap_cases(function, cases, executor):
        results[i] = result
        if bar is not None:
            bar.update(1)
    if bar is not None:
        bar.close()
    return results


@contextmanager
def warnings_noted(notes: dict):
    """Collect the warnings of a block into ``notes`` (``{text: runs}``) for a result's record, and warn each
    distinct one once after it (with ``runs``, as :func:`imap_cases` does)."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        yield notes
    categories: dict[str, type[Warning]] = {}
    for w in caught:
        text = str(w.message)
        notes[text] = notes.get(text, 0) + getattr(w.message, "runs", 1)
        categories.setdefault(text, w.category)
    for text, category in categories.items():
        _warn_once(category, text, notes[text])


def _warn_once(category: type[Warning], text: str, runs: int) -> None:
    try:
        warning = category(text)
    except Exception:  # pragma: no cover - a category that takes other arguments
        warning = UserWarning(text)
    warning.runs = runs  # type: ignore[attr-defined]
    warnings.warn(warning, stacklevel=3)


class _WarningsKept:
    """``function(case)`` with the warnings it gives kept, not printed: ``(result, Counter((category, text)))``
    (top level and picklable, so that a worker process or a Dask worker runs it)."""

    def __init__(self, function: Callable):
        self.function = function
        self.__name__ = getattr(function, "__name__", "case")  # how Dask names the tasks

    def __repr__(self) -> str:
        return self.__name__

    def __call__(self, case):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            result = self.function(case)
        return result, Counter((w.category, str(w.message)) for w in caught)


def imap_cases(function: Callable, cases: Iterable, executor: Executor | None = None):
    """Yield ``(index, result)`` as each case finishes (in completion order), so callers can store
    results incrementally. ``executor=None`` runs in this process, in order.

    The cases' warnings are not printed where they arise (a worker would print each once per run): when every
    case has finished, each distinct one is warned once here, in its own category, with the number of runs that
    gave it as its attribute ``runs`` (a run is a case, or one evaluation where a case evaluates many), which the
    command line says once."""
    cases = list(cases)
    kept: Counter = Counter()
    wrapped = _WarningsKept(function)
    if executor is None:
        for i, case in enumerate(cases):
            result, notes = wrapped(case)
            kept.update(notes)
            yield i, result
    else:
        # a stop or a failure leaves this loop: the executor's owner cancels what has not run (StoppablePool,
        # dask_executor); cancelling Dask's mirrored futures here would race its own result callbacks
        futures = {executor.submit(wrapped, case): i for i, case in enumerate(cases)}
        for future in as_completed(futures):
            result, notes = future.result()
            kept.update(notes)
            yield futures[future], result
    for (category, text), runs in kept.items():
        _warn_once(category, text, runs)
