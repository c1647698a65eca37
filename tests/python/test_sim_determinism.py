"""A closed loop in MuJoCo is repeatable bit for bit: the same short run (the standing humanoid shifting its
CoM and lifting its left sole's contact) gives the same qpos, qvel and tau twice in one process and in a second
process with one OpenBLAS thread. library_identity names the build that ran."""

import hashlib
import os
import subprocess
import sys

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

from dynbal.sim import loop as simloop  # noqa: E402

RUN = """
import hashlib, sys
import numpy as np
from dynbal.sim import loop as simloop

def run():
    loop = simloop.standing_loop(joint_limits=0.2)
    mo = simloop.Motions(loop)
    right = loop.site_placement("right_sole")
    c = np.array(loop.com.target)
    mo.move_com(np.array([right[0, 3], right[1, 3], c[2]]), 0.12)
    T = loop.site_placement("left_sole")
    loop.remove_contact("left_sole")
    loop.start_swing("left_sole", lambda t: (T[:3, :3], T[:3, 3] + [0, 0, 0.005], np.zeros(6), np.zeros(6)))
    loop.run(0.06)
    a = loop.recorder.arrays()
    return {k: a[k] for k in ("qpos", "qvel", "tau")}

def digest(a):
    return hashlib.sha256(b"".join(np.ascontiguousarray(a[k]).tobytes() for k in sorted(a))).hexdigest()
"""
namespace = {}
exec(RUN, namespace)


def test_two_runs_in_one_process_are_bit_identical():
    first, second = namespace["run"](), namespace["run"]()
    assert first["tau"].shape == (90, 27)  # 0.18 s at 2 ms
    assert np.all(np.isfinite(first["tau"]))
    for k in first:
        assert first[k].tobytes() == second[k].tobytes(), k
    # the run does something: the CoM shift and the lift move the joints
    assert np.abs(first["qpos"][-1] - first["qpos"][0]).max() > 1e-3


def test_another_process_with_one_blas_thread_gives_the_same_bits():
    here = namespace["digest"](namespace["run"]())
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
    package_root = os.path.dirname(os.path.dirname(os.path.dirname(simloop.__file__)))
    env["PYTHONPATH"] = os.pathsep.join([package_root, env.get("PYTHONPATH", "")])
    code = RUN + "\nprint(digest(run()))\n"
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120, check=True)
    assert out.stdout.strip() == here


def test_library_identity_names_the_loaded_extension():
    ident = simloop.library_identity()
    ext = simloop.core.__file__
    with open(ext, "rb") as fh:
        assert ident[ext] == hashlib.sha256(fh.read()).hexdigest()[:16]
    assert all(len(v) == 16 for v in ident.values())
