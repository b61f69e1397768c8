"""Initial gaps: a block that must close a gap before it touches (checked by hand)."""

import numpy as np

import pytest

import contactlcp as cl
from contactlcp import fem
from contactlcp.contact.recovery import EventKind

E, G0 = 1.0e9, 1.0e-3  # Pa; initial gap [m]


def block_over_gap(delta: float, friction: float = 0.0):
    """Block 1 m × 1 m (plane stress, ν = 0, t = 1 m) whose top is pushed down by
    ``delta`` [m]; a rigid base G0 below its bottom. By hand: no contact while
    delta < G0; beyond, the block is compressed by (delta − G0), so the contact force is
    F = E A (delta − G0) / H with A = 1 m², H = 1 m, shared as 1/8, 1/4, …, 1/8 by the
    five bottom nodes (4 elements)."""
    mesh = fem.rectangle(0.0, 1.0, 0.0, 1.0, 4, 4)
    model = fem.Model()
    model.add(fem.continuum("block", mesh, fem.Material(E=E, nu=0.0)))
    model.fix("block", "top", "uv", value=(0.0, -delta))
    iface = cl.Interface("base", "block", "bottom", friction=friction,
                         base_point=(0.0, -G0))
    return cl.ContactModel(model, [iface])


@pytest.mark.parametrize("algorithm", ["compression", "load"])
@pytest.mark.parametrize("friction", [0.0, 0.3])
def test_force_gap_relation(algorithm, friction):
    for delta in (0.5e-3, 1.0e-3, 3.0e-3):
        res = cl.solve(block_over_gap(delta, friction), algorithm=algorithm)
        assert res.success, res.message
        force = E * 1.0 * max(0.0, delta - G0) / 1.0
        assert res.table.x_n.sum() == pytest.approx(force, rel=1e-9, abs=1e-6)
        share = np.array([1, 2, 2, 2, 1]) / 8.0
        assert res.table.x_n == pytest.approx(force * share, rel=1e-9, abs=1e-6)
        assert res.table.gap == pytest.approx(np.full(5, max(0.0, G0 - delta)), abs=1e-15)
        assert res.pairs.g0 == pytest.approx(np.full(5, G0), rel=1e-12)
        if delta < G0:
            assert set(res.table.state) == {"open"}
        assert res.checks_pass, res.checks


def test_the_gap_closes_at_the_right_load_factor():
    """Prescribed displacement 3 mm grows with λ; the 1 mm gap closes at λ = 1/3, all five
    pairs at once (a degenerate step)."""
    res = cl.solve(block_over_gap(3.0e-3), algorithm="load")
    closes = [e for e in res.events if e.kind == EventKind.CLOSES]
    assert len(closes) == 5
    assert all(e.parameter == pytest.approx(1 / 3, rel=1e-12) for e in closes)
    assert sorted(e.pair for e in closes) == [0, 1, 2, 3, 4]
