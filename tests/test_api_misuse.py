"""The Python API (issue 27): a result shares no writable array with the prepared model
it was solved on (read-only views, no copies), the solver never writes into a prepared
model, and misuse raises a ModelError that names the argument instead of a TypeError
deep inside or an argument silently ignored."""

import dataclasses

import numpy as np
import pytest
import scipy.sparse as sp

import contactlcp
import contactlcp as cl
from contactlcp.errors import ModelError
from contactlcp.stages import HistoryResult, Monitor, Stage
from contactlcp.verify.models import bar_on_base

# the bar of the seed's example 1 on a rigid base, its loads in two cases
STAGES = [Stage("q", {"pressure": 1.0}), Stage("pull", {"pull": 1.0}),
          Stage("off", {"pull": 0.0})]


def staged_bar(n: int = 8) -> contactlcp.ContactModel:
    cm = bar_on_base(n)
    qy, pull = cm.model.load_cases.pop("default")
    cm.model.load_cases.update(pressure=[qy], pull=[pull])
    return cm


@pytest.fixture
def prep():
    return contactlcp.prepare(staged_bar())


def _freeze_in_place(obj, seen=None):
    """Every array the prepared model holds (dataclasses, containers, sparse matrices,
    the floating modes) made read-only in place: a solver that writes into one raises."""
    seen = set() if seen is None else seen
    if id(obj) in seen:
        return
    seen.add(id(obj))
    if isinstance(obj, np.ndarray):
        obj.flags.writeable = False
    elif sp.issparse(obj):
        for a in vars(obj).values():
            _freeze_in_place(a, seen)
    elif dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        for f in dataclasses.fields(obj):
            _freeze_in_place(getattr(obj, f.name, None), seen)
    elif isinstance(obj, dict):
        for v in obj.values():
            _freeze_in_place(v, seen)
    elif isinstance(obj, (list, tuple)):
        for v in obj:
            _freeze_in_place(v, seen)
    elif type(obj).__name__ == "FloatingModes":
        for v in vars(obj).values():
            _freeze_in_place(v, seen)


def _same_result(a, b):
    assert a.status == b.status and a.steps == b.steps
    np.testing.assert_array_equal(a.table.x_n, b.table.x_n)
    np.testing.assert_array_equal(a.table.x_t, b.table.x_t)
    np.testing.assert_array_equal(a.solution.u, b.solution.u)
    assert a.checks == b.checks


# -- 1. results do not share writable arrays with the prepared model ----------------------

def test_result_holds_read_only_views_of_the_prepared_arrays_not_copies(prep):
    res = contactlcp.solve(prep)
    assert res.status == "solved", res.message
    for got, own in [(res.internals.lcp.M, prep.lcp.M), (res.internals.lcp.q_load, prep.lcp.q_load),
                     (res.internals.basic.R, prep.basic.R), (res.pairs.g0, prep.pairs.g0),
                     (res.solution.system.f, prep.system.f),
                     (res.solution.system.K.data, prep.system.K.data),
                     (res.solution.dofs.node_dofs, prep.system.dofs.node_dofs)]:
        assert got is not own
        assert np.shares_memory(got, own)          # a view: no memory doubled
        assert not got.flags.writeable
    assert prep.lcp.M.flags.writeable              # the user's prepared model is as it was
    # one view per shared object: the LCP's and the system's pairs are the result's
    assert res.internals.lcp.pairs is res.pairs and res.internals.basic.pairs is res.pairs


def test_writing_into_a_result_is_refused_and_the_next_solve_is_the_same(prep):
    first = contactlcp.solve(prep)
    arrays = [first.internals.lcp.M, first.internals.lcp.q_fixed, first.internals.lcp.covering,
              first.internals.basic.R, first.internals.basic.R_F, first.pairs.g0,
              first.pairs.friction, first.solution.system.values,
              first.internals.basic.system.K.data, first.internals.basic.B.data,
              first.internals.basic.modes.kept, first.solution.system.model.bodies[0].mesh.nodes]
    for a in arrays:
        with pytest.raises(ValueError, match="read-only"):
            a.flat[0] = 1e9
    # the containers are the result's own: editing them leaves the prepared model alone
    first.solution.system.case["pressure"] = 5.0
    first.notes.append("mine")
    first.solution.system.model.load_cases.clear()
    assert prep.system.case["pressure"] == 1.0 and "mine" not in prep.notes
    assert set(prep.model.load_cases) == {"pressure", "pull"}
    _same_result(contactlcp.solve(prep), first)


def test_the_factorization_is_shared_read_only(prep):
    res = contactlcp.solve(prep)
    # the factorization is kept once for the prepared model and every result on it
    assert res.internals.basic._lazy is prep.basic._lazy
    assert res.internals.basic.modes is prep.basic.modes
    with pytest.raises(ValueError, match="read-only"):
        prep.basic.modes.kept[0] = 0


def test_a_history_result_holds_read_only_views_too(prep):
    hist = contactlcp.solve(prep, stages=STAGES)
    assert isinstance(hist, HistoryResult) and hist.status == "solved", hist.message
    for stage in hist.stages:
        lcp = stage.result.internals.lcp
        assert not lcp.M.flags.writeable and np.shares_memory(lcp.M, prep.lcp.M)
        with pytest.raises(ValueError, match="read-only"):
            stage.result.pairs.g0[0] = 1.0
        with pytest.raises(ValueError, match="read-only"):
            stage.result.internals.basic.R[0, 0] = 1.0
    again = contactlcp.solve(prep, stages=STAGES)
    for a, b in zip(hist.stages, again.stages):
        _same_result(a.result, b.result)


def test_the_solvers_never_write_into_the_prepared_model(prep):
    ref = {alg: contactlcp.solve(prep, algorithm=alg) for alg in ("compression", "load")}
    hist = contactlcp.solve(prep, stages=STAGES)
    _freeze_in_place(prep)
    assert not prep.lcp.M.flags.writeable and not prep.basic.modes.T.data.flags.writeable
    for alg, r in ref.items():
        _same_result(contactlcp.solve(prep, algorithm=alg), r)
    again = contactlcp.solve(prep, stages=STAGES)
    for a, b in zip(hist.stages, again.stages):
        _same_result(a.result, b.result)


# -- 2. misuse is a ModelError naming the argument -------------------------------------------

@pytest.mark.parametrize("kwargs, match", [
    ({"stages": 5}, r"stages: expected a list of Stage objects .* got 5"),
    ({"stages": []}, r"stages: empty"),
    ({"max_steps": "5"}, r"max_steps must be a positive integer .* got '5'"),
    ({"max_steps": 0}, r"max_steps must be a positive integer .* got 0"),
    ({"max_steps": -3}, r"max_steps must be a positive integer"),
    ({"max_steps": True}, r"max_steps must be a positive integer .* got True"),
    ({"max_steps": 2.5}, r"max_steps must be a positive integer"),
    ({"progress": 5}, r"progress: expected a function"),
    ({"confirm": "no"}, r"confirm: expected True or False"),
    ({"algorithm": 3}, r"algorithm = 3: expected one of"),
    ({"monitor": Monitor("bar")}, r"monitor: .* no stages"),
    ({"case": "pressure"}, r"case: the model is prepared already"),
    ({"interfaces": []}, r"interfaces: the model is prepared already"),
])
def test_bad_arguments_name_themselves(prep, kwargs, match):
    with pytest.raises(ModelError, match=match):
        contactlcp.solve(prep, **kwargs)


@pytest.mark.parametrize("stage, match", [
    (Stage("p", grow={"pull": 1.0}, until="mechanism", max_parameter=None),
     r"stages\[1\] \('p'\): max_parameter must be a positive finite number .* got None"),
    (Stage("p", {"pull": 1.0}, max_parameter=5.0), r"max_parameter is for an open-ended stage"),
    (Stage("p", {"pull": True}), r"factors.pull must be a finite number, got True"),
    (Stage("p", {"pull": "1"}), r"factors.pull must be a finite number, got '1'"),
    (Stage("p", [1.0]), r"factors must be a mapping"),
])
def test_bad_stages_name_the_stage_and_the_field(prep, stage, match):
    with pytest.raises(ModelError, match=match):
        contactlcp.solve(prep, stages=[STAGES[0], stage])


@pytest.mark.parametrize("call", [lambda: contactlcp.solve(None),
                                  lambda: contactlcp.prepare(None),
                                  lambda: contactlcp.solve("model.toml")])
def test_a_model_that_is_none_says_what_to_give(call):
    with pytest.raises(ModelError, match=r"model: expected a contactlcp.ContactModel, a "
                                         r"fem.Model .* or \(to solve\) a PreparedModel"):
        call()


def test_prepare_of_a_prepared_model_says_to_solve_it(prep):
    with pytest.raises(ModelError, match=r"prepared already; solve it"):
        contactlcp.prepare(prep)


def test_numpy_numbers_are_numbers(prep):
    ref = contactlcp.solve(prep, stages=[Stage("q", {"pressure": 1.0}),
                                         Stage("pull", {"pull": 0.5})])
    got = contactlcp.solve(prep, stages=[Stage("q", {"pressure": np.int64(1)}),
                                         Stage("pull", {"pull": np.float32(0.5)})],
                           max_steps=np.int64(500))
    assert got.status == ref.status == "solved"
    for a, b in zip(got.stages, ref.stages):
        _same_result(a.result, b.result)
    assert type(got.stages[1].stage.factors["pull"]) is float     # computed in float64
    # a load case combination with numpy factors equals one with Python floats
    cm = staged_bar()
    _same_result(contactlcp.solve(cm, case={"pressure": np.int64(1), "pull": np.float32(0.5)}),
                 contactlcp.solve(cm, case={"pressure": 1.0, "pull": 0.5}))


@pytest.mark.parametrize("factor", [True, np.True_])
def test_a_case_factor_that_is_a_bool_is_refused(factor):
    with pytest.raises(ModelError, match="load case 'pressure': the factor must be a finite "
                                         "number"):
        contactlcp.solve(staged_bar(), case={"pressure": factor})


def test_a_staged_model_takes_no_case():
    staged = dataclasses.replace(staged_bar(), stages=STAGES)
    for call in (lambda: contactlcp.solve(staged, case="pressure"),
                 lambda: contactlcp.prepare(staged, case="pressure"),
                 lambda: contactlcp.solve(staged_bar(), case="pressure", stages=STAGES),
                 lambda: contactlcp.solve(dataclasses.replace(staged_bar(), case="pull"),
                                          stages=STAGES),
                 lambda: contactlcp.solve(contactlcp.prepare(staged_bar(), case="pull"),
                                          stages=STAGES)):
        with pytest.raises(ModelError, match=r"case: a load history starts every case at "
                                             r"factor 0 .* leave case out"):
            call()


def test_a_prepared_staged_model_follows_its_stages():
    staged = dataclasses.replace(staged_bar(), stages=STAGES, monitor=Monitor("bar", 8, "u"))
    prep = contactlcp.prepare(staged)
    direct = contactlcp.solve(staged)
    res = contactlcp.solve(prep)             # was a single-shot solve, the stages ignored
    assert isinstance(res, HistoryResult) and res.monitor == Monitor("bar", 8, "u")
    for a, b in zip(res.stages, direct.stages):
        _same_result(a.result, b.result)
    # the same stages given again are the same history; others would ignore one of the two
    assert contactlcp.solve(prep, stages=STAGES).status == "solved"
    with pytest.raises(ModelError, match=r"stages: given to solve, but the model has its own "
                                         r"stages .* dataclasses.replace\(prepared, stages"):
        contactlcp.solve(prep, stages=STAGES[:1])
    with pytest.raises(ModelError, match=r"stages: given to solve, but the model has its own"):
        contactlcp.solve(staged, stages=STAGES[:1])
    other = contactlcp.solve(dataclasses.replace(prep, stages=STAGES[:1]))
    assert len(other.stages) == 1


# -------------------------------------------- the single-shot options and a load history
def _staged_block():
    from tests.test_campaign_api import blocks
    return blocks(staged=True)


@pytest.mark.parametrize("given", [{"algorithm": "load"}, {"algorithm": "compression"},
                                   {"confirm": False}, {"confirm": True}])
def test_single_shot_options_on_a_load_history_are_refused(given):
    """A load history follows the exact evolution of its stages: an algorithm or its
    confirmation asked for would be ignored (issue 27: nothing is silently ignored)."""
    (name, value), = given.items()
    with pytest.raises(ModelError, match=rf"^{name} = .*a load history follows the exact "
                                         rf"quasi-static evolution.*leave {name} out"):
        cl.solve(_staged_block(), **given)


def test_a_load_history_without_those_options_solves_and_single_shot_keeps_its_default():
    res = cl.solve(_staged_block())
    assert res.status == "solved" and [s.status for s in res.stages] == ["solved", "solved"]
    from tests.test_campaign_api import blocks
    single = cl.solve(blocks(staged=False))
    assert single.algorithm == "compression" and single.status == "solved"


def test_the_command_line_refuses_algorithm_for_a_load_history(capsys):
    from contactlcp.cli import main
    from pathlib import Path
    model = Path(__file__).resolve().parents[1] / "examples" / "bar_load_unload.toml"
    assert main(["solve", str(model), "--algorithm", "load"]) == 1
    assert "--algorithm load:" in capsys.readouterr().err
    assert main(["solve", str(model)]) == 0          # the file's [solver] algorithm: no
