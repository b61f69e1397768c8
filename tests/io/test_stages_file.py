"""Load histories in a model file: supports in a load case, ``[[stages]]`` and
``[history]`` (docs/model-format.md), the staged examples, and the errors of each."""

from pathlib import Path

import numpy as np
import pytest

from contactlcp import fem
from contactlcp.errors import ModelError
from contactlcp.io import FileError, load_model, loads
from contactlcp.stages import Monitor, Stage

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"

# a block on a fixed block, its loads in two cases; [[stages]] are appended per test
BASE = """\
[materials.concrete]
E = 3.0e10
nu = 0.2
density = 2500.0
[[bodies]]
name = "lower"
material = "concrete"
mesh = { rectangle = { x = [0.0, 2.0], y = [-1.0, 0.0], n = [4, 2] } }
[[bodies]]
name = "upper"
material = "concrete"
mesh = { rectangle = { x = [0.0, 2.0], y = [0.0, 1.0], n = [4, 2] } }
[[supports]]
body = "lower"
nodes = "bottom"
[[loads]]
case = "weight"
type = "gravity"
[[loads]]
case = "push"
type = "edge"
body = "upper"
edges = "top"
shear = -1.0e4
[[interfaces]]
name = "joint"
a = { body = "upper", nodes = "bottom" }
b = { body = "lower", nodes = "top" }
friction = 0.5
"""

SETTLE = """
[[supports]]
body = "lower"
nodes = { near = [2.0, 0.0] }
dofs = "v"
value = -0.002
case = "settle"
"""


def message(text: str) -> str:
    with pytest.raises(ModelError) as err:
        loads(text, "model.toml")
    assert isinstance(err.value, FileError)
    return str(err.value)


# -- supports in a load case ---------------------------------------------------------

def test_a_support_with_a_case_is_scaled_by_its_factor():
    mf = loads(BASE + SETTLE, "model.toml")
    support = mf.model.supports[-1]
    assert support.case == "settle" and support.value == -0.002
    assert mf.model.load_cases["settle"] == []          # created: no load uses it
    node = fem.selection.nearest_node(mf.model.body("lower"), (2.0, 0.0))
    dof = fem.number_dofs(mf.model).dofs("lower", np.array([node]), "v")[0, 0]
    for factors, expected in (({"settle": 0.5}, -0.001), ({"settle": 1.0}, -0.002),
                              ({"weight": 1.0}, 0.0)):
        system = fem.assemble(mf.model, factors)
        (k,) = np.flatnonzero(system.fixed == dof)
        assert system.values[k] == pytest.approx(expected, rel=1e-15)
        # every other prescribed value is the fixed base's 0
        assert np.count_nonzero(system.values) == (expected != 0.0)


def test_a_support_may_share_its_case_with_loads():
    mf = loads(BASE + SETTLE.replace('"settle"', '"push"'), "model.toml")
    assert len(mf.model.load_cases["push"]) == 1 and mf.model.supports[-1].case == "push"


@pytest.mark.parametrize("case, expected", [
    ('""', "supports[1].case: a load-case name must not be empty or blank; leave case "
           "out for a support applied in full always"),
    ("3", "supports[1].case: expected a load-case name (text), got the integer 3"),
])
def test_a_bad_support_case_names_the_field(case, expected):
    assert expected in message(BASE + SETTLE.replace('"settle"', case))


def test_a_misspelt_support_key_suggests_case():
    assert "(did you mean 'case'?)" in message(BASE + SETTLE.replace("case =", "cas ="))


@pytest.mark.parametrize("other, at", [
    ("", "with every load case at factor 0"),              # the same DOF, no case
    ('case = "other"', "with only case 'other' applied"),  # the same DOF, another case
])
def test_one_dof_in_two_cases_is_an_error(other, at):
    twice = SETTLE + SETTLE.replace('case = "settle"', other)
    msg = message(BASE + twice)
    assert "model.toml: supports: " + at in msg
    assert "is prescribed twice with different values" in msg
    assert "supports of different load cases" in msg


def test_one_dof_twice_in_the_same_case_with_the_same_value_is_fine():
    mf = loads(BASE + SETTLE + SETTLE, "model.toml")
    assert [s.case for s in mf.model.supports] == [None, "settle", "settle"]


# -- [[stages]] and [history] --------------------------------------------------------

STAGES = """
[[stages]]
name = "weight"
factors = { weight = 1.0 }
[[stages]]
name = "push"
grow = { push = 1.0 }
until = "mechanism"
max_parameter = 50.0
[history]
monitor = { body = "upper", node = { near = [2.0, 1.0] }, component = "u" }
"""


def staged(old: str = "", new: str = "") -> str:
    text = BASE + STAGES
    if old:
        assert text.count(old) == 1, old
        text = text.replace(old, new)
    return text


def test_stages_and_monitor_are_read_into_the_contact_model():
    mf = loads(staged(), "model.toml")
    weight, push = mf.contact_model.stages
    assert weight == Stage("weight", factors={"weight": 1.0})
    assert push == Stage("push", grow={"push": 1.0}, until="mechanism", max_parameter=50.0)
    assert push.open_ended and not weight.open_ended
    # the upper block's nodes 0 … 14, row by row: (2, 1) is the last
    assert mf.contact_model.monitor == Monitor("upper", 14, "u")
    assert mf.contact_model.case is None


def test_without_stages_the_contact_model_has_none():
    mf = loads(BASE, "model.toml")
    assert mf.contact_model.stages is None and mf.contact_model.monitor is None


@pytest.mark.parametrize("node, expected", [
    ("", None),                                          # the mean over the body
    ("node = 3,", 3),                                    # a local index
    ('node = "corners",', None),                         # see the error test
])
def test_the_monitored_node(node, expected):
    text = staged('node = { near = [2.0, 1.0] }, component = "u"', f'{node} component = "v"')
    if "corners" in node:
        assert "selects 4 nodes" in message(text)
        return
    assert loads(text, "model.toml").contact_model.monitor == Monitor("upper", expected, "v")


def test_a_history_may_go_without_a_monitor():
    mf = loads(staged("[history]\nmonitor = { body = \"upper\", node = { near = [2.0, 1.0] }, "
                      "component = \"u\" }\n", ""), "model.toml")
    assert mf.contact_model.monitor is None and len(mf.contact_model.stages) == 2


def test_the_top_level_keys_include_stages_and_history():
    from contactlcp.io.model_file import TOP_KEYS
    assert {"stages", "history"} <= set(TOP_KEYS)
    assert "(did you mean 'stages'?)" in message("stage = []\n" + BASE)


# every error: (old, new) edit of the staged model, the path and the words of the message
ERRORS = [
    # the stage's own fields
    ('grow = { push', 'grow = { puhs', "stages[1].grow.puhs: no load case 'puhs' (did you "
     "mean 'push'?); the model's cases are: weight, push"),
    ('factors = { weight', 'factors = { wieght', "stages[0].factors.wieght: no load case "
     "'wieght' (did you mean 'weight'?)"),
    ('factors = { weight = 1.0 }', 'factors = { weight = "1" }', "stages[0].factors.weight: "
     "expected the factor of the case at the end of the stage, a number, got the string"),
    ('factors = { weight = 1.0 }', 'factors = { weight = nan }', "stages[0].factors.weight: "
     "expected the factor"),
    ('factors = { weight = 1.0 }', 'factors = 1.0', "stages[0].factors: expected a table "
     "{ <case name> = <number> }"),
    ('grow = { push = 1.0 }', 'grow = { push = inf }', "stages[1].grow.push: expected the "
     "rate of the growing case"),
    ('until = "mechanism"', 'until = "mechanisn"', "stages[1].until: unknown until "
     "'mechanisn' (did you mean 'mechanism'?)"),
    ('max_parameter = 50.0', 'max_parameter = 0.0', "stages[1].max_parameter: expected the "
     "largest stage parameter, a number > 0, got 0"),
    ('max_parameter = 50.0', 'max_parameter = inf', "stages[1].max_parameter: expected"),
    ('factors = { weight = 1.0 }', 'factors = { weight = 1.0 }\nmax_parameter = 3.0',
     "stages[0].max_parameter: max_parameter is for an open-ended stage"),
    ('name = "weight"', 'name = " "', "stages[0].name: a stage name must not be empty or "
     "blank"),
    ('name = "weight"', 'name = 1', "stages[0].name: expected a stage name (text)"),
    ('name = "weight"', 'nmae = "weight"', "stages[0].nmae: unknown key 'nmae' in a stage "
     "(did you mean 'name'?)"),
    # the rules of Stage.check, named by the stage's table
    ('until = "mechanism"\nmax_parameter = 50.0\n', '', "stages[1]: grow is for an "
     "open-ended stage; add until = "
     "\"mechanism\""),
    ('factors = { weight = 1.0 }', 'factors = {}', "stages[0]: the stage changes nothing; "
     "give the factors at its end"),
    ('factors = { weight = 1.0 }', '', "stages[0]: the stage changes nothing"),
    ('factors = { weight = 1.0 }', 'factors = { weight = 1.0 }\nuntil = "mechanism"',
     "stages[0]: an open-ended stage (until = 'mechanism') takes the rates of the growing "
     "cases in grow, not end factors"),
    ('grow = { push = 1.0 }', 'grow = { push = 0.0 }', "stages[1]: an open-ended stage "
     "needs a growing case"),
    ('grow = { push = 1.0 }\n', '', "stages[1]: an open-ended stage needs a growing case"),
    # the stages together
    ('[[stages]]\nname = "push"', '[[stages]]\nname = "push"\nfactors = { weight = 1.0 }\n'
     'until = "mechanism"\n[[stages]]\nname = "push2"', "stages[1]: an open-ended stage"),
    ('name = "weight"\nfactors = { weight = 1.0 }', 'grow = { weight = 1.0 }\n'
     'until = "mechanism"', "stages[0].until: an open-ended stage (until = 'mechanism') "
     "must be the last stage, but 1 more follows it"),
    ('factors = { weight = 1.0 }', 'factors = { push = 1.0 }', "stages: no stage names load "
     "case 'weight', so its 1 load would never be applied (a load history starts every case "
     "at factor 0); give it a factor in a stage, e.g. factors = { weight = 1.0 }"),
    ('[history]', '[cases]\nweight = 1.0\npush = 0.5\n[history]', "cases: [cases] and "
     "[[stages]] exclude each other: a load history starts every case at factor 0 and its "
     "stages set the factors; give them in a stage (factors = { weight = 1.0, … })"),
    # [history]
    ('node = { near = [2.0, 1.0] }', 'node = "top"', "history.monitor.node: selects 5 nodes "
     "of body 'upper'; a monitor follows one node: select one (a node index, or "
     "{ near = [x, y] }), or leave node out for the mean over the body's nodes"),
    ('node = { near = [2.0, 1.0] }', 'node = { y = 1.0 }', "history.monitor.node: selects 5 "
     "nodes"),
    ('node = { near = [2.0, 1.0] }', 'node = 15', "history.monitor.node: node 15 is not a "
     "node of body 'upper' (it has nodes 0 … 14)"),
    ('node = { near = [2.0, 1.0] }', 'node = -1', "history.monitor.node: node -1 is not a "
     "node"),
    ('node = { near = [2.0, 1.0] }', 'node = 1.5', "history.monitor.node: expected a node "
     "index, or a node selection that selects one node"),
    ('node = { near = [2.0, 1.0] }', 'node = "tpo"', "history.monitor.node: body 'upper' has "
     "no node group 'tpo' (did you mean 'top'?)"),
    ('component = "u"', 'component = "w"', "history.monitor.component: unknown component "
     "'w'; expected one of u, v"),
    ('monitor = { body = "upper"', 'monitor = { body = "uper"', "history.monitor.body: "
     "unknown body 'uper' (did you mean 'upper'?)"),
    ('component = "u"', 'compnent = "u"', "history.monitor.compnent: unknown key 'compnent' "
     "in a monitor (did you mean 'component'?)"),
    ('monitor = {', 'monitr = {', "history.monitr: unknown key 'monitr' in the history table "
     "(did you mean 'monitor'?)"),
    ('monitor = { body = "upper", node = { near = [2.0, 1.0] }, component = "u" }',
     'monitor = "upper"', "history.monitor: expected the displacement the history is "
     "plotted against"),
]


@pytest.mark.parametrize("old, new, expected", ERRORS, ids=[e[2][:40] for e in ERRORS])
def test_a_bad_history_names_the_table_and_the_field(old, new, expected):
    msg = message(staged(old, new))
    assert msg.startswith("model.toml: ")
    assert expected in msg


def test_a_monitor_needs_stages():
    msg = message(BASE + '[history]\nmonitor = { body = "upper" }\n')
    assert "model.toml: history: a monitor needs [[stages]]" in msg


@pytest.mark.parametrize("value, expected", [
    ("[]", "stages: the array is empty; give at least one [[stages]] table"),
    ("3", "stages: expected an array of stage tables [[stages]], got the integer 3"),
])
def test_stages_must_be_an_array_of_tables(value, expected):
    assert expected in message(f"stages = {value}\n" + BASE)


def test_a_case_of_supports_only_must_be_staged_too():
    msg = message(staged() + SETTLE)
    assert "stages: no stage names load case 'settle', so its prescribed displacements " \
           "would never be applied" in msg
    mf = loads(staged("factors = { weight = 1.0 }", "factors = { weight = 1.0, settle = 0.5 }")
               + SETTLE, "model.toml")
    assert mf.contact_model.stages[0].factors == {"weight": 1.0, "settle": 0.5}


def test_a_case_name_that_is_no_bare_key_is_quoted_in_the_suggestion():
    text = BASE.replace('case = "weight"', 'case = "dead load"')
    msg = message(text + '[[stages]]\nfactors = { push = 1.0 }\n')
    assert 'e.g. factors = { "dead load" = 1.0 }' in msg


# -- ModelFile.solve -----------------------------------------------------------------

def test_solve_passes_the_history_to_the_solver(monkeypatch):
    """ModelFile.solve hands stages and monitor to contactlcp.solve, with the file's
    step limit, on the prepared model (the staged solver itself is tested with it); the
    file's [solver] algorithm is for single-shot solves and is not handed to a history
    (solve refuses an algorithm asked for one)."""
    import contactlcp.io.model_file as model_file
    calls = []
    monkeypatch.setattr(model_file, "solve", lambda model, **kw: calls.append((model, kw)))
    mf = loads(staged(), "model.toml")
    mf.solve(max_steps=40)
    (model, kw), = calls
    assert model is mf.prepare()
    assert kw["stages"] is mf.contact_model.stages and kw["monitor"] == mf.contact_model.monitor
    assert kw["algorithm"] is None and kw["max_steps"] == 40
    loads(BASE, "model.toml").solve()                 # one combination: no history given
    assert "stages" not in calls[1][1] and "monitor" not in calls[1][1]


# -- the staged examples -------------------------------------------------------------

def _resultants(mf) -> dict[str, np.ndarray]:
    """(Fx, Fy, M about the origin) of each load case at factor 1."""
    return {k: v for k, v in mf.prepare().load_resultants().items() if k != "combination"}


def test_footing_sliding_example():
    mf = load_model(EXAMPLES / "footing" / "footing_sliding.toml")
    assert mf.contact_model.stages == [
        Stage("self-weight", factors={"self-weight": 1.0}),
        Stage("column", factors={"column": 1.0}),
        Stage("push", grow={"push": 1.0}, until="mechanism", max_parameter=10.0)]
    assert mf.contact_model.monitor == Monitor("footing", None, "u")
    assert mf.contact_model.case is None
    # the header's hand check: W = 1.32 m² · 2500 kg/m³ · 9.81 m/s², V = 1.0e6 Pa · 0.6 m,
    # H = 2.5e5 Pa · 0.6 m towards +x; λ* = f (W + V) / H with f = 0.5
    r = _resultants(mf)
    assert set(r) == {"self-weight", "column", "push"}
    W, V, H = -r["self-weight"][1], -r["column"][1], r["push"][0]
    assert (W, V, H) == pytest.approx((1.32 * 2500 * 9.81, 600_000.0, 150_000.0), rel=1e-12)
    assert r["self-weight"][0] == r["column"][0] == r["push"][1] == 0.0
    assert 0.5 * (W + V) / H == pytest.approx(2.108, abs=5e-4)
    assert mf.contact_model.interfaces[0].friction == 0.5


def test_retaining_wall_staged_example():
    mf = load_model(EXAMPLES / "retaining_wall_staged.toml")
    assert mf.contact_model.stages == [
        Stage("self-weight", factors={"self-weight": 1.0}),
        Stage("backfill", factors={"backfill": 1.0}),
        Stage("overload", grow={"backfill": 1.0}, until="mechanism")]
    assert mf.contact_model.monitor == Monitor("wall", None, "u")
    # the header's hand check: W = 24 kN/m³ · 6.2 m², P = 0.5 K0 γs H² = 72 000 N
    # towards -x, f W / P = 2.07 with f = 1.0
    r = _resultants(mf)
    W, P = -r["self-weight"][1], -r["backfill"][0]
    assert (W, P) == pytest.approx((148_800.0, 72_000.0), rel=1e-12)
    assert 1.0 * W / P == pytest.approx(2.07, abs=5e-3)
    assert mf.contact_model.interfaces[0].friction == 1.0


def test_bar_load_unload_example():
    mf = load_model(EXAMPLES / "bar_load_unload.toml")
    assert mf.contact_model.stages == [
        Stage("press", factors={"pressure": 1.0}),
        Stage("pull", factors={"pull": 1.0}),
        Stage("unload", factors={"pull": 0.0}),
        Stage("reverse", factors={"pull": -1.0})]
    # node = "end": the group of the line mesh, its last node (64 elements)
    assert mf.contact_model.monitor == Monitor("bar", 64, "u")
    bar = mf.model.body("bar")
    assert tuple(bar.mesh.nodes[64]) == (260.0, 0.0)
    r = _resultants(mf)
    assert r["pressure"][1] == pytest.approx(-3975.0 * 260.0, rel=1e-12)
    assert tuple(r["pull"][:2]) == (243_750.0, 0.0)
    # the header's closed form: u(L) = F*²/(2fqEA) − (F* − F)²/(4fqEA), residual half
    F, fq, EA = 243_750.0, 0.3 * 3975.0, 1.95e10 * 0.09361948717948718
    u = lambda F_now: F**2 / (2 * fq * EA) - (F - F_now)**2 / (4 * fq * EA)  # noqa: E731
    assert u(F) == pytest.approx(0.01364583, rel=1e-6)
    assert u(0.0) == pytest.approx(u(F) / 2, rel=1e-15) and u(-F) == pytest.approx(-u(F))
    assert (F - 0.0) / (2 * fq) == pytest.approx(102.20, abs=5e-3)


def test_the_stages_and_history_snippets_of_the_docs_build_the_examples_histories():
    import re
    doc = (EXAMPLES.parent / "docs" / "model-format.md").read_text(encoding="utf-8")
    snippets = re.findall(r"```toml\n(.*?)```", doc, re.S)
    (footing,) = [s for s in snippets if 'grow = { push = 1.0 }' in s]
    (bar,) = [s for s in snippets if 'factors = { pull = -1.0 }' in s]
    (monitor,) = [s for s in snippets if 'node = "end"' in s]
    for path, stages, history in (
            (EXAMPLES / "footing" / "footing_sliding.toml", footing,
             '[history]\nmonitor = { body = "footing" }\n'),
            (EXAMPLES / "bar_load_unload.toml", bar, monitor)):
        text = path.read_text(encoding="utf-8")
        cut = text[:text.index("\n[[stages]]") + 1] + stages + history
        mf, ref = loads(cut, str(path)), load_model(path)
        assert [(s.factors, s.grow, s.until, s.max_parameter)
                for s in mf.contact_model.stages] == \
               [(s.factors, s.grow, s.until, s.max_parameter) for s in ref.contact_model.stages]
        assert mf.contact_model.monitor == ref.contact_model.monitor
