"""The sparse eigen path (block Lanczos on PARDISO or SuperLU) against dense LAPACK on the same model."""

from __future__ import annotations

import json

import numpy as np
import pytest
import scipy.sparse as sp
from fe_models import aluminium, new_deck, plate_grid, plate_quads, write

import aerotailor.structure.eigensolver as eigensolver
from aerotailor.nastran.structure_reader import read_structure
from aerotailor.structure import modes as modes_module
from aerotailor.structure.assembly import assemble
from aerotailor.structure.constraints import reduce
from aerotailor.structure.eigensolver import EigenError, block_lanczos, factorize

SIGMA = -(2 * np.pi * 0.5) ** 2


@pytest.fixture(scope="module")
def free_plate(tmp_path_factory):
    """A free-free 0.6 m x 0.4 m aluminium plate, 24 x 16 CQUAD4: 2 550 free DOF, above the dense limit."""
    deck = new_deck()
    aluminium(deck)
    deck.add_pshell(1, mid1=1, t=0.002, mid2=1, mid3=1)
    plate_quads(deck, plate_grid(deck, 24, 16, 0.6, 0.4), 1)
    model = read_structure(write(deck, tmp_path_factory.mktemp("plate") / "plate.bdf"))
    k, m = assemble(model)
    k_ff, m_ff, _ = reduce(model, k, m)
    return model, k_ff, m_ff


def test_shell_chunks_on_threads_give_the_same_stiffness(free_plate, monkeypatch):
    """The shells' element matrices computed chunk by chunk on several threads and added in order give
    K bit for bit as one thread does (384 shells in chunks of 50; 3 threads against 1)."""
    from aerotailor.structure import assembly, row_threads

    model = free_plate[0]
    monkeypatch.setattr(assembly, "CHUNK", 50)
    monkeypatch.setattr(row_threads, "cores", lambda: 3)
    threaded = assembly.stiffness_matrix(model)
    monkeypatch.setattr(row_threads, "cores", lambda: 1)
    single = assembly.stiffness_matrix(model)
    for name in ("indptr", "indices", "data"):
        np.testing.assert_array_equal(getattr(threaded, name), getattr(single, name))
    assert threaded.nnz > 0


def test_block_lanczos_matches_dense(free_plate, monkeypatch):
    model, k_ff, m_ff = free_plate
    assert k_ff.shape[0] > modes_module.DENSE_LIMIT  # the sparse path
    sparse = modes_module.normal_modes(model, 20)
    monkeypatch.setattr(modes_module, "DENSE_LIMIT", 10**6)
    dense = modes_module.normal_modes(model, 20)
    assert sparse.n_zero == dense.n_zero == 6  # free-free: exactly the six rigid-body modes
    elastic = slice(6, None)
    np.testing.assert_allclose(sparse.frequencies_hz[elastic], dense.frequencies_hz[elastic], rtol=1e-9)
    np.testing.assert_allclose(np.abs(sparse.frequencies_hz[:6]), 0.0, atol=1e-3)
    # mass-normalised, orthogonal, and the same elastic shapes up to the deterministic sign
    gram = sparse.shapes.T @ (sparse.mass @ sparse.shapes)
    np.testing.assert_allclose(gram, np.eye(20), atol=1e-8)
    overlap = np.abs(np.einsum("im,im->m", sparse.shapes[:, elastic], sparse.mass @ dense.shapes[:, elastic]))
    np.testing.assert_allclose(overlap, 1.0, atol=1e-8)


def _lanczos_against_dense(free_plate, monkeypatch, **options) -> list[int]:
    """20 modes of the free plate by block_lanczos(``options``), asserted to be the dense solver's, with
    the residuals ‖T x − θ x‖_M ≤ 1e-6 θ asked for and M-orthonormal; returns each solve's width."""
    model, k_ff, m_ff = free_plate
    factor = factorize(k_ff - SIGMA * m_ff, "plate", SIGMA)
    widths = []

    def solve(rhs, out=None):
        widths.append(rhs.shape[1])
        return factor(rhs, out=out)

    values, vectors = block_lanczos(solve, m_ff, 20, SIGMA, **options)
    monkeypatch.setattr(modes_module, "DENSE_LIMIT", 10**6)
    dense = modes_module.normal_modes(model, 20).eigenvalues
    np.testing.assert_allclose(values[6:], dense[6:], rtol=1e-9)
    shifted = factor(np.asfortranarray(m_ff @ vectors)) - vectors / (values - SIGMA)  # T x − θ x
    residual = np.sqrt(np.einsum("im,im->m", shifted, m_ff @ shifted)) * (values - SIGMA)
    assert residual[6:].max() <= 1e-6
    np.testing.assert_allclose(vectors.T @ (m_ff @ vectors), np.eye(20), atol=1e-8)
    return widths


def test_partial_blocks_give_the_dense_modes(free_plate, monkeypatch):
    """Blocks smaller than the modes asked for, and once few wanted pairs are unconverged, steps that
    expand only their residual directions (fewer right-hand sides than the block): the modes are still
    the dense solver's, their residuals as asked."""
    widths = _lanczos_against_dense(free_plate, monkeypatch)
    # blocks of BLOCK (fewer than the 20 modes asked for), the last steps fewer right-hand sides
    assert widths[0] == eigensolver.BLOCK < 20 and min(widths) < 10


def test_restart_keeps_the_wanted_pairs(free_plate, monkeypatch):
    """A basis too small for the Krylov space that 20 modes need in blocks of 8 (60 rows: room for three
    blocks of the 20 wanted) restarts from its 20 best Ritz vectors: the dense solver's modes, M-orthonormal,
    with the residuals asked for. (Restarted from only the block's 8 best vectors, it never got past 8 of
    20; kept with their projection, a thick restart, the true residuals reached 1.3e-5 against the 1e-6.)"""
    widths = _lanczos_against_dense(free_plate, monkeypatch, block_size=8, max_blocks=3)
    assert sum(widths) > 60  # more rows expanded than the basis holds: it restarted


def test_superlu_fallback_gives_the_same_modes(free_plate, monkeypatch):
    _, k_ff, m_ff = free_plate
    values, _ = block_lanczos(factorize(k_ff - SIGMA * m_ff, "plate", SIGMA), m_ff, 12, SIGMA)
    monkeypatch.setattr(eigensolver, "USE_PARDISO", False)
    fallback, vectors = block_lanczos(factorize(k_ff - SIGMA * m_ff, "plate", SIGMA), m_ff, 12, SIGMA)
    # both agree to the accuracy of the factorisations' solves (PARDISO without refinement: ~1e-9)
    np.testing.assert_allclose(fallback[6:], values[6:], rtol=1e-8)
    # the Rayleigh quotient xᵀ K x of the M-normalised vectors (converged to 1e-6 in the M norm; their
    # error's high-frequency part weighs in K) reproduces λ to a few 1e-9
    rayleigh = np.einsum("im,im->m", vectors, k_ff @ vectors)
    np.testing.assert_allclose(rayleigh[6:], fallback[6:], rtol=1e-8)


def test_not_converged_is_an_error(free_plate):
    _, k_ff, m_ff = free_plate
    solve = factorize(k_ff - SIGMA * m_ff, "plate", SIGMA)
    with pytest.raises(EigenError, match=r"plate: the eigen solution did not converge in 2 block solves"):
        block_lanczos(solve, m_ff, 40, SIGMA, "plate", max_blocks=2, max_solves=2)


def test_indefinite_shifted_matrix_is_an_error():
    if not eigensolver.USE_PARDISO:
        pytest.skip("PARDISO is not installed here")
    n = 3000
    stiffness = sp.diags(np.r_[-1e6, np.ones(n - 1)]).tocsr()
    with pytest.raises(EigenError, match=r"deck\.bdf: K − σM is not positive definite"):
        factorize(stiffness - SIGMA * sp.identity(n, format="csr"), "deck.bdf", SIGMA)


def test_singular_shifted_matrix_is_an_error_with_superlu(monkeypatch):
    monkeypatch.setattr(eigensolver, "USE_PARDISO", False)
    n = 3000
    singular = sp.diags(np.r_[0.0, np.ones(n - 1)]).tocsr()
    with pytest.raises(EigenError, match=r"deck\.bdf: K − σM is singular"):
        factorize(singular, "deck.bdf", SIGMA)


@pytest.mark.parametrize("threads", [1, 3])
def test_shifted_upper_is_the_upper_triangle_of_the_pencil(threads, monkeypatch):
    """The compiled merge against scipy: triu(K − σM) with every diagonal entry stored, rows sorted; on one
    thread and with the rows shared between three."""
    from aerotailor.structure import row_threads

    monkeypatch.setattr(row_threads, "MIN_ROWS", 5)
    monkeypatch.setattr(row_threads, "cores", lambda: threads)
    rng = np.random.default_rng(7)
    for trial in range(12):
        n = int(rng.integers(1, 40))
        k = sp.random(n, n, density=0.25, random_state=trial, format="csr")
        m = sp.random(n, n, density=0.1, random_state=100 + trial, format="csr")
        k, m = k + k.T, m + m.T
        if trial % 3 == 0:  # rows without a diagonal entry in either matrix
            k.setdiag(0.0)
            m.setdiag(0.0)
            k.eliminate_zeros()
            m.eliminate_zeros()
        upper = eigensolver.shifted_upper(k, m, 2.5)
        np.testing.assert_array_equal(upper.toarray(), sp.triu(k - 2.5 * m).toarray())
        np.testing.assert_array_equal(upper.indices[upper.indptr[:-1]], np.arange(n))  # the diagonal first
        assert all(np.all(np.diff(upper.indices[a:b]) > 0)
                   for a, b in zip(upper.indptr[:-1], upper.indptr[1:], strict=True))


def test_mass_operator_with_off_diagonal_terms():
    """X M by the diagonal plus the touched off-diagonal block, into a buffer, against the sparse product."""
    rng = np.random.default_rng(3)
    n = 500
    coupling = sp.random(n, n, density=0.002, random_state=4, format="csr")
    mass = (sp.diags(rng.random(n) + 0.1) + coupling + coupling.T).tocsr()
    rows = rng.standard_normal((5, n))
    out = np.empty_like(rows)
    result = eigensolver.MassOperator(mass)(rows, out=out)
    assert result is out
    np.testing.assert_allclose(out, rows @ mass.toarray(), rtol=1e-13, atol=1e-13)


@pytest.mark.parametrize(("tilt", "left"), [(1e-12, 1e-11), (1e-5, 1e-14), (0.3, 1e-14)])
def test_gram_schmidt_step_leaves_an_m_orthonormal_basis(tilt, left):
    """One block against a basis of 3 M-orthonormal blocks, the block tilted towards the basis by
    ``tilt``: below √ε no full pass, and the tilt towards the first block (outside the local pass) is
    left, as semi-orthogonality allows; below ONE_PASS one unmeasured full pass; above, measured passes:
    then M-orthonormal to rounding. block = Cᵀ V + Rᵀ Q holds in every case."""
    rng = np.random.default_rng(11)
    n, p = 400, 4
    mass = sp.diags(rng.random(n) + 0.5).tocsr()
    apply_mass = eigensolver.MassOperator(mass)
    stack = rng.standard_normal((4 * p, n))
    q, _ = np.linalg.qr(np.sqrt(mass.diagonal())[:, None] * stack[:3 * p].T)
    stack[:3 * p] = (q / np.sqrt(mass.diagonal())[:, None]).T  # M-orthonormal rows
    fresh, _ = np.linalg.qr(np.sqrt(mass.diagonal())[:, None] * rng.standard_normal((n, p)))
    fresh = (fresh / np.sqrt(mass.diagonal())[:, None]).T
    fresh -= (fresh @ mass @ stack[:3 * p].T) @ stack[:3 * p]
    stack[3 * p:] = fresh + tilt * rng.standard_normal((p, 3 * p)) @ stack[:3 * p]
    original = stack[3 * p:].copy()
    mass_block = np.empty((p, n))
    coefficients, r = eigensolver._m_orthonormalize(stack, mass_block, apply_mass, rng)
    gram = stack @ mass @ stack.T
    np.testing.assert_allclose(gram, np.eye(4 * p), atol=left)
    np.testing.assert_allclose(coefficients.T @ stack[:3 * p] + r.T @ stack[3 * p:], original, atol=1e-13)
    np.testing.assert_allclose(mass_block, stack[3 * p:] @ mass, atol=1e-14)


@pytest.mark.parametrize("library", ["mkl", "scipy"])
def test_row_major_blas_products(library, monkeypatch):
    """The Gram-Schmidt's in-place DGEMM and DTRSM on C-order blocks, through MKL and through the scipy
    fallback, against numpy: every transpose combination, β = 0 and the in-place update β = 1."""
    from aerotailor.structure import mkl

    if library == "scipy":
        monkeypatch.setattr(mkl, "LIBRARY", None)
    elif mkl.LIBRARY is None:
        pytest.skip("MKL is not installed here")
    rng = np.random.default_rng(5)
    a, b = rng.standard_normal((7, 300)), rng.standard_normal((4, 300))
    np.testing.assert_allclose(mkl.product(a, b, transpose_b=True), a @ b.T, rtol=1e-13, atol=1e-12)
    c = rng.standard_normal((7, 4))
    block = rng.standard_normal((4, 300))
    expected = block - c.T @ a
    result = mkl.product(c, a, out=block, transpose_a=True, alpha=-1.0, beta=1.0)
    assert result is block
    np.testing.assert_allclose(block, expected, rtol=1e-13, atol=1e-12)
    square = rng.standard_normal((5, 5))
    np.testing.assert_allclose(mkl.product(square, square, transpose_a=True, transpose_b=True), square.T @ square.T,
                               rtol=1e-13, atol=1e-12)
    np.testing.assert_array_equal(mkl.product(a[:0], b, transpose_b=True), np.zeros((0, 4)))
    with pytest.raises(ValueError, match="inner dimensions 300 and 4"):
        mkl.product(a, b)
    with pytest.raises(ValueError, match="C-contiguous"):
        mkl.product(a.T, b)
    r = np.triu(rng.standard_normal((4, 4))) + 4 * np.eye(4)
    rows = rng.standard_normal((4, 300))
    expected = np.linalg.solve(r.T, rows)
    mkl.solve_upper_transposed(r, rows)
    np.testing.assert_allclose(rows, expected, rtol=1e-12, atol=1e-12)


def test_long_inner_products_in_pieces(monkeypatch):
    """a·bᵀ over a long inner dimension as a batch of DGEMMs over pieces of CHUNK columns plus the
    remainder, summed (the pieces made small here): against numpy, with β = 0 and β ≠ 0, a length that
    is a multiple of CHUNK and one that is not."""
    from aerotailor.structure import mkl

    if not mkl.BATCHED:
        pytest.skip("MKL with batched DGEMM (2020 or later) is not installed here")
    monkeypatch.setattr(mkl, "SPLIT_INNER", 64)
    monkeypatch.setattr(mkl, "CHUNK", 16)
    rng = np.random.default_rng(7)
    for batched, length in ((True, 160), (True, 173), (False, 173)):
        monkeypatch.setattr(mkl, "BATCHED", batched)  # without the batch: one DGEMM, the same numbers
        a, b = rng.standard_normal((9, length)), rng.standard_normal((5, length))
        np.testing.assert_allclose(mkl.product(a, b, transpose_b=True), a @ b.T, rtol=1e-13, atol=1e-12)
        out = rng.standard_normal((9, 5))
        expected = 0.5 * out - 2.0 * a @ b.T
        assert mkl.product(a, b, out=out, transpose_b=True, alpha=-2.0, beta=0.5) is out
        np.testing.assert_allclose(out, expected, rtol=1e-13, atol=1e-12)


def test_congruence_equals_the_sparse_triple_product(monkeypatch):
    """Tᵀ A T (the constraint reduction) by the compiled row-by-row product against scipy's two products,
    for a T that is the identity on most DOFs and spreads a few dependent DOFs over others (rows whose
    contributions arrive out of order), and a non-symmetric A so that no transpose can hide; the rows
    shared between threads give the same matrix bit for bit."""
    from aerotailor.structure import row_threads
    from aerotailor.structure.constraints import congruence

    rng = np.random.default_rng(11)
    n, n_free = 300, 260
    kept = np.sort(rng.choice(n, n_free, replace=False))
    dependent = np.setdiff1d(np.arange(n), kept)
    rows = np.r_[kept, np.repeat(dependent, 3)]
    cols = np.r_[np.arange(n_free), rng.integers(0, n_free, 3 * len(dependent))]
    transform = sp.csr_matrix((np.r_[np.ones(n_free), rng.standard_normal(3 * len(dependent))], (rows, cols)),
                              shape=(n, n_free))
    matrix = sp.random(n, n, density=0.03, random_state=12, format="csr") + sp.eye(n)
    result = congruence(transform, matrix)
    expected = (transform.T @ matrix @ transform).toarray()
    np.testing.assert_allclose(result.toarray(), expected, rtol=1e-13, atol=1e-13)
    assert result.has_sorted_indices  # as the flag says: every row ascending
    starts, ends = result.indptr[:-1], result.indptr[1:]
    ascending = np.diff(result.indices) > 0
    assert np.all(ascending[np.setdiff1d(np.arange(len(ascending)), ends[ends > starts] - 1)])
    assert result.nnz == sp.csr_matrix(expected).nnz  # no stored zeros, as scipy's product
    monkeypatch.setattr(row_threads, "MIN_ROWS", 50)  # 260 rows: as many threads as cores, up to 5
    monkeypatch.setattr(row_threads, "cores", lambda: 3)
    shared = congruence(transform, matrix)
    for name in ("indptr", "indices", "data"):
        np.testing.assert_array_equal(getattr(shared, name), getattr(result, name))
    cancelling = congruence(sp.csr_matrix(np.ones((2, 1))), sp.csr_matrix(np.array([[1.0, -1.0], [-1.0, 1.0]])))
    assert cancelling.shape == (1, 1) and cancelling.nnz == 0  # (1 1) [[1 −1] [−1 1]] (1 1)ᵀ = 0, not stored
    with pytest.raises(ValueError, match="congruence: A is"):
        congruence(transform, matrix[:10])


def test_pardiso_refuses_more_entries_than_its_32_bit_interface_holds():
    """A factor of 2³¹ or more stored entries overflows PARDISO's int32 indices: a named error before any
    array is converted (a matrix that size cannot be built here, so only its entry count is given)."""
    from types import SimpleNamespace

    from aerotailor.structure import pardiso

    if not pardiso.AVAILABLE:
        pytest.skip("MKL is not installed here")
    with pytest.raises(pardiso.PardisoError, match="error -8, 32-bit integer overflow"):
        pardiso.Pardiso(SimpleNamespace(nnz=2**31, shape=(10**6, 10**6)), 2)


def test_mkl_on_its_64_bit_interface_is_not_used():
    """A process whose MKL already serves ILP64 (64-bit integers) would get wrong PARDISO calls from our
    32-bit index arrays: the module warns and falls back to SuperLU and numpy, whose modes are right."""
    if not eigensolver.USE_PARDISO:
        pytest.skip("PARDISO is not installed here")
    code = """
import warnings
import pypardiso
pypardiso.PyPardisoSolver().libmkl.MKL_Set_Interface_Layer(1)  # ILP64, before our module asks
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    from aerotailor.structure import pardiso, mkl
import numpy as np, scipy.sparse as sp
from aerotailor.structure.modes import solve_eigen
n = 3000  # above the dense limit: the sparse path
exact = np.r_[1.0, 2.0, 3.0, 100.0 + np.arange(n - 3)]
rotation = sp.identity(n, format="csr") + sp.diags(0.3 * np.ones(n - 1), 1) - sp.diags(0.3 * np.ones(n - 1), -1)
k, m = rotation.T @ sp.diags(exact) @ rotation, rotation.T @ rotation  # the same spectrum, not diagonal
values, _ = solve_eigen(k.tocsr(), m.tocsr(), 3)
exact = exact[:3]
print(mkl.LIBRARY is None, pardiso.AVAILABLE, [str(w.message)[:40] for w in caught], np.abs(values / exact - 1).max())
"""
    import subprocess
    import sys
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split("\n")[0]
    assert out.startswith("True False ['Intel MKL is on its ILP64 (64-bit intege']"), out
    assert float(out.split()[-1]) < 1e-9


def test_pardiso_permutation_lists_the_rows_in_their_new_order():
    """The convention grid_ordering relies on: with iparm(5) = 1, row perm[k] of A becomes row k. An arrow
    matrix (row 0 full) factors without fill when its full row is placed last, into a full triangle when it
    comes second."""
    from aerotailor.structure import pardiso

    if not pardiso.AVAILABLE:
        pytest.skip("MKL is not installed here")
    n = 60
    arrow = sp.lil_matrix((n, n))
    arrow[0, :] = 1.0
    arrow.setdiag(float(n))
    upper = sp.csr_matrix(sp.triu(arrow.tocsr()))
    indptr, indices = upper.indptr.astype(np.int32), upper.indices.astype(np.int32)
    counts = {}
    for name, perm in (("last", np.r_[np.arange(1, n), 0]), ("second", np.r_[n - 1, np.arange(n - 1)])):
        handle, iparm = np.zeros(64, dtype=np.int64), np.zeros(64, dtype=np.int32)
        iparm[[0, 4, 17, 34]] = 1, 1, -1, 1  # own parameters, our permutation, count L's entries, zero-based
        perm = perm.astype(np.int32)
        for phase in (11, -1):
            pardiso._call(handle, 2, phase, n, upper.data, indptr, indices, iparm, np.zeros(1), np.zeros(1), perm)
        counts[name] = int(iparm[17])
    assert counts["last"] <= 3 * n and counts["second"] >= n * (n + 1) // 2


def test_grid_ordering_of_a_plate(free_plate):
    """Nested dissection of the grids' graph: each grid's DOFs stay together and in order within each
    of the flat plate's two uncoupled problems (membrane, bending), the fill is within 15 % of MKL's own
    ordering of the DOF graph, and the factor solves (K − σM) x = b to a backward error below 1e-14."""
    from aerotailor.structure import pardiso
    from aerotailor.structure.eigensolver import shifted_upper

    if not pardiso.AVAILABLE:
        pytest.skip("MKL is not installed here")
    model, k_ff, m_ff = free_plate
    grids = model.points.point_of_dof(np.arange(k_ff.shape[0]))  # free-free: every DOF is free
    upper = shifted_upper(k_ff, m_ff, SIGMA)
    perm = pardiso.grid_ordering(upper, grids)
    assert np.array_equal(np.sort(perm), np.arange(k_ff.shape[0]))
    component = np.isin(perm % 6, [0, 1, 5])  # u, v, θz of a flat plate in its plane
    for part in (perm[component], perm[~component]):
        assert np.all(np.diff(grids[part])[np.diff(part) < 0] != 0)  # in order within a grid
        changes = np.count_nonzero(np.diff(grids[part]))
        assert changes == len(np.unique(grids[part])) - 1  # each grid's DOFs in one run
    own = pardiso.Pardiso(upper, 2)
    ours = pardiso.Pardiso(upper, 2, grids)
    assert ours.factor_entries <= 1.15 * own.factor_entries
    ours.factor()
    rhs = np.random.default_rng(3).standard_normal((k_ff.shape[0], 3))
    shifted = k_ff - SIGMA * m_ff
    x = ours.solve(rhs)
    backward = np.abs(shifted @ x - rhs).max() / (sp.linalg.norm(shifted, np.inf) * np.abs(x).max())
    assert backward < 1e-14


def test_ranks_on_one_machine_share_its_cores():
    """Two processes on the cores of one: our row threads and every BLAS/OpenMP pool (MKL's and the OpenMP
    runtime MKL loads when first asked, which PARDISO runs on, and OpenBLAS) get half of the cores each (at
    least one); one process gets them all. In a fresh process, as a parallel study starts."""
    import subprocess
    import sys

    code = """
import json
from threadpoolctl import threadpool_info
from aerotailor.structure import mkl, row_threads
everything = row_threads.cores()
threads = row_threads.share_cores(2)
pools = {pool["internal_api"]: pool["num_threads"] for pool in threadpool_info()}
print(json.dumps([everything, threads, row_threads.cores(), pools, mkl.LIBRARY is not None]))
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    everything, threads, now, pools, has_mkl = json.loads(out.strip().splitlines()[-1])
    assert threads == now == max(1, everything // 2)
    if has_mkl:
        assert {"mkl", "openmp"} <= set(pools)
    assert set(pools.values()) == {threads}


def test_ranks_sharing_cores_counts_the_overlapping_affinities(monkeypatch):
    """Three ranks on a 4-core machine: unbound, all three share every core; bound to cores {0, 1}, {2} and
    {3}, the first shares its cores with none (the count includes itself)."""
    from aerotailor.structure import row_threads

    class Node:
        def __init__(self, masks):
            self.masks = masks

        def allgather(self, _mine):
            return self.masks

    monkeypatch.setattr(row_threads, "_affinity", lambda: {0, 1, 2, 3})
    assert row_threads.ranks_sharing_cores(Node([[0, 1, 2, 3]] * 3)) == 3
    monkeypatch.setattr(row_threads, "_affinity", lambda: {0, 1})
    assert row_threads.ranks_sharing_cores(Node([[0, 1], [2], [3]])) == 1
    assert row_threads.ranks_sharing_cores(Node([[0, 1], [1, 2], [3]])) == 2
