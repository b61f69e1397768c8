"""Selections of a model file compose (issue 21, item 4): ``all = [...]`` (intersection),
``any = [...]`` (union), ``within = …`` and ``except = …`` on any form, ``{ group = … }``,
and ``{ nodes = … }`` for edges; each maps onto ``fem.selection.intersect / union /
minus`` (``*_edges``), and an empty result names what each part selected."""

import numpy as np
import pytest

from contactlcp import fem
from contactlcp.errors import ModelError
from contactlcp.fem import selection as sel
from contactlcp.io import loads

# rows of 5 nodes: node i + 5 j at (i, j); groups left [0, 5, 10], bottom [0 … 4], …
PLATE = """
[materials.steel]
E = 2.0e11
nu = 0.3
[[bodies]]
name = "plate"
material = "steel"
mesh = { rectangle = { x = [0.0, 4.0], y = [0.0, 2.0], n = [4, 2] } }
"""

# the lower half of a ring about the origin, r 0.5 … 0.6 m, cells of 10°, 0.02 m thick
RING = """
[materials.steel]
E = 2.0e11
nu = 0.3
[[bodies]]
name = "ring"
material = "steel"
thickness = 0.02
mesh = { ring_sector = { centre = [0.0, 0.0], r_inner = 0.5, r_outer = 0.6, angle_from = 180.0, angle_to = 360.0, n = 18, n_wall = 2 } }
"""


def support_nodes(form: str, text: str = PLATE) -> np.ndarray:
    mf = loads(text + f'[[supports]]\nbody = "plate"\nnodes = {form}\n', "model.toml")
    body = mf.model.bodies[0]
    return np.sort(body.node_ids(mf.model.supports[0].nodes))


def load_edges(form: str, text: str = PLATE, body: str = "plate") -> np.ndarray:
    mf = loads(text + f'[[loads]]\ntype = "edge"\nbody = "{body}"\nedges = {form}\n'
               "pressure = 1.0\n", "model.toml")
    (load,) = mf.model.load_cases["default"]
    return mf.model.body(body).edge_ids(load.edges)


def message(text: str) -> str:
    with pytest.raises(ModelError) as err:
        loads(text, "model.toml")
    return str(err.value)


@pytest.mark.parametrize("form, expected", [
    ('{ group = "left" }', [0, 5, 10]),
    ('{ group = "left", within = { box = [-1.0, 1.0, 0.5, 2.0] } }', [5, 10]),
    ('{ all = ["left", { box = [-1.0, 1.0, 0.5, 2.0] }] }', [5, 10]),
    ('{ all = ["bottom", { segment = [[1.0, 0.0], [3.0, 0.0]] }] }', [1, 2, 3]),
    ('{ all = ["left", "bottom", "corners"] }', [0]),
    ('{ any = ["left", [12, 5, 0]] }', [0, 5, 10, 12]),
    ('{ group = "bottom", except = { any = [[0], "right"] } }', [1, 2, 3]),
    ('{ box = [0.0, 4.0, 0.0, 1.0], except = "bottom" }', [5, 6, 7, 8, 9]),
    ('{ y = 2.0, within = { box = [1.0, 3.0, -inf, inf] }, except = [12] }', [11, 13]),
    ('{ near = [3.2, 0.9], within = "top" }', [13]),
    ('{ any = [{ near = [0.0, 0.0] }, { all = ["top", { x = 4.0 }] }] }', [0, 14]),
])
def test_node_selections_compose(form, expected):
    np.testing.assert_array_equal(support_nodes(form), expected)


def test_a_composed_selection_is_what_the_api_gives():
    mf = loads(PLATE + '[[supports]]\nbody = "plate"\nnodes = { group = "left", within = '
               '{ box = [-1.0, 1.0, 0.5, 2.0] }, except = [10] }\n', "model.toml")
    b = mf.model.body("plate")
    want = sel.minus(b, sel.intersect(b, "left", sel.nodes_in_box(b, -1, 1, 0.5, 2)), [10])
    np.testing.assert_array_equal(mf.model.supports[0].nodes, want)
    assert mf.model.supports[0].label == (
        "supports[0] (nodes { group = 'left', within = { box = [-1.0, 1.0, 0.5, 2.0] }, "
        "except = [10] } of body 'plate', uv)")


@pytest.mark.parametrize("form, expected", [
    ('{ group = "top" }', [[11, 10], [12, 11], [13, 12], [14, 13]]),
    ('{ group = "top", within = { box = [1.0, 4.0, 1.0, 2.0] } }',
     [[12, 11], [13, 12], [14, 13]]),
    ('{ all = ["top", { nodes = { box = [1.0, 4.0, 1.0, 2.0] } }] }',
     [[12, 11], [13, 12], [14, 13]]),
    ('{ nodes = "right" }', [[4, 9], [9, 14]]),
    ('{ any = ["right", [[14, 9]], { y = 2.0 }] }',
     [[4, 9], [9, 14], [11, 10], [12, 11], [13, 12], [14, 13]]),
    ('{ group = "top", except = { nodes = [11, 12, 13] } }', [[11, 10], [14, 13]]),
    ('{ y = 2.0, except = [[12, 13]] }', [[11, 10], [12, 11], [14, 13]]),
])
def test_edge_selections_compose(form, expected):
    np.testing.assert_array_equal(load_edges(form), expected)


def test_a_pressure_on_a_ring_s_inner_arc_within_a_box_is_what_was_meant():
    """The ring of issue 21: the group "inner" within the box takes the inner arc from
    -120° to -60° (6 edges); p t × its chord 0.5 m = 2.4e6 · 0.02 · 0.5 = 24,000 N
    (tests/fem/test_selection.py explains why the chord). The box alone takes the outer
    arc's edges too: -4,299.6 N."""
    base = RING + '[[loads]]\ntype = "edge"\nbody = "ring"\npressure = 2.4e6\nedges = '

    def fy(form):
        mf = loads(base + form + "\n", "model.toml")
        dofs = fem.number_dofs(mf.model)
        return fem.resultant(dofs, fem.load_vector(mf.model, dofs))[1]

    assert fy('{ group = "inner", within = { box = [-0.26, 0.26, -inf, -0.4] } }') == \
        pytest.approx(-24_000.0, rel=1e-9)
    assert fy('{ all = ["inner", { box = [-0.26, 0.26, -inf, -0.4] }] }') == \
        pytest.approx(-24_000.0, rel=1e-9)
    assert fy("{ box = [-0.26, 0.26, -inf, -0.4] }") == pytest.approx(
        -2.4e6 * 0.02 * (0.5 - 1.2 * np.sin(np.radians(20))), rel=1e-9)


def test_an_empty_intersection_names_each_part_and_its_count():
    m = message(RING + '[[loads]]\ntype = "edge"\nbody = "ring"\npressure = 1.0\nedges = '
                '{ group = "inner", within = { box = [-0.26, 0.26, 0.1, inf] } }\n')
    assert m == ("model.toml: loads[0].edges.within: body 'ring': edge group 'inner' has 18 "
                 "edges, the box [-0.26, 0.26, 0.1, inf] has 0, none in both (its nodes "
                 "span x -0.6 … 0.6, y -0.6 … 7.34788e-17)")
    m = message(PLATE + '[[supports]]\nbody = "plate"\nnodes = { all = ["left", '
                '{ box = [2.0, 4.0, 1.0, 2.0] }, [0]] }\n')
    assert m == ("model.toml: supports[0].nodes.all: body 'plate': group 'left' has 3 nodes, "
                 "the box [2, 4, 1, 2] has 6, the node list [0] has 1, none in all 3 (its "
                 "nodes span x 0 … 4, y 0 … 2)")


@pytest.mark.parametrize("form, expected", [
    ('{ group = "left", except = "right" }',
     "supports[0].nodes.except: group 'right' has no node in group 'left': except removes "
     "nothing"),
    ('{ group = "left", except = { x = 0.0 } }',
     "supports[0].nodes.except: body 'plate': group 'left' has 3 nodes, all of them are in "
     "the line x = 0: nothing is left"),
    ('{ box = [5.0, 6.0, 0.0, 1.0], except = "right" }',
     "supports[0].nodes: selects no node of body 'plate' (its nodes span x 0 … 4, y 0 … 2)"),
    ('{ group = "left", tol = 0.1 }',
     "supports[0].nodes.tol: a tolerance does not apply to 'group' (give it inside the part "
     "it is for); it applies to x, y, segment, box"),
    ('{ all = [] }',
     "supports[0].nodes.all: expected an array of selections (their intersection), e.g. all "
     "= [\"inner\", { box = [0.0, 1.0, 0.0, 1.0] }], got the array []"),
    ('{ any = ["left", { box = [0.0, 1.0] }] }',
     "supports[0].nodes.any[1].box: expected [xmin, xmax, ymin, ymax] (inf and -inf "
     "allowed), got the array [0.0, 1.0]"),
    ('{ all = ["left", "lef"] }',
     "supports[0].nodes.all[1]: body 'plate' has no node group 'lef' (did you mean 'left'?); "
     "known node groups: bottom, corners, left, right, top"),
    ('{ group = "left", inside = "top" }',
     "supports[0].nodes.inside: unknown key 'inside' in a node selection; known keys: group, "
     "x, y, segment, box, near, all, any, within, except, tol"),
    ('{ near = [0.0, 0.0], within = [] }',
     "supports[0].nodes.near: body 'plate': nearest_node among no node (the selection given "
     "as among= is empty)"),
])
def test_composition_errors_name_the_field(form, expected):
    assert message(PLATE + f'[[supports]]\nbody = "plate"\nnodes = {form}\n') == \
        f"model.toml: {expected}"


def test_selections_nested_too_deep_are_refused():
    form = '"left"'
    for _ in range(9):
        form = f"{{ all = [{form}] }}"
    m = message(PLATE + f'[[supports]]\nbody = "plate"\nnodes = {form}\n')
    assert m.startswith("model.toml: supports[0].nodes" + ".all[0]" * 8 + ": selections "
                        "are nested more than 8 deep")


def test_edge_selection_errors():
    m = message(PLATE + '[[loads]]\ntype = "edge"\nbody = "plate"\npressure = 1.0\nedges = '
                '{ group = "top", except = "bottom" }\n')
    assert m == ("model.toml: loads[0].edges.except: edge group 'bottom' has no edge in edge "
                 "group 'top': except removes nothing")
    m = message(PLATE + '[[loads]]\ntype = "edge"\nbody = "plate"\npressure = 1.0\nedges = '
                '{ all = ["top", { nodes = { x = 0.0 } }] }\n')
    assert m == ("model.toml: loads[0].edges.all: body 'plate': edge group 'top' has 4 "
                 "edges, the edge set of the line x = 0 has 2, none in both (its nodes span "
                 "x 0 … 4, y 0 … 2)")


def test_composed_selections_in_interfaces_and_beam_loads():
    mf = loads(PLATE + """
[[bodies]]
name = "base"
material = "steel"
mesh = { rectangle = { x = [0.0, 4.0], y = [-1.0, 0.0], n = [4, 1] } }
[[supports]]
body = "base"
nodes = "bottom"
[[interfaces]]
name = "joint"
a = { body = "plate", nodes = { group = "bottom", except = { near = [4.0, 0.0] } } }
b = { body = "base", nodes = { all = ["top", { box = [-inf, 3.5, -inf, inf] }] } }
""", "model.toml")
    (iface,) = mf.contact_model.interfaces
    np.testing.assert_array_equal(iface.nodes_a, [0, 1, 2, 3])
    np.testing.assert_array_equal(iface.nodes_b, [5, 6, 7, 8])
    frame = loads("""
[materials.steel]
E = 2.0e11
[[bodies]]
name = "beam"
material = "steel"
element = "beam"
area = 0.01
inertia = 1.0e-5
mesh = { line = { from = [0.0, 0.0], to = [4.0, 0.0], n = 4 } }
[[loads]]
type = "beam"
body = "beam"
qy = -1.0
elements = { box = [1.0, inf, -inf, inf], except = { x = 4.0 } }
""", "model.toml")
    (load,) = frame.model.load_cases["default"]
    np.testing.assert_array_equal(load.elements, [1, 2])
