"""`dynbal control`, run in-process through dynbal.cli.main (as test_cli.py does)."""
import re

import pytest

from dynbal import cli


def run(capsys, *argv):
    code = cli.main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def number(pattern, text):
    match = re.search(pattern, text)
    assert match, f"{pattern!r} not in {text!r}"
    return float(match.group(1))


@pytest.mark.parametrize("argv", [[], ["--hands", "1", "--wall", "--faces", "4"]])
def test_control_prints_tick_statistics(argv, capsys):
    code, out, err = run(capsys, "control", "--duration", "0.2", *argv)
    assert code == 0, err
    assert "200 ticks at 1000 Hz" in out
    median = number(r"tick \(C\+\+\): median ([0-9.]+) ms", out)
    p99 = number(r"tick \(C\+\+\): median [0-9.]+ ms, p99 ([0-9.]+) ms", out)
    worst = number(r"tick \(C\+\+\): median [0-9.]+ ms, p99 [0-9.]+ ms, max ([0-9.]+) ms", out)
    assert 0 < median <= p99 <= worst
    assert number(r"largest DBM violation: ([0-9.e+-]+) N", out) < 1e-6
    assert number(r"largest CoM tracking error: ([0-9.]+) mm", out) < 5.0
    if argv:
        assert "the right hand on a wall" in out and "the left hand on a support" in out


@pytest.mark.parametrize("argv", [
    ["control", "--duration", "0"],
    ["control", "--rate", "1"],
    ["control", "--amplitude", "0.5"],
    ["control", "--frequency", "nan"],
    ["control", "--hands", "3"],
    ["control", "--faces", "2"],
])
def test_control_bad_options_exit_2_with_one_line(argv, capsys):
    code, out, err = run(capsys, *argv)
    assert code == 2
    assert err.count("\n") == 1 and err.startswith("dynbal: error: ")
