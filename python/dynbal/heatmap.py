"""Fig. 4 of the paper: the largest normal torque the DBM allows at each centre of pressure of
the rectangular sole, for m = 4, 8, 12 faces and three tangential forces."""
import numpy as np

from . import _dynbal as core
from . import feet

# The paper's three columns: tangential force on the foot (N), with F_z = 1 N.
FORCES = [(0.0, 0.0), (0.5, 0.0), (0.5, 0.5)]


def heatmap_data(faces, force, mu=0.9, nx=120, ny=55, vertices=feet.RECTANGLE,
                 backend="qhull"):
    """Maximal normal torque Mz (about the sole's frame origin) over a grid of CoPs (cell
    centres of the sole's bounding box), as in the paper's Fig. 4.

    Returns xs (nx,), ys (ny,), and upper (ny, nx) with NaN where the CoP is impossible.
    """
    cone = core.FrictionCone(mu=mu, faces=faces, orientation="A")
    d = core.balance_matrix(core.SurfaceContact(vertices=vertices, cone=cone), backend=backend)
    lo, hi = vertices.min(axis=0), vertices.max(axis=0)
    # cell centres, so no sample sits exactly on the sole's boundary
    xs = lo[0] + (np.arange(nx) + 0.5) * (hi[0] - lo[0]) / nx
    ys = lo[1] + (np.arange(ny) + 0.5) * (hi[1] - lo[1]) / ny
    X, Y = np.meshgrid(xs, ys)
    cops = np.column_stack([X.ravel(), Y.ravel()])
    _, upper = core.yaw_torque_range(d, cops, tangential_force=list(force), normal_force=1.0)
    return xs, ys, np.asarray(upper).reshape(ny, nx)


def draw_heatmap(path, mu=0.9, nx=120, ny=55, backend="qhull", dpi=150, progress=None):
    """Draws the 3 x 3 grid of Fig. 4 into path (.png, .pdf or .svg)."""
    import matplotlib  # imported here so that `import dynbal` stays light
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import Normalize

    faces_list = [4, 8, 12]
    vmin, vmax = -0.05, 0.15
    norm = Normalize(vmin=vmin, vmax=vmax)
    cmap = plt.get_cmap("jet").with_extremes(bad="0.85")  # impossible CoPs: light grey
    levels = np.arange(0.0, 0.12 + 1e-9, 0.02)

    fig, axes = plt.subplots(3, 3, figsize=(13.5, 7.4), sharex=True, sharey=True,
                             constrained_layout=True)
    mesh = None
    for i, m in enumerate(faces_list):
        if progress:
            progress(f"heatmap: m = {m} ...")
        for j, f in enumerate(FORCES):
            xs, ys, up = heatmap_data(m, f, mu=mu, nx=nx, ny=ny,
                                      backend=backend)
            ax = axes[i, j]
            data = np.ma.masked_invalid(up)
            mesh = ax.pcolormesh(xs, ys, data, cmap=cmap, norm=norm, shading="nearest")
            if np.isfinite(up).sum() > 3:
                cs = ax.contour(xs, ys, data, levels=levels, colors="k", linewidths=0.7)
                ax.clabel(cs, fmt="%.2f", fontsize=6.5, inline_spacing=2)
            ax.set_aspect("equal")
            ax.set_title(f"m = {m},  F$_t$ = ({f[0]:g}, {f[1]:g}) N", fontsize=10)
            if i == 2:
                ax.set_xlabel("CoP x [m]")
            if j == 0:
                ax.set_ylabel("CoP y [m]")
    cb = fig.colorbar(mesh, ax=axes, shrink=0.85, pad=0.015, extend="both")
    cb.set_label("maximal normal torque $M_z$ about the sole centre [N m]")
    fig.suptitle(f"Maximal normal torque over the sole (0.22 x 0.10 m, $F_z$ = 1 N, "
                 f"$\\mu$ = {mu:g}, orientation A); grey: CoP impossible", fontsize=11)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
