"""Likely user mistakes give a warning with the result, naming what to check
(issue 9). Each model is the bundled block on block (N, m, Pa) with one mistake; the
unchanged model gives no warning."""

from pathlib import Path

import pytest

from contactlcp.analysis import solve
from contactlcp.io import loads

BASE = (Path(__file__).parents[2] / "examples" / "block_on_block.toml").read_text()


def solved(text):
    return solve(loads(text, "model.toml").contact_model)


def test_the_bundled_model_has_no_warning():
    res = solved(BASE)
    assert res.status == "solved" and res.warnings == []


def test_side_a_on_the_top_of_the_block_is_flagged():
    # the block would "fall" through its own height of 1 m to close a 1 m "gap"
    res = solved(BASE.replace('a = { body = "upper", nodes = "bottom" }',
                              'a = { body = "upper", nodes = "top" }'))
    text = " ".join(res.warnings)
    assert "side A (body 'upper') faces away from side B" in text
    assert "initial gap" in text and "more than half the depth of the body" in text


def test_a_curved_side_whose_ends_are_far_from_b_is_not_flagged():
    """The shipped roller_on_block.toml: the arc's ends stand the segment's height (0.02 m,
    the roller's whole depth) above the block, by the roller's shape; its lowest node
    touches. Before, its farthest node raised "the two sides are far apart"."""
    from contactlcp.contact.pairs import build_pairs   # noqa: F401  (pairs only)
    from contactlcp.io import load_model
    mf = load_model(Path(__file__).parents[2] / "examples" / "roller_on_block.toml")
    prep = mf.prepare()
    assert not [w for w in prep.warnings if "far apart" in w]
    assert float(prep.pairs.g0.max()) == pytest.approx(0.02, rel=1e-6)   # the ends
    assert float(prep.pairs.g0.min()) < 1e-9                              # the touch


def test_young_modulus_in_mpa_is_flagged_by_the_displacement():
    res = solved(BASE.replace("E = 30.0e9", "E = 30.0e3"))
    assert res.status == "solved"
    w = [x for x in res.warnings if "small-displacement theory does not hold" in x]
    assert len(w) == 1 and "E in MPa" in w[0]
    # the displacement it quotes is the model's largest, in a 3 m model
    umax = float(w[0].split("largest displacement, ")[1].split()[0])
    assert umax > 0.05 * 3.0


def test_a_reversed_normal_is_named_with_the_mechanism():
    res = solved(BASE.replace("friction = 0.5", "friction = 0.5\nnormal = [0.0, -1.0]"))
    assert res.status == "mechanism"
    assert any("the given normal (0, -1) points from side A into side B" in w
               for w in res.warnings)


def test_gravity_on_bodies_without_density_is_flagged():
    res = solved(BASE.replace("density = 2500.0\n", ""))
    assert any("no density" in w and "'upper'" in w for w in res.warnings)


@pytest.mark.parametrize("field", ["bottom", "top"])
def test_warnings_are_written_to_the_summary(tmp_path, field):
    import json
    from contactlcp.cli import main
    path = tmp_path / "m.toml"
    path.write_text(BASE.replace('a = { body = "upper", nodes = "bottom" }',
                                 f'a = {{ body = "upper", nodes = "{field}" }}'))
    main(["solve", str(path), "--out", str(tmp_path / "out"), "--no-figures"])
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert (len(summary["warnings"]) > 0) == (field == "top")


def test_no_support_at_all_is_named_as_such():
    from contactlcp.errors import ModelError
    text = BASE.replace('[[supports]]\nbody = "lower"\nnodes = "bottom"\ndofs = "uv"\n', "")
    with pytest.raises(ModelError) as e:
        solved(text)
    msg = str(e.value)
    # before: "... singular although every body is held", which is false
    assert "no support at all" in msg and "although every body is held" not in msg
    assert "bodies 'lower', 'upper' can move together freely" in msg
