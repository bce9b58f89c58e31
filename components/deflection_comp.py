"""DeflectionComp: displacements of the output DOFs → deformation outputs at each flight point."""

from __future__ import annotations

import numpy as np
import openmdao.api as om
import scipy.sparse as sp

from aerotailor.components.deformation_comp import SCALARS


class DeflectionComp(om.ExplicitComponent):
    """y_p = C u_p[first_row:], linear: u_p the displacements of the output DOFs at flight point p (from
    DirectTrimComp), C (3 + n_twist, n_d) the option ``matrix`` of DeformationComp (tip deflection in m,
    twist at 86 % span and tail-boom angle in rad, then the twist at each span station). Outputs as
    DeformationComp's: ``tip_deflection``, ``twist86``, ``tailboom`` (n_points), ``twist`` (n_points, n_twist)."""

    def initialize(self) -> None:
        self.options.declare("matrix", types=np.ndarray, desc="C (3 + n_twist, n_d)")
        self.options.declare("first_row", types=int)
        self.options.declare("n_points", types=int)

    def setup(self) -> None:
        c, first, n = self.options["matrix"], self.options["first_row"], self.options["n_points"]
        n_o = first + c.shape[1]
        self.add_input("displacements", shape=(n, n_o), units="m")
        for name, units in SCALARS:
            self.add_output(name, shape=n, units=units)
        self.add_output("twist", shape=(n, c.shape[0] - len(SCALARS)), units="rad")
        # per point the block C on the columns first.. of its row of displacements
        padded = np.hstack([np.zeros((c.shape[0], first)), c])
        for k, (name, _) in enumerate(SCALARS):
            jac = sp.coo_matrix(sp.kron(sp.identity(n), padded[k:k + 1]))
            self.declare_partials(name, "displacements", rows=jac.row, cols=jac.col, val=jac.data)
        jac = sp.coo_matrix(sp.kron(sp.identity(n), padded[len(SCALARS):]))
        self.declare_partials("twist", "displacements", rows=jac.row, cols=jac.col, val=jac.data)

    def compute(self, inputs, outputs) -> None:
        first = self.options["first_row"]
        y = inputs["displacements"][:, first:] @ self.options["matrix"].T  # (n, 3 + n_twist)
        for k, (name, _) in enumerate(SCALARS):
            outputs[name] = y[:, k]
        outputs["twist"] = y[:, len(SCALARS):]
