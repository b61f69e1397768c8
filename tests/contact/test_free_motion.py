"""A body its contacts hold against some rigid motions only (issue 27): a disk resting on
one contact point of a rigid flat, no support, can roll about that point at no cost. The
forces are the answer; the displacement takes the least such motion (for a symmetric
disk and load: the symmetric one) and a warning names the motion."""

import numpy as np
import pytest

from contactlcp.io.model_file import loads

DISK = """
title = "disk on a rigid flat under self-weight, no support"
[units]
force = "N"
length = "m"
stress = "Pa"
[materials.steel]
E = 2.0e11
nu = 0.3
density = 7850.0
[[bodies]]
name = "disk"
material = "steel"
plane = "strain"
mesh = { disk = { centre = [0.0, 0.05], radius = 0.05, n = 16 } }
[[loads]]
type = "gravity"
[[interfaces]]
name = "base"
a = { body = "disk", nodes = { box = [-1.0, 1.0, -1.0, 0.01] } }
base_point = [0.0, 0.0]
normal = [0.0, 1.0]
friction = 0.5
"""


def axis_ux(res) -> tuple[np.ndarray, float]:
    X = res.solution.system.dofs.coords
    U = res.solution.u.reshape(-1, 2)
    on_axis = np.abs(X[:, 0]) < 1e-12
    return U[on_axis, 0], float(np.abs(U[:, 1]).max())


@pytest.mark.parametrize("algorithm", ["compression", "load"])
def test_a_disk_on_one_contact_point_does_not_roll(algorithm):
    res = loads(DISK).solve(algorithm=algorithm)
    assert res.status == "solved"
    ux, uy = axis_ux(res)
    # before: ux = −2.98e-8 × y on the axis (a rolling rotation of 3e-8 rad, 0.6 of uy)
    assert np.abs(ux).max() < 1e-9 * uy
    weight = -res.solution.system.f.reshape(-1, 2)[:, 1].sum()   # ρ g × the mesh's area
    assert weight == pytest.approx(7850.0 * 9.81 * np.pi * 0.05 ** 2, rel=0.03)
    assert res.table.x_n.sum() == pytest.approx(weight, rel=1e-9)
    assert res.checks_pass
    rolls = [w for w in res.warnings if "nothing holds it against rotation about" in w]
    assert len(rolls) == 1 and "body 'disk'" in rolls[0]
    x0, y0 = (float(v) for v in rolls[0].split("rotation about (")[1].split(")")[0].split(","))
    assert abs(x0) < 1e-9 and abs(y0) < 1e-9           # about the contact point (0, 0)


def test_a_disk_held_against_rotation_has_no_warning():
    text = DISK + """
[[supports]]
body = "disk"
nodes = { x = 0.0 }
dofs = "u"
"""
    res = loads(text).solve()
    assert res.status == "solved"
    assert not [w for w in res.warnings if "nothing holds it against" in w]
    ux, uy = axis_ux(res)
    assert np.abs(ux).max() == 0.0 and uy > 0
