"""Steady vortex-lattice method: horseshoe vortices with the bound leg on each box's quarter chord and
trailing legs parallel to x to downstream infinity; normalwash at the three-quarter-chord points
(Katz & Plotkin, Low-Speed Aerodynamics, 2nd ed., §12.3). Compressibility by the Prandtl-Glauert
stretch x → x/β, β = √(1 − M²).

Convention (Nastran's AJJ, also PanelAero's): the normalwash per free-stream speed at the j points is
w/U = A_jj Δc_p, with Δc_p the pressure-coefficient jump of each box (positive lifting along N), so
Q_jj = A_jj⁻¹ gives Δc_p = Q_jj (w/U). A box of chord c carries the circulation Γ = U c Δc_p / 2; the
free-stream angle α gives w/U = −α N_z.
"""

from __future__ import annotations

import numpy as np

from aerotailor.aero.lattice import Lattice

EPSILON = 1e-5  # a j point this close to a vortex line gets no velocity from it (as PanelAero)
X_AXIS = np.array([1.0, 0.0, 0.0])


def _segment(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Velocity (n_points, n_segments, 3) of unit-circulation straight vortex segments a → b."""
    r1 = points[:, None, :] - a[None]
    r2 = points[:, None, :] - b[None]
    cross = np.cross(r1, r2)
    cross2 = np.einsum("ijk,ijk->ij", cross, cross)
    n1, n2 = np.linalg.norm(r1, axis=2), np.linalg.norm(r2, axis=2)
    r0 = (b - a)[None]
    with np.errstate(divide="ignore", invalid="ignore"):
        factor = np.einsum("ijk,ijk->ij", r0, r1 / n1[..., None] - r2 / n2[..., None]) / (4 * np.pi * cross2)
    factor[(n1 < EPSILON) | (n2 < EPSILON) | (np.sqrt(cross2) < EPSILON)] = 0.0
    return cross * factor[..., None]


def _trailing(points: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Velocity of unit-circulation semi-infinite vortex lines from a to +∞ along x:
    (e × r)/|e × r|² (1 + e·r/|r|) / 4π."""
    r = points[:, None, :] - a[None]
    cross = np.cross(X_AXIS, r)
    cross2 = np.einsum("ijk,ijk->ij", cross, cross)
    norm = np.linalg.norm(r, axis=2)
    with np.errstate(divide="ignore", invalid="ignore"):
        factor = (1 + r[..., 0] / norm) / (4 * np.pi * cross2)
    factor[(norm < EPSILON) | (np.sqrt(cross2) < EPSILON)] = 0.0
    return cross * factor[..., None]


def horseshoe_velocities(points: np.ndarray, p1: np.ndarray, p3: np.ndarray) -> np.ndarray:
    """Velocity (n_points, n_boxes, 3) of unit horseshoes: from +∞ to p1, p1 → p3, p3 to +∞."""
    return _segment(points, p1, p3) + _trailing(points, p3) - _trailing(points, p1)


def downwash_matrix(lattice: Lattice, mach: float = 0.0, xz_symmetry: bool = False) -> np.ndarray:
    """D_jk: normal velocity at j point j of box k's horseshoe of unit circulation. With ``xz_symmetry``
    the mirror image (y → −y) of every horseshoe, carrying the same lift, is included."""
    if not 0 <= mach < 1:
        raise ValueError(f"Mach {mach}: the vortex lattice is for subsonic flow, 0 <= M < 1")
    stretch = np.array([1.0 / np.sqrt(1 - mach**2), 1.0, 1.0])
    points, p1, p3 = lattice.collocation * stretch, lattice.p1 * stretch, lattice.p3 * stretch
    velocity = horseshoe_velocities(points, p1, p3)
    if xz_symmetry:
        mirror = np.array([1.0, -1.0, 1.0])
        velocity = velocity + horseshoe_velocities(points, p3 * mirror, p1 * mirror)
    return np.einsum("jkc,jc->jk", velocity, lattice.normal)


def aic(lattice: Lattice, mach: float = 0.0, xz_symmetry: bool = False) -> np.ndarray:
    """A_jj with w/U = A_jj Δc_p (Nastran's AJJ at k = 0)."""
    return downwash_matrix(lattice, mach, xz_symmetry) * (0.5 * lattice.chord)[None, :]
