"""The command line, run through its entry point."""

import csv
import json

import numpy as np
import pytest

import contactlcp as cl
from contactlcp import __version__
from contactlcp.cli import CSV_COLUMNS, main
from contactlcp.examples import three_plates


def test_demo_writes_results_equal_to_the_library(tmp_path, capsys):
    assert main(["demo", "--out", str(tmp_path)]) == 0
    printed = capsys.readouterr().out
    assert "both algorithms agree" in printed and "states identical" in printed
    assert "FAILED" not in printed
    ref = cl.solve(three_plates(), algorithm="load")
    with open(tmp_path / "contact_load.csv") as fh:
        reader = csv.DictReader(fh)
        assert reader.fieldnames == [h for _, h in CSV_COLUMNS]
        rows = list(reader)
    assert len(rows) == ref.pairs.m
    x_n = np.array([float(r["x_n [N]"]) for r in rows])
    assert np.allclose(x_n, ref.table.x_n, rtol=1e-11, atol=1e-9)
    assert [r["state"] for r in rows] == list(ref.table.state)
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["load"]["steps"] == ref.steps
    assert summary["compression"]["zones"] == ref.table.counts()
    assert summary["load"]["checks"]["equilibrium"] < 1e-8


def test_version(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0
    assert __version__ in capsys.readouterr().out


def test_no_command_is_bad_input(capsys):
    assert main([]) == 1
    assert "usage" in capsys.readouterr().out


RING = """\
title = "Ring saddle: a pressure on part of its inner arc"
[units]
force = "N"
length = "m"
[materials.steel]
E = 2.0e11
nu = 0.3
density = 7850.0
[[bodies]]
name = "ring"
material = "steel"
thickness = 0.02
mesh = { ring_sector = { centre = [0.0, 0.6], r_inner = 0.5, r_outer = 0.6, angle_from = 180.0, angle_to = 360.0, n = 18, n_wall = 2 } }
[[supports]]
body = "ring"
nodes = { near = [0.0, 0.0] }
dofs = "u"
[[loads]]
type = "edge"
body = "ring"
edges = { group = "inner", within = { box = [-0.26, 0.26, -inf, 0.2] } }
pressure = 2.4e6
[[loads]]
type = "gravity"
[[interfaces]]
name = "base"
a = { body = "ring", nodes = { group = "outer", within = { y = 0.0, tol = 0.2 } } }
base_point = [0.0, 0.0]
normal = [0.0, 1.0]
"""


def test_check_prints_each_load_beside_its_nominal_value(tmp_path, capsys):
    """Issue 21: the ring's inner arc within the box, 6 edges of 10° from -120° to -60°,
    carries p t × the chord 0.5 m = -24,000 N (tests/fem/test_selection.py); its weight
    is 7850 · 9.81 · the corner polygons' area 0.171912 m² · 0.02 m. With the box alone
    the outer arc's 4 edges in it push back: -4,299.6 N over a loaded length 0.941 m (+ 4 · 2 · 0.6 sin 5°), which
    the count and the length show at once."""
    path = tmp_path / "ring.toml"
    path.write_text(RING)
    assert main(["check", str(path)]) == 0
    out = capsys.readouterr().out.splitlines()
    k = out.index("  each load at factor 1, its resultant beside its nominal value by hand "
                  "(N; moment about the origin, N·m):")
    assert out[k + 1:k + 5] == [
        "    case 'default', load 1: edge load on body 'ring': pressure 2.4e+06 on 6 edges, "
        "loaded length 0.522934, thickness 0.02",
        "      resultant Fx  0  Fy -24000  M  0   nominal Fx  0  Fy -24000  M  0   ratio 1",
        "    case 'default', load 2: gravity on body 'ring': g (0, -9.81), density 7850, "
        "area 0.171912 (36 elements), thickness 0.02",
        "      resultant Fx  0  Fy -264.773  M  0   nominal Fx  0  Fy -264.773  M  0   "
        "ratio 1"]
    path.write_text(RING.replace('{ group = "inner", within = { box = [-0.26, 0.26, -inf, '
                                 '0.2] } }', "{ box = [-0.26, 0.26, -inf, 0.2] }"))
    assert main(["check", str(path)]) == 0
    out = capsys.readouterr().out.splitlines()
    k = next(i for i, line in enumerate(out) if "load 1: edge load" in line)
    assert out[k].endswith("pressure 2.4e+06 on 10 edges, loaded length 0.941282, "
                           "thickness 0.02")
    assert out[k + 1].startswith("      resultant Fx  0  Fy -4299.64  M  0   nominal "
                                 "Fx  0  Fy -4299.64  M  0   ratio 1")


def test_check_names_a_load_that_cancels_and_a_couple(tmp_path, capsys):
    """A whole ring: a pressure all round its inner circle has no resultant (no ratio);
    ±1 N at (∓0.6, 0) is a couple of -1.2 N·m, compared by its moment."""
    text = RING.replace('edges = { group = "inner", within = { box = [-0.26, 0.26, -inf, '
                        '0.2] } }', 'edges = "inner"').replace("centre = [0.0, 0.6]",
                                                              "centre = [0.0, 0.0]")
    text = text.replace("angle_from = 180.0, angle_to = 360.0", "angle_from = 0.0, "
                        "angle_to = 360.0").replace("nodes = { near = [0.0, 0.0] }",
                                                    'nodes = { near = [0.0, -0.6] }')
    text = text.replace('a = { body = "ring", nodes = { group = "outer", within = '
                        '{ y = 0.0, tol = 0.2 } } }\nbase_point = [0.0, 0.0]',
                        'a = { body = "ring", nodes = { group = "outer", within = '
                        '{ box = [-0.2, 0.2, -inf, -0.5] } } }\nbase_point = [0.0, -0.6]')
    text = text.replace('[[loads]]\ntype = "gravity"\n', '[[loads]]\ntype = "nodal"\n'
                        'body = "ring"\nnodes = { any = [{ near = [-0.6, 0.0] }, '
                        '{ near = [0.6, 0.0] }] }\nfy = [1.0, -1.0]\n')
    path = tmp_path / "ring.toml"
    path.write_text(text)
    assert main(["check", str(path)]) == 0
    out = capsys.readouterr().out.splitlines()
    k = next(i for i, line in enumerate(out) if "load 1: edge load" in line)
    assert out[k].endswith("pressure 2.4e+06 on 18 edges, loaded length 3.12567, "
                           "thickness 0.02")
    assert out[k + 1] == ("      resultant Fx  0  Fy  0  M  0   nominal Fx  0  Fy  0  M  0   "
                          "ratio – (the nominal value is zero)")
    assert out[k + 2] == ("    case 'default', load 2: nodal load on body 'ring': fy per node "
                          "at 2 nodes")
    assert out[k + 3] == ("      resultant Fx  0  Fy  0  M -1.2   nominal Fx  0  Fy  0  "
                          "M -1.2   ratio 1")
