"""ModalComp: laminate stiffness and mass per area of each design zone → natural frequencies² and mode
shapes at chosen DOFs, with exact eigenvalue and eigenvector (Nelson) derivatives, forward or adjoint."""

from __future__ import annotations

import numpy as np
import openmdao.api as om

from aerotailor.errors import InputError
from aerotailor.structure.design_modes import ZonedModes


class ModalComp(om.ExplicitComponent):
    """Wraps :class:`~aerotailor.structure.design_modes.ZonedModes`.

    Inputs per zone (material axes, as LaminateComp gives them): A (N/m), B (N), D (N*m),
    transverse_shear (N/m), mass_per_area (kg/m**2). Outputs: ``omega2`` = ω² (1/s**2) of the elastic
    modes and ``mode_shapes`` (n_output_dofs, n_modes) in m, mass-normalised to a generalised mass of
    1 kg (φᵀ M φ = 1 kg).

    Derivatives matrix-free: forward, the product with Nelson's dense Jacobian (every mode depends on every
    zone; one solve per mode with a right-hand side per design parameter, computed once per design);
    reverse, :meth:`~aerotailor.structure.design_modes.ZonedModes.adjoint` (one right-hand side per mode and
    seed, on the modes' factors kept for the design unless ``keep_factors`` is False), so that a few outputs of
    many design variables pay for the modes' factorisations and hardly more.
    """

    def initialize(self) -> None:
        self.options.declare("zoned", types=ZonedModes, desc="the structural model with its design zones")
        self.options.declare("keep_factors", default=True, types=bool,
                             desc="reverse: the modes' factors kept for every seed of a design (False: one seed "
                             "per design, each mode factored for it alone)")

    def setup(self) -> None:
        zoned: ZonedModes = self.options["zoned"]
        nz, n_modes, n_out = zoned.n_zones, zoned.n_modes, len(zoned.output_dofs)
        self.add_input("A", shape=(nz, 3, 3), units="N/m")
        self.add_input("B", shape=(nz, 3, 3), units="N")
        self.add_input("D", shape=(nz, 3, 3), units="N*m")
        self.add_input("transverse_shear", shape=(nz, 2, 2), units="N/m")
        self.add_input("mass_per_area", shape=(nz,), units="kg/m**2")
        self.add_output("omega2", shape=(n_modes,), units="1/s**2")
        self.add_output("mode_shapes", shape=(n_out, n_modes), units="m")
        self._cache: tuple[bytes, object] | None = None

    def _solve(self, inputs, derivatives: bool):
        """The modes of these inputs, cached; the derivatives (Nelson's solves, from the cached eigenpairs)
        only when asked for, so that evaluations without partials (finite differences, a DOE) pay for the
        eigen solve alone."""
        key = b"".join(np.ascontiguousarray(inputs[n]).tobytes()
                       for n in ("A", "B", "D", "transverse_shear", "mass_per_area"))
        zoned = self.options["zoned"]
        if self._cache is None or self._cache[0] != key:
            self._cache = (key, zoned.solve(inputs["A"], inputs["B"], inputs["D"], inputs["transverse_shear"],
                                            inputs["mass_per_area"], derivatives=False))
        return zoned.differentiate(self._cache[1]) if derivatives else self._cache[1]

    def compute(self, inputs, outputs) -> None:
        try:
            result = self._solve(inputs, derivatives=False)
        except InputError as exc:  # e.g. the eigen solve failed: a driver records the case as failed
            raise om.AnalysisError(f"{self.pathname}: {exc}") from None
        outputs["omega2"] = result.omega2
        outputs["mode_shapes"] = result.shapes

    def compute_jacvec_product(self, inputs, d_inputs, d_outputs, mode) -> None:
        zoned: ZonedModes = self.options["zoned"]
        blocks = (("A", "A"), ("B", "B"), ("D", "D"), ("transverse_shear", "H"), ("mass_per_area", "mass"))
        if mode == "fwd":
            derivs = self._solve(inputs, derivatives=True).derivatives
            for out, key in (("omega2", "omega2"), ("mode_shapes", "shapes")):
                if out not in d_outputs:
                    continue
                size = d_outputs[out].size
                for name, block in blocks:
                    if name in d_inputs:
                        d_outputs[out] += (derivs[f"d{key}_d{block}"].reshape(size, -1)
                                           @ d_inputs[name].ravel()).reshape(d_outputs[out].shape)
            return
        n_modes, n_out = zoned.n_modes, len(zoned.output_dofs)
        omega2_bar = d_outputs["omega2"] if "omega2" in d_outputs else np.zeros(n_modes)
        shapes_bar = d_outputs["mode_shapes"] if "mode_shapes" in d_outputs else np.zeros((n_out, n_modes))
        gradient = zoned.adjoint(self._solve(inputs, derivatives=False), omega2_bar, shapes_bar,
                                 keep=self.options["keep_factors"])
        for name, block in blocks:
            if name in d_inputs:
                d_inputs[name] += gradient[block]
