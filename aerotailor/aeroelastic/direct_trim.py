"""Longitudinal trim of the free elastic aircraft on the whole structure, without modal truncation (the
static aeroelastic solution of Nastran's SOL 144), with exact design derivatives.

Mean axes (inertia relief): for a load ℓ the elastic deformation u = G ℓ solves the bordered system
(:func:`aerotailor.structure.load_ritz.mean_axis_solver`)

    [K    M R] [u]   [ℓ]
    [RᵀM   0 ] [λ] = [0]      (Rᵀ M u = 0; K u = ℓ − M R λ, the load less its rigid-body inertia)

with R the rigid-body motions (x, z and pitch on the symmetric half of ZonedModes, else all six);
G = Σ φ φᵀ / ω² over every elastic mode, so this is the modal trim of
:mod:`aerotailor.aeroelastic.trim` with all modes. The elastic unknowns are the lattice boxes' elastic
normalwash x = D_s u_a (n_b of them, however fine the structure): per q∞ the boxes' Δc_p is
π = A_jj⁻¹ (x + w_u u) (A_jj the AIC, w_u the normalwash of α, q̂, δ and the α = 0 shape), their load on the
spline DOFs a h = G_Aᵀ π (G_A = diag(area) G_s), and u_a = q∞ F_aa h with the flexibility F = S_o G S_aᵀ
between the output DOFs o (a first, then the deformation grids) and a. With T = D_s F_aa G_Aᵀ (n_b × n_b,
once per structure: the structure solved for the n_b load patterns S_aᵀ G_Aᵀ), per flight point

    x − q∞ T A_jj⁻¹ (x + w_α α + w_δ δ) = q∞ T A_jj⁻¹ (w_q q̂ + w_0)
    w_Lᵀ π = n_z m g / q∞,   (w_M + x_cg w_L)ᵀ π = 0                (lift = n_z × weight; moment about the CG)

and u_o = q∞ (F_oa G_Aᵀ) π; rows linear in the displacements (the elements' strains ε = S u) join the
output rows S_o, so that they come with the trim and its derivatives at the cost of the deformation outputs.
It is the algebra of the trim on the spline DOFs with the work matrix
W = G_Aᵀ A_jj⁻¹ D_s (n_a × n_a; :attr:`FlightTerms.work`, :attr:`FlightTerms.forces` for the modal chain).
Design derivatives: dG ℓ = −[I 0] A⁻¹ (dA [u; λ]), A the bordered matrix, dA = [[dK, dM R], [Rᵀ dM, 0]]:
the trim system's own solve (implicit function) on the boxes' normalwash of it, D_s S_a dG ℓ = −Vᵀ dA [u; λ]
with the adjoint V = A⁻¹ [S_aᵀ D_sᵀ; 0] once per structure, then one block solve per flight point for all
parameters.
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from threadpoolctl import threadpool_limits

from aerotailor.aeroelastic.flight import FlightCondition, G
from aerotailor.aeroelastic.trim import TrimEquations, TrimError, longitudinal, solve_trim
from aerotailor.errors import InputError
from aerotailor.structure.design_modes import PARAMETERS, ZonedModes
from aerotailor.structure.load_ritz import mean_axis_solver
from aerotailor.structure.mass_properties import rigid_body_modes
from aerotailor.structure.row_threads import cores

LONGITUDINAL = [0, 2, 4]  # x and z translation and pitch: the rigid motions of the symmetric half
RHS_ENTRIES = 1e8  # right-hand sides of the structure solved a block of about 0.8 GB at a time


@dataclass
class FlightTerms:
    """The steady aerodynamic terms of the flight points on the lattice's n_b boxes, per q∞ (the AIC A_jj
    at each point's Mach number), and the splines between the boxes and the n_a spline DOFs."""

    influence: np.ndarray  # (n_points, n_b, n_b) A_jj⁻¹: box Δc_p per unit box normalwash
    pressures: np.ndarray  # (n_points, n_b, 4) A_jj⁻¹ w_u: box Δc_p of unit α, q̂, δ and of the α = 0 shape
    balances: np.ndarray  # (n_points, n_b, 3) A_jj⁻ᵀ w: lift, moment about the origin, root bending per unit
    # box normalwash (w the box weights: area times normal component times arm)
    lift_r: np.ndarray  # (n_points, 4) w_Lᵀ A_jj⁻¹ w_u
    moment_r: np.ndarray  # (n_points, 4) about the origin
    normalwash: np.ndarray  # (n_b, n_a) D_s: box normalwash per unit spline DOF displacement
    loading: np.ndarray  # (n_b, n_a) G_A = diag(area) G_s: G_Aᵀ π is the spline DOFs' load of box Δc_p π
    flights: list[FlightCondition]
    chord: float  # c_ref of q̂

    @property
    def n_boxes(self) -> int:
        return self.normalwash.shape[0]

    @property
    def forces(self) -> np.ndarray:
        """(n_points, n_a, 7) on the spline DOFs: g = G_Aᵀ A_jj⁻¹ w_u (α, q̂, δ, shape) and r = D_sᵀ A_jj⁻ᵀ w
        (r_L, r_M about the origin, r_B); each map applied to every point's columns in one product."""
        return np.concatenate([_per_point(self.loading.T, self.pressures),
                               _per_point(self.normalwash.T, self.balances)], axis=2)

    @property
    def work(self) -> np.ndarray:
        """(n_points, n_a, n_a) W = G_Aᵀ A_jj⁻¹ D_s, the aerodynamic load on the spline DOFs per unit
        displacement (n_a² n_b per point: computed on each call)."""
        return self.loading.T @ (self.influence @ self.normalwash)

    def equations(self, p: int, transfer: np.ndarray, x_cg: float) -> TrimEquations:
        """Point ``p``'s trim equations on the box normalwash: E = I, T = D_s F_aa G_Aᵀ (``transfer``),
        Q_ee = A_jj⁻¹, Q_eu = A_jj⁻¹ w_u, the lift and the moment about the CG (M + x_cg L) as balances."""
        balances = self.balances[p]
        balance_e = np.vstack([balances[:, 0], balances[:, 1] + x_cg * balances[:, 0]])
        balance_u = np.vstack([self.lift_r[p], self.moment_r[p] + x_cg * self.lift_r[p]])
        return TrimEquations(np.eye(self.n_boxes), self.influence[p], self.pressures[p], balance_e, balance_u,
                             transfer)


def _per_point(matrix: np.ndarray, columns: np.ndarray) -> np.ndarray:
    """``matrix`` (m, n_b) times each point's ``columns`` (n_points, n_b, c): (n_points, m, c), in one product."""
    n_points, n_b, n_c = columns.shape
    return (matrix @ columns.transpose(1, 0, 2).reshape(n_b, -1)).reshape(-1, n_points, n_c).transpose(1, 0, 2)


@dataclass
class PointSystem:
    """One flight point's trim system: the LU of its matrix, the boxes' Δc_p π and the spline DOFs' load
    h = G_Aᵀ π (per q∞), q∞ and the matrix's condition number (1-norm estimate)."""

    factor: tuple
    pressure: np.ndarray
    load: np.ndarray
    q: float
    condition: float


@dataclass
class DirectSolution:
    """Per flight point α, δ (rad) and the displacements u_o (m) of the output DOFs; what the derivatives need."""

    alpha: np.ndarray
    elevator: np.ndarray
    displacements: np.ndarray  # (n_points, n_o)
    solve: object  # X ↦ A⁻¹ X of the bordered system
    responses: np.ndarray  # (n_o, n_b) F_oa G_Aᵀ = S_o G S_aᵀ G_Aᵀ: u_o = q∞ F_oa G_Aᵀ π
    transfer: np.ndarray  # (n_b, n_b) T = D_s F_aa G_Aᵀ
    systems: list[PointSystem | None]  # None where the point failed
    errors: list  # per point None, or why it could not be trimmed (with ``tolerate``)
    flights: list[FlightCondition]  # the flight conditions solved


class DirectTrim:
    """The trim above for the structure and design zones of ``zoned`` (its free set and output DOFs: the
    first ``n_a`` are the spline DOFs); ``extra_rows`` (n_x, n_dof) on every DOF of the model: more outputs
    linear in the displacements, after the output DOFs' (the elements' strains)."""

    def __init__(self, zoned: ZonedModes, points, n_a: int, terms: FlightTerms, source: str = "model",
                 extra_rows: sp.spmatrix | None = None) -> None:
        if terms.normalwash.shape[1] != n_a or terms.loading.shape != terms.normalwash.shape:
            raise InputError(f"{source}: the splines' D_s {terms.normalwash.shape} and G_A {terms.loading.shape} "
                             f"do not both map the boxes to the {n_a} spline DOFs")
        self.zoned, self.n_a, self.terms = zoned, n_a, terms
        # the rigid motions of the free set: the symmetric half has x, z and pitch, a whole structure all six
        full = rigid_body_modes(points, np.zeros(3))[:, LONGITUDINAL if zoned.symmetric else slice(None)]
        t = zoned.transform.tocsc()
        normal = (t.T @ t).tocsc()
        self.rigid = spla.spsolve(normal, t.T @ full).reshape(-1, full.shape[1])  # R on the free set
        if np.abs(t @ self.rigid - full).max() > 1e-8 * np.abs(full).max():
            raise InputError(f"{source}: the rigid-body motions are not in the free set (constraints to ground?)")
        self.n_deformation = zoned.output_rows.shape[0]  # the output DOFs' rows, before ``extra_rows``
        extra = [] if extra_rows is None else [sp.csr_matrix(extra_rows) @ t]
        self.output_rows = sp.vstack([zoned.output_rows, *extra]).tocsr()
        # the free-set DOFs the outputs read, and the rows on them: u_o = S_o u from those entries of u alone
        self._read = np.unique(self.output_rows.indices)
        self._read_rows = self.output_rows[:, self._read].tocsr()
        self._spline_loads = self.output_rows[:n_a].T.tocsr()  # S_aᵀ
        self._loaded = np.unique(self._spline_loads.nonzero()[0])  # the free-set DOFs it loads

    def solve(self, a, b, d, h, mass_per_area, mass: float, x_cg: float, tolerate: bool = False,
              flights: list[FlightCondition] | None = None) -> DirectSolution:
        """Every flight point (``flights``: their speeds, densities and load factors, by default the terms';
        the aerodynamic terms stay those of the terms' Mach numbers); a point beyond divergence is a TrimError,
        or with ``tolerate`` NaN and its message in ``errors`` (a sweep goes on)."""
        zoned, terms = self.zoned, self.terms
        k, m = zoned.matrices(zoned.parameters(a, b, d, h), mass_per_area)
        solve = mean_axis_solver(k, m, self.rigid, "the free aircraft")
        # F_oa G_Aᵀ: the structure under the load patterns S_aᵀ G_Aᵀ of the boxes' Δc_p
        responses = self._responses(solve, k.shape[0], self._loaded,
                                    self._spline_loads[self._loaded] @ terms.loading.T)
        transfer = terms.normalwash @ responses[:self.n_a]
        alpha, elevator, displacements, systems, errors = [], [], [], [], []
        flights = list(terms.flights if flights is None else flights)
        if len(flights) != len(terms.flights):
            raise InputError(f"{len(flights)} flight conditions for the {len(terms.flights)} points of the terms")

        def point(p: int):
            try:
                return self._trim_point(p, flights[p], transfer, mass, x_cg)
            except TrimError as exc:
                return exc

        # dense systems of n_b + 2 rows: one BLAS thread per point, as many points at once as cores
        with threadpool_limits(limits=1, user_api="blas"), ThreadPoolExecutor(cores()) as pool:
            outcomes = list(pool.map(point, range(len(flights))))
        for outcome in outcomes:
            if isinstance(outcome, TrimError):
                if not tolerate:
                    raise outcome
                alpha.append(np.nan)
                elevator.append(np.nan)
                displacements.append(np.full(responses.shape[0], np.nan))
                systems.append(None)
                errors.append(str(outcome))
                continue
            trimmed, system = outcome
            alpha.append(trimmed[0])
            elevator.append(trimmed[1])
            displacements.append(system.q * responses @ system.pressure)
            systems.append(system)
            errors.append(None)
        return DirectSolution(np.array(alpha), np.array(elevator), np.array(displacements), solve, responses,
                              transfer, systems, errors, flights)

    def _outputs(self, state: np.ndarray) -> np.ndarray:
        """S_o u of free-set (or bordered-system) states u, columns."""
        return self._read_rows @ np.asarray(state)[self._read]

    def _responses(self, solve, n: int, rows: np.ndarray, loads: np.ndarray) -> np.ndarray:
        """S_o G ℓ (n_o, m) of the m free-set loads ℓ whose nonzero entries lie in ``rows``, there ``loads``
        (len(rows), m); the structure solved for the loads that are not zero, a block of right-hand sides
        [ℓ; 0] of about 0.8 GB at a time (the fine glider's free set has 417 000 DOFs). Where ``rows`` are fewer
        than those loads (the boxes' patterns on the spline DOFs they reach), S_o G at the unit loads of ``rows``
        times ``loads``: the same matrix from fewer solves."""
        nonzero = np.flatnonzero(np.any(loads != 0.0, axis=0))  # the fin's boxes load no symmetric motion
        if len(rows) < len(nonzero):
            return self._responses(solve, n, rows, np.eye(len(rows))) @ loads
        out = np.zeros((self.output_rows.shape[0], loads.shape[1]))
        size = n + self.rigid.shape[1]
        block = max(1, min(len(nonzero), int(RHS_ENTRIES // size)))
        # one pair of buffers for every block (their pages faulted in once), zero but in ``rows``
        rhs, state = np.zeros((size, block), order="F"), np.empty((size, block), order="F")
        for start in range(0, len(nonzero), block):
            columns = nonzero[start:start + block]
            width = len(columns)
            rhs[rows, :width] = loads[:, columns]
            out[:, columns] = self._outputs(solve(rhs[:, :width], state[:, :width]))
        return out

    def flexibility(self, solution: DirectSolution, columns) -> np.ndarray:
        """Columns ``columns`` (indices among the output DOFs) of the flexibility F_oo = S_o G S_oᵀ of the
        solution's structure, (n_o, len(columns)): the structure solved for those unit loads alone."""
        loads = self.output_rows[np.atleast_1d(np.asarray(columns, dtype=np.int64))].T.tocsr()
        rows = np.unique(loads.nonzero()[0])
        return self._responses(solution.solve, self.rigid.shape[0], rows, loads[rows].toarray())

    def _load_state(self, solution: DirectSolution, load: np.ndarray) -> np.ndarray:
        """[u; λ] = A⁻¹ [S_aᵀ h; 0] of a load h at the spline DOFs."""
        n = self.rigid.shape[0]
        rhs = np.zeros(n + self.rigid.shape[1])
        rhs[:n] = self.output_rows[:self.n_a].T @ load
        return np.asarray(solution.solve(rhs[:, None]))[:, 0]

    def displacement_field(self, solution: DirectSolution, p: int) -> np.ndarray:
        """Every DOF's displacement (the model's, through the free set) at flight point ``p``: u = G S_aᵀ q∞ h."""
        system = solution.systems[p]
        return self.zoned.transform @ self._load_state(solution, system.q * system.load)[:self.rigid.shape[0]]

    def _trim_point(self, p: int, flight: FlightCondition, transfer: np.ndarray, mass: float, x_cg: float):
        free, values, target = longitudinal(flight, mass, self.terms.chord)
        equations = self.terms.equations(p, transfer, x_cg)
        q = flight.dynamic_pressure
        where = f"trim at {flight.speed_kmh:.1f} km/h (n_z {flight.n_z})"
        solution = solve_trim(equations, q, free, values, target, where)
        pressure = equations.q_ee @ solution.x + equations.q_eu @ solution.u
        return solution.u[free], PointSystem(solution.factor, pressure, self.terms.loading.T @ pressure, q,
                                             solution.condition)

    def _pressure_change(self, p: int, dz: np.ndarray) -> np.ndarray:
        """dπ = A_jj⁻¹ (dx + w_α dα + w_δ dδ) of changes dz = [dx; dα; dδ] (columns) of the trim unknowns."""
        n_b, pressures = self.terms.n_boxes, self.terms.pressures[p]
        return (self.terms.influence[p] @ dz[:n_b] + np.outer(pressures[:, 0], dz[n_b])
                + np.outer(pressures[:, 2], dz[n_b + 1]))

    def derivatives(self, solution: DirectSolution, mass: float, x_cg: float) -> dict[str, np.ndarray]:
        """d(α, δ, u_o)/d(zone parameters, zone mass per area, mass, x_cg, and each point's speed, density and
        n_z): ``design`` (zones, n_points, 2 + n_o, 21 + 1) (each zone's block contiguous), the rest per flight
        point (n_points, 2 + n_o).
        The design by the implicit function on S z = b (z = [x; α; δ]): S dz = [D_s q∞ dF_aa h; ∂c], then
        du_o = q∞ dF_oa h + q∞ F_oa G_Aᵀ dπ. With C = dA [u; λ] (the columns of the parameters that move A:
        :meth:`_moving_columns`) dF_oa h = −S_o A⁻¹ C, so that D_s q∞ dF_aa h = −q∞ Vᵀ C with the boxes' adjoint
        V = A⁻¹ [S_aᵀ D_sᵀ; 0] (n_b right-hand sides per structure; C is zone-local: Vᵀ C on each zone's DOFs),
        and du_o = q∞ S_o A⁻¹ ([S_aᵀ G_Aᵀ dπ; 0] − C): one block solve per flight point. The flight terms:
        ∂z/∂q∞ = S⁻¹ [T π; −n_z m g/q∞²; 0], ∂z/∂q̂ = S⁻¹ [q∞ T A_jj⁻¹ w_q; −L_q; −M_q], ∂z/∂n_z (the weight)
        = S⁻¹ [0; m g/q∞; 0]."""
        zoned, terms, n_b = self.zoned, self.terms, self.terms.n_boxes
        nz_, n_par = zoned.n_zones, len(PARAMETERS)
        n, n_r = self.rigid.shape
        n_o = self.output_rows.shape[0]
        d_design = np.zeros((nz_, len(terms.flights), 2 + n_o, n_par + 1))
        d_mass = np.zeros((len(terms.flights), 2 + n_o))
        d_xcg = np.zeros((len(terms.flights), 2 + n_o))
        d_flight = {name: np.zeros((len(terms.flights), 2 + n_o)) for name in ("speed", "density", "nz")}
        moving, supports, masses, index = self._moving_columns()
        n_moving = len(index)
        # their zones and places among the zone's 22 parameters
        zone_of = np.where(index < nz_ * n_par, index // n_par, index - nz_ * n_par)
        parameter_of = np.where(index < nz_ * n_par, index % n_par, n_par)
        for p, system in enumerate(solution.systems):
            if system is None:
                raise TrimError(f"no derivatives at flight point {p}: {solution.errors[p]}")
        adjoint = np.zeros((n + n_r, n_b), order="F")
        adjoint[self._loaded] = self._spline_loads[self._loaded] @ terms.normalwash.T
        adjoint = solution.solve(adjoint)  # V
        zone_adjoints = [np.ascontiguousarray(adjoint[support].T) for support in supports]  # Vᵀ on each zone's DOFs
        # every point's [u; λ] of its load ℓ = S_aᵀ h, one block solve
        states = np.zeros((n + n_r, len(solution.systems)), order="F")
        states[:n] = self._spline_loads @ np.column_stack([system.load for system in solution.systems])
        states = solution.solve(states)
        solved = np.empty((n + n_r, n_moving + 5), order="F")
        for p, system in enumerate(solution.systems):
            u, lam = states[:n, p], states[n:, p]
            # C (its stiffness columns on each zone's DOFs, then the mass columns ∂M R λ over Rᵀ ∂M u) and the
            # trim system's right-hand sides: −q∞ Vᵀ C for those columns, the lift and moment equations' for
            # mass (n_z g / q∞) and x_cg (−n_z m g / q∞), then those of q∞, q̂ and n_z (:meth:`_flight_rhs`)
            columns = np.zeros((n + n_r, n_moving + 5), order="F")
            rhs = np.zeros((n_b + 2, n_moving + 5))
            start = 0
            for z, (parameters, support) in enumerate(zip(moving, supports, strict=True)):
                if len(parameters):
                    stop = start + len(parameters)
                    block = (zoned.k_basis[z] @ u).reshape(n_par, n)[np.ix_(parameters, support)].T
                    columns[support, start:stop] = block
                    rhs[:n_b, start:stop] = zone_adjoints[z] @ block
                    start = stop
            for z in masses:
                dm = zoned.m_basis[z]
                columns[:n, start] = dm @ (self.rigid @ lam)
                columns[n:, start] = self.rigid.T @ (dm @ u)
                start += 1
            rhs[:n_b, start - len(masses):start] = adjoint.T @ columns[:, start - len(masses):start]
            rhs[:n_b, :n_moving] *= -system.q
            weight = solution.flights[p].n_z * G / system.q
            rhs[n_b, n_moving], rhs[n_b + 1, n_moving + 1] = weight, -weight * mass
            rhs[:, n_moving + 2:] = self._flight_rhs(p, solution, system, mass, x_cg)
            dx = la.lu_solve(system.factor, rhs)
            d_pressure = self._pressure_change(p, dx)
            # the pressures' own terms of q∞ (u_o = q∞ F_oa G_Aᵀ π: π / q∞ per unit q∞ on the common factor) and q̂
            d_pressure[:, n_moving + 2] += system.pressure / system.q
            d_pressure[:, n_moving + 3] += terms.pressures[p][:, 1]
            columns *= -1.0
            columns[self._loaded] += self._spline_loads[self._loaded] @ (terms.loading.T @ d_pressure)
            d_output = system.q * self._outputs(solution.solve(columns, solved))
            d_state = np.vstack([dx[n_b:n_b + 2], d_output])
            d_design[zone_of, p, :, parameter_of] = d_state[:, :n_moving].T
            d_mass[p], d_xcg[p] = d_state[:, n_moving], d_state[:, n_moving + 1]
            # per unit q∞, q̂ and n_z (its weight) to speed, density and n_z (q̂ = (n_z − 1) g c / (2 V²))
            flight = solution.flights[p]
            speed, per_q, per_q_hat, per_weight = flight.speed, *d_state[:, n_moving + 2:].T
            d_flight["speed"][p] = per_q * flight.density * speed - per_q_hat * 2.0 * flight.q_hat(terms.chord) / speed
            d_flight["density"][p] = per_q * 0.5 * speed**2
            d_flight["nz"][p] = per_weight + per_q_hat * G * terms.chord / (2.0 * speed**2)
        return {"design": d_design, "mass": d_mass, "x_cg": d_xcg} | d_flight

    def _moving_columns(self) -> tuple[list[np.ndarray], list[np.ndarray], np.ndarray, np.ndarray]:
        """The design parameters whose tangents ∂K/∂c_zp (at the design of the last ``matrices()``) and ∂M/∂m_z
        hold an entry: per zone its stiffness parameters and the free-set DOFs their tangents reach, the
        zones with a mass basis, and their columns among the zones' 21 stiffness then the zones' mass
        parameters. The others' columns of dA [u; λ] are zero (a bar zone, :meth:`ZonedModes.append_zone`, has
        one stiffness parameter), and so are their derivatives."""
        zoned, n_par = self.zoned, len(PARAMETERS)
        n = self.rigid.shape[0]
        moving, supports = [], []
        for basis in zoned.k_basis:
            rows = np.flatnonzero(np.diff(basis.indptr))  # the rows holding an entry
            moving.append(np.unique(rows // n))
            supports.append(np.unique(rows % n))
        masses = np.array([z for z, basis in enumerate(zoned.m_basis) if basis.nnz], dtype=np.int64)
        index = np.concatenate([z * n_par + parameters for z, parameters in enumerate(moving)]
                               + [zoned.n_zones * n_par + masses])
        return moving, supports, masses, index

    def _flight_rhs(self, p: int, solution: DirectSolution, system: PointSystem, mass: float,
                    x_cg: float) -> np.ndarray:
        """The trim system's right-hand sides (n_b + 2, 3) of point ``p``'s ∂/∂q∞, ∂/∂q̂ and ∂/∂n_z (its weight;
        see :meth:`derivatives`)."""
        terms, n_b = self.terms, self.terms.n_boxes
        q = system.q
        rhs = np.zeros((n_b + 2, 3))
        rhs[:n_b, 0] = solution.transfer @ system.pressure
        rhs[n_b, 0] = -solution.flights[p].n_z * mass * G / q**2
        rhs[:n_b, 1] = q * solution.transfer @ terms.pressures[p][:, 1]
        rhs[n_b, 1] = -terms.lift_r[p][1]
        rhs[n_b + 1, 1] = -(terms.moment_r[p][1] + x_cg * terms.lift_r[p][1])
        rhs[n_b, 2] = mass * G / q
        return rhs
