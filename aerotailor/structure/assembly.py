"""Global stiffness and mass matrices (scipy.sparse), assembled from the vectorised element matrices.

Element matrices come in basic; each grid's block is turned into its displacement system CD
(u_basic = Tᵀ u_cd, T with the CD axes as rows). Assembly works on 6x6 grid blocks: the blocks of all
elements are sorted by (row grid, column grid) and summed by one sparse 0/1 matrix product, which gives a
block-sparse (BSR) matrix directly; shell mass, a translational pattern the same in x, y and z and in
every displacement system, is summed as a grid-by-grid scalar matrix and expanded by a Kronecker
product. Scalar elements (CELAS, CMASS, GENEL) are added DOF by DOF.
"""

from __future__ import annotations

from dataclasses import fields, replace

import numpy as np
import scipy.sparse as sp

from aerotailor.structure.beam import beam_matrices
from aerotailor.structure.model import Shells, StructuralModel
from aerotailor.structure.shell import shell_mass, shell_stiffness

CHUNK = 2_000  # shells per batch: keeps the (chunk, 24, 24) temporaries small enough to stay in cache
TRANSLATIONS = np.diag([1.0, 1.0, 1.0, 0.0, 0.0, 0.0])


def to_displacement_systems(model: StructuralModel, nodes: np.ndarray, blocks: np.ndarray) -> np.ndarray:
    """Grid blocks (ne, k, k, 6, 6) in basic → Λ_aᵀ A_ab Λ_b in the grids' CD (Λ = diag(Tᵀ, Tᵀ))."""
    axes = model.points.cd_axes[nodes]  # (ne, k, 3, 3)
    general = ~np.all(np.abs(axes - np.eye(3)) < 1e-15, axis=(1, 2, 3))
    if not np.any(general):
        return blocks
    sel = np.where(general)[0]
    lam = np.zeros((len(sel), nodes.shape[1], 6, 6))
    lam[:, :, :3, :3] = np.swapaxes(axes[sel], 2, 3)
    lam[:, :, 3:, 3:] = lam[:, :, :3, :3]
    out = blocks.copy()
    out[sel] = np.swapaxes(lam, 2, 3)[:, :, None] @ blocks[sel] @ lam[:, None, :]
    return out


def grid_blocks(matrices: np.ndarray) -> np.ndarray:
    """(ne, 6k, 6k) element matrices → (ne, k, k, 6, 6) grid blocks."""
    ne, size = matrices.shape[:2]
    k = size // 6
    return matrices.reshape(ne, k, 6, k, 6).transpose(0, 1, 3, 2, 4)


class BlockAssembler:
    """Collects 6x6 blocks between grids and sums them into a sparse matrix over all DOFs."""

    def __init__(self, model: StructuralModel) -> None:
        self.model = model
        self.rows: list[np.ndarray] = []
        self.cols: list[np.ndarray] = []
        self.blocks: list[np.ndarray] = []

    def add(self, nodes: np.ndarray, blocks: np.ndarray) -> None:
        """Element blocks (ne, k, k, 6, 6) in basic between the grids ``nodes`` (ne, k)."""
        blocks = to_displacement_systems(self.model, nodes, blocks)
        k = nodes.shape[1]
        self.rows.append(np.repeat(nodes, k, axis=1).ravel())
        self.cols.append(np.tile(nodes, (1, k)).ravel())
        self.blocks.append(blocks.reshape(-1, 36))

    def matrix(self) -> sp.csr_matrix:
        points = self.model.points
        n_points = len(points.ids)
        if not self.rows:
            return sp.csr_matrix((points.n_dof, points.n_dof))
        keys = np.concatenate(self.rows) * n_points + np.concatenate(self.cols)
        order = np.argsort(keys)
        keys = keys[order]
        starts = np.flatnonzero(np.r_[True, keys[1:] != keys[:-1]])
        # sum the blocks of each (row, column) pair: a 0/1 sparse matrix times all blocks (n_blocks, 36)
        summing = sp.csr_matrix((np.ones(len(keys)), order, np.r_[starts, len(keys)]),
                                shape=(len(starts), len(keys)))
        data = (summing @ np.concatenate(self.blocks)).reshape(-1, 6, 6)
        unique = keys[starts]
        row, col = unique // n_points, unique % n_points
        indptr = np.searchsorted(row, np.arange(n_points + 1))
        full = sp.bsr_matrix((data, col, indptr), shape=(6 * n_points, 6 * n_points)).tocsr()
        return select_point_dofs(points, full)


def select_point_dofs(points, matrix: sp.spmatrix) -> sp.csr_matrix:
    """A matrix over 6 DOF per point → over the points' real DOFs (a SPOINT keeps its first)."""
    if not np.any(points.is_scalar):
        return sp.csr_matrix(matrix)
    keep = (6 * np.arange(len(points.ids)))[:, None] + np.arange(6)
    keep = keep[(np.arange(6) < points.n_dof_per_point[:, None])]
    return sp.csr_matrix(matrix)[keep][:, keep]


def stiffness_matrix(model: StructuralModel, incompatible_modes: bool = True) -> sp.csr_matrix:
    """K over all DOFs (before constraints): shells, beams, springs and GENELs."""
    blocks = BlockAssembler(model)
    shells, xyz = model.shells, model.points.xyz
    for start in range(0, len(shells.ids), CHUNK):
        part = shell_subset(shells, slice(start, start + CHUNK))
        blocks.add(part.nodes, grid_blocks(shell_stiffness(part, xyz, incompatible_modes)))
    if len(model.beams.ids):
        blocks.add(model.beams.nodes, grid_blocks(beam_matrices(model.beams, xyz, model.coupled_mass)[0]))
    springs = model.springs
    scalar = ([], [], [])
    _scalar_pairs(springs.dofs, springs.stiffness, *scalar)
    for dofs, matrix in zip(springs.genel_dofs, springs.genel_matrices, strict=True):
        scalar[0].append(np.repeat(dofs, len(dofs)))
        scalar[1].append(np.tile(dofs, len(dofs)))
        scalar[2].append(matrix.ravel())
    return (blocks.matrix() + _coo(scalar, model.points.n_dof)).tocsr()


def mass_matrix(model: StructuralModel) -> sp.csr_matrix:
    """M over all DOFs (before constraints), PARAM,WTMASS applied: shells (a translational pattern
    expanded by a Kronecker product), beams, point and scalar masses."""
    points, xyz = model.points, model.points.xyz
    blocks = BlockAssembler(model)
    if len(model.beams.ids):
        blocks.add(model.beams.nodes, grid_blocks(beam_matrices(model.beams, xyz, model.coupled_mass)[1]))
    masses = model.masses
    if len(masses.ids):
        blocks.add(masses.node[:, None], masses.matrix[:, None, None])
    scalar = ([], [], [])
    _scalar_pairs(masses.scalar_dofs, masses.scalar_values, *scalar)
    mass = blocks.matrix() + _coo(scalar, points.n_dof)
    shells = model.shells
    if len(shells.ids):
        pattern = shell_mass(shells, xyz, model.coupled_mass)
        k = shells.nodes.shape[1]
        rows, cols = np.repeat(shells.nodes, k, axis=1).ravel(), np.tile(shells.nodes, (1, k)).ravel()
        grid_pattern = sp.coo_matrix((pattern.ravel(), (rows, cols)), shape=(len(points.ids),) * 2).tocsr()
        mass = mass + select_point_dofs(points, sp.kron(grid_pattern, TRANSLATIONS, format="csr"))
    return (mass * model.wtmass).tocsr()


def assemble(model: StructuralModel, incompatible_modes: bool = True) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """K and M over all DOFs (before constraints); M includes PARAM,WTMASS."""
    return stiffness_matrix(model, incompatible_modes), mass_matrix(model)


def _scalar_pairs(pairs: np.ndarray, values: np.ndarray, rows: list, cols: list, vals: list) -> None:
    """Scalar elements between DOF pairs (-1 = ground): value × [[1, −1], [−1, 1]]."""
    for a, b, sign in ((0, 0, 1.0), (1, 1, 1.0), (0, 1, -1.0), (1, 0, -1.0)):
        keep = (pairs[:, a] >= 0) & (pairs[:, b] >= 0)
        rows.append(pairs[keep, a])
        cols.append(pairs[keep, b])
        vals.append(sign * values[keep])


def _coo(parts: tuple[list, list, list], n: int) -> sp.csr_matrix:
    rows, cols, vals = parts
    if not rows:
        return sp.csr_matrix((n, n))
    return sp.coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n)).tocsr()


def shell_subset(shells: Shells, sel: slice | np.ndarray) -> Shells:
    """The shells picked by ``sel`` (a slice or indices)."""
    return replace(shells, **{f.name: getattr(shells, f.name)[sel] for f in fields(shells)})
