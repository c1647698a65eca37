#!/usr/bin/env python3
"""dynbal's DBM against pycddlib's double description of the same cone, timed in one run.

Both sides are called from Python with what they need already built (the contact for
dynbal, the generator matrix for cdd), so each time is "cone generators -> inequalities".
cdd is given exactly the generators dynbal hulls (dynbal.wrench_generators). Row counts are
checked to agree; cdd's floating point occasionally loses a facet, so a mismatch is
printed as a warning with CGAL's exact count beside it rather than stopping the run.

    PYTHONPATH=build/dev/python python benchmarks/compare_dbm_cdd.py [--repeats 15]
"""
import argparse
import statistics
import sys
import timeit

import cdd

import dynbal
from dynbal import feet


def median_seconds(fn, repeats):
    return paired_median_seconds([fn], repeats)[0]


def paired_median_seconds(fns, repeats):
    """Median time per call of each function, sampled in turn (one sample of each, then the
    next round), so a change of load on this shared machine hits all of them alike."""
    # Calls per sample chosen so each sample lasts about 20 ms: short calls are otherwise
    # dominated by timer resolution and Python call overhead jitter.
    timers = [timeit.Timer(fn) for fn in fns]
    numbers = [max(1, t.autorange()[0] // 10) for t in timers]
    samples = [[] for _ in fns]
    for _ in range(repeats):
        for timer, number, out in zip(timers, numbers, samples):
            out.append(timer.timeit(number) / number)
    return [statistics.median(s) for s in samples]


def generator_rows(G):
    """cdd's generator matrix: one row [0, g] per ray (built once, outside the timing)."""
    return [[0.0, *g] for g in G.T]


def cdd_inequalities(rows):
    mat = cdd.matrix_from_array(rows, rep_type=cdd.RepType.GENERATOR)
    return cdd.copy_inequalities(cdd.polyhedron_from_matrix(mat))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=15, help="samples per median (default 15)")
    ap.add_argument("--mu", type=float, default=0.5)
    ap.add_argument("--orientations", default="AB", help="A, B or AB (default AB)")
    ap.add_argument("--no-cgal", action="store_true", help="skip the CGAL column")
    args = ap.parse_args(argv)
    if args.repeats < 1 or not set(args.orientations) <= set("AB") or not args.orientations:
        ap.error("--repeats must be >= 1 and --orientations one of A, B, AB")

    print("| m | foot | cone | rows | dynbal-qhull median µs | cdd median µs | cdd / dynbal "
          "| cgal median ms |")
    print("|---:|---|:-:|---:|---:|---:|---:|---:|")
    mismatches = 0
    slower = []
    for orientation in args.orientations:
        for m in range(4, 13):
            for name, verts in (("rectangle", feet.RECTANGLE), ("pentagon", feet.PENTAGON)):
                print(f"{orientation} m={m} {name} ...", file=sys.stderr, flush=True)
                cone = dynbal.FrictionCone(mu=args.mu, faces=m, orientation=orientation)
                contact = dynbal.SurfaceContact(verts, cone)
                G = generator_rows(dynbal.wrench_generators(contact))

                rows = len(dynbal.balance_matrix(contact, backend="qhull").Z)
                H = cdd_inequalities(G)
                cdd_rows = len(H.array) - len(H.lin_set)

                t_q, t_c = paired_median_seconds(
                    [lambda: dynbal.balance_matrix(contact, backend="qhull"), lambda: cdd_inequalities(G)],
                    args.repeats)
                if args.no_cgal:
                    cgal = "-"
                else:
                    rows_cgal = len(dynbal.balance_matrix(contact, backend="cgal").Z)
                    t_g = median_seconds(lambda: dynbal.balance_matrix(contact, backend="cgal"),
                                         max(3, args.repeats // 3))
                    cgal = f"{1e3 * t_g:.2f}"
                    if rows_cgal != rows:
                        print(f"warning: qhull {rows} rows, cgal {rows_cgal} ({name} "
                              f"{orientation} m={m})", file=sys.stderr)
                        mismatches += 1
                if cdd_rows != rows:
                    mismatches += 1
                    print(f"warning: {name} {orientation} m={m}: dynbal {rows} rows, cdd "
                          f"{cdd_rows}", file=sys.stderr)
                if t_c <= t_q:
                    slower.append(f"{name} {orientation} m={m}")
                rows_txt = f"{rows}" if cdd_rows == rows else f"{rows} (cdd {cdd_rows})"
                print(f"| {m} | {name} | {orientation} | {rows_txt} | {1e6 * t_q:.1f} | "
                      f"{1e6 * t_c:.1f} | {t_c / t_q:.2f} | {cgal} |", flush=True)
    print()
    print(f"row counts: {'all agree' if not mismatches else f'{mismatches} mismatch(es)'}; "
          f"dynbal-qhull faster than cdd in "
          f"{'every case' if not slower else 'all but: ' + ', '.join(slower)}")
    return 1 if mismatches else 0


if __name__ == "__main__":
    sys.exit(main())
