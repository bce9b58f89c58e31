"""Legacy-format VTK unstructured grids (ParaView reads them): shells, beams and vector fields per point."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

from aerotailor.post.files import write_text

VTK_LINE, VTK_TRIANGLE, VTK_QUAD = 3, 5, 9


def _block(values: np.ndarray, fmt: str) -> str:
    return "\n".join(" ".join(fmt % v for v in row) for row in np.atleast_2d(values)) + "\n"


def write_vtk(path: str | Path, xyz: np.ndarray, quads: np.ndarray, trias: np.ndarray, lines: np.ndarray,
              point_vectors: Mapping[str, np.ndarray], title: str = "aerotailor",
              cell_scalars: Mapping[str, np.ndarray] | None = None) -> Path:
    """Points (n, 3), cells by point index (quads, then triangles, then lines), named (n, 3) vector
    fields (e.g. mode shapes) and integer cell fields (e.g. the laminate zone)."""
    cells = [(quads, VTK_QUAD), (trias, VTK_TRIANGLE), (lines, VTK_LINE)]
    n_cells = sum(len(c) for c, _ in cells)
    size = sum(len(c) * (c.shape[1] + 1) for c, _ in cells if len(c))
    parts = [f"# vtk DataFile Version 3.0\n{title}\nASCII\nDATASET UNSTRUCTURED_GRID\n",
             f"POINTS {len(xyz)} double\n", _block(xyz, "%.9g"), f"CELLS {n_cells} {size}\n"]
    for conn, _ in cells:
        if len(conn):
            parts.append(_block(np.column_stack([np.full(len(conn), conn.shape[1]), conn]), "%d"))
    parts.append(f"CELL_TYPES {n_cells}\n")
    for conn, kind in cells:
        if len(conn):
            parts.append("\n".join([str(kind)] * len(conn)) + "\n")
    if cell_scalars:
        parts.append(f"CELL_DATA {n_cells}\n")
        for name, values in cell_scalars.items():
            parts.append(f"SCALARS {name} int 1\nLOOKUP_TABLE default\n")
            parts.append("\n".join(str(int(v)) for v in values) + "\n")
    if point_vectors:
        parts.append(f"POINT_DATA {len(xyz)}\n")
        for name, values in point_vectors.items():
            parts.append(f"VECTORS {name} double\n")
            parts.append(_block(values, "%.9g"))
    return write_text(path, "".join(parts))
