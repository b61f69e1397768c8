"""The HTML report (``contactlcp.report``, ``contactlcp solve --report``): what it says,
read back from the page. Numbers are compared through the exact values the numeric cells
carry (``data-value``); the browser tests are in ``test_report_browser.py``."""

from __future__ import annotations

import base64
import json
import re
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest

import contactlcp
from contactlcp.analysis import CHECK_LIMITS
from contactlcp.cli import main
from contactlcp.contact.resultants import interface_resultants
from contactlcp.io import load_model, loads
from contactlcp.io.history_results import interface_resultants as stage_resultants
from contactlcp.io.history_results import round_off
from contactlcp.reporting import report_html

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
BLOCK = EXAMPLES / "block_on_block.toml"
TOO_LARGE = EXAMPLES / "plate_on_plate_too_large.toml"
BAR = EXAMPLES / "bar_load_unload.toml"
WALL = EXAMPLES / "retaining_wall_staged.toml"


class Page(HTMLParser):
    """The tables of a report (by the ``id`` of their section and their class), each as
    its header texts and rows of ``(text, exact value or None)``; the ``<img>`` sources;
    the section ids and headings."""

    def __init__(self, text: str):
        super().__init__()
        self.tables: list[dict] = []
        self.images: list[str] = []
        self.sections: dict[str, str] = {}
        self._section = None
        self._cell = None
        self._heading = None
        self.feed(text)

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "section":
            self._section = a.get("id")
        elif tag == "h2" and self._section:
            self._heading = ""
        elif tag == "table":
            self.tables.append({"section": self._section, "class": a.get("class", ""),
                                "head": [], "rows": []})
        elif tag == "tr" and self.tables:
            self._row = []
        elif tag in ("td", "th") and self.tables:
            self._cell = ["", a.get("data-value"), tag]
        elif tag == "img":
            self.images.append(a.get("src", ""))

    def handle_data(self, data):
        if self._cell is not None:
            self._cell[0] += data
        if self._heading is not None:
            self._heading += data

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self._cell is not None:
            text, value, kind = self._cell
            self._row.append((text, None if value is None else float(value), kind))
            self._cell = None
        elif tag == "tr" and self.tables:
            t = self.tables[-1]
            if self._row and all(k == "th" for *_, k in self._row) and not t["head"]:
                t["head"] = [c[0] for c in self._row]
            else:
                t["rows"].append([(c[0], c[1]) for c in self._row])
        elif tag == "h2" and self._heading is not None:
            self.sections[self._section] = self._heading
            self._heading = None

    def table(self, section: str, cls: str = "", index: int = 0) -> dict:
        found = [t for t in self.tables if t["section"] == section
                 and (not cls or cls in t["class"].split())]
        assert len(found) > index, f"no table {cls!r} #{index} in section {section!r}"
        return found[index]

    def column(self, table: dict, head: str) -> list[tuple[str, float | None]]:
        k = table["head"].index(head)
        return [r[k] for r in table["rows"]]


@pytest.fixture(scope="module")
def block():
    mf = load_model(BLOCK)
    return mf, mf.solve()


@pytest.fixture(scope="module")
def block_page(block):
    mf, res = block
    return report_html(res, mf, date="2025-01-01")


def test_every_check_is_shown_with_its_value_and_limit(block, block_page):
    _, res = block
    page = Page(block_page)
    t = page.table("checks")
    assert t["head"][:3] == ["check (relative)", "value", "limit"]
    shown = {r[0][0]: r for r in t["rows"]}
    assert set(shown) == set(res.checks)
    for key, value in res.checks.items():
        text, exact = shown[key][1]
        assert exact == value and text == f"{value:.2e}"
        limit = CHECK_LIMITS.get(key)
        if limit is None:
            assert shown[key][2] == ("–", None) and shown[key][3][0] == "information"
        else:
            assert shown[key][2] == (f"{limit:.0e}", limit)
            assert shown[key][3][0] == "ok"                 # a solved result passes


def test_interface_resultants_are_the_sums_of_the_pair_forces(block, block_page):
    """ΣN and ΣT of the interface table: the sums of x_n and x_t of its pairs, both of
    the result and of the pair table printed below it."""
    _, res = block
    page = Page(block_page)
    t = page.table("interfaces", "resultants")
    (row,) = t["rows"]
    assert row[0][0] == "joint"
    n = page.column(t, "ΣN [N]")[0][1]
    tt = page.column(t, "ΣT [N]")[0][1]
    assert abs(n - res.table.x_n.sum()) <= 1e-12 * abs(n)
    assert abs(tt - res.table.x_t.sum()) <= 1e-12 * abs(n)
    assert tt == pytest.approx(-440000.0, rel=1e-9)     # friction carries the push 2.2e5 x 2 m
    pairs = page.table("interfaces", "pairs")
    xn = [v for _, v in page.column(pairs, "x_n [N]")]
    assert len(xn) == res.pairs.m == 9
    assert abs(sum(xn) - n) <= 1e-12 * abs(n)
    states = [s for s, _ in page.column(pairs, "state")]
    assert sorted(states) == sorted(res.table.state.tolist())
    rec = interface_resultants(res)[0]
    assert page.column(t, "pairs")[0][1] == rec["pairs"] == 9
    assert [page.column(t, k)[0][1] for k in ("stick", "slip", "open")] == [3, 5, 1]
    assert page.column(t, "friction mobilised")[0][0] == f"{100 * rec['mobilised']:.1f} %"


def test_loads_and_reactions_balance_and_match_the_model(block, block_page):
    """The block on block: a 2 m top with 5e5 Pa pressure and 2.2e5 Pa shear towards
    +x, both blocks concrete of 2500 kg/m³ (3 m² and 2 m²) under g = 9.81 m/s²."""
    page = Page(block_page)
    t = page.table("resultants")
    rows = {r[0][0]: [v for _, v in r[1:]] for r in t["rows"]}
    fy = -(5e5 * 2.0 + 2500.0 * 9.81 * (3.0 + 2.0))
    assert rows["applied loads"][0] == pytest.approx(440000.0, rel=1e-12)
    assert rows["applied loads"][1] == pytest.approx(fy, rel=1e-12)
    assert rows["support reactions"][:2] == pytest.approx([-440000.0, -fy], rel=1e-9)
    assert max(abs(v) for v in rows["loads + reactions"]) < 1e-6
    supports = page.table("model", index=4)          # bodies, materials, loads, resultants
    assert supports["head"][0] == "body" and "reaction Rx [N]" in supports["head"]
    assert page.column(supports, "reaction Rx [N]")[0][1] == pytest.approx(-440000.0, rel=1e-9)


def test_the_model_lists_bodies_materials_loads_supports_and_interfaces(block_page):
    page = Page(block_page)
    bodies = page.table("model", index=0)
    assert [r[0][0] for r in bodies["rows"]] == ["lower", "upper"]
    assert [r[4][1] for r in bodies["rows"]] == [65, 45]          # 13 x 5, 9 x 5 nodes
    materials = page.table("model", index=1)
    (mat,) = materials["rows"]
    assert [v for _, v in mat[1:4]] == [30e9, 0.2, 2500.0] and mat[4][0] == "lower, upper"
    loads_ = page.table("model", index=2)
    assert [r[2][0] for r in loads_["rows"]] == ["edge", "gravity"]
    interfaces = page.table("model", index=5)
    (row,) = interfaces["rows"]
    assert [c for c, _ in row[:4]] == ["joint", "upper, group 'bottom'", "lower, 9 nodes",
                                       "Coulomb, f = 0.5"]
    assert row[5][1] == 9
    assert "2 bodies, 80 elements, 110 nodes, 220 DOFs (26 supported)" in block_page


def test_status_algorithm_steps_version_and_units_are_stated(block, block_page):
    _, res = block
    assert f"ContactLCP {contactlcp.__version__}" in block_page
    assert 'class="verdict status-solved"' in block_page
    assert "<dt>steps</dt><dd>8</dd>" in block_page and res.steps == 8
    assert "compression: artificial pre-compression" in block_page
    assert "Units: force N, length m, stress Pa" in block_page
    assert "model " + str(BLOCK) in block_page
    assert Page(block_page).sections["events"] == "Events (8)"


def test_the_report_is_self_contained_with_embedded_figures(block_page):
    page = Page(block_page)
    assert len(page.images) == 4          # contact stresses, zones, stress contour, shape
    for src in page.images:
        head, _, data = src.partition(",")
        assert head == "data:image/png;base64"
        assert base64.b64decode(data)[:8] == b"\x89PNG\r\n\x1a\n"
    assert not re.search(r"<(script|link|iframe)\b", block_page, re.I)
    assert not re.search(r"""(src|href)=["']?(https?:|//|file:)""", block_page, re.I)
    assert "@media print" in block_page and 'name="viewport"' in block_page


def test_a_title_with_markup_is_escaped(block):
    mf, res = block
    text = report_html(res, mf, title="<script>alert('x')</script> & <b>", figures=False)
    assert "<script" not in text and "<b>" not in text
    assert "&lt;script&gt;alert(&#x27;x&#x27;)&lt;/script&gt; &amp; &lt;b&gt;" in text


def test_warnings_are_shown_escaped(block):
    """Gravity on bodies without density: a warning of the analysis, and one with
    markup in it that must come out as text."""
    text = BLOCK.read_text().replace("density = 2500.0", "density = 0.0")
    mf = loads(text, name=str(BLOCK))
    res = mf.solve()
    assert res.warnings and any("density" in w for w in res.warnings)
    res.warnings.append("side <A> & side \"B\"")
    page = report_html(res, mf, figures=False)
    assert f"<h3>Warnings ({len(res.warnings)})</h3>" in page
    assert "side &lt;A&gt; &amp; side &quot;B&quot;" in page
    assert f"<dt>warnings</dt><dd>{len(res.warnings)}</dd>" in page
    for w in res.warnings[:-1]:
        assert w.replace("'", "&#x27;").replace('"', "&quot;") in page


def test_without_units_the_report_says_consistent_units(block):
    import copy
    _, res = block
    assert "Units: force N, length m, stress Pa" in report_html(res, figures=False)
    res = copy.copy(res)
    res.units = {}                        # as solved through the API, without [units]
    page = report_html(res, figures=False)
    assert "Units: consistent units (the model gives none)" in page
    assert "ΣN [" not in page and "<th class=\"n\">ΣN</th>" in page


@pytest.mark.parametrize("stress_unit,name,factor", [("kPa", "kPa", 1e3), ("MPa", "MPa", 1e6),
                                                      (None, "Pa", 1.0),
                                                      (("tf/m²", 9806.65), "tf/m²", 9806.65)])
def test_contact_stresses_are_shown_in_the_stress_unit_asked_for(block, stress_unit, name,
                                                                factor):
    """The pair table's σn and τ and the largest-stress lines in the unit asked for (as
    ``--stress-unit``), the forces still in N: the values are the result's divided by
    the unit's size in Pa, exactly as the page carries them."""
    mf, res = block
    page_text = report_html(res, mf, figures=False, stress_unit=stress_unit)
    page = Page(page_text)
    pairs = page.table("interfaces", "pairs")
    assert f"σn [{name}]" in pairs["head"] and f"τ [{name}]" in pairs["head"]
    assert "x_n [N]" in pairs["head"]
    for head, values in ((f"σn [{name}]", res.table.sigma_n), (f"τ [{name}]", res.table.tau)):
        shown = sorted(v for _, v in page.column(pairs, head))
        assert np.allclose(shown, sorted(np.asarray(values) / factor), rtol=1e-12, atol=0)
    i = int(np.nanargmax(np.abs(res.table.sigma_n)))
    peak = f"{res.table.sigma_n[i] / factor:.4e}"
    assert f"Largest normal stress σn: {peak} {name} at" in page_text


def test_the_default_stress_unit_of_the_report_is_the_consoles(block, capsys):
    """"auto", as ``contactlcp solve`` prints: the block's largest σn (1.89 MPa) in MPa,
    with the same value in the report and on the console."""
    mf, res = block
    text = report_html(res, mf, figures=False)
    pairs = Page(text).table("interfaces", "pairs")
    assert "σn [MPa]" in pairs["head"]
    assert main(["solve", str(BLOCK)]) == 0
    line = next(ln for ln in capsys.readouterr().out.splitlines()
                if "largest normal stress" in ln)
    value, unit = line.split()[4:6]
    assert unit == "MPa" and float(value) == pytest.approx(1.8858, rel=1e-4)
    assert f"Largest normal stress σn: {value} MPa at" in text


def test_solve_report_follows_the_stress_unit_option(tmp_path):
    assert main(["solve", str(BLOCK), "--out", str(tmp_path), "--report", "--no-figures",
                 "--stress-unit", "MPa"]) == 0
    pairs = Page((tmp_path / "report.html").read_text(encoding="utf-8")).table(
        "interfaces", "pairs")
    assert "σn [MPa]" in pairs["head"] and "τ [MPa]" in pairs["head"]


def test_a_mechanism_report_shows_the_motion_and_no_state(tmp_path):
    mf = load_model(TOO_LARGE)
    res = mf.solve()
    assert res.status == "mechanism" and res.table is None
    path = contactlcp.report(res, tmp_path / "r.html", mf)
    text = path.read_text(encoding="utf-8")
    page = Page(text)
    assert 'class="verdict status-mechanism"' in text
    assert "Body &#x27;upper&#x27; slides along +x." in text
    motion = {r[0][0]: [v for _, v in r[1:4]] for r in page.table("mechanism")["rows"]}
    assert set(motion) == {"lower", "upper"}
    assert motion["upper"][0] == pytest.approx(res.mechanism.bodies["upper"][0])
    assert "No checks: the result has no contact state" in text
    assert "interfaces" not in page.sections and "resultants" not in page.sections
    assert len(page.images) == 0          # no state to draw (pre-compression: no path)
    assert page.sections["events"] == f"Events ({len(res.events)})"


def test_a_load_history_report_has_its_stages_events_and_final_state():
    mf = load_model(BAR)
    hist = mf.solve()
    text = report_html(hist, mf, figures=False)
    page = Page(text)
    stages = page.table("stages")
    assert [r[1][0] for r in stages["rows"]] == ["press", "pull", "unload", "reverse"]
    assert [r[2][0] for r in stages["rows"]] == ["solved"] * 4
    assert [r[4][1] for r in stages["rows"]] == [len(s.events) for s in hist.stages]
    (name,) = stages["head"][8:9]
    assert name.startswith("ΣN base")
    floors = round_off(hist)            # round-off is 0: ΣT of the pressed bar is 0
    assert floors["base"] == pytest.approx(1e-12 * 1025425.78125, rel=1e-6)
    for row, s in zip(stages["rows"], hist.stages):
        assert row[8][1] == stage_resultants(s, floors)["base"]["N"]
        assert row[9][1] == stage_resultants(s, floors)["base"]["T"]
    assert stages["rows"][0][9][1] == 0.0
    assert abs(stage_resultants(hist.stages[0])["base"]["T"]) <= floors["base"]
    events = page.table("events")
    assert len(events["rows"]) == len(hist.events) == 150
    assert page.sections["events"] == "Events (150)"
    # the final state in full: its checks and its interface resultants
    checks = {r[0][0]: r[1][1] for r in page.table("checks")["rows"]}
    assert checks == hist.final.checks
    n = page.column(page.table("interfaces", "resultants"), "ΣN [N]")[0][1]
    assert abs(n - hist.final.table.x_n.sum()) <= 1e-12 * abs(n)
    assert 'class="verdict status-solved"' in text


def test_a_history_to_collapse_states_its_load_factor(tmp_path):
    mf = load_model(WALL)
    hist = mf.solve()
    text = contactlcp.report(hist, tmp_path / "wall.html", mf).read_text(encoding="utf-8")
    page = Page(text)
    lam = hist.load_factor
    assert lam == pytest.approx(2.0667, abs=1e-4)
    assert f"λ* = {lam:.6g} (backfill): body &#x27;wall&#x27; slides along -x" in text
    assert page.table("stages")["rows"][-1][6][1] == lam
    # the loads at the end: backfill at λ*, self-weight 1 (not the factors 1 the model
    # was assembled with)
    factors = {r[0][0]: r[1][1] for r in page.table("model", index=2)["rows"]}
    assert factors == {"self-weight": 1.0, "backfill": lam}
    # figures of a history: the final state's four and the load-displacement curve
    assert len(page.images) == 5
    assert "plane strain, per metre of wall" in text


# -------------------------------------------------------------------------------- CLI
def _files(folder: Path) -> list[str]:
    return json.loads((folder / "summary.json").read_text())["files"]


def test_solve_report_writes_into_the_out_folder_and_lists_it(tmp_path, capsys):
    assert main(["solve", str(BLOCK), "--out", str(tmp_path), "--report"]) == 0
    assert _files(tmp_path)[-1] == "report.html"
    text = (tmp_path / "report.html").read_text(encoding="utf-8")
    # the figures embedded are the PNG files written next to it
    png = (tmp_path / "contact_stress.png").read_bytes()
    assert "data:image/png;base64," + base64.b64encode(png).decode() in text
    assert "report.html" in capsys.readouterr().out
    # a run without --report removes the stale report with the other files
    assert main(["solve", str(BLOCK), "--out", str(tmp_path), "--no-figures"]) == 0
    assert not (tmp_path / "report.html").exists()
    assert "report.html" not in _files(tmp_path)


def test_solve_report_of_a_history_and_without_figures(tmp_path):
    out = tmp_path / "out"
    assert main(["solve", str(BAR), "--out", str(out), "--report", "--no-figures"]) == 0
    assert "report.html" in _files(out) and "load_displacement.png" not in _files(out)
    page = Page((out / "report.html").read_text(encoding="utf-8"))
    assert len(page.table("stages")["rows"]) == 4
    assert len(page.images) >= 2                  # drawn for the report all the same


def test_solve_report_to_a_file_of_its_own(tmp_path, monkeypatch, capsys):
    target = tmp_path / "my report.html"
    assert main(["solve", str(TOO_LARGE), "--report", str(target)]) == 2
    assert 'class="verdict status-mechanism"' in target.read_text(encoding="utf-8")
    assert f"report written to {target}" in capsys.readouterr().out
    monkeypatch.chdir(tmp_path)
    assert main(["solve", str(BLOCK), "--report"]) == 0
    assert (tmp_path / "report.html").exists()


def test_solve_report_into_a_missing_folder_fails_before_solving(tmp_path, monkeypatch,
                                                                 capsys):
    from contactlcp.io.model_file import ModelFile

    def called(*args, **kwargs):
        raise AssertionError("solved although --report cannot be written")
    monkeypatch.setattr(ModelFile, "solve", called)
    assert main(["solve", str(BLOCK), "--report", str(tmp_path / "no" / "r.html")]) == 1
    assert "--report" in capsys.readouterr().err
    assert main(["solve", str(BLOCK), "--report", str(tmp_path)]) == 1
    assert "is a folder" in capsys.readouterr().err


def test_large_tables_are_cut_with_a_sentence(block):
    from contactlcp.reporting import state
    _, res = block
    text = state.interfaces_section(res, {}, max_rows=4)
    # the resultants and the foundation checks (a head and a row each), the pairs' head
    # and 4 pairs
    assert text.count("<tr>") == 2 + 2 + 1 + 4
    assert "The first 4 of 9 pairs along the interface" in text
    rows = state.events_table(res.events, [("event", lambda e: e.text)], max_rows=3)
    assert "".join(rows).count("<tr>") == 1 + 3
    assert "The first 3 of 8 events" in "".join(rows)
