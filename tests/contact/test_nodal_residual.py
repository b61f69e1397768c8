"""The nodal residual ``K u − f − f_contact`` of every body is a check of its own
(issue 27): the resultant balances cannot see a displacement field that is wrong node by
node while its forces still balance.

The case that showed it: a block whose top is pushed down 1e-4 m and turned 1e-4 rad
about its centre (prescribed displacements). With the rotation of the prescribed rigid
motion mutated (``a - th * y`` → ``a + th * y`` in
:func:`contactlcp.contact.saddle.prescribed_rigid_motion`) the interface carried
ΣT = +1.31e6 N instead of −7.39e5 N and a pair opened, with every other check ≤ 1e-14.
"""

import copy
import inspect

import numpy as np
import pytest

import contactlcp as cl
import contactlcp.contact.saddle as saddle
import contactlcp.contact.stiffness as stiffness
from contactlcp import fem
from contactlcp.analysis import CHECK_LIMITS
from contactlcp.contact.recovery import _pair_force_vector, recover
from contactlcp.stages import Stage

PUSH, TURN = -1e-4, 1e-4          # m down, rad counter-clockwise, about the top centre
TOP_CENTRE = (1.0, 1.0)
BALANCES = ("equilibrium", "body equilibrium", "penetration", "tension", "cone violation",
            "complementarity")


def pushed_and_turned(scale: float = 1.0, case: str | None = None) -> cl.ContactModel:
    """A block 2 m × 1 m on a 3 m × 1 m base (both E = 30 GPa), f = 0.5; the block's top
    moved rigidly by ``scale`` × (push 1e-4 m down, turn 1e-4 rad)."""
    model = fem.Model()
    model.add(fem.continuum("lower", fem.rectangle(-0.5, 2.5, -1.0, 0.0, 12, 4),
                            fem.Material(E=30e9, nu=0.2), plane="strain"))
    model.add(fem.continuum("upper", fem.rectangle(0.0, 2.0, 0.0, 1.0, 8, 4),
                            fem.Material(E=30e9, nu=0.2), plane="strain"))
    model.fix("lower", "bottom", "uv")
    cx, cy = TOP_CENTRE

    def value(x, y):
        return (scale * (-TURN * (y - cy)) + 0.0 * x,
                scale * (PUSH + TURN * (x - cx)) + 0.0 * y)

    model.fix("upper", "top", "uv", value=value, case=case)
    top = fem.selection.nodes_in_box(model.body("lower"), xmin=0.0, xmax=2.0, ymin=-1e-9)
    return cl.ContactModel(model, [cl.Interface("joint", "upper", "bottom", "lower", top,
                                                friction=0.5)])


def loaded_block(scale: float) -> cl.ContactModel:
    """The same block resting on the base, held only by contact, under a pressure of
    ``scale`` × 1 MPa and a shear of ``scale`` × 0.3 MPa on its top."""
    model = fem.Model()
    model.add(fem.continuum("lower", fem.rectangle(-0.5, 2.5, -1.0, 0.0, 12, 4),
                            fem.Material(E=30e9, nu=0.2), plane="strain"))
    model.add(fem.continuum("upper", fem.rectangle(0.0, 2.0, 0.0, 1.0, 8, 4),
                            fem.Material(E=30e9, nu=0.2), plane="strain"))
    model.fix("lower", "bottom", "uv")
    model.add_load(fem.EdgeLoad("upper", "top", pressure=scale * 1e6, shear=-scale * 3e5))
    top = fem.selection.nodes_in_box(model.body("lower"), xmin=0.0, xmax=2.0, ymin=-1e-9)
    return cl.ContactModel(model, [cl.Interface("joint", "upper", "bottom", "lower", top,
                                                friction=0.5)])


def nodal_residual_newtons(res) -> float:
    """``max |K u − f − f_contact|`` over the free DOFs, computed here from the reported
    field and pair forces (independent of the check's code)."""
    system = res.internals.basic.system
    contact = _pair_force_vector(res.pairs, system.dofs, res.table.x_n, res.table.x_t,
                                 np.ones(res.pairs.m, bool))
    r = system.K @ res.solution.u - system.f - contact
    return float(np.abs(r[system.free]).max())


def _recovered_with(res, wrong):
    """The checks of ``res`` recovered again with its final scheme's ``(u, u_def, x)``
    changed by ``wrong``."""
    basic = copy.copy(res.internals.basic)
    exact = res.internals.basic.scheme_response
    basic.scheme_response = lambda *args: wrong(*exact(*args))
    return recover(basic, res.internals.lcp, res.internals.lcp_result.z, 0.0)[3]


@pytest.fixture
def saddle_mutant(monkeypatch):
    """The mutation of issue 27: the rotation part of the prescribed rigid motion with
    the wrong sign in x (the field is then a shear, not a rigid motion)."""
    source = inspect.getsource(saddle.prescribed_rigid_motion)
    assert source.count("a - th * y") == 1
    namespace = dict(vars(saddle))
    exec(compile(source.replace("a - th * y", "a + th * y"), saddle.__file__, "exec"),
         namespace)
    monkeypatch.setattr(stiffness, "prescribed_rigid_motion",
                        namespace["prescribed_rigid_motion"])


def test_the_nodal_residual_leads_the_checks_and_has_a_limit():
    res = cl.solve(pushed_and_turned())
    assert list(res.checks)[0] == "nodal residual"
    assert list(CHECK_LIMITS)[0] == "nodal residual"
    assert CHECK_LIMITS["nodal residual"] == 1e-10


def test_the_pushed_and_turned_block_is_in_nodal_equilibrium():
    res = cl.solve(pushed_and_turned())
    assert res.status == "solved", res.message
    assert res.table.x_t.sum() == pytest.approx(-7.39227e5, rel=1e-5)
    assert res.zones["open"] == 0
    # measured 2.7e-16 of the block's internal forces, 4.5e-9 N
    assert res.checks["nodal residual"] <= 1e-14
    assert nodal_residual_newtons(res) <= 1e-6


def test_the_saddle_mutant_fails_the_nodal_residual(saddle_mutant):
    res = cl.solve(pushed_and_turned())
    # the wrong answer the issue saw: the resultant balances all pass it
    assert res.table.x_t.sum() == pytest.approx(1.3064e6, rel=1e-3)
    assert res.zones["open"] == 1
    assert all(res.checks[k] <= 1e-12 for k in BALANCES)
    # measured 5.0e-2 (6.3e5 N): far beyond the limit, so it is not a solution
    assert res.checks["nodal residual"] > 1e-3
    assert nodal_residual_newtons(res) > 1e5
    assert res.status == "failed"
    assert not res.checks_pass
    assert "nodal residual" in res.message


def test_every_stage_end_is_checked_node_by_node(saddle_mutant):
    """A staged run checks the state at every stage end the same way: with the mutant
    the stage that applies the push fails, without it every stage passes."""
    stages = [Stage("push", {"push": 1.0}), Stage("back", {"push": 0.5})]
    res = cl.solve(pushed_and_turned(case="push"), stages=stages)
    assert res.stages[0].result.checks["nodal residual"] > 1e-3
    assert res.stages[0].status == "failed"
    assert res.status == "failed"


def test_every_stage_end_passes_the_nodal_residual():
    stages = [Stage("push", {"push": 1.0}), Stage("back", {"push": 0.5})]
    res = cl.solve(pushed_and_turned(case="push"), stages=stages)
    assert res.status == "solved", res.message
    for stage in res.stages:
        assert stage.status == "solved"
        assert stage.result.checks["nodal residual"] <= 1e-13


@pytest.mark.parametrize("scale", [1e-10, 1.0, 1e10])
def test_the_scale_of_the_residual_follows_the_loads(scale):
    """Loads (or prescribed displacements) 1e10 or 1e-10 times larger: the residual stays
    at round-off of its scale, and a wrong answer (one pair force off by 1e-6 of the
    load, the field unchanged) gives the same relative value at every scale: the scale
    is made of the data's forces, which grow with them, so a huge or a tiny load cannot
    make a wrong answer look right."""
    for model in (loaded_block(scale), pushed_and_turned(scale)):
        res = cl.solve(model)
        assert res.status == "solved", res.message
        assert res.checks["nodal residual"] <= 1e-14
    res = cl.solve(loaded_block(scale))

    def one_pair_off(u, u_def, x):
        x = x.copy()
        x[0] += 1e-6 * scale * 2e6          # ΣN = 2e6 N at scale 1
        return u, u_def, x

    assert _recovered_with(res, one_pair_off)["nodal residual"] == pytest.approx(
        6.2167e-7, rel=1e-4)


@pytest.mark.parametrize("ratio", [1.0, 1e4, 1e8, 1e12])
def test_a_stiff_block_on_a_soft_one_passes_and_a_wrong_force_fails(ratio):
    """A block ``ratio`` times stiffer than its base, held only by contact, moves
    rigidly by far more than it deforms: ``|K_stiff|`` times its motion is up to
    ``ratio`` times its forces. The residual counts that motion at 1e-3 (its round-off,
    2e-16 of it, then weighs 2e-13), so the correct result passes at every ratio and a
    pair force off by 1e-6 of the load fails at every ratio."""
    from tests.contact.test_stiffness_ratio import P, WIDTH, stiff_on_soft
    res = cl.solve(stiff_on_soft(ratio))
    assert res.status == "solved", res.message
    assert res.checks["nodal residual"] <= 1e-12        # measured ≤ 1.5e-13

    def one_pair_off(u, u_def, x):
        x = x.copy()
        x[0] += 1e-6 * P * WIDTH
        return u, u_def, x

    assert _recovered_with(res, one_pair_off)["nodal residual"] > 1e-7   # 2.7e-7


@pytest.mark.parametrize("ratio, measured", [(1.0, 2.4e-5), (1e4, 9.8e-7), (1e6, 9.9e-9)])
def test_a_wrong_deformation_of_the_stiff_block_fails(ratio, measured):
    """A shear of 1e-3 of the stiff block's own deformation added to the field: seen
    against the block's forces plus 1e-3 of ``|K| |motion|``, so its value falls as
    1/ratio. Beyond 1e6 such an error is below 1e-13 of the motion, within 500 times
    the resolution of the field itself (eps × motion: at a ratio of 1e12 the reported
    field holds the block's deformation, and its stresses, to about 4e-5)."""
    from tests.contact.test_stiffness_ratio import stiff_on_soft
    res = cl.solve(stiff_on_soft(ratio))
    system = res.internals.basic.system
    nodes = system.dofs.nodes("upper")
    nd = system.dofs.node_dofs[nodes]

    def sheared(u, u_def, x):
        wrong = np.zeros_like(u)
        wrong[nd[:, 0]] = 1e-3 * np.abs(u_def[nd[:, :2]]).max() * system.dofs.coords[nodes, 1]
        return u + wrong, u_def + wrong, x

    checks = _recovered_with(res, sheared)
    assert checks["nodal residual"] == pytest.approx(measured, rel=0.05)
    assert checks["nodal residual"] > CHECK_LIMITS["nodal residual"]
    assert checks["body equilibrium"] <= 1e-12         # the balances do not see it
