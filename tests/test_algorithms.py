"""One contract for every registered algorithm (contactlcp.algorithms.ALGORITHMS): a new
algorithm is one entry of the table, and these tests run on it unchanged."""

import numpy as np
import pytest

import contactlcp as cl
from contactlcp.algorithms import ALGORITHMS, algorithm
from contactlcp.contact.recovery import EventKind
from contactlcp.post.plots import load_path_figure
from tests.contact.models import block_on_base

P, F = 1.0e6, 0.5  # N per m of thickness; friction coefficient


@pytest.mark.parametrize("name", list(ALGORITHMS))
def test_every_algorithm_solves_a_block_held_by_friction(name):
    res = cl.solve(block_on_base(H=0.9 * F * P), algorithm=name, confirm=False)
    assert res.success and res.checks_pass, res.message
    assert res.algorithm == name and res.confirmed_by is None
    assert res.table.x_n.sum() == pytest.approx(P, rel=1e-10)
    assert res.table.x_t.sum() == pytest.approx(-0.9 * F * P, rel=1e-9)
    # the events name their path parameter, and end where the path ends
    assert res.events and all(ALGORITHMS[name].parameter in e.text for e in res.events)
    assert all(isinstance(e.kind, EventKind) for e in res.events)


@pytest.mark.parametrize("name", list(ALGORITHMS))
def test_every_algorithm_finds_the_mechanism_beyond_friction(name):
    res = cl.solve(block_on_base(H=1.1 * F * P), algorithm=name, confirm=False)
    assert res.status == "mechanism", res.message
    assert res.mechanism.moving == ["block"]
    assert "slides along +x" in res.mechanism.description


@pytest.mark.parametrize("name", list(ALGORITHMS))
def test_every_algorithm_agrees_with_the_first(name):
    ref = cl.solve(block_on_base(H=0.5 * F * P), algorithm=next(iter(ALGORITHMS)))
    res = cl.solve(block_on_base(H=0.5 * F * P), algorithm=name)
    assert np.abs(res.table.x_n - ref.table.x_n).max() <= 1e-9 * P
    assert list(res.table.state) == list(ref.table.state)


@pytest.mark.parametrize("name", list(ALGORITHMS))
def test_every_algorithm_has_a_path_figure_labelled_by_its_parameter(name):
    res = cl.solve(block_on_base(H=0.9 * F * P), algorithm=name)
    fig = load_path_figure(res)
    label = fig.axes[0].get_ylabel()
    assert label.startswith(ALGORITHMS[name].parameter)


def test_an_unknown_algorithm_is_named_with_the_choices():
    with pytest.raises(KeyError, match="'lemke2'.*compression"):
        algorithm("lemke2")
    with pytest.raises(cl.ModelError, match="'lemke2'"):
        cl.solve(block_on_base(H=0.0), algorithm="lemke2")
