"""DirectTrimComp: laminate stiffness and mass per area of each design zone, aircraft mass and CG, and each
flight point's speed, density and load factor → the elastic trim of every flight point on the whole
structure (no modal truncation), with exact derivatives."""

from __future__ import annotations

import numpy as np
import openmdao.api as om

from aerotailor.aeroelastic.direct_trim import DirectTrim
from aerotailor.aeroelastic.flight import FlightCondition
from aerotailor.errors import InputError
from aerotailor.structure.design_modes import ZonedModes, parameter_entries

DESIGN_INPUTS = (("A", "A", "N/m"), ("B", "B", "N"), ("D", "D", "N*m"), ("transverse_shear", "H", "N/m"),
                 ("mass_per_area", "mass", "kg/m**2"))
FLIGHT_INPUTS = (("speed", "m/s"), ("density", "kg/m**3"), ("nz", None))


class DirectTrimComp(om.ExplicitComponent):
    """Wraps :class:`~aerotailor.aeroelastic.direct_trim.DirectTrim`. Inputs per zone as LaminateComp gives
    them, ``mass`` (kg), ``x_cg`` (m) and per flight point ``speed`` (m/s), ``density`` (kg/m**3) and ``nz``
    (the aerodynamic terms stay those of the built flight points' Mach numbers); outputs ``alpha``,
    ``elevator`` (rad) and ``displacements`` (n_points, n_o) of the output DOFs (m, the spline DOFs first),
    and per entry (name, n_rows, units) of ``extra`` an output (n_points, n_rows) of the trim's extra rows
    (:class:`~aerotailor.aeroelastic.direct_trim.DirectTrim`'s ``extra_rows``, in their order: strains,
    curvatures). Derivatives matrix-free on the trim's Jacobian by the zone parameters (every output depends on
    every zone; block-diagonal in the flight inputs), computed once per solution: a forward product takes the zones
    its seed moves (one for a ply variable: 22 columns of the 22 per zone), a reverse product every zone."""

    def initialize(self) -> None:
        self.options.declare("direct", types=DirectTrim)
        self.options.declare("extra", types=list, default=[],
                             desc="(name, rows, units) of the outputs of the extra rows, in their order")

    def setup(self) -> None:
        direct: DirectTrim = self.options["direct"]
        nz, n, n_o = direct.zoned.n_zones, len(direct.terms.flights), direct.output_rows.shape[0]
        for name, _, units in DESIGN_INPUTS:
            shape = {"A": (nz, 3, 3), "B": (nz, 3, 3), "D": (nz, 3, 3), "transverse_shear": (nz, 2, 2),
                     "mass_per_area": (nz,)}[name]
            self.add_input(name, shape=shape, units=units)
        self.add_input("mass", units="kg")
        self.add_input("x_cg", units="m")
        flights = direct.terms.flights
        defaults = {"speed": [f.speed for f in flights], "density": [f.density for f in flights],
                    "nz": [f.n_z for f in flights]}
        for name, units in FLIGHT_INPUTS:
            self.add_input(name, val=np.array(defaults[name]), units=units)
        self.add_output("alpha", shape=n, units="rad")
        self.add_output("elevator", shape=n, units="rad", desc="trailing edge down positive")
        self.add_output("displacements", shape=(n, direct.n_deformation), units="m")
        self._blocks = [("alpha", 0, 1), ("elevator", 1, 2), ("displacements", 2, 2 + direct.n_deformation)]
        start = 2 + direct.n_deformation
        for name, rows, units in self.options["extra"]:
            self.add_output(name, shape=(n, rows), units=units)
            self._blocks.append((name, start, start + rows))
            start += rows
        if start != 2 + n_o:
            raise ValueError(f"DirectTrimComp: extra outputs of {start - 2 - direct.n_deformation} rows for the "
                             f"trim's {n_o - direct.n_deformation} extra rows")
        self._cache: tuple | None = None
        self._jacobian_cache: tuple | None = None  # (solution, its derivatives)

    def _flights(self, inputs) -> list[FlightCondition]:
        built = self.options["direct"].terms.flights
        return [FlightCondition(float(u), float(n_z), float(rho), f.speed_of_sound, f.mass_case)
                for u, rho, n_z, f in zip(inputs["speed"], inputs["density"], inputs["nz"], built, strict=True)]

    def _solve(self, inputs):
        key = b"".join(np.ascontiguousarray(inputs[name]).tobytes() for name in
                       ("A", "B", "D", "transverse_shear", "mass_per_area", "mass", "x_cg", "speed", "density", "nz"))
        if self._cache is None or self._cache[0] != key:
            direct: DirectTrim = self.options["direct"]
            self._cache = (key, direct.solve(inputs["A"], inputs["B"], inputs["D"], inputs["transverse_shear"],
                                             inputs["mass_per_area"], float(inputs["mass"][0]),
                                             float(inputs["x_cg"][0]), flights=self._flights(inputs)))
        return self._cache[1]

    def compute(self, inputs, outputs) -> None:
        try:
            solution = self._solve(inputs)
        except InputError as exc:  # a singular trim (divergence), a singular structure: a failed case
            raise om.AnalysisError(f"{self.pathname}: {exc}") from None
        outputs["alpha"], outputs["elevator"] = solution.alpha, solution.elevator
        for name, start, stop in self._blocks[2:]:
            outputs[name] = solution.displacements[:, start - 2:stop - 2]

    def _derivatives(self, inputs) -> dict[str, np.ndarray]:
        """The trim's derivatives at these inputs, once per solution: ``design`` as (zones, n_points (2 + n_o),
        22) (each zone's block contiguous), the rest (n_points, 2 + n_o)."""
        solution = self._solve(inputs)
        if self._jacobian_cache is None or self._jacobian_cache[0] is not solution:
            direct: DirectTrim = self.options["direct"]
            derivatives = direct.derivatives(solution, float(inputs["mass"][0]), float(inputs["x_cg"][0]))
            design = derivatives["design"]
            derivatives["design"] = design.reshape(design.shape[0], -1, design.shape[-1])  # a view
            self._jacobian_cache = (solution, derivatives)
        return self._jacobian_cache[1]

    def compute_jacvec_product(self, inputs, d_inputs, d_outputs, mode) -> None:
        derivatives = self._derivatives(inputs)
        design = derivatives["design"]
        n_zones, n_rows, n_parameters = design.shape
        n = len(self.options["direct"].terms.flights)
        if mode == "fwd":
            change = np.zeros(n_rows)
            parameters = np.zeros((n_zones, n_parameters))
            blocks = {key: d_inputs[name] if name in d_inputs else np.zeros(inputs[name].shape)
                      for name, key, _ in DESIGN_INPUTS}
            parameters[:, :-1] = ZonedModes.parameters(blocks["A"], blocks["B"], blocks["D"], blocks["H"])
            parameters[:, -1] = blocks["mass"]
            for z in np.flatnonzero(np.any(parameters != 0.0, axis=1)):  # a design variable moves one zone
                change += design[z] @ parameters[z]
            change = change.reshape(n, -1)
            for name in ("mass", "x_cg"):
                if name in d_inputs:
                    change += derivatives[name] * d_inputs[name][0]
            for name, _ in FLIGHT_INPUTS:
                if name in d_inputs:
                    change += derivatives[name] * d_inputs[name][:, None]
            for out, start, stop in self._blocks:
                if out in d_outputs:
                    d_outputs[out] += change[:, start:stop].reshape(d_outputs[out].shape)
            return
        seed = np.zeros((n, n_rows // n))
        for out, start, stop in self._blocks:
            if out in d_outputs:
                seed[:, start:stop] = d_outputs[out].reshape(n, -1)
        if any(name in d_inputs for name, _, _ in DESIGN_INPUTS):
            entries = parameter_entries(np.einsum("r,zrk->zk", seed.ravel(), design))
            for name, key, _ in DESIGN_INPUTS:
                if name in d_inputs:
                    d_inputs[name] += entries[key]
        for name in ("mass", "x_cg"):
            if name in d_inputs:
                d_inputs[name] += np.sum(seed * derivatives[name])
        for name, _ in FLIGHT_INPUTS:
            if name in d_inputs:
                d_inputs[name] += np.sum(seed * derivatives[name], axis=1)
