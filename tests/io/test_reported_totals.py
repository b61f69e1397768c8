"""Every table of reactions adds up to the totals it states, and the totals balance the
loads, in every place a result is read (issue 21, item 1): the console, reactions.csv,
summary.json and the HTML report, for every model in examples/.

The balance (docs/method.md §2, contactlcp.contact.reactions): the support groups and
the rigid bases are the rows, their sum is the total reaction, and total + applied loads
(+ the gap couple g0 x_t of pairs across an initial gap, a moment) = 0. A DOF held by two
supports (a corner node of two support groups) is reported once, in the first support
that holds it; the report's Supports table says so and ends with the sum of its rows.

Numbers printed with 6 significant digits (console, report text) are compared to
5e-6 of the size of the reactions; the files and the report's exact values
(``data-value``) to 1e-9 of it."""

from __future__ import annotations

import csv
import io
import json
import os
import re
from contextlib import redirect_stdout
from pathlib import Path

import numpy as np
import pytest

from contactlcp.console import _print_history, _print_solve
from contactlcp.contact.reactions import RIGID_BASE, reactions
from contactlcp.io import load_model
from contactlcp.io import results as result_files
from contactlcp.io.history_results import write_history_all
from contactlcp.reporting import report_html
from tests.test_report import Page

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
ALL = sorted(p.relative_to(EXAMPLES).as_posix() for p in EXAMPLES.rglob("*.toml"))
#: the examples that take several seconds to solve: run with CONTACTLCP_SLOW_EXAMPLES=1
SLOW = {
    "roller_on_block.toml": "about 8 s: the 'load' algorithm takes 232 steps on 9 000 DOFs",
    "pipe/pipe_on_bedding.toml": "about 6 s: a fine Gmsh mesh of the pipe and its bedding",
}
RUN_SLOW = bool(os.environ.get("CONTACTLCP_SLOW_EXAMPLES"))
CASES = [pytest.param(n, marks=pytest.mark.skipif(
    not RUN_SLOW, reason=f"{SLOW[n]}; set CONTACTLCP_SLOW_EXAMPLES=1 to run it"))
    if n in SLOW else n for n in ALL]

_solved: dict = {}


def solved(name: str):
    """``(model file, result, final state)`` of an example, solved once per session."""
    if name not in _solved:
        mf = load_model(EXAMPLES / name)
        res = mf.solve()
        final = res.final if hasattr(res, "stages") else res
        _solved[name] = mf, res, final
    return _solved[name]


def test_every_example_is_listed():
    assert len(ALL) >= 18 and "footing/footing.toml" in ALL
    assert set(SLOW) <= set(ALL)


def _scale(rec) -> float:
    """The size of the reactions and loads: what 'zero' is measured against."""
    g = rec["groups"]
    return max(sum(abs(x[k]) for x in g for k in ("Rx", "Ry"))
               + abs(rec["loads"]["Fx"]) + abs(rec["loads"]["Fy"]), 1e-300)


def _size(final) -> float:
    c = final.solution.dofs.coords
    return float(np.ptp(c, axis=0).max()) if len(c) > 1 else 1.0


def assert_balanced(rows, total, loads, gap_moment, scale, size, rel):
    """Σ rows = total (Rx, Ry, M_O); total = −loads (forces); total + loads + gap couple
    = 0 (moment about the origin)."""
    for k, (i, j) in {"Rx": (0, 0), "Ry": (1, 1)}.items():
        assert abs(sum(r[i] for r in rows) - total[i]) <= rel * scale, (k, rows, total)
        assert abs(total[i] + loads[j]) <= rel * scale, (k, total, loads)
    assert abs(sum(r[2] for r in rows) - total[2]) <= rel * scale * size, (rows, total)
    assert abs(total[2] + loads[2] + gap_moment) <= rel * scale * size, (total, loads)


@pytest.mark.parametrize("name", CASES)
def test_reactions_add_up_in_the_api_and_the_files(name, tmp_path):
    mf, res, final = solved(name)
    if final is None or final.solution is None:            # a mechanism: no reactions
        assert reactions(final) is None if final is not None else True
        return
    rec = reactions(final)
    scale, size = _scale(rec), _size(final)
    groups, t, f = rec["groups"], rec["resultant"], rec["loads"]
    row = lambda g: (g["Rx"], g["Ry"], g["M_origin"])          # noqa: E731
    gap = rec["gap_couple"]["M_origin"]
    assert_balanced([row(g) for g in groups], row(t), (f["Fx"], f["Fy"], f["M_origin"]),
                    gap, scale, size, 1e-9)
    # the supports' subtotal is the sum of the support rows
    sup = [row(g) for g in groups if g["kind"] != RIGID_BASE]
    for i, k in enumerate(("Rx", "Ry", "M_origin")):
        assert abs(sum(r[i] for r in sup) - rec["supports"][k]) <= 1e-12 * scale * size
    # each held DOF is reported once: the groups' DOFs add up to the supported DOFs
    system = final.internals.basic.system
    assert sum(g["dofs"] for g in groups if g["kind"] != RIGID_BASE) == len(system.fixed)
    assert t["dofs"] == len(system.fixed)
    distinct = len(np.unique(np.concatenate(
        [system.dofs.nodes(s.body, system.model.body(s.body).node_ids(s.nodes))
         for s in system.model.supports]))) if system.model.supports else 0
    assert sum(g["nodes"] - g["shared"] for g in groups if g["kind"] != RIGID_BASE) \
        == distinct

    # the files, as the command writes them
    out = tmp_path / "out"
    if hasattr(res, "stages"):
        write_history_all(res, out, mf.units)
    else:
        result_files.write_all(res, out, mf.units)
    s = json.loads((out / "summary.json").read_text())
    recs = ([st["reactions"] for st in s["stages"] if st.get("reactions")]
            if "stages" in s else [s["reactions"]])
    assert recs
    for r in recs:
        sc = _scale(r)
        assert_balanced([row(g) for g in r["groups"]], row(r["resultant"]),
                        (r["loads"]["Fx"], r["loads"]["Fy"], r["loads"]["M_origin"]),
                        r["gap_couple"]["M_origin"], sc, size, 1e-9)
    F, L = result_files.units_of(mf.units)["force"], result_files.units_of(mf.units)["length"]
    rows = list(csv.DictReader((out / "reactions.csv").open()))
    unit = f" [{F}]" if F else ""
    munit = f" [{F}*{L}]" if F and L else ""
    body, (last,) = rows[:-1], rows[-1:]
    assert last["group"] == "total" and len(body) == len(groups)
    val = lambda r: (float(r[f"Rx{unit}"]), float(r[f"Ry{unit}"]),   # noqa: E731
                     float(r[f"M_origin{munit}"]))
    assert_balanced([val(r) for r in body], val(last), (f["Fx"], f["Fy"], f["M_origin"]),
                    gap, scale, size, 1e-9)
    held = [int(r["held DOFs"]) for r in body if r["kind"] != RIGID_BASE]
    assert sum(held) == int(last["held DOFs"]) == len(system.fixed)
    assert int(last["nodes"]) == sum(int(r["nodes"]) - int(r["shared nodes"] or 0)
                                     for r in body)


_NUM = r"(-?[\d.]+(?:e[+-]\d+)?)"
_LINE = re.compile(rf"^    (.+?): Rx {_NUM}, Ry {_NUM}(?:, M {_NUM})?, M_O {_NUM}")
_LOADS = re.compile(rf"applied loads: Fx {_NUM}, Fy {_NUM}, M_O {_NUM}")


def _console_blocks(text: str):
    """Every reactions block the console printed: ``(rows, total, loads)``."""
    blocks, cur = [], None
    for line in text.splitlines():
        if line.startswith("  reactions ("):
            cur = {"rows": [], "total": None}
            continue
        if cur is None:
            continue
        m = _LINE.match(line)
        if m and m.group(1) == "total":
            cur["total"] = (float(m.group(2)), float(m.group(3)), float(m.group(5)))
        elif m:
            cur["rows"].append((float(m.group(2)), float(m.group(3)), float(m.group(5))))
        elif (lm := _LOADS.search(line)):
            blocks.append((cur["rows"], cur["total"], tuple(float(v) for v in lm.groups())))
            cur = None
    return blocks


@pytest.mark.parametrize("name", CASES)
def test_reactions_add_up_in_the_console(name):
    mf, res, final = solved(name)
    units = dict(result_files.units_of(mf.units), stress_unit="auto")
    buf = io.StringIO()
    with redirect_stdout(buf):
        (_print_history if hasattr(res, "stages") else _print_solve)(mf, res, 1.0, units)
    blocks = _console_blocks(buf.getvalue())
    if final is None or final.solution is None:
        assert not blocks
        return
    states = [s.result for s in res.stages if s.result is not None and s.result.solution
              is not None] if hasattr(res, "stages") else [res]
    assert len(blocks) == len(states)
    size = _size(final)
    for (rows, total, loads), state in zip(blocks, states):
        rec = reactions(state)
        assert len(rows) == len(rec["groups"])
        assert_balanced(rows, total, loads, rec["gap_couple"]["M_origin"], _scale(rec),
                        size, 5e-6)


def _values(row) -> list:
    return [v for _, v in row[1:]]


@pytest.mark.parametrize("name", CASES)
def test_reactions_add_up_in_the_report(name):
    mf, res, final = solved(name)
    page = Page(report_html(res, mf, figures=False, date="2025-01-01"))
    sup = next((t for t in page.tables if t["section"] == "model"
                and any(h.startswith("reaction Rx") for h in t["head"])), None)
    if sup is None:                                         # no supports
        assert not final.internals.basic.system.model.supports
        return
    rx = next(h for h in sup["head"] if h.startswith("reaction Rx"))
    ry = next(h for h in sup["head"] if h.startswith("reaction Ry"))
    xs, ys = page.column(sup, rx), page.column(sup, ry)
    if final is None or final.solution is None:
        assert all(v is None for _, v in xs + ys)
        return
    rec = reactions(final)
    scale, size = _scale(rec), _size(final)
    # the Supports table: one row per support, then their sum
    assert sup["rows"][-1][0][0] == "all supports"
    assert len(sup["rows"]) == len(final.internals.basic.system.model.supports) + 1
    for col in (xs, ys):
        assert abs(sum(v for _, v in col[:-1]) - col[-1][1]) <= 1e-9 * scale
    assert xs[-1][1] == pytest.approx(rec["supports"]["Rx"], rel=1e-12, abs=1e-12 * scale)
    assert ys[-1][1] == pytest.approx(rec["supports"]["Ry"], rel=1e-12, abs=1e-12 * scale)
    caption = re.search(r"<h3>Supports</h3>.*?</table></div>(.*?)<h3>",
                        report_html(res, mf, figures=False, date="2025-01-01"), re.S)
    assert "counted once, in the first support" in caption.group(1)
    # the resultants: loads, every reaction group's kind, the gap couple, their sum
    t = page.table("resultants")
    rows = {r[0][0]: _values(r) for r in t["rows"]}
    last = t["rows"][-1]
    assert last[0][0] == "loads + reactions"
    above = [_values(r) for r in t["rows"][:-1]]
    for i in range(3):
        tol = 1e-9 * scale * (size if i == 2 else 1.0)
        assert abs(sum(r[i] for r in above) - _values(last)[i]) <= tol
        assert abs(_values(last)[i]) <= 1e-8 * scale * (size if i == 2 else 1.0)
    assert rows["support reactions"][0] == pytest.approx(rec["supports"]["Rx"], rel=1e-12,
                                                         abs=1e-12 * scale)
    bases = [g for g in rec["groups"] if g["kind"] == RIGID_BASE]
    for g in bases:
        assert rows[f"rigid base '{g['name']}'"][1] == pytest.approx(g["Ry"], rel=1e-12,
                                                                     abs=1e-12 * scale)


def test_the_footing_supports_table_counts_each_corner_once():
    """examples/footing: the soil's bottom (uv) and its sides (u) share the two bottom
    corners; their u reactions belong to the bottom, as in the console and reactions.csv
    (3342 / 27127 / −180469 N, Σ = −150 000 N = −H), not also to the sides (the report
    said 3342 / 32957 / −193050 N, Σ −156 751 N)."""
    mf, res, final = solved("footing/footing.toml")
    page = Page(report_html(res, mf, figures=False, date="2025-01-01"))
    sup = page.table("model", index=4)
    rx = [v for _, v in page.column(sup, "reaction Rx [N]")]
    rec = reactions(final)
    assert rx[:3] == pytest.approx([g["Rx"] for g in rec["groups"]], rel=1e-12)
    assert rx[0] == pytest.approx(3342.48, abs=0.01)
    assert rx[1] == pytest.approx(27126.57, abs=0.01)
    assert rx[2] == pytest.approx(-180469.05, abs=0.01)
    assert rx[3] == pytest.approx(-150000.0, rel=1e-9)              # −H
    assert [g["shared"] for g in rec["groups"]] == [0, 1, 1]         # a corner each
    assert [g["dofs"] for g in rec["groups"]] == [26, 6, 6]          # 13 uv, 7 − 1 u


@pytest.mark.parametrize("name", CASES)
def test_contact_forces_and_load_cases_add_up(name, tmp_path):
    """interfaces.csv's ΣN, ΣT are the sums of contact.csv's rows of that interface; the
    report's interface table too (and its pair tables, when they list every pair); the
    report's 'applied' load row is Σ factor × case, and balances the reactions."""
    mf, res, final = solved(name)
    if final is None or final.table is None or not final.pairs.m:
        return
    out = tmp_path / "out"
    if hasattr(res, "stages"):
        write_history_all(res, out, mf.units)
    else:
        result_files.write_all(res, out, mf.units)
    F = result_files.units_of(mf.units)["force"]
    unit = f" [{F}]" if F else ""
    pairs = list(csv.DictReader((out / "contact.csv").open()))
    faces = list(csv.DictReader((out / "interfaces.csv").open()))
    scale = max(sum(abs(float(p[f"x_n{unit}"])) + abs(float(p[f"x_t{unit}"])) for p in pairs),
                1e-300)
    page = Page(report_html(res, mf, figures=False, date="2025-01-01"))
    shown = page.table("interfaces", "resultants")
    for face, row in zip(faces, shown["rows"]):
        mine = [p for p in pairs if p["interface"] == face["interface"]]
        for key, col in (("x_n", "sum N"), ("x_t", "sum T")):
            total = sum(float(p[f"{key}{unit}"]) for p in mine)
            assert abs(total - float(face[f"{col}{unit}"])) <= 1e-12 * scale, (key, face)
        assert row[0][0] == face["interface"]
        n = shown["head"].index(f"ΣN{unit}")
        assert abs(row[n][1] - float(face[f"sum N{unit}"])) <= 1e-12 * scale
    for k, face in enumerate(faces):
        listed = page.table("interfaces", "pairs", index=k)
        if len(listed["rows"]) == int(face["pairs"]):
            xn = [v for _, v in page.column(listed, f"x_n{unit}")]
            assert abs(sum(xn) - float(face[f"sum N{unit}"])) <= 1e-12 * scale
    # the load cases: applied = Σ factor × case, = −(total reaction) in x and y
    table = page.table("model", index=3)
    factors = {r[0][0]: r[1][1] for r in page.table("model", index=2)["rows"]}
    cases = [r for r in table["rows"] if r[0][0].startswith("case '")]
    applied = table["rows"][-1]
    assert applied[0][0] == "applied: Σ factor × case"
    rec = reactions(final)
    for i in (1, 2):
        total = sum(factors[r[0][0][len("case '"):r[0][0].index("' (")]] * r[i][1]
                    for r in cases)
        assert abs(total - applied[i][1]) <= 1e-9 * _scale(rec)
    assert abs(applied[1][1] + rec["resultant"]["Rx"]) <= 1e-8 * _scale(rec)
    assert abs(applied[2][1] + rec["resultant"]["Ry"]) <= 1e-8 * _scale(rec)
