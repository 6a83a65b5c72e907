"""Figures. matplotlib is imported here only, and only when a figure is drawn."""
from pathlib import Path

import numpy as np

from cobotplan.output.files import write_atomic


# a mesh in a figure keeps at most this many triangles (quadric decimation)
FIGURE_TRIANGLES = 1500

def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path: Path) -> None:
    import io

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight")
    write_atomic(Path(path), buf.getvalue())


def plot_kinematics(trajectories: dict, path: Path, profile=None) -> None:
    """v, a and j against time for one or more trajectories; with a profile, also v(s) beside V_lim(s)."""
    plt = _pyplot()
    rows = 4 if profile is not None else 3
    fig, axes = plt.subplots(rows, 1, figsize=(8, 2.2 * rows))
    for label, tr in trajectories.items():
        for ax, y, name in zip(axes[:3], (tr.v, tr.a, tr.j), ("v [m/s]", "a [m/s^2]", "j [m/s^3]")):
            ax.plot(tr.t, y, label=label, lw=1)
            ax.set_ylabel(name)
    axes[2].set_xlabel("t [s]")
    if len(trajectories) > 1:
        axes[0].legend(fontsize=7)
    if profile is not None:
        from cobotplan.profile.types import VLimitComponent

        ax = axes[3]
        s = profile.samples.s
        for comp, values in profile.vlim_components().items():
            finite = np.isfinite(values)
            ax.plot(s[finite], np.minimum(values[finite], 2 * profile.limits.v_max), "--", lw=0.8,
                    label=f"V_lim {comp.name.lower()}")
        ax.plot(s, profile.samples.vlim, "k", lw=1.2, label="V_lim")
        tr = next(iter(trajectories.values()))
        ax.plot(tr.s, tr.v, "r", lw=1, label="v(s)")
        ax.set_xlabel("s [m]")
        ax.set_ylabel("v [m/s]")
        ax.set_ylim(0, 1.3 * profile.limits.v_max)
        ax.legend(fontsize=6, ncol=3)
    fig.tight_layout()
    _save(fig, path)
    plt.close(fig)


def plot_cell(cell, paths: dict[str, np.ndarray], path: Path, title: str = "") -> None:
    """The cell in 3-D: obstacles, safety areas, the robot's keep-out and the given paths."""
    plt = _pyplot()
    from cobotplan.geometry.shapes import ShapeKind

    fig = plt.figure(figsize=(8, 7))
    ax = fig.add_subplot(projection="3d")
    colors = {"obstacle": "grey", "safety_area": "orange", "robot": "blue"}
    for shape in cell.all_shapes():
        c = colors[shape.role.name.lower()]
        p = shape.params
        if shape.kind == ShapeKind.BOX:
            _box(ax, p[:3], p[3:6], c)
        elif shape.kind == ShapeKind.CYLINDER:
            th = np.linspace(0, 2 * np.pi, 30)
            for z in (p[3], p[4]):
                ax.plot(p[0] + p[2] * np.cos(th), p[1] + p[2] * np.sin(th), z, color=c, lw=0.7)
        elif shape.kind == ShapeKind.MESH:
            from mpl_toolkits.mplot3d.art3d import Poly3DCollection

            from cobotplan.output.meshes import decimated

            v, f = decimated(shape.solid.mesh.vertices, shape.solid.mesh.faces, FIGURE_TRIANGLES)
            ax.add_collection3d(Poly3DCollection(v[f], facecolor=c, edgecolor="none", alpha=0.35))
        elif shape.kind == ShapeKind.SPHERE:
            u, v = np.mgrid[0 : 2 * np.pi : 16j, 0 : np.pi : 8j]
            ax.plot_wireframe(p[0] + p[3] * np.cos(u) * np.sin(v), p[1] + p[3] * np.sin(u) * np.sin(v),
                              p[2] + p[3] * np.cos(v), color=c, lw=0.3)
    for label, xyz in paths.items():
        ax.plot(xyz[:, 0], xyz[:, 1], xyz[:, 2], lw=1.2, label=label)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title(title)
    if len(paths) <= 14:
        ax.legend(fontsize=6)
    _save(fig, path)
    plt.close(fig)


def _box(ax, lo, hi, color):
    lo, hi = np.asarray(lo), np.asarray(hi)
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
    for i in range(8):
        for j in range(i + 1, 8):
            if np.sum(corners[i] != corners[j]) == 1:
                ax.plot(*zip(corners[i], corners[j]), color=color, lw=0.7)
