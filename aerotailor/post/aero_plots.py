"""Pictures of lattice results: Δc_p of every box, top view (the fin, seen edge-on, is left out)."""

from __future__ import annotations

import numpy as np
from matplotlib.collections import PolyCollection
from matplotlib.figure import Figure

from aerotailor.aero.lattice import Lattice


def pressure_figure(lattice: Lattice, delta_cp: np.ndarray, title: str, label: str) -> Figure:
    figure = Figure(figsize=(13, 5.5), layout="constrained")
    ax = figure.add_subplot()
    seen = np.abs(lattice.normal[:, 2]) > 0.3
    polygons = lattice.corners[seen][:, :, [1, 0]]
    collection = PolyCollection(polygons, array=delta_cp[seen], cmap="viridis", edgecolors="0.3", linewidths=0.2)
    ax.add_collection(collection)
    ax.autoscale()
    ax.set_aspect("equal")
    ax.invert_yaxis()
    ax.set_xlabel("y (m)")
    ax.set_ylabel("x (m)")
    ax.set_title(title)
    figure.colorbar(collection, ax=ax, label=label, shrink=0.8)
    return figure
