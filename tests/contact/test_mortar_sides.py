"""Issue 21, item 2 and 3: a mortar interface's answer does not depend on which side the
user calls A. The multipliers go on the coarser side at the contact (SWAP_RATIO); the
tool says so (a note, summary.json's model.multipliers). Before: a steel roller (D 100 mm)
on an aluminium block, P = 35 kN/mm, with the roller as side A 2.2 times finer than the
block (a/h 10 on the block) gave node pressures -5.4 .. +5.5 % off Hertz over |x| < 0.8a;
the pipe example's bedding pressure alternated 0.9 / 5.1 MPa node to node."""

from pathlib import Path

import numpy as np

from contactlcp.analysis import solve
from contactlcp.io.model_file import load_model
from contactlcp.io.results import summary
from contactlcp.verify.cases_mortar import cgs_profile, cgs_roller


def test_a_finer_side_a_hands_the_multipliers_to_the_coarser_side_b():
    fine_a = solve(cgs_roller(22, 10, roller_a=True))      # the roller 2.2 × finer, as A
    coarse_a = solve(cgs_roller(22, 10, roller_a=False))   # the block (coarser) as A
    for res in (fine_a, coarse_a):
        assert res.status == "solved", res.message
        lo, hi = cgs_profile(res)
        assert -0.01 < lo and hi < 0.01, (lo, hi)          # was -5.4 % / +5.5 %
        assert res.pairs.multipliers == {"contact": "block"}
        assert summary(res)["model"]["multipliers"] == {"contact": "block"}
    assert any("carried by side B (body 'block'" in n for n in fine_a.notes)
    assert not any("carried by side B" in n for n in coarse_a.notes)
    x0 = [float(r.table.sigma_n[np.argmin(np.abs(r.pairs.coords[:, 0]))])
          for r in (fine_a, coarse_a)]
    assert abs(x0[0] - x0[1]) <= 1e-6 * abs(x0[1])


def test_the_pipe_examples_bedding_pressure_is_smooth():
    example = Path(__file__).resolve().parents[2] / "examples" / "pipe" / "pipe_on_bedding.toml"
    res = load_model(example).solve()
    assert res.status == "solved", res.message
    order = np.argsort(res.pairs.coords[:, 0])
    closed = order[(res.table.state != "open")[order]]
    s = res.table.sigma_n[closed]
    inner = s[2:-2]                     # away from the edges of the contact zone
    # no node-to-node alternation: was 0.94 / 5.06 / 2.75 MPa, now 1.38 .. 1.60 MPa
    assert np.all(np.abs(np.diff(inner, 2)) < 0.1 * s.max()), s
    assert res.pairs.multipliers == {"seat": "bedding"}


def test_a_checkerboard_pressure_is_warned_with_its_remedy(monkeypatch):
    import contactlcp.contact.pairs as pairs
    monkeypatch.setattr(pairs, "SWAP_RATIO", np.inf)        # the user's sides kept as given
    example = Path(__file__).resolve().parents[2] / "examples" / "pipe" / "pipe_on_bedding.toml"
    res = load_model(example).solve()
    said = [w for w in res.warnings if "alternates from node to node" in w]
    assert len(said) == 1 and "Make the coarser side side A" in said[0], res.warnings
