"""Worker threads of the residual and of the plane factorisations.

Numpy releases the GIL inside its ufuncs, so the face chunks of one direction (which write
disjoint cells, :mod:`cfd.solver.faces`) can run on a few threads with the same operations in
the same order for each cell: the residual does not depend on the thread count, bit for bit.
One process-wide pool per size is shared by every :class:`cfd.solver.system.FlowSystem` and
:class:`cfd.solver.planes.GroupedLU`.

The BLAS of numpy (OpenBLAS) runs its own threads; :func:`blas_threads` limits them while
the solver iterates.  On a machine whose cores are shared with other jobs a multithreaded
level-1/2 BLAS call waits for a time slice on the second core: measured with other jobs
running on the 2-vCPU development machine, ``np.linalg.norm`` of 57 344 numbers took
170-880 us with 2 BLAS threads and 17-56 us with one, the Gram-Schmidt products of GMRES
(21 x 294 000) 43-50 ms against 24 ms.
"""
from __future__ import annotations

import contextlib
import itertools
import os
import threading
from concurrent.futures import ThreadPoolExecutor

_POOLS = {}
_POOLS_LOCK = threading.Lock()


def default_threads():
    """Cores this process may run on (``os.sched_getaffinity``, else ``os.cpu_count()``, else 1)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return os.cpu_count() or 1


def blas_threads(n):
    """Context manager limiting the BLAS threads to ``n`` (threadpoolctl; a no-op without it)."""
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:                  # pragma: no cover - threadpoolctl is a declared dependency
        return contextlib.nullcontext()
    return threadpool_limits(limits=max(1, int(n)), user_api="blas")


def thread_pool(n):
    """A process-wide pool of ``n`` worker threads (shared by all systems)."""
    with _POOLS_LOCK:
        p = _POOLS.get(n)
        if p is None:
            p = _POOLS[n] = ThreadPoolExecutor(n, thread_name_prefix="cfd-residual")
        return p


def run_chunks(chunks, fn, works):
    """``fn(chunk, workspace)`` for every chunk, on ``len(works)`` threads.

    The calling thread is one of them; chunks are handed out in order to whichever thread is
    free, each thread with its own workspace (``works[k]``).  The chunks must write disjoint
    outputs, so the result does not depend on the thread count or the assignment.  An error
    of any worker is raised after all have stopped.

    Parameters
    ----------
    chunks : sequence
        Work items (e.g. :class:`cfd.solver.faces.FaceChunk`).
    fn : callable
        ``fn(chunk, workspace)``.
    works : sequence of cfd.numerics.workspace.Workspace
        One workspace per thread.
    """
    nthreads = len(works)
    nt = min(nthreads, len(chunks))
    if nt <= 1:
        ws = works[0]
        for ch in chunks:
            fn(ch, ws)
        return
    counter = itertools.count()
    stop = [None]

    def worker(ws):
        try:
            while stop[0] is None:
                i = next(counter)
                if i >= len(chunks):
                    return
                fn(chunks[i], ws)
        except BaseException as e:
            stop[0] = e
            raise

    futs = [thread_pool(nthreads).submit(worker, works[k]) for k in range(1, nt)]
    try:
        worker(works[0])
    finally:
        for f in futs:                  # wait for all (and re-raise a worker's error)
            f.result()
