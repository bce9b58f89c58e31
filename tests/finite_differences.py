"""Central differences of an OpenMDAO problem's outputs by one entry of one input, with an estimate of their
own error, as the total-derivative tests compare against."""

from __future__ import annotations

import numpy as np


def reference_derivative(problem, name: str, i: int, outputs, steps) -> tuple[dict, dict]:
    """{output: reference}, {output: its error estimate} of d output / d ``name``[i]. Two steps (h, 2h): the
    difference at h, estimate |D(h) − D(2h)|; three steps (h/2, h, 2h): the Richardson extrapolation
    R(h) = (4 D(h) − D(2h))/3, estimate |R(h) − R(h/2)|. ``name`` is left at its value and the model rerun."""
    base = problem.get_val(name).copy()
    differences = []
    for step in steps:
        values = []
        for sign in (1.0, -1.0):
            trial = base.copy()
            trial.flat[i] += sign * step
            problem.set_val(name, trial)
            problem.run_model()
            values.append({o: np.array(problem.get_val(o), copy=True) for o in outputs})
        differences.append({o: (values[0][o] - values[1][o]) / (2 * step) for o in outputs})
    problem.set_val(name, base)
    if len(steps) == 3:
        fine, middle, coarse = differences
        reference = {o: (4.0 * middle[o] - coarse[o]) / 3.0 for o in outputs}
        estimate = {o: np.abs(reference[o] - (4.0 * fine[o] - middle[o]) / 3.0) for o in outputs}
    else:
        reference = differences[0]
        estimate = {o: np.abs(differences[0][o] - differences[1][o]) for o in outputs}
    return reference, estimate


def assert_ply_totals(problem, output: str, wrt: dict) -> None:
    """d ``output`` (a scalar) / d each ``wrt`` {ply input: its entries} in the problem's own mode against
    :func:`reference_derivative` (thicknesses: relative steps 1e-3, 2e-3; angles: 0.5°, 1°, 2°, Richardson), to
    1e-5 of the block's largest entry plus twice the differences' estimate; the model rerun at its design after."""
    analytic = problem.compute_totals(of=[output], wrt=list(wrt))
    for name, entries in wrt.items():
        base = problem.get_val(name)
        scale = np.abs(analytic[output, name]).max()
        assert scale > 0, name
        for i in entries:
            steps = (0.5, 1.0, 2.0) if "angle" in name else tuple(h * abs(base.flat[i]) for h in (1e-3, 2e-3))
            reference, estimate = reference_derivative(problem, name, i, [output], steps)
            error = abs(analytic[output, name][0, i] - reference[output][0])
            assert error <= 1e-5 * scale + 2 * estimate[output][0] + 1e-14, (name, i, error / scale)
    problem.run_model()
