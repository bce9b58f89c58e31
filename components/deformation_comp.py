"""DeformationComp: modal coordinates and mode shapes → deformation outputs at each flight point."""

from __future__ import annotations

import numpy as np
import openmdao.api as om

SCALARS = (("tip_deflection", "m"), ("twist86", "rad"), ("tailboom", "rad"))  # the first rows of C


class DeformationComp(om.ExplicitComponent):
    """y_p = C Φ_o η_p for each flight point: Φ_o the rows of ``mode_shapes`` from ``first_row`` on (the
    displacements of the output grids), C (3 + n_twist, n_o) the option ``matrix``: tip deflection in m,
    twist at 86 % span and tail-boom angle in rad, then the twist (rad) at each of the n_twist span stations,
    per unit displacement. Outputs ``tip_deflection``, ``twist86``, ``tailboom`` (n_points) and ``twist``
    (n_points, n_twist)."""

    def initialize(self) -> None:
        self.options.declare("matrix", types=np.ndarray, desc="C (3 + n_twist, n_o)")
        self.options.declare("first_row", types=int)
        self.options.declare("n_points", types=int)
        self.options.declare("n_modes", types=int)

    def setup(self) -> None:
        c = self.options["matrix"]
        n, e = self.options["n_points"], self.options["n_modes"]
        self.add_input("mode_shapes", shape=(self.options["first_row"] + c.shape[1], e), units="m")
        self.add_input("eta", shape=(n, e), units="m")
        for name, units in SCALARS:
            self.add_output(name, shape=n, units=units)
        self.add_output("twist", shape=(n, c.shape[0] - len(SCALARS)), units="rad")

    def _row_blocks(self) -> list[tuple[str, slice]]:
        """Each output and its rows of C."""
        return [(name, slice(k, k + 1)) for k, (name, _) in enumerate(SCALARS)] + \
            [("twist", slice(len(SCALARS), self.options["matrix"].shape[0]))]

    def setup_partials(self) -> None:
        c = self.options["matrix"]
        n, e, first = self.options["n_points"], self.options["n_modes"], self.options["first_row"]
        cols_phi = ((first + np.arange(c.shape[1]))[:, None] * e + np.arange(e)[None, :]).ravel()
        for name, rows in self._row_blocks():
            k = rows.stop - rows.start  # outputs per point; output (p, j) is row p k + j
            out = np.arange(n * k)
            self.declare_partials(name, "mode_shapes", rows=np.repeat(out, len(cols_phi)),
                                  cols=np.tile(cols_phi, n * k))
            self.declare_partials(name, "eta", rows=np.repeat(out, e),
                                  cols=(np.repeat(np.arange(n), k)[:, None] * e + np.arange(e)).ravel())

    def compute(self, inputs, outputs) -> None:
        first = self.options["first_row"]
        y = inputs["eta"] @ (self.options["matrix"] @ inputs["mode_shapes"][first:]).T  # (n, 3 + n_twist)
        for name, rows in self._row_blocks():
            outputs[name] = y[:, rows].reshape(outputs[name].shape)

    def compute_partials(self, inputs, partials) -> None:
        c, first = self.options["matrix"], self.options["first_row"]
        phi_o = inputs["mode_shapes"][first:]
        eta = inputs["eta"]
        for name, rows in self._row_blocks():
            # d y_pj / d Φ_o[o, m] = C[j, o] η_p[m];  d y_pj / d η_p[m] = (C Φ_o)[j, m]
            partials[name, "mode_shapes"] = (c[rows][None, :, :, None] * eta[:, None, None, :]).ravel()
            partials[name, "eta"] = np.tile((c[rows] @ phi_o).ravel(), len(eta))
