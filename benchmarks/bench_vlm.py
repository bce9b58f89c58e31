"""Benchmark: steady AIC matrices A_jj of the same lattices, aerotailor beside PanelAero (VLM.calc_Ajj).

Run: python benchmarks/bench_vlm.py [--boxes 640 2500 5000]; prints one JSON line per size.
"""

from __future__ import annotations

import argparse
import copy
import json
import timeit

import numpy as np

from aerotailor.aero.lattice import divisions, lattice_of, surface_boxes
from aerotailor.aero.vlm import aic


def wing(n_boxes: int):
    n_chord = 8
    n_span = max(1, n_boxes // (2 * n_chord))
    right = surface_boxes([0, 0, 0], 0.82, [0.2, 9.0, 0.6], 0.25, divisions(n_span, "cosine"), divisions(n_chord))
    left = surface_boxes([0.2, -9.0, 0.6], 0.25, [0, 0, 0], 0.82, divisions(n_span, "cosine"), divisions(n_chord))
    return lattice_of([("left", left), ("right", right)])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--boxes", type=int, nargs="+", default=[640, 2500, 5000])
    args = parser.parse_args()
    from panelaero import VLM

    for n in args.boxes:
        lattice = wing(n)
        grid = {"offset_j": lattice.collocation, "offset_P1": lattice.p1, "offset_P3": lattice.p3,
                "N": lattice.normal, "A": lattice.area, "l": lattice.chord, "n": lattice.n}
        ours = min(timeit.repeat(lambda lattice=lattice: aic(lattice, 0.5), number=1, repeat=3))
        with np.errstate(all="ignore"):
            theirs = min(timeit.repeat(lambda grid=grid: VLM.calc_Ajj(copy.deepcopy(grid), 0.5), number=1,
                                       repeat=3))
            reference, _ = VLM.calc_Ajj(copy.deepcopy(grid), 0.5)
        error = float(np.abs(aic(lattice, 0.5) - reference).max() / np.abs(reference).max())
        print(json.dumps({"boxes": lattice.n, "aerotailor_s": ours, "panelaero_s": theirs,
                          "ratio": theirs / ours, "max_rel_difference": error}), flush=True)


if __name__ == "__main__":
    main()
