"""TailoringGroup: ply thicknesses and angles of the G18's wing design zones → laminates → elastic trim →
deformation, mass and CG at several flight points (the group's inputs speed, density, nz); the trim on the
whole structure (DirectTrimComp, the default) or in the modal subspace (ModalComp → ModalAeroComp →
TrimComp); optionally the stability constraints (ModalComp → OscillatoryGAFComp → FlutterComp and
DivergenceComp); optionally the aileron's roll-rate effectiveness (EffectivenessComp); optionally the
controls-free flutter and roll-rate effectiveness (the same components on the glider on its control circuits)."""

from __future__ import annotations

import numpy as np
import openmdao.api as om

from aerotailor.aeroelastic.effectiveness import RollDesign
from aerotailor.components.buckling_comp import BucklingComp
from aerotailor.components.deflection_comp import DeflectionComp
from aerotailor.components.deformation_comp import DeformationComp
from aerotailor.components.direct_trim_comp import DirectTrimComp
from aerotailor.components.divergence_comp import DivergenceComp
from aerotailor.components.effectiveness_comp import EffectivenessComp
from aerotailor.components.flutter_comp import FlutterComp
from aerotailor.components.laminate_comp import LaminateComp
from aerotailor.components.mass_comp import MassComp
from aerotailor.components.modal_aero_comp import ModalAeroComp
from aerotailor.components.modal_comp import ModalComp
from aerotailor.components.oscillatory_gaf_comp import OscillatoryGAFComp
from aerotailor.components.panel_loads_comp import PanelLoadsComp
from aerotailor.components.root_bending_comp import RootBendingComp
from aerotailor.components.sandwich_comp import SandwichComp
from aerotailor.components.spar_cap_comp import SparCapComp
from aerotailor.components.spar_cap_section_comp import SparCapSectionComp
from aerotailor.components.strength_comp import StrengthComp
from aerotailor.components.trim_comp import TrimComp
from aerotailor.components.zone_plies_comp import ZonePliesComp
from aerotailor.components.zone_stack_comp import ZoneStackComp
from aerotailor.glider.tailoring import CheckTerms, ControlsFreeTerms, MassCaseTerms, StabilityTerms, TailoringData

ZONE_INPUTS = ("A", "B", "D", "transverse_shear", "mass_per_area")  # the zones' laminates, ZoneStackComp's outputs


class TailoringGroup(om.Group):
    """Design variables ``zone{z}.ply_thickness`` (m) and ``zone{z}.ply_angle`` (deg) of each design zone;
    outputs ``trim.alpha``, ``trim.elevator`` (rad), ``deformation.tip_deflection`` (m),
    ``deformation.twist86``, ``deformation.tailboom`` (rad), ``deformation.twist`` (rad, per flight point and
    twist station of ``data.twist_y``), ``bending.root_bending`` (N*m) per flight point,
    ``mass.mass``,
    ``mass.structural_mass`` (kg) and ``mass.x_cg`` (m). The geometry-only data (AIC, splines, the zones'
    basis matrices) come built in ``data``. With ``data.caps`` (:class:`~aerotailor.glider.tailoring.CapStations`)
    the design variable ``caps.thickness`` (m) of the spar caps at the wing's stations too: SparCapSectionComp gives
    their zones after the skin zones' (stiffness, mass: ``mass.structural_mass`` is then the skins' and the
    caps') and the checked bars' thickness to the spar-cap checks.

    ``method="direct"`` solves the trim on the whole structure (its flexibility at the spline and output
    DOFs, inertia relief; Nastran's SOL 144); ``"modal"`` on ``data.zoned.n_modes`` symmetric elastic modes,
    the reference study's method, whose truncation converges slowly for the G18 at high dynamic pressure (at
    280 km/h the twist at 86 % span is −0.40° with 12 modes, −1.77° with 40, −2.08° exact).

    ``stability`` (:class:`~aerotailor.glider.tailoring.StabilityTerms`) adds the constraints on the same
    ``data.zoned.n_modes`` symmetric elastic modes (``modes``, shared with the modal trim): ``flutter.ks``
    = KS(g − g_req) over every PK root at every speed and ``flutter.damping``, ``divergence.margin`` =
    q_req/q_D − 1 and ``divergence.inverse_pressure``; each ≤ 0 when clear. With the direct trim the chain is
    the sub-problem ``stability`` (an om.SubmodelComp whose partials are its reverse totals): ``flutter.ks`` and
    ``divergence.margin`` are its outputs promoted under those names, ``flutter.damping`` and
    ``divergence.inverse_pressure`` its problem's (``stability.problem``); per other mass case of
    ``stability_cases`` the flutter alone as ``stability_{case}`` (``flutter_{case}.ks``: the same terms on the
    symmetric modes of that case's mass matrix, the zone bases and K shared).

    ``effectiveness`` (:class:`~aerotailor.aeroelastic.effectiveness.RollDesign`, from
    :func:`~aerotailor.glider.effectiveness.roll_design` on the same locked-hinge glider and zones in the order of
    ``data.zone_names``) adds ``effectiveness.roll_rate_ratio``, the aileron's steady roll rate per deflection,
    elastic over rigid, controls fixed, on the zones' laminates (their mass per area the laminate's alone).

    ``free`` (:class:`~aerotailor.glider.tailoring.ControlsFreeTerms`, the same zones in the same order) adds the
    controls-free constraints on the glider on its control circuits: the sub-problem ``stability_free`` of
    ModalComp ``modes_free`` (the whole structure's ``free.n_modes`` elastic modes) → OscillatoryGAFComp
    ``stability_gaf_free`` → FlutterComp ``flutter_free`` (its output ``flutter_free.ks`` ≤ 0 when clear; its
    problem's ``flutter_free.damping``), per other mass case of ``free.cases`` the same as
    ``stability_free_{case}`` (``flutter_free_{case}.ks``); and EffectivenessComp ``effectiveness_free``
    (``effectiveness_free.roll_rate_ratio``)."""

    def initialize(self) -> None:
        self.options.declare("data", types=TailoringData, recordable=False)
        self.options.declare("method", default="direct", values=("direct", "modal"))
        self.options.declare("stability", default=None, types=StabilityTerms, allow_none=True, recordable=False,
                             desc="the flutter and divergence constraints' data (None: without them)")
        self.options.declare("effectiveness", default=None, types=RollDesign, allow_none=True, recordable=False,
                             desc="the roll-rate effectiveness' design model (None: without it)")
        self.options.declare("free", default=None, types=ControlsFreeTerms, allow_none=True, recordable=False,
                             desc="the controls-free flutter and roll-rate terms (None: without them)")
        self.options.declare("stability_cases", default=(), types=tuple,
                             desc="the other mass cases (of data.mass_cases) whose controls-fixed flutter the "
                                  "group holds too (flutter_{case}.ks; the direct trim's)")

    def setup(self) -> None:
        data: TailoringData = self.options["data"]
        nz = len(data.zone_names)
        direct = self.options["method"] == "direct"
        checks = data.checks
        if checks is not None and not direct:
            raise ValueError("TailoringGroup: the strength, buckling and spar-cap checks need the direct trim")
        for z, stacking in enumerate(data.stackings):
            if checks is None:
                self.add_subsystem(f"zone{z}", LaminateComp(stacking=stacking, num_zones=1))
                continue
            zone = self.add_subsystem(f"zone{z}", om.Group())  # the plies go on to the checks after the trim
            zone.add_subsystem("laminate", LaminateComp(stacking=stacking, num_zones=1), promotes=["*"])
            zone.add_subsystem("plies", ZonePliesComp(n_plies=stacking.n_plies),
                               promotes_inputs=["ply_thickness", "ply_angle"])
        self._analysis(data, direct)
        if data.caps is not None:
            self.set_input_defaults("caps.thickness", data.caps.thickness0, units="m")
        if checks is not None:
            self._checks(data, checks)
        if self.options["stability"] is not None:
            self._stability(data, self.options["stability"], add_modes=direct)
        if self.options["effectiveness"] is not None:
            roll: RollDesign = self.options["effectiveness"]
            if roll.zoned.n_zones != data.zoned.n_zones:
                raise ValueError(f"TailoringGroup: the roll design has {roll.zoned.n_zones} zones, the data "
                                 f"{data.zoned.n_zones}")
            self.add_subsystem("effectiveness", EffectivenessComp(design=roll))
            for name in ZONE_INPUTS:
                self.connect(f"zones.{name}", f"effectiveness.{name}")
        if self.options["free"] is not None:
            self._controls_free(data, self.options["free"])
        for z in range(nz):
            self.set_input_defaults(f"zone{z}.ply_thickness", data.thickness[z][None, :], units="m")
            self.set_input_defaults(f"zone{z}.ply_angle", data.angle[z][None, :], units="deg")

    def _analysis(self, data: TailoringData, direct: bool, laminate: str = "zone{z}") -> None:
        """ZoneStackComp of the zones' laminates (zone z's A, B, D, transverse_shear, mass_per_area under
        ``laminate``), MassComp, the trim (direct or modal) and RootBendingComp after it, the flight condition's
        defaults."""
        nz, n_points, n_modes = len(data.zone_names), len(data.speed), data.zoned.n_modes
        caps = data.caps
        if caps is not None:
            self.add_subsystem("caps", SparCapSectionComp(modulus=caps.modulus, density=caps.density,
                                                          weights=caps.weights[:len(caps.right_y)]))
        self.add_subsystem("zones", ZoneStackComp(n_zones=data.zoned.n_zones))
        for z in range(nz):
            for name in ZONE_INPUTS:
                self.connect(f"{laminate.format(z=z)}.{name}", f"zones.{name}_{z}")
        for s in range(0 if caps is None else caps.n_stations):
            for name in ZONE_INPUTS:
                self.connect(f"caps.{name}", f"zones.{name}_{nz + s}", src_indices=om.slicer[s:s + 1])
        self.add_subsystem("mass", MassComp(mass0=float(data.mass0), moment0=float(data.moment0),
                                            area=data.zone_area, x=data.zone_x, mass_per_area0=data.mass_per_area0))
        self.connect("zones.mass_per_area", "mass.mass_per_area")
        if direct:
            self._direct_trim(data)
            for case in data.mass_cases:
                self._mass_case(data, case)
        elif data.mass_cases:
            raise ValueError("TailoringGroup: the other mass cases need the direct trim")
        else:
            self._modal_trim(data)
        # after the trim: a group runs its subsystems in the order they were added
        self.add_subsystem("bending", RootBendingComp(n_points=n_points, n_modes=data.n_spline if direct else n_modes,
                                                      bending_r=data.bending_r, reference_chord=float(data.chord),
                                                      mass_moment0=float(data.wing_mass_moment0),
                                                      zone_moment=data.zone_moment,
                                                      mass_per_area0=data.mass_per_area0))
        self.connect("zones.mass_per_area", "bending.mass_per_area")
        self.promotes("bending", inputs=[("speed", "speed"), ("density", "density"), ("nz", "nz")])
        if direct:
            self.connect("trim.displacements", "bending.eta", src_indices=om.slicer[:, :data.n_spline])
            self.set_input_defaults("bending.bending_e", data.rigid_forces[:, :, 6], units="m**2")
        else:
            self.connect("trim.eta", "bending.eta")
            self.connect("aero.bending_e", "bending.bending_e")
        for name in ("alpha", "elevator"):
            self.connect(f"trim.{name}", f"bending.{name}")
        self.set_input_defaults("speed", data.speed, units="m/s")
        self.set_input_defaults("density", data.density, units="kg/m**3")
        self.set_input_defaults("nz", data.nz)

    def _direct_trim(self, data: TailoringData) -> None:
        """DirectTrimComp → DeflectionComp (the root bending then takes the spline displacements as its η and
        the box weights' r_B as its per-η terms, constant)."""
        n_points = len(data.speed)
        self.add_subsystem("trim", DirectTrimComp(direct=data.direct,
                                                  extra=[] if data.checks is None else data.checks.extra))
        for name in ZONE_INPUTS:
            self.connect(f"zones.{name}", f"trim.{name}")
        self.connect("mass.mass", "trim.mass")
        self.connect("mass.x_cg", "trim.x_cg")
        self.promotes("trim", inputs=[("speed", "speed"), ("density", "density"), ("nz", "nz")])
        self.add_subsystem("deformation", DeflectionComp(matrix=data.output_matrix, first_row=data.n_spline,
                                                         n_points=n_points))
        self.connect("trim.displacements", "deformation.displacements")

    def _mass_case(self, data: TailoringData, case: MassCaseTerms) -> None:
        """MassComp ``mass_{case}`` (the reference's mass and moment plus the case's), DirectTrimComp
        ``trim_{case}`` at the case's flight points (their speed, density and n_z its own inputs), DeflectionComp
        ``deformation_{case}``."""
        name = case.name
        self.add_subsystem(f"mass_{name}", MassComp(mass0=float(data.mass0 + case.mass_change),
                                                    moment0=float(data.moment0 + case.moment_change),
                                                    area=data.zone_area, x=data.zone_x,
                                                    mass_per_area0=data.mass_per_area0))
        self.connect("zones.mass_per_area", f"mass_{name}.mass_per_area")
        self.add_subsystem(f"trim_{name}", DirectTrimComp(direct=case.direct,
                                                          extra=[] if case.checks is None else case.checks.extra))
        for quantity in ZONE_INPUTS:
            self.connect(f"zones.{quantity}", f"trim_{name}.{quantity}")
        self.connect(f"mass_{name}.mass", f"trim_{name}.mass")
        self.connect(f"mass_{name}.x_cg", f"trim_{name}.x_cg")
        self.add_subsystem(f"deformation_{name}", DeflectionComp(matrix=data.output_matrix, first_row=data.n_spline,
                                                                 n_points=len(case.flights)))
        self.connect(f"trim_{name}.displacements", f"deformation_{name}.displacements")

    def _checks(self, data: TailoringData, checks: CheckTerms) -> None:
        """The group ``checks``: per checked flight point p and design zone z StrengthComp
        (``checks.strength_p{p}_z{z}``) on the zone's elements' strains and PanelLoadsComp → BucklingComp
        (``checks.buckling_p{p}_z{z}``) on its skin panels, per point SparCapComp (``checks.spar_cap_p{p}``), all at
        ultimate (``checks.ultimate`` × the limit strains); the same for each other mass case's checked points
        (``checks.strength_{case}_p{p}_z{z}``, … on ``trim_{case}``); the indices gathered in ``checks.strength``
        (n_checked n_zones: point-major, the reference case's points first, then each other case's),
        ``checks.buckling`` (n_checked × the zones with skin panels, ``checks.panel_zones``), ``checks.wrinkling``
        and ``checks.core_shear`` (n_checked × the sandwich zones, ``checks.sandwich_zones``: SandwichComp
        ``checks.sandwich_{label}_z{z}``) and ``cap_checks.spar_cap`` (n_checked,), promoted from the group's
        ``cap_checks``. The group's linear system is one assembled sparse Jacobian (DirectSolver, factored once
        per linearisation: the checks are feed-forward), so that each right-hand side of the totals crosses its
        components (the sizing study's: 16 points × 51) in one sparse solve."""
        sources = [("trim", "", checks)] + [(f"trim_{case.name}", f"{case.name}_", case.checks)
                                            for case in data.mass_cases if case.checks is not None]
        group = self.add_subsystem("checks", om.Group(), promotes_outputs=["cap_checks.spar_cap"])
        group.linear_solver = om.DirectSolver(assemble_jac=True)
        n_zones = len(data.zone_names)
        c = 0
        for trim, prefix, terms in sources:
            for p in terms.points:
                self._point_checks(data, terms, group, trim, f"{prefix}p{p}", p, c)
                c += 1
        n_sandwich = c * len(checks.sandwich_zones)
        for name, size in (("strength", c * n_zones), ("buckling", c * len(checks.panel_zones)),
                           ("wrinkling", n_sandwich), ("core_shear", n_sandwich)):
            if not size:
                continue
            mux = group.add_subsystem(f"{name}_mux", om.MuxComp(vec_size=size), promotes=["*"])
            mux.add_var(name, shape=(1,), axis=0)
        group.add_subsystem("cap_checks", om.MuxComp(vec_size=c)).add_var("spar_cap", shape=(1,), axis=0)

    def _point_checks(self, data: TailoringData, checks: CheckTerms, group: om.Group, trim: str, label: str, p: int,
                      c: int) -> None:
        """The checks of flight point ``p`` of the trim ``trim`` (subsystems ``strength_{label}_z{z}``, … of
        ``group``, the checks), the ``c``-th checked point of the mux."""
        n_e, n_zones = checks.n_elements, len(data.zone_names)
        factor = float(checks.ultimate)
        at = f"{group.name}."  # the checks' paths in this group

        def columns(elements: np.ndarray, width: int, total: int) -> np.ndarray:
            """Flat indices of ``elements``' ``width`` rows in point p's row of an output (n_points, total)."""
            return (p * total + width * elements[:, None] + np.arange(width)).ravel()

        for z, stacking in enumerate(data.stackings):
            elements = checks.zone_elements[z]
            name = group.add_subsystem(
                f"strength_{label}_z{z}", StrengthComp(stacking=stacking, allowables=checks.allowables[z],
                                                       num_elements=len(elements), load_factor=factor)).name
            strength = at + name
            self._strains(trim, (f"{strength}.membrane_strain", f"{strength}.curvature"), columns(elements, 3, 3 * n_e))
            self._plies(z, strength)
            group.connect(f"{name}.failure", f"strength_{c * n_zones + z}")
        for k, z in enumerate(checks.sandwich_zones):  # face wrinkling and core shear of the sandwich skins
            core, allowables = checks.cores[z]
            elements = checks.zone_elements[z]
            name = group.add_subsystem(
                f"sandwich_{label}_z{z}", SandwichComp(stacking=data.stackings[z], core=core, allowables=allowables,
                                                       num_elements=len(elements), load_factor=factor)).name
            sandwich = at + name
            self._strains(trim, (f"{sandwich}.membrane_strain", f"{sandwich}.curvature"), columns(elements, 3, 3 * n_e))
            self.connect(f"{trim}.shear_strains", f"{sandwich}.shear_strain",
                         src_indices=columns(elements, 2, 2 * n_e), flat_src_indices=True)
            self._plies(z, sandwich)
            self.connect(f"zone{z}.transverse_shear", f"{sandwich}.transverse_shear")
            for quantity in ("wrinkling", "core_shear"):
                group.connect(f"{name}.{quantity}", f"{quantity}_{c * len(checks.sandwich_zones) + k}")
        panel_zones = checks.panel_zones
        for k, z in enumerate(panel_zones):  # the skin zones' panels (the webs and ribs have none)
            stacking = data.stackings[z]
            loads = group.add_subsystem(f"panels_{label}_z{z}", PanelLoadsComp(averaging=checks.panel_averaging[z]))
            buckling = group.add_subsystem(  # after its loads: a group runs its subsystems in the order added
                f"buckling_{label}_z{z}", BucklingComp(stacking=stacking, a=checks.panel_a[z], b=checks.panel_b[z],
                                                       load_factor=factor))
            self._strains(trim, (f"{at}{loads.name}.strains", f"{at}{loads.name}.curvatures"),
                          columns(checks.panel_elements[z], 3, 3 * n_e))
            self._plies(z, at + buckling.name)
            self.connect(f"zone{z}.A", f"{at}{loads.name}.A")
            self.connect(f"zone{z}.B", f"{at}{loads.name}.B")
            group.connect(f"{loads.name}.nx", f"{buckling.name}.nx")
            group.connect(f"{loads.name}.nxy", f"{buckling.name}.nxy")
            group.connect(f"{buckling.name}.buckling", f"buckling_{c * len(panel_zones) + k}")
        caps = group.add_subsystem(f"spar_cap_{label}", SparCapComp(num_bars=checks.n_bars, tension=checks.cap_tension,
                                                                    compression=checks.cap_compression,
                                                                    load_factor=factor))
        bars = np.arange(checks.n_bars)
        self.connect(f"{trim}.cap_strains", f"{at}{caps.name}.axial_strain",
                     src_indices=columns(bars, 1, checks.n_bars), flat_src_indices=True)
        self.connect(f"{trim}.cap_curvatures", f"{at}{caps.name}.curvature",
                     src_indices=columns(bars, 2, 2 * checks.n_bars), flat_src_indices=True)
        if data.caps is None:
            self.set_input_defaults(f"{at}{caps.name}.thickness", 2.0 * checks.cap_half_depth, units="m")
        else:
            self.connect("caps.bar_thickness", f"{at}{caps.name}.thickness")
        self.set_input_defaults(f"{at}{caps.name}.width", 2.0 * checks.cap_half_width, units="m")
        group.connect(f"{caps.name}.failure", f"cap_checks.spar_cap_{c}")

    def _strains(self, trim: str, targets: tuple[str, str], indices: np.ndarray) -> None:
        """The trim's strain and curvature rows ``indices`` to the ``targets`` (membrane strain, curvature)."""
        for source, target in zip((f"{trim}.strains", f"{trim}.curvatures"), targets, strict=True):
            self.connect(source, target, src_indices=indices, flat_src_indices=True)

    def _plies(self, z: int, target: str) -> None:
        self.connect(f"zone{z}.plies.thickness", f"{target}.ply_thickness")
        self.connect(f"zone{z}.plies.angle", f"{target}.ply_angle")

    def _modes(self, data: TailoringData) -> None:
        self.add_subsystem("modes", ModalComp(zoned=data.zoned))
        for name in ZONE_INPUTS:
            self.connect(f"zones.{name}", f"modes.{name}")

    def _stability(self, data: TailoringData, terms: StabilityTerms, add_modes: bool) -> None:
        """ModalComp (unless the modal trim has it) → OscillatoryGAFComp on the spline rows (W(k) and W0 in one
        stack) → FlutterComp on Q_hh(k), DivergenceComp on the steady Q_hh; with ``add_modes`` (the direct trim) the
        chain as the sub-problem ``stability``, and ``stability_{case}`` (FlutterComp ``flutter_{case}``) of each
        other mass case of ``stability_cases`` on its modes (:meth:`_reverse_chain`)."""
        cases = {case.name: case for case in data.mass_cases}
        unknown = sorted(set(self.options["stability_cases"]) - set(cases))
        if unknown:
            raise ValueError(f"TailoringGroup: stability_cases {unknown}: allowed are the data's other mass cases "
                             f"{sorted(cases)}")
        if not add_modes:
            _flutter_chain(self, data.zoned.n_modes, terms, terms.work, "", data.n_spline, divergence=True)
            return
        self._reverse_chain("stability", data.zoned, terms, terms.work, "", data.n_spline, divergence=True)
        for name in self.options["stability_cases"]:  # the same lattice, the case's M; the divergence the reference's
            self._reverse_chain(f"stability_{name}", cases[name].direct.zoned, terms, terms.work[:terms.n_k],
                                f"_{name}", data.n_spline, divergence=False)

    def _reverse_chain(self, name: str, zoned, terms: StabilityTerms, work: np.ndarray, suffix: str,
                       spline_rows: int | None, divergence: bool) -> None:
        """ModalComp ``modes{suffix}`` → OscillatoryGAFComp → FlutterComp (→ DivergenceComp) in a sub-problem, the
        SubmodelComp ``name`` on the zones' laminates, its constraint outputs promoted as the components' own
        (``flutter{suffix}.ks``, ``divergence.margin``). Its partials are the sub-problem's totals, reverse (OpenMDAO's
        choice for its one or two scalar outputs against the zones' 22 entries each): one adjoint right-hand side
        per mode and output (ModalComp's adjoint, OscillatoryGAFComp's reverse product) instead of Nelson's one per
        zone entry, and one dense row per output to the whole model's forward pass; the modes' factors kept for
        the second output's seed where there are two. The SubmodelComp's ``problem`` holds the chain's other
        outputs (``flutter{suffix}.damping``, ``divergence.inverse_pressure``)."""
        inner = om.Problem(reports=False)
        inner.model.add_subsystem(f"modes{suffix}", ModalComp(zoned=zoned, keep_factors=divergence),
                                  promotes_inputs=list(ZONE_INPUTS))
        _flutter_chain(inner.model, zoned.n_modes, terms, work, suffix, spline_rows, divergence)
        outputs = [f"flutter{suffix}.ks"] + (["divergence.margin"] if divergence else [])
        self.add_subsystem(name, om.SubmodelComp(problem=inner, inputs=list(ZONE_INPUTS),
                                                 outputs=[(o, o.replace(".", "_")) for o in outputs]),
                           promotes_outputs=[(o.replace(".", "_"), o) for o in outputs])
        for quantity in ZONE_INPUTS:
            self.connect(f"zones.{quantity}", f"{name}.{quantity}")

    def _controls_free(self, data: TailoringData, free: ControlsFreeTerms) -> None:
        """The sub-problem (:meth:`_reverse_chain`) ``stability_free`` of ModalComp ``modes_free`` →
        OscillatoryGAFComp (W(k) alone) → FlutterComp ``flutter_free`` of the reference, ``stability_free_{case}``
        of each of ``free.cases``, EffectivenessComp of ``free.roll``, all on the zones' laminates."""
        if free.zoned.n_zones != data.zoned.n_zones:
            raise ValueError(f"TailoringGroup: the controls-free modes have {free.zoned.n_zones} zones, the data "
                             f"{data.zoned.n_zones}")
        terms = free.stability
        for suffix, zoned in ([("_free", free.zoned)] + [(f"_free_{c}", z) for c, z in free.cases.items()]
                              if terms is not None else []):
            self._reverse_chain(f"stability{suffix}", zoned, terms, terms.work[:terms.n_k], suffix, None,
                                divergence=False)
        if free.roll is not None:
            self.add_subsystem("effectiveness_free", EffectivenessComp(design=free.roll))
            for name in ZONE_INPUTS:
                self.connect(f"zones.{name}", f"effectiveness_free.{name}")

    def _modal_trim(self, data: TailoringData) -> None:
        """ModalComp → ModalAeroComp → TrimComp → DeformationComp on the zoned modes."""
        n_points, n_modes = len(data.speed), data.zoned.n_modes
        n_rows = data.n_spline + data.output_matrix.shape[1]
        self._modes(data)
        self.add_subsystem("aero", ModalAeroComp(work=data.work, forces=data.rigid_forces, n_rows=n_rows,
                                                 n_modes=n_modes))
        self.connect("modes.mode_shapes", "aero.mode_shapes")
        self.add_subsystem("trim", TrimComp(n_points=n_points, n_modes=n_modes, reference_chord=float(data.chord)))
        for name in ("q_ee", "q_er", "lift_e", "moment_e"):
            self.connect(f"aero.{name}", f"trim.{name}")
        self.connect("modes.omega2", "trim.omega2")
        self.connect("mass.mass", "trim.mass")
        self.connect("mass.x_cg", "trim.x_cg")
        self.set_input_defaults("trim.lift_r", data.lift_r, units="m**2")
        self.set_input_defaults("trim.moment_r", data.moment_r, units="m**3")
        self.add_subsystem("deformation", DeformationComp(matrix=data.output_matrix, first_row=data.n_spline,
                                                          n_points=n_points, n_modes=n_modes))
        self.connect("modes.mode_shapes", "deformation.mode_shapes")
        self.connect("trim.eta", "deformation.eta")
        self.promotes("trim", inputs=[("speed", "speed"), ("density", "density"), ("nz", "nz")])


def _flutter_chain(group: om.Group, n_modes: int, terms: StabilityTerms, work: np.ndarray, suffix: str,
                   spline_rows: int | None, divergence: bool) -> None:
    """OscillatoryGAFComp ``stability_gaf{suffix}`` on ModalComp ``modes{suffix}``'s first ``spline_rows`` rows
    (all with None) → FlutterComp ``flutter{suffix}``, with ``divergence`` DivergenceComp ``divergence`` on the
    steady Q_hh (``work``'s last matrix W0), in ``group``."""
    modes, gaf, flutter = f"modes{suffix}", f"stability_gaf{suffix}", f"flutter{suffix}"
    n_k = terms.n_k
    group.add_subsystem(gaf, OscillatoryGAFComp(work=work, n_modes=n_modes))
    group.connect(f"{modes}.mode_shapes", f"{gaf}.mode_shapes",
                  src_indices=om.slicer[:, :] if spline_rows is None else om.slicer[:spline_rows, :])
    group.add_subsystem(flutter, FlutterComp(n_modes=n_modes, k=terms.k, c_ref=terms.c_ref, speeds=terms.speeds,
                                             density=terms.density, modal_damping=terms.modal_damping,
                                             required_damping=terms.required_damping, ks_weight=terms.ks_weight))
    group.connect(f"{modes}.omega2", f"{flutter}.omega2")
    for part in ("real", "imag"):
        group.connect(f"{gaf}.Qhh_{part}", f"{flutter}.Qhh_{part}", src_indices=om.slicer[:n_k, :, :])
    if divergence:
        group.add_subsystem("divergence", DivergenceComp(n_modes=n_modes, required_pressure=terms.required_pressure))
        group.connect(f"{modes}.omega2", "divergence.omega2")
        group.connect(f"{gaf}.Qhh_real", "divergence.Qhh", src_indices=om.slicer[n_k, :, :])
