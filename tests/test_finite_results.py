"""A NaN cannot hide (issue 27): a solve whose recovered numbers are not all finite is
"failed", its message naming the quantity, never "solved" with a NaN in its files."""

import numpy as np

import contactlcp
import contactlcp.analysis as analysis
from contactlcp.verify.models import bar_on_base


def _nan_reaction(monkeypatch):
    recover = analysis.recover

    def with_nan(basic, *args, **kw):
        table, u, reactions, checks = recover(basic, *args, **kw)
        dofs = basic.system.dofs
        reactions = reactions.copy()
        reactions[dofs.node_dofs[dofs.nodes("bar")[0], 1]] = np.inf
        return table, u, reactions, checks
    monkeypatch.setattr(analysis, "recover", with_nan)


def test_a_result_with_an_infinite_number_fails_naming_it(monkeypatch):
    # the clamp's vertical reaction made infinite after the checks were computed: it
    # passed them all and was "solved"
    _nan_reaction(monkeypatch)
    res = contactlcp.solve(bar_on_base(16))
    assert res.status == "failed" and not res.success
    assert ("but the result is not finite: the support reaction at 1 DOF (first: v of node "
            "0 of body 'bar') NaN or infinite: numerical trouble, not a solution." in res.message)
    # the other algorithm was asked too, and said the same
    assert "The 'load' algorithm did not solve it either (status 'failed'" in res.message


def test_the_command_line_exits_3(monkeypatch, tmp_path, capsys):
    from contactlcp.cli import main
    from tests.test_cli_history import BAR_TOML
    _nan_reaction(monkeypatch)
    text = BAR_TOML.format(pull=1.0).split("[[stages]]")[0]
    path = tmp_path / "bar.toml"
    path.write_text(text)
    assert main(["solve", str(path)]) == 3
    captured = capsys.readouterr()
    assert "the support reaction at 1 DOF (first: v of node 0 of body 'bar')" in captured.out
    assert "status 'failed' (exit code 3)" in captured.err
