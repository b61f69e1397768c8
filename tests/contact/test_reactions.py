"""Reactions of solved contact states (contact.reactions, reactions.csv, nodes.csv and
beam_forces.csv of a frame): per support and per rigid base, their resultant, the global
balance, and the beam forces against closed forms."""

import csv
from pathlib import Path

import numpy as np
import pytest

import contactlcp as cl
from contactlcp import fem
from contactlcp.contact.reactions import reactions
from contactlcp.io import load_model, results

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
E, A, I = 2.0e11, 1.0e-2, 2.0e-5


def read_csv(path):
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    return rows[0], rows[1:]


def column(path, name):
    header, rows = read_csv(path)
    k = header.index(name)
    return np.array([float(r[k]) if r[k] else np.nan for r in rows])


def simply_supported_on_a_base(w=4.0e3, L=6.0, n=4):
    """A beam pinned at x = 0 (a support, uv), resting at x = L on a rigid base below it
    (a frictionless compression-only contact), uniform load w down."""
    model = fem.Model()
    model.add(fem.frame("beam", fem.line((0.0, 0.0), (L, 0.0), n), fem.Material(E), A, I))
    model.fix("beam", "start", "uv")
    model.add_load(fem.BeamLoad("beam", qy=-w))
    base = cl.Interface("base", "beam", "end", normal=(0.0, 1.0), friction=0.0)
    return cl.solve(model, [base])


def test_simply_supported_beam_on_a_support_and_a_rigid_base(tmp_path):
    """Statics: each end carries wL/2; the total reaction wL acts at midspan; V = ±wL/2 at
    the ends and M = wL²/8 at midspan (1e-9 relative), in the result files too."""
    w, L = 4.0e3, 6.0
    res = simply_supported_on_a_base(w, L)
    assert res.success, res.message
    rec = reactions(res)
    assert rec["kinds"] == ["rigid base", "support"]
    sup, base = rec["groups"]
    assert (sup["kind"], base["kind"], base["name"]) == ("support", "rigid base", "base")
    assert sup["Ry"] == pytest.approx(w * L / 2, rel=1e-9)
    assert base["Ry"] == pytest.approx(w * L / 2, rel=1e-9)
    assert (base["x"], base["y"]) == (pytest.approx(L), pytest.approx(0.0, abs=1e-12))
    tot = rec["resultant"]
    assert tot["Ry"] == pytest.approx(w * L, rel=1e-9)
    assert tot["x"] == pytest.approx(L / 2, rel=1e-9)
    assert tot["M_origin"] == pytest.approx(w * L * L / 2, rel=1e-9)
    assert rec["loads"]["Fy"] == pytest.approx(-w * L, rel=1e-12)
    assert rec["equilibrium"] < 1e-12

    results.write_all(res, tmp_path, {"force": "N", "length": "m"})
    header, rows = read_csv(tmp_path / "reactions.csv")
    assert header == ["group", "kind", "body", "nodes", "held DOFs", "shared nodes", "Rx [N]",
                      "Ry [N]", "M [N*m]", "M_origin [N*m]", "x [m]", "y [m]"]
    assert [r[0] for r in rows] == ["supports[0] (nodes 'start' of body 'beam', uv)", "base",
                                    "total"]
    ry = column(tmp_path / "reactions.csv", "Ry [N]")
    assert ry[-1] == pytest.approx(ry[:-1].sum(), rel=1e-15)
    x = column(tmp_path / "nodes.csv", "x [m]")
    M = column(tmp_path / "nodes.csv", "M [N*m]")
    assert M[np.argmin(np.abs(x - L / 2))] == pytest.approx(w * L**2 / 8, rel=1e-9)
    V = column(tmp_path / "beam_forces.csv", "V [N]")
    assert V[0] == pytest.approx(w * L / 2, rel=1e-9)
    assert V[-1] == pytest.approx(-w * L / 2, rel=1e-9)
    summary = results.summary(res)
    assert summary["reactions"]["resultant"]["Ry"] == pytest.approx(w * L, rel=1e-9)


def test_cantilever_with_a_tip_load_has_M_PL_at_the_root(tmp_path):
    """Clamped at x = 0, P down at the tip; a rigid base above the tip (the pair opens, it
    carries nothing): the clamp carries Ry = P and M = PL (counter-clockwise), the beam
    M = −PL at the root (hogging) and V = P, to 1e-9."""
    P, L = 1.0e4, 3.0
    model = fem.Model()
    model.add(fem.frame("beam", fem.line((0.0, 0.0), (L, 0.0), 3), fem.Material(E), A, I))
    model.fix("beam", "start", "uvt")
    model.add_load(fem.NodalLoad("beam", "end", fy=-P))
    res = cl.solve(model, [cl.Interface("stop", "beam", "end", normal=(0.0, -1.0))])
    assert res.success and res.table.state[0] == "open"
    (clamp, stop) = reactions(res)["groups"]
    assert clamp["rotational"] and clamp["Ry"] == pytest.approx(P, rel=1e-9)
    assert clamp["M"] == pytest.approx(P * L, rel=1e-9)
    assert stop["Ry"] == 0.0
    results.write_all(res, tmp_path, {"force": "N", "length": "m"})
    header, rows = read_csv(tmp_path / "beam_forces.csv")
    assert header == ["body", "element", "end", "node", "local", "x [m]", "y [m]", "N [N]",
                      "V [N]", "M [N*m]"]
    M = column(tmp_path / "beam_forces.csv", "M [N*m]")
    V = column(tmp_path / "beam_forces.csv", "V [N]")
    assert M[0] == pytest.approx(-P * L, rel=1e-9)
    assert abs(M[-1]) < 1e-9 * P * L
    np.testing.assert_allclose(V, P, rtol=1e-9)
    M_rx = column(tmp_path / "reactions.csv", "M [N*m]")
    assert M_rx[0] == pytest.approx(P * L, rel=1e-9)


def test_beam_on_supports_shear_jumps_are_the_loads_and_reactions():
    """examples/beam_on_supports.toml: at every node the jump of V (V after − V before,
    V = 0 outside the beam) is the transverse point force there: load + support reaction
    + base contact force; the bases carry the published R(x = 2) = 3.85080 tf (from
    above) and R(x = 6) = 0.53015 tf."""
    mf = load_model(EXAMPLES / "beam_on_supports.toml")
    res = mf.solve()
    sol = res.solution
    F = fem.beam_forces(sol, "beam")                      # elements in order along x
    V_before = np.r_[0.0, F[:, 1, 1]]
    V_after = np.r_[F[:, 0, 1], 0.0]
    jump = V_after - V_before
    rec = reactions(res)
    by_name = {g["name"]: g for g in rec["groups"]}
    assert by_name["above"]["Ry"] == pytest.approx(-3.85080, rel=1e-5)
    assert by_name["below"]["Ry"] == pytest.approx(0.53015, rel=1e-5)
    nd = sol.dofs.node_dofs
    fy = sol.system.f[nd[:, 1]] + sol.reactions[nd[:, 1]]
    a = res.pairs.node_a
    np.add.at(fy, a, res.table.x_n * res.pairs.normal[:, 1] + res.table.x_t * res.pairs.tangent[:, 1])
    np.testing.assert_allclose(jump, fy, rtol=0, atol=1e-12 * np.abs(fy).max())
    # and Σ of the jumps at the supported nodes is the total vertical reaction
    held = np.r_[0, a]
    loads = sol.system.f[nd[:, 1]]
    assert (jump[held] - loads[held]).sum() == pytest.approx(rec["resultant"]["Ry"], rel=1e-12)
    assert rec["equilibrium"] < 1e-13


@pytest.mark.parametrize("name, Ry", [("footing/footing.toml", 632373.0),
                                      ("retaining_wall.toml", None),
                                      ("three_plates.toml", 0.0)])
def test_continua_reactions_balance_the_loads(name, Ry):
    """Σ reactions + Σ loads = 0 (x, y and moment) to round-off; the footing's soil
    carries W + V = 632 373 N; the three plates' base carries the 1e8 N push."""
    res = load_model(EXAMPLES / name).solve()
    rec = reactions(res)
    assert rec["kinds"] == ["support"]
    assert rec["equilibrium"] < 1e-11
    assert rec["resultant"]["Rx"] == pytest.approx(-rec["loads"]["Fx"], rel=1e-10)
    assert rec["resultant"]["Ry"] == pytest.approx(-rec["loads"]["Fy"], rel=1e-10,
                                                   abs=1e-10 * abs(rec["loads"]["Fx"]))
    if Ry:
        assert rec["resultant"]["Ry"] == pytest.approx(Ry, rel=1e-9)
    if name == "three_plates.toml":
        assert rec["resultant"]["Rx"] == pytest.approx(-1e8, rel=1e-10)
    labels = [g["name"] for g in rec["groups"]]
    assert all(lab.startswith(f"supports[{k}] (nodes ") for k, lab in enumerate(labels))
