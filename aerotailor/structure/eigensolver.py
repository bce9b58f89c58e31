"""Shift-invert block Lanczos for the lowest eigenpairs of K x = λ M x (K, M symmetric, M semi-definite).

With the shift σ < 0 the matrix K − σM is positive definite even for a free-free K, and the operator
T = (K − σM)⁻¹ M is self-adjoint in the M inner product with eigenvalues θ = 1 / (λ − σ): the lowest λ
are the largest θ. A block Krylov basis V (Vᵀ M V = I) of T is built with full reorthogonalisation
(block Gram-Schmidt in place, see :func:`_m_orthonormalize`), so that every step solves p right-hand
sides at once (one sweep through the factor for all of them, Level-3 BLAS; p = BLOCK by default); the
projected matrix H = Vᵀ M T V gives the Ritz pairs, and the residual of a Ritz pair (θ, V y) is ‖B_j y_j‖
with B_j the last subdiagonal block (Grimes, Lewis & Simon, SIAM J. Matrix Anal. Appl. 15 (1994) 228, the method of MSC
Nastran's EIGRL). The last steps expand only the residual directions of the wanted pairs not yet
converged, fewer right-hand sides than p (see :func:`block_lanczos`).
When the basis reaches its size limit its best Ritz vectors restart it.

The factorisation is PARDISO (Intel MKL, :mod:`aerotailor.structure.pardiso`, symmetric positive definite)
where it is installed, SuperLU otherwise.
"""

from __future__ import annotations

from typing import Protocol

import numba
import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from threadpoolctl import ThreadpoolController

from aerotailor.errors import InputError
from aerotailor.structure.mkl import product, solve_upper_transposed
from aerotailor.structure.pardiso import AVAILABLE, Pardiso, PardisoError
from aerotailor.structure.row_threads import balanced_bounds, in_threads

USE_PARDISO = AVAILABLE  # False: SuperLU everywhere (the tests of the fallback set it)


class EigenError(InputError):
    """The eigen solution failed (not converged, singular shifted matrix, too few modes)."""


class Solver(Protocol):
    """X ↦ A⁻¹ X for X of shape (n,) or (n, p), written into the column-major ``out`` when given."""

    def __call__(self, rhs: np.ndarray, out: np.ndarray | None = None) -> np.ndarray: ...


def _superlu(matrix: sp.spmatrix) -> Solver:
    lu = spla.splu(sp.csc_matrix(matrix))

    def solve(rhs: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        if out is None:
            return lu.solve(rhs)
        out[...] = lu.solve(rhs)
        return out

    return solve


@numba.njit(nogil=True, cache=True)
def _merge_upper(n: int, a_ptr: np.ndarray, a_idx: np.ndarray, a_val: np.ndarray, b_ptr: np.ndarray,
                 b_idx: np.ndarray, b_val: np.ndarray, factor: float, first: int, stop: int, count_only: bool,
                 out_ptr: np.ndarray, out_idx: np.ndarray, out_val: np.ndarray) -> None:
    """Rows first..stop−1 of the merge of two sorted CSR rows A + factor·B at and right of the diagonal,
    the diagonal stored even if zero: first the counts (``count_only``), then the entries."""
    for row in range(first, stop):
        i, j = a_ptr[row], b_ptr[row]
        while i < a_ptr[row + 1] and a_idx[i] < row:
            i += 1
        while j < b_ptr[row + 1] and b_idx[j] < row:
            j += 1
        at = out_ptr[row]
        count = 0
        diagonal = False
        while i < a_ptr[row + 1] or j < b_ptr[row + 1]:
            col_a = a_idx[i] if i < a_ptr[row + 1] else n
            col_b = b_idx[j] if j < b_ptr[row + 1] else n
            col = min(col_a, col_b)
            if not diagonal and col > row:  # the diagonal is missing from both rows: a stored zero
                if not count_only:
                    out_idx[at + count], out_val[at + count] = row, 0.0
                count += 1
            diagonal = True
            value = 0.0
            if col_a == col:
                value += a_val[i]
                i += 1
            if col_b == col:
                value += factor * b_val[j]
                j += 1
            if not count_only:
                out_idx[at + count], out_val[at + count] = col, value
            count += 1
        if not diagonal:
            if not count_only:
                out_idx[at + count], out_val[at + count] = row, 0.0
            count += 1
        if count_only:
            out_ptr[row + 1] = count


def shifted_upper(stiffness: sp.spmatrix, mass: sp.spmatrix | None = None, shift: float = 0.0) -> sp.csr_matrix:
    """The upper triangle of K − shift·M in CSR, sorted, every diagonal entry stored (PARDISO wants them,
    zero or not): one compiled merge of the two matrices' rows, no intermediate of their size."""
    n = stiffness.shape[0]
    a = sp.csr_matrix(stiffness)
    b = sp.csr_matrix(mass) if mass is not None else sp.csr_matrix((n, n))
    for matrix in (a, b):
        if not matrix.has_sorted_indices:
            matrix.sort_indices()
    indptr = np.zeros(n + 1, dtype=np.int64)
    args = (n, a.indptr, a.indices, a.data, b.indptr, b.indices, b.data, -float(shift))
    bounds = balanced_bounds(np.diff(a.indptr) + np.diff(b.indptr))
    in_threads(_merge_upper, args, bounds, (True, indptr, np.zeros(0, np.int32), np.zeros(0)))
    np.cumsum(indptr, out=indptr)
    indices, data = np.empty(indptr[-1], dtype=np.int32), np.empty(indptr[-1])
    in_threads(_merge_upper, args, bounds, (False, indptr, indices, data))
    return sp.csr_matrix((data, indices, indptr), shape=(n, n))


def factorize(matrix: sp.spmatrix, source: str, sigma: float, mass: sp.spmatrix | None = None,
              grids: np.ndarray | None = None) -> Solver:
    """A solver X ↦ A⁻¹ X (X of shape n × p) for the positive definite A = K − σM (``matrix`` is K − σM,
    or K when ``mass`` is given); ``grids``, the grid of each DOF, lets PARDISO order by grids
    (:func:`aerotailor.structure.pardiso.grid_ordering`)."""
    if USE_PARDISO:
        try:
            factor = Pardiso(shifted_upper(matrix, mass, sigma if mass is not None else 0.0), 2, grids)
            factor.factor()
        except PardisoError as exc:
            raise EigenError(f"{source}: K − σM is not positive definite at σ = {sigma:.4g} ({exc}): a mechanism "
                             "without mass, or negative stiffness or mass") from None
        return factor.solve
    shifted = matrix - sigma * mass if mass is not None else matrix
    try:
        return _superlu(shifted)
    except RuntimeError as exc:
        raise EigenError(f"{source}: K − σM is singular at σ = {sigma:.4g} ({exc}): a mechanism without mass?") \
            from None


def factorize_indefinite(matrix: sp.spmatrix, source: str) -> Solver:
    """A solver X ↦ A⁻¹ X for a nonsingular symmetric (indefinite) A: PARDISO's LDLᵀ with Bunch-Kaufman
    pivots, SuperLU where PARDISO is absent."""
    if USE_PARDISO:
        try:
            factor = Pardiso(shifted_upper(matrix), -2)
            factor.factor()
        except PardisoError as exc:
            raise EigenError(f"{source}: the symmetric system is singular ({exc})") from None
        return factor.solve
    try:
        return _superlu(matrix)
    except RuntimeError as exc:
        raise EigenError(f"{source}: the symmetric system is singular ({exc})") from None


class PencilFactor:
    """Factorisations of A = K − λM for a sequence of pencils (K, M) and shifts λ on one sparsity pattern
    (given once, covering every K and M to come), each with some DOFs pinned (their rows and columns
    replaced by the identity, so that the pattern stays the same): PARDISO's ordering and symbolic analysis
    (phase 11, three quarters of a factorisation here) once, then only the numerical factorisation (phase
    22) and the solves (33) per λ. SuperLU (a fresh factorisation each time) where PARDISO is absent."""

    def __init__(self, stiffness_pattern: sp.spmatrix, mass_pattern: sp.spmatrix) -> None:
        self.pattern = (abs(sp.triu(stiffness_pattern, format="csr")) + abs(sp.triu(mass_pattern, format="csr")))
        self.pattern = self.pattern.tocsr()
        self.pattern.sort_indices()
        n = self.pattern.shape[0]
        rows = np.repeat(np.arange(n), np.diff(self.pattern.indptr))
        self._keys = rows * n + self.pattern.indices
        if not np.array_equal(self.pattern.indices[self.pattern.indptr[:-1]], np.arange(n)):
            raise EigenError("K − λM: a diagonal entry is missing (a DOF without stiffness or mass)")
        self._k = self._m = np.zeros(len(self._keys))
        self._solver: Pardiso | None = None
        if USE_PARDISO:  # the analysis sees the pattern's values (|K| + |M|) for its scaling and matching
            try:
                self._solver = Pardiso(self.pattern, -2)
            except PardisoError as exc:
                raise EigenError(f"K − λM: {exc}") from None

    def set_pencil(self, stiffness: sp.spmatrix, mass: sp.spmatrix) -> None:
        """The K and M that the next factorisations shift."""
        self._k, self._m = (self._on_pattern(sp.triu(x, format="coo")) for x in (stiffness, mass))

    def _on_pattern(self, upper: sp.coo_matrix) -> np.ndarray:
        keys = upper.row.astype(np.int64) * self.pattern.shape[0] + upper.col
        where = np.minimum(np.searchsorted(self._keys, keys), len(self._keys) - 1)
        if not np.array_equal(self._keys[where], keys):
            raise EigenError("K − λM: an entry outside the sparsity pattern given to PencilFactor")
        values = np.zeros(len(self._keys))
        np.add.at(values, where, upper.data)
        return values

    def factor(self, shift: float, pinned: np.ndarray, source: str) -> Solver:
        """A solver X ↦ A⁻¹ X for A = K − shift·M with the ``pinned`` DOFs' rows and columns replaced by
        the identity (their solution is the right-hand side's entry there, zero in Nelson's method)."""
        data = self._k - shift * self._m
        for dof in np.atleast_1d(pinned):
            row = slice(self.pattern.indptr[dof], self.pattern.indptr[dof + 1])
            data[row] = 0.0
            data[self.pattern.indices == dof] = 0.0  # the column, in the rows above
            data[row.start] = 1.0  # the diagonal comes first in its row (sorted upper triangle)
        if self._solver is None:
            upper = sp.csr_matrix((data, self.pattern.indices.copy(), self.pattern.indptr.copy()),
                                  shape=self.pattern.shape)
            return factorize(upper + sp.triu(upper, 1, format="csr").T, source, shift)  # SuperLU: any sign
        try:
            self._solver.factor(data)
        except PardisoError as exc:
            raise EigenError(f"{source}: {exc}") from None
        return self._solver.solve


class MassOperator:
    """X ↦ X M for row blocks X (p × n) of a symmetric M, written into a buffer: M = D + O with D its
    diagonal (a row scaling) and O the rest, applied on the DOFs it touches only (the spiders' grids of a
    lumped mass; every DOF of a coupled one). Fresh arrays of the block's size cost more in page faults
    than the product itself (0.3 s for 200 MB against 0.05 s in place)."""

    def __init__(self, mass: sp.spmatrix) -> None:
        mass = sp.csr_matrix(mass)
        self.diagonal = mass.diagonal()
        off = (mass - sp.diags(self.diagonal)).tocsr()
        off.eliminate_zeros()
        self.touched = np.unique(off.indices)
        self.off = off[self.touched][:, self.touched].tocsr()

    def __call__(self, rows: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        out = np.multiply(rows, self.diagonal, out=out)
        if len(self.touched):
            out[:, self.touched] += rows[:, self.touched] @ self.off
        return out


def _remove(block: np.ndarray, basis: np.ndarray, coefficients: np.ndarray) -> None:
    """block ← block − Cᵀ V (V the rows of ``basis``), in place: one GEMM into the block's own memory, no
    temporary of the block's size."""
    if len(basis):
        product(coefficients, basis, out=block, transpose_a=True, alpha=-1.0, beta=1.0)


def _subtract_projection(block: np.ndarray, basis: np.ndarray, mass_block: np.ndarray) -> np.ndarray:
    """block ← block − Cᵀ V with C = V M blockᵀ, in place; returns C."""
    coefficients = product(basis, mass_block, transpose_b=True)
    _remove(block, basis, coefficients)
    return coefficients


def _normalize(block: np.ndarray, mass_block: np.ndarray) -> np.ndarray | None:
    """M-orthonormalise the rows of ``block`` in place by Cholesky QR: block = Rᵀ Q with RᵀR = block M blockᵀ
    (columns scaled to unit norm first); ``mass_block`` (block M) follows. Returns R, or None, leaving both
    untouched, when the block is too near rank-deficient for it (κ(R) > 1e6)."""
    gram = product(block, mass_block, transpose_b=True)
    scale = np.sqrt(np.abs(np.diag(gram)))
    if scale.min() <= 1e-150 * max(scale.max(), 1e-300):
        return None
    try:
        r = la.cholesky(gram / np.outer(scale, scale), lower=False)
    except la.LinAlgError:
        return None
    if np.diag(r).min() < 1e-6 * np.diag(r).max():
        return None
    r *= scale  # R D: the Cholesky factor of the unscaled Gram matrix
    for rows in (block, mass_block):  # Q = R⁻ᵀ block, a triangular solve in place
        solve_upper_transposed(r, rows)
    return r


def _normalize_deflating(block: np.ndarray, mass_block: np.ndarray, apply_mass: MassOperator, basis: np.ndarray,
                         rng: np.random.Generator) -> np.ndarray:
    """M-orthonormalise a (nearly) rank-deficient block through the eigen decomposition of its Gram matrix:
    directions below 1e-12 of its largest singular value are replaced by random ones M-orthogonal to the
    basis and the rest (their rows of R zero). In place; returns R (block = Rᵀ Q)."""
    gram = block @ mass_block.T
    values, vectors = la.eigh(0.5 * (gram + gram.T))
    if values.max() <= 0.0:
        raise EigenError("the Krylov block has no mass: the mass matrix is zero on the free set")
    deflated = values < 1e-24 * values.max()
    values = np.where(deflated, 1.0, values)
    block[:] = (vectors / np.sqrt(values)).T @ block
    mass_block[:] = (vectors / np.sqrt(values)).T @ mass_block
    r = (vectors * np.sqrt(values)).T
    r[deflated] = 0.0
    if np.any(deflated):
        fresh = rng.standard_normal((int(deflated.sum()), block.shape[1]))
        kept = block[~deflated]
        for _ in range(2):
            for rows in (basis, kept):
                _subtract_projection(fresh, rows, apply_mass(fresh))
            mass_fresh = apply_mass(fresh)
            if _normalize(fresh, mass_fresh) is None:
                raise EigenError("the Krylov block cannot be completed: the mass matrix has too few independent "
                                 "directions on the free set")
        block[deflated], mass_block[deflated] = fresh, mass_fresh
    return r


PARTIAL_TOL = 1e-7  # partial steps only for tolerances from this up: their residual estimate is good to ~1e-8 θ
SEMI_ORTHOGONAL = 1e-8  # ≈ √ε: a basis orthogonal to this keeps the Ritz values exact (Simon 1984)
ONE_PASS = 1e-3  # cosines up to this are removed to rounding by one pass, which then needs no measurement


def _m_orthonormalize(stack: np.ndarray, mass_block: np.ndarray, apply_mass: MassOperator,
                      rng: np.random.Generator, local_start: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Orthogonalise the block, the last p rows of ``stack`` (C order; p the rows of ``mass_block``),
    against the M-orthonormal rows V above it and M-orthonormalise it in place: block = Cᵀ V + Rᵀ Q;
    ``mass_block`` receives Q M. Returns C and R. Block classical Gram-Schmidt with Cholesky QR: first
    against the rows from ``local_start`` on (by default the last two blocks, where the Lanczos recurrence
    T V_j = V_(j−1) B_(j−1)ᵀ + V_j A_j + V_(j+1) B_j puts all of the new block's projection in exact
    arithmetic); then the cosines against the
    whole basis and within the block are measured (one product over the stack, V and the block at once),
    and while any exceeds √ε (what rounding left, mostly along converged Ritz vectors) a full pass removes
    them and the block is Cholesky-QR'd again (at most three times; "twice is enough", Giraud et al.,
    Numer. Math. 101 (2005) 87). Cosines below ONE_PASS leave the block's norm as it was to 1e-6, and one
    pass takes them to rounding (1e-15 to 3e-13 measured on the plate and the G18), so that pass is not
    measured again. Below √ε the basis is semi-orthogonal, which keeps the Ritz values exact (Simon,
    Math. Comp. 42 (1984) 115); on the plate and the G18 every other step needs the full pass."""
    p = mass_block.shape[0]
    size = stack.shape[0] - p
    basis, block = stack[:size], stack[size:]
    coefficients = np.zeros((size, p))
    r = np.eye(p)
    apply_mass(block, out=mass_block)
    rows = slice(max(0, size - 2 * p) if local_start is None else local_start, size)
    for full_pass in range(5):  # the local pass, then up to three full ones
        if full_pass:
            rows = slice(0, size)
            cosines = product(stack, mass_block, transpose_b=True)
            c, gram = cosines[:size], cosines[size:]
            largest = np.abs(c).max(initial=0.0)
            if max(largest, np.abs(gram - np.eye(p)).max()) <= SEMI_ORTHOGONAL or full_pass == 4:
                break
            _remove(block, basis, c)
        else:
            c = _subtract_projection(block, basis[rows], mass_block)
        apply_mass(block, out=mass_block)
        step = _normalize(block, mass_block)
        if step is None:
            step = _normalize_deflating(block, mass_block, apply_mass, basis, rng)
        coefficients[rows] += c @ r  # block_k = C_kᵀ V + R_kᵀ block_(k+1): accumulate both
        r = step @ r
        if full_pass and largest <= ONE_PASS:
            break
    return coefficients, r


def _turn_frontier(basis: np.ndarray, h: np.ndarray, expanded: int, rows: int, directions: np.ndarray,
                   scratch: np.ndarray) -> int:
    """How many frontier rows (``basis[expanded:rows]``, those whose T-image is not yet known) the next
    step expands: all of them while the wanted Ritz pairs' residuals ``directions`` (frontier coordinates,
    one column per unconverged pair) need half of them or more, else as many as the residuals span, turned
    (an orthogonal change of the frontier rows, and of their rows of ``h``) to come first."""
    width = rows - expanded
    if directions.shape[1] >= width / 2:
        return width
    span, _ = la.qr(directions, mode="economic")
    turn = np.ascontiguousarray(la.qr(np.hstack([span, np.eye(width)]))[0])  # its first columns span the residuals
    product(turn, basis[expanded:rows], out=scratch[:width], transpose_a=True)
    basis[expanded:rows] = scratch[:width]
    h[expanded:rows, :expanded] = turn.T @ h[expanded:rows, :expanded]
    return directions.shape[1]


BLOCK = 16  # right-hand sides per step: at least the zero-frequency multiplicity of a free-free glider
# (6 rigid-body and a mechanism per control surface: 12 in the reference study and the G18). A smaller block
# builds a smaller basis for the same convergence (800k plate, 32 modes: 200 expanded rows with 32 columns,
# 137 with 16, 106 with 8), so the Gram-Schmidt costs less, while PARDISO's solves, memory-bound at these
# widths, take about as long in all (5.5-5.8 s for 7 of 32, 10 of 16 or 14 of 8 columns); a block smaller
# than a multiplicity finds the copies only through rounding (the G18's 12 zero modes with 8: 17 solves)


def block_lanczos(solve: Solver, mass: sp.spmatrix, n_modes: int, sigma: float, source: str = "model",
                  block_size: int | None = None, max_blocks: int | None = None, tol: float = 1e-6,
                  max_solves: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Lowest ``n_modes`` eigenpairs (λ ascending, x with xᵀ M x = 1, as columns) of K x = λ M x,
    given ``solve`` = (K − σM)⁻¹ (column blocks). Converged when ‖T x − θ x‖_M ≤ tol θ for every
    wanted pair; the eigenvalues are then exact to about tol² (Rayleigh quotient). The basis is one
    array of rows; each solve writes its block straight into the next rows (a row block is the
    column-major n × p the solver takes), and the Gram-Schmidt steps work there in place.

    The rows split into the expanded ones S (T applied, h holding T S = V h exactly) and the frontier F
    (the rows of the last block(s), T not yet applied); the Ritz pairs come from h[S, S], and a pair's
    residual is V_F h[F, S] y. Once the unconverged wanted pairs' residuals span fewer than half of the
    frontier's directions, a step expands only those (the frontier turned so that they come first): its
    solve takes that many right-hand sides instead of p (on the fine G18 the last four steps 11, 8, 6 and
    3 of 32), a Rayleigh-Ritz step as exact as a full block's, which converges about as fast. Only for
    ``tol`` ≥ PARTIAL_TOL: below it the residual estimate h[F, S] y misses what the semi-orthogonal basis's
    rounding puts into the Ritz vectors (seen: true residuals up to 1.6e-9 θ against estimates of 3e-11 on
    the coarse G18 at tol 1e-10, where whole blocks, which overshoot the tolerance, leave 7e-12)."""
    n = mass.shape[0]
    p = min(n, block_size or min(n_modes, BLOCK))
    if max_blocks is None:  # room for 8 n_modes rows (used: 3.3-5.6 n_modes), so that restarts are rare
        max_blocks = max(10, -(-8 * n_modes // p))
    max_blocks = max(2, min(max_blocks, n // p - 1))
    max_solves = max_solves or max(40, 4 * max_blocks)  # 40 as before for small bases, which restart often
    capacity = min(n, max(p * (max_blocks + 1), 3 * max(p, n_modes)))  # a restart keeps n_modes, then expands
    apply_mass = MassOperator(mass)
    rng = np.random.default_rng(20261213)
    basis = np.empty((capacity, n))
    rng.random(out=basis[:p])  # a uniform start block: 0.10 s where normal deviates took 0.39 s at 839k DOF
    basis[:p] -= 0.5
    mass_block = np.empty((max(p, n_modes), n))  # M times the rows to expand (p, after a restart n_modes)
    pools = ThreadpoolController()
    solves = 0
    _m_orthonormalize(basis[:p], mass_block[:p], apply_mass, rng)
    h = np.zeros((capacity, capacity))  # h[i, j]: row i's coefficient in T (row j), for expanded rows j
    expanded, rows, width = 0, p, p  # rows [0, expanded) expanded, [expanded, rows) the frontier
    ready = True  # mass_block holds M times the rows to expand
    whole_start = 0  # where the last whole-frontier expansion began: T of a frontier row lies in the
    # rows from there on (the frontier's creators, expanded since, and the frontier), in exact arithmetic
    while True:
        if not ready:
            apply_mass(basis[expanded:expanded + width], out=mass_block[:width])
        solve(mass_block[:width].T, out=basis[rows:rows + width].T)
        solves += 1
        coefficients, r = _m_orthonormalize(basis[:rows + width], mass_block[:width], apply_mass, rng,
                                            local_start=whole_start)
        h[:rows, expanded:expanded + width] = coefficients
        h[rows:rows + width, expanded:expanded + width] = r
        # a whole frontier expanded leaves the new block as the frontier, its M-product in mass_block
        ready = width == rows - expanded
        if ready:
            whole_start = expanded
        expanded, rows = expanded + width, rows + width
        with pools.limit(limits=1, user_api="blas"):  # threads on a tiny eigh only contend with
            # PARDISO's still spinning ones: 0.18-0.28 s of the plate's ten, 0.013 s on one thread
            theta, y = la.eigh(0.5 * (h[:expanded, :expanded] + h[:expanded, :expanded].T))
        theta, y = theta[::-1], np.ascontiguousarray(y[:, ::-1])  # descending θ; BLAS needs positive strides
        residuals = h[expanded:rows, :expanded] @ y[:, :n_modes]  # frontier coordinates
        unconverged = np.nonzero(np.linalg.norm(residuals, axis=0) > tol * np.abs(theta[:n_modes]))[0]
        missing = max(0, n_modes - expanded)  # Ritz pairs not there yet (a block smaller than n_modes)
        if len(unconverged) == 0 and not missing:
            break
        if solves >= max_solves:
            raise EigenError(f"{source}: the eigen solution did not converge in {solves} block solves "
                             f"({n_modes - len(unconverged) - missing} of {n_modes} modes); ask for fewer modes")
        width = rows - expanded
        if tol >= PARTIAL_TOL and not missing:
            width = _turn_frontier(basis, h, expanded, rows, residuals[:, unconverged], mass_block)
        ready = ready and width == rows - expanded
        if rows + width > capacity:
            # restart from the best Ritz vectors, as many as are wanted (at least p), as one start block of
            # their number (fewer lose the others; kept with their projection instead, a thick restart, they
            # carry h's asymmetry, the solves' rounding of ~1e-9 of the largest θ, as an error in T X that the
            # residual estimate no longer sees: true residuals of 1.3e-5 θ seen against the 1e-6 asked for)
            start = min(expanded, max(p, n_modes))
            basis[:start] = product(np.ascontiguousarray(y[:, :start]), basis[:expanded], transpose_a=True)
            _m_orthonormalize(basis[:start], mass_block[:start], apply_mass, rng)
            h[:] = 0.0
            expanded, rows, width, ready, whole_start = 0, start, start, True, 0
    vectors = product(np.ascontiguousarray(y[:, :n_modes]), basis[:expanded], transpose_a=True)
    keep = theta[:n_modes] > 1e-12 * theta[0]  # θ = 0: massless directions (infinite λ) are not modes
    return sigma + 1.0 / theta[:n_modes][keep], vectors[:n_modes][keep].T
