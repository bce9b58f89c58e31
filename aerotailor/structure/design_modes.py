"""Normal modes as a function of laminate design, with exact eigenvalue and eigenvector derivatives.

The shells of each design zone take their membrane, coupling, bending and transverse shear stiffness
(A, B, D, H; material axes) and laminate mass per area from the design; everything else, their
non-structural mass included, stays as in the model. The zones' quadrilaterals are the model's own
(MITC4 with Taylor's incompatible membrane modes condensed; zones take no triangles: MIN3's shear factor
is not linear in the laminate). Element by element K_e = K_L(C) − K_qc(C) K_cc(C)⁻¹ K_qc(C)ᵀ with K_L,
K_qc and K_cc linear in C (:func:`~aerotailor.structure.shell.incompatible_mode_coupling`), so on the free
set, P_z = Σ_p c_zp P_zp the zone's couplings with its elements' modes and K_cc,z block diagonal,

    K_ff(x) = K0 + Σ_z (Σ_p c_zp K_zp − P_z K_cc,z⁻¹ P_zᵀ),   M_ff(x) = M0 + Σ_z m_z M_z.

K is homogeneous of degree one in each zone's parameters c_z, so with the tangents at the design
T_zp = ∂K/∂c_zp = K_zp − P_zp X_z − X_zᵀ P_zpᵀ + X_zᵀ K_cc,zp X_z (X_z = K_cc,z⁻¹ P_zᵀ; the D and H
parameters' are K_zp alone), K = K0 + Σ_z Σ_p c_zp T_zp (Euler). Derivatives of a distinct eigenpair
(λ, φ), φᵀ M φ = 1: dλ = φᵀ (dK − λ dM) φ; dφ by Nelson's method (AIAA J. 14(9), 1976): solve
(K − λ M) v = −(dK − λ dM − dλ M) φ with the largest component of φ held at zero, then
dφ = v + c φ with c = −φᵀ M v − ½ φᵀ dM φ.

Reverse (adjoint) form for one seed (λ̄, φ̄) of a mode, s = Rᵀ φ̄ on the free set (R the output rows): with
r = s − (sᵀφ) M φ (zero at the held DOF) and w = (K − λM)⁻¹ r on the same held system,

    λ̄ dλ + φ̄ᵀ R dφ = −wᵀ dK φ + λ wᵀ dM φ + (λ̄ + wᵀ M φ) φᵀ (dK − λ dM) φ − ½ (sᵀφ) φᵀ dM φ:

one right-hand side per mode and seed instead of one per design parameter.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, replace

import numpy as np
import scipy.sparse as sp

from aerotailor.errors import InputError
from aerotailor.structure.assembly import assemble, mass_matrix, shell_subset, stiffness_matrix
from aerotailor.structure.constraints import congruence, reduce
from aerotailor.structure.eigensolver import PencilFactor
from aerotailor.structure.model import StructuralModel
from aerotailor.structure.modes import solve_eigen
from aerotailor.structure.shell import incompatible_mode_coupling
from aerotailor.structure.symmetry import symmetric_basis

# the 21 independent entries of a zone: (block, i, j) with block A, B, D (3x3) or H (2x2), i <= j
PARAMETERS = [(block, i, j) for block in "ABD" for i in range(3) for j in range(i, 3)] + \
             [("H", i, j) for i in range(2) for j in range(i, 2)]
N_MEMBRANE = 12  # the A and B parameters, the first twelve: those the incompatible modes couple with
# a shell's laminate as the mirror image of its zone's (``mirror``, as aerotailor.glider.deck.mirror_kinds):
# 1 the plies in reverse order (B → −B), 2 the angles negated (the xx-xy, yy-xy entries of A, B, D and H's xz-yz)
MIRROR_SIGNS = np.array([np.ones(len(PARAMETERS)),
                         [-1.0 if block == "B" else 1.0 for block, _, _ in PARAMETERS],
                         [-1.0 if (block == "H" and i != j) or (block != "H" and (i == 2) != (j == 2)) else 1.0
                          for block, i, j in PARAMETERS]])


def _unit_constitutive(block: str, i: int, j: int) -> tuple[np.ndarray, np.ndarray]:
    """ABD (6x6) and H (2x2) of the symmetric unit pattern of one parameter."""
    abd, shear = np.zeros((6, 6)), np.zeros((2, 2))
    if block == "H":
        shear[i, j] = shear[j, i] = 1.0
        return abd, shear
    if block == "A":
        abd[i, j] = abd[j, i] = 1.0
    elif block == "D":
        abd[3 + i, 3 + j] = abd[3 + j, 3 + i] = 1.0
    else:  # B appears in both off-diagonal blocks of [[A, B], [B, D]]
        for a, b in ((i, j), (j, i)):
            abd[a, 3 + b] = abd[3 + b, a] = 1.0
    return abd, shear


@dataclass
class DesignModes:
    """Elastic modes of one design: ``omega2`` (n,), ``shapes`` (n_out, n); the free-set matrices and
    eigenvectors they came from, so that the derivatives can follow without a second eigen solve;
    ``derivatives`` (``d*_dA`` etc. as (..., zones, 3, 3), ``d*_dmass`` (..., zones), with respect to each
    input entry as given) once :meth:`ZonedModes.differentiate` has run; ``k_basis`` the stiffness
    tangents T_zp at the design (:attr:`ZonedModes.k_basis`)."""

    omega2: np.ndarray
    shapes: np.ndarray
    stiffness: sp.csr_matrix
    mass: sp.csr_matrix
    vectors: np.ndarray
    k_basis: list[sp.csr_matrix]
    derivatives: dict[str, np.ndarray] | None = None


class ZonedModes:
    """Normal modes of ``model`` with the shells of ``zones[e] = z >= 0`` designed by zone ``z``; with
    ``symmetric`` only those symmetric about the xz plane (:mod:`~aerotailor.structure.symmetry`; the zones
    must then be mirror-symmetric too), the ``n_skip`` lowest (rigid-body) ones skipped; ``mass`` the model's
    M (:func:`~aerotailor.structure.assembly.mass_matrix`) where the caller has it already; ``mirror[e]`` (0, 1
    or 2, see MIRROR_SIGNS) how shell e's laminate mirrors its zone's (its parameters c_zp times the signs).

    :meth:`matrices` gives K and M of a design and sets ``k_basis``: per zone the stiffness tangents at that
    design stacked, (21 n × n), so that ``(k_basis[z] @ u).reshape(21, n)`` holds ∂K/∂c_zp u for every
    parameter p; ``m_basis[z]`` (n × n) is ∂M/∂m_z, the same for every design."""

    def __init__(self, model: StructuralModel, zones: np.ndarray, n_zones: int, output_dofs: np.ndarray,
                 n_modes: int, n_skip: int = 0, tolerance: float = 1e-6, symmetric: bool = False,
                 mass: sp.csr_matrix | None = None, mirror: np.ndarray | None = None) -> None:
        if model.aset_dofs is not None:
            raise InputError(f"{model.source}: design sensitivities do not support ASET (Guyan) reduction")
        zones = np.asarray(zones, dtype=np.int64)
        if zones.shape != model.shells.ids.shape or zones.max(initial=-1) >= n_zones:
            raise InputError(f"zones: one entry per shell in 0..{n_zones - 1} or -1 expected")
        mirror = np.zeros_like(zones) if mirror is None else np.asarray(mirror, dtype=np.int64)
        if mirror.shape != zones.shape or np.any((mirror < 0) | (mirror >= len(MIRROR_SIGNS))):
            raise InputError(f"mirror: one entry per shell in 0..{len(MIRROR_SIGNS) - 1} expected")
        if model.shell_formulation != "mitc4" and np.any(zones >= 0):
            raise InputError(f"{model.source}: design sensitivities take MITC4 shells (their stiffness is linear in "
                             f"the laminate), not shell formulation {model.shell_formulation!r}")
        designed_trias = model.shells.ids[(zones >= 0) & model.shells.is_tria]
        if len(designed_trias):
            raise InputError(f"{model.source}: CTRIA3 {', '.join(map(str, designed_trias[:5]))} "
                             f"({len(designed_trias)} in all) lie in design zones; design sensitivities take "
                             "CQUAD4 only (a triangle's MIN3 shear factor is not linear in the laminate)")
        self.n_zones, self.n_modes, self.n_skip, self.tolerance = n_zones, n_modes, n_skip, tolerance
        self.symmetric = symmetric
        self.output_dofs = np.asarray(output_dofs, dtype=np.int64)
        shells = model.shells
        designed = zones >= 0
        m_full = mass_matrix(model) if mass is None else mass
        if designed.any():
            fixed = replace(model, shells=_select(shells, ~designed))
            k0, m0 = assemble(fixed)
            _, _, self.reduction = reduce(model, stiffness_matrix(model), m_full)
        else:  # no design zones: the model is the fixed part, K and M built once
            k0, m0 = stiffness_matrix(model), m_full
            _, _, self.reduction = reduce(model, k0, m0)
        t = self.reduction.transform
        if symmetric:  # the xz-symmetric motions only: u = T P u_s
            t = (t @ symmetric_basis(model.points, self.reduction, model.source)).tocsr()
        self.transform = t  # u = T (P) u_f: the free (symmetric) set to every DOF
        self.output_rows = t[self.output_dofs]
        if designed.any():  # the design zones' non-structural mass (NSM of their PCOMP/PSHELL) stays: μ_z is designed
            zone_shells = _select(shells, designed)
            nsm_only = replace(zone_shells, mass_per_area=np.zeros_like(zone_shells.mass_per_area),
                               thickness_ratio=np.ones_like(zone_shells.thickness_ratio))
            m0 = m0 + mass_matrix(_only_shells(model, nsm_only))
        self.k0, self.m0 = congruence(t, k0), congruence(t, m0)
        # per zone the matrices K_zp of its 21 parameters without the incompatible modes, the couplings P_zp
        # (n × 4 n_e) of the A and B parameters with its elements' modes and their K_cc,zp (12, n_e, 4, 4);
        # and the zone's mass per unit mass per area
        self.linear_basis: list[list[sp.csr_matrix]] = []
        self.couplings: list[list[sp.csr_matrix]] = []
        self.mode_stiffness: list[np.ndarray] = []
        self.m_basis: list[sp.csr_matrix] = []
        for z in range(n_zones):
            part = _select(shells, zones == z)
            signs = MIRROR_SIGNS[mirror[zones == z]][:, :, None, None]  # (n_e, 21, 1, 1)
            row = []
            couplings, mode_stiffness = [], np.zeros((N_MEMBRANE, len(part.ids), 4, 4))
            for p, (block, i, j) in enumerate(PARAMETERS):
                abd, shear = _unit_constitutive(block, i, j)
                unit = replace(part, abd=signs[:, p] * abd, shear=signs[:, p] * shear,
                               mass_per_area=np.zeros_like(part.mass_per_area), nsm=np.zeros_like(part.nsm),
                               thickness_ratio=np.ones_like(part.thickness_ratio))
                k = stiffness_matrix(_only_shells(model, unit), incompatible_modes=False)
                row.append(congruence(t, k))
                if p < N_MEMBRANE:
                    coupling, mode_stiffness[p] = incompatible_mode_coupling(unit, model.points.xyz)
                    couplings.append((t.T @ _mode_columns(model, part.nodes, coupling)).tocsr())
            self.linear_basis.append(row)
            self.couplings.append(couplings)
            self.mode_stiffness.append(mode_stiffness)
            unit = replace(part, abd=np.zeros_like(part.abd), shear=np.zeros_like(part.shear),
                           mass_per_area=np.ones_like(part.mass_per_area), nsm=np.zeros_like(part.nsm),
                           thickness_ratio=np.ones_like(part.thickness_ratio))
            m = mass_matrix(_only_shells(model, unit))
            self.m_basis.append(congruence(t, m))
        self.k_basis: list[sp.csr_matrix] | None = None  # the tangents at the design of the last matrices()
        self._design: tuple[bytes, sp.csr_matrix, list[sp.csr_matrix]] | None = None  # that design, its K_ff
        self._pencil: PencilFactor | None = None  # Nelson's systems, analysed once for every design
        self._union: tuple[sp.csr_matrix, sp.csr_matrix] | None = None  # _patterns(), formed once
        self._adjoint_pencils: list[PencilFactor] = []  # one per mode: the adjoint's factors kept for every seed
        self._adjoint: tuple[DesignModes, list] | None = None  # the design they are factored for, their solvers

    @staticmethod
    def parameters(a: np.ndarray, b: np.ndarray, d: np.ndarray, h: np.ndarray) -> np.ndarray:
        """Zone parameters (zones, 21) from A, B, D (zones,3,3) and H (zones,2,2), symmetrised."""
        blocks = {"A": a, "B": b, "D": d, "H": h}
        return np.stack([0.5 * (blocks[k][:, i, j] + blocks[k][:, j, i]) for k, i, j in PARAMETERS], axis=1)

    def matrices(self, params: np.ndarray, mass: np.ndarray) -> tuple[sp.csr_matrix, sp.csr_matrix]:
        """K_ff and M_ff of the design (``params`` (zones, 21), ``mass`` (zones,)); ``k_basis`` then holds its
        stiffness tangents."""
        params = np.ascontiguousarray(params, dtype=float)
        key = params.tobytes()
        if self._design is None or self._design[0] != key:
            k = self.k0.copy()
            tangents = []
            for z in range(self.n_zones):
                k = k + sum(c * basis for c, basis in zip(params[z], self.linear_basis[z], strict=True))
                if not self.couplings[z]:  # a zone without incompatible modes (append_zone): K linear in c
                    tangents.append(sp.vstack(self.linear_basis[z], format="csr"))
                    continue
                correction, corrections = self._condensed(z, params[z])
                k = k - correction
                tangents.append(sp.vstack([basis - corrections[p] if p < N_MEMBRANE else basis
                                           for p, basis in enumerate(self.linear_basis[z])], format="csr"))
            self._design = (key, k.tocsr(), tangents)
        self.k_basis = self._design[2]
        m = self.m0.copy()
        for z in range(self.n_zones):
            m = m + mass[z] * self.m_basis[z]
        return self._design[1], m

    def with_mass_change(self, change: sp.spmatrix) -> ZonedModes:
        """A copy on the same bases and K for every design whose M0 is raised by ``change`` (on the model's DOFs:
        another mass case of the same structure), with caches and factors of its own."""
        modes = copy.copy(self)
        modes.m0 = self.m0 + congruence(self.transform, sp.csr_matrix(change))
        modes._design, modes._pencil, modes._adjoint_pencils, modes._adjoint = None, None, [], None
        modes._union = None
        return modes

    def append_zone(self, stiffness: sp.csr_matrix, mass: sp.csr_matrix, nominal: float, nominal_mass: float) -> None:
        """One more design zone whose K and M are linear in two numbers (e.g. a bar group's E t and ρ t): its
        first parameter's basis ``stiffness`` and its mass basis ``mass`` on the free (symmetric) set; their
        ``nominal`` multiples leave K0 and M0, so that the zone at the nominal values gives the model as built."""
        empty = sp.csr_matrix(stiffness.shape)
        self.linear_basis.append([sp.csr_matrix(stiffness)] + [empty] * (len(PARAMETERS) - 1))
        self.couplings.append([])
        self.mode_stiffness.append(np.zeros((N_MEMBRANE, 0, 4, 4)))
        self.m_basis.append(sp.csr_matrix(mass))
        self.k0 = self.k0 - nominal * stiffness
        self.m0 = self.m0 - nominal_mass * mass
        self.n_zones += 1
        self._design, self._pencil, self._adjoint_pencils, self._adjoint = None, None, [], None
        self._union = None

    def _condensed(self, z: int, c: np.ndarray) -> tuple[sp.csr_matrix, list[sp.csr_matrix]]:
        """Zone z's incompatible modes condensed at its parameters ``c`` (21,): P K_cc⁻¹ Pᵀ and its derivative
        by each A and B parameter, P_p X + Xᵀ P_pᵀ − Xᵀ K_cc,p X (X = K_cc⁻¹ Pᵀ)."""
        couplings, stiffness = self.couplings[z], self.mode_stiffness[z]
        n_e = stiffness.shape[1]
        rows = (4 * np.arange(n_e)[:, None, None] + np.arange(4)[:, None]).repeat(4, axis=2).ravel()
        cols = (4 * np.arange(n_e)[:, None, None] + np.arange(4)[None, :]).repeat(4, axis=1).ravel()

        def block_diagonal(blocks: np.ndarray) -> sp.csr_matrix:
            return sp.csr_matrix((blocks.ravel(), (rows, cols)), shape=(4 * n_e, 4 * n_e))

        coupling = sum(c[p] * couplings[p] for p in range(N_MEMBRANE))
        x = (block_diagonal(np.linalg.inv(np.einsum("p,peij->eij", c[:N_MEMBRANE], stiffness))) @ coupling.T).tocsr()
        corrections = []
        for p in range(N_MEMBRANE):
            product = couplings[p] @ x
            term = product + product.T
            if np.any(stiffness[p]):
                term = term - x.T @ block_diagonal(stiffness[p]) @ x
            corrections.append(term.tocsr())
        return (coupling @ x).tocsr(), corrections

    def solve(self, a, b, d, h, mass, derivatives: bool = True) -> DesignModes:
        """The elastic modes (after the n_skip lowest) of the design, each signed so that its largest
        free-set component is positive; with ``derivatives`` their derivatives too."""
        k, m = self.matrices(self.parameters(a, b, d, h), mass)
        values, vectors = solve_eigen(k, m, self.n_skip + self.n_modes, tolerance=self.tolerance)
        values, vectors = values[self.n_skip:], vectors[:, self.n_skip:]
        biggest = np.argmax(np.abs(vectors), axis=0)
        vectors = vectors * np.sign(vectors[biggest, np.arange(vectors.shape[1])])
        modes = DesignModes(values, self.output_rows @ vectors, k, m, vectors, self.k_basis)
        return self.differentiate(modes) if derivatives else modes

    def differentiate(self, modes: DesignModes) -> DesignModes:
        """``modes`` with their derivatives (computed once)."""
        if modes.derivatives is None:
            modes.derivatives = self._derivatives(modes.stiffness, modes.mass, modes.omega2, modes.vectors,
                                                  modes.k_basis)
        return modes

    def _patterns(self) -> tuple[sp.csr_matrix, sp.csr_matrix]:
        """The union of every design's K and M patterns (|K0| + Σ |K_zp| + Σ |P_z| |P_z|ᵀ over the
        elements' modes, |M0| + Σ |M_z|), formed once."""
        if self._union is not None:
            return self._union
        k_pattern = abs(self.k0)
        for z, row in enumerate(self.linear_basis):
            k_pattern = k_pattern + sum(abs(basis) for basis in row)
            if self.couplings[z]:
                n_e = self.mode_stiffness[z].shape[1]
                coupling = sum(abs(p) for p in self.couplings[z])
                blocks = sp.kron(sp.identity(n_e), np.ones((4, 4)), format="csr")
                k_pattern = k_pattern + coupling @ blocks @ coupling.T
        self._union = (k_pattern, abs(self.m0) + sum(abs(m) for m in self.m_basis))
        return self._union

    def _pencil_factor(self) -> PencilFactor:
        """One PARDISO analysis for the union of every design's K and M patterns."""
        if self._pencil is None:
            self._pencil = PencilFactor(*self._patterns())
        return self._pencil

    def adjoint(self, modes: DesignModes, omega2_bar: np.ndarray, shapes_bar: np.ndarray,
                keep: bool = True) -> dict[str, np.ndarray]:
        """λ̄ᵀ dλ + Σ_i φ̄_iᵀ dφ_i (the reverse product of ``omega2`` and ``shapes``) by each input entry, as
        :func:`parameter_entries` gives them: ``omega2_bar`` (n_modes,), ``shapes_bar`` (n_out, n_modes). One
        solve per mode with a seed. With ``keep`` on factors of K − λ_i M kept for the design (one PARDISO
        analysis per mode, once; the factors of every mode in memory together), so that further seeds of the
        same design cost a solve per mode; without, each mode factored for this seed alone on Nelson's pencil
        (one analysis, one factor in memory at a time): for one seed per design."""
        nz, n_par = self.n_zones, len(PARAMETERS)
        values, vectors = modes.omega2, modes.vectors
        biggest = np.argmax(np.abs(vectors), axis=0)
        if np.any(np.diff(values) <= 1e-8 * np.abs(values[1:])):
            raise InputError("repeated eigenvalues among the design modes: their derivatives are not defined")
        solvers = self._kept_factors(modes, biggest) if keep else None
        if not keep:
            pencil = self._pencil_factor()
            pencil.set_pencil(modes.stiffness, modes.mass)
        gradient = np.zeros((nz, n_par + 1))
        seeds = self.output_rows.T @ shapes_bar  # s_i = Rᵀ φ̄_i, (n, n_modes)
        for mode in np.nonzero(np.any(seeds != 0.0, axis=0) | (omega2_bar != 0.0))[0]:
            lam, phi, s = values[mode], vectors[:, mode], seeds[:, mode]
            m_phi = modes.mass @ phi
            s_phi = s @ phi
            r = s - s_phi * m_phi
            r[biggest[mode]] = 0.0
            w = np.zeros_like(r)
            if np.any(r != 0.0):
                solve = solvers[mode] if keep else pencil.factor(lam, biggest[mode:mode + 1],
                                                                 f"the adjoint system of mode {mode + 1}")
                w = solve(r)
            a = omega2_bar[mode] + w @ m_phi
            for z in range(nz):
                k_phi = (modes.k_basis[z] @ phi).reshape(n_par, -1)
                gradient[z, :n_par] += a * (k_phi @ phi) - k_phi @ w
                m_z_phi = self.m_basis[z] @ phi
                phi_m_phi = phi @ m_z_phi
                gradient[z, n_par] += lam * (w @ m_z_phi) - (a * lam + 0.5 * s_phi) * phi_m_phi
        return parameter_entries(gradient)

    def _kept_factors(self, modes: DesignModes, biggest: np.ndarray) -> list:
        """The solvers of K − λ_i M (the largest component of φ_i held) of every mode of ``modes``, factored once
        per design on pencils of their own."""
        if self._adjoint is None or self._adjoint[0] is not modes:
            while len(self._adjoint_pencils) < len(modes.omega2):
                self._adjoint_pencils.append(PencilFactor(*self._patterns()))
            first = self._adjoint_pencils[0]
            first.set_pencil(modes.stiffness, modes.mass)
            solvers = []
            for mode, (lam, pencil) in enumerate(zip(modes.omega2, self._adjoint_pencils, strict=False)):
                pencil._k, pencil._m = first._k, first._m  # the same pattern: K and M on it converted once
                solvers.append(pencil.factor(lam, biggest[mode:mode + 1], f"the adjoint system of mode {mode + 1}"))
            self._adjoint = (modes, solvers)
        return self._adjoint[1]

    def _derivatives(self, k, m, values, vectors, k_basis) -> dict[str, np.ndarray]:
        nz, n_par, n_modes = self.n_zones, len(PARAMETERS), len(values)
        n = len(vectors)
        biggest = np.argmax(np.abs(vectors), axis=0)
        gaps = np.diff(values)
        if np.any(gaps <= 1e-8 * np.abs(values[1:])):
            raise InputError("repeated eigenvalues among the design modes: their derivatives are not defined")
        d_omega = np.zeros((n_modes, nz, n_par + 1))
        d_shape = np.zeros((len(self.output_dofs), n_modes, nz, n_par + 1))
        n_k = nz * n_par
        pencil = self._pencil_factor()
        pencil.set_pencil(k, m)
        # right-hand sides as rows (n_rhs × n, C order), i.e. the column-major n × n_rhs that PARDISO takes:
        # the n_k stiffness parameters (dM = 0), then the zone masses (dK = 0)
        rows = np.empty((n_k + nz, n))
        for mode in range(n_modes):
            lam, phi = values[mode], vectors[:, mode]
            for z in range(nz):  # −(dK − λ dM) φ
                rows[z * n_par:(z + 1) * n_par] = (k_basis[z] @ phi).reshape(n_par, n)
                rows[n_k + z] = -lam * (self.m_basis[z] @ phi)
            rows *= -1.0
            dlam = -(rows @ phi)  # dλ = φᵀ (dK − λ dM) φ
            m_phi = m @ phi
            rows += dlam[:, None] * m_phi  # + dλ M φ
            rows[:, biggest[mode]] = 0.0  # v there is zero: K − λM without that DOF is nonsingular
            v = pencil.factor(lam, biggest[mode:mode + 1], f"Nelson's system of mode {mode + 1}")(rows.T)
            c = -(m_phi @ v)  # φᵀ M v, M symmetric
            c[n_k:] -= 0.5 * np.array([phi @ (self.m_basis[z] @ phi) for z in range(nz)])
            dphi = self.output_rows @ v + np.outer(self.output_rows @ phi, c)
            d_omega[mode, :, :n_par] = dlam[:n_k].reshape(nz, n_par)
            d_omega[mode, :, n_par] = dlam[n_k:]
            d_shape[:, mode, :, :n_par] = dphi[:, :n_k].reshape(-1, nz, n_par)
            d_shape[:, mode, :, n_par] = dphi[:, n_k:]
        return _to_inputs(d_omega, d_shape)


def _to_inputs(d_omega: np.ndarray, d_shape: np.ndarray) -> dict[str, np.ndarray]:
    """Derivatives with respect to parameters → with respect to each entry of the A, B, D, H inputs."""
    out = {}
    for name, arr in (("omega2", d_omega), ("shapes", d_shape)):
        for block, values in parameter_entries(arr).items():
            out[f"d{name}_d{block}"] = values
    return out


def parameter_entries(arr: np.ndarray) -> dict[str, np.ndarray]:
    """(..., zones, 21 + 1) derivatives by the zone parameters and mass per area → by each entry of the
    inputs: ``A``, ``B``, ``D`` (..., zones, 3, 3), ``H`` (..., zones, 2, 2) and ``mass`` (..., zones). A
    parameter is the mean of entries (i, j) and (j, i), so each gets half of an off-diagonal derivative."""
    lead = arr.shape[:-2]
    nz = arr.shape[-2]
    blocks = {"A": np.zeros((*lead, nz, 3, 3)), "B": np.zeros((*lead, nz, 3, 3)),
              "D": np.zeros((*lead, nz, 3, 3)), "H": np.zeros((*lead, nz, 2, 2))}
    for p, (block, i, j) in enumerate(PARAMETERS):
        value = arr[..., p]
        if i == j:
            blocks[block][..., i, i] = value
        else:
            blocks[block][..., i, j] = 0.5 * value
            blocks[block][..., j, i] = 0.5 * value
    return blocks | {"mass": arr[..., len(PARAMETERS)]}


def _mode_columns(model: StructuralModel, nodes: np.ndarray, coupling: np.ndarray) -> sp.csr_matrix:
    """Element couplings (n_e, 24, 4) in basic with their elements' incompatible modes → a matrix over all
    DOFs (n_dof × 4 n_e), the grids' displacement systems applied (rows T q per grid, T with the CD axes
    as rows, as :func:`~aerotailor.structure.assembly.to_displacement_systems` turns an element's K)."""
    n_e = len(nodes)
    axes = model.points.cd_axes[nodes]  # (n_e, 4, 3, 3)
    coupling = np.einsum("enij,enhjm->enhim", axes, coupling.reshape(n_e, 4, 2, 3, 4)).reshape(n_e, 24, 4)
    dofs = (model.points.dof_offset[nodes][:, :, None] + np.arange(6)).reshape(n_e, 24)
    rows = np.broadcast_to(dofs[:, :, None], coupling.shape).ravel()
    cols = np.broadcast_to(4 * np.arange(n_e)[:, None, None] + np.arange(4), coupling.shape).ravel()
    return sp.csr_matrix((coupling.ravel(), (rows, cols)), shape=(model.points.n_dof, 4 * n_e))


def _select(shells, mask: np.ndarray):
    return shell_subset(shells, np.where(mask)[0])


def _only_shells(model: StructuralModel, shells) -> StructuralModel:
    """The model with only the given shells: no beams, masses, springs, bushes or solids (for basis matrices)."""
    empty_beams = replace(model.beams, **{f: None if getattr(model.beams, f) is None else getattr(model.beams, f)[:0]
                                          for f in model.beams.__dataclass_fields__})  # the optional CBEAM centres
    empty_masses = replace(model.masses, node=model.masses.node[:0], matrix=model.masses.matrix[:0],
                           ids=model.masses.ids[:0], scalar_dofs=model.masses.scalar_dofs[:0],
                           scalar_values=model.masses.scalar_values[:0])
    empty_springs = replace(model.springs, dofs=model.springs.dofs[:0], stiffness=model.springs.stiffness[:0],
                            genel_dofs=[], genel_matrices=[], bush_nodes=model.springs.bush_nodes[:0],
                            bush_matrices=model.springs.bush_matrices[:0])
    return replace(model, shells=shells, beams=empty_beams, masses=empty_masses, springs=empty_springs, solids=[])
