"""Verdicts of a contact analysis (issue 9): a mechanism is confirmed by the other
algorithm before it is given, friction coefficients up to 1e4 solve like any other,
and a rough interface does not slip. Block on block (bundled, N, m, Pa): the upper
block carries 5e5 Pa × 2 m and 2.2e5 Pa × 2 m on its top plus its weight
2500 × 9.81 × 2 m², so ΣN = 1,049,050 N and Σx_t = −440,000 N exactly."""

from pathlib import Path

import pytest

from contactlcp.analysis import solve
from contactlcp.io import loads

BASE = (Path(__file__).parents[2] / "examples" / "block_on_block.toml").read_text()
N_EXACT, T_EXACT = 5e5 * 2 + 2500 * 9.81 * 2, -2.2e5 * 2


def model(friction: str):
    return loads(BASE.replace("friction = 0.5", f"friction = {friction}"), "m").contact_model


@pytest.mark.parametrize("algorithm", ["compression", "load"])
@pytest.mark.parametrize("friction", ["5", "1e3", "1e4", '"rough"'])
def test_large_friction_and_rough_solve_without_slip(friction, algorithm):
    # before: f = 1e6 was a false mechanism, and the load algorithm failed from 3e3
    res = solve(model(friction), algorithm=algorithm, confirm=False)
    assert res.status == "solved", res.message
    assert res.table.counts()["slip"] == 0
    assert res.table.x_n.sum() == pytest.approx(N_EXACT, rel=1e-12)
    assert res.table.x_t.sum() == pytest.approx(T_EXACT, rel=1e-12)


def test_the_two_algorithms_agree_at_a_large_coefficient():
    a = solve(model("1e4"), algorithm="compression", confirm=False)
    b = solve(model("1e4"), algorithm="load", confirm=False)
    assert abs(a.table.x_n - b.table.x_n).max() <= 1e-9 * N_EXACT
    assert abs(a.table.x_t - b.table.x_t).max() <= 1e-9 * N_EXACT


@pytest.mark.parametrize("algorithm", ["compression", "load"])
def test_a_mechanism_is_confirmed_by_the_other_algorithm(algorithm):
    # the push 0.44 MN against f (W + V) = 0.1 × 1.049 MN: the block slides
    res = solve(model("0.1"), algorithm=algorithm)
    assert res.status == "mechanism"
    assert res.confirmed_by == ("load" if algorithm == "compression" else "compression")
    assert "slides along +x" in res.message and "Confirmed by" in res.message


def test_rough_just_short_of_tipping_solves():
    # the push 0.99 × the pressure: with f = 1e6 the rows of the friction reserves were
    # too close to the normal rows and the path ended on a degenerate ray, which was
    # reported as a mechanism of a block fixed at its base ("pairs involved: none")
    text = BASE.replace("friction = 0.5", 'friction = "rough"').replace(
        "shear = -2.2e5", "shear = -4.95e5")
    for algorithm in ("compression", "load"):
        res = solve(loads(text, "m").contact_model, algorithm=algorithm)
        assert res.status == "solved", res.message
        assert res.table.counts()["slip"] == 0
        assert res.table.x_t.sum() == pytest.approx(-4.95e5 * 2, rel=1e-12)


BEAM_ON_BASE = """
title = "beam lying on a rigid base at every node (units N, m, Pa)"
[materials.steel]
E = 1.55e6
density = {density}
[[bodies]]
name = "beam"
material = "steel"
element = "beam"
area = 0.0168
inertia = 3.9e-7
mesh = {{ line = {{ from = [0.0, 0.0], to = [1.06, 0.0], n = {n} }} }}
[[loads]]
type = "gravity"
[[loads]]
type = "beam"
body = "beam"
axes = "global"
qy = [-1.49e7, -1.32e7]
[[loads]]
type = "nodal"
body = "beam"
nodes = "end"
fx = {fx}
[[interfaces]]
name = "bed"
a = {{ body = "beam", nodes = {nodes} }}
normal = [0.0, 1.0]
friction = 0.56
"""


@pytest.mark.parametrize("algorithm", ["compression", "load"])
@pytest.mark.parametrize("n,density,fx", [(43, 1.48e8, 65893.75), (8, 0.0, 1e3)])
def test_a_beam_held_at_every_node_that_does_not_move_is_solved(n, density, fx, algorithm):
    """Every node of a free beam rests on a rigid base and sticks: it moves by exactly
    nothing, and its gaps are round-off of zero (−8e-34 m). Before, the displacement
    scale of the checks was that round-off too, the gaps were "penetration 1.0" of it,
    and a correct answer was reported as failed (fuzz seed 22, case 180)."""
    text = BEAM_ON_BASE.format(n=n, density=density, fx=fx, nodes=list(range(n + 1)))
    res = solve(loads(text, "beam.toml").contact_model, algorithm=algorithm)
    assert res.status == "solved", res.message
    weight = density * 9.81 * 0.0168 * 1.06
    q = 0.5 * (1.49e7 + 1.32e7) * 1.06
    assert res.table.x_n.sum() == pytest.approx(weight + q, rel=1e-12)
    assert res.table.x_t.sum() == pytest.approx(-fx, rel=1e-12)
    assert res.table.counts()["stick"] == n + 1
    assert max(res.checks["penetration"], res.checks["complementarity"]) <= 1e-12
