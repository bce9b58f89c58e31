"""ModalAeroComp: mode shapes at the spline DOFs → the steady aerodynamic terms TrimComp takes, per flight point."""

from __future__ import annotations

import numpy as np
import openmdao.api as om

from aerotailor.aero.gaf import quadratic_form_jacobian


class ModalAeroComp(om.ExplicitComponent):
    """Per flight point p, from the constant work matrices W_p (n_s, n_s) and force columns F_p (n_s, 6)
    (:class:`~aerotailor.aeroelastic.tailoring.TailoringData`): q_ee = Φᵀ W_p Φ, [q_er, lift_e, moment_e,
    bending_e] = Φᵀ F_p (columns α, q̂, δ, shape; lift; moment about the origin; right-wing root bending),
    with Φ the first ``n_spline`` rows of ``mode_shapes`` (the rest are for other outputs). Units as
    TrimComp's (modes per 1 kg generalised mass)."""

    def initialize(self) -> None:
        self.options.declare("work", types=np.ndarray, desc="W (n_points, n_s, n_s)")
        self.options.declare("forces", types=np.ndarray, desc="F (n_points, n_s, 7)")
        self.options.declare("n_rows", types=int, desc="rows of mode_shapes (>= n_s)")
        self.options.declare("n_modes", types=int)

    def setup(self) -> None:
        n, n_s, _ = self.options["work"].shape
        e = self.options["n_modes"]
        self.add_input("mode_shapes", shape=(self.options["n_rows"], e), units="m")
        self.add_output("q_ee", shape=(n, e, e), units="m")
        self.add_output("q_er", shape=(n, e, 4), units="m**2")
        self.add_output("lift_e", shape=(n, e), units="m")
        self.add_output("moment_e", shape=(n, e), units="m**2")
        self.add_output("bending_e", shape=(n, e), units="m**2")

    def setup_partials(self) -> None:
        n, n_s, _ = self.options["work"].shape
        e = self.options["n_modes"]
        columns = (np.arange(n_s)[:, None] * e + np.arange(e)[None, :]).ravel()  # the spline rows of Φ
        for name, per_mode in (("q_ee", e), ("q_er", 4), ("lift_e", 1), ("moment_e", 1), ("bending_e", 1)):
            size = n * e * per_mode
            rows = np.repeat(np.arange(size), len(columns))
            cols = np.tile(columns, size)
            self.declare_partials(name, "mode_shapes", rows=rows, cols=cols)

    def compute(self, inputs, outputs) -> None:
        n_s = self.options["work"].shape[1]
        phi = inputs["mode_shapes"][:n_s]
        outputs["q_ee"] = np.einsum("si,pst,tj->pij", phi, self.options["work"], phi)
        columns = np.einsum("si,psc->pic", phi, self.options["forces"])
        outputs["q_er"] = columns[:, :, :4]
        for c, name in ((4, "lift_e"), (5, "moment_e"), (6, "bending_e")):
            outputs[name] = columns[:, :, c]

    def compute_partials(self, inputs, partials) -> None:
        work, forces = self.options["work"], self.options["forces"]
        n, n_s, _ = work.shape
        e = self.options["n_modes"]
        phi = inputs["mode_shapes"][:n_s]
        partials["q_ee", "mode_shapes"] = quadratic_form_jacobian(work, phi).ravel()
        # d(Φᵀ F)[p, i, c] / dΦ[s, m] = δ_im F_p[s, c]
        for name, cols in (("q_er", slice(0, 4)), ("lift_e", slice(4, 5)), ("moment_e", slice(5, 6)),
                           ("bending_e", slice(6, 7))):
            f = forces[:, :, cols]  # (n, n_s, k)
            k = f.shape[2]
            block = np.zeros((n, e, k, n_s, e))
            for m in range(e):
                block[:, m, :, :, m] = np.swapaxes(f, 1, 2)
            partials[name, "mode_shapes"] = block.ravel()
