"""Minimise the G18 wing-skin laminate mass over the ply thicknesses and angles of three spanwise zones,
with the tip deflection of each pull-up (n_z = 4 at 280 km/h, n_z = 5.3 at V_A) held to the baseline's (or
--tip-limit-mm) and the twist at 86 % span and the elevator within bounds at every flight point; SLSQP on
analytic totals."""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import openmdao.api as om
from tailoring_setup import MANOEUVRES, POINTS, build_problem

from aerotailor.post.files import save_figure, write_json


def _state(problem, tip_limit: np.ndarray, twist_limit: float, elevator_limit: float) -> dict:
    tip = problem.get_val("g.deformation.tip_deflection", units="mm")
    twist = problem.get_val("g.deformation.twist86", units="deg")
    elevator = problem.get_val("g.trim.elevator", units="deg")
    constraints = {"tip_deflection_manoeuvre_mm": tip[MANOEUVRES].tolist(), "twist86_deg": twist.tolist(),
                   "elevator_deg": elevator.tolist()}
    # met to engineering tolerances: 0.01 mm, 0.001° (SLSQP ends within about 1e-4 of a bound)
    feasible = bool(np.all(tip[MANOEUVRES] <= tip_limit + 0.01) and np.all(np.abs(twist) <= twist_limit + 1e-3)
                    and np.all(np.abs(elevator) <= elevator_limit + 1e-3))
    return {"objective": float(problem.get_val("g.mass.structural_mass", units="kg")[0]),
            "objective_name": "wing-skin laminate mass (kg)", "constraints": constraints, "feasible": feasible,
            "tip_deflection_mm": tip.tolist(), "alpha_deg": problem.get_val("g.trim.alpha", units="deg").tolist(),
            "twist_deg": problem.get_val("g.deformation.twist", units="deg").tolist()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, required=True, help="output folder")
    parser.add_argument("--tip-limit-mm", type=float,
                        help="tip deflection limit of every pull-up (default: each one's baseline)")
    parser.add_argument("--twist-limit-deg", type=float, default=1.5, help="|twist at 86 %% span| limit (deg)")
    parser.add_argument("--elevator-limit-deg", type=float, default=15.0,
                        help="|elevator| limit (deg; the baseline needs -13.2 in the V_A pull-up)")
    parser.add_argument("--maxiter", type=int, default=60)
    parser.add_argument("--zones", type=int, nargs="+", help="design zones varied (default: all; 0 = root)")
    parser.add_argument("--variables", choices=("both", "thickness", "angle"), default="both",
                        help="which ply variables the optimiser varies")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    driver = om.ScipyOptimizeDriver(optimizer="SLSQP", maxiter=args.maxiter, tol=1e-6, disp=True)
    problem, data = build_problem(args.out, driver=driver)
    model = problem.model
    zones = range(len(data.thickness)) if args.zones is None else args.zones
    for z in zones:
        if not 0 <= z < len(data.thickness):
            parser.error(f"--zones {z}: the design zones are 0..{len(data.thickness) - 1} ({data.zone_names})")
        if args.variables != "angle":
            model.add_design_var(f"g.zone{z}.ply_thickness", lower=0.05e-3, upper=1.0e-3,
                                 ref=np.mean(data.thickness[z]), units="m")
        if args.variables != "thickness":
            model.add_design_var(f"g.zone{z}.ply_angle", lower=-90.0, upper=90.0, ref=45.0, units="deg")
    model.add_objective("g.mass.structural_mass", ref=10.0, units="kg")
    problem.driver.add_recorder(om.SqliteRecorder(str(args.out / "tailor_wing.sql")))
    problem.driver.recording_options["includes"] = ["g.mass.structural_mass"]
    problem.setup()
    problem.run_model()
    baseline_tip = problem.get_val("g.deformation.tip_deflection", units="mm")[MANOEUVRES]
    tip_limit = baseline_tip if args.tip_limit_mm is None else np.full(len(MANOEUVRES), args.tip_limit_mm)
    model.add_constraint("g.deformation.tip_deflection", indices=MANOEUVRES, upper=tip_limit, ref=1000.0,
                         units="mm")
    model.add_constraint("g.deformation.twist86", lower=-args.twist_limit_deg, upper=args.twist_limit_deg,
                         units="deg")
    model.add_constraint("g.trim.elevator", lower=-args.elevator_limit_deg, upper=args.elevator_limit_deg,
                         units="deg")
    problem.setup()
    problem.run_model()
    initial = _state(problem, tip_limit, args.twist_limit_deg, args.elevator_limit_deg)
    problem.run_driver()
    problem.run_model()
    outcome = problem.driver.result
    scipy_result = problem.driver._scipy_optimize_result or {}  # SciPy's OptimizeResult (a dict)
    optimizer = {"success": bool(outcome.success), "message": str(scipy_result.get("message", outcome.exit_status)),
                 "iterations": int(scipy_result.get("nit", outcome.iter_count)), "model_evaluations":
                 int(outcome.model_evals), "derivative_evaluations": int(outcome.deriv_evals),
                 "runtime_s": round(float(outcome.runtime), 1)}
    final = _state(problem, tip_limit, args.twist_limit_deg, args.elevator_limit_deg)
    design = {f"zone{z}": {"thickness_mm": (problem.get_val(f"g.zone{z}.ply_thickness", units="mm")[0]).tolist(),
                           "angle_deg": problem.get_val(f"g.zone{z}.ply_angle", units="deg")[0].tolist()}
              for z in range(len(data.thickness))}
    history = [case.get_objectives()["g.mass.structural_mass"][0]
               for case in (om.CaseReader(str(args.out / "tailor_wing.sql")).get_cases("driver"))]
    _figures(args.out, history, initial, final, data.twist_y)
    result = {"initial": initial, "final": final, "optimizer": optimizer, "design": design,
              "zones": list(data.zone_names), "design_zones": list(zones), "variables": args.variables,
              "limits": {"tip_deflection_manoeuvre_mm": tip_limit.tolist(), "twist86_deg": args.twist_limit_deg,
                         "elevator_deg": args.elevator_limit_deg},
              "manoeuvre_points": MANOEUVRES, "twist_stations_y_m": data.twist_y.tolist(),
              "flight_points": [{"speed_kmh": p.speed_kmh, "nz": p.n_z} for p in POINTS],
              "files": {"recorder": "tailor_wing.sql", "convergence_png": "convergence.png",
                        "deformation_png": "before_after.png"}}
    write_json(args.out / "results.json", result)
    print(f"structural mass {initial['objective']:.3f} kg -> {final['objective']:.3f} kg, feasible "
          f"{final['feasible']} ({optimizer['message']}); wrote {args.out / 'results.json'}")


def _figures(out: Path, history: list, initial: dict, final: dict, twist_y: np.ndarray) -> None:
    from matplotlib.figure import Figure

    figure = Figure(figsize=(6, 4), layout="constrained")
    ax = figure.subplots()
    ax.plot(np.arange(len(history)), history, marker="o", ms=3)
    ax.set_xlabel("driver iteration")
    ax.set_ylabel("wing-skin laminate mass (kg)")
    ax.grid(alpha=0.3)
    save_figure(out / "convergence.png", figure)
    figure = Figure(figsize=(12, 4.5), layout="constrained")
    axes = figure.subplots(1, 2)
    labels = [f"{p.speed_kmh:g} km/h\nn_z {p.n_z:g}" for p in POINTS]
    x = np.arange(len(POINTS))
    axes[0].bar(x - 0.2, initial["tip_deflection_mm"], 0.4, label="baseline")
    axes[0].bar(x + 0.2, final["tip_deflection_mm"], 0.4, label="tailored")
    axes[0].set_xticks(x, labels)
    axes[0].set_title("tip deflection (mm)")
    axes[0].grid(alpha=0.3, axis="y")
    axes[0].legend()
    for k, label in enumerate(labels):
        name, colour = label.replace("\n", ", "), f"C{k}"
        for state, style, word in ((initial, "--", "baseline"), (final, "-", "tailored")):
            axes[1].plot(twist_y, state["twist_deg"][k], ls=style, marker="o", ms=3, color=colour,
                         label=f"{name} {word}")
    axes[1].set_xlabel("span station y (m)")
    axes[1].set_title("wing twist relative to the root, leading edge up (deg)")
    axes[1].grid(alpha=0.3)
    axes[1].legend(fontsize=7)
    save_figure(out / "before_after.png", figure)


if __name__ == "__main__":
    main()
