"""Generalised aerodynamic forces of the steady lattice on a modal basis (per dynamic pressure):

    w_j/U = D_js Φ_sh (mode slopes at the j points),  Δc_p = Q_jj w/U,  Q_hh = (G_ks Φ_sh)ᵀ diag(A) Δc_p,

with Φ_sh the modes' normal displacements at the spline grids, D_js and G_ks the spline's slope and
displacement matrices (j points and force points: the boxes' quarter-chord midpoints). Q_hh[i, j] is the
work of the pressures of mode j on the displacements of mode i (Nastran's QHH at k = 0, per q∞).
"""

from __future__ import annotations

import numpy as np


def force_points(lattice) -> np.ndarray:
    """Where the box forces act: the midpoint of the bound vortex (quarter chord)."""
    return 0.5 * (lattice.p1 + lattice.p3)


def steady_generalized_forces(lattice, ajj: np.ndarray, g_force: np.ndarray, d_slope: np.ndarray,
                              shapes: np.ndarray) -> np.ndarray:
    """Q_hh (n_modes, n_modes) per q∞ from A_jj, the spline matrices and the modal normal displacements."""
    normalwash = d_slope @ shapes
    delta_cp = np.linalg.solve(ajj, normalwash)
    return (g_force @ shapes).T @ (lattice.area[:, None] * delta_cp)
