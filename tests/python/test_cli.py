"""The `dynbal` command line, run in-process through dynbal.cli.main."""
import csv
import json
import re
import struct

import numpy as np
import pytest

import dynbal
from dynbal import cli, feet, heatmap


def run(capsys, *argv):
    code = cli.main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_dbm_default_prints_the_rectangle(capsys):
    code, out, _ = run(capsys, "dbm")
    assert code == 0
    assert "Z: 16 rows" in out
    # the printed matrix holds one numbered line per row, 6 numbers each
    lines = [l for l in out.splitlines() if re.match(r"^\s*\d+\s+-?\d", l)]
    assert len(lines) == 16 and all(len(l.split()) == 7 for l in lines)
    expected = dynbal.balance_matrix(dynbal.SurfaceContact(feet.RECTANGLE, dynbal.FrictionCone(0.5, 4))).Z
    printed = np.array([[float(v) for v in l.split()[1:]] for l in lines])
    np.testing.assert_allclose(printed, expected, atol=1e-6)


@pytest.mark.parametrize("argv, contact", [
    (["--foot", "pentagon", "--faces", "6", "--orientation", "B"],
     lambda: dynbal.SurfaceContact(feet.PENTAGON, dynbal.FrictionCone(0.5, 6, orientation="B"))),
    (["--rect", "0.2", "0.08", "--mu", "0.8", "--faces", "8", "--backend", "cgal"],
     lambda: dynbal.SurfaceContact(feet.rectangle(0.2, 0.08), dynbal.FrictionCone(0.8, 8))),
    (["--vertices", "0.1,0;0,0.1;-0.1,-0.05", "--phase", "0.3", "--reference", "0,0.01,0.02"],
     lambda: dynbal.SurfaceContact([[0.1, 0], [0, 0.1], [-0.1, -0.05]],
                                   dynbal.FrictionCone(0.5, 4, phase=0.3), reference=[0, 0.01, 0.02])),
    (["--kind", "line", "--vertices", "0.1,0.05;0.1,-0.05"],
     lambda: dynbal.LineContact([[0.1, 0.05], [0.1, -0.05]], dynbal.FrictionCone(0.5, 4))),
    (["--kind", "point", "--faces", "5"],
     lambda: dynbal.PointContact(dynbal.FrictionCone(0.5, 5))),
])
def test_dbm_json_matches_balance_matrix(argv, contact, tmp_path, capsys):
    path = tmp_path / "z.json"
    code, out, _ = run(capsys, "dbm", *argv, "--json", str(path))
    assert code == 0 and f"wrote {path}" in out
    data = json.loads(path.read_text())
    d = dynbal.balance_matrix(contact(), backend="cgal" if "cgal" in argv else "qhull")
    assert data["backend"] == ("cgal" if "cgal" in argv else "qhull")
    assert data["rows"] == len(d.Z) == len(data["Z"])
    np.testing.assert_allclose(np.array(data["Z"]).reshape(-1, 6), d.Z, atol=1e-15)
    np.testing.assert_allclose(np.array(data["E"]).reshape(-1, 6), d.E, atol=1e-15)


def test_dbm_csv_by_extension(tmp_path, capsys):
    path = tmp_path / "z.csv"
    code, _, _ = run(capsys, "dbm", "--kind", "line", "--faces", "6", "-o", str(path), "-q")
    assert code == 0
    with open(path) as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["type", "Fx", "Fy", "Fz", "Mx", "My", "Mz"]
    # from a sole, --kind line is its front edge: the two vertices furthest forward
    line = dynbal.LineContact([[0.11, 0.05], [0.11, -0.05]], dynbal.FrictionCone(0.5, 6))
    d = dynbal.balance_matrix(line)
    Z = np.array([[float(v) for v in r[1:]] for r in rows[1:] if r[0] == "Z"])
    E = np.array([[float(v) for v in r[1:]] for r in rows[1:] if r[0] == "E"])
    np.testing.assert_array_equal(Z, d.Z)  # repr() round-trips doubles exactly
    np.testing.assert_array_equal(E, d.E)


def test_table_matches_table1(tmp_path, capsys):
    path = tmp_path / "t.json"
    code, out, err = run(capsys, "table", "--json", str(path))
    assert code == 0
    row4 = next(l.split() for l in out.splitlines() if l.split()[:1] == ["4"])
    assert row4[1:5] == ["63.7", "70.7", "16", "32"]
    assert "m = 12" in err  # progress goes to stderr
    assert "all equal" in out
    data = json.loads(path.read_text())["rows"]
    assert [e["faces"] for e in data] == list(range(4, 13))
    for e in data:
        for foot, verts in (("rectangle", feet.RECTANGLE), ("pentagon", feet.PENTAGON)):
            for o in "AB":
                cone = dynbal.FrictionCone(0.5, e["faces"], orientation=o)
                want = len(dynbal.balance_matrix(dynbal.SurfaceContact(verts, cone)).Z)
                assert e[f"{foot}_{o}_rows"] == want
                assert e[f"{foot}_{o}_ms"] > 0
    assert (data[8]["rectangle_A_rows"], data[8]["rectangle_B_rows"]) == (240, 328)


def png_size(path):
    head = path.read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n" and head[12:16] == b"IHDR"
    return struct.unpack(">II", head[16:24])


def test_heatmap_writes_a_png(tmp_path, capsys):
    path = tmp_path / "fig4.png"
    code, out, _ = run(capsys, "heatmap", "-o", str(path), "--grid", "40", "20", "--dpi", "60")
    assert code == 0 and path.exists()
    w, h = png_size(path)
    assert 500 < w < 1500 and 300 < h < 900 and w > h  # a wide 3 x 3 grid


def test_heatmap_data_is_the_yaw_range():
    xs, ys, up = heatmap.heatmap_data(8, (0.5, 0.0), nx=12, ny=6)
    assert up.shape == (6, 12) and np.all(np.isfinite(up))
    d = dynbal.balance_matrix(dynbal.SurfaceContact(feet.RECTANGLE, dynbal.FrictionCone(0.9, 8)))
    _, hi = dynbal.yaw_torque_range(d, np.array([[xs[3], ys[2]]]), tangential_force=[0.5, 0])
    assert up[2, 3] == pytest.approx(hi[0], abs=1e-12)
    assert xs.min() > -0.11 and xs.max() < 0.11 and ys.min() > -0.05 and ys.max() < 0.05


@pytest.mark.parametrize("argv", [
    ["dbm", "--mu", "-1"],
    ["dbm", "--mu", "nan"],
    ["dbm", "--faces", "2"],
    ["dbm", "--faces", "four"],
    ["dbm", "--orientation", "C"],
    ["dbm", "--vertices", "0,0;1,1;2,2"],
    ["dbm", "--vertices", "0,0;1"],
    ["dbm", "--kind", "line", "--vertices", "0,0;1,0;2,1"],
    ["dbm", "--rect", "0.2", "-0.1"],
    ["dbm", "--backend", "lrs"],
    ["dbm", "--reference", "0,0"],
    ["dbm", "-o", "z.txt"],
    ["dbm", "--rect", "0.2", "0.1", "--foot", "pentagon"],
    ["table", "--mu", "0"],
    ["heatmap", "-o", "fig.jpg"],
    ["heatmap", "--grid", "1", "5"],
    ["frobnicate"],
])
def test_bad_options_exit_2_with_one_line(argv, capsys):
    code, out, err = run(capsys, *argv)
    assert code == 2
    assert err.count("\n") == 1 and err.startswith("dynbal: error: ")
    assert "Traceback" not in err


def test_no_command_prints_help(capsys):
    code, out, _ = run(capsys)
    assert code == 0 and "heatmap" in out and "table" in out
