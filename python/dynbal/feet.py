"""Built-in soles used by the command line, the tests and the benchmarks.

Both are given in the foot frame (metres, x forward, y to the left, origin near the middle
of the sole), counter-clockwise, as (n, 2) float arrays. They are the two shapes of the
paper's Table 1: a plain rectangle, whose symmetry keeps the DBM small, and an irregular
five-sided sole closer to a human footprint, whose lack of symmetry makes the DBM grow.
"""
import numpy as np

#: 0.22 m long, 0.10 m wide, centred on the origin.
RECTANGLE = np.array(
    [[0.11, 0.05], [-0.11, 0.05], [-0.11, -0.05], [0.11, -0.05]], dtype=float
)

#: An irregular pentagon of about the same size (toe at +x, heel at -x). No two edges are
#: parallel and none is parallel to an axis, so no pyramid orientation lines up with it.
PENTAGON = np.array(
    [[0.13, 0.02], [0.09, 0.055], [-0.10, 0.04], [-0.11, -0.035], [0.08, -0.05]],
    dtype=float,
)

#: Names accepted by ``dynbal dbm --foot``.
FEET = {"rectangle": RECTANGLE, "pentagon": PENTAGON}


def rectangle(length, width):
    """Vertices of a centred ``length`` x ``width`` rectangle (counter-clockwise)."""
    x, y = 0.5 * float(length), 0.5 * float(width)
    if not (np.isfinite(x) and np.isfinite(y)) or x <= 0 or y <= 0:
        raise ValueError(f"rectangle sides must be positive and finite, got {length} x {width}")
    return np.array([[x, y], [-x, y], [-x, -y], [x, -y]])
