"""The ``dynbal`` command: ``dbm``, ``table``, ``heatmap``, ``control``, ``plan`` and ``scenario``.

Each sub-command works with no options on the built-in rectangular foot (dynbal.feet).
Bad options end with a one-line message on stderr and exit code 2; nothing here should
ever surface a traceback for a user mistake, so library ValueErrors are caught too.
"""
import argparse
import csv
import json
import math
import os
import sys
import time

import numpy as np

from . import _dynbal as core
from . import feet, standing
from .heatmap import draw_heatmap
from .table1 import PAPER_RECT_ROWS, format_table, table_data


class UsageError(Exception):
    """A bad option value found after parsing (reported like an argparse error)."""


class _Parser(argparse.ArgumentParser):
    # argparse prints the whole usage block before the error; one line is easier to read
    # in scripts, and `--help` is there for the rest.
    def error(self, message):
        raise UsageError(f"{message} (see '{self.prog} --help')")


# ----------------------------------------------------------------------------- helpers

def _points(text):
    """Parse "x,y;x,y;..." into an (n, 2) array."""
    try:
        rows = [[float(v) for v in item.split(",")] for item in text.split(";") if item.strip()]
    except ValueError:
        raise UsageError(f"--vertices: cannot read numbers in {text!r} (expected 'x,y;x,y;...')") from None
    if not rows or any(len(r) != 2 for r in rows):
        raise UsageError(f"--vertices: each point needs exactly two coordinates, got {text!r}")
    pts = np.array(rows, dtype=float)
    if not np.all(np.isfinite(pts)):
        raise UsageError("--vertices: coordinates must be finite")
    return pts


def _vector3(text, option):
    try:
        v = [float(s) for s in text.split(",")]
    except ValueError:
        raise UsageError(f"{option}: expected 'x,y,z', got {text!r}") from None
    if len(v) != 3 or not all(math.isfinite(x) for x in v):
        raise UsageError(f"{option}: expected three finite numbers 'x,y,z', got {text!r}")
    return np.array(v)


def _cone(args):
    if args.phase is not None:
        return core.FrictionCone(mu=args.mu, faces=args.faces, phase=args.phase)
    return core.FrictionCone(mu=args.mu, faces=args.faces, orientation=args.orientation)


def _contact_points(args):
    if args.vertices is not None:
        return _points(args.vertices)
    if args.rect is not None:
        try:
            return feet.rectangle(*args.rect)
        except ValueError as exc:
            raise UsageError(f"--rect: {exc}") from exc
    return feet.FEET[args.foot]


def _build_contact(args):
    cone = _cone(args)
    pts = _contact_points(args)
    ref = None if args.reference is None else _vector3(args.reference, "--reference")
    if args.kind == "surface":
        return core.SurfaceContact(vertices=pts, cone=cone, reference=ref)
    if args.kind == "line":
        if args.vertices is None:
            # From a whole sole, the natural line contact is its front edge (toe-off):
            # the two vertices furthest forward.
            pts = pts[np.argsort(-pts[:, 0])[:2]]
        elif len(pts) != 2:
            raise UsageError(f"--kind line needs exactly 2 points in --vertices, got {len(pts)}")
        return core.LineContact(points=pts, cone=cone, reference=ref)
    # point: one given point, else the frame origin
    if args.vertices is not None and len(pts) != 1:
        raise UsageError(f"--kind point needs exactly 1 point in --vertices, got {len(pts)}")
    loc = pts[0] if args.vertices is not None else None
    return core.PointContact(cone=cone, location=loc, reference=ref)


WRENCH = ["Fx", "Fy", "Fz", "Mx", "My", "Mz"]


def _format_rows(M, digits):
    width = digits + 4
    head = "  ".join(f"{n:>{width}}" for n in WRENCH)
    lines = [f"{'#':>5}  {head}"]
    # rounding first and adding 0.0 turns -0.0 (and -1e-17) into a plain 0
    for i, row in enumerate(np.round(M, digits) + 0.0):
        lines.append(f"{i:>5}  " + "  ".join(f"{v:>{width}.{digits}f}" for v in row))
    return "\n".join(lines)


def _write_json(path, payload):
    with open(path, "w") as fh:
        json.dump(payload, fh, indent=1)
        fh.write("\n")


def _write_csv(path, Z, E):
    # One table: a 'type' column says which part a row belongs to (Z: >= 0, E: = 0).
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["type"] + WRENCH)
        for kind, M in (("Z", Z), ("E", E)):
            for row in M:
                w.writerow([kind] + [repr(float(v)) for v in row])


# ----------------------------------------------------------------------------- dbm

def cmd_dbm(args):
    if args.digits < 1 or args.digits > 17:
        raise UsageError("--digits must be between 1 and 17")
    contact = _build_contact(args)
    t0 = time.perf_counter()
    d = core.balance_matrix(contact, backend=args.backend)
    ms = 1e3 * (time.perf_counter() - t0)
    Z, E = np.asarray(d.Z), np.asarray(d.E)
    cone = contact.cone

    out_json, out_csv = args.json, args.csv
    if args.output:
        ext = os.path.splitext(args.output)[1].lower()
        if ext == ".json":
            out_json = args.output
        elif ext == ".csv":
            out_csv = args.output
        else:
            raise UsageError(f"-o: cannot tell the format of {args.output!r} (use .json or .csv)")

    payload = {
        "kind": contact.kind,
        "vertices": np.asarray(contact.vertices).tolist(),
        "reference": np.asarray(contact.reference).tolist(),
        "mu": cone.mu, "faces": cone.faces, "phase": cone.phase,
        "backend": args.backend,
        "columns": WRENCH,
        "rows": int(Z.shape[0]),
        "Z": Z.tolist(),
        "E": E.tolist(),
    }
    if out_json:
        _write_json(out_json, payload)
    if out_csv:
        _write_csv(out_csv, Z, E)

    print(f"{contact.kind} contact, {len(contact.vertices)} point(s); mu={cone.mu:g}, "
          f"faces={cone.faces}, first edge at {math.degrees(cone.phase):.2f} deg; "
          f"backend {args.backend} ({ms:.2f} ms)")
    print(f"Z: {Z.shape[0]} rows, Z w >= 0 for w = [F; M] about the reference "
          f"{np.asarray(contact.reference).tolist()}")
    if not args.quiet:
        print(_format_rows(Z, args.digits))
    if E.shape[0]:
        print(f"E: {E.shape[0]} equality rows, E w = 0")
        if not args.quiet:
            print(_format_rows(E, args.digits))
    for path in (out_json, out_csv):
        if path:
            print(f"wrote {path}")
    return 0


# ----------------------------------------------------------------------------- table

def cmd_table(args):
    if not math.isfinite(args.mu) or args.mu <= 0:
        raise UsageError(f"--mu must be positive and finite, got {args.mu}")
    if args.repeats < 1:
        raise UsageError("--repeats must be at least 1")
    say = None if args.quiet else (lambda s: print(s, file=sys.stderr, flush=True))
    data = table_data(mu=args.mu, backend=args.backend, repeats=args.repeats, progress=say)
    print(f"Table 1: DBM rows per foot and pyramid orientation (mu = {args.mu:g}, backend "
          f"{args.backend}; time = best of {args.repeats} runs)")
    print("rect = 0.22 x 0.10 m rectangle, pent = 5-sided sole (dynbal.feet)")
    print(format_table(data))
    # The rectangle is fully specified by the paper, so its counts can be checked here.
    diff = [f"m={e['faces']}" for e in data if e["faces"] in PAPER_RECT_ROWS and
            (e["rectangle_A_rows"], e["rectangle_B_rows"]) != PAPER_RECT_ROWS[e["faces"]]]
    print("rectangular rows vs the paper's Table 1: " +
          ("all equal" if not diff else "differ at " + ", ".join(diff)))
    if args.json:
        _write_json(args.json, {"mu": args.mu, "backend": args.backend, "rows": data})
        print(f"wrote {args.json}")
    return 0



# ----------------------------------------------------------------------------- heatmap

def cmd_heatmap(args):
    if args.nx < 2 or args.ny < 2:
        raise UsageError("--grid needs at least 2 x 2 points")
    if not math.isfinite(args.mu) or args.mu <= 0:
        raise UsageError(f"--mu must be positive and finite, got {args.mu}")
    ext = os.path.splitext(args.output)[1].lower()
    if ext not in (".png", ".pdf", ".svg"):
        raise UsageError(f"-o: {args.output!r} should end in .png, .pdf or .svg")

    say = None if args.quiet else (lambda s: print(s, file=sys.stderr, flush=True))
    draw_heatmap(args.output, mu=args.mu, nx=args.nx, ny=args.ny, backend=args.backend, dpi=args.dpi,
                 progress=say)
    print(f"wrote {args.output}")
    return 0


# ----------------------------------------------------------------------------- control

#: The control budget the tick times are compared with: one tick of 200 Hz control.
BUDGET_MS = 5.0


def cmd_control(args):
    if not (math.isfinite(args.duration) and 0 < args.duration <= 60):
        raise UsageError(f"--duration must be in (0, 60] seconds, got {args.duration}")
    if not (math.isfinite(args.rate) and 10 <= args.rate <= 10000):
        raise UsageError(f"--rate must be in [10, 10000] Hz, got {args.rate}")
    if not (math.isfinite(args.amplitude) and 0 <= args.amplitude <= 0.1):
        raise UsageError(f"--amplitude must be in [0, 0.1] m, got {args.amplitude}")
    if not (math.isfinite(args.frequency) and 0 <= args.frequency <= 5):
        raise UsageError(f"--frequency must be in [0, 5] Hz, got {args.frequency}")
    model = core.Model.humanoid()
    q = standing.standing_configuration(model)
    ctrl = standing.standing_controller(model, q, faces=args.faces, hands=args.hands, right_hand_on_wall=args.wall)
    run = standing.run_closed_loop(model, ctrl, q, duration=args.duration, rate=args.rate,
                                   amplitude=args.amplitude, frequency=args.frequency)
    ticks = len(run["tick"])
    contacts = ["both soles"] + [f"the {side} hand on a support" for side in ("left", "right")[:args.hands]
                                 if not (args.wall and side == "right")] + (["the right hand on a wall"] * args.wall)
    print(f"closed loop: {ticks} ticks at {args.rate:g} Hz, CoM sinusoid of {args.amplitude:g} m at "
          f"{args.frequency:g} Hz (lateral); in contact: {', '.join(contacts)}; {args.faces}-sided pyramids")
    for label, key in (("tick (C++)", "tick"), ("compute() from Python", "call")):
        median, p99, worst = standing.tick_statistics(run[key])
        print(f"{label:>22}: median {median:.3f} ms, p99 {p99:.3f} ms, max {worst:.3f} ms "
              f"(median headroom {BUDGET_MS / median:.0f}x against the {BUDGET_MS:g} ms of 200 Hz)")
    weight = model.total_mass * float(np.linalg.norm(model.gravity))
    violation = float(np.max(run["dbm_violation"]))
    print(f"largest DBM violation: {violation:.3g} N ({violation / weight:.2g} of the body weight)")
    print(f"largest CoM tracking error: {1e3 * float(np.max(run['com_error'])):.3f} mm")
    return 0


# ----------------------------------------------------------------------------- plan

def _progress(done, total, label):
    """A one-line progress bar on stderr, redrawn in place."""
    stream = sys.stderr
    width = 30
    filled = int(round(width * done / max(total, 1)))
    stream.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {done}/{total} {label[:40]:<40}")
    if done == total:
        stream.write("\n")
    stream.flush()


def cmd_plan(args):
    from . import plan_figure, scenes
    if args.steps is not None and args.steps < 0:
        raise UsageError(f"--steps must be >= 0, got {args.steps}")
    if args.scene == "ramp" and (args.steps is not None or args.patch_mu is not None):
        raise UsageError("--steps and --patch-mu apply to the slope scene only")
    model = core.Model.humanoid()
    scene = scenes.ramp(model=model) if args.scene == "ramp" else scenes.slope(
        patch_mu=0.2 if args.patch_mu is None else args.patch_mu, model=model)
    if args.steps is not None:
        scene.steps = args.steps
    os.makedirs(args.output, exist_ok=True)
    say = (lambda *a: None) if args.quiet else _progress
    total = len(scene.phases) if scene.phases else scene.steps
    say(0, total + (0 if args.no_png else total + 1), "planning")
    t0 = time.perf_counter()
    plan = scene.plan(model)
    planned = time.perf_counter() - t0
    json_path = os.path.join(args.output, "plan.json")
    plan.to_json(json_path)
    pictures = 0
    if not args.no_png:
        targets = {t.site: t for t in plan.start}
        frames = [("start", dict(targets), plan.start_q)]
        for i, step in enumerate(plan.steps, 1):
            if step.surface:
                targets[step.limb] = step.target
            else:  # a lift: the limb leaves its contact
                targets.pop(step.limb, None)
            label = f"step {i}: {step.limb} -> {step.surface or 'lifted'}" + (" (reordered)" if step.reordered else "")
            frames.append((label, dict(targets), step.q))
        for k, (label, stance, q) in enumerate(frames):
            say(len(plan.steps) + k, len(plan.steps) + len(frames), label)
            plan_figure.draw_step(os.path.join(args.output, f"step_{k:02d}.png"), model, scene.world,
                                  list(stance.values()), q, title=f"{scene.name}: {label}", dpi=args.dpi)
            pictures += 1
        say(len(plan.steps) + len(frames), len(plan.steps) + len(frames), "done")
    else:
        say(total, total, "done")
    print(f"{scene.description}")
    print(f"{len(plan.steps)} steps in {planned:.2f} s" + ("" if plan.complete else f", stopped: {plan.reason}"))
    for i, step in enumerate(plan.steps, 1):
        flag = "  reordered: " + step.reason if step.reordered else ""
        surface = step.surface or "(lifted)"
        print(f"{i:3d} {step.limb:<20} -> {surface:<12} margin before {step.margin_before:8.2f} N{flag}")
    print(f"wrote {json_path}" + (f" and {pictures} pictures in {args.output}" if pictures else ""))
    return 0 if plan.complete else 1


# ----------------------------------------------------------------------------- scenario

def cmd_scenario(args):
    if args.steps is not None and args.steps < 0:
        raise UsageError(f"--steps must be >= 0, got {args.steps}")
    if not (math.isfinite(args.control_period) and 0.001 <= args.control_period <= 0.01):
        raise UsageError(f"--control-period must be in [0.001, 0.01] s, got {args.control_period}")
    try:
        from .sim import scenario
    except ImportError as exc:
        raise UsageError(f"the scenarios need MuJoCo: pip install 'dynbal[sim]' ({exc})") from None
    # the output folder must be writable before anything runs; results go to a temporary folder inside
    # it and are moved into place only when written completely
    out = args.output
    try:
        os.makedirs(out, exist_ok=True)
        probe = os.path.join(out, ".dynbal-write-test")
        with open(probe, "w"):
            pass
        os.remove(probe)
    except OSError as exc:
        raise UsageError(f"-o: cannot write to {out!r} ({exc.strerror or exc})") from None
    say = None
    if args.patch_mu is not None and args.scenario != "slope":
        raise UsageError("--patch-mu applies to the slope scenario only")
    if args.patch_mu is not None and not (math.isfinite(args.patch_mu) and args.patch_mu > 0):
        raise UsageError(f"--patch-mu must be positive and finite, got {args.patch_mu}")
    if args.scene_steps is not None and args.scenario != "slope":
        raise UsageError("--scene-steps applies to the slope scenario only")
    if args.scene_steps is not None and args.scene_steps < 1:
        raise UsageError(f"--scene-steps must be at least 1, got {args.scene_steps}")
    scn = scenario.Scenario(args.scenario, control_period=args.control_period,
                            patch_mu=0.2 if args.patch_mu is None else args.patch_mu, scene_steps=args.scene_steps,
                            stability=args.stability)
    total = len(scn.plan.steps) if args.steps is None else min(args.steps, len(scn.plan.steps))
    if not args.quiet:
        say = scenario.progress_bar(total)
        scn.motions.progress = say
    scn.run(max_steps=args.steps)
    if say is not None:
        sys.stderr.write("\n")
    summary = scn.summary(requested_steps=args.steps)
    import tempfile

    tmp = tempfile.mkdtemp(prefix=".partial-", dir=out)
    try:
        scenario.write_outputs(scn, summary, tmp, render=not args.no_render, animation=not args.no_animation)
        for name in os.listdir(tmp):
            os.replace(os.path.join(tmp, name), os.path.join(out, name))
    finally:
        for name in os.listdir(tmp):
            os.remove(os.path.join(tmp, name))
        os.rmdir(tmp)
    variant = "" if scn.stability == "dbm" else f"; stability: {summary['stability_description']}"
    print(f"{scn.scene.description}{variant}")
    print(f"{'completed' if summary['completed'] else 'NOT completed'}: {summary['steps_run']} of "
          f"{summary['steps_planned']} planned steps, {summary['simulated_time_s']:.2f} s simulated, realtime factor "
          f"{summary['realtime_factor']:.2f}" + (f"; stopped: {summary['error']}" if summary["error"] else ""))
    edge = summary["min_cop_edge_distance_m"]
    print(f"largest slide of a sole {1e3 * summary['max_sole_slide_m']:.2f} mm (of any contact "
          f"{1e3 * summary['max_slide_m']:.2f} mm); smallest CoP distance to a sole edge "
          + ("n/a" if edge is None else f"{1e3 * edge:.2f} mm")
          + ("" if summary["min_cop_edge_distance_loaded_m"] is None else
             f" ({1e3 * summary['min_cop_edge_distance_loaded_m']:.2f} mm when it carries "
             f"{summary['cop_loaded_threshold_N']:g} N or more)")
          + f"; torque limits exceeded by {summary['torque_limit_exceeded_by']:.3g} N m (<= 0: never)")
    tick = summary["tick_ms"]
    print(f"controller tick: median {tick['median']:.2f} ms, p99 {tick['p99']:.2f} ms, max {tick['max']:.2f} ms; "
          f"{summary['rendering']}")
    written = ["summary.json", "model.xml", "log.npz", "com_cop.png", "torques.png", "frames.png", "animation.gif",
               "report.html"]
    print(f"wrote {', '.join(f for f in written if os.path.exists(os.path.join(out, f)))} in {out}")
    return 0 if summary["completed"] else 1


# ----------------------------------------------------------------------------- parser

def _add_common(p, mu):
    p.add_argument("--mu", type=float, default=mu, help=f"friction coefficient (default {mu})")
    p.add_argument("--backend", choices=["qhull", "cgal"], default="qhull",
                   help="hull backend (default qhull; cgal is exact and slower)")
    p.add_argument("-q", "--quiet", action="store_true", help="less output")


def build_parser():
    parser = _Parser(prog="dynbal", description="Dynamic Balance Matrices of humanoid contacts "
                     "(DBM, Nikolic et al.).")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    p = sub.add_parser("dbm", help="the DBM of one contact",
                       description="Print (or write) the DBM of one contact.")
    shape = p.add_mutually_exclusive_group()
    shape.add_argument("--foot", choices=sorted(feet.FEET), default="rectangle",
                       help="built-in sole (default rectangle, 0.22 x 0.10 m)")
    shape.add_argument("--rect", nargs=2, type=float, metavar=("LENGTH", "WIDTH"),
                       help="centred rectangle, metres")
    shape.add_argument("--vertices", metavar="'x,y;x,y;...'", help="contact points, metres")
    p.add_argument("--kind", choices=["surface", "line", "point"], default="surface",
                   help="contact kind (line from a sole: its front edge; point: the origin)")
    p.add_argument("--faces", "-m", type=int, default=4, help="pyramid faces (default 4)")
    orient = p.add_mutually_exclusive_group()
    orient.add_argument("--orientation", choices=["A", "B"], default="A",
                        help="pyramid orientation (default A)")
    orient.add_argument("--phase", type=float, help="angle of the first edge, radians")
    p.add_argument("--reference", metavar="x,y,z", help="moment reference point (default origin)")
    p.add_argument("--json", metavar="FILE", help="write Z and E as JSON")
    p.add_argument("--csv", metavar="FILE", help="write Z and E as CSV")
    p.add_argument("-o", "--output", metavar="FILE", help="write, format from .json/.csv")
    p.add_argument("--digits", type=int, default=6, help="decimals printed (default 6)")
    _add_common(p, 0.5)
    p.set_defaults(func=cmd_dbm)

    p = sub.add_parser("table", help="Table 1: rows and timing for m = 4..12",
                       description="Table 1 of the paper for the rectangular and 5-sided feet.")
    p.add_argument("--json", metavar="FILE", help="also write the table as JSON")
    p.add_argument("--repeats", type=int, default=3, help="timing: best of N (default 3)")
    _add_common(p, 0.5)
    p.set_defaults(func=cmd_table)

    p = sub.add_parser("heatmap", help="Fig. 4: maximal normal (yaw) torque over the sole",
                       description="Fig. 4 of the paper as a PNG (3 x 3 panels).")
    p.add_argument("-o", "--output", default="heatmap.png", metavar="FILE.png",
                   help="output image (default heatmap.png)")
    p.add_argument("--grid", nargs=2, type=int, default=[120, 55], metavar=("NX", "NY"),
                   help="CoP samples along x and y (default 120 55)")
    p.add_argument("--dpi", type=int, default=150, help="resolution (default 150)")
    _add_common(p, 0.9)
    p.set_defaults(func=cmd_heatmap)

    p = sub.add_parser("control", help="the whole-body controller in a closed loop",
                       description="The humanoid standing on flat ground sways its CoM along a sinusoid, "
                       "the controller's accelerations integrated at every tick; prints the tick times "
                       "and the largest violation of the contacts' DBMs.")
    p.add_argument("--duration", type=float, default=2.0, help="seconds simulated (default 2)")
    p.add_argument("--rate", type=float, default=1000.0, help="control rate, Hz (default 1000)")
    p.add_argument("--amplitude", type=float, default=0.03, help="CoM sway, metres (default 0.03)")
    p.add_argument("--frequency", type=float, default=0.5, help="CoM sway, Hz (default 0.5)")
    p.add_argument("--faces", "-m", type=int, choices=range(3, 17), default=8, metavar="M",
                   help="friction pyramid faces, 3..16 (default 8)")
    p.add_argument("--hands", type=int, choices=[0, 1, 2], default=0,
                   help="hands in contact as points (default 0; 1: left, 2: both)")
    p.add_argument("--wall", action="store_true", help="the right hand on a wall on its right (a point contact)")
    p.set_defaults(func=cmd_control)


    p = sub.add_parser("plan", help="the section 5 scenes planned: JSON and a picture per step",
                       description="Plan a scene of the paper's section 5 (slope: 5.2, walking sideways "
                                   "with a low-friction patch; ramp: 5.1, climbing with handlebars) and write "
                                   "DIR/plan.json and DIR/step_NN.png.")
    p.add_argument("scene", choices=["slope", "ramp"])
    p.add_argument("-o", "--output", required=True, metavar="DIR", help="output folder (created if missing)")
    p.add_argument("--steps", type=int, help="slope: number of steps (default the scene's, 14)")
    p.add_argument("--patch-mu", type=float, help="slope: friction of the patch (default 0.2)")
    p.add_argument("--scene-steps", type=int, metavar="N",
                   help="slope: limb moves to plan (default the scene's, 14; 30 walk about 1.1 m)")
    p.add_argument("--no-png", action="store_true", help="write the JSON only")
    p.add_argument("--dpi", type=int, default=100, help="resolution of the pictures (default 100)")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_plan)

    p = sub.add_parser("scenario", help="a section 5 scenario simulated in MuJoCo with the controller in the loop",
                       description="Run a scenario of the paper's section 5 in MuJoCo (slope: 5.2, walking sideways "
                                   "with a low-friction patch; ramp: 5.1, climbing with handlebars), the "
                                   "WholeBodyController closing the loop on MuJoCo's state and following the contact "
                                   "planner's steps; writes DIR/summary.json, model.xml, log.npz, com_cop.png, "
                                   "torques.png, frames.png and animation.gif (if headless rendering works) and "
                                   "report.html. Needs the sim extra (mujoco). Exit code 1 when the scenario does not "
                                   "complete.")
    p.add_argument("scenario", choices=["slope", "ramp"])
    p.add_argument("-o", "--output", default="scenario-out", metavar="DIR",
                   help="output folder (created if missing; default scenario-out)")
    p.add_argument("--steps", type=int, help="run only the first N planned steps (default all)")
    p.add_argument("--control-period", type=float, default=0.002,
                   help="seconds between controller ticks (default 0.002; MuJoCo steps 1 ms)")
    p.add_argument("--patch-mu", type=float, help="slope: friction of the patch (default 0.2)")
    p.add_argument("--scene-steps", type=int, metavar="N",
                   help="slope: limb moves to plan (default the scene's, 14; 30 walk about 1.1 m)")
    p.add_argument("--stability", choices=["dbm", "dbm8", "dbm4-outer", "zmp"], default="dbm",
                   help="the controller's contact stability (the ablation): dbm, the plan's DBMs (4-faced pyramids "
                        "inscribed in the friction cones; default); dbm8, 8-faced; dbm4-outer, 4-faced pyramids "
                        "circumscribed about the cones; zmp, friction ignored (mu = 10: unilateral contacts, CoP "
                        "in the sole polygons, the flat-ground ZMP check)")
    p.add_argument("--no-render", action="store_true", help="skip frames.png and animation.gif")
    p.add_argument("--no-animation", action="store_true", help="skip animation.gif")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_scenario)
    return parser


def main(argv=None):
    """Entry point of the ``dynbal`` console script; returns the exit code."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        if args.command is None:
            parser.print_help()
            return 0
        if args.command == "heatmap":
            args.nx, args.ny = args.grid
            if args.dpi < 10 or args.dpi > 1200:
                raise UsageError("--dpi must be between 10 and 1200")
        return args.func(args)
    except UsageError as exc:
        print(f"dynbal: error: {exc}", file=sys.stderr)
        return 2
    except (ValueError, TypeError) as exc:
        # the library rejects bad values (mu <= 0, collinear points, ...) with a message
        print(f"dynbal: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"dynbal: error: {exc}", file=sys.stderr)
        return 1
    except SystemExit as exc:  # --help and --version
        return exc.code if isinstance(exc.code, int) else 0


if __name__ == "__main__":
    sys.exit(main())
