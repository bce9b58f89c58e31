"""Subsonic doublet-lattice method (DLM): A_jj(k) of oscillating lifting surfaces.

The normalwash of box j's acceleration-potential doublets, spread along its quarter-chord line, is the
steady horseshoe part (the vortex lattice, ``vlm.aic``) plus an oscillatory increment (Albano & Rodden,
AIAA J. 7, 1969; Rodden, Giesing & Kálmán, AGARD CP-80, 1971; Rodden, Taylor & McIntosh, J. Aircraft 35,
1998; Blair, WL-TR-92-3028, 1992, for the derivations):

    D_ij = D0_ij + c_j / (8π) ∫_{−e}^{e} [P1(η) / r² + P2(η) / r⁴] dη,   r² = (ȳ − η)² + z̄²,

    P1 = (K1 e^{−iωx/U} − K10) T1,   P2 = (K2 e^{−iωx/U} − K20) T2*,

with Landahl's kernel K1, K2 (its steady values K10, K20 removed), T1 = cos(γr − γs),
T2* = z̄ (z̄ cos(γr − γs) − (ȳ − η) sin(γr − γs)), ȳ, z̄ the receiving point in the sending box's
dihedral plane, x its streamwise distance from the doublet point, e the box's semi-width. P1, P2 are
fitted by a polynomial in η through 3 points (parabolic, Rodden 1971) or 5 (quartic, Rodden 1998, as
Nastran); the polynomial over r² and r⁴ is integrated in closed form. The integrals
I(u1, k1) = ∫_{u1}^∞ e^{−ik1u} (1 + u²)^{−n/2} du are evaluated through an exponential fit
1 − u/√(1 + u²) ≈ Σ a_n e^{−p_n u}: Laschka's 11 terms (p_n = 0.372 n) or Desmarais' 12 terms
(p_n = b 2^n), and I(u1 < 0) = 2 Re I(0) − conj I(|u1|).

Convention (Nastran's): w_j/U = A_jj(k) Δc_p with harmonic motion e^{iωt}, reduced frequency
k = ω c_ref / (2U) on the reference chord c_ref (AEROS REFC, AERO REFC); at k = 0 A_jj is the vortex
lattice's. Boxes whose planes are within 0.001 e of each other count as coplanar (the finite-part
integral, no T2* term), as in Nastran.
"""

from __future__ import annotations

import math
import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numba
import numpy as np

from aerotailor.aero.lattice import Lattice
from aerotailor.aero.vlm import aic
from aerotailor.errors import InputError

PLANAR = 1e-3  # |z̄| / e below which a receiving point lies in the sending box's plane (Nastran's value)
NEAR = 0.3  # |2 e z̄ / (ȳ² + z̄² − e²)| up to which the near-plane series forms are used
PAIRS = (1 << 14, 1 << 17)  # receiving-sending pairs per block: n²/DIVISOR within these bounds
DIVISOR = {3: 64, 5: 96}  # per sample count (speed against memory: temporaries under the matrix's size)


@dataclass(frozen=True)
class ExponentialFit:
    """1 − u/√(1 + u²) ≈ Σ a_n exp(−p_n u), u ≥ 0; ``geometric`` when p_{n+1} = 2 p_n."""

    a: np.ndarray
    p: np.ndarray
    geometric: bool


LASCHKA = ExponentialFit(  # B. Laschka, ZAMM 43, 1963; coefficients as tabulated by Blair 1992
    np.array([0.24186198, -2.7918027, 24.991079, -111.59196, 271.43549, -305.75288, -41.183630,
              545.98537, -644.78155, 328.72755, -64.279511]), 0.372 * np.arange(1, 12), False)
DESMARAIS = ExponentialFit(  # R. N. Desmarais, AIAA 82-0687, 1982
    np.array([0.000319759140, -0.000055461471, 0.002726074362, 0.005749551566, 0.031455895072,
              0.106031126212, 0.406838011567, 0.798112357155, -0.417749229098, 0.077480713894,
              -0.012677284771, 0.001787032960]), 0.009054814793 * 2.0 ** np.arange(1, 13), True)
METHODS = {"parabolic": (np.array([-1.0, 0.0, 1.0]), LASCHKA),
           "quartic": (np.array([-1.0, -0.5, 0.0, 0.5, 1.0]), DESMARAIS)}


@numba.njit(nogil=True, cache=True)
def _fit_sums_at(u: float, k1: float, a, p, geometric: bool) -> tuple:  # pragma: no cover - compiled
    """S0 = Σ w_n, S1 = Σ p_n w_n, T1 = Σ (p_n² − k1²) w_n / (p_n² + k1²) = S0 − 2 k1² Σ w_n / (p_n² + k1²),
    T2 = Σ p_n w_n / (p_n² + k1²) with w_n = a_n e^{−p_n u} / (p_n² + k1²), at one point; e^{−p_n u} by the
    recurrence e^{−p_1 u} times (or, for a geometric fit, squared) the one before."""
    k2 = k1 * k1
    s0 = s1 = u0 = t2 = 0.0
    step = math.exp(-p[0] * u)
    decay = step
    for n in range(a.size):
        if n:
            decay = decay * decay if geometric else decay * step
        inverse = 1.0 / (k2 + p[n] * p[n])
        weight = a[n] * decay * inverse
        s1 += p[n] * weight
        s0 += weight
        weight *= inverse
        u0 += weight
        t2 += p[n] * weight
    return s0, s1, s0 - 2.0 * k2 * u0, t2


@numba.njit(nogil=True, cache=True)
def _brackets_at(u: float, k1: float, a, p, geometric: bool) -> tuple:  # pragma: no cover - compiled
    """:func:`integral_brackets` at one point."""
    s0, s1, t1, t2 = _fit_sums_at(u, k1, a, p, geometric)  # I0 = S1 − ik1 S0, J0 = u I0 + T1 − 2ik1 T2
    k2 = k1 * k1
    root = math.sqrt(1.0 + u * u)
    g = 1.0 - u / root
    return (g - k2 * s0, -k1 * s1, 2.0 * g - u / root**3 + k2 * (u * s1 - s0 + t1),
            k1 * (u * g - s1) - k2 * k1 * (u * s0 + 2.0 * t2))


@numba.njit(nogil=True, cache=True)
def _brackets_loop(u, k1, a, p, geometric, out) -> None:  # pragma: no cover - compiled
    for i in range(u.size):
        out[0, i], out[1, i], out[2, i], out[3, i] = _brackets_at(u[i], k1[i], a, p, geometric)


def integral_brackets(u: np.ndarray, k1: np.ndarray, fit: ExponentialFit) -> tuple[np.ndarray, ...]:
    """Real and imaginary parts of I1 e^{ik1u} and 3 I2 e^{ik1u} for u ≥ 0, where
    I1 = ∫_u^∞ e^{−ik1s} (1+s²)^{−3/2} ds and I2 = ∫_u^∞ e^{−ik1s} (1+s²)^{−5/2} ds:

        I1   = e^{−ik1u} [g − ik1 I0],
        3 I2 = e^{−ik1u} [(2 + ik1u) g − u (1+u²)^{−3/2} − ik1 I0 + k1² J0],

    g = 1 − u/√(1+u²), I0 = Σ a_n e^{−p_n u} / (p_n + ik1), J0 = Σ a_n e^{−p_n u} [u/(p_n + ik1) + 1/(p_n + ik1)²]
    (integration by parts, with 3 (1+s²)^{−5/2} = 2 (1+s²)^{−3/2} + d/ds[s (1+s²)^{−3/2}])."""
    u, k1 = np.broadcast_arrays(np.asarray(u, float), np.asarray(k1, float))
    out = np.empty((4, u.size))
    _brackets_loop(np.ascontiguousarray(u).ravel(), np.ascontiguousarray(k1).ravel(), fit.a, fit.p, fit.geometric,
                   out)
    return tuple(part.reshape(u.shape) for part in out)


@numba.njit(nogil=True, cache=True)
def _kernel_at(xi, yi, zi, cos_rs, sin_rs, length, omega_u, mach, a, p, geometric) -> tuple:  # pragma: no cover
    """The parts of :func:`_kernel_parts` at one point (compiled: numpy would make some forty passes)."""
    beta2 = 1.0 - mach * mach
    r2 = yi * yi + zi * zi
    if r2 < (1e-9 * length) ** 2:  # on the doublet line: K1 → −2, K2 → 4 downstream and 0 upstream, T2* = 0
        if xi > 0:
            wx = omega_u * xi
            return -2.0 * (math.cos(wx) - 1.0) * cos_rs, 2.0 * math.sin(wx) * cos_rs, 0.0, 0.0
        return 0.0, 0.0, 0.0, 0.0
    r = math.sqrt(r2)
    big_r = math.sqrt(xi * xi + beta2 * r2)
    k1 = omega_u * r
    u1 = (mach * big_r - xi) / (beta2 * r)
    f_re, f_im, s_re, s_im = _brackets_at(abs(u1), k1, a, p, geometric)
    if u1 < 0:  # I(u1 < 0) = 2 Re I(0) − e^{−ik1u1} conj(bracket at −u1)
        f_re, s_re = -f_re, -s_re
    root2 = 1.0 + u1 * u1
    root = math.sqrt(root2)
    mr = mach * r / big_r
    ratio = xi / big_r
    rr = beta2 * r2 / (big_r * big_r)
    angle = k1 * u1 + omega_u * xi  # e^{−ik1u1} of the kernel times e^{−iωx/U}
    c, s = math.cos(angle), math.sin(angle)
    a1, b1 = f_re + mr / root, f_im
    a2 = s_re + mr * (root2 * rr + 2.0 + mr * u1) / (root2 * root)
    b2 = s_im + k1 * mr * mr / root
    k1_re, k1_im = -(c * a1 + s * b1), s * a1 - c * b1  # −e^{−iφ}(a1 + i b1)
    k2_re, k2_im = c * a2 + s * b2, c * b2 - s * a2  # e^{−iφ}(a2 + i b2)
    if u1 < 0:
        s0, _, t1, _ = _fit_sums_at(0.0, k1, a, p, geometric)
        origin1, origin2 = 1.0 - k1 * k1 * s0, 2.0 + k1 * k1 * (t1 - s0)  # Re I1(0), Re 3 I2(0)
        cx, sx = math.cos(omega_u * xi), math.sin(omega_u * xi)
        k1_re -= 2.0 * origin1 * cx
        k1_im += 2.0 * origin1 * sx
        k2_re += 2.0 * origin2 * cx
        k2_im -= 2.0 * origin2 * sx
    t2 = zi * (zi * cos_rs - yi * sin_rs)
    return ((k1_re + 1.0 + ratio) * cos_rs, k1_im * cos_rs, (k2_re - 2.0 - ratio * (2.0 + rr)) * t2, k2_im * t2)


@numba.njit(nogil=True, cache=True)
def _kernel_loop(x, y, z, cos_rs, sin_rs, length, omega_u, mach, a, p, geometric, out) -> None:  # pragma: no cover
    for i in range(x.size):
        out[0, i], out[1, i], out[2, i], out[3, i] = _kernel_at(x[i], y[i], z[i], cos_rs[i], sin_rs[i], length[i],
                                                                omega_u, mach, a, p, geometric)


@numba.njit(nogil=True, cache=True)
def _kernel_block_loop(points, cos_r, sin_r, where, cos_s, sin_s, length, omega_u, mach, a, p, geometric,
                       out) -> None:  # pragma: no cover - compiled
    """The kernel parts of every receiving point (rows) and doublet point (columns): the receiving point in
    the sending line's dihedral axes, then :func:`_kernel_at`."""
    for i in range(points.shape[0]):
        for j in range(where.shape[0]):
            dx = points[i, 0] - where[j, 0]
            dy, dz = points[i, 1] - where[j, 1], points[i, 2] - where[j, 2]
            cos_rs = cos_r[i] * cos_s[j] + sin_r[i] * sin_s[j]
            sin_rs = sin_r[i] * cos_s[j] - cos_r[i] * sin_s[j]
            out[0, i, j], out[1, i, j], out[2, i, j], out[3, i, j] = _kernel_at(
                dx, dy * cos_s[j] + dz * sin_s[j], -dy * sin_s[j] + dz * cos_s[j], cos_rs, sin_rs, length[j],
                omega_u, mach, a, p, geometric)


def _kernel_parts(x: np.ndarray, y: np.ndarray, z: np.ndarray, cos_rs: np.ndarray, sin_rs: np.ndarray,
                  omega_u: float, mach: float, fit: ExponentialFit, length: np.ndarray) -> tuple[np.ndarray, ...]:
    """Real and imaginary parts of P1 and P2 (see :func:`incremental_kernel`), in real arithmetic, flat."""
    arrays = [np.ascontiguousarray(v, dtype=float).ravel() for v in (x, y, z, cos_rs, sin_rs, length)]
    out = np.empty((4, arrays[0].size))
    _kernel_loop(*arrays, float(omega_u), float(mach), fit.a, fit.p, fit.geometric, out)
    return tuple(out)


def incremental_kernel(x: np.ndarray, y: np.ndarray, z: np.ndarray, cos_rs: np.ndarray, sin_rs: np.ndarray,
                       omega_u: float, mach: float, fit: ExponentialFit,
                       length: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """P1, P2 of a doublet point at the receiving point (x, y, z) in the sending box's axes (y along its
    span, z along its normal); cos_rs, sin_rs of γr − γs; ω/U; ``length`` sets the scale below which the
    point is on the doublet's line (there K1 → −2, K2 → 4 downstream, 0 upstream, and T2* = 0).

        K1 = −I1 − M r e^{−ik1u1} / (R √(1+u1²)),
        K2 = 3 I2 + ik1 M² r² e^{−ik1u1} / (R² √(1+u1²))
             + M r [(1+u1²) β² r² / R² + 2 + M r u1 / R] e^{−ik1u1} / (R (1+u1²)^{3/2}),
        K10 = −1 − x/R,  K20 = 2 + (x/R)(2 + β² r²/R²),
        R = √(x² + β² r²), u1 = (M R − x) / (β² r), k1 = ω r / U;

    for u1 < 0, I(u1) = 2 Re I(0) − conj I(−u1) = 2 Re I(0) − e^{−ik1u1} conj(I(−u1) e^{ik1u1})."""
    p1_re, p1_im, p2_re, p2_im = _kernel_parts(x, y, z, cos_rs, sin_rs, omega_u, mach, fit, length)
    return p1_re + 1j * p1_im, p2_re + 1j * p2_im


def _polynomial(samples: list, e: np.ndarray) -> list:
    """Coefficients c_m of Σ c_m η^m through the samples at η = −e, 0, e (3) or −e, −e/2, 0, e/2, e (5)."""
    if len(samples) == 3:
        low, mid, high = samples
        return [mid, (high - low) / (2 * e), (high + low - 2 * mid) / (2 * e * e)]
    low, low_half, mid, high_half, high = samples
    even, even_half = 0.5 * (high + low) - mid, 0.5 * (high_half + low_half) - mid
    odd, odd_half = 0.5 * (high - low), 0.5 * (high_half - low_half)
    fourth = (4.0 / 3.0) * (even - 4.0 * even_half)  # E e⁴
    third = (4.0 / 3.0) * (odd - 2.0 * odd_half)  # D e³
    return [mid, (odd - third) / e, (even - fourth) / e**2, third / e**3, fourth / e**4]


def _fit_matrix(n_points: int) -> np.ndarray:
    """L (m, i): c_m = Σ_i L[m, i] P_i / e^m for the span fit through the samples (e = 1)."""
    return np.array([_polynomial([1.0 if j == i else 0.0 for j in range(n_points)], np.array(1.0))
                     for i in range(n_points)], dtype=float).T


FIT_MATRICES = {n: _fit_matrix(n) for n in (3, 5)}


def quadrature_weights(t_moments: list[np.ndarray], y: np.ndarray, e: np.ndarray, n_points: int) -> np.ndarray:
    """Real weights W_i (n_points, ...) with ∫ P(η) w(η) dη = Σ_i W_i P(η_i) for the polynomial through the
    samples, from the moments ∫ t^m w dη about t = η − ȳ: the scaled η-moments are
    N_m = e^{−m} Σ_j C(m, j) ȳ^{m−j} ∫ t^j w dη and W_i = Σ_m L[m, i] N_m (the fit is linear in the samples)."""
    inverse_e = 1.0 / e
    ratio = y * inverse_e
    g_scaled, powers = [t_moments[0]], [np.ones_like(y)]
    for j in range(1, n_points):
        g_scaled.append(t_moments[j] * inverse_e**j)
        powers.append(powers[-1] * ratio)
    scaled = np.empty((n_points, *y.shape))
    for m in range(n_points):
        scaled[m] = sum(math.comb(m, j) * powers[m - j] * g_scaled[j] for j in range(m + 1))
    return np.tensordot(FIT_MATRICES[n_points].T, scaled, axes=1)


def _span_integrals(y: np.ndarray, z: np.ndarray, e: np.ndarray, planar: np.ndarray, order: int,
                    principal: bool):
    """G_m = ∫_{−e}^{e} t^m / r² dη and H_m = ∫ t^m / r⁴ dη, t = η − ȳ, r² = t² + z̄², m ≤ order.

    F = G_0 = atan2(2e|z̄|, d)/|z̄| with d = ȳ² + z̄² − e² = (2e/d) atan(x)/x + [d < 0] π/|z̄|,
    x = 2e|z̄|/d; in the plane (|z̄| ≤ 0.001 e) the finite part 2e/(ȳ² − e²). With ``principal`` (the
    parabolic method of Rodden et al. 1971) the near-plane region |x| ≤ 0.3 keeps the principal branch,
    without π/|z̄|, as the planar limit; the quartic method (Rodden et al. 1998) adds it there too.
    H_0 = [2e(2z̄² − d)/(r_a² r_b²) + F] / (2z̄²); near the plane its 1/z̄² terms cancel analytically:
    H_0 = 2e(d + 2e²)/(d r_a² r_b²) − (e/d) ε/z̄² (+ [d < 0] π/(2|z̄|³)), ε = 1 − atan(x)/x."""
    z2 = z * z
    d = y * y + z2 - e * e
    ra2, rb2 = (y + e) ** 2 + z2, (y - e) ** 2 + z2
    log = np.log(rb2 / ra2)
    abs_z = np.abs(z)
    with np.errstate(divide="ignore", invalid="ignore"):
        x = 2.0 * e * abs_z / d
        near = np.abs(x) <= NEAR
        x2 = x * x
        series = np.zeros_like(x)  # ε / x² = 1/3 − x²/5 + x⁴/7 − …
        for n in range(6, 0, -1):
            series = (-1) ** (n + 1) / (2.0 * n + 1.0) + x2 * series
        inside = 0.0 if principal else np.where(d < 0, np.pi / abs_z, 0.0)
        f = np.where(planar, 2.0 * e / (y * y - e * e),
                     np.where(near, 2.0 * e / d * (1.0 - x2 * series) + inside,
                              np.arctan2(2.0 * e * abs_z, d) / abs_z))
    g = [f, 0.5 * log, 2.0 * e - z2 * f, -2.0 * e * y - 0.5 * z2 * log,
         (2.0 / 3.0) * e**3 + 2.0 * e * y * y - 2.0 * e * z2 + z2 * z2 * f][:order + 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        h0_far = (2.0 * e * (2.0 * z2 - d) / (ra2 * rb2) + f) / (2.0 * z2)
        h0_near = (2.0 * e * (d + 2.0 * e * e) / (d * ra2 * rb2) - e / d * (4.0 * e * e / (d * d)) * series
                   + 0.5 * inside / z2)
        h0 = np.where(planar, 0.0, np.where(near, h0_near, h0_far))
    h1 = 0.5 * (1.0 / ra2 - 1.0 / rb2)
    h = [h0, h1, f - z2 * h0, 0.5 * log - z2 * h1, 2.0 * e - 2.0 * z2 * f + z2 * z2 * h0][:order + 1]
    return g, h


def _box_geometry(p1: np.ndarray, p3: np.ndarray):
    """Midpoint, semi-width e, tan Λ and cos γ, sin γ of doublet lines from p1 to p3."""
    span = p3 - p1
    e = 0.5 * np.hypot(span[:, 1], span[:, 2])
    if np.any(e <= 0):
        bad = int(np.flatnonzero(e <= 0)[0])
        raise InputError(f"box {bad}: its quarter-chord line has no extent across the flow (e = 0)")
    return 0.5 * (p1 + p3), e, span[:, 0] / (2 * e), span[:, 1] / (2 * e), span[:, 2] / (2 * e)


@dataclass(frozen=True)
class _Senders:
    """The sending boxes' doublet lines, and the ends of the lines as shared sample points: where two boxes
    in one plane (the same dihedral) meet, the outboard end of one line is the inboard end of the next,
    and the kernel there is evaluated once (a third of the work of the parabolic fit, a fifth of the
    quartic's)."""

    mid: np.ndarray
    e: np.ndarray
    tan_sweep: np.ndarray
    cos: np.ndarray
    sin: np.ndarray
    chord: np.ndarray
    ends: np.ndarray  # (n_ends, 3) unique line ends
    end_cos: np.ndarray
    end_sin: np.ndarray
    end_length: np.ndarray
    end_index: np.ndarray  # (n_boxes, 2): the inboard and outboard end of each line among ``ends``

    @classmethod
    def of(cls, p1: np.ndarray, p3: np.ndarray, chord: np.ndarray) -> _Senders:
        mid, e, tan_sweep, cos, sin = _box_geometry(p1, p3)
        ends = np.concatenate([p1, p3])
        scale = max(float(np.abs(ends).max()), 1e-300)
        keys = np.column_stack([np.round(ends / scale, 10), np.round(np.tile(cos, 2), 9),
                                np.round(np.tile(sin, 2), 9)])
        _, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
        return cls(mid, e, tan_sweep, cos, sin, chord, ends[first], np.tile(cos, 2)[first],
                   np.tile(sin, 2)[first], np.tile(e, 2)[first], inverse.reshape(2, -1).T)


def _kernel_block(points: np.ndarray, cos_r: np.ndarray, sin_r: np.ndarray, where: np.ndarray, cos_s: np.ndarray,
                  sin_s: np.ndarray, length: np.ndarray, omega_u: float, mach: float, fit: ExponentialFit):
    """Kernel parts (rows × sample points) of doublet points ``where`` (basic) with their lines' dihedral."""
    out = np.empty((4, len(points), len(where)))
    _kernel_block_loop(np.ascontiguousarray(points), cos_r, sin_r, np.ascontiguousarray(where), cos_s, sin_s,
                       np.ascontiguousarray(np.broadcast_to(length, len(where)), dtype=float), float(omega_u),
                       float(mach), fit.a, fit.p, fit.geometric, out)
    return list(out)


def _increment_rows(rows: slice, lattice: Lattice, senders: _Senders, omega_u: float, mach: float,
                    method: str) -> np.ndarray:
    """Oscillatory increment D1 + D2 (rows × sending boxes) for the receiving boxes ``rows``."""
    etas, fit = METHODS[method]
    s = senders
    points = lattice.collocation[rows]
    cos_r, sin_r = _box_geometry(lattice.p1[rows], lattice.p3[rows])[3:]
    ends = _kernel_block(points, cos_r, sin_r, s.ends, s.end_cos, s.end_sin, s.end_length, omega_u, mach, fit)
    samples = []
    for eta in etas:
        if abs(eta) == 1.0:  # the line's inboard (−e) or outboard (+e) end
            column = s.end_index[:, 0 if eta < 0 else 1]
            samples.append([part[:, column] for part in ends])
        else:
            where = s.mid + (eta * s.e)[:, None] * np.column_stack([s.tan_sweep, s.cos, s.sin])
            samples.append(_kernel_block(points, cos_r, sin_r, where, s.cos, s.sin, s.e, omega_u, mach, fit))
    dy, dz = points[:, 1, None] - s.mid[None, :, 1], points[:, 2, None] - s.mid[None, :, 2]
    y = dy * s.cos + dz * s.sin
    z = -dy * s.sin + dz * s.cos
    e2d = np.broadcast_to(s.e, y.shape)
    planar = np.abs(z) <= PLANAR * s.e
    n_points = len(etas)
    g, h = _span_integrals(y, z, e2d, planar, n_points - 1, principal=method == "parabolic")
    over_r2, over_r4 = quadrature_weights(g, y, e2d, n_points), quadrature_weights(h, y, e2d, n_points)
    for w in over_r4:
        w[planar] = 0.0
    real = sum(w2 * p[0] + w4 * p[2] for w2, w4, p in zip(over_r2, over_r4, samples, strict=True))
    imag = sum(w2 * p[1] + w4 * p[3] for w2, w4, p in zip(over_r2, over_r4, samples, strict=True))
    total = real + 1j * imag
    return total * (-s.chord / (8.0 * np.pi))


def _increment(lattice: Lattice, p1: np.ndarray, p3: np.ndarray, chord: np.ndarray, omega_u: float, mach: float,
               method: str, out: np.ndarray, sign: float = 1.0) -> None:
    """Add the oscillatory increment of the sending boxes (p1, p3, chord) to ``out``, in row blocks on
    as many threads as cores (numpy releases the GIL in its array loops)."""
    senders = _Senders.of(p1, p3, chord)
    pairs = min(max(lattice.n * len(p1) // DIVISOR[len(METHODS[method][0])], PAIRS[0]), PAIRS[1])
    step = max(1, pairs // len(p1))
    blocks = [slice(s, min(s + step, lattice.n)) for s in range(0, lattice.n, step)]

    def work(rows: slice) -> None:
        out[rows] += sign * _increment_rows(rows, lattice, senders, omega_u, mach, method)

    with ThreadPoolExecutor(max_workers=min(len(blocks), os.cpu_count() or 1)) as pool:
        list(pool.map(work, blocks))


def dlm_aic(lattice: Lattice, mach: float, reduced_frequency: float, reference_chord: float,
            xz_symmetry: bool = False, method: str = "quartic", antisymmetric: bool = False) -> np.ndarray:
    """A_jj(k), complex (n, n): w/U = A_jj Δc_p for harmonic motion at k = ω c_ref / (2U).

    ``method``: 'quartic' (5-point span fit, Desmarais' integrals; Nastran's) or 'parabolic' (3 points,
    Laschka's). With ``xz_symmetry`` the mirror image of every box (y → −y), carrying the same Δc_p,
    is included (symmetric motion of a half model), or with ``antisymmetric`` the opposite Δc_p."""
    if method not in METHODS:
        raise InputError(f"DLM method '{method}': use one of {sorted(METHODS)}")
    if not 0 <= mach < 1:
        raise InputError(f"Mach {mach}: the doublet lattice is for subsonic flow, 0 <= M < 1")
    if not np.isfinite(reduced_frequency) or reduced_frequency < 0:
        raise InputError(f"reduced frequency k = {reduced_frequency}: must be finite and >= 0")
    if not reference_chord > 0:
        raise InputError(f"reference chord {reference_chord}: must be positive (AEROS/AERO REFC)")
    out = np.zeros((lattice.n, lattice.n), complex)
    aic(lattice, mach, xz_symmetry, out=out.real, antisymmetric=antisymmetric)  # the steady part, in place
    if reduced_frequency == 0:
        return out
    omega_u = 2.0 * reduced_frequency / reference_chord
    _increment(lattice, lattice.p1, lattice.p3, lattice.chord, omega_u, mach, method, out)
    if xz_symmetry:
        mirror = np.array([1.0, -1.0, 1.0])
        _increment(lattice, lattice.p3 * mirror, lattice.p1 * mirror, lattice.chord, omega_u, mach, method, out,
                   -1.0 if antisymmetric else 1.0)
    return out
