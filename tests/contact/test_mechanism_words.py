"""A mechanism said as one (issue 21, item 5): every ray a user can cause is read as the
motion of each body relative to its contacts, in the engineer's words, for both
algorithms and inside a closed stage of a load history.

The family: a concrete block 2 m × 1 m (2500 kg/m³, W = 2 · 2500 · 9.81 = 49,050 N per
metre) on a rigid base, loaded on its top (pressure p and shear s over 2 m); a steel
wheel of radius 0.5 m on a brake (one point contact, f = 0.3), held at its axle in x,
pressed by N = 1e5 N at the axle and twisted by a force F at its top. By hand:

* pulled (p = −5e5 Pa: 1e6 N up against W): it lifts off, every pair opens; staged, at
  the pull factor t = W / 1e6 = 0.04905;
* pushed off its edge (rough, s = 6e5 Pa): about its toe (2, 0) the push 2 s · 1 m
  overturns P · 1 m with P = 2 p + W = 1,049,050 N at s = 524,525 Pa: staged, t = 0.874208;
* pushed with f = 0.1: it slides along +x at 2 s = 0.1 P: staged, t = 0.23842;
* frictionless on the base, against a frictionless wall at x = 0, pushed away from it:
  it slides along +x at any push (staged, t = 0), the wall's pairs open;
* twisted: F R > f N R at F = 3e4 N: it rotates about its axle (0, 0.5); staged, t = 0.75.

And a column (0.5 m × 2 m, W_c = 24,525 N) on a footing on a base, pulled by 1e5 Pa on
its 0.5 m top: it lifts off the footing at the pull factor W_c / 50,000 = 0.4905; as a
stage it ended "failed" (exit code 3: "the free tangential motion of open pair pair 10
… cannot be made basic"), now a mechanism with exit code 2.
"""

import json
from pathlib import Path

import pytest

from contactlcp.analysis import solve
from contactlcp.cli import main
from contactlcp.io import loads

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"

BLOCK = """
[materials.c]
E = 30.0e9
nu = 0.2
density = 2500.0
[[bodies]]
name = "block"
material = "c"
plane = "strain"
mesh = {{ rectangle = {{ x = [0.0, 2.0], y = [0.0, 1.0], n = [8, 4] }} }}
[[loads]]
case = "weight"
type = "gravity"
g = [0.0, -9.81]
[[loads]]
case = "press"
type = "edge"
body = "block"
edges = "top"
pressure = {pressure}
[[loads]]
case = "push"
type = "edge"
body = "block"
edges = "top"
shear = {shear}
[[interfaces]]
name = "base"
a = {{ body = "block", nodes = "bottom" }}
base_point = [0.0, 0.0]
normal = [0.0, 1.0]
friction = {friction}
{wall}
"""
WALL = """
[[interfaces]]
name = "wall"
a = { body = "block", nodes = { box = [-1e-9, 1e-9, 0.1, inf] } }
base_point = [0.0, 0.0]
normal = [1.0, 0.0]
friction = 0.0
"""
WHEEL = """
[materials.steel]
E = 200.0e9
nu = 0.3
[[bodies]]
name = "wheel"
material = "steel"
plane = "strain"
mesh = { disk = { centre = [0.0, 0.5], radius = 0.5, n = 16 } }
[[supports]]
body = "wheel"
nodes = { near = [0.0, 0.5] }
dofs = "u"
[[loads]]
case = "press"
type = "nodal"
body = "wheel"
nodes = { near = [0.0, 0.5] }
fy = -1.0e5
[[loads]]
case = "push"
type = "nodal"
body = "wheel"
nodes = { near = [0.0, 1.0] }
fx = 4.0e4
[[interfaces]]
name = "brake"
a = { body = "wheel", nodes = { near = [0.0, 0.0] } }
base_point = [0.0, 0.0]
normal = [0.0, 1.0]
friction = 0.3
"""

BASE_PAIRS = ", ".join(f"pair {i} (base, x = {x:g}, y = 0)" for i, x in
                       enumerate([0, 0.25, 0.5, 0.75, 1, 1.25]))
#: model, the words, the pairs said to open / slide, the stage factor of the mechanism
FAMILY = {
    "pull": (BLOCK.format(pressure=-5e5, shear=0.0, friction=0.5, wall=""),
             "body 'block' lifts off (moves along +y): nothing holds it against the pull",
             f"pairs that open: {BASE_PAIRS} and 3 more.", 49050 / 1e6),
    "tip": (BLOCK.format(pressure=5e5, shear=-6e5, friction='"rough"', wall=""),
            "body 'block' tips about its edge at (2, 0): nothing holds it against the "
            "overturning moment", f"pairs that open: {BASE_PAIRS} and 2 more.",
            (2 * 5e5 + 49050) / 2 / 6e5),
    "slide": (BLOCK.format(pressure=5e5, shear=-2.2e5, friction=0.1, wall=""),
              "body 'block' slides along +x", f"pairs that slide: {BASE_PAIRS} and 3 more.",
              0.1 * (2 * 5e5 + 49050) / (2 * 2.2e5)),
    "frictionless": (BLOCK.format(pressure=5e5, shear=-2.2e5, friction=0.0, wall=WALL),
                     "body 'block' slides along +x",
                     "pairs that open: pair 9 (wall, x = 0, y = 0.25), pair 10 (wall, x = 0, "
                     "y = 0.5), pair 11 (wall, x = 0, y = 0.75), pair 12 (wall, x = 0, "
                     f"y = 1); pairs that slide: {BASE_PAIRS} and 3 more.", 0.0),
    "twist": (WHEEL, "body 'wheel' rotates about (0, 0.5), clockwise",
              "pairs that slide: pair 0 (brake, x = ", 0.3 * 1e5 / 4e4),
}
STAGES = """
[[stages]]
name = "press"
factors = { %s }
[[stages]]
name = "push"
factors = { %s }
"""


def single_shot(text: str):
    """Every case at factor 1, as one solve."""
    return loads(text.replace("case = ", "# case = "), "family.toml").contact_model


def staged(kind: str, text: str):
    """Weight and pressure first, then the push (the pull: the pressure, which pulls)."""
    first = "press = 1.0" if kind == "twist" else "weight = 1.0"
    second = "press = 1.0, push = 0.0" if kind == "pull" else "push = 1.0"
    if kind not in ("pull", "twist"):
        first += ", press = 1.0"
    return loads(text + STAGES % (first, second), "family.toml").contact_model


@pytest.mark.parametrize("algorithm", ["compression", "load"])
@pytest.mark.parametrize("kind", list(FAMILY))
def test_each_mechanism_of_the_family_is_said_as_one(kind, algorithm):
    text, words, pairs, _ = FAMILY[kind]
    res = solve(single_shot(text), algorithm=algorithm)
    assert res.status == "mechanism", res.message
    assert f": {words}; {pairs}" in res.message, res.message
    assert res.mechanism.description == words


@pytest.mark.parametrize("kind", list(FAMILY))
def test_each_mechanism_inside_a_closed_stage_has_the_same_words(kind):
    text, words, pairs, t = FAMILY[kind]
    history = solve(staged(kind, text))
    assert history.status == "mechanism", history.message
    last = history.stages[-1]
    assert last.status == "mechanism" and not last.stage.open_ended
    assert last.limit == pytest.approx(t, rel=1e-9, abs=1e-12)
    assert last.mechanism.description == words
    assert f"a mechanism forms at t = {t:.6g} " in last.message
    assert f": {words}; {pairs}" in last.message, last.message


def test_a_pull_opens_every_pair_even_where_the_ray_keeps_a_corner():
    # Lemke's ray of the pulled block (shear towards +x) turns it about its toe (2, 0),
    # that pair staying in touch; the loads pull it off every pair: it lifts off
    text = BLOCK.format(pressure=-5e5, shear=-2.2e5, friction=0.5, wall="")
    for algorithm in ("compression", "load"):
        res = solve(single_shot(text), algorithm=algorithm)
        mech = res.mechanism
        assert mech.description == ("body 'block' lifts off (moves along +y): nothing holds "
                                    "it against the pull")
        assert mech.opening.tolist() == list(range(9)) and not mech.sliding.size
        ux, uy, rotation = mech.bodies["block"]
        assert ux == 0.0 and rotation == 0.0 and uy > 0


COLUMN = """
title = "column on a footing on a base, pulled up"
[materials.concrete]
E = 30.0e9
nu = 0.2
density = 2500.0
[[bodies]]
name = "base"
material = "concrete"
plane = "strain"
mesh = { rectangle = { x = [-2.0, 2.0], y = [-1.0, 0.0], n = [16, 4] } }
[[bodies]]
name = "footing"
material = "concrete"
plane = "strain"
mesh = { rectangle = { x = [-1.0, 1.0], y = [0.0, 0.5], n = [8, 2] } }
[[bodies]]
name = "column"
material = "concrete"
plane = "strain"
mesh = { rectangle = { x = [-0.25, 0.25], y = [0.5, 2.5], n = [2, 8] } }
[[supports]]
body = "base"
nodes = "bottom"
dofs = "uv"
[[loads]]
case = "self-weight"
type = "gravity"
g = [0.0, -9.81]
[[loads]]
case = "pull"
type = "edge"
body = "column"
edges = "top"
pressure = -1.0e5
[[interfaces]]
name = "footing|base"
a = { body = "footing", nodes = "bottom" }
b = { body = "base", nodes = { segment = [[-1.0, 0.0], [1.0, 0.0]] } }
friction = 0.5
[[interfaces]]
name = "column|footing"
a = { body = "column", nodes = "bottom" }
b = { body = "footing", nodes = { segment = [[-0.25, 0.5], [0.25, 0.5]] } }
friction = 0.5
"""
COLUMN_STAGES = """
[[stages]]
name = "self-weight"
factors = { self-weight = 1.0 }
[[stages]]
name = "pull"
factors = { pull = 1.0 }
"""
COLUMN_WORDS = "body 'column' lifts off (moves along +y): nothing holds it against the pull"
COLUMN_PAIRS = ("pairs that open: pair 9 (column|footing, x = -0.25, y = 0.5), pair 10 "
                "(column|footing, x = 0, y = 0.5), pair 11 (column|footing, x = 0.25, y = 0.5)")


@pytest.mark.parametrize("algorithm", ["compression", "load"])
def test_a_column_pulled_off_its_footing_lifts_off(algorithm):
    res = solve(single_shot(COLUMN), algorithm=algorithm)
    assert res.status == "mechanism" and res.confirmed_by is not None
    assert f": {COLUMN_WORDS}; {COLUMN_PAIRS}." in res.message
    assert res.mechanism.moving == ["column"]


def test_a_stage_that_pulls_the_column_off_is_a_mechanism_exit_code_2(tmp_path, capsys):
    # before: "failed" (exit code 3) at t = 0.489468, where the middle pair opens and
    # the edges slip outwards: the free tangential motion of the open pair could not
    # be made basic (the edge pairs, both slipping, held nothing sideways)
    path = tmp_path / "column.toml"
    path.write_text(COLUMN + COLUMN_STAGES)
    assert main(["solve", str(path), "--out", str(tmp_path / "out"), "--no-figures"]) == 2
    out, err = capsys.readouterr()
    t = 2500 * 9.81 * 0.5 * 2.0 / (1e5 * 0.5)          # W_c / pull = 0.4905
    assert f"stage 2 ('pull'): a mechanism forms at t = {t:.6g} (pull = {t:.6g}, " \
           f"self-weight = 1): {COLUMN_WORDS}; {COLUMN_PAIRS}." in out
    assert (f"Mechanism in stage 2 ('pull') at t = {t:.4g} (pull 0 → {t:.6g}, "
            f"self-weight 1): {COLUMN_WORDS}\n") in out
    assert "load history 'mechanism' (exit code 2)" in err
    # the reading as numbers in summary.json
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    mech = summary["stages"][1]["mechanism"]
    assert mech["description"] == COLUMN_WORDS
    assert mech["motions"] == {"column": {"kind": "lifts_off", "direction": [0.0, 1.0],
                                          "point": None, "turn": 0, "opening": [9, 10, 11],
                                          "sliding": []}}
    assert mech["opening"] == [9, 10, 11] and mech["sliding"] == []


@pytest.mark.parametrize("algorithm", ["compression", "load"])
def test_the_footing_pulled_lifts_off_exit_code_2(algorithm, tmp_path, capsys):
    # examples/footing/footing.toml with its top pressure reversed: 600 kN up against
    # its weight 32,373 N (and the shear 150 kN towards +x): before, "body 'footing'
    # slides along +y and rotates clockwise" (the ray kept its toe in touch)
    text = (EXAMPLES / "footing" / "footing.toml").read_text()
    assert "pressure = 1.0e6" in text
    path = tmp_path / "footing_pulled.toml"
    path.write_text(text.replace("pressure = 1.0e6", "pressure = -1.0e6").replace(
        'path = "footing.msh"', f'path = "{(EXAMPLES / "footing" / "footing.msh").as_posix()}"'))
    assert main(["solve", str(path), "--algorithm", algorithm]) == 2
    out, err = capsys.readouterr()
    assert ("body 'footing' lifts off (moves along +y): nothing holds it against the pull; "
            "pairs that open: pair 0 (base, x = -1, y = 0), pair 1 (base, x = 1, y = 0), "
            "pair 2 (base, x = -0.95, y = 0)") in out
    assert "and 35 more. (Confirmed by the" in out
    assert "status 'mechanism' (exit code 2)" in err
