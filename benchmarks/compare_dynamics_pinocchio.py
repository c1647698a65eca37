#!/usr/bin/env python3
"""Time one control tick of the built-in humanoid in dbm (bench_dynamics) and in Pinocchio.

Both run in this one invocation on the same machine: the Google Benchmark executable for dbm's
C++ side, then Pinocchio (PyPI `pin`) through its Python bindings on the same model and the same
configurations (dynbal.random_configuration, seeds 0..63). The tick is: H, h0, the Jacobians and
J̇v of 4 contact frames, the CoM Jacobian and J̇_C v. Pinocchio does it with computeAllTerms, then
getFrameJacobian / getFrameClassicalAcceleration per frame, then centerOfMass at acceleration
level for J̇_C v. Medians over repetitions (the machine is shared and noisy). Pinocchio's numbers
include a small Python call overhead (reported on the "python call" row), so we also time
dynbal.compute_all_terms through Python for a like-for-like row.

Usage: PYTHONPATH=build/dev/python python benchmarks/compare_dynamics_pinocchio.py [--bench PATH]
"""
import argparse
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


def run_dbm(bench, repetitions):
    out = subprocess.run([bench, "--benchmark_format=json", f"--benchmark_repetitions={repetitions}",
                          "--benchmark_report_aggregates_only=true"], check=True, capture_output=True, text=True)
    medians = {}
    for entry in json.loads(out.stdout)["benchmarks"]:
        if entry.get("aggregate_name") == "median":
            scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3}[entry["time_unit"]]
            medians[entry["run_name"]] = entry["real_time"] * scale
    return medians


def median_time(fn, repetitions, loops=20):
    """Median over repetitions of the mean time (µs) of one call of fn(i), i cycling the samples."""
    times = []
    for _ in range(repetitions):
        start = time.perf_counter()
        for k in range(loops):
            for i in range(SAMPLES):
                fn(i)
        times.append((time.perf_counter() - start) / (loops * SAMPLES) * 1e6)
    return statistics.median(times)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bench", default=os.path.join(here, "..", "build", "dev", "benchmarks", "bench_dynamics"))
    parser.add_argument("--repetitions", type=int, default=15)
    args = parser.parse_args()

    model = dynbal.Model.humanoid()
    data = model.data()
    rng = np.random.default_rng(0)
    qs = [model.random_configuration(i) for i in range(SAMPLES)]
    vs = [rng.normal(size=model.nv) for _ in range(SAMPLES)]
    as_ = [rng.normal(size=model.nv) for _ in range(SAMPLES)]

    pmodel = pin.buildModelFromUrdf(humanoid_urdf_path(), pin.JointModelFreeFlyer())
    pdata = pmodel.createData()
    assert pmodel.nv == model.nv and list(pmodel.names)[1:] == model.joint_names, "joint order differs"
    frame_ids = [pmodel.getFrameId(f) for f in FRAMES]
    lwa = pin.LOCAL_WORLD_ALIGNED
    zero = np.zeros(model.nv)

    def pin_tick(i):
        pin.computeAllTerms(pmodel, pdata, qs[i], vs[i])
        for f in frame_ids:
            pin.getFrameJacobian(pmodel, pdata, f, lwa)
            pin.getFrameClassicalAcceleration(pmodel, pdata, f, lwa)
        pin.centerOfMass(pmodel, pdata, pin.KinematicLevel.ACCELERATION, False)

    # Sanity: both libraries agree on the tick's outputs before we time them.
    pin_tick(0)
    dynbal.compute_all_terms(model, data, qs[0], vs[0])
    H = np.triu(pdata.M) + np.triu(pdata.M, 1).T
    assert np.allclose(data.H, H, atol=1e-9) and np.allclose(data.nle, pdata.nle, atol=1e-9)
    assert np.allclose(data.com_acceleration_bias, pdata.acom[0], atol=1e-9)

    dbm = run_dbm(args.bench, args.repetitions)
    r = args.repetitions
    rows = [
        ("tick (H, h0, 4 x [J, J̇v], J_C, J̇_C v)", dbm["BM_Tick"], median_time(pin_tick, r)),
        ("computeAllTerms", dbm["BM_ComputeAllTerms"],
         median_time(lambda i: pin.computeAllTerms(pmodel, pdata, qs[i], vs[i]), r)),
        ("crba (H)", dbm["BM_Crba"], median_time(lambda i: pin.crba(pmodel, pdata, qs[i]), r)),
        ("nonlinear effects (h0)", dbm["BM_NonlinearEffects"],
         median_time(lambda i: pin.nonLinearEffects(pmodel, pdata, qs[i], vs[i]), r)),
        ("rnea", dbm["BM_Rnea"], median_time(lambda i: pin.rnea(pmodel, pdata, qs[i], vs[i], as_[i]), r)),
        ("forward kinematics (q, v)", dbm["BM_ForwardKinematicsWithVelocity"],
         median_time(lambda i: pin.forwardKinematics(pmodel, pdata, qs[i], vs[i]), r)),
        ("CoM Jacobian", dbm["BM_CenterOfMassJacobian"],
         median_time(lambda i: pin.jacobianCenterOfMass(pmodel, pdata, qs[i]), r)),
    ]
    python_dbm = median_time(lambda i: dynbal.compute_all_terms(model, data, qs[i], vs[i]), r)
    python_call = median_time(lambda i: pmodel.nq, r)

    print(f"Humanoid: nq = {model.nq}, nv = {model.nv}; medians of {r} repetitions, microseconds")
    print(f"{'quantity':44s} {'dbm (C++)':>10s} {'Pinocchio':>10s} {'dbm/pin':>8s}")
    for name, ours, theirs in rows:
        print(f"{name:44s} {ours:10.2f} {theirs:10.2f} {ours / theirs:8.2f}")
    print(f"{'computeAllTerms, both through Python':44s} {python_dbm:10.2f} {rows[1][2]:10.2f} "
          f"{python_dbm / rows[1][2]:8.2f}")
    print(f"(python call overhead of a trivial attribute read: {python_call:.2f} µs)")


if __name__ == "__main__":
    main()
