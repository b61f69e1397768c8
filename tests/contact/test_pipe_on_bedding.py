"""examples/pipe: a concrete pipe on a sand bedding, the two bodies meshed independently
in Gmsh (issue 13): mortar links them, and the contact carries the pipe's weight and the
crown load."""

from pathlib import Path

import numpy as np
import pytest

from contactlcp.io.model_file import load_model

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "pipe" / "pipe_on_bedding.toml"


@pytest.fixture(scope="module")
def result():
    return load_model(EXAMPLE).solve()


def test_the_pipe_rests_on_the_bedding_through_mortar_links(result):
    assert result.status == "solved", result.message
    assert result.pairs.b_nodes is not None and result.pairs.b_nodes.shape[1] >= 2
    assert result.checks_pass, result.checks


def test_the_contact_carries_the_weight_and_the_crown_load(result):
    system = result.internals.basic.system
    pipe = system.dofs.nodes("pipe", np.arange(system.model.body("pipe").mesh.n_nodes))
    load_y = float(system.f[system.dofs.node_dofs[pipe, 1]].sum())       # gravity + 60 kN
    W = 2500 * 9.81 * np.pi * (0.5 ** 2 - 0.42 ** 2)
    assert -load_y == pytest.approx(W + 60e3, rel=2e-3)                   # the polygon's area
    # the contact forces' vertical resultant (the normals are the pipe's: the bedding,
    # the coarser side, carries the multipliers)
    pairs, table = result.pairs, result.table
    up = table.x_n * pairs.normal[:, 1] + table.x_t * pairs.tangent[:, 1]
    assert abs(up.sum()) == pytest.approx(-load_y, rel=1e-9)
    # a contact zone of several pairs around the lowest point, symmetric to the mesh's
    closed = result.table.state != "open"
    x = result.pairs.coords[closed, 0]
    assert closed.sum() >= 6 and abs(x.mean()) < 0.25 * np.ptp(x)
