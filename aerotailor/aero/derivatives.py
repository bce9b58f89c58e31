"""Rigid aerodynamic derivatives of a lattice from its A_jj (steady): lift and pitching moment per angle
of attack and per non-dimensional pitch rate q̂ = q c_ref / (2U) (Nastran's PITCH), about a reference
point, on a reference area and chord. Box forces F = q∞ Δc_p A N; M = Σ r × F with r from the point."""

from __future__ import annotations

import numpy as np

from aerotailor.aero.gaf import force_points
from aerotailor.aero.lattice import Lattice


def normalwash_alpha(lattice: Lattice) -> np.ndarray:
    """w/U of a unit angle of attack (rad): the free stream U (1, 0, α) seen through each box normal."""
    return -lattice.normal[:, 2]


def normalwash_pitch_rate(lattice: Lattice, point: np.ndarray, chord: float) -> np.ndarray:
    """w/U of a unit q̂: the body pitching nose-up at q = 2U q̂ / c meets air rising aft of the point,
    relative velocity (−q dz, 0, q dx)."""
    d = lattice.collocation - point
    relative = np.column_stack([-d[:, 2], np.zeros(len(d)), d[:, 0]]) * (2.0 / chord)
    return -np.einsum("jc,jc->j", relative, lattice.normal)


def coefficients(lattice: Lattice, delta_cp: np.ndarray, point: np.ndarray, area: float, chord: float) -> dict:
    """CL (force along z) and Cm (nose-up about y through ``point``) of a Δc_p distribution."""
    force = (delta_cp * lattice.area)[:, None] * lattice.normal  # per q∞
    arm = force_points(lattice) - point  # forces act on the bound vortex (1/4 chord)
    moment = np.cross(arm, force).sum(axis=0)
    return {"CL": float(force[:, 2].sum() / area), "Cm": float(moment[1] / (area * chord)),
            "CY": float(force[:, 1].sum() / area)}


def rigid_derivatives(lattice: Lattice, ajj: np.ndarray, point: np.ndarray, area: float, chord: float) -> dict:
    """CL_alpha, CM_alpha (per rad), CL_q, CM_q (per unit q̂) and the Δc_p of both unit inputs."""
    qjj_columns = np.linalg.solve(ajj, np.column_stack([normalwash_alpha(lattice),
                                                        normalwash_pitch_rate(lattice, point, chord)]))
    alpha = coefficients(lattice, qjj_columns[:, 0], point, area, chord)
    pitch = coefficients(lattice, qjj_columns[:, 1], point, area, chord)
    return {"CL_alpha": alpha["CL"], "CM_alpha": alpha["Cm"], "CL_q": pitch["CL"], "CM_q": pitch["Cm"],
            "delta_cp_alpha": qjj_columns[:, 0], "delta_cp_q": qjj_columns[:, 1]}
