"""Intel MKL PARDISO (the sparse direct solver), called on our own arrays.

pypardiso finds and loads MKL's runtime library; its ``solve`` hashes the whole matrix, converts the index
arrays to 1-based int32 and transposes the solution on every call (about 0.4 s per block solve at 800k
DOF, more than half of PARDISO's own time). Here PARDISO reads the caller's zero-based int32 index
arrays as they are (iparm(35) = 1), the solution is written into a caller's column-major buffer, and
PARDISO's memory is released when the factor is garbage-collected (pypardiso never releases it).
Phases: 11 ordering and symbolic analysis, 22 numerical factorisation, 33 forward and backward
substitution, −1 release. A permutation ``perm`` given to PARDISO (iparm(5) = 1 or 2) lists the rows in
their new order: row ``perm[k]`` of A is row k of the permuted matrix (measured on an arrow matrix, the
test pins it).
"""

from __future__ import annotations

import ctypes
import weakref

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components

from aerotailor.structure.mkl import LIBRARY as _LIBRARY

AVAILABLE = _LIBRARY is not None  # where MKL is absent the callers fall back to SuperLU

_ERRORS = {-1: "input inconsistent", -2: "not enough memory", -3: "reordering problem",
           -4: "zero pivot (numerically singular, or not positive definite)", -5: "unclassified internal error",
           -6: "reordering failed", -7: "diagonal matrix is singular", -8: "32-bit integer overflow",
           -9: "not enough memory for the out-of-core solver", -10: "cannot open the out-of-core files",
           -11: "out-of-core read/write error"}
DENSE_ROW = 10.0  # a row longer than this many times the median makes the ordering minimum degree
_PHASES = {11: "analysis", 22: "factorisation", 33: "solve", -1: "release"}
_INT = ctypes.POINTER(ctypes.c_int32)
_DOUBLE = ctypes.POINTER(ctypes.c_double)


class PardisoError(RuntimeError):
    """PARDISO returned an error code; ``code`` is the code."""

    def __init__(self, phase: int, code: int) -> None:
        super().__init__(f"PARDISO {_PHASES.get(phase, phase)}: error {code}, {_ERRORS.get(code, 'unknown')}")
        self.code = code


def _call(handle: np.ndarray, mtype: int, phase: int, n: int, data: np.ndarray, indptr: np.ndarray,
          indices: np.ndarray, iparm: np.ndarray, rhs: np.ndarray, out: np.ndarray,
          perm: np.ndarray | None = None) -> None:
    error = ctypes.c_int32(0)
    nrhs = 1 if rhs.ndim == 1 else rhs.shape[1]
    one = ctypes.c_int32(1)
    _LIBRARY.pardiso(handle.ctypes.data_as(ctypes.POINTER(ctypes.c_int64)), ctypes.byref(one), ctypes.byref(one),
                     ctypes.byref(ctypes.c_int32(mtype)), ctypes.byref(ctypes.c_int32(phase)),
                     ctypes.byref(ctypes.c_int32(n)), data.ctypes.data_as(_DOUBLE), indptr.ctypes.data_as(_INT),
                     indices.ctypes.data_as(_INT), None if perm is None else perm.ctypes.data_as(_INT),
                     ctypes.byref(ctypes.c_int32(nrhs)),
                     iparm.ctypes.data_as(_INT), ctypes.byref(ctypes.c_int32(0)), rhs.ctypes.data_as(_DOUBLE),
                     out.ctypes.data_as(_DOUBLE), ctypes.byref(error))
    if error.value != 0:
        raise PardisoError(phase, error.value)


def _release(handle: np.ndarray, mtype: int, iparm: np.ndarray) -> None:
    empty, index = np.zeros(1), np.ones(2, dtype=np.int32)
    _call(handle, mtype, -1, 1, empty, index, index[:1], iparm, empty, empty.copy())


def grid_ordering(upper: sp.csr_matrix, grids: np.ndarray) -> np.ndarray:
    """A fill-reducing permutation of the rows of ``upper`` (an upper-triangle CSR, sorted, diagonal
    stored; ``perm[k]`` the row placed k-th) by METIS nested dissection of its compressed graph: one vertex
    per grid (``grids[i]``: the grid of row i) and connected component of the matrix's graph, the DOFs of a
    vertex kept together in their order. The compressed graph of a shell model has a sixth of the vertices
    and a thirty-sixth of the edges, so its ordering is about ten times cheaper than MKL's on the DOF graph
    (800k-DOF plate: 0.5 s against 3.8 s); splitting by component keeps a flat plate's two uncoupled
    problems (membrane u, v, θz; bending w, θx, θy) apart, which interleaved by grid would make the
    supernodes ragged (the factorisation 7x slower at the same fill)."""
    n = upper.shape[0]
    _, component = connected_components(upper, directed=False)
    _, vertex = np.unique(component.astype(np.int64) * (int(grids.max()) + 1) + grids, return_inverse=True)
    vertex = vertex.ravel().astype(np.int32)
    n_vertices = int(vertex.max()) + 1
    rows = np.repeat(vertex, np.diff(upper.indptr))
    cols = vertex[upper.indices]
    graph = sp.csr_matrix((np.ones(len(rows)), (np.minimum(rows, cols), np.maximum(rows, cols))),
                          shape=(n_vertices, n_vertices))
    graph.sum_duplicates()
    graph.setdiag(float(n_vertices))  # the values do not matter to the ordering; positive definite anyway
    graph.sort_indices()
    iparm = np.zeros(64, dtype=np.int32)
    iparm[[0, 1, 4, 34]] = 1, 3, 2, 1  # own parameters, parallel METIS, return the permutation, zero-based
    handle = np.zeros(64, dtype=np.int64)
    order = np.zeros(n_vertices, dtype=np.int32)
    indptr, indices = graph.indptr.astype(np.int32), graph.indices.astype(np.int32)
    _call(handle, 2, 11, n_vertices, graph.data, indptr, indices, iparm, np.zeros(1), np.zeros(1), order)
    _call(handle, 2, -1, n_vertices, graph.data, indptr, indices, iparm, np.zeros(1), np.zeros(1), order)
    position = np.empty(n_vertices, dtype=np.int64)
    position[order] = np.arange(n_vertices)
    return np.lexsort((np.arange(n), position[vertex])).astype(np.int32)


class Pardiso:
    """PARDISO on one sparsity pattern: the upper triangle of a symmetric matrix in CSR with sorted
    indices and every diagonal entry stored. ``mtype`` 2: symmetric positive definite (Cholesky);
    −2: symmetric indefinite (LDLᵀ with Bunch-Kaufman 1x1/2x2 pivots after symmetric scaling and weighted
    matching, iparm(11) = iparm(13) = 1, as MKL advises for saddle-point systems: without the matching
    PARDISO's pivots, confined to its supernodes, lost up to 1e-5 of the G18's mean-axis flexibility at
    its tail). Analysis once per pattern, then :meth:`factor` for each set of values on it.

    Ordering (iparm(2)): METIS nested dissection (parallel, 3) unless some rows are dense, as the
    eliminated interpolation spiders make them (a clique of all their grids), then minimum degree (0),
    which sets dense rows aside. Measured: the 800k-DOF plate (27 entries in every row of the upper
    triangle) 60 GFLOP of factorisation by nested dissection against 142 by minimum degree; the fine G18
    (median 54, 7 000 rows above 200, up to 1 860) 271 against 141 GFLOP. Given ``grids`` (the grid of
    each row), the nested dissection is :func:`grid_ordering`'s, on the compressed graph (the plate's
    analysis 4.7-5.1 → 1.9-3.3 s, 59 GFLOP); the minimum degree stays MKL's on the DOF graph (compressed,
    the G18's analysis took longer: the components and the compression of its 28M entries cost more than
    the ordering saves)."""

    def __init__(self, upper: sp.csr_matrix, mtype: int, grids: np.ndarray | None = None) -> None:
        if _LIBRARY is None:  # pragma: no cover - depends on the platform
            raise RuntimeError("PARDISO (Intel MKL) is not installed here")
        if upper.nnz >= 2**31:
            raise PardisoError(11, -8)  # the 32-bit interface's limit (MKL's error −8, integer overflow)
        self.n = upper.shape[0]
        self.mtype = mtype
        self._indptr = upper.indptr.astype(np.int32, copy=False)
        self._indices = upper.indices.astype(np.int32, copy=False)
        self._data = np.ascontiguousarray(upper.data, dtype=np.float64)
        self._handle = np.zeros(64, dtype=np.int64)
        self.iparm = np.zeros(64, dtype=np.int32)
        lengths = np.diff(upper.indptr)
        dense_rows = self.n > 0 and lengths.max() > DENSE_ROW * max(np.median(lengths), 1.0)
        # own parameters (the others 0), the ordering, zero-based indices
        self.iparm[[0, 1, 17, 34]] = 1, (0 if dense_rows else 3), -1, 1  # iparm(18) < 0: count L's entries
        self._perm = None
        if grids is not None and not dense_rows and self.n > 0:
            if len(grids) != self.n:
                raise ValueError(f"grids has {len(grids)} entries for a matrix of {self.n} rows")
            self._perm = grid_ordering(upper, np.asarray(grids, dtype=np.int64))
            self.iparm[4] = 1  # the permutation is ours
        if mtype == -2:
            self.iparm[[10, 12, 20]] = 1, 1, 1  # scaling, matching, Bunch-Kaufman pivots
        self._finalizer = weakref.finalize(self, _release, self._handle, mtype, self.iparm)
        self._run(11, np.zeros(1), np.zeros(1))

    @property
    def factor_entries(self) -> int:
        """Entries of the factor L that the analysis found (fill included)."""
        return int(self.iparm[17])

    def _run(self, phase: int, rhs: np.ndarray, out: np.ndarray) -> None:
        _call(self._handle, self.mtype, phase, self.n, self._data, self._indptr, self._indices, self.iparm, rhs, out,
              self._perm)

    def factor(self, data: np.ndarray | None = None) -> None:
        """Numerical factorisation of the pattern with the values ``data`` (default: those given)."""
        if data is not None:
            self._data = np.ascontiguousarray(data, dtype=np.float64)
        self._run(22, np.zeros(1), np.zeros(1))

    def solve(self, rhs: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """A⁻¹ rhs for rhs of shape (n,) or (n, p); written into ``out`` (column-major, the shape of rhs)
        when given, which must not be ``rhs``."""
        rhs = np.asfortranarray(rhs, dtype=np.float64)
        if out is None:
            out = np.empty_like(rhs, order="F")
        elif not (out.flags.f_contiguous and out.shape == rhs.shape and out.dtype == np.float64):
            raise ValueError("out must be a column-major float64 array of the right-hand side's shape")
        self._run(33, rhs, out)
        return out
