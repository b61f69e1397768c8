"""A model without contact solves as a linear model (issue 21, item 12): an engineer builds
a model step by step and checks the structure before adding contact. The same command,
outputs and checks; the checks of contact, which have nothing to check, are left out.

The slab: 2 m × 1 m, E = 30 GPa, ν = 0.2, ρ = 2500 kg/m³, plane strain, clamped at its
base, a pressure of 0.5 MPa and a shear of 0.1 MPa on its top (units N, m, Pa).
"""

import json
from pathlib import Path

import numpy as np
import pytest

import contactlcp as cl
from contactlcp import fem
from contactlcp.cli import main
from contactlcp.contact.recovery import LINEAR_CHECKS
from contactlcp.errors import ModelError

SLAB = """
title = "A slab on a clamped base, no contact (units N, m, Pa)"
[units]
force = "N"
length = "m"
stress = "Pa"
[materials.concrete]
E = 30e9
nu = 0.2
density = 2500.0
[[bodies]]
name = "slab"
material = "concrete"
plane = "strain"
mesh = { rectangle = { x = [0.0, 2.0], y = [0.0, 1.0], n = [8, 4] } }
[[supports]]
body = "slab"
nodes = "bottom"
dofs = "uv"
[[loads]]
type = "edge"
body = "slab"
edges = "top"
pressure = 5e5
shear = 1e5
case = "press"
[[loads]]
type = "gravity"
case = "press"
"""
STAGES = """
[[stages]]
name = "press"
factors = { press = 1.0 }
[[stages]]
name = "release"
factors = { press = 0.0 }
"""
#: the loads by hand: pressure × 2 m + ρ g × 2 m², shear × 2 m
FY = -(5e5 * 2.0 + 2500.0 * 9.81 * 2.0)
FX = -1e5 * 2.0


def slab_model() -> fem.Model:
    model = fem.Model()
    mat = fem.Material(E=30e9, nu=0.2, density=2500.0)
    model.add(fem.continuum("slab", fem.rectangle(0.0, 2.0, 0.0, 1.0, 8, 4), mat,
                            plane="strain"))
    model.fix("slab", "bottom", "uv")
    model.add_load(fem.EdgeLoad("slab", "top", pressure=5e5, shear=1e5))
    model.add_load(fem.Gravity())
    return model


def test_the_api_solves_a_model_without_interfaces_as_the_linear_model():
    model = slab_model()
    res = cl.solve(cl.ContactModel(model, []))
    assert res.status == "solved" and res.pairs.m == 0
    assert res.message == "Solved as a linear model: the model has no contact interface."
    linear = fem.solve_linear(model)
    assert np.abs(res.solution.u - linear.u).max() <= 1e-12 * np.abs(linear.u).max()
    assert tuple(res.checks) == LINEAR_CHECKS and res.checks_pass
    r = res.solution.reactions.reshape(-1, 2).sum(axis=0)
    assert r[0] == pytest.approx(-FX, rel=1e-12) and r[1] == pytest.approx(-FY, rel=1e-12)


def test_solve_writes_the_outputs_of_a_linear_model(tmp_path, capsys):
    model = tmp_path / "slab.toml"
    model.write_text(SLAB)
    assert main(["solve", str(model), "--out", str(tmp_path / "o"), "--report"]) == 0
    out = capsys.readouterr().out
    assert "linear model (no contact): solved" in out
    assert "nodal residual" in out and "complementarity" not in out and "zones:" not in out
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert summary["status"] == "solved"
    assert summary["files"] == ["summary.json", "reactions.csv", "nodes.csv", "result.vtu",
                                "stress_contour.png", "deformed_shape.png", "report.html"]
    total = summary["reactions"]["resultant"]
    assert total["Rx"] == pytest.approx(-FX, rel=1e-12)
    assert total["Ry"] == pytest.approx(-FY, rel=1e-12)


def test_check_says_the_model_is_solved_as_a_linear_model(tmp_path, capsys):
    model = tmp_path / "slab.toml"
    model.write_text(SLAB)
    assert main(["check", str(model)]) == 0
    assert "no contact interface: solve treats it as a linear model" in capsys.readouterr().out


def test_a_staged_linear_model_follows_its_stages(tmp_path):
    model = tmp_path / "slab.toml"
    model.write_text(SLAB + STAGES)
    assert main(["solve", str(model), "--out", str(tmp_path / "o"), "--all-stages",
                 "--no-figures"]) == 0
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert [s["status"] for s in summary["stages"]] == ["solved", "solved"]
    assert not [f for f in summary["files"] if f.startswith("contact")]
    res = cl.io.load_model(model).solve()
    u1, u2 = (s.result.solution.u for s in res.stages)
    assert np.abs(u1 - fem.solve_linear(slab_model()).u).max() <= 1e-12 * np.abs(u1).max()
    assert np.abs(u2).max() == 0.0                  # released: back to where it was


def test_a_floating_linear_model_is_bad_input_naming_the_body():
    model = slab_model()                      # the slab, and a block that nothing holds
    model.add(fem.continuum("block", fem.rectangle(0.5, 1.5, 1.0, 1.5, 2, 1),
                            fem.Material(E=30e9, nu=0.2), plane="strain"))
    with pytest.raises(ModelError) as err:
        cl.solve(cl.ContactModel(model, []))
    assert ("body 'block' can move freely (translation in x, translation in y, rotation): "
            "the model has no contact interface and its supports do not hold it"
            in str(err.value))
