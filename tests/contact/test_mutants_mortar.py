"""The geometric rules of non-matching interfaces (contact/mortar.py, contact/pairs.py)
that a mutation left unchecked (issue 27). Hand-sized geometries; the reference values
are worked out in each docstring. Units m."""

import numpy as np
import pytest

import contactlcp as cl
from contactlcp import fem
from contactlcp.contact.mortar import mortar_weights, segment_projection
from contactlcp.errors import ModelError

UP = np.array([0.0, 1.0])


def test_node_to_segment_takes_the_nearest_of_two_faces_under_a_node():
    """Kills the mutant "node-to-segment takes the farthest face" (mortar.py,
    ``segment_projection``: ``argmin`` of |h| → ``argmax``).

    Side B has two faces under the A node at (0.5, 0.1), normal (0, 1): the top of a
    plate at y = 0 and its bottom at y = −1 (a side B given as the whole plate's
    boundary). The link is to the nearest face behind the node: nodes (0, 1) of the top,
    weights (0.5, 0.5), gap 0.1 m (with the mutant: the bottom face, nodes (2, 3), gap
    1.1 m)."""
    xa = np.array([[0.5, 0.1]])
    xb = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, -1.0], [1.0, -1.0]])
    edges_b = np.array([[2, 3], [0, 1]])          # the far face first
    link = segment_projection(xa, UP[None, :], xb, edges_b)
    assert link.keep.tolist() == [0]
    assert link.b_nodes.tolist() == [[0, 1]]
    assert link.b_weights[0] == pytest.approx([0.5, 0.5], abs=1e-15)
    assert link.gap[0] == pytest.approx(0.1, abs=1e-15)


def test_a_node_covered_on_less_than_a_quarter_of_its_length_has_no_mortar_link():
    """Kills the mutant "rim coverage ``>= min_cover`` → ``> 0``" (mortar.py,
    ``mortar_weights``: ``keep``).

    Side A from x = 0 to 2 (nodes at 0, 1, 2), side B from x = −2 to 0.1: only the rim
    [0, 0.1] of A's first segment is covered. Node 0's tributary length is 0.5, its
    covered share ∫₀^0.1 (1 − s) ds / 0.5 = 0.095 / 0.5 = 0.19, and its dual weight
    D = ∫₀^0.1 (2 − 3s) ds = 0.185 > 0: only the rule "covered share ≥ 1/4" leaves it
    out (node 1: D = ∫₀^0.1 (3s − 1) ds < 0). No link (with the mutant: node 0 linked,
    with D = 0.185 over a tenth of a segment). With min_cover = 0.1 it is linked, with
    that share and D."""
    xa = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]])
    edges_a = np.array([[0, 1], [1, 2]])
    normals = np.tile(UP, (3, 1))
    xb = np.array([[-2.0, 0.0], [0.1, 0.0]])
    edges_b = np.array([[0, 1]])
    w = mortar_weights(xa, edges_a, normals, xb, edges_b)
    assert w.keep.size == 0
    low = mortar_weights(xa, edges_a, normals, xb, edges_b, min_cover=0.1)
    assert low.keep.tolist() == [0]
    assert low.covered[0] == pytest.approx(0.19, rel=1e-12)
    assert low.D[0] == pytest.approx(0.185, rel=1e-12)


def test_a_curved_side_a_is_mapped_along_the_mean_of_its_edge_end_normals():
    """Kills the mutant "one end normal instead of the mean" (mortar.py,
    ``mortar_weights``: ``n = normal_a[e[0]] + normal_a[e[-1]]``).

    One A edge from (0, 0) to (1, 0), the chord of an arc whose normals at its two ends
    lean ±30° from the vertical; side B is the flat line y = −0.1 (nodes at x = −1, 0, 1,
    2). The mean of the end normals is (0, 1): each A node's mortar link is the B node
    below it (weight 1) and the weighted gap is 0.1 m. (With the mutant the edge is
    mapped along the first node's normal, leaning 30°: the gap is measured along it,
    0.1 / cos 30° = 0.1155 m, and the weights shift by tan 30° × 0.1.)"""
    lean = np.radians(30.0)
    xa = np.array([[0.0, 0.0], [1.0, 0.0]])
    normals = np.array([[-np.sin(lean), np.cos(lean)], [np.sin(lean), np.cos(lean)]])
    xb = np.array([[-1.0, -0.1], [0.0, -0.1], [1.0, -0.1], [2.0, -0.1]])
    edges_b = np.array([[0, 1], [1, 2], [2, 3]])
    w = mortar_weights(xa, np.array([[0, 1]]), normals, xb, edges_b)
    assert w.keep.tolist() == [0, 1]
    assert w.gap == pytest.approx([0.1, 0.1], rel=1e-12)
    assert w.b_nodes[:, 0].tolist() == [1, 2]
    assert w.b_weights[:, 0] == pytest.approx([1.0, 1.0], rel=1e-12)


def _overlapping_blocks(overlap: float) -> cl.ContactModel:
    """An upper block 1.4 m × 0.6 m (5 cells along the interface) on a lower one 1.4 m ×
    1 m (7 cells: the meshes do not match, so the interface is mortar; side A is the
    coarser), the upper one moved down into the lower one by ``overlap``."""
    model = fem.Model()
    mat = fem.Material(E=2.0e8, nu=0.3)
    model.add(fem.continuum("lower", fem.rectangle(0.0, 1.4, -1.0, 0.0, 7, 2), mat,
                            plane="strain"))
    model.add(fem.continuum("upper", fem.rectangle(0.0, 1.4, -overlap, 0.6 - overlap, 5, 2),
                            mat, plane="strain"))
    model.fix("lower", "bottom", "uv")
    model.add_load(fem.EdgeLoad("upper", "top", pressure=1.0e5))
    return cl.ContactModel(model, [cl.Interface("joint", "upper", "bottom", "lower", "top",
                                                friction=0.3, method="mortar")])


def test_an_initial_overlap_of_a_ten_thousandth_of_the_size_is_an_error():
    """Kills the mutant "the penetration tolerance 1e-9 → 1e-3 of the size" (pairs.py,
    the mortar / node-to-segment side: ``g < −1e-9 × size``).

    The upper block overlaps the lower one by 1.6e-4 m, 1e-4 of the model's size (1.6 m):
    the weighted gaps are −1.6e-4 m, an initial penetration that must be refused, with
    its depth in the message (with the mutant the gaps are clipped to 0 and the model
    solves as if the blocks touched). An overlap of 1e-10 of the size is round-off of
    the coordinates: clipped, and the model solves."""
    size = 1.6
    with pytest.raises(ModelError, match=r"is 0\.00016 inside body B .*initial penetration"):
        cl.prepare(_overlapping_blocks(1e-4 * size))
    res = cl.solve(_overlapping_blocks(1e-10 * size))
    assert res.status == "solved", res.message
    assert res.pairs.g0.max() == 0.0
    assert res.table.x_n.sum() == pytest.approx(1.0e5 * 1.4, rel=1e-9)
