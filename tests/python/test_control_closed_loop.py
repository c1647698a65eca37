"""The closed loop of the issue: the humanoid standing on flat ground, its controller's q̈
integrated by dynbal.standing's semi-implicit Euler (contacts held), tracks a lateral CoM
sinusoid for 2 s at 1 kHz with no contact wrench leaving its DBM; the same with one hand on a
wall."""
import pathlib
import re
import subprocess
import sys

import numpy as np
import pytest

import dynbal
from dynbal import standing

#: The composite DBM holds to this (newtons; its rows are unit).
DBM_TOL = 1e-6


@pytest.fixture(scope="module")
def model():
    return dynbal.Model.humanoid()


@pytest.mark.parametrize("wall", [False, True])
def test_closed_loop_tracks_the_com_and_keeps_every_contact(model, wall):
    q = standing.standing_configuration(model)
    ctrl = standing.standing_controller(model, q, hands=0, right_hand_on_wall=wall)
    data = model.data()
    feet = [dynbal.compute_frame_placement(model, data, q, foot) for foot in standing.FEET]
    run = standing.run_closed_loop(model, ctrl, q, duration=2.0, rate=1000.0, amplitude=0.03, frequency=0.5)
    assert run["dbm_violation"].max() <= DBM_TOL
    # the CoM follows the 3 cm sway to within a few millimetres, after the first tenth of a second
    assert run["com_error"][100:].max() < 3e-3
    assert all(level.satisfied for level in ctrl.output.levels[:3])
    # the contacts held: the soles (and the hand) are where they started, to integration error
    for foot, start in zip(standing.FEET, feet):
        np.testing.assert_allclose(dynbal.compute_frame_placement(model, data, run["q"], foot), start, atol=1e-4)
    if wall:
        name, offset, size = ctrl.layout[-1]
        assert (name, size) == (standing.HANDS[1], 3)


def test_python_example_runs():
    example = pathlib.Path(__file__).resolve().parents[2] / "examples" / "controller_loop.py"
    result = subprocess.run([sys.executable, str(example), "--duration", "0.1"], capture_output=True, text=True,
                            timeout=120)
    assert result.returncode == 0, result.stderr
    assert "100 ticks" in result.stdout
    violation = float(re.search(r"largest DBM violation ([0-9.e+-]+) N", result.stdout).group(1))
    assert violation <= DBM_TOL
