"""Pictures of a contact plan's steps: the robot as a stick figure, the world's surfaces and the
stance's contact polygons coloured by friction, the CoM and its vertical projection onto the
support region (the convex hull of the contact points seen from above)."""
import numpy as np

from . import _dynbal as core

# Stick-figure chains of the built-in humanoid, by frame name (missing frames are skipped).
_SIDES = ("left", "right")
_CHAINS = [[f"{side}_{part}" for part in ("thigh", "shank", "foot", "sole")] for side in _SIDES] + \
          [[f"{side}_{part}" for part in ("upper_arm", "forearm", "hand", "hand_contact")] for side in _SIDES] + \
          [[f"{side}_foot", f"{side}_toes"] for side in _SIDES]


def _hull_2d(points):
    """Counter-clockwise convex hull of 2-D points (monotone chain)."""
    pts = sorted(set(map(tuple, np.round(points, 12))))
    if len(pts) < 3:
        return np.array(pts)

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


def _clip_square(polygon, centre, half):
    """The part of a convex 2-D polygon inside the square centre +- half (Sutherland-Hodgman)."""
    out = [np.asarray(p, dtype=float) for p in polygon]
    for axis in (0, 1):
        for sign in (-1.0, 1.0):
            limit = centre[axis] + sign * half
            inside = [sign * (p[axis] - limit) <= 0.0 for p in out]
            clipped = []
            for i, p in enumerate(out):
                prev = out[i - 1]
                if inside[i] != inside[i - 1]:
                    t = (limit - prev[axis]) / (p[axis] - prev[axis])
                    clipped.append(prev + t * (p - prev))
                if inside[i]:
                    clipped.append(p)
            out = clipped
            if not out:
                return np.zeros((0, 2))
    return np.array(out)


def _contact_points(target):
    v = np.asarray(target.contact.vertices)
    local = np.column_stack([v, np.zeros(len(v))])
    return (np.asarray(target.rotation) @ local.T).T + np.asarray(target.position)


def draw_step(path, model, world, targets, q, title="", dpi=100):
    """Writes one picture (PNG, PDF or SVG by the extension) of the robot at q on `targets`."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    mus = [s.mu for s in world.surfaces] + [t.contact.cone.mu for t in targets]
    cmap, norm = plt.get_cmap("viridis"), matplotlib.colors.Normalize(vmin=0.0, vmax=max(mus + [1.0]))
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    data = model.data()
    names = set(model.frame_names)
    position = {n: core.compute_frame_placement(model, data, q, n)[:3, 3] for n in names}
    contact_points = [_contact_points(t) for t in targets]
    everything = np.vstack(contact_points + [np.array(list(position.values()))])
    centre, half = everything.mean(axis=0), (everything.max(axis=0) - everything.min(axis=0)).max() / 2 + 0.2
    for s in world.surfaces:  # the part of each surface around the robot
        R, p = np.asarray(s.rotation), np.asarray(s.position)
        local = _clip_square(np.asarray(s.vertices), (R.T @ (centre - p))[:2], half)
        if len(local) < 3:
            continue
        corners = (R @ np.column_stack([local, np.zeros(len(local))]).T).T + p
        ax.add_collection3d(Poly3DCollection([corners], facecolor=cmap(norm(s.mu)), alpha=0.25, edgecolor="grey"))
    for t, pts in zip(targets, contact_points):
        colour = cmap(norm(t.contact.cone.mu))
        if len(pts) >= 3:
            ax.add_collection3d(Poly3DCollection([pts], facecolor=colour, alpha=0.9, edgecolor="black"))
        else:
            ax.plot(*pts.T, color=colour, marker="o", markersize=7, linewidth=4)
    pelvis = position.get("pelvis")
    for chain in _CHAINS:
        pts = [position[n] for n in chain if n in names]
        if pelvis is not None and chain[0].endswith(("thigh", "upper_arm")):
            pts = [pelvis if chain[0].endswith("thigh") else _shoulder_root(position, pelvis)] + pts
        if len(pts) >= 2:
            ax.plot(*np.array(pts).T, color="black", linewidth=2)
    if pelvis is not None and "head" in names:
        ax.plot(*np.array([pelvis, _shoulder_root(position, pelvis), position["head"]]).T, color="black", linewidth=3)
    com = core.compute_center_of_mass(model, data, q)
    floor = min(p[:, 2].min() for p in contact_points)
    region = _hull_2d(np.vstack(contact_points)[:, :2])
    if len(region) >= 3:
        ring = np.vstack([region, region[:1]])
        ax.plot(ring[:, 0], ring[:, 1], np.full(len(ring), floor), color="tab:red", linestyle="--", linewidth=1)
    ax.plot([com[0], com[0]], [com[1], com[1]], [com[2], floor], color="tab:red", linewidth=1)
    ax.scatter(*com, color="tab:red", s=40, label="CoM")
    ax.scatter(com[0], com[1], floor, color="tab:red", marker="x", s=40)
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.set_title(title, fontsize=9)
    bar = fig.colorbar(matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap), ax=ax, shrink=0.6)
    bar.set_label("friction coefficient mu")
    fig.savefig(path, dpi=dpi)
    plt.close(fig)


def _shoulder_root(position, pelvis):
    """The middle of the shoulders (the top of the trunk), or the pelvis when they are missing."""
    shoulders = [position[n] for n in ("left_upper_arm", "right_upper_arm") if n in position]
    return np.mean(shoulders, axis=0) if shoulders else pelvis
