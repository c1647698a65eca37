"""`dynbal plan slope|ramp -o DIR`, run in-process through dynbal.cli.main."""
import json

from dynbal import cli


def run(capsys, *argv):
    code = cli.main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_plan_slope_writes_the_plan(capsys, tmp_path):
    code, out, err = run(capsys, "plan", "slope", "-o", str(tmp_path), "--steps", "3", "--no-png")
    assert code == 0, err
    plan = json.loads((tmp_path / "plan.json").read_text())
    assert plan["complete"] and [s["limb"] for s in plan["steps"]] == [
        "right_hand_contact", "right_hand_contact", "left_hand_contact"]
    assert plan["steps"][1]["reordered"] is True
    assert "reordered: left_hand_contact cannot be lifted" in out
    assert "[" in err and "3/3" in err  # the progress bar
    assert not list(tmp_path.glob("*.png"))


def test_plan_ramp_writes_a_picture_per_step(capsys, tmp_path):
    code, out, _ = run(capsys, "plan", "ramp", "-o", str(tmp_path / "ramp"), "-q", "--dpi", "40")
    assert code == 0
    plan = json.loads((tmp_path / "ramp" / "plan.json").read_text())
    pictures = sorted((tmp_path / "ramp").glob("step_*.png"))
    assert len(pictures) == len(plan["steps"]) + 1  # the start and each step
    assert all(p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for p in pictures)
    assert "wrote" in out


def test_plan_bad_options(capsys, tmp_path):
    code, _, err = run(capsys, "plan", "hill", "-o", str(tmp_path))
    assert code == 2 and "invalid choice" in err
    code, _, err = run(capsys, "plan", "slope", "-o", str(tmp_path), "--steps", "-1")
    assert code == 2 and "--steps" in err
    code, _, err = run(capsys, "plan", "ramp", "-o", str(tmp_path), "--patch-mu", "0.3")
    assert code == 2 and "slope scene only" in err
    code, _, err = run(capsys, "plan", "slope", "-o", str(tmp_path), "--patch-mu", "0", "--no-png")
    assert code == 2 and "patch_mu" in err
