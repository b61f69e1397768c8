"""Said once, in the right place (issue 21, item 8): the E-in-MPa warning once, before
solving (a staged model said it after every stage); round-off written as 0 where it is
printed and 12 significant digits in history.csv; materials by name and every physical
column with its unit in the report; ``closed`` says what it counts."""

from __future__ import annotations

import csv
import io
import json
from contextlib import redirect_stdout
from pathlib import Path

import pytest

from contactlcp.cli import main
from contactlcp.contact.sanity import LARGE_DISPLACEMENT, UNITS
from contactlcp.io import load_model, loads
from contactlcp.reporting import report_html
from tests.test_report import Page

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
WALL = EXAMPLES / "retaining_wall_staged.toml"
FOOTING = EXAMPLES / "footing" / "footing.toml"
SLIDING = EXAMPLES / "footing" / "footing_sliding.toml"


def _wall_in_mpa(units: bool = True) -> str:
    """The staged wall with E in MPa (26 500 and 20 000) in a model in N and m, in three
    closed stages (no mechanism: every stage ends solved)."""
    text = WALL.read_text()
    text = text.replace("E = 26.5e9", "E = 26500.0").replace("E = 20.0e9", "E = 20000.0")
    text = text[:text.index("[[stages]]\nname")] + (
        '[[stages]]\nname = "self-weight"\nfactors = { self-weight = 1.0 }\n\n'
        '[[stages]]\nname = "part"\nfactors = { backfill = 0.4 }\n\n'
        '[[stages]]\nname = "full"\nfactors = { backfill = 1.0 }\n')
    if not units:
        text = text[:text.index("[units]")] + text[text.index("[solver]"):]
    return text


def _run(*args) -> tuple[int, str]:
    buf = io.StringIO()
    with redirect_stdout(buf):
        code = main(list(args))
    return code, buf.getvalue()


def test_e_in_mpa_is_said_once_before_solving(tmp_path):
    path = tmp_path / "wall_mpa.toml"
    path.write_text(_wall_in_mpa())
    code, out = _run("solve", str(path), "--out", str(tmp_path / "out"), "--no-figures")
    assert code == 0                      # a warning, not an error: the model is valid
    lines = out.splitlines()
    said = [k for k, x in enumerate(lines) if x.startswith("  warning:")]
    assert len(said) == 1, [lines[k] for k in said]
    text = lines[said[0]]
    assert "units:" in text and "E = 26500 Pa of material 'concrete'" in text
    assert "E = 20000 Pa of material 'rock'" in text and "Is E in MPa?" in text
    assert "26500 MPa = 2.65e+10 Pa" in text
    # before solving: after the model line, before the history's first line
    first = next(k for k, x in enumerate(lines) if x.startswith("load history:"))
    assert lines[said[0] - 1].startswith("  model:") and said[0] < first
    assert "small-displacement theory" not in out       # the cause is named already
    s = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert len(s["warnings"]) == 1 and s["warnings"][0] == text[len("  warning: "):]
    hist = loads(_wall_in_mpa(), "wall_mpa.toml").solve()
    assert [getattr(w, "kind", None) for w in hist.warnings] == [UNITS]
    for st in hist.stages:       # every stage carries it, none adds the displacement one
        assert [getattr(w, "kind", None) for w in st.result.warnings] == [UNITS]


def test_without_units_the_large_displacement_is_said_once(tmp_path):
    path = tmp_path / "wall_mpa.toml"
    path.write_text(_wall_in_mpa(units=False))
    code, out = _run("solve", str(path))
    assert code == 0
    said = [x for x in out.splitlines() if x.startswith("  warning:")]
    assert len(said) == 1 and "small-displacement theory does not hold" in said[0]
    hist = loads(_wall_in_mpa(units=False), "wall_mpa.toml").solve()
    kinds = [getattr(w, "kind", None) for w in hist.warnings]
    assert kinds == [LARGE_DISPLACEMENT]
    # every stage found it (24.7, 13.2 and 25.1 m on a 10 m model), the history says it once
    assert all(any(getattr(w, "kind", None) == LARGE_DISPLACEMENT for w in st.result.warnings)
               for st in hist.stages)


def test_round_off_is_zero_where_it_is_printed(tmp_path):
    """The wall under its own weight: ΣT is 0 (9.1e-12 N of round-off was printed), ΣN
    148 800 N (148799.99999999988 in history.csv)."""
    out = tmp_path / "out"
    code, printed = _run("solve", str(WALL), "--out", str(out), "--no-figures", "--report")
    assert code == 0
    stage1 = printed.split("stage 2 (")[0]
    assert "ΣN 148800 N, ΣT 0 N;" in stage1
    assert "Rx 0, Ry 148800" in stage1          # the total reaction (Rx -4.9e-10 was printed)
    rows = list(csv.reader((out / "history.csv").open()))
    head, first = rows[0], rows[2]               # the end of stage 1
    assert first[head.index("N wall|rock [N]")] == "148800.0"
    assert first[head.index("T wall|rock [N]")] == "0.0"
    for row in rows[1:]:                          # 12 significant digits at most
        for cell in row[1:-1]:
            digits = cell.split("e")[0].replace("-", "").replace(".", "").lstrip("0")
            assert len(digits) <= 12, (cell, row)
    s = json.loads((out / "summary.json").read_text())
    assert s["stages"][0]["interfaces"]["wall|rock"] == {"N": pytest.approx(148800.0,
                                                                              rel=1e-12),
                                                         "T": 0.0}
    page = Page((out / "report.html").read_text())
    stages = page.table("stages")
    t = stages["head"].index("ΣT wall|rock [N]")
    assert stages["rows"][0][t][1] == 0.0
    res = page.table("model", index=3)            # the load cases' resultants
    assert res["rows"][0][0][0] == "case 'self-weight' (factor 1)"
    # the weight acts at the centroid x = 1.628 m: a moment, exact; Fx is exactly 0
    assert res["rows"][0][1][1] == 0.0


def test_the_footing_s_stage_table_has_no_round_off():
    hist = load_model(SLIDING).solve()
    page = Page(report_html(hist, load_model(SLIDING), figures=False))
    stages = page.table("stages")
    t = stages["head"].index("ΣT base [N]")
    # the weight and the column push nothing sideways (1.2e-11 and 2.5e-10 N were shown)
    assert [r[t][1] for r in stages["rows"][:2]] == [0.0, 0.0]
    assert stages["rows"][2][t][1] == pytest.approx(-316186.5, rel=1e-9)
    loads_ = page.table("model", index=3)
    m = loads_["head"].index("M [N·m]")
    assert [r[m][1] for r in loads_["rows"][:2]] == [0.0, 0.0]   # 2.6e-13, 1.8e-12 N·m


def test_the_report_names_materials_and_gives_every_unit():
    mf = load_model(FOOTING)
    page = Page(report_html(mf.solve(), mf, figures=False))
    bodies = page.table("model", index=0)
    assert [r[3][0] for r in bodies["rows"]] == ["concrete", "soil"]     # not 1, 2
    assert [r[2][0] for r in bodies["rows"]] == ["plane strain, thickness 1 m"] * 2
    mats = page.table("model", index=1)
    assert mats["head"][:4] == ["material", "E [Pa]", "ν", "density [kg/m3]"]
    assert [(r[0][0], r[1][1], r[3][1]) for r in mats["rows"]] == [
        ("concrete", 30e9, 2500.0), ("soil", 80e6, 0.0)]
    loads_ = page.table("model", index=2)
    values = [r[-1][0] for r in loads_["rows"]]
    assert values == ["pressure 1e+06 Pa, shear -250000 Pa", "g = (0, -9.81) m/s2"]
    t = page.table("interfaces", "resultants")
    assert "closed (frictionless)" in t["head"]
    # the path parameter of 'compression' is a force; 'load' has a factor without unit
    assert page.table("events")["head"][:2] == ["step", "pre-compression p [N]"]


def test_the_mechanism_table_gives_units_and_no_round_off():
    mf = load_model(SLIDING)
    page = Page(report_html(mf.solve(), mf, figures=False))
    t = page.table("mechanism")
    assert t["head"][:4] == ["body", "ux [m]", "uy [m]", "rotation [rad]"]
    rows = {r[0][0]: [v for _, v in r[1:4]] for r in t["rows"]}
    assert rows["footing"][0] > 0 and rows["footing"][1:] == [0.0, 0.0]   # slides along +x
    assert rows["soil"] == [0.0, 0.0, 0.0]                # 1e-19 of round-off was shown


def test_closed_counts_the_frictionless_pairs_in_contact():
    mf = load_model(EXAMPLES / "hertz.toml")
    res = mf.solve()
    page = Page(report_html(res, mf, figures=False))
    t = page.table("interfaces", "resultants")
    k = t["head"].index("closed (frictionless)")
    assert t["rows"][0][k][1] == res.table.counts()["closed"] == 33


def test_check_prints_the_load_cases_without_round_off():
    """The footing's weight and column act on its centre line x = 0: no moment about the
    origin (2.6e-13 and 1.8e-12 N·m were printed); the push's 150 kN at y = 0.8 m does."""
    code, out = _run("check", str(SLIDING))
    assert code == 0
    assert "case 'self-weight'       Fx  0  Fy -32373  M  0\n" in out
    assert "case 'column'            Fx  0  Fy -600000  M  0\n" in out
    assert "case 'push'              Fx  150000  Fy  0  M -120000\n" in out
