"""The covering ``(1, max(1, f), max(1, f))`` of the pre-compression algorithm (method.md
§5; stored as the reserve rows divided by ``max(1, f)`` with covering 1,
contact.formulation._reserve_rows). With covering 1 on the undivided rows ``f x_n ± x_t``
and ``f > 1`` a reserve runs out before its pair's normal force, and the path stops on
the free slip of a pressed pair: measured, a block with f = 1.5 pushed by H = 0.45 P then
ended on a "mechanism" after 2 pivots."""

import pytest

import contactlcp as cl
from tests.contact.models import block_on_base

P = 1.0e6  # N per m of thickness


@pytest.mark.parametrize("f", [1.5, 2.0, 3.0])
def test_a_block_held_by_friction_above_one_is_solved_by_pre_compression(f):
    """H = 0.45 P: below the friction limit f P and below tipping (H h < P b/2, the block
    2 m wide and 1 m high): the block holds, and the friction carries exactly H."""
    H = 0.45 * P
    res = cl.solve(block_on_base(H=H, f=f), algorithm="compression", confirm=False)
    assert res.success, res.message
    assert res.table.x_t.sum() == pytest.approx(-H, rel=1e-9)
    assert res.table.x_n.sum() == pytest.approx(P, rel=1e-10)


def test_beyond_tipping_it_is_a_mechanism_that_rotates():
    """H = 1.35 P > P: the block tips about its leading edge (2, 0) (not a slide:
    f = 1.5)."""
    res = cl.solve(block_on_base(H=1.35 * P, f=1.5), algorithm="compression")
    assert res.status == "mechanism"
    assert res.mechanism.description == ("body 'block' tips about its edge at (2, 0): "
                                         "nothing holds it against the overturning moment")
