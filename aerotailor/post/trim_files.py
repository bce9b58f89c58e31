"""The trim command's figures and VTK, written in the figures' process (:class:`~aerotailor.post.beside.Prepared`):
this module imports neither matplotlib nor meshio, so that the command names its writer without them."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

from aerotailor.post.beside import beside


def write_trim_figures(out: Path, nz: float, rows: list[dict], title: str, mesh: dict, shapes: dict,
                       scale: float) -> None:
    """trim.png and deformation.png (with ``shapes``) in a forked copy of this process, deformed.png and the VTK
    (``mesh``: points, quads, trias, beams) here: matplotlib draws in Python on one thread, two figures in two
    processes take the time of the longer one."""
    from aerotailor.post.files import save_figure
    from aerotailor.post.trim_plots import deformation_figure, deformed_figure, trim_figure
    from aerotailor.post.vtk import write_vtk

    sweep = {nz: SimpleNamespace(rows=rows)}

    def graphs() -> None:
        save_figure(out / "trim.png", trim_figure(sweep, title))
        if shapes:
            save_figure(out / "deformation.png", deformation_figure(sweep, title))

    if not shapes:  # (the rigid trim alone: its one graph)
        graphs()
        return
    graphs_written = beside(graphs)
    try:
        save_figure(out / "deformed.png", deformed_figure(mesh["points"], mesh["quads"], shapes, scale,
                                                          f"G18 elastic trim, n_z = {nz:g}"))
        write_vtk(out / "deformed.vtk", mesh["points"], mesh["quads"], mesh["trias"], mesh["beams"],
                  {f"deformation_{k.replace(' ', '_').replace('/', '')}_m": v for k, v in shapes.items()})
    finally:
        graphs_written()
