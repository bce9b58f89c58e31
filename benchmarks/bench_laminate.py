"""Benchmark: ABD + transverse shear + exact derivatives for 10 000 zones x 16 plies.

Reference tool: pyNastran 1.4.1 ``PCOMP.get_ABD_matrices`` (ABD only, one PCOMP at a time), timed on a
subset of the same laminates and reported per zone. Run: python benchmarks/bench_laminate.py
"""

from __future__ import annotations

import argparse
import json
import timeit

import numpy as np
from pyNastran.bdf.bdf import BDF

from aerotailor.materials import Ply, Stacking


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--zones", type=int, default=10_000)
    parser.add_argument("--plies", type=int, default=16)
    parser.add_argument("--reference-zones", type=int, default=500, help="PCOMPs timed with pyNastran")
    args = parser.parse_args()

    ply = Ply(E1=135e9, E2=9e9, nu12=0.3, G12=5e9, G13=5e9, G23=3.2e9, rho=1550.0)
    stacking = Stacking([ply] * args.plies)
    rng = np.random.default_rng(0)
    t = rng.uniform(0.1e-3, 0.3e-3, (args.zones, args.plies))
    angles = rng.choice([0.0, 45.0, -45.0, 90.0], (args.zones, args.plies))

    ours_props = min(timeit.repeat(lambda: stacking.properties(t, angles), number=1, repeat=5))
    def both():
        return stacking.properties(t, angles), stacking.derivatives(t, angles)

    ours_all = min(timeit.repeat(both, number=1, repeat=5))

    model = BDF(debug=None)
    model.add_mat8(1, ply.E1, ply.E2, ply.nu12, ply.G12, ply.G13, ply.G23, rho=ply.rho)
    n_ref = min(args.reference_zones, args.zones)
    for zone in range(n_ref):
        model.add_pcomp(zone + 1, [1] * args.plies, list(t[zone]), thetas=list(angles[zone]))
    model.cross_reference()
    pcomps = [model.properties[zone + 1] for zone in range(n_ref)]
    per_pcomp = min(timeit.repeat(lambda: [p.get_ABD_matrices() for p in pcomps], number=1, repeat=3)) / n_ref
    reference = per_pcomp * args.zones

    abd = stacking.properties(t[:n_ref], angles[:n_ref])
    ref_abd = np.array([p.get_ABD_matrices() for p in pcomps])
    difference = np.abs(abd.D - ref_abd[:, 3:, 3:]).max() / np.abs(ref_abd[:, 3:, 3:]).max()

    report = {
        "zones": args.zones,
        "plies": args.plies,
        "aerotailor_abd_s": ours_props,
        "aerotailor_abd_and_derivatives_s": ours_all,
        "pynastran_abd_s_scaled": reference,
        "speedup_abd_vs_pynastran": reference / ours_props,
        "speedup_abd_and_derivatives_vs_pynastran_abd": reference / ours_all,
        "max_relative_difference_D": difference,
    }
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
