"""Executors of a batch: a local process pool, or an existing ``dask.distributed`` cluster.

Both run the same pure task function on the same arguments and yield results as they
complete, keeping only a bounded number of tasks in flight (so the driver never holds
more than a few results at once). No scheduling of our own: the pool is
:class:`concurrent.futures.ProcessPoolExecutor`, the cluster is whatever
``distributed.Client(address)`` reaches (a ``dask scheduler``, a ``dask-jobqueue``
SLURM/PBS cluster, a ``LocalCluster``).
"""

from __future__ import annotations

import concurrent.futures as cf
import multiprocessing
import os
import re
import time
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any, TypeVar

from roadvib.errors import ParameterError, RoadvibError

if TYPE_CHECKING:
    from distributed import Client
    from distributed.deploy.cluster import Cluster

__all__ = ["SchedulerLostError", "connect_dask", "default_workers", "run_dask", "run_local", "run_tasks"]

T = TypeVar("T")
R = TypeVar("R")


def default_workers() -> int:
    """Number of CPUs this process may use (at least 1)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def _die_with_parent(parent_pid: int) -> None:
    """Worker initializer: end this process when the driver ``parent_pid`` ends.

    On Linux the kernel sends SIGKILL at the parent's death (``prctl(PR_SET_PDEATHSIG)``);
    everywhere a daemon thread also checks once a second that the parent is still there
    (a driver killed with ``kill -9`` cannot shut its pool down itself).
    """
    import signal
    import sys
    import threading
    import time

    if sys.platform.startswith("linux"):
        import ctypes

        try:
            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(1, int(signal.SIGKILL), 0, 0, 0)  # PR_SET_PDEATHSIG = 1
        except (OSError, AttributeError):  # pragma: no cover - no prctl: the thread remains
            pass
    if os.getppid() != parent_pid:  # the driver died before prctl took effect
        os._exit(1)

    def watch() -> None:
        while True:
            time.sleep(1.0)
            if os.getppid() != parent_pid:
                os._exit(1)

    threading.Thread(target=watch, name="roadvib-parent-watch", daemon=True).start()


def _exit_without_teardown() -> None:
    """``atexit`` hook of a pool worker: leave at once with ``os._exit(0)``.

    When the pool shuts down, a spawned worker returns from its loop (its results sent,
    its queues flushed by :mod:`multiprocessing`, no file of its own open) and then
    ``sys.exit`` tears the interpreter down, module by module: 0.5-1 s with numba, llvmlite
    and scipy loaded, during which :meth:`ProcessPoolExecutor.shutdown` waits (measured:
    0.5-1.1 s at the end of every batch, i.e. 2-4 ms per file of a 500-file run on 2
    workers). Registered last, this hook runs first and skips that teardown.
    """
    os._exit(0)


def _init_worker(parent_pid: int) -> None:
    """Initializer of a pool worker: :func:`_die_with_parent`, and
    :func:`_exit_without_teardown` at its end."""
    import atexit

    _die_with_parent(parent_pid)
    atexit.register(_exit_without_teardown)


#: Environment of the pool's worker processes: one thread per BLAS / OpenMP library, as
#: dask's nanny gives its workers (``distributed.nanny.pre-spawn-environ``): each worker is
#: one process meant for one CPU, and the pool and a cluster then run a file the same way.
#: A value the user set is kept.
WORKER_ENVIRONMENT = {"OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}


@contextmanager
def _worker_environment() -> Iterator[None]:
    """Within the block, processes started get :data:`WORKER_ENVIRONMENT` (this process's
    own libraries are loaded already: only its children see it)."""
    added = {k: v for k, v in WORKER_ENVIRONMENT.items() if k not in os.environ}
    os.environ.update(added)
    try:
        yield
    finally:
        for k in added:
            os.environ.pop(k, None)


def _kill_pool(pool: cf.ProcessPoolExecutor) -> None:
    """Cancel what is pending and kill the worker processes now (not after their tasks)."""
    pool.shutdown(wait=False, cancel_futures=True)
    procs = getattr(pool, "_processes", None) or {}  # private, but the only handle on them
    for proc in list(procs.values()):
        try:
            proc.kill()
        except (OSError, ValueError):  # pragma: no cover - already gone
            pass
    for proc in list(procs.values()):
        proc.join(5)


def run_local(
    fn: Callable[..., R], items: Iterable[T], *, workers: int, args: tuple[Any, ...] = (),
    in_flight: int | None = None, on_error: Callable[[T, BaseException], R] | None = None,
) -> Iterator[R]:
    """``fn(item, *args)`` for every item, in a pool of ``workers`` processes (``1``: in this
    process, no pool), yielding results in completion order.

    Workers are started with the ``spawn`` method (no inherited threads or locks) and end
    with the driver: on Linux by a parent-death signal, elsewhere within a second (see
    :func:`_die_with_parent`), and skip the interpreter's teardown when the pool shuts down
    (:func:`_exit_without_teardown`); when the driver stops iterating through an exception
    (``KeyboardInterrupt``, ``SystemExit`` from SIGTERM), the workers are killed at once.
    When a task raises, or its worker process dies, ``on_error(item, exception)`` gives its
    result (without it the exception propagates); a dead worker breaks the pool, so every
    task pending in it then fails too, and the remaining items go to a new pool. The
    workers run with one BLAS/OpenMP thread each (:data:`WORKER_ENVIRONMENT`).
    """
    if workers < 1:
        raise ParameterError("--workers", f"must be >= 1, got {workers}")
    if workers == 1:
        for item in items:
            yield fn(item, *args)
        return
    with _worker_environment():  # the workers start as the first tasks are submitted
        yield from _run_pool(fn, items, workers=workers, args=args, in_flight=in_flight,
                             on_error=on_error)


def _run_pool(
    fn: Callable[..., R], items: Iterable[T], *, workers: int, args: tuple[Any, ...],
    in_flight: int | None, on_error: Callable[[T, BaseException], R] | None,
) -> Iterator[R]:
    """The pool of :func:`run_local` (``workers >= 2``)."""
    limit = in_flight or 4 * workers
    ctx = multiprocessing.get_context("spawn")

    def new_pool() -> cf.ProcessPoolExecutor:
        return cf.ProcessPoolExecutor(max_workers=workers, mp_context=ctx,
                                      initializer=_init_worker, initargs=(os.getpid(),))

    pool = new_pool()
    pending: dict[cf.Future[R], T] = {}

    def collect(f: cf.Future[R]) -> R:
        item = pending.pop(f)
        try:
            return f.result()
        except Exception as exc:
            if on_error is None:
                raise
            return on_error(item, exc)

    def submit(item: T) -> None:
        nonlocal pool
        try:
            pending[pool.submit(fn, item, *args)] = item
        except BrokenProcessPool:  # a worker died: its pending tasks fail, the rest go on
            if on_error is None:
                raise
            _kill_pool(pool)
            pool = new_pool()
            pending[pool.submit(fn, item, *args)] = item

    try:
        for item in items:
            submit(item)
            if len(pending) >= limit:
                done, _ = cf.wait(pending, return_when=cf.FIRST_COMPLETED)
                for f in done:
                    yield collect(f)
        for f in cf.as_completed(list(pending)):
            yield collect(f)
    except BaseException:
        _kill_pool(pool)
        raise
    finally:  # also when the consumer closes the generator early
        if pending:
            _kill_pool(pool)
        pool.shutdown(wait=True)


class SchedulerLostError(RoadvibError):
    """The dask scheduler went away (or the client lost it) in the middle of a batch."""


_ADDRESS = re.compile(r"^(?:(?:tcp|tls|ws|wss|ucx|inproc)://)?(?:\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9_.\-]+)"
                      r"(?::\d{1,5})?$")


def connect_dask(address: str | Cluster, *, timeout_s: float = 10.0) -> Client:
    """A ``distributed.Client`` on ``address``, connected within ``timeout_s`` seconds.

    Parameters
    ----------
    address
        ``"tcp://HOST:PORT"`` (also ``HOST:PORT``, ``tls://``, ``ws://``…), or a cluster
        object (``LocalCluster``, a ``dask-jobqueue`` cluster).
    timeout_s
        Seconds to wait for the scheduler, s.

    Raises
    ------
    ParameterError
        ``--scheduler``: not an address, dask.distributed missing, or nobody answering.
    """
    try:
        from distributed import Client
    except ImportError:  # pragma: no cover - depends on the install
        raise ParameterError(
            "--scheduler", "needs dask.distributed: pip install 'roadvib[batch]'"
        ) from None
    if isinstance(address, str) and not _ADDRESS.match(address.strip()):
        raise ParameterError("--scheduler", f"{address!r} is not a scheduler address "
                             "(give tcp://HOST:PORT, e.g. tcp://scheduler-host:8786)")
    if not timeout_s > 0:
        raise ParameterError("--scheduler-timeout", f"must be > 0 s, got {timeout_s!r}")
    where = address.strip() if isinstance(address, str) else address
    try:
        return Client(where, set_as_default=False, timeout=timeout_s)
    except (OSError, TimeoutError, ValueError) as exc:
        reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise ParameterError(
            "--scheduler", f"cannot reach the dask scheduler {address} within {timeout_s:g} s ({reason})"
        ) from None


def run_dask(
    fn: Callable[..., R], items: Iterable[T], *, client: Client, args: tuple[Any, ...] = (),
    in_flight: int | None = None, on_error: Callable[[T, BaseException], R] | None = None,
    lost_after_s: float = 10.0, poll_s: float = 0.5,
) -> Iterator[R]:
    """``fn(item, *args)`` for every item on the cluster of ``client`` (see
    :func:`connect_dask`), yielding results in completion order; closes the client at the end.
    ``args`` are scattered to every worker once (``client.scatter(..., broadcast=True)``)
    and each task refers to them.

    Parameters
    ----------
    in_flight
        Tasks submitted ahead (default: 4 per worker thread, at least 8).
    on_error
        ``on_error(item, exception)`` gives the result of a task that raised or whose
        worker died (dask's ``KilledWorker`` after its retries); else the exception propagates.
    lost_after_s
        When the client has been cut off from the scheduler this long (s), or the
        scheduler cancelled our tasks on its way down, :class:`SchedulerLostError` is raised;
        the results yielded before it are complete.
    poll_s
        How often the connection is checked while waiting for results, s.
    """
    import threading

    from distributed.comm.core import CommClosedError

    try:
        limit = in_flight or max(8, 4 * sum(client.nthreads().values()))
        it = iter(items)
        try:  # the shared arguments (the configuration) go to the workers once, not per task
            args = tuple(client.scatter(a, broadcast=True, hash=False) for a in args)
        except Exception as exc:
            raise SchedulerLostError(f"lost the dask scheduler {getattr(client.scheduler, 'address', '?')}: "
                                     f"{type(exc).__name__}: {exc}") from None
        pending: dict[Any, T] = {}
        lost_since: float | None = None
        woken = threading.Event()

        def lost(why: str) -> SchedulerLostError:
            return SchedulerLostError(f"lost the dask scheduler {getattr(client.scheduler, 'address', '?')}: "
                                      f"{why.strip().splitlines()[0] if why.strip() else why}")

        def submit(item: T) -> None:
            try:
                fut = client.submit(fn, item, *args, pure=False)
            except Exception as exc:  # ClosedClientError, CommClosedError …
                raise lost(f"{type(exc).__name__}: {exc}") from None
            pending[fut] = item
            fut.add_done_callback(lambda _: woken.set())

        for item in it:
            submit(item)
            if len(pending) >= limit:
                break
        while pending:
            woken.wait(poll_s)
            woken.clear()
            done = [f for f in pending if f.done()]
            if not done:
                if client.status == "running":
                    lost_since = None
                elif lost_since is None:
                    lost_since = time.monotonic()
                elif time.monotonic() - lost_since > lost_after_s:
                    raise lost(f"no connection for {lost_after_s:g} s")
                continue
            for fut in done:
                if fut.status == "cancelled":  # we never cancel: the scheduler went away
                    raise lost("it cancelled the running tasks")
            for fut in done:
                item = pending.pop(fut)
                try:
                    result = fut.result()
                except Exception as exc:
                    if isinstance(exc, CommClosedError) or client.status != "running":
                        # the result could not be fetched: the scheduler is going, not the task
                        raise lost(f"{type(exc).__name__}: {exc}") from None
                    if on_error is None:
                        raise
                    result = on_error(item, exc)
                fut.release()
                nxt = next(it, None)
                if nxt is not None:
                    submit(nxt)
                yield result
    finally:
        try:
            client.close(timeout=2)
        except Exception:
            pass


def run_tasks(
    fn: Callable[..., R], items: Iterable[T], *, workers: int | None = None,
    client: Client | None = None, args: tuple[Any, ...] = (),
    on_error: Callable[[T, BaseException], R] | None = None, lost_after_s: float = 10.0,
) -> Iterator[R]:
    """Run on the dask cluster of ``client`` (:func:`connect_dask`) when given, else on a
    local pool of ``workers`` processes (default: the CPUs available); see :func:`run_local`
    and :func:`run_dask` for ``on_error`` and ``lost_after_s``."""
    if client is not None:
        return run_dask(fn, items, client=client, args=args, on_error=on_error,
                        lost_after_s=lost_after_s)
    return run_local(fn, items, workers=workers or default_workers(), args=args,
                     on_error=on_error)
