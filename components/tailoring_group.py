"""TailoringGroup: ply thicknesses and angles of the G18's wing design zones → laminates → modes →
steady aerodynamic terms → elastic trim → deformation, mass and CG at several flight points (issue #7)."""

from __future__ import annotations

import openmdao.api as om

from aerotailor.aeroelastic.tailoring import TailoringData
from aerotailor.components.deformation_comp import DeformationComp
from aerotailor.components.laminate_comp import LaminateComp
from aerotailor.components.mass_comp import MassComp
from aerotailor.components.modal_aero_comp import ModalAeroComp
from aerotailor.components.modal_comp import ModalComp
from aerotailor.components.root_bending_comp import RootBendingComp
from aerotailor.components.trim_comp import TrimComp
from aerotailor.components.zone_stack_comp import ZoneStackComp


class TailoringGroup(om.Group):
    """Design variables ``zone{z}.ply_thickness`` (m) and ``zone{z}.ply_angle`` (deg) of each design zone;
    outputs ``trim.alpha``, ``trim.elevator`` (rad), ``deformation.tip_deflection`` (m),
    ``deformation.twist86``, ``deformation.tailboom`` (rad), ``bending.root_bending`` (N*m) per flight point,
    ``mass.mass``,
    ``mass.structural_mass`` (kg) and ``mass.x_cg`` (m). The geometry-only data (AIC, splines, the zones'
    basis matrices) come built in ``data``."""

    def initialize(self) -> None:
        self.options.declare("data", types=TailoringData)

    def setup(self) -> None:
        data: TailoringData = self.options["data"]
        nz = len(data.zone_names)
        n_points, n_modes = len(data.speed), data.zoned.n_modes
        n_rows = data.n_spline + data.output_matrix.shape[1]
        for z, stacking in enumerate(data.stackings):
            self.add_subsystem(f"zone{z}", LaminateComp(stacking=stacking, num_zones=1))
        self.add_subsystem("zones", ZoneStackComp(n_zones=nz))
        for z in range(nz):
            for name in ("A", "B", "D", "transverse_shear", "mass_per_area"):
                self.connect(f"zone{z}.{name}", f"zones.{name}_{z}")
        self.add_subsystem("modes", ModalComp(zoned=data.zoned))
        for name in ("A", "B", "D", "transverse_shear", "mass_per_area"):
            self.connect(f"zones.{name}", f"modes.{name}")
        self.add_subsystem("mass", MassComp(mass0=float(data.mass0), moment0=float(data.moment0),
                                            area=data.zone_area, x=data.zone_x, mass_per_area0=data.mass_per_area0))
        self.connect("zones.mass_per_area", "mass.mass_per_area")
        self.add_subsystem("aero", ModalAeroComp(work=data.work, forces=data.rigid_forces, n_rows=n_rows,
                                                 n_modes=n_modes))
        self.connect("modes.mode_shapes", "aero.mode_shapes")
        self.add_subsystem("trim", TrimComp(n_points=n_points, n_modes=n_modes,
                                                   reference_chord=float(data.chord)))
        for name in ("q_ee", "q_er", "lift_e", "moment_e"):
            self.connect(f"aero.{name}", f"trim.{name}")
        self.connect("modes.omega2", "trim.omega2")
        self.connect("mass.mass", "trim.mass")
        self.connect("mass.x_cg", "trim.x_cg")
        self.set_input_defaults("speed", data.speed, units="m/s")
        self.set_input_defaults("density", data.density, units="kg/m**3")
        self.set_input_defaults("nz", data.nz)
        self.set_input_defaults("trim.lift_r", data.lift_r, units="m**2")
        self.set_input_defaults("trim.moment_r", data.moment_r, units="m**3")
        self.add_subsystem("deformation", DeformationComp(matrix=data.output_matrix, first_row=data.n_spline,
                                                          n_points=n_points, n_modes=n_modes))
        self.connect("modes.mode_shapes", "deformation.mode_shapes")
        self.connect("trim.eta", "deformation.eta")
        self.add_subsystem("bending", RootBendingComp(n_points=n_points, n_modes=n_modes, bending_r=data.bending_r,
                                                      reference_chord=float(data.chord),
                                                      mass_moment0=float(data.wing_mass_moment0),
                                                      zone_moment=data.zone_moment,
                                                      mass_per_area0=data.mass_per_area0))
        for name in ("eta", "alpha", "elevator"):
            self.connect(f"trim.{name}", f"bending.{name}")
        self.connect("aero.bending_e", "bending.bending_e")
        self.connect("zones.mass_per_area", "bending.mass_per_area")
        self.promotes("trim", inputs=[("speed", "speed"), ("density", "density"), ("nz", "nz")])
        self.promotes("bending", inputs=[("speed", "speed"), ("density", "density"), ("nz", "nz")])
        for z in range(nz):
            self.set_input_defaults(f"zone{z}.ply_thickness", data.thickness[z][None, :], units="m")
            self.set_input_defaults(f"zone{z}.ply_angle", data.angle[z][None, :], units="deg")
