"""The bindings release the GIL in every call that does real work (README, "Threads"): two
Python threads finish a batch faster than one, and threads sharing one stateful object (Data,
MotionChecker, QPSolver) are serialised on it, so they get exactly the answers of one thread."""
import os
import threading
import time

import numpy as np
import pytest
from test_feasibility import flat_feet, random_stance
from test_feasibility_batch import random_demands

import dynbal
from dynbal.standing import standing_configuration, standing_controller

from conftest import random_contact


def run_threads(workers):
    """Wall time of running the callables on one thread each, started together."""
    barrier = threading.Barrier(len(workers) + 1)

    def run(work):
        barrier.wait()
        work()

    threads = [threading.Thread(target=run, args=(w,)) for w in workers]
    for t in threads:
        t.start()
    barrier.wait()
    start = time.perf_counter()
    for t in threads:
        t.join()
    return time.perf_counter() - start


def speedups(halves, cxx_batch, repeats=3, attempts=3):
    """(Python threads' speed-up, C++ workers' speed-up), each the best of `repeats` alternated
    runs: halves are two callables sharing a batch; cxx_batch(threads) runs a C++ batch call. On
    a machine shared with other jobs the load changes between runs: up to `attempts` measurements
    until the Python speed-up passes (or the C++ control shows no free core)."""
    for _ in range(attempts):
        one = two = cxx_one = cxx_two = np.inf
        for _ in range(repeats):
            one = min(one, run_threads([lambda: (halves[0](), halves[1]())]))
            two = min(two, run_threads(halves))
            cxx_one = min(cxx_one, run_threads([lambda: cxx_batch(1)]))
            cxx_two = min(cxx_two, run_threads([lambda: cxx_batch(2)]))
        if one / two > 1.2 or cxx_one / cxx_two < 1.3:
            break
    return one / two, cxx_one / cxx_two


def require_two_free_cores(cxx_speedup):
    # The control: C++ worker threads need no GIL; when even they do not scale, another
    # process holds the second core and no Python measurement can show anything.
    if cxx_speedup < 1.3:
        pytest.skip(f"no free second core now: C++ worker threads scale only x{cxx_speedup:.2f}")


needs_two_cores = pytest.mark.skipif((os.cpu_count() or 1) < 2, reason="needs 2 cores to show a speed-up")


@pytest.fixture(scope="module")
def model():
    return dynbal.Model.humanoid()


@needs_two_cores
def test_two_threads_tick_two_controllers_faster_than_one(model, rng):
    q0, v = standing_configuration(model), np.zeros(model.nv)
    ctrls = [standing_controller(model, q0) for _ in range(2)]
    halves = [lambda c=c: [c.compute(q0, v) for _ in range(60)] for c in ctrls]
    st, demands = flat_feet(), random_demands(rng, 3000)  # ~10 us each
    python, cxx = speedups(halves, lambda t: dynbal.check_motion_batch(st, 60.0, *demands, threads=t))
    require_two_free_cores(cxx)
    assert python > 1.2, f"2 Python threads ticking 2 controllers: x{python:.2f} (C++ workers: x{cxx:.2f})"


@needs_two_cores
def test_two_threads_compute_dbms_faster_than_one(rng):
    contacts = [random_contact(rng, "surface") for _ in range(60)]
    halves = [lambda part=part: [dynbal.balance_matrix(c) for c in part] for part in (contacts[:30], contacts[30:])]
    python, cxx = speedups(halves, lambda t: dynbal.balance_matrices(contacts, threads=t))
    require_two_free_cores(cxx)
    assert python > 1.2, f"2 Python threads computing DBMs: x{python:.2f} (C++ workers: x{cxx:.2f})"


def test_threads_sharing_one_object_get_one_threads_answers(model, rng):
    st = random_stance(rng)
    checker = dynbal.MotionChecker(st)
    demands = [dict(mass=50.0, com=[0.1 * i, 0.0, 0.8], com_acc=rng.normal(size=3)) for i in range(5)]
    solver = dynbal.QPSolver(4, 0, 3)
    H = np.eye(4) + 0.1
    C = rng.normal(size=(3, 4))
    data = model.data()
    qs = [model.random_configuration(seed=i) for i in range(5)]

    def answers():
        out = []
        for _ in range(20):
            out.append([checker.check(**d).margin for d in demands])
            out.append(solver.solve(H, np.ones(4), C=C, lower=-np.ones(3), upper=np.ones(3)).x.copy())
            out.append([dynbal.crba(model, data, q) for q in qs])
        return out

    expected = answers()
    results = [None, None]

    def run(i):
        results[i] = answers()

    run_threads([lambda: run(0), lambda: run(1)])
    for r in results:
        assert len(r) == len(expected)
        for a, b in zip(r, expected):
            np.testing.assert_allclose(np.asarray(a), np.asarray(b), rtol=1e-12, atol=1e-12)


def longest_pause_of_python(call):
    """(longest gap between iterations of a Python loop on this thread while `call` runs on
    another, duration of the call). A call that holds the GIL stops the loop for its duration; one
    that releases it leaves gaps of the scheduler's quanta, even on one loaded core."""
    done = threading.Event()
    span = {}

    def run():
        start = time.perf_counter()
        call()
        span["call"] = time.perf_counter() - start
        done.set()

    worker = threading.Thread(target=run)
    last, longest = time.perf_counter(), 0.0
    worker.start()
    while not done.is_set():
        now = time.perf_counter()
        longest, last = max(longest, now - last), now
    worker.join()
    return longest, span["call"]


def test_long_calls_leave_the_gil_to_other_threads(rng):
    contacts = [random_contact(rng, "surface") for _ in range(150)]
    st, demands = flat_feet(), random_demands(rng, 6000)
    for name, call in (
        ("balance_matrices", lambda: dynbal.balance_matrices(contacts, threads=1)),
        ("check_motion_batch", lambda: dynbal.check_motion_batch(st, 60.0, *demands, threads=1)),
    ):
        pause, duration = longest_pause_of_python(call)
        assert duration > 0.05, f"{name}: the call is too short to tell ({duration:.3f} s)"
        assert pause < 0.5 * duration, f"{name} held the GIL: Python paused {pause:.3f} s of {duration:.3f} s"
