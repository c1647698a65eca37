"""Table 1 of the paper: pyramid fractions and DBM rows against the number of faces m, for
the rectangular and the 5-sided default feet, with the time each DBM took."""
import math
import time

from . import _dynbal as core
from . import feet

# Table 1 of the paper, rectangular foot, rows for orientation A and B; printed next to ours.
PAPER_RECT_ROWS = {4: (16, 32), 6: (54, 50), 8: (80, 132), 10: (178, 186), 12: (240, 328)}

def _timed_rows(vertices, cone, backend, repeats):
    contact = core.SurfaceContact(vertices=vertices, cone=cone)
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        d = core.balance_matrix(contact, backend=backend)
        best = min(best, time.perf_counter() - t0)
    return d.Z.shape[0], 1e3 * best


def table_data(mu=0.5, backend="qhull", faces=range(4, 13), repeats=3, progress=None):
    """Rows of Table 1 for both built-in feet: one dict per m."""
    out = []
    for m in faces:
        if progress:
            progress(f"m = {m} ...")
        entry = {"faces": m}
        a = core.FrictionCone(mu=mu, faces=m, orientation="A")
        entry["volume_pct"] = 100 * a.volume_fraction
        entry["force_pct"] = 100 * a.force_fraction
        for foot, verts in (("rectangle", feet.RECTANGLE), ("pentagon", feet.PENTAGON)):
            for o in "AB":
                cone = core.FrictionCone(mu=mu, faces=m, orientation=o)
                rows, ms = _timed_rows(verts, cone, backend, repeats)
                entry[f"{foot}_{o}_rows"] = rows
                entry[f"{foot}_{o}_ms"] = ms
        out.append(entry)
    return out


def format_table(data):
    cols = [("m", "faces", "{:d}"), ("vol %", "volume_pct", "{:.1f}"),
            ("force %", "force_pct", "{:.1f}")]
    for foot, short in (("rectangle", "rect"), ("pentagon", "pent")):
        for o in "AB":
            cols.append((f"{short} {o}", f"{foot}_{o}_rows", "{:d}"))
    for foot, short in (("rectangle", "rect"), ("pentagon", "pent")):
        for o in "AB":
            cols.append((f"{short} {o} ms", f"{foot}_{o}_ms", "{:.2f}"))
    cells = [[fmt.format(e[key]) for _, key, fmt in cols] for e in data]
    widths = [max(len(h), *(len(r[i]) for r in cells)) for i, (h, _, _) in enumerate(cols)]

    def line(items):
        return "  ".join(s.rjust(w) for s, w in zip(items, widths))

    text = [line([h for h, _, _ in cols]), line(["-" * w for w in widths])]
    text += [line(r) for r in cells]
    return "\n".join(text)
