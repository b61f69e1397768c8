"""What an engineer checks on a foundation (issue 21, item 7), checked on the strip
footing of examples/footing against its statics (docs/getting-started.md):

* ΣN = W + V, ΣT = −H; the normal resultant acts at e = 0.8 H / (W + V) from the base's
  centre (the moment of H, applied at the top y = 0.8 m, about the base; the weight and
  the column act on the centre line, friction in the base line);
* B = 2 m (the footing's base, side A, along t = +x), B/6 = 1/3 m: e = 0.190 m is in the
  middle third;
* rigid-footing pressures per metre (plane strain, thickness 1 m): q = N / B (1 ± 6e/B);
* the factor of safety against sliding FS = f (W + V) / H with f = 0.5;
* the mean σn over the closed length (the whole base) N / B, beside the largest σn at
  the toe x = 1 m, which is an end of the interface: a singular value.

Pushed to sliding (footing_sliding.toml, λ* = f (W + V) / H): e = 0.8 λ* H / (W + V) =
0.8 f = 0.4 m > B/6, the triangular distribution q_max = 2N / (3 (B/2 − e)) over
3 (B/2 − e) = 1.8 m, and FS = 1."""

import csv
import io
import json
import re
from contextlib import redirect_stdout

import pytest

from contactlcp.cli import main
from contactlcp.contact.resultants import END, interface_resultants, stress_place
from contactlcp.io import load_model
from contactlcp.io.results import extremes
from contactlcp.reporting import report_html
from tests.history_cases import FOOTING, FRICTION, H, V, W
from tests.test_report import Page

N = W + V
E = 0.8 * H / N
B = 2.0
Q_MAX, Q_MIN = N / B * (1 + 6 * E / B), N / B * (1 - 6 * E / B)
FS = FRICTION * N / H
SLIDING = FOOTING.parent / "footing_sliding.toml"


@pytest.fixture(scope="module")
def footing():
    mf = load_model(FOOTING)
    return mf, mf.solve()


def test_the_footing_checks_are_its_statics(footing):
    _, res = footing
    (r,) = interface_resultants(res)
    assert r["eccentricity"] == pytest.approx(E, rel=1e-9)
    assert r["width"] == pytest.approx(B, rel=1e-12) and r["thickness"] == 1.0
    assert r["e_limit"] == pytest.approx(B / 6, rel=1e-12) and r["middle_third"] is True
    assert r["q_max"] == pytest.approx(Q_MAX, rel=1e-9)
    assert r["q_min"] == pytest.approx(Q_MIN, rel=1e-9)
    assert r["q_max"] + r["q_min"] == pytest.approx(2 * N / B, rel=1e-9)   # the mean twice
    assert r["contact_length"] == pytest.approx(B, rel=1e-12)
    assert r["q_max_at"] == [1.0, 0.0]                  # the toe: e points towards +x
    assert r["sliding_fs"] == pytest.approx(FS, rel=1e-9)
    assert r["sliding_fs"] == pytest.approx(1 / r["mobilised"], rel=1e-12)
    assert r["mean_sigma_n"] == pytest.approx(N / B, rel=1e-9)


def test_the_largest_stress_is_singular_at_the_toe_beside_the_mean(footing):
    _, res = footing
    ext = extremes(res)["sigma_n"]
    assert (ext["x"], ext["y"]) == (1.0, 0.0) and ext["place"] == END
    assert stress_place(res, ext["pair"]) == END
    assert ext["mean"] == pytest.approx(N / B, rel=1e-9)       # 0.316 MPa
    assert ext["value"] > 8 * ext["mean"]                      # 2.59 MPa at the toe
    # a pair inside the base is not singular
    mid = int(abs(res.pairs.coords[:, 0]).argmin())
    assert stress_place(res, mid) is None


def test_the_console_files_and_report_say_them(footing, tmp_path):
    mf, res = footing
    out = tmp_path / "out"
    buf = io.StringIO()
    with redirect_stdout(buf):
        assert main(["solve", str(FOOTING), "--out", str(out), "--no-figures",
                     "--report"]) == 0
    printed = buf.getvalue()
    # the interface's second line, stresses in MPa (the console's unit for this model)
    line = next(x for x in printed.splitlines() if x.startswith("      foundation:"))
    assert f"B {B:.4g} m (thickness 1 m)" in line
    assert f"e {E:+.4g} m within B/6 = {B / 6:.4g} m (the middle third)" in line
    assert f"q_max {Q_MAX / 1e6:.4g} MPa at (1, 0), q_min {Q_MIN / 1e6:.4g} MPa" in line
    assert f"sliding: FS = f ΣN / |ΣT| = {FS:.4g}" in line
    head = next(x for x in printed.splitlines() if "largest normal stress" in x)
    assert "at an end of the interface: a singular value" in head
    assert f"mean over the closed length {N / B / 1e6:.4e} MPa" in head
    (row,) = csv.DictReader((out / "interfaces.csv").open())
    assert float(row["eccentricity [m]"]) == pytest.approx(E, rel=1e-9)
    assert float(row["B [m]"]) == B and float(row["B/6 [m]"]) == pytest.approx(B / 6)
    assert row["middle third"] == "1" and float(row["thickness [m]"]) == 1.0
    assert float(row["q_max [Pa]"]) == pytest.approx(Q_MAX, rel=1e-9)
    assert float(row["q_min [Pa]"]) == pytest.approx(Q_MIN, rel=1e-9)
    assert float(row["FS sliding"]) == pytest.approx(FS, rel=1e-9)
    assert float(row["mean sigma_n [Pa]"]) == pytest.approx(N / B, rel=1e-9)
    assert row["closed (frictionless)"] == "0"
    s = json.loads((out / "summary.json").read_text())
    (j,) = s["interfaces"]
    assert j["q_max"] == pytest.approx(Q_MAX, rel=1e-9) and j["middle_third"] is True
    assert j["sliding_fs"] == pytest.approx(FS, rel=1e-9)
    assert s["extremes"]["sigma_n"]["place"] == "end"
    assert s["extremes"]["sigma_n"]["mean"] == pytest.approx(N / B, rel=1e-9)
    text = (out / "report.html").read_text()
    page = Page(text)
    t = page.table("interfaces", "foundation")
    (r,) = t["rows"]
    col = {h: r[k] for k, h in enumerate(t["head"])}
    assert col["e [m]"][1] == pytest.approx(E, rel=1e-9)
    assert col["B/6 [m]"][1] == pytest.approx(B / 6, rel=1e-12)
    assert col["middle third"][0] == "yes"
    assert col["q_max [MPa]"][1] == pytest.approx(Q_MAX / 1e6, rel=1e-9)
    assert col["q_min [MPa]"][1] == pytest.approx(Q_MIN / 1e6, rel=1e-9)
    assert col["FS sliding"][1] == pytest.approx(FS, rel=1e-9)
    assert col["FS sliding"][0] == f"{FS:.4g}"
    assert col["mean σn [MPa]"][1] == pytest.approx(N / B / 1e6, rel=1e-9)
    assert re.search(r"Largest normal stress σn: [^<]*at an end of the interface: a "
                     r"singular value[^<]*; mean over the closed length 3\.1619e-01 MPa",
                     text)


def test_beyond_the_middle_third_the_rigid_footing_pressure_is_triangular():
    history = load_model(SLIDING).solve()
    (r,) = interface_resultants(history.final)
    assert r["eccentricity"] == pytest.approx(0.8 * FRICTION, rel=1e-9)      # 0.4 m
    assert r["middle_third"] is False
    assert r["contact_length"] == pytest.approx(3 * (B / 2 - 0.4), rel=1e-9)  # 1.8 m
    assert r["q_max"] == pytest.approx(2 * N / (3 * (B / 2 - 0.4)), rel=1e-9)
    assert r["q_min"] == 0.0
    assert r["sliding_fs"] == pytest.approx(1.0, rel=1e-9)                  # it slides


def test_a_peak_at_a_corner_of_side_a_is_singular_and_a_uniform_end_is_not():
    """An L-shaped side A (down a wall, then along a floor; a continuum): the peak at the
    corner (0, 0), where side A turns by 90°, is singular; the ends, below the mean, are
    not; a frame's side A is never singular (a line load)."""
    from types import SimpleNamespace as NS

    import numpy as np

    from contactlcp.contact.resultants import CORNER

    X = np.array([[0.0, 1.0], [0.0, 0.5], [0.0, 0.0], [0.5, 0.0], [1.0, 0.0]])
    t = np.array([[0.0, -1.0]] * 2 + [[0.7071, -0.7071]] + [[1.0, 0.0]] * 2)

    def result(continuum: bool):
        pairs = NS(interface=np.zeros(5, int), coords=X, tangent=t, length=np.ones(5),
                   node_a=np.arange(5))
        table = NS(x_n=np.array([1.0, 1.0, 10.0, 1.0, 1.0]), state=np.array(["stick"] * 5))
        model = NS(body=lambda name: NS(is_continuum=continuum))
        system = NS(dofs=NS(owner=lambda node: ("a", node)), model=model)
        return NS(pairs=pairs, table=table, internals=NS(basic=NS(system=system)))

    assert stress_place(result(True), 2) == CORNER
    assert stress_place(result(True), 0) is None and stress_place(result(True), 4) is None
    assert stress_place(result(False), 2) is None
