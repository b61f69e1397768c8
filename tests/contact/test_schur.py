"""``R`` and ``R_F`` from the Schur complement of one partial factorization (issue 12):
every route gives the same contact stiffness matrix as the solves with unit
dislocations, to 1e-10 of its largest entry, on the bundled examples and on the hard
cases (a stiff block floating on a soft one, prescribed displacements, frictionless
pairs, a rigid base), and each route really is the one taken."""

from pathlib import Path

import numpy as np
import pytest

import contactlcp as cl
from contactlcp import fem
from contactlcp.analysis import prepare
from contactlcp.contact.schur import has_pardiso
from contactlcp.contact.stiffness import basic_system
from contactlcp.errors import ModelError
from contactlcp.io.model_file import load_model

from tests.contact.test_stiffness_ratio import stiff_on_soft

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
ROUTES = ["superlu"] + (["pardiso"] if has_pardiso() else [])
TOL = 1e-10


def _routes(system, pairs, route):
    ref = basic_system(system, pairs, route="solves")
    other = basic_system(system, pairs, route=route)
    return ref, other


def _compare(ref, other, route):
    assert other.route == route, f"the {route} route was not taken ({other.route})"
    scale = np.abs(ref.R).max()
    assert np.abs(other.R - ref.R).max() <= TOL * scale
    assert np.abs(other.R - other.R.T).max() == 0.0            # exactly symmetric
    f_scale = max(np.abs(ref.R_F).max(), TOL * scale)
    assert np.abs(other.R_F - ref.R_F).max() <= TOL * f_scale


def _prepared(model):
    p = model.prepare() if hasattr(model, "prepare") else prepare(model)
    return p.system, p.pairs


@pytest.mark.parametrize("route", ROUTES)
@pytest.mark.parametrize("name", ["three_plates.toml", "two_bodies_gaps.toml", "hertz.toml",
                                  "footing/footing.toml", "retaining_wall.toml",
                                  "beam_on_supports.toml", "flat_punch.toml"])
def test_the_schur_complement_is_the_contact_stiffness_of_the_examples(name, route):
    system, pairs = _prepared(load_model(EXAMPLES / name))
    _compare(*_routes(system, pairs, route), route)


@pytest.mark.parametrize("route", ROUTES)
@pytest.mark.parametrize("ratio", [1.0, 1e6, 1e12])
def test_a_stiff_block_floating_on_a_soft_one(ratio, route):
    """K is singular (the upper block is held by contact alone) and its stiffness is up
    to 1e12 times the lower one's: R is the soft block's, to 1e-10, and R V = 0."""
    system, pairs = _prepared(stiff_on_soft(ratio))
    ref, other = _routes(system, pairs, route)
    _compare(ref, other, route)
    V = (other.B[:, system.free] @ other.modes.T).toarray()
    assert np.abs(other.R @ V).max() <= 1e-12 * np.abs(other.R).max() * np.abs(V).max()


@pytest.mark.parametrize("route", ROUTES)
def test_prescribed_displacements_and_frictionless_pairs(route):
    """A block pushed down by a prescribed displacement of its top onto a frictionless
    support layer: R_F carries the prescribed motion (R d0), and the pairs have a normal
    link only (one pivot DOF per pair)."""
    model = fem.Model()
    mat = fem.Material(E=2.0e8, nu=0.3)                       # Pa
    model.add(fem.continuum("lower", fem.rectangle(-0.5, 1.5, -1.0, 0.0, 8, 4), mat))
    model.add(fem.continuum("upper", fem.rectangle(0.0, 1.0, 0.0, 0.5, 4, 2), mat))
    model.fix("lower", "bottom", "uv")
    model.fix("upper", "top", "v", value=-1e-3)               # m
    model.fix("upper", "top", "u")
    top = fem.selection.nodes_in_box(model.body("lower"), xmin=0.0, xmax=1.0, ymin=-1e-9)
    cm = cl.ContactModel(model, [cl.Interface("joint", "upper", "bottom", "lower", top,
                                              friction=0.0)])
    system, pairs = _prepared(cm)
    assert pairs.tangential.size == 0
    ref, other = _routes(system, pairs, route)
    assert np.abs(ref.R_F).max() > 0
    _compare(ref, other, route)


@pytest.mark.parametrize("floating", [False, True])
def test_the_link_stiffness_equals_the_transformed_stiffness_matrix(floating):
    """``K'' = Pᵀ K P`` is formed from one slice of K and the pivot rows (schur.py); it
    equals the two products on the whole matrix to round-off, with a floating block
    (its rigid motions are unknowns that only the pivot rows reach) and without."""
    from scipy import sparse as sps

    from contactlcp.contact import schur
    from contactlcp.contact.saddle import FloatingModes
    from contactlcp.contact.stiffness import link_operator

    if floating:
        system, pairs = _prepared(stiff_on_soft(1e3))
    else:
        system, pairs = _prepared(load_model(EXAMPLES / "two_bodies_gaps.toml"))
    free = system.free
    B = link_operator(pairs, system.dofs)
    Bf = B[:, free]
    touched = np.zeros(free.size, bool)
    touched[np.unique(Bf.indices)] = True
    modes = FloatingModes(system, avoid=touched)
    assert (modes.T.shape[1] > 0) == floating
    g = free[modes.kept]
    piv = schur.link_coordinates(pairs, system.dofs, free, modes.kept,
                                 system.K.diagonal()[free])
    H = sps.hstack([Bf[:, modes.kept], Bf @ modes.T], format="csr")
    P, others, G = schur._transform(H, piv, H.shape[1], pairs.m, pairs.tangential)
    assert abs(H @ P - sps.hstack([sps.csr_matrix((H.shape[0], others.size)),
                                   sps.identity(H.shape[0])])).max() <= 1e-14
    Pu = P[:g.size]
    expected = (Pu.T @ system.K[g][:, g] @ Pu).toarray()
    got = schur._link_stiffness(system.K, g, others, piv, G, g.size).toarray()
    assert np.abs(got - expected).max() <= 1e-13 * np.abs(expected).max()
    assert np.abs(expected).max() > 0


def test_a_floating_bar_on_a_rigid_base_falls_back_to_solves():
    """Every node of the bar is in contact with the rigid base and its floating modes pin
    some of them: no pair may lose its pivot, so R comes from solves, and says so."""
    system, pairs = _prepared(load_model(EXAMPLES / "bar_on_base.toml"))
    other = basic_system(system, pairs, route="superlu")
    ref = basic_system(system, pairs, route="solves")
    assert other.route == "solves"
    assert np.abs(other.R - ref.R).max() == 0.0


@pytest.mark.parametrize("route", ROUTES)
def test_a_mechanism_is_still_explained(route, monkeypatch):
    """A block on a frictionless contact with nothing holding it sideways: the Schur
    complement finds K''_oo singular and the solves' diagnosis names the body."""
    model = fem.Model()
    mat = fem.Material(E=2.0e8, nu=0.3)
    model.add(fem.continuum("lower", fem.rectangle(-0.5, 1.5, -1.0, 0.0, 8, 4), mat))
    model.add(fem.continuum("upper", fem.rectangle(0.0, 1.0, 0.0, 0.5, 4, 2), mat))
    model.fix("lower", "bottom", "uv")
    model.add_load(fem.EdgeLoad("upper", "top", pressure=1e5))
    top = fem.selection.nodes_in_box(model.body("lower"), xmin=0.0, xmax=1.0, ymin=-1e-9)
    cm = cl.ContactModel(model, [cl.Interface("joint", "upper", "bottom", "lower", top,
                                              friction=0.0)])
    monkeypatch.setenv("CONTACTLCP_SCHUR", route)
    with pytest.raises(ModelError, match="mechanism: body 'upper'"):
        prepare(cm)


def test_a_route_that_does_not_exist():
    system, pairs = _prepared(stiff_on_soft(1.0))
    with pytest.raises(ValueError, match="route 'cholmod'"):
        basic_system(system, pairs, route="cholmod")


def _solved(source, route, monkeypatch):
    monkeypatch.setenv("CONTACTLCP_SCHUR", route)
    if isinstance(source, str):
        return load_model(EXAMPLES / source).solve()
    return cl.solve(source())


@pytest.mark.parametrize("route", ROUTES)
@pytest.mark.parametrize("source", ["two_bodies_gaps.toml", "three_plates.toml",
                                    "retaining_wall.toml", "hertz.toml",
                                    lambda: stiff_on_soft(1e12)],
                         ids=["two_bodies_gaps", "three_plates", "retaining_wall", "hertz",
                              "stiff_on_soft_1e12"])
def test_results_are_unchanged_by_the_route(source, route, monkeypatch):
    """End to end: the same pair forces and displacements as with solves, to 1e-10 (the
    working scheme is solved on the links from the Schur complement's factorization,
    not in the saddle system), the same states, and every check passed."""
    ref = _solved(source, "solves", monkeypatch)
    res = _solved(source, route, monkeypatch)
    assert res.internals.basic.route == route and ref.internals.basic.route == "solves"
    assert res.status == ref.status == "solved"
    assert list(res.table.state) == list(ref.table.state)
    f = np.abs(ref.table.x_n).max()
    assert np.abs(res.table.x_n - ref.table.x_n).max() <= 1e-10 * f
    assert np.abs(res.table.x_t - ref.table.x_t).max() <= 1e-10 * f
    u, u0 = res.solution.u, ref.solution.u
    assert np.abs(u - u0).max() <= 1e-10 * np.abs(u0).max()
    r, r0 = res.solution.reactions, ref.solution.reactions
    assert np.abs(r - r0).max() <= 1e-10 * max(np.abs(r0).max(), f)
    assert res.checks_pass, res.checks


@pytest.mark.parametrize("route", ROUTES)
@pytest.mark.parametrize("name", ["footing/footing_sliding.toml", "retaining_wall_staged.toml"])
def test_a_load_history_is_unchanged_by_the_route(name, route, monkeypatch):
    """The load cases (one solve each from the kept factorization) and the monitored
    displacement (one adjoint solve): every stage ends where the solves put it, the
    collapse load factor included, to 1e-10."""
    ref = _solved(name, "solves", monkeypatch)
    res = _solved(name, route, monkeypatch)
    assert [s.status for s in res.stages] == [s.status for s in ref.stages]
    for a, b in zip(res.stages, ref.stages):
        assert a.result.internals.basic.route == route
        scale = np.abs(b.result.table.x_n).max()
        assert np.abs(a.result.table.x_t - b.result.table.x_t).max() <= 1e-10 * scale
        assert np.abs(a.result.table.x_n - b.result.table.x_n).max() <= 1e-10 * scale
        if b.limit is not None:
            assert a.limit == pytest.approx(b.limit, rel=1e-10)
    ca = np.concatenate([np.asarray(s.curve["displacement"]) for s in res.stages])
    cb = np.concatenate([np.asarray(s.curve["displacement"]) for s in ref.stages])
    assert ca.shape == cb.shape and np.abs(cb).max() > 0
    assert np.abs(ca - cb).max() <= 1e-10 * np.abs(cb).max()
