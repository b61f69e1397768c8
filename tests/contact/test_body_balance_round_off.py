"""A body's balance is measured against the round-off its nodal forces carry (issue 21,
item 11): a roller held sideways by a very soft truss (EA/L = 20 N/m against steel),
pressed by P on a block, balanced to 4.9e-7 N of 8.6e5 N in x (where nothing is loaded:
the truss force is the whole imbalance), and the check measured that against 1e-4 of
the load: 2.3e-9 at a/h 30 and more on finer meshes (4.6e-9 with friction), towards the
limit of 1e-8 as the mesh was refined. The solve is not at fault: its nodal residual is
2e-13, and a sum of 5,500 nodal forces whose internal forces add up to 3.2e11 N carries
about eps × 3.2e11 = 7e-5 N of round-off. The check now counts that round-off
(``BALANCE_ROUND_OFF × eps × Σ internal forces``), and a wrong force still fails.

The model: tests/contact/roller_soft_truss.toml (roller_on_block.toml with the roller's
support replaced by a truss of E = 1e6 Pa, A = 1e-6 m² to a fixed point, meshes coarser:
a/h 30 on the roller, 241 mortar pairs; units N, m, Pa).
"""

from pathlib import Path

import numpy as np
import pytest

from contactlcp.contact import checks
from contactlcp.contact.recovery import _pair_force_vector
from contactlcp.io import load_model
from tests.contact.test_nodal_residual import _recovered_with

MODEL = Path(__file__).with_name("roller_soft_truss.toml")


@pytest.fixture(scope="module")
def result():
    res = load_model(MODEL).solve()
    assert res.status == "solved", res.message
    return res


def test_the_rollers_imbalance_is_the_round_off_of_its_internal_forces(result):
    system = result.internals.basic.system
    dm = system.dofs
    roller = np.concatenate([dm.nodes("roller"), dm.nodes("truss")])
    d = dm.node_dofs[np.unique(roller)]
    contact = _pair_force_vector(result.pairs, dm, result.table.x_n, result.table.x_t,
                                 np.ones(result.pairs.m, bool))
    total = system.f + result.solution.reactions + contact
    fx = abs(float(total[d[:, 0]].sum()))                 # N; nothing is loaded in x
    internal = checks._internal_forces(system, result.solution.u, contact)[1]
    round_off = np.finfo(float).eps * float(internal[d[:, 0]].sum())
    load = float(np.abs(system.f).sum())
    assert 0.0 < fx < round_off                           # measured 4.0e-8 N < 4.0e-5 N
    assert fx < 1e-12 * load
    assert result.checks["body equilibrium"] <= 1e-10     # measured 4.3e-12


def test_without_the_round_off_the_check_is_fifty_times_stricter(result, monkeypatch):
    monkeypatch.setattr(checks, "BALANCE_ROUND_OFF", 0.0)
    before = _recovered_with(result, lambda u, u_def, x: (u, u_def, x))
    assert before["body equilibrium"] > 40 * result.checks["body equilibrium"]  # 1.9e-10


def test_a_wrong_pair_force_still_fails_the_body_balance(result):
    P = float(np.abs(result.internals.basic.system.f).sum())

    def one_pair_off(u, u_def, x):
        x = x.copy()
        x[int(np.argmax(x[:result.pairs.m]))] += 1e-6 * P
        return u, u_def, x

    wrong = _recovered_with(result, one_pair_off)
    assert wrong["body equilibrium"] > 1e-7               # 1e-6 of the load, ≥ 1e-8 limit
