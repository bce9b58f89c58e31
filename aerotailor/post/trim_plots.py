"""Figures of a trim sweep, like the reference study's: α and elevator against airspeed (elastic and
rigid), the elastic deformation outputs against airspeed, and the deformed glider in 3-D. A point outside the
validity envelope (a row with ``flags``) is drawn hollow, a speed that could not be trimmed as a cross along
the bottom."""

from __future__ import annotations

import numpy as np
from matplotlib.collections import PolyCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

TITLE_Y = 1.0  # axes titles at a fixed height: matplotlib need not lay out the ticks to place them
STYLE = {"elastic": dict(color="C0", marker="o", ms=3), "rigid": dict(color="C3", marker="s", ms=3, ls="--")}
HOLLOW = dict(ls="none", ms=6, mfc="white", mew=1.2, zorder=3)


def _series(result, model: str, key: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Speed, ``key`` and whether the point is flagged, of the trimmed rows of ``model``."""
    ok = [r for r in result.rows if r["model"] == model and "error" not in r]
    return (np.array([r["speed_kmh"] for r in ok]), np.array([r[key] for r in ok]),
            np.array([bool(r.get("flags")) for r in ok], dtype=bool))


def _plot(ax, speed: np.ndarray, value: np.ndarray, flagged: np.ndarray, label: str, style: dict) -> bool:
    """The series as a line with filled markers, its flagged points hollow; whether any was flagged."""
    ax.plot(speed, value, label=label, **style)
    if flagged.any():
        ax.plot(speed[flagged], value[flagged], color=style["color"], marker=style["marker"], **HOLLOW)
    return bool(flagged.any())


def _failed(ax, result, model: str, style: dict) -> bool:
    """The speeds at which ``model`` could not be trimmed (beyond divergence, a singular system), as crosses
    along the bottom of the axes; whether there were any."""
    speeds = [r["speed_kmh"] for r in result.rows if r["model"] == model and "error" in r]
    if speeds:
        ax.plot(speeds, np.full(len(speeds), 0.03), transform=ax.get_xaxis_transform(), ls="none", marker="x",
                ms=7, mew=1.5, color=style["color"], label=f"{model}: not trimmed (results.json says why)")
    return bool(speeds)


def _legend(ax, flagged: bool) -> None:
    handles, labels = ax.get_legend_handles_labels()
    if flagged:
        handles.append(Line2D([], [], color="0.3", marker="o", **HOLLOW))
        labels.append("outside the envelope (flagged)")
    ax.legend(handles, labels)


def trim_figure(sweeps: dict, title: str) -> Figure:
    """α and elevator (deg) against speed (km/h) per load factor (``sweeps``: n_z -> SweepResult)."""
    rows = len(sweeps)
    figure = Figure(figsize=(11, 4.2 * rows))
    axes = figure.subplots(rows, 2, squeeze=False, gridspec_kw=dict(
        left=0.07, right=0.98, bottom=0.12 / rows, top=1.0 - 0.12 / rows, wspace=0.22, hspace=0.35))
    for row, (n_z, result) in zip(axes, sorted(sweeps.items()), strict=True):
        for ax, key, label in ((row[0], "alpha_deg", "angle of attack α (deg)"),
                               (row[1], "elevator_deg", "elevator (deg, trailing edge down +)")):
            flagged = False
            for model in ("elastic", "rigid"):
                speed, value, outside = _series(result, model, key)
                if len(speed):
                    flagged |= _plot(ax, speed, value, outside, model, STYLE[model])
                _failed(ax, result, model, STYLE[model])
            ax.axhline(0.0, color="0.5", lw=0.6)
            ax.set_xlabel("airspeed (km/h)")
            ax.set_ylabel(label)
            ax.set_title(f"n_z = {n_z:g}", y=TITLE_Y)
            ax.grid(alpha=0.3)
            _legend(ax, flagged)
    figure.suptitle(title)
    return figure


def deformation_figure(sweeps: dict, title: str) -> Figure:
    """Tip deflection (mm), twist at 86 % span and tail-boom angle (deg) of the elastic glider against speed."""
    figure = Figure(figsize=(14, 4))
    axes = figure.subplots(1, 3, gridspec_kw=dict(left=0.055, right=0.99, bottom=0.13, top=0.88, wspace=0.25))
    for ax, key, label in ((axes[0], "tip_deflection_mm", "tip deflection rel. fuselage (mm)"),
                           (axes[1], "twist86_deg", "twist at 86 % span (deg, LE up +)"),
                           (axes[2], "tailboom_deg", "tail-boom angle (deg, bent down +)")):
        flagged = False
        for k, (n_z, result) in enumerate(sorted(sweeps.items())):
            speed, value, outside = _series(result, "elastic", key)
            if len(speed):
                flagged |= _plot(ax, speed, value, outside, f"n_z = {n_z:g}", dict(color=f"C{k}", marker="o", ms=3))
            _failed(ax, result, "elastic", dict(color=f"C{k}"))
        ax.axhline(0.0, color="0.5", lw=0.6)
        ax.set_xlabel("airspeed (km/h)")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        _legend(ax, flagged)
    figure.suptitle(title)
    return figure


def deformed_figure(xyz: np.ndarray, quads: np.ndarray, shapes: dict, scale: float, title: str) -> Figure:
    """The undeformed glider (grey) and its deformed shapes (``shapes``: label -> translations (n, 3)),
    magnified by ``scale``: a 3-D view from ahead and a front view (y-z), which leaves out the quadrilaterals
    seen edge on (ribs). The legends' handles are patches of the same colours (a 3-D collection as a handle
    would be projected again)."""
    figure = Figure(figsize=(13, 7.5))
    grid = figure.add_gridspec(2, 1, height_ratios=[3, 1], left=0.06, right=0.98, bottom=0.07, top=0.96,
                               hspace=0.15)
    ax = figure.add_subplot(grid[0], projection="3d")
    front = figure.add_subplot(grid[1])
    faces = xyz[quads]
    seen = _front_area(faces) > 1e-9 * np.ptp(xyz[:, 1:], axis=0).prod()
    ax.add_collection3d(Poly3DCollection(faces, facecolors="0.85", edgecolors="0.6", linewidths=0.05, alpha=0.35))
    front.add_collection(PolyCollection(faces[seen][:, :, 1:], facecolors="0.8", edgecolors="none", alpha=0.5))
    handles_3d, handles_front = [], [Patch(facecolor="0.8", alpha=0.5, label="undeformed")]
    for k, (label, translation) in enumerate(shapes.items()):
        moved = (xyz + scale * translation)[quads]
        ax.add_collection3d(Poly3DCollection(moved, facecolors=f"C{k}", edgecolors="none", alpha=0.55))
        front.add_collection(PolyCollection(moved[seen][:, :, 1:], facecolors=f"C{k}", edgecolors="none",
                                            alpha=0.45))
        handles_3d.append(Patch(facecolor=f"C{k}", alpha=0.55, label=label))
        handles_front.append(Patch(facecolor=f"C{k}", alpha=0.45, label=label))
    used = xyz[np.unique(quads)]
    low, high = used.min(axis=0), used.max(axis=0)
    reach = scale * max(np.abs(t).max() for t in shapes.values())
    low[2], high[2] = low[2] - reach, high[2] + reach
    ax.set_xlim(low[0], high[0])
    ax.set_ylim(low[1], high[1])
    ax.set_zlim(low[2], high[2])
    ax.set_box_aspect(tuple(high - low), zoom=1.5)
    ax.view_init(elev=18, azim=-150)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.legend(handles=handles_3d, loc="upper left")
    ax.set_title(f"{title} (deformation × {scale:g})")
    front.autoscale()
    front.set_aspect("equal")
    front.set_xlabel("y (m)")
    front.set_ylabel("z (m)")
    front.grid(alpha=0.3)
    front.legend(handles=handles_front, loc="upper center")
    front.set_title("front view", y=TITLE_Y)
    return figure


def _front_area(faces: np.ndarray) -> np.ndarray:
    """Area of each quadrilateral (n, 4, 3) projected on the y-z plane (half the cross product of its diagonals)."""
    d1, d2 = faces[:, 2, 1:] - faces[:, 0, 1:], faces[:, 3, 1:] - faces[:, 1, 1:]
    return 0.5 * np.abs(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0])
