"""Compiled row kernels (numba, ``nogil``) over ranges of rows, one thread per core: for the sparse
products whose rows are independent (each writes its own length, then its own slice of the output); and
the share of the machine's cores that this process takes when several run on it at once (MPI ranks)."""

from __future__ import annotations

import os
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from threadpoolctl import threadpool_info, threadpool_limits

MIN_ROWS = 50_000  # a thread per this many rows at most (a small matrix is not worth starting threads for)
_SHARING = 1  # processes running at once on this process's cores (share_cores)


def cores() -> int:
    """The cores this process may use: those it may run on (its CPU affinity where the system tells it),
    divided among the processes that share them (:func:`share_cores`)."""
    return max(1, len(_affinity()) // _SHARING)


def _affinity() -> set[int]:
    return set(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else set(range(os.cpu_count() or 1))


def ranks_sharing_cores(node) -> int:
    """How many of the processes of ``node`` (an mpi4py communicator of the ranks on this machine, e.g.
    ``COMM_WORLD.Split_type(COMM_TYPE_SHARED)``) may run on this process's cores, itself included: all
    of them when the launcher does not bind ranks to cores, one when it binds each to its own."""
    mine = _affinity()
    return sum(1 for theirs in node.allgather(sorted(mine)) if mine & set(theirs))


def share_cores(processes: int) -> int:
    """Divide this machine's cores among ``processes`` processes that run at once (the MPI ranks of a
    parallel DOE on one node): our row threads and every BLAS/OpenMP pool loaded (MKL's, which PARDISO
    and the Gram-Schmidt products run on, numpy's and scipy's OpenBLAS) get the cores this process may
    run on divided by ``processes`` (at least one), instead of each rank starting a thread per core.
    Returns that count, which :func:`cores` reports from then on."""
    global _SHARING
    _SHARING = max(1, int(processes))
    threads = cores()
    threadpool_info()  # MKL loads its OpenMP runtime when first asked for its threads: load it, then limit all
    threadpool_limits(limits=threads)
    return threads


def balanced_bounds(work: np.ndarray) -> np.ndarray:
    """Boundaries 0 = b₀ ≤ … ≤ b_T = n of T = min(cores, n // MIN_ROWS) ranges of rows (at least one) with
    about equal Σ ``work`` (the work of each row)."""
    n = len(work)
    threads = max(1, min(cores(), n // MIN_ROWS))
    cumulative = np.zeros(n + 1)
    np.cumsum(work, out=cumulative[1:])
    bounds = np.searchsorted(cumulative, np.linspace(0.0, cumulative[-1], threads + 1)).clip(0, n)
    bounds[0], bounds[-1] = 0, n
    return bounds


def in_threads(kernel: Callable[..., None], head: tuple, bounds: np.ndarray, tail: tuple) -> None:
    """kernel(*head, first, stop, *tail) for each range bounds[k]..bounds[k+1], one thread each."""
    ranges = [(int(lo), int(hi)) for lo, hi in zip(bounds[:-1], bounds[1:], strict=True) if hi > lo]
    if len(ranges) <= 1:
        kernel(*head, int(bounds[0]), int(bounds[-1]), *tail)
        return
    with ThreadPoolExecutor(len(ranges)) as pool:
        jobs = [pool.submit(kernel, *head, lo, hi, *tail) for lo, hi in ranges]
        for job in jobs:
            job.result()
