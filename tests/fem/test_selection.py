"""Selecting nodes and edges by coordinates and by group; the DOF map."""

import numpy as np
import pytest

from contactlcp import fem
from contactlcp.fem import selection as sel


@pytest.fixture
def plate():
    return fem.continuum("plate", fem.rectangle(0, 4, 0, 2, 4, 2), fem.Material(1e9, 0.3))


def test_nodes_on_lines(plate):
    # rows of 5 nodes: node i + 5 j at (i, j)
    np.testing.assert_array_equal(sel.nodes_on_line(plate, x=2), [2, 7, 12])
    np.testing.assert_array_equal(sel.nodes_on_line(plate, y=2.0), [10, 11, 12, 13, 14])
    np.testing.assert_array_equal(sel.nodes_on_line(plate, p0=(0, 0), p1=(2, 2)), [0, 6, 12])
    np.testing.assert_array_equal(sel.nodes_on_line(plate, x=2.5), [])
    with pytest.raises(fem.ModelError, match="exactly one of"):
        sel.nodes_on_line(plate, x=1, y=1)


def test_box_nearest_predicate_group(plate):
    np.testing.assert_array_equal(sel.nodes_in_box(plate, 3, 4, 1, 2), [8, 9, 13, 14])
    assert sel.nearest_node(plate, (3.2, 0.9)) == 8
    np.testing.assert_array_equal(sel.nodes_where(plate, lambda x, y: x + y == 6), [14])
    np.testing.assert_array_equal(sel.group(plate, "left"), [0, 5, 10])
    with pytest.raises(fem.ModelError, match="no node group 'base'"):
        sel.group(plate, "base")


def test_boundary_edges_are_counter_clockwise(plate):
    e = sel.boundary_edges(plate)
    assert len(e) == 2 * (4 + 2)
    X = plate.nodes
    area = 0.5 * np.sum(X[e[:, 0], 0] * X[e[:, 1], 1] - X[e[:, 1], 0] * X[e[:, 0], 1])
    assert area == pytest.approx(8.0)                       # + for counter-clockwise
    top = sel.edges_on_line(plate, y=2)
    assert sorted(map(tuple, top)) == [(11, 10), (12, 11), (13, 12), (14, 13)]
    assert len(sel.edges_in_box(plate, 3, 4, 0, 2)) == 2 + 1 + 1


def test_selection_on_triangles_and_frames():
    tri = fem.rectangle(0, 1, 0, 1, 2, 2, "tri")
    assert len(sel.boundary_edges(tri)) == 8
    line = fem.line((0, 0), (3, 0), 3)
    np.testing.assert_array_equal(sel.elements_with_nodes(line, sel.nodes_in_box(line, 1, 3)),
                                  [1, 2])


def test_dof_map_numbering_is_stable_and_public():
    model = fem.Model()
    model.add(fem.continuum("a", fem.rectangle(0, 1, 0, 1, 1, 1), fem.Material(1e9, 0.3)))
    model.add(fem.frame("b", fem.line((0, 1), (1, 1), 1), fem.Material(1e9), 1.0, 1.0))
    model.add(fem.continuum("c", fem.rectangle(0, 1, 1, 2, 1, 1), fem.Material(1e9, 0.3)))
    model.join("a", "b")
    dm = fem.number_dofs(model)
    # a: nodes 0–3; b's nodes are a's nodes 2, 3; c: 4 new nodes (coincident with a's top
    # nodes but not joined: contact surfaces keep separate nodes)
    np.testing.assert_array_equal(dm.nodes("b"), [2, 3])
    np.testing.assert_array_equal(dm.nodes("c"), [4, 5, 6, 7])
    assert dm.owner(5) == ("c", 1)
    # a's top nodes carry rotations (from the beam): DOFs u, v | u, v | u, v, θ | u, v, θ
    np.testing.assert_array_equal(dm.node_dofs[:4], [[0, 1, -1], [2, 3, -1], [4, 5, 6],
                                                     [7, 8, 9]])
    assert dm.n_dofs == 4 * 2 + 2 + 4 * 2
    np.testing.assert_array_equal(dm.dofs("c", [0], "uv"), [[10, 11]])
    assert dm.describe_dof(9) == "θ of node 3 of body 'a'"
    again = fem.number_dofs(model)
    np.testing.assert_array_equal(again.node_dofs, dm.node_dofs)


# -- set operations (issue 21, item 4): group ∩ box, group ∩ segment, group minus nodes --

def test_intersect_union_minus_of_node_selections(plate):
    # rows of 5 nodes: node i + 5 j at (i, j); left = [0, 5, 10], bottom = [0 … 4]
    box = sel.nodes_in_box(plate, -1, 1, 0.5, 2)                 # [0, 1] × [0.5, 2]
    np.testing.assert_array_equal(box, [5, 6, 10, 11])
    np.testing.assert_array_equal(sel.intersect(plate, "left", box), [5, 10])
    np.testing.assert_array_equal(sel.intersect(plate, "bottom", sel.nodes_on_line(
        plate, p0=(1, 0), p1=(3, 0))), [1, 2, 3])                 # group ∩ segment
    np.testing.assert_array_equal(sel.intersect(plate, "left", "bottom", "corners"), [0])
    np.testing.assert_array_equal(sel.union(plate, "left", [12, 5, 0]), [0, 5, 10, 12])
    np.testing.assert_array_equal(sel.minus(plate, "bottom", [0], "right"), [1, 2, 3])
    np.testing.assert_array_equal(sel.intersect(plate, [3, 1, 3]), [1, 3])   # sorted, once


def test_an_empty_intersection_names_what_each_part_selected(plate):
    box = sel.nodes_in_box(plate, 2, 4, 1, 2)                    # 6 nodes, none on the left
    with pytest.raises(fem.ModelError) as err:
        sel.intersect(plate, "left", box, names=["group 'left'", "the box [2, 4, 1, 2]"])
    assert str(err.value) == ("body 'plate': group 'left' has 3 nodes, the box [2, 4, 1, 2] "
                              "has 6, none in both")
    with pytest.raises(fem.ModelError) as err:                   # default names
        sel.intersect(plate, "left", "right", [2])
    assert str(err.value) == ("body 'plate': group 'left' has 3 nodes, group 'right' has 3, "
                              "selection 3 has 1, none in all 3")
    with pytest.raises(fem.ModelError, match=r"group 'left' has 3 nodes, all of them are "
                                             r"in selection 2: nothing is left"):
        sel.minus(plate, "left", [0, 5, 10, 11])
    with pytest.raises(fem.ModelError, match="none of selection 1, selection 2 selects a"):
        sel.union(plate, [], [])
    with pytest.raises(fem.ModelError, match="no node group 'base'"):
        sel.intersect(plate, "base", box)
    with pytest.raises(fem.ModelError, match="node 15 is not a node of the body"):
        sel.union(plate, [15])
    with pytest.raises(fem.ModelError, match="2 names for 3 selections"):
        sel.intersect(plate, "left", "right", "top", names=["a", "b"])


def test_edge_selections_compose_with_edges_and_with_nodes(plate):
    # top edges run right to left (counter-clockwise): [11, 10], [12, 11], …
    box = sel.nodes_in_box(plate, 1, 4, 1, 2)                    # nodes: the box's corners
    e = sel.intersect_edges(plate, "top", box)                   # edges with both nodes in it
    np.testing.assert_array_equal(e, [[12, 11], [13, 12], [14, 13]])
    np.testing.assert_array_equal(sel.intersect_edges(plate, "top", [[12, 13]]), [[13, 12]])
    np.testing.assert_array_equal(sel.intersect_edges(plate, [[12, 13]], "top"), [[12, 13]])
    np.testing.assert_array_equal(sel.edges_with_nodes(plate, "right"), [[4, 9], [9, 14]])
    u = sel.union_edges(plate, "right", [[14, 9]], sel.edges_on_line(plate, y=2))
    np.testing.assert_array_equal(u, [[4, 9], [9, 14], [11, 10], [12, 11], [13, 12],
                                      [14, 13]])                 # each edge once
    np.testing.assert_array_equal(sel.minus_edges(plate, "top", [11, 12, 13]),
                                  [[11, 10], [14, 13]])          # minus the edges of nodes
    with pytest.raises(fem.ModelError) as err:     # the lower row's boundary edges: 4 + 1 + 1
        sel.intersect_edges(plate, "top", sel.nodes_in_box(plate, 0, 4, 0, 1))
    assert str(err.value) == ("body 'plate': edge group 'top' has 4 edges, selection 2 has "
                              "6, none in both")
    with pytest.raises(fem.ModelError, match="edge group 'left' has 2 edges, all of them "
                                             "are in selection 2: nothing is left"):
        sel.minus_edges(plate, "left", [0, 5, 10])
    with pytest.raises(fem.ModelError, match=r"got an array of shape \(1, 3\)"):
        sel.intersect_edges(plate, [[0, 1, 2]])


def test_nearest_node_among_a_selection(plate):
    assert sel.nearest_node(plate, (3.2, 0.9)) == 8
    assert sel.nearest_node(plate, (3.2, 0.9), among="top") == 13
    assert sel.nearest_node(plate, (3.2, 0.9), among=[0, 14]) == 14
    with pytest.raises(fem.ModelError, match="among no node"):
        sel.nearest_node(plate, (0, 0), among=[])


def _ring():
    """A steel saddle: the lower half of a ring, r 0.5 … 0.6 m about the origin, 18 cells
    of 10° along the arcs, 2 through the wall, 0.02 m thick (plane stress)."""
    mesh = fem.ring_sector((0.0, 0.0), 0.5, 0.6, 180.0, 360.0, n=18, n_wall=2)
    return fem.continuum("ring", mesh, fem.Material(2e11, 0.3), thickness=0.02)


def _resultant(body, edges, pressure):
    model = fem.Model([body], load_cases={"p": [fem.EdgeLoad("ring", edges, pressure)]})
    dofs = fem.number_dofs(model)
    return fem.resultant(dofs, fem.load_vector(model, dofs, "p"))


def test_a_pressure_on_part_of_a_ring_s_inner_arc_by_group_and_box():
    """Issue 21: the load meant for "group inner within this box" (the inner arc from
    -120° to -60°, whose end nodes are at x = ±0.25 m) comes out as meant, -24,000 N.

    A pressure p pushing into the body on a polygon of straight edges sums to p t times
    the chord from its first to its last node turned by 90° (each edge gives p t L_e
    along its inner normal; the normals of a closed polygon sum to zero): here
    |chord| = 2 · 0.5 sin 30° = 0.5 m exactly (the mesh's nodes are on the circle to
    1e-16), so Fy = -p t 0.5 = -2.4e6 · 0.02 · 0.5 = -24,000 N, to round-off, not to the
    discretisation. The polygonal length actually loaded is 6 · 2 · 0.5 sin 5° = 0.52293 m
    (the arc itself π/6 · 0.5 = 0.52360 m); pressure × that length × t = 25,100 N is not
    the resultant, as the edges' forces partly cancel sideways. The normals pass through
    the centre: M = 0 about the origin."""
    ring = _ring()
    box = sel.nodes_in_box(ring, -0.26, 0.26, -np.inf, -0.4)      # also outer-arc nodes
    e = sel.intersect_edges(ring, "inner", box)
    assert len(e) == 6
    X = ring.nodes[np.unique(e)]
    np.testing.assert_allclose(np.degrees(np.arctan2(X[:, 1], X[:, 0])).min(), -120.0)
    np.testing.assert_allclose(np.hypot(*(ring.nodes[e[:, 1]] - ring.nodes[e[:, 0]]).T).sum(),
                               6 * 2 * 0.5 * np.sin(np.radians(5)), rtol=1e-12)
    fx, fy, m = _resultant(ring, e, 2.4e6)
    assert fy == pytest.approx(-24_000.0, rel=1e-9)
    assert abs(fx) < 1e-9 * 24_000 and abs(m) < 1e-9 * 24_000 * 0.6
    # the nearest selection, the box alone, also takes the 4 outer-arc edges in it, whose
    # pressure pushes up: -p t (0.5 - 2 · 0.6 sin 20°) = -4,299.6 N, not -24,000 N
    wrong = sel.edges_in_box(ring, -0.26, 0.26, -np.inf, -0.4)
    assert len(wrong) == 10
    assert _resultant(ring, wrong, 2.4e6)[1] == pytest.approx(
        -2.4e6 * 0.02 * (0.5 - 1.2 * np.sin(np.radians(20))), rel=1e-9)
