"""Trim sweeps of the G18 glider over its flight conditions, elastic and rigid: the rows of trim.csv.

An elastic point at or beyond the divergence speed is an error naming it, not a trim: the wing's symmetric
divergence in mean axes with the trim variables held, the lowest q∞ with (E − q∞ T Q_ee) x = 0
(:mod:`~aerotailor.aeroelastic.divergence`), at its own Mach number (the match point, once per sweep and
density). Beyond it the trimmed equations may still be regular (α and δ take back the lift the divergent mode
adds, up to the trimmed divergence where S(q∞) is singular), but their solution is the equilibrium of a
structure that has lost its stiffness in that mode: it grows faster than the glider's attitude can follow.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cache

import numpy as np
from threadpoolctl import threadpool_limits
from tqdm import tqdm

from aerotailor.aeroelastic.direct_trim import FlightTerms
from aerotailor.aeroelastic.divergence import DivergenceSpeed, lowest_divergence_pressure, match_point
from aerotailor.aeroelastic.flight import FlightCondition
from aerotailor.aeroelastic.loads import root_bending
from aerotailor.aeroelastic.trim import LONGITUDINAL_FREE, ModalAero, TrimEquations, TrimError, trim
from aerotailor.errors import InputError
from aerotailor.glider.tailoring import TailoringData
from aerotailor.glider.trim_model import GliderTrimModel

DIVERGENCE_KIND = "the elastic glider's symmetric divergence in mean axes at fixed α and elevator"
COLUMNS = ("speed_kmh", "nz", "model", "alpha_deg", "elevator_deg", "tip_deflection_mm", "twist86_deg",
           "tailboom_deg", "root_bending_Nm", "condition")


@dataclass
class GliderDivergence:
    """The divergence speeds of the elastic glider at one density: ``held`` the mean-axis divergence with the
    trim variables held (the one a trim may not reach), ``trimmed`` that of the trimmed equations (α and δ free:
    where S(q∞) is singular and the determinant test of :func:`~aerotailor.aeroelastic.trim.solve_trim` fires)."""

    held: DivergenceSpeed | str  # or why it could not be found
    trimmed: DivergenceSpeed | str | None = None  # or why it could not be found; None: not asked for (it is for
    # information only)

    def error(self, flight: FlightCondition) -> str | None:
        """Why ``flight`` cannot be trimmed: at or beyond the divergence speed; None below it (or where the
        divergence speed could not be found: ``as_dict`` says why)."""
        if isinstance(self.held, str) or not self.held.reached(flight):
            return None
        return (f"trim at {flight.speed_kmh:.1f} km/h (n_z {flight.n_z}): beyond divergence ({self.held.label()}, "
                f"{DIVERGENCE_KIND})")

    def as_dict(self) -> dict:
        held = self.held.as_dict() if isinstance(self.held, DivergenceSpeed) else {"speed_kmh": None,
                                                                                   "error": self.held}
        out = held | {"kind": f"{DIVERGENCE_KIND} (the lowest q∞ with (E − q∞ T Q_ee) x = 0, the lattice at the "
                             "divergence speed's own Mach number)"}
        if self.trimmed is not None:
            out["trimmed"] = (self.trimmed.as_dict() if isinstance(self.trimmed, DivergenceSpeed)
                              else {"error": self.trimmed}) | {
                "kind": "the trimmed equations' (α and elevator free: S(q∞) singular)"}
        return out


def glider_divergence(equations_at, flights: list[FlightCondition], where: str, trimmed: bool = False) -> dict:
    """{(density, speed of sound): GliderDivergence} of the flights' air, each by its match point from the
    flights' highest Mach number; ``equations_at(mach)`` the trim equations of the lattice at that Mach. With
    ``trimmed`` also the trimmed equations' divergence (informative: a second match point, as costly)."""
    out = {}
    for air in sorted({(f.density, f.speed_of_sound) for f in flights}):
        start = max(f.mach for f in flights if (f.density, f.speed_of_sound) == air)
        found = []
        for free in (None, LONGITUDINAL_FREE) if trimmed else (None,):
            try:
                found.append(_match_point(equations_at, free, air, start, where))
            except InputError as exc:  # the sweep goes on; results.json says why there is no speed
                found.append(str(exc))
        out[air] = GliderDivergence(*found)
    return out


def _match_point(equations_at, free, air: tuple[float, float], mach: float, where: str) -> DivergenceSpeed:
    return match_point(lambda m: lowest_divergence_pressure(equations_at(m), free, where), air[0], air[1], mach)


@dataclass
class SweepResult:
    rows: list[dict] = field(default_factory=list)  # one per flight point and model; failures carry "error"
    eta: dict = field(default_factory=dict)  # (flight point index, model) -> elastic coordinates
    divergence: dict = field(default_factory=dict)  # (density, speed of sound) -> GliderDivergence

    def series(self, model: str, key: str) -> tuple[np.ndarray, np.ndarray]:
        ok = [r for r in self.rows if r["model"] == model and "error" not in r]
        return np.array([r["speed_kmh"] for r in ok]), np.array([r[key] for r in ok])


def _row(flight: FlightCondition, kind: str) -> dict:
    return {"speed_kmh": float(flight.speed_kmh), "nz": float(flight.n_z), "model": kind}


def sweep(model: GliderTrimModel, flights: list[FlightCondition], models: tuple[str, ...] = ("elastic", "rigid"),
          n_modes: int | None = None, progress: bool = True, divergence: bool = True,
          trimmed_divergence: bool = False) -> SweepResult:
    """The modal trim at each flight condition (the lattice at its Mach number); a point that cannot be
    trimmed (at or beyond the divergence speed of these modes, with ``divergence``, or a singular system) is
    recorded with its error and the sweep goes on."""
    result = SweepResult()
    n = n_modes or len(model.omega2)
    omega2 = model.omega2[:n]
    if divergence and "elastic" in models:
        result.divergence = glider_divergence(lambda mach: _truncate(model.aero(mach)[0], n).equations(omega2),
                                              flights, f"the G18 on {n} modes", trimmed_divergence)
    for p, flight in enumerate(tqdm(flights, desc="trim", unit="point", disable=not progress)):
        aero, bending_e, bending_r = model.aero(flight.mach)
        aero = _truncate(aero, n)
        for kind in models:
            row = _row(flight, kind)
            beyond = _beyond(result, flight) if kind == "elastic" else None
            if beyond:
                result.rows.append(row | {"error": beyond})
                continue
            try:
                point = trim(omega2, aero, model.mass, flight, model.chord, kind == "elastic")
            except TrimError as exc:
                result.rows.append(row | {"error": str(exc)})
                continue
            eta = point.eta
            outputs = [float(model.output_rows[name][:n] @ eta)
                       for name in ("tip_deflection_m", "twist86_rad", "tailboom_rad")]
            per_q = bending_e[:n] @ eta + bending_r @ np.array([point.alpha, flight.q_hat(model.chord),
                                                                point.elevator, 1.0])
            bending = root_bending(flight.dynamic_pressure, per_q, flight.n_z, model.wing_mass_moment)
            result.rows.append(row | _outputs(point.alpha, point.elevator, outputs, bending, point.condition))
            result.eta[(p, kind)] = eta
    return result


def direct_sweep(data: TailoringData, models: tuple[str, ...] = ("elastic", "rigid"),
                 trimmed_divergence: bool = False) -> tuple[SweepResult, object]:
    """The trim of every flight point of ``data`` (built without design zones: the glider as it is) on the
    whole structure (:mod:`~aerotailor.aeroelastic.direct_trim`), no modal truncation; rows as
    :func:`sweep`'s. Returns the rows and the solution (for the deformed shapes)."""
    result = SweepResult()
    empty = np.zeros((0, 3, 3))
    x_cg = float(data.moment0 / data.mass0)
    solution = None
    if "elastic" in models:
        solution = data.direct.solve(empty, empty, empty, np.zeros((0, 2, 2)), np.zeros(0), float(data.mass0), x_cg,
                                     tolerate=True)
        terms = data.direct.terms

        flight_mach = {f.mach: p for p, f in enumerate(data.flights)}

        @cache  # the held and the trimmed divergence start from the same Mach number
        def equations_at(mach: float) -> TrimEquations:
            if mach in flight_mach:  # the match point starts from the fastest flight's terms, already built
                return terms.equations(flight_mach[mach], solution.transfer, x_cg)
            influence, pressures, balances, lift_r, moment_r, _ = data.steady.at(mach)
            at_mach = FlightTerms(influence[None], pressures[None], balances[None], lift_r[None], moment_r[None],
                                  terms.normalwash, terms.loading, data.flights[:1], data.chord)
            return at_mach.equations(0, solution.transfer, x_cg)

        # matrices of a few hundred rows and ARPACK's products with them: one BLAS thread (on a shared machine a
        # second thread that waits for its core turns each call into a spin)
        with threadpool_limits(limits=1, user_api="blas"):
            result.divergence = glider_divergence(equations_at, data.flights, "the G18 on the whole structure",
                                                  trimmed_divergence)
    for p, flight in enumerate(data.flights):
        q_hat = flight.q_hat(data.chord)
        for kind in models:
            row = _row(flight, kind)
            if kind == "elastic":
                error = _beyond(result, flight) or solution.errors[p]
                if error is not None:
                    result.rows.append(row | {"error": error})
                    continue
                alpha, elevator = solution.alpha[p], solution.elevator[p]
                shape = solution.displacements[p]
                condition = solution.systems[p].condition
            else:
                aero = ModalAero(np.zeros((0, 0)), np.zeros((0, 4)), np.zeros(0), data.lift_r[p], np.zeros(0),
                                 data.moment_r[p] + x_cg * data.lift_r[p])
                try:
                    point = trim(np.zeros(0), aero, float(data.mass0), flight, data.chord, False)
                except TrimError as exc:
                    result.rows.append(row | {"error": str(exc)})
                    continue
                alpha, elevator, condition = point.alpha, point.elevator, point.condition
                shape = np.zeros(data.n_spline + data.output_matrix.shape[1])
            per_q = (data.rigid_forces[p, :, 6] @ shape[:data.n_spline]
                     + data.bending_r[p] @ np.array([alpha, q_hat, elevator, 1.0]))
            bending = root_bending(flight.dynamic_pressure, per_q, flight.n_z, data.wing_mass_moment0)
            result.rows.append(row | _outputs(alpha, elevator, data.output_matrix[:3] @ shape[data.n_spline:],
                                              bending, condition))
    return result, solution


def _beyond(result: SweepResult, flight: FlightCondition) -> str | None:
    """The error of an elastic point at or beyond the divergence speed of its air (None below it, or when the
    sweep has no divergence speeds)."""
    found = result.divergence.get((flight.density, flight.speed_of_sound))
    return found.error(flight) if found is not None else None


def _outputs(alpha: float, elevator: float, deformation, bending: float, condition: float) -> dict:
    """A trim row's values in the units of trim.csv: α and elevator (rad) in deg; ``deformation`` (tip
    deflection in m, twist at 86 % span and tail-boom angle in rad) in mm and deg; the root bending moment
    (N m) as it is."""
    tip, twist86, tailboom = deformation
    return {"alpha_deg": np.degrees(alpha), "elevator_deg": np.degrees(elevator), "tip_deflection_mm": 1000 * tip,
            "twist86_deg": np.degrees(twist86), "tailboom_deg": np.degrees(tailboom),
            "root_bending_Nm": float(bending), "condition": condition}


def _truncate(aero: ModalAero, n: int) -> ModalAero:
    return ModalAero(aero.q_ee[:n, :n], aero.q_er[:n], aero.lift_e[:n], aero.lift_r, aero.moment_e[:n],
                     aero.moment_r)


def mode_convergence(model: GliderTrimModel, flight: FlightCondition) -> list[dict]:
    """Elastic trim at one flight condition with the first 2, 4, … symmetric elastic modes: how the outputs
    settle."""
    counts = sorted({c for c in (2, 4, 6, 8, 10, 12, 16, 20, 25, 30, len(model.omega2)) if c <= len(model.omega2)})
    out = []
    for count in counts:
        row = sweep(model, [flight], ("elastic",), count, progress=False, divergence=False).rows[0]
        out.append({"n_modes": count} | {k: row.get(k) for k in ("alpha_deg", "elevator_deg", "tip_deflection_mm",
                                                                  "twist86_deg", "tailboom_deg", "error")
                                          if k in row})
    return out


def deformed_translations(model: GliderTrimModel, eta: np.ndarray) -> np.ndarray:
    """Basic translations (n_points, 3) of the elastic deformation Φ η."""
    from aerotailor.structure.modes import grid_translations

    return grid_translations(model.glider.model, (model.shapes[:, :len(eta)] @ eta)[:, None])[:, :, 0]


def deformed_shapes(result: SweepResult, structure, modal: GliderTrimModel | None = None,
                    data: TailoringData | None = None, solution=None) -> dict[str, np.ndarray]:
    """{"<speed> km/h": basic translations (n_points, 3)} of the elastic deformation at the lowest and the
    highest speed trimmed, from the modal trim (``modal``) or the whole-structure one (``data``, ``solution``)."""
    from aerotailor.structure.modes import grid_translations

    elastic = [r for r in result.rows if r["model"] == "elastic"]  # one per flight point, in their order
    solved = [p for p, r in enumerate(elastic) if "error" not in r]
    chosen = sorted({solved[0], solved[-1]}, key=lambda p: elastic[p]["speed_kmh"]) if solved else []
    out = {}
    for p in chosen:
        if modal is not None:
            shape = deformed_translations(modal, result.eta[(p, "elastic")])
        else:
            shape = grid_translations(structure, data.direct.displacement_field(solution, p)[:, None])[:, :, 0]
        out[f"{elastic[p]['speed_kmh']:g} km/h"] = shape
    return out


@dataclass
class GliderTrim:
    """A trim sweep of the glider and what it was solved on: the rows, the mass, CG and reference chord, the
    method's description and (for the deformed shapes) the modal model or the whole-structure data."""

    result: SweepResult
    mass: float
    cg: np.ndarray
    chord: float
    method: str
    modal: GliderTrimModel | None = None
    data: TailoringData | None = None
    solution: object = None

    def deformed_shapes(self, structure) -> dict[str, np.ndarray]:
        return deformed_shapes(self.result, structure, self.modal if self.data is None else None, self.data,
                               self.solution)


def trim_sweep(glider, flights: list[FlightCondition], models: tuple[str, ...] = ("elastic", "rigid"),
               method: str = "direct", n_modes: int = 20, modal: GliderTrimModel | None = None,
               progress: bool = True, trimmed_divergence: bool = False) -> GliderTrim:
    """The glider's trim at every flight condition: on the whole structure (``"direct"``, no modal
    truncation) or on its first ``n_modes`` symmetric elastic modes (``"modal"``; ``modal`` a model already
    built). ``glider``: built with its hinges locked (:func:`~aerotailor.glider.model.build_glider`). The
    divergence speed that bounds the trim (α and elevator held) comes with it; ``trimmed_divergence`` adds that of
    the trimmed equations (:func:`glider_divergence`)."""
    from aerotailor.glider.tailoring import build_tailoring_data
    from aerotailor.glider.trim_model import build_trim_model

    if method == "direct":
        data = build_tailoring_data(None, glider.density, glider.deck.parent, flights, zones=(), case=glider.case,
                                    progress=progress, glider=glider)
        result, solution = direct_sweep(data, models, trimmed_divergence)
        return GliderTrim(result, float(data.mass0), data.cg0, data.chord,
                          "on the whole structure (mean-axis flexibility, no modal truncation; Nastran SOL 144's "
                          "solution)", modal, data, solution)
    if method != "modal":
        raise InputError(f"trim method {method!r}: 'direct' or 'modal'")
    modal = modal or build_trim_model(None, glider.density, glider.deck.parent, glider.case, n_modes, glider=glider)
    return GliderTrim(sweep(modal, flights, models, progress=progress, trimmed_divergence=trimmed_divergence),
                      modal.mass, modal.cg, modal.chord,
                      f"on the first {len(modal.omega2)} symmetric elastic modes", modal)
