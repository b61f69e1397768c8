"""Errors in a model file name the file, the table and the field, and say what is
expected. Each case edits one line of a small valid model."""

import pytest

from contactlcp.errors import ModelError
from contactlcp.io import FileError, load_model, loads

BASE = """\
title = "two blocks"
[units]
force = "N"
[solver]
algorithm = "compression"
[materials.concrete]
E = 3.0e10
nu = 0.2
density = 2500.0
[materials.rock]
E = 5.0e10
nu = 0.25
[[bodies]]
name = "lower"
material = "rock"
mesh = { rectangle = { x = [0.0, 2.0], y = [-1.0, 0.0], n = [4, 2] } }
[[bodies]]
name = "upper"
material = "concrete"
plane = "strain"
mesh = { rectangle = { x = [0.0, 2.0], y = [0.0, 1.0], n = [4, 2] } }
[[supports]]
body = "lower"
nodes = "bottom"
[[loads]]
type = "edge"
body = "upper"
edges = "top"
pressure = 1.0e5
[[interfaces]]
name = "joint"
a = { body = "upper", nodes = "bottom" }
b = { body = "lower", nodes = "top" }
friction = 0.5
"""


def edit(old: str, new: str) -> str:
    assert BASE.count(old) == 1, old
    return BASE.replace(old, new)


def message(text: str) -> str:
    with pytest.raises(ModelError) as err:
        loads(text, "model.toml")
    return str(err.value)


def test_the_base_model_is_valid():
    mf = loads(BASE, "model.toml")
    assert [b.name for b in mf.model.bodies] == ["lower", "upper"]
    assert mf.solve().success


def test_unknown_material_lists_the_known_ones():
    m = message(edit('material = "concrete"', 'material = "conrete"'))
    assert m == ("model.toml: bodies[1].material: unknown material 'conrete' (did you mean "
                 "'concrete'?); known: concrete, rock")


def test_unknown_key_suggests_the_near_one():
    m = message(edit("friction = 0.5", "fricton = 0.5"))
    assert m.startswith("model.toml: interfaces[0].fricton: unknown key 'fricton' in an "
                        "interface (did you mean 'friction'?); known keys: name, a, b, ")


def test_unknown_top_level_table_suggests_the_near_one():
    m = message(edit("[solver]", "[solvers]"))
    assert m.startswith("model.toml: solvers: unknown key 'solvers' in a model file (did you "
                        "mean 'solver'?)")


def test_missing_required_field():
    m = message(edit('material = "rock"\n', ""))
    assert m == ("model.toml: bodies[0].material: missing required field; expected the name "
                 "of a material of [materials]")


def test_wrong_type_of_cell_counts():
    m = message(edit("n = [4, 2] } }\n[[bodies]]", "n = [4, 2.5] } }\n[[bodies]]"))
    assert m == ("model.toml: bodies[0].mesh.rectangle.n: expected two cell counts [nx, ny], "
                 "integers >= 1, got the array [4, 2.5]")


def test_wrong_type_string_for_a_number():
    m = message(edit("E = 3.0e10", 'E = "30 GPa"'))
    assert m == ("model.toml: materials.concrete.E: expected Young's modulus E [stress] > 0, "
                 "got the string '30 GPa'")


def test_bad_element_kind():
    m = message(edit('plane = "strain"', 'element = "q9"\nplane = "strain"'))
    assert m == ("model.toml: bodies[1].element: unknown element 'q9'; expected one of q4, "
                 "q4i, t3, q8, t6, beam, truss")


def test_frame_element_on_a_rectangle_mesh():
    m = message(edit('plane = "strain"', 'element = "beam"'))
    assert m.startswith("model.toml: bodies[1].element: 'beam' is a frame element, but the "
                        "mesh is a rectangle")


def test_selection_that_selects_nothing():
    m = message(edit('b = { body = "lower", nodes = "top" }',
                     'b = { body = "lower", nodes = { y = 5.0 } }'))
    assert m == ("model.toml: interfaces[0].b.nodes: selects no node of body 'lower' (its "
                 "nodes span x 0 … 2, y -1 … 0)")


def test_selection_by_an_unknown_group():
    m = message(edit('nodes = "bottom"\n[[loads]]', 'nodes = "botom"\n[[loads]]'))
    assert m == ("model.toml: supports[0].nodes: body 'lower' has no node group 'botom' (did "
                 "you mean 'bottom'?); known node groups: bottom, corners, left, right, top")


def test_selection_with_two_forms():
    m = message(edit('nodes = "bottom"\n[[loads]]', 'nodes = { x = 0.0, y = 0.0 }\n[[loads]]'))
    assert m == ("model.toml: supports[0].nodes: a node selection: give exactly one of "
                 "group, x, y, segment, box, near, all, any (got x, y); to combine forms "
                 "write all = [...] (in every one), any = [...] (in any) or add within = "
                 "... or except = ...")


def test_near_is_not_an_edge_selection():
    m = message(edit('edges = "top"', "edges = { near = [0.0, 1.0] }"))
    assert m.startswith("model.toml: loads[0].edges.near: 'near' selects one node, not edges")


def test_negative_friction_names_the_field_and_the_range():
    m = message(edit("friction = 0.5", "friction = -0.5"))
    assert m.startswith("model.toml: interfaces[0].friction: -0.5 is not a friction "
                        "coefficient 0 <= f <= 10000")


def test_a_huge_friction_coefficient_is_refused_with_rough_suggested():
    m = message(edit("friction = 0.5", "friction = 1e300"))
    assert m.startswith("model.toml: interfaces[0].friction: 1e+300 is not")
    assert 'write friction = "rough"' in m


def test_toml_syntax_error_gives_the_line():
    m = message(edit("friction = 0.5", "friction = = 0.5"))
    line = BASE.splitlines().index("friction = 0.5") + 1
    assert m == f"model.toml: line {line}, column 12: TOML syntax error: Invalid value"


def test_interface_referencing_an_unknown_body():
    m = message(edit('b = { body = "lower"', 'b = { body = "lowr"'))
    assert m == ("model.toml: interfaces[0].b.body: unknown body 'lowr' (did you mean "
                 "'lower'?); known: lower, upper")


def test_poisson_ratio_rejected_by_the_fem_layer_is_prefixed_with_the_table():
    m = message(edit("nu = 0.2\n", "nu = 0.6\n"))
    assert m.startswith("model.toml: bodies[1]: body 'upper': Poisson's ratio ν = 0.6 is "
                        "outside (−1, 0.5)")


def test_negative_thickness_rejected_by_the_fem_layer():
    m = message(edit('plane = "strain"', "thickness = -1.0"))
    assert m.startswith("model.toml: bodies[1]: body 'upper': thickness")
    assert "-1.0" in m


def test_zero_cells():
    m = message(edit("n = [4, 2] } }\n[[bodies]]", "n = [0, 2] } }\n[[bodies]]"))
    assert m.startswith("model.toml: bodies[0].mesh.rectangle.n: expected two cell counts")


def test_missing_mesh_file():
    m = message(edit("mesh = { rectangle = { x = [0.0, 2.0], y = [0.0, 1.0], n = [4, 2] } }",
                     'mesh = { file = "upper.msh" }'))
    assert m.startswith("model.toml: bodies[1].mesh.file: mesh file ")
    assert m.endswith("upper.msh' does not exist")


def test_unknown_load_type():
    m = message(edit('type = "edge"', 'type = "pressure"'))
    assert m == ("model.toml: loads[0].type: unknown type 'pressure'; expected one of nodal, "
                 "edge, beam, gravity")


def test_field_of_another_load_type():
    m = message(edit('type = "edge"', 'type = "nodal"'))
    assert m.startswith("model.toml: loads[0].edges: unknown key 'edges' in a nodal load (did "
                        "you mean 'nodes'?)")


def test_unknown_load_case_in_cases():
    m = message(BASE + "[cases]\ndefualt = 1.0\n")
    assert m == ("model.toml: cases.defualt: no load case 'defualt' (did you mean 'default'?); "
                 "the [[loads]] define: default")


def test_unknown_algorithm():
    m = message(edit('algorithm = "compression"', 'algorithm = "lemke"'))
    assert m == ("model.toml: solver.algorithm: unknown algorithm 'lemke'; expected one of "
                 "compression, load")


def test_bad_support_dofs_from_the_fem_layer():
    m = message(edit('nodes = "bottom"\n[[loads]]', 'nodes = "bottom"\ndofs = "xy"\n[[loads]]'))
    assert m.startswith("model.toml: supports[0]: support on body 'lower': dofs ")
    assert "'xy'" in m


def test_duplicate_body_name():
    m = message(edit('name = "upper"', 'name = "lower"'))
    assert m.startswith("model.toml: bodies[1].name: a body named 'lower' is defined twice")


def test_base_point_needs_a_rigid_base():
    m = message(edit("friction = 0.5", "friction = 0.5\nbase_point = [0.0, 0.0]"))
    assert m.startswith("model.toml: interfaces[0].base_point: base_point is for a rigid base")


def test_errors_are_file_errors_with_file_and_path():
    with pytest.raises(FileError) as err:
        loads(edit("nu = 0.2\n", "nu = 0.6\n"), "model.toml")
    assert (err.value.file, err.value.path) == ("model.toml", "bodies[1]")


def test_load_model_names_the_path(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(edit('material = "concrete"', 'material = "conrete"'))
    with pytest.raises(ModelError, match=r"^.*bad\.toml: bodies\[1\]\.material: unknown "):
        load_model(path)


def test_missing_file(tmp_path):
    with pytest.raises(ModelError, match=r"nope\.toml: cannot read the model file"):
        load_model(tmp_path / "nope.toml")
