"""A study case whose outputs leave the floating-point range is a row with its status,
not a crash that loses the study; study.json stays valid JSON; a --vary path given twice
is bad input naming the path (issue 27)."""

import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest

from contactlcp.cli import main
from contactlcp.errors import ModelError
from contactlcp.io.model_file import build, read_document
from contactlcp.study import make_study, run_study, runner
from contactlcp.study.files import summary
from contactlcp.study.outputs import case_outputs
from contactlcp.study.runner import StudyResult
from contactlcp.study.spec import parse_vary_options

FOOTING = Path(__file__).resolve().parents[2] / "examples" / "footing" / "footing.toml"


@pytest.fixture(scope="module")
def footing():
    doc = read_document(FOOTING)
    return doc, build(doc, str(FOOTING)).solve()


def _overflowed(result):
    """``result`` with displacements beyond the floating-point range (what a value of a
    case near it gives: max |u| = hypot(u, v) is inf)."""
    u = np.full_like(result.solution.u, np.inf)
    return dataclasses.replace(result, solution=dataclasses.replace(result.solution, u=u))


def test_an_infinite_output_makes_the_case_failed_naming_it(footing):
    _, res = footing
    assert case_outputs(res)["status"] == "solved"
    row = case_outputs(_overflowed(res))
    assert row["status"] == "failed"
    assert row["message"].startswith("non-finite output: max |u| = inf")
    assert row["message"].endswith(res.message)          # what the solve itself said
    assert row["max |u|"] is None
    assert row["base: sum N"] == pytest.approx(632373.0, rel=1e-9)    # the finite ones kept


def test_a_case_with_an_infinite_output_is_a_row_and_the_study_completes(footing,
                                                                          monkeypatch):
    doc, res = footing
    real = runner.solve_case

    def solve_case(doc, file, case, *args):
        result, shared = real(doc, file, case, *args)
        return (_overflowed(result) if case.index == 1 else result), shared

    monkeypatch.setattr(runner, "solve_case", solve_case)
    study = make_study(doc, {"interfaces.base.friction": "0.4,0.5,0.6"})
    result = run_study(doc, str(FOOTING), study)
    assert [r["status"] for r in result.rows] == ["solved", "failed", "solved"]
    assert result.failed == 1
    data = json.loads(json.dumps(summary(result), allow_nan=False))
    assert data["outputs"]["max |u| [m]"]["cases"] == 2


def test_outputs_near_the_floating_point_limit_give_finite_statistics():
    # ΣN of 6.3e305 N (a load factor of 1e300): the squares of the spread overflowed to
    # inf and study.json was lost ("Out of range float values are not JSON compliant")
    study = make_study(read_document(FOOTING), {"loads.default.factor": "1,1e300"})
    big = 632373.0 * 1e300
    rows = [{"case": i, "loads.default.factor": f, "status": "solved", "base: sum N": n}
            for i, (f, n) in enumerate([(1.0, 632373.0), (1e300, big)])]
    stats = summary(StudyResult(study, rows))["outputs"]["base: sum N"]
    assert stats == {"cases": 2, "min": 632373.0, "mean": pytest.approx(big / 2, rel=1e-12),
                     "max": big, "std": pytest.approx(big / 2, rel=1e-12)}
    json.dumps(summary(StudyResult(study, rows)), allow_nan=False)
    # and ordinary values are exactly what numpy gives
    small = [dict(r, **{"base: sum N": v}) for r, v in zip(rows, (3.0, 5.5))]
    stats = summary(StudyResult(study, small))["outputs"]["base: sum N"]
    assert stats["mean"] == np.mean([3.0, 5.5]) and stats["std"] == np.std([3.0, 5.5])


def test_the_study_command_completes_for_a_value_near_the_limit(tmp_path):
    # whatever the case's status (solved, or refused as input), the study is written
    code = main(["study", str(FOOTING), "--vary", "loads.default.factor=1,1e300",
                 "--serial", "--no-figures", "--out", str(tmp_path)])
    assert code == 0
    data = json.loads((tmp_path / "study.json").read_text())
    assert data["cases"] == 2 and data["status"].get("solved", 0) >= 1
    for stats in data["outputs"].values():
        assert all(isinstance(v, (int, float)) and math.isfinite(v) for v in stats.values())


def test_a_vary_path_given_twice_is_an_error_naming_it(tmp_path, capsys):
    code = main(["study", str(FOOTING), "--vary", "interfaces.base.friction=0.3,0.4",
                 "--vary", "interfaces.base.friction=0.5", "--serial",
                 "--out", str(tmp_path / "s")])
    assert code == 1
    err = capsys.readouterr().err
    assert "--vary interfaces.base.friction: given twice" in err
    assert not (tmp_path / "s" / "study.csv").exists()
    with pytest.raises(ModelError, match="--vary a: given twice"):
        parse_vary_options(["a=1,2", "b=3", "a=3"])
    assert parse_vary_options(["a=1,2", "b=3"]) == {"a": "1,2", "b": "3"}
