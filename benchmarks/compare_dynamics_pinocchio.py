#!/usr/bin/env python3
"""dbm against Pinocchio on the built-in humanoid, like for like, C++ and Python in one run.

C++: bench_dynamics (dbm) and bench_dynamics_pinocchio (Pinocchio compiled from its headers with
the same flags) time the same operations on the same inputs under the same benchmark names; the
two executables run in turns, one repetition each, so that both see the same load.
Python: dynbal and Pinocchio's bindings (PyPI `pin`) on the same configurations, each operation
timed for both libraries back to back within every repetition.

The tick is what a controller needs each cycle: H, h0, the Jacobian and J̇v of the 4 contact
frames, the CoM Jacobian J_C and J̇_C v. dbm does it with one computeAllTerms and get* reads
(Python: compute_all_terms, get_frame_jacobian, get_frame_acceleration_bias, data.*); Pinocchio
with computeAllTerms, getFrameJacobian, getFrameClassicalAcceleration and centerOfMass at
acceleration level (computeAllTerms has no J̇_C v). Frames are passed by index on both sides.

Times are CPU times in µs (the machine may be shared: CPU time leaves out the time the process
waits for a core), the median and the worst over the repetitions of the mean time of a call.

Usage: PYTHONPATH=build/release/python python benchmarks/compare_dynamics_pinocchio.py
           [--bench-dir build/release/benchmarks] [--repetitions 15]
"""
import argparse
import datetime
import json
import os
import statistics
import subprocess
import time

import numpy as np
import pinocchio as pin

import dynbal
from dynbal.robots import humanoid_urdf_path

FRAMES = ["left_sole", "right_sole", "left_hand_contact", "right_hand_contact"]
SAMPLES = 64
# Benchmark name (both executables) -> what the row says.
CPP_ROWS = [
    ("BM_Tick", "tick (H, h0, 4 x [J, J̇v], J_C, J̇_C v)"),
    ("BM_ComputeAllTerms", "computeAllTerms"),
    ("BM_Crba", "crba (H)"),
    ("BM_NonlinearEffects", "nonlinear effects (h0)"),
    ("BM_Rnea", "rnea"),
    ("BM_ForwardKinematicsWithVelocity", "forward kinematics (q, v)"),
    ("BM_FrameJacobians", "forward kinematics (q) + 4 frame Jacobians"),
    ("BM_CenterOfMassJacobian", "CoM Jacobian"),
]


def run_benchmark(path, min_time):
    """CPU time (µs) of each benchmark of one repetition of a Google Benchmark executable."""
    out = subprocess.run([path, "--benchmark_format=json", f"--benchmark_min_time={min_time}"],
                         check=True, capture_output=True, text=True)
    scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3}
    return {e["name"]: e["cpu_time"] * scale[e["time_unit"]] for e in json.loads(out.stdout)["benchmarks"]}


def compare_cpp(bench_dir, repetitions, min_time):
    ours, theirs = os.path.join(bench_dir, "bench_dynamics"), os.path.join(bench_dir, "bench_dynamics_pinocchio")
    if not os.path.isfile(theirs):
        print(f"(no {theirs}: configure with Pinocchio, PyPI's pin wheel, to compare in C++)\n")
        return
    times = {"dbm": {}, "pin": {}}
    for r in range(repetitions):  # in turns, the first one alternating
        order = [("dbm", ours), ("pin", theirs)] if r % 2 == 0 else [("pin", theirs), ("dbm", ours)]
        for side, path in order:
            for name, t in run_benchmark(path, min_time).items():
                times[side].setdefault(name, []).append(t)
    print(f"C++: bench_dynamics against bench_dynamics_pinocchio, {repetitions} repetitions in turns, "
          f"CPU µs per call")
    print_table([(label, times["dbm"][name], times["pin"][name]) for name, label in CPP_ROWS])


def mean_call_time(fn, loops):
    """CPU µs of one call of fn(i), i cycling over the samples."""
    start = time.process_time()
    for _ in range(loops):
        for i in range(SAMPLES):
            fn(i)
    return (time.process_time() - start) / (loops * SAMPLES) * 1e6


def compare_python(repetitions, loops):
    model = dynbal.Model.humanoid()
    data = model.data()
    rng = np.random.default_rng(0)
    qs = [model.random_configuration(i) for i in range(SAMPLES)]
    vs = [rng.normal(size=model.nv) for _ in range(SAMPLES)]
    as_ = [rng.normal(size=model.nv) for _ in range(SAMPLES)]
    frames = [model.frame_id(f) for f in FRAMES]

    pmodel = pin.buildModelFromUrdf(humanoid_urdf_path(), pin.JointModelFreeFlyer())
    pdata = pmodel.createData()
    assert pmodel.nv == model.nv and list(pmodel.names)[1:] == model.joint_names, "joint order differs"
    pframes = [pmodel.getFrameId(f) for f in FRAMES]
    lwa = pin.LOCAL_WORLD_ALIGNED
    zero = np.zeros(model.nv)

    def dbm_tick(i):
        dynbal.compute_all_terms(model, data, qs[i], vs[i])
        out = [data.H, data.nle, data.com_jacobian, data.com_acceleration_bias]
        for f in frames:
            out.append(dynbal.get_frame_jacobian(model, data, f))
            out.append(dynbal.get_frame_acceleration_bias(model, data, f))
        return out

    def dbm_tick_one_shot(i):  # before the get_* readers: every frame call reran forward kinematics
        dynbal.compute_all_terms(model, data, qs[i], vs[i])
        out = [data.H, data.nle, data.com_jacobian, data.com_acceleration_bias]
        for f in frames:
            out.append(dynbal.compute_frame_jacobian(model, data, qs[i], f))
            out.append(dynbal.compute_frame_acceleration_bias(model, data, qs[i], vs[i], f))
        return out

    def pin_tick(i):
        pin.computeAllTerms(pmodel, pdata, qs[i], vs[i])
        out = []
        for f in pframes:
            out.append(pin.getFrameJacobian(pmodel, pdata, f, lwa))
            out.append(pin.getFrameClassicalAcceleration(pmodel, pdata, f, lwa).vector)
        pin.centerOfMass(pmodel, pdata, pin.KinematicLevel.ACCELERATION, False)
        return [pdata.M, pdata.nle, pdata.Jcom, pdata.acom[0]] + out

    def dbm_frame_jacobians(i):
        dynbal.forward_kinematics(model, data, qs[i])
        return [dynbal.get_frame_jacobian(model, data, f) for f in frames]

    def pin_frame_jacobians(i):
        pin.computeJointJacobians(pmodel, pdata, qs[i])
        return [pin.getFrameJacobian(pmodel, pdata, f, lwa) for f in pframes]

    # Both libraries agree on the tick before it is timed.
    ours, theirs = dbm_tick(0), pin_tick(0)
    theirs[0] = np.triu(theirs[0]) + np.triu(theirs[0], 1).T  # Pinocchio fills the upper triangle of M
    for k, (a, b) in enumerate(zip(ours, theirs)):
        assert np.allclose(a, b, atol=1e-9), f"tick output {k} differs"
    assert all(np.array_equal(a, b) for a, b in zip(dbm_tick(1), dbm_tick_one_shot(1)))

    rows = [  # (label, dynbal, Pinocchio)
        ("tick: compute_all_terms + get_* (pin: computeAllTerms + get*)", dbm_tick, pin_tick),
        ("tick: compute_all_terms + one-shot compute_frame_*", dbm_tick_one_shot, pin_tick),
        ("compute_all_terms", lambda i: dynbal.compute_all_terms(model, data, qs[i], vs[i]),
         lambda i: pin.computeAllTerms(pmodel, pdata, qs[i], vs[i])),
        ("crba (H)", lambda i: dynbal.crba(model, data, qs[i]), lambda i: pin.crba(pmodel, pdata, qs[i])),
        ("nonlinear effects (h0)", lambda i: dynbal.nonlinear_effects(model, data, qs[i], vs[i]),
         lambda i: pin.nonLinearEffects(pmodel, pdata, qs[i], vs[i])),
        ("rnea", lambda i: dynbal.rnea(model, data, qs[i], vs[i], as_[i]),
         lambda i: pin.rnea(pmodel, pdata, qs[i], vs[i], as_[i])),
        ("forward kinematics (q, v)", lambda i: dynbal.forward_kinematics(model, data, qs[i], vs[i]),
         lambda i: pin.forwardKinematics(pmodel, pdata, qs[i], vs[i], zero)),
        ("forward kinematics (q) + 4 frame Jacobians", dbm_frame_jacobians, pin_frame_jacobians),
        ("CoM Jacobian", lambda i: dynbal.compute_center_of_mass_jacobian(model, data, qs[i]),
         lambda i: pin.jacobianCenterOfMass(pmodel, pdata, qs[i])),
    ]
    times = {label: ([], []) for label, _, _ in rows}
    for r in range(repetitions):
        for label, ours, theirs in rows:
            pair = [(0, ours), (1, theirs)] if r % 2 == 0 else [(1, theirs), (0, ours)]
            for side, fn in pair:
                times[label][side].append(mean_call_time(fn, loops))
    print(f"Python: dynbal against Pinocchio's bindings, {repetitions} repetitions, CPU µs per call")
    print_table([(label, *times[label]) for label, _, _ in rows])


def print_table(rows):
    print("| operation | dbm median | Pinocchio median | dbm / Pinocchio | dbm worst | Pinocchio worst | "
          "dbm / Pinocchio, worst |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for label, ours, theirs in rows:
        m_ours, m_theirs = statistics.median(ours), statistics.median(theirs)
        w_ours, w_theirs = max(ours), max(theirs)
        print(f"| {label} | {m_ours:.2f} | {m_theirs:.2f} | {m_ours / m_theirs:.2f} | "
              f"{w_ours:.2f} | {w_theirs:.2f} | {w_ours / w_theirs:.2f} |")
    print()


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bench-dir", default=os.path.join(here, "..", "build", "release", "benchmarks"),
                        help="folder of bench_dynamics and bench_dynamics_pinocchio")
    parser.add_argument("--repetitions", type=int, default=15)
    parser.add_argument("--min-time", type=float, default=0.2, help="seconds per C++ benchmark and repetition")
    parser.add_argument("--loops", type=int, default=20, help="Python: passes over the 64 samples per timing")
    args = parser.parse_args()
    print(f"Built-in humanoid (nq = 34, nv = 33); Pinocchio {pin.__version__}; {datetime.date.today()}\n")
    compare_cpp(args.bench_dir, args.repetitions, args.min_time)
    compare_python(args.repetitions, args.loops)


if __name__ == "__main__":
    main()
