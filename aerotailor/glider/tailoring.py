"""Geometry-only data of the G18 tailoring model, built once: the structure with its design zones
(:class:`~aerotailor.structure.design_modes.ZonedModes`, hinges locked), the zones' stackings and baseline
plies from the glider deck's PCOMP cards, the steady aerodynamic terms on the lattice's boxes at each flight
point's Mach number (:class:`~aerotailor.aeroelastic.direct_trim.FlightTerms`: A_jj⁻¹, the Δc_p of the rigid
inputs, the balances' weights through A_jj⁻ᵀ, and the splines D_s, G_A = diag(A) G_s), and the linear maps
from mode shapes to the deformation outputs.

Per flight point p the aerodynamic terms per q∞ for modes Φ_s (normal displacement DOFs of the spline
grids): Q_ee = Φ_sᵀ W_p Φ_s with W_p = G_sᵀ diag(A) A_jj⁻¹ D_s (n_a × n_a, formed only when the modal chain
asks for :attr:`TailoringData.work`); Q_er = Φ_sᵀ g_p (unit α, q̂, δ and the α = 0 shape, g_p = G_sᵀ diag(A)
A_jj⁻¹ w_u); lift_e = Φ_sᵀ r_L, moment_e = Φ_sᵀ r_M (about the basic origin) and bending_e = Φ_sᵀ r_B (the
right wing's lift outboard of its root about the root, as :mod:`~aerotailor.glider.trim_model`) with
r = D_sᵀ A_jj⁻ᵀ w for the box weights w (area times normal component times arm).

The spar caps' thickness at the config's stations (:class:`CapStations`, on request) as design parameters of the
same modes and trim: each station s one more design zone of :class:`~aerotailor.structure.design_modes.ZonedModes`
whose parameter A11 is E t_s (N/m) and whose mass per area is ρ t_s; the bars' thickness t_k = Σ_s w_ks t_s
interpolated at their strip's middle as the mesher does (width b_k fixed), their A = b_k t_k and I2 = t_k b_k³/12
linear in it: K = K0' + Σ_s E t_s K_s with K_s = Σ_k w_ks (b_k K_A + b_k³/12 K_I2)/E of the unit sections, the
same for M (ρ b_k t_k per length, torsional inertia ρ I2). I1 = b t³/12 and J = b t³/3 (the cap's bending about its
own axis and its torsion, cubic in t) stay the config's: next to the box's E A (h/2)² their share of the wing's
stiffness is t²/(3 h²), a few 1e-3 at the root.

The stability constraints' terms (:class:`StabilityTerms`, built on request): W(k) of the doublet lattice at a
list of reduced frequencies and the steady W0 at one Mach number, so that Q_hh(k) = Φ_sᵀ W(k) Φ_s.
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field, replace
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse as sp
from threadpoolctl import threadpool_limits
from tqdm import tqdm

from aerotailor.aero.dlm import DLM_METHOD, dlm_aics
from aerotailor.aero.gaf import aerodynamic_work_matrix, force_points, oscillatory_work_matrix
from aerotailor.aero.spline import spline_dofs
from aerotailor.aero.vlm import aic, aic_inverse
from aerotailor.aeroelastic.direct_trim import DirectTrim, FlightTerms
from aerotailor.aeroelastic.flight import KMH, SEA_LEVEL_DENSITY, FlightCondition
from aerotailor.aeroelastic.flutter_sensitivity import KS_WEIGHT
from aerotailor.errors import InputError
from aerotailor.glider.config import skin_zones
from aerotailor.glider.deck import design_zone_laminates, mirror_of_pcomp
from aerotailor.glider.lattice import glider_lattice, glider_reference
from aerotailor.glider.lifting_surface import wing_planform
from aerotailor.glider.model import Glider, build_glider
from aerotailor.glider.normalwash import trim_inputs
from aerotailor.glider.splines import glider_splines
from aerotailor.glider.stability import CLEARANCE_FACTOR, G_MODAL, K_VALUES, default_speeds_kmh, mach_of
from aerotailor.glider.trim_model import (
    output_grids,
    output_rows,
    root_bending_arms,
    twist_rows,
)
from aerotailor.materials import Stacking
from aerotailor.structure.assembly import mass_matrix, shell_subset, stiffness_matrix
from aerotailor.structure.constraints import congruence
from aerotailor.structure.design_modes import ZonedModes
from aerotailor.structure.mass_properties import mass_properties
from aerotailor.structure.model import StructuralModel
from aerotailor.structure.row_threads import cores
from aerotailor.structure.shell import shell_areas

if TYPE_CHECKING:
    from aerotailor.aeroelastic.effectiveness import RollDesign
    from aerotailor.glider.allowables import CoreAllowables
    from aerotailor.materials.failure import PlyAllowables

TWIST_STATIONS = (0.25, 0.5, 0.75, 0.86, 1.0)  # fractions of the span from the root rib to the tip rib


class SteadyTerms:
    """The steady aerodynamic terms per q∞ of the lattice at a Mach number, on its boxes: A_jj⁻¹, the box Δc_p
    of the inputs A_jj⁻¹ w_u (unit α, q̂, δ and the α = 0 shape), A_jj⁻ᵀ w of the box weights w (lift, moment
    about the origin, root bending) and the rigid lift, moment and bending per input."""

    def __init__(self, lattice, inputs: np.ndarray, weights: np.ndarray) -> None:
        self.lattice, self.inputs, self.weights = lattice, inputs, weights

    def at(self, mach: float) -> tuple[np.ndarray, ...]:
        """(A_jj⁻¹, A_jj⁻¹ w_u, A_jj⁻ᵀ w, lift_r, moment_r, bending_r) at ``mach``."""
        influence = aic_inverse(self.lattice, mach)  # through the lattice's mirror symmetry
        pressures = influence @ self.inputs
        return influence, pressures, influence.T @ self.weights, *(self.weights.T @ pressures)


def _box_weights(lattice, groups: np.ndarray, root_y: float) -> np.ndarray:
    """Box weights (n_boxes, 3) of lift, pitching moment about the origin and right-wing root bending per unit
    Δc_p q∞."""
    points_xyz = force_points(lattice)
    return np.column_stack([lattice.area * lattice.normal[:, 2],
                            lattice.area * (points_xyz[:, 2] * lattice.normal[:, 0]
                                            - points_xyz[:, 0] * lattice.normal[:, 2]),
                            lattice.area * root_bending_arms(lattice, groups, root_y)])


@dataclass
class TailoringData:
    zoned: ZonedModes
    zone_names: tuple[str, ...]
    stackings: list[Stacking]
    thickness: list[np.ndarray]  # baseline ply thicknesses per zone (m)
    angle: list[np.ndarray]  # baseline ply angles per zone (deg)
    n_spline: int  # the first n_spline output DOFs are the spline DOFs
    output_matrix: np.ndarray  # (3 + n_twist, n_out - n_spline): tip deflection, twist86, tail boom, twist at
    # the twist stations, per shape DOF
    twist_y: np.ndarray  # (n_twist,) y of the ribs the twist stations fell on (m)
    rigid_forces: np.ndarray  # (n_points, n_s, 7): g (α, q̂, δ, shape), r_L, r_M, r_B
    lift_r: np.ndarray  # (n_points, 4)
    moment_r: np.ndarray  # (n_points, 4), about the basic origin
    bending_r: np.ndarray  # (n_points, 4): right-wing root bending per q∞ and unit α, q̂, δ, shape (m³)
    wing_mass_moment0: float  # S_m0: the right wing's static moment of mass about its root (kg m)
    zone_moment: np.ndarray  # Y_z: each zone's area moment about the root on the right wing (m³)
    flights: list[FlightCondition]
    chord: float
    mass0: float  # baseline mass and first moment (x)
    moment0: float
    cg0: np.ndarray  # baseline CG (m)
    zone_area: np.ndarray  # shell area per design zone (m²)
    zone_x: np.ndarray  # area centroid x per zone (m)
    mass_per_area0: np.ndarray  # baseline laminate mass per area per zone
    direct: DirectTrim | None = None  # the same trim on the whole structure (no modal truncation)
    glider: Glider | None = None  # the glider it was built from
    steady: SteadyTerms | None = None  # the aerodynamic terms at any Mach number (the divergence's match point)
    checks: CheckTerms | None = None  # the strength, buckling and spar-cap checks' data (their strains in ``direct``)
    caps: CapStations | None = None  # the spar caps' thickness per station as design zones after the skin zones
    mass_cases: list[MassCaseTerms] = field(default_factory=list)  # the other mass cases (:func:`add_mass_case`)

    @cached_property
    def work(self) -> np.ndarray:
        """(n_points, n_s, n_s) W of every flight point, on the first call (n_s² n_b a point)."""
        return self.direct.terms.work

    @property
    def speed(self) -> np.ndarray:
        """The flight points' speeds (m/s)."""
        return np.array([f.speed for f in self.flights])

    @property
    def density(self) -> np.ndarray:
        return np.array([f.density for f in self.flights])

    @property
    def nz(self) -> np.ndarray:
        return np.array([f.n_z for f in self.flights])


def build_tailoring_data(config_path, density: str, out: str | Path, flights: list[FlightCondition],
                         n_modes: int = 12, zones: tuple[str, ...] | None = None,
                         twist_stations: tuple[float, ...] = TWIST_STATIONS, tolerance: float = 1e-10,
                         case: str = "reference", progress: bool = False,
                         glider: Glider | None = None, checked: tuple[int, ...] = (),
                         cap_stations: bool = False) -> TailoringData:
    """Everything geometric of the tailoring model, once; ``tolerance``: the eigen solver's residual, tight
    so that finite differences of the outputs (and the optimiser's line searches) see smooth functions;
    ``case`` the mass case, ``progress`` a bar over the flight points (an AIC per Mach number). ``zones``: the design
    zones, by default the wing's skin zones (:func:`~aerotailor.glider.config.skin_zones`: wing_skin_1..3 of the
    G18, upper and lower apart with ``wing.skin_surfaces_apart``); none (``()``): the glider as it is, for its trim
    (``direct``). ``glider``: one already meshed with its hinges locked (else it is
    built from the config, density and case). ``checked``: the flight points (limit load cases) whose strength,
    buckling and spar caps are checked at ULTIMATE_FACTOR × their loads (:class:`CheckTerms`; the trim then
    gives the right wing's element strains). ``cap_stations``: the spar caps' thickness at the config's stations as
    design zones after ``zones`` (:class:`CapStations`; their areas, centroids, moments and mass per area appended to
    the zones')."""
    glider = glider or build_glider(config_path, density, out, case, lock_hinges=True)
    model = glider.model
    zones = tuple(skin_zones(glider.config.wing)) if zones is None else tuple(zones)
    design, laminates, stackings = design_zone_laminates(glider, zones)

    lattice, groups = glider_lattice(glider.config)
    g_kg, d_jg, _ = glider_splines(glider.mesh, model, lattice)
    loaded = spline_dofs(g_kg, d_jg)
    g_s, d_s = g_kg[:, loaded].toarray(), d_jg[:, loaded].toarray()

    mass = mass_matrix(model)
    shape_dofs, output_matrix, twist_y, root_y, wing_mass_moment = _deformation_rows(glider, mass, twist_stations)
    # longitudinal trim of a symmetric glider loads only its symmetric modes: those alone (3 rigid-body modes)
    mirror = mirror_of_pcomp(model.shells.property_ids, len(glider.mesh.mesh.shell_arrays()[2]))
    zoned = ZonedModes(model, design, len(zones), np.concatenate([loaded, shape_dofs]), n_modes, n_skip=3,
                       tolerance=tolerance, symmetric=True, mass=mass, mirror=mirror)
    caps = add_cap_stations(zoned, glider) if cap_stations else None

    chord = wing_planform(glider.config)["mac_m"]
    properties = mass_properties(model.points, mass)
    steady = SteadyTerms(lattice, trim_inputs(glider.config, lattice, groups, properties.cg, chord),
                         _box_weights(lattice, groups, root_y))
    terms, bending_r = flight_terms(steady, d_s, lattice.area[:, None] * g_s, flights, float(chord), progress)
    area, x_centroid, zone_moment = _zone_areas(model, design, len(zones), root_y)
    mass0 = np.array([float(st.properties(lam.thicknesses[None], lam.angles_deg[None]).mass_per_area[0])
                      for st, lam in zip(stackings, laminates, strict=True)])  # the laminate alone (no NSM)
    if caps is not None:
        area, x_centroid = np.append(area, caps.area), np.append(x_centroid, caps.x)
        zone_moment, mass0 = np.append(zone_moment, caps.moment(root_y)), np.append(mass0, caps.mass_per_area0)
    data = TailoringData(zoned=zoned, zone_names=tuple(zones), stackings=stackings,
                         thickness=[lam.thicknesses for lam in laminates], angle=[lam.angles_deg for lam in laminates],
                         n_spline=len(loaded), output_matrix=output_matrix, twist_y=twist_y,
                         rigid_forces=terms.forces, lift_r=terms.lift_r, moment_r=terms.moment_r, bending_r=bending_r,
                         wing_mass_moment0=wing_mass_moment, zone_moment=zone_moment,
                         flights=list(flights), chord=chord, mass0=properties.mass,
                         moment0=properties.mass * properties.cg[0], cg0=properties.cg, zone_area=area,
                         zone_x=x_centroid, mass_per_area0=mass0, steady=steady, caps=caps)
    if checked:
        data.checks = build_check_terms(glider, zones, checked)
    data.direct = DirectTrim(zoned, model.points, len(loaded), terms, str(glider.deck),
                             extra_rows=None if data.checks is None else data.checks.rows)
    data.glider = glider
    return data


def flight_terms(steady: SteadyTerms, normalwash: np.ndarray, loading: np.ndarray, flights: list[FlightCondition],
                 chord: float, progress: bool = False) -> tuple[FlightTerms, np.ndarray]:
    """The flight points' :class:`~aerotailor.aeroelastic.direct_trim.FlightTerms` (D_s ``normalwash``, G_A =
    diag(A) G_s ``loading``) and their rigid root bending per q∞ (n_points, 4), an AIC per Mach number."""
    points = {}  # A_jj once per Mach number: its flight points
    for p, flight in enumerate(flights):
        points.setdefault(flight.mach, []).append(p)
    n_b = len(steady.inputs)
    influence = np.empty((len(flights), n_b, n_b))  # each Mach number's A_jj⁻¹ written in place as it comes

    def at(mach: float) -> tuple[np.ndarray, ...]:
        first, *others = points[mach]
        influence[first], *rest = steady.at(mach)
        influence[others] = influence[first]
        return tuple(rest)

    # matrices of a few hundred rows: one BLAS thread per Mach number, as many at once as there are cores
    with threadpool_limits(limits=1, user_api="blas"), ThreadPoolExecutor(cores()) as pool:
        per_mach = dict(zip(points, tqdm(pool.map(at, points), total=len(points), desc="aerodynamics",
                                         unit="Mach", disable=not progress), strict=True))
    pressures, balances, lift_r, moment_r, bending_r = (
        np.array(column) for column in zip(*(per_mach[flight.mach] for flight in flights), strict=True))
    return (FlightTerms(influence, pressures, balances, lift_r, moment_r, normalwash, loading, list(flights), chord),
            bending_r)


@dataclass
class MassCaseTerms:
    """Another mass case of the tailoring model's structure (the same mesh and design zones, other mass items):
    M = M_ref + ΔM (the items' CONM2 less the reference case's), its own flight points trimmed on the whole
    structure (:class:`~aerotailor.aeroelastic.direct_trim.DirectTrim` on the reference's ZonedModes with ΔM in
    M0: the same zone bases, K and its tangents) and checked at ``checks.points``; its mass and first moment
    differ from the reference's by ``mass_change`` (kg) and ``moment_change`` (kg m)."""

    name: str
    flights: list[FlightCondition]
    direct: DirectTrim
    checks: CheckTerms | None
    mass_change: float
    moment_change: float


def add_mass_case(data: TailoringData, case: str, flights: list[FlightCondition], out: str | Path,
                  checked: tuple[int, ...] = ()) -> MassCaseTerms:
    """Appends mass case ``case`` of ``data``'s glider (its deck under ``out``) with its ``flights`` to
    ``data.mass_cases``; ``checked``: the points whose strength, buckling and spar caps are checked (the reference
    case's check rows)."""
    reference = data.glider
    glider = build_glider(reference.config, reference.density, out, case, lock_hinges=True, mesh=reference.mesh)
    model = glider.model
    mass, mass_ref = mass_matrix(model), mass_matrix(reference.model)
    if mass.shape != mass_ref.shape or abs(stiffness_matrix(model) - stiffness_matrix(reference.model)).max() > 0:
        raise InputError(f"{glider.deck}: mass case {case} is not the reference's structure with other masses")
    zoned = data.zoned.with_mass_change(mass - mass_ref)  # the bases and the K of every design shared, M0 its own
    terms, _ = flight_terms(data.steady, data.direct.terms.normalwash, data.direct.terms.loading, flights,
                            data.chord)
    checks = None if not checked else replace(data.checks, points=tuple(int(p) for p in checked))
    direct = DirectTrim(zoned, model.points, data.n_spline, terms, str(glider.deck),
                        extra_rows=None if checks is None else checks.rows)
    properties = mass_properties(model.points, mass)
    entry = MassCaseTerms(case, list(flights), direct, checks, float(properties.mass - data.mass0),
                          float(properties.mass * properties.cg[0] - data.moment0))
    data.mass_cases.append(entry)
    return entry


def _deformation_rows(glider, mass, twist_stations) -> tuple[np.ndarray, np.ndarray, np.ndarray, float, float]:
    """The translational DOFs of the grids the deformation outputs read, the rows (3 + n_twist, n) that turn
    a displacement of those DOFs into tip deflection (m), twist at 86 % span, tail-boom angle and twist at
    the twist stations (rad), those stations' y, the wing root's y and the right wing's static moment of
    mass about it (kg m)."""
    points = glider.model.points
    grids = output_grids(glider, twist_stations)
    dofs = np.unique((points.dof_offset[grids][:, None] + np.arange(3)).ravel())
    unit = np.zeros((points.n_dof, len(dofs)))
    unit[dofs, np.arange(len(dofs))] = 1.0
    rows, root_y, wing_mass_moment = output_rows(glider, unit, mass)
    twist, twist_y = twist_rows(glider, unit, twist_stations)
    matrix = np.vstack([np.array([rows[name] for name in ("tip_deflection_m", "twist86_rad", "tailboom_rad")]),
                        twist])
    return dofs, matrix, twist_y, root_y, wing_mass_moment


def _zone_areas(model, design: np.ndarray, n_zones: int, root_y: float) -> tuple[np.ndarray, ...]:
    """Shell area, area-centroid x and the area moment about the wing root of the right wing's part
    (Σ area (y − y_root) over shells outboard of the root) of each design zone."""
    xyz = model.points.xyz[model.shells.nodes]  # triangles repeat their third node
    area = shell_areas(xyz)
    centre = xyz.mean(axis=1)
    zone_area = np.array([area[design == z].sum() for z in range(n_zones)])
    zone_x = np.array([(area * centre[:, 0])[design == z].sum() for z in range(n_zones)]) / zone_area
    arm = np.maximum(centre[:, 1] - root_y, 0.0)
    zone_moment = np.array([(area * arm)[design == z].sum() for z in range(n_zones)])
    return zone_area, zone_x, zone_moment


@dataclass
class CheckTerms:
    """The ultimate-load checks of the right wing and its control surfaces (the symmetric load cases load both
    wings alike; a design zone's elements there: the skins', the webs' and the ribs') on the trim's extra
    rows (:class:`~aerotailor.aeroelastic.direct_trim.DirectTrim`), ``rows`` in this order: the membrane strains
    (3 n_elements) and curvatures (3 n_elements) of the design zones' elements at their centres in their material
    axes (:func:`~aerotailor.structure.ply_strain.shell_strain_matrix`), the spar-cap bars' axial strains (n_bars)
    and curvatures κ₁, κ₂ (2 n_bars; :func:`~aerotailor.structure.bar_strain.bar_strain_matrix`), the elements'
    transverse shear strains (2 n_elements; :func:`~aerotailor.glider.sandwich_skins.shear_strain_matrix`). Per design
    zone: its elements (rows among the n_elements) with its plies' design allowables, its box skin panels
    (:func:`~aerotailor.glider.skin_panels.wing_skin_panels`: their elements, the averaging of their resultants,
    lengths a and widths b); the caps' sections and failure strains (:mod:`~aerotailor.glider.allowables`)."""

    points: tuple[int, ...]  # the flight points checked (limit load cases)
    ultimate: float  # ultimate / limit load (CS 22.303)
    rows: sp.csr_matrix  # (6 n_elements + 3 n_bars, n_dof)
    n_elements: int
    zone_elements: list[np.ndarray]  # per zone: rows of its elements among the n_elements
    allowables: list[list[PlyAllowables]]  # per zone: of each listed ply
    panel_elements: list[np.ndarray]  # per zone: rows of its panels' elements among the n_elements
    panel_averaging: list[np.ndarray]  # per zone (n_panels, len(panel_elements)): area weights
    panel_a: list[np.ndarray]  # per zone (n_panels,) m
    panel_b: list[np.ndarray]
    cap_half_depth: np.ndarray  # (n_bars,) m: upper, lower bar per strip, root to tip
    cap_half_width: np.ndarray
    cap_y: np.ndarray  # (n_bars,) span station of each bar's strip middle (m)
    cap_tension: float  # design failure strains (magnitudes)
    cap_compression: float
    cores: list[tuple[int, CoreAllowables] | None] = field(default_factory=list)  # per zone: its sandwich core ply
    # and the core's allowables (None: not a sandwich)

    @property
    def n_bars(self) -> int:
        return len(self.cap_y)

    @property
    def panel_zones(self) -> list[int]:
        """The zones with skin panels (buckling checked): the skin zones, not the webs' and ribs'."""
        return [z for z, a in enumerate(self.panel_a) if len(a)]

    @property
    def extra(self) -> list[tuple[str, int, str | None]]:
        """The DirectTrimComp outputs of ``rows``: (name, rows, units)."""
        return [("strains", 3 * self.n_elements, None), ("curvatures", 3 * self.n_elements, "1/m"),
                ("cap_strains", self.n_bars, None), ("cap_curvatures", 2 * self.n_bars, "1/m"),
                ("shear_strains", 2 * self.n_elements, None)]

    @property
    def sandwich_zones(self) -> list[int]:
        """The sandwich zones (face wrinkling and core shear checked)."""
        return [z for z, core in enumerate(self.cores) if core is not None]


def build_check_terms(glider: Glider, zones: tuple[str, ...], points: tuple[int, ...]) -> CheckTerms:
    """The checks' data of ``glider``'s right wing for design ``zones`` at flight points ``points`` (its spar-cap
    bars in the order of :class:`CapStations`' right-wing bars)."""
    from aerotailor.glider.allowables import bar_strain_allowables, core_allowables, ply_allowables, sandwich_core
    from aerotailor.glider.design_loads import ULTIMATE_FACTOR
    from aerotailor.glider.sandwich_skins import shear_strain_matrix
    from aerotailor.glider.skin_panels import shell_zones_and_parts, spar_caps, wing_skin_panels
    from aerotailor.structure.bar_strain import bar_strain_matrix
    from aerotailor.structure.ply_strain import shell_strain_matrix

    model, config = glider.model, glider.config
    zone, part = shell_zones_and_parts(glider)
    on_wing = np.isin(part, ["wing_right", *(f"{c.name}_right" for c in config.wing.control_surfaces)])
    elements = np.where(on_wing & np.isin(zone, zones))[0]
    local = np.full(len(zone), -1)
    local[elements] = np.arange(len(elements))
    zone_elements = [local[elements[zone[elements] == name]] for name in zones]
    strains = shell_strain_matrix(model.shells, model.points)
    shell_rows = 6 * elements[:, None]
    panels = wing_skin_panels(glider, "wing_right")
    panel_zone = np.array(panels.zone)
    panel_elements, averaging, lengths, widths = [], [], [], []
    for name in zones:
        chosen = np.where(panel_zone == name)[0]
        weights = panels.averaging[chosen].tocsc()
        columns = np.unique(weights.nonzero()[1])
        if np.any(local[columns] < 0):
            raise InputError(f"{glider.deck}: skin panels of zone {name} hold elements outside the design zones")
        panel_elements.append(local[columns])
        averaging.append(weights[:, columns].toarray())
        lengths.append(panels.a[chosen])
        widths.append(panels.b[chosen])
    caps = spar_caps(glider, "wing_right")
    bars = caps.bars.ravel()  # upper, lower per strip
    bar_rows = bar_strain_matrix(model.beams, model.points)
    shear = shear_strain_matrix(model.shells, model.points)
    rows = sp.vstack([strains[(shell_rows + np.arange(3)).ravel()], strains[(shell_rows + 3 + np.arange(3)).ravel()],
                      bar_rows[3 * bars], bar_rows[(3 * bars[:, None] + 1 + np.arange(2)).ravel()],
                      shear[(2 * elements[:, None] + np.arange(2)).ravel()]]).tocsr()
    tension, compression = bar_strain_allowables(config)
    cores = []
    for name in zones:
        k = sandwich_core(config, config.zones[name])
        cores.append(None if k is None else
                     (k, core_allowables(config, config.laminates[config.zones[name]][k].material)))
    return CheckTerms(tuple(int(p) for p in points), ULTIMATE_FACTOR, rows, len(elements), zone_elements,
                      [ply_allowables(config, config.zones[name]) for name in zones], panel_elements, averaging,
                      lengths, widths, np.repeat(caps.half_depth, 2), np.repeat(caps.half_width, 2),
                      np.repeat(caps.y, 2), tension, compression, cores)


@dataclass
class CapStations:
    """The spar caps' thickness t_s at the config's ``wing.stations_y_m`` as design zones (see the module's
    docstring): their zone parameters A11 = E t_s, mass per area ρ t_s; per station the caps' Σ_k w_ks b_k L_k over
    both wings (``area``, m², so that the mass is Σ_s ρ t_s area_s), its centroid x and the right wing's bars'
    (y, w_ks b_k L_k) for the root moment."""

    y: np.ndarray  # (n_st,) the stations (m)
    thickness0: np.ndarray  # (n_st,) the config's thicknesses (m)
    modulus: float  # E of the caps' material (Pa)
    density: float  # kg/m³
    area: np.ndarray  # (n_st,) m²
    x: np.ndarray  # (n_st,) m
    right_y: np.ndarray  # (n_right,) the right wing's bars' middle y (m)
    right_area: np.ndarray  # (n_right, n_st) w_ks b_k L_k of those bars
    bars: np.ndarray  # (n_bars,) the caps' beams (right wing, then left; upper, lower per strip)
    weights: np.ndarray  # (n_bars, n_st) w_ks
    width: np.ndarray  # (n_bars,) b_k (m)

    @property
    def n_stations(self) -> int:
        return len(self.y)

    @property
    def mass_per_area0(self) -> np.ndarray:
        return self.density * self.thickness0

    def moment(self, root_y: float) -> np.ndarray:
        """Per station Σ_k w_ks b_k L_k (y_k − y_root) over the right wing's bars outboard of the root (m³)."""
        return np.maximum(self.right_y - root_y, 0.0) @ self.right_area


def _station_weights(wing, y: np.ndarray) -> np.ndarray:
    """(len(y), n_st) linear-interpolation weights w_ks of the stations ``wing.stations_y_m`` at span stations
    ``y``: np.interp(y, stations, t) = W t, as the mesher interpolates the caps' sections."""
    stations = np.asarray(wing.stations_y_m, dtype=float)
    return np.column_stack([np.interp(y, stations, unit) for unit in np.eye(len(stations))])


def _only_beams(model: StructuralModel, index: np.ndarray, **values: np.ndarray) -> StructuralModel:
    """The model with only its beams ``index``, their fields ``values`` replaced: no shells, masses, springs or
    solids (for basis matrices)."""
    beams = model.beams
    picked = {f: None if getattr(beams, f) is None else getattr(beams, f)[index] for f in beams.__dataclass_fields__}
    empty = np.zeros(0, dtype=np.int64)
    masses, springs = model.masses, model.springs
    return replace(model, shells=shell_subset(model.shells, empty), beams=replace(beams, **(picked | values)),
                   masses=replace(masses, node=masses.node[:0], matrix=masses.matrix[:0], ids=masses.ids[:0],
                                  scalar_dofs=masses.scalar_dofs[:0], scalar_values=masses.scalar_values[:0]),
                   springs=replace(springs, dofs=springs.dofs[:0], stiffness=springs.stiffness[:0], genel_dofs=[],
                                   genel_matrices=[], bush_nodes=springs.bush_nodes[:0],
                                   bush_matrices=springs.bush_matrices[:0]),
                   solids=[])


def add_cap_stations(zoned: ZonedModes, glider: Glider) -> CapStations:
    """Appends to ``zoned`` one design zone per station of ``glider.config.wing.stations_y_m``: the caps' K_s and
    M_s per unit E t_s and ρ t_s as its parameter A11's and its mass's basis matrices (the other 20 parameters'
    zero), and takes the config's E t0_s K_s, ρ t0_s M_s out of K0, M0 (so that the config's thicknesses give the
    model's K and M). Returns the stations' data; ``zoned`` (or another on the same model, e.g. the antisymmetric
    one of the roll design) takes them again with :func:`append_cap_bases`."""
    from aerotailor.glider.skin_panels import spar_caps

    config, model = glider.config, glider.model
    bars, y, width = [], [], []
    for surface in ("wing_right", "wing_left"):
        caps = spar_caps(glider, surface)
        bars.append(caps.bars.ravel())
        y.append(np.repeat(caps.y, 2))
        width.append(np.repeat(2.0 * caps.half_width, 2))
    bars, y, width = np.concatenate(bars), np.concatenate(y), np.concatenate(width)
    weights = _station_weights(config.wing, y)  # (n_bars, n_st)
    xyz = model.points.xyz[model.beams.nodes[bars]]  # (n_bars, 2, 3)
    length = np.linalg.norm(xyz[:, 1] - xyz[:, 0], axis=1)
    n_right = len(bars) // 2
    modulus, density = model.beams.E[bars], model.beams.density[bars]
    if np.ptp(modulus) > 0 or np.ptp(density) > 0:
        raise InputError(f"{glider.deck}: the spar caps' bars are of more than one material")
    area = (width * length) @ weights
    stations = CapStations(np.asarray(config.wing.stations_y_m, dtype=float),
                           np.asarray(config.wing.spar_cap_thickness_m, dtype=float), float(modulus[0]),
                           float(density[0]), area, ((width * length * xyz[:, :, 0].mean(axis=1)) @ weights) / area,
                           y[:n_right], (width * length)[:n_right, None] * weights[:n_right], bars, weights, width)
    append_cap_bases(zoned, model, stations)
    return stations


def append_cap_bases(zoned: ZonedModes, model: StructuralModel, stations: CapStations) -> None:
    """:func:`add_cap_stations`' basis matrices on ``zoned``'s free set (its transform)."""
    bars, weights, width = stations.bars, stations.weights, stations.width
    zero = np.zeros(len(bars))
    for s in range(stations.n_stations):
        w = weights[:, s]
        stiffness = _only_beams(model, bars, area=w * width / stations.modulus,
                                i2=w * width**3 / (12.0 * stations.modulus),
                                i1=zero, j=zero, i12=zero)
        inertia = _only_beams(model, bars, mass_per_length=w * width, density=w, i1=zero, i2=width**3 / 12.0)
        k_s = congruence(zoned.transform, stiffness_matrix(stiffness))
        m_s = congruence(zoned.transform, mass_matrix(inertia))
        zoned.append_zone(k_s, m_s, stations.modulus * stations.thickness0[s],
                          stations.density * stations.thickness0[s])


@dataclass
class StabilityTerms:
    """The flutter and divergence constraints' geometry-only data on the tailoring model's spline DOFs (n_a):
    Q_hh(k) = Φᵀ W(k) Φ with the doublet lattice's W(k) = G_sᵀ diag(A) A_jj(k)⁻¹ (D1_s + i (2k/c) D2_s) at each
    k of ``k`` and, last, the steady vortex lattice's W0 = G_sᵀ diag(A) A_jj⁻¹ D1_s (the static divergence), all
    at one Mach number; the PK speeds (EAS at sea-level density) and the constraints' bounds."""

    work: np.ndarray  # (n_k + 1, n_a, n_a) complex: W(k_1) … W(k_nk), W0
    k: np.ndarray  # (n_k,) reduced frequencies of k = ω c_ref/(2V)
    c_ref: float  # the oscillation chord of k (m)
    mach: float
    speeds: np.ndarray  # (n_v,) m/s
    density: float  # kg/m³
    modal_damping: float  # viscous g of every elastic mode
    required_damping: float  # g_req of KS(g − g_req) ≤ 0
    required_pressure: float  # q_req of q_req/q_D − 1 ≤ 0 (Pa)
    ks_weight: float = KS_WEIGHT  # ρ_KS of the flutter KS: it exceeds the largest g − g_req by at most ln(N)/ρ_KS

    @property
    def n_k(self) -> int:
        return len(self.k)


def build_stability_terms(data: TailoringData, speeds_kmh=None, ks=K_VALUES, mach: float | None = None,
                          modal_damping: float = G_MODAL, required_damping: float = 0.0,
                          required_pressure: float | None = None, progress: bool = False,
                          ks_weight: float = KS_WEIGHT, glider: Glider | None = None,
                          controls: str = "fixed") -> StabilityTerms:
    """The doublet lattice at every k of ``ks`` (one AIC each) and the vortex lattice at ``mach`` (default: the
    middle of the speed range, as :func:`~aerotailor.glider.stability.solve`) on the glider of ``data`` (or
    ``glider``, of the same config); speeds (km/h EAS) default 100 km/h to 1.3 V_D in 20 km/h,
    ``required_pressure`` q∞ at 1.2 V_D. ``controls`` "free": the control surfaces' boxes splined to their own
    grids (the glider built with its circuits, as :func:`~aerotailor.glider.stability.build_basis`)."""
    glider = glider or data.glider
    v_d = glider.config.envelope.vd_kmh
    speeds = np.asarray(default_speeds_kmh(v_d, 20.0) if speeds_kmh is None else speeds_kmh, dtype=float)
    k = np.array(sorted(float(x) for x in ks))
    if len(speeds) < 1 or np.any(speeds <= 0) or len(k) < 1 or np.any(k <= 0):
        raise InputError(f"stability terms: speeds {speeds.tolist()} km/h and k {k.tolist()}: positive, one at least")
    mach = mach_of(speeds) if mach is None else float(mach)
    lattice, groups = glider_lattice(glider.config)
    g_kg, d_jg, d2_jg = glider_splines(glider.mesh, glider.model, lattice, groups if controls == "free" else None)
    loaded = spline_dofs(g_kg, d_jg)
    g_s, d1_s, d2_s = (m[:, loaded].toarray() for m in (g_kg, d_jg, d2_jg))
    c_ref = float(glider_reference(glider.config).oscillation_chord)
    ajjs = dlm_aics(lattice, mach, k, c_ref, method=DLM_METHOD)  # every k in one pass
    work = [oscillatory_work_matrix(lattice, ajj, g_s, d1_s, d2_s, kk, c_ref)
            for kk, ajj in tqdm(zip(k, ajjs, strict=True), "work matrices", len(k), disable=not progress)]
    work.append(aerodynamic_work_matrix(lattice, aic(lattice, mach), g_s, d1_s).astype(complex))
    q_req = (0.5 * SEA_LEVEL_DENSITY * (CLEARANCE_FACTOR * v_d * KMH) ** 2 if required_pressure is None
             else float(required_pressure))
    return StabilityTerms(np.array(work), k, c_ref, mach, speeds * KMH, SEA_LEVEL_DENSITY, float(modal_damping),
                          float(required_damping), q_req, float(ks_weight))


FREE_RIGID_MODES = 6  # the whole free glider's rigid-body modes, skipped by the controls-free design modes


@dataclass
class ControlsFreeTerms:
    """The controls-free constraints' data (:func:`build_free_terms`): the glider on its control circuits (each
    surface's rotation about its hinge on its circuit's spring, the config's ``circuit_stiffness_nm_per_rad``; the
    springs in K0, not designed), its design zones' modes on the whole structure (both symmetries: the
    full-span lattice couples the antisymmetric aileron motion with the wing's; the six rigid modes skipped),
    whose output DOFs are the spline DOFs with the control surfaces' boxes splined to their own grids; the PK
    flutter's terms on those DOFs (``stability``), the aileron's roll design on the same modes' structure
    (``roll``) and per other mass case of ``cases`` its design modes (the reference's zone bases and K, its own
    M = M_ref + ΔM)."""

    glider: Glider
    zoned: ZonedModes
    n_spline: int
    stability: StabilityTerms | None
    roll: RollDesign | None  # the roll-rate ratio's design model, controls free
    cases: dict[str, ZonedModes] = field(default_factory=dict)

    @property
    def n_modes(self) -> int:
        return self.zoned.n_modes


def build_free_terms(data: TailoringData, out: str | Path, speeds_kmh, n_modes: int, ks=K_VALUES,
                     ks_weight: float = KS_WEIGHT, flutter: bool = True, roll_speed_kmh: float | None = None,
                     mass_cases: tuple[str, ...] = ()) -> ControlsFreeTerms:
    """The controls-free terms of ``data``'s glider (the same config, mesh and mass case, built with its circuits
    under ``out``): ``n_modes`` elastic modes of the design zones ``data.zone_names`` (and the spar caps' stations
    of ``data.caps``) on the whole structure; with ``flutter`` the stability terms at ``speeds_kmh`` (as
    :func:`build_stability_terms`, its Mach number the speeds' middle one, ``ks_weight`` its ρ_KS); with
    ``roll_speed_kmh`` the roll-rate ratio's design model at that speed on the same zoned structure; per case of
    ``mass_cases`` (not the reference's) its modes on the same bases with that case's deck's M."""
    from aerotailor.glider.effectiveness import roll_design

    reference = data.glider
    glider = build_glider(reference.config, reference.density, out, reference.case, circuits=True,
                          mesh=reference.mesh)
    model = glider.model
    design, _, _ = design_zone_laminates(glider, data.zone_names)
    lattice, groups = glider_lattice(glider.config)
    g_kg, d_jg, _ = glider_splines(glider.mesh, model, lattice, groups)
    loaded = spline_dofs(g_kg, d_jg)
    mirror = mirror_of_pcomp(model.shells.property_ids, len(glider.mesh.mesh.shell_arrays()[2]))
    mass = mass_matrix(model)
    zoned = ZonedModes(model, design, len(data.zone_names), loaded, n_modes, n_skip=FREE_RIGID_MODES,
                       tolerance=data.zoned.tolerance, mass=mass, mirror=mirror)
    if data.caps is not None:
        if not np.array_equal(model.beams.nodes[data.caps.bars], reference.model.beams.nodes[data.caps.bars]):
            raise InputError(f"{glider.deck}: the spar caps' bars are not the locked glider's")
        append_cap_bases(zoned, model, data.caps)
    stability = None
    if flutter:
        stability = build_stability_terms(data, speeds_kmh, ks, ks_weight=ks_weight, glider=glider, controls="free")
    roll = None
    if roll_speed_kmh is not None:
        roll = roll_design(glider, data.zone_names, roll_speed_kmh, controls="free", zoned=zoned).design
    cases = {}
    for case in mass_cases:
        if case == reference.case:
            continue
        other = build_glider(reference.config, reference.density, Path(out) / case, case, circuits=True,
                             mesh=reference.mesh)
        change = mass_matrix(other.model) - mass
        if change.shape != mass.shape:
            raise InputError(f"{other.deck}: mass case {case} is not the reference's structure with other masses")
        cases[case] = zoned.with_mass_change(change)  # the bases and the K of every design shared
    return ControlsFreeTerms(glider, zoned, len(loaded), stability, roll, cases)
