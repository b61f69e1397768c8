"""What a result reports (issue 14): a short repr with the internals under one attribute,
frictionless pairs closed or open, point supports of frames as forces, round-off below
the checks' limits written as zero, a rigid base named, and honest units."""

import csv
from pathlib import Path

import numpy as np
import pytest

import contactlcp as cl
from contactlcp import fem
from contactlcp.analysis import CHECK_LIMITS, Internals, zones_phrase
from contactlcp.cli import main
from contactlcp.contact.recovery import PairTable
from contactlcp.errors import ModelError
from contactlcp.io import results
from contactlcp.io.model_file import load_model
from contactlcp.io.units import check_units, derived_stress, units_of

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def read_rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


@pytest.fixture(scope="module")
def block():
    return load_model(EXAMPLES / "block_on_block.toml").solve()


@pytest.fixture(scope="module")
def beam():
    return load_model(EXAMPLES / "beam_on_supports.toml").solve()


# ------------------------------------------------------------------- the result object

def test_repr_is_short_and_says_status_checks_and_zones(block):
    text = repr(block)
    assert len(text) < 600, len(text)
    assert text.startswith("ContactResult(status='solved', algorithm='compression', steps=8")
    assert f"checks='all {len(CHECK_LIMITS)} checks within their limits'" in text
    assert "zones={'open': 1, 'stick': 3, 'slip': 5}" in text
    assert isinstance(block.internals, Internals)
    assert block.internals.lcp.M.shape == (27, 27)       # 9 normal + 2 x 9 tangential
    assert len(repr(block.internals)) < 120
    assert not hasattr(block, "lcp") and not hasattr(block, "rows")


def test_a_failed_check_is_named_in_the_verdict(block):
    import copy
    bad = copy.copy(block)
    bad.checks = dict(block.checks, equilibrium=3e-6)
    assert bad.checks_verdict() == "FAILED: equilibrium 3.0e-06 > 1e-08"


def test_pair_records_sum_to_the_interface_resultants(block):
    rows = results.pair_records(block)
    (rec,) = cl.contact.resultants.interface_resultants(block)
    assert sum(r["x_n"] for r in rows) == pytest.approx(rec["N"], rel=1e-14)
    assert sum(r["x_t"] for r in rows) == pytest.approx(rec["T"], rel=1e-14)
    assert {r["body_a"] for r in rows} == {"upper"} and {r["body_b"] for r in rows} == {"lower"}


# ------------------------------------------------------------------ states and points

def test_zones_phrase_counts_in_words():
    assert zones_phrase({"stick": 1, "slip": 1, "open": 1}) == "1 pair sticks, 1 slips, 1 is open"
    assert zones_phrase({"stick": 0, "slip": 0, "open": 52, "closed": 33}) == \
        "33 pairs are closed, 52 are open"
    assert zones_phrase({"stick": 2, "slip": 0, "open": 0, "closed": 1}) == \
        "2 pairs stick, 0 slip, 1 is closed, 0 are open"


def test_frictionless_supports_are_closed_or_open_and_point_forces(beam, tmp_path):
    """LIRA test 6.1: the beam on three one-sided point supports. R(x = 2) = 3.85080 tf,
    R(x = 6) = 0.53015 tf, the support at x = 4 lifts off (closed forms in the example)."""
    t = beam.table
    assert list(t.state) == ["closed", "open", "closed"]
    assert beam.zones == {"open": 1, "stick": 0, "slip": 0, "closed": 2}
    assert t.x_n[0] == pytest.approx(3.85080, abs=1e-5)
    assert t.x_n[2] == pytest.approx(0.53015, abs=1e-5)
    # a point support carries a force: no tributary length, no stress
    assert np.all(beam.pairs.length == 0.0) and np.all(np.isnan(t.sigma_n))
    ext = results.extremes(beam)
    assert "sigma_n" not in ext and "tau" not in ext
    assert ext["x_n"]["value"] == pytest.approx(3.85080, abs=1e-5)
    out = tmp_path / "out"
    assert main(["solve", str(EXAMPLES / "beam_on_supports.toml"), "--out", str(out),
                 "--no-figures"]) == 0
    rows = read_rows(out / "contact.csv")
    assert [r["state"] for r in rows] == ["closed", "open", "closed"]
    assert [r["sigma_n [tf/m²]"] for r in rows] == ["", "", ""]
    assert [r["body_b"] for r in rows] == ["rigid base"] * 3
    assert [r["node_b"] for r in rows] == ["", "", ""]
    # the open pair reports exactly zero force, not round-off
    assert float(rows[1]["x_n [tf]"]) == 0.0


def test_a_beam_resting_along_its_length_has_a_line_pressure():
    """The frame tributary length: half the adjacent elements at a node of a run of side
    nodes (a beam on a base along its length); a node of the side with no element to
    another node of the side is a point (length 0)."""
    from contactlcp.contact.pairs import build_pairs
    mesh = fem.mesh.line((0.0, 0.0), (4.0, 0.0), 4)
    model = fem.Model()
    model.add(fem.frame("beam", mesh, fem.Material(E=1e7, nu=0.3), area=0.1, inertia=1e-3))
    dofs = fem.assemble(model).dofs
    along = cl.Interface("ground", body_a="beam", nodes_a=[0, 1, 2, 3, 4], normal=(0, 1))
    points = cl.Interface("posts", body_a="beam", nodes_a=[0, 2, 3], normal=(0, 1))
    assert build_pairs(model, dofs, [along]).length.tolist() == [0.5, 1.0, 1.0, 1.0, 0.5]
    assert build_pairs(model, dofs, [points]).length.tolist() == [0.0, 1.0, 1.0]


# -------------------------------------------------------------------------- round-off

def test_reported_table_writes_round_off_below_the_check_limits_as_zero():
    t = PairTable(x_n=np.array([1e5, -1.4e-8, 2e-4, 1e-3]),
                  x_t=np.array([-3e4, 1e-9, 1e-3, 0.0]),
                  gap=np.array([-8.5e-22, 1e-3, 5e-15, 2e-13]),
                  slip=np.array([2e-6, 1e-16, 0.0, 0.0]),
                  state=np.array(["stick", "open", "stick", "open"], object),
                  direction=np.zeros(4, int), sigma_n=np.array([2e5, -2.8e-8, 4e-4, 2e-3]),
                  tau=np.array([-6e4, 2e-9, 2e-3, 0.0]),
                  limit=np.array([3e4, 0.0, 6e-5, 3e-4]),
                  force_scale=2e5, displacement_scale=1e-3)
    r = t.reported()
    # forces of open pairs: floor 1e-8 × 2e5 = 2e-3; gaps of pairs in contact and slips:
    # 1e-9 × 1e-3 = 1e-12; a small force of a pair in contact stays (it balances a load)
    assert r.x_n.tolist() == [1e5, 0.0, 2e-4, 0.0] and r.x_t.tolist() == [-3e4, 0.0, 1e-3, 0.0]
    assert r.sigma_n.tolist() == [2e5, 0.0, 4e-4, 0.0]
    assert r.tau.tolist() == [-6e4, 0.0, 2e-3, 0.0]
    assert r.gap.tolist() == [0.0, 1e-3, 0.0, 2e-13] and r.slip.tolist() == [2e-6, 0.0, 0, 0]
    assert t.x_n[1] == -1.4e-8          # the table itself is unchanged (checks read it)
    # an open Tresca pair keeps its shear: its limit holds open or closed
    tresca = PairTable(x_n=np.array([0.0]), x_t=np.array([-4.2e-6]), gap=np.array([1e-3]),
                       slip=np.array([0.0]), state=np.array(["open"], object),
                       direction=np.zeros(1, int), sigma_n=np.array([0.0]),
                       tau=np.array([-2.4e-6]), limit=np.array([1e-5]), force_scale=5e2,
                       displacement_scale=1e-6).reported()
    assert tresca.x_t.tolist() == [-4.2e-6] and tresca.tau.tolist() == [-2.4e-6]


def test_a_light_block_on_tresca_pairs_keeps_its_shear_in_the_csv(tmp_path):
    """A block of 2e-3 N on a Tresca interface (limit 2.3e-4 Pa: 9.2e-4 N per pair) over a
    base that weighs 6e5 N: its open pairs carry their Tresca shear, 1e-9 of the model's
    force scale. Before, that was below the reported zeros (1e-8 of the model's loads)
    and contact.csv wrote 0 for it, so the block's shear forces no longer balanced
    (off by 9.2e-4 N; fuzz seed 24, case 9). Units N, m, Pa."""
    text = """
[materials.soil]
E = 5.94e7
nu = 0.49
density = 386.0
[materials.plate]
E = 2.6e10
nu = 0.2
density = 2.1e-5
[[bodies]]
name = "lower"
material = "soil"
plane = "stress"
thickness = 7.87
mesh = { rectangle = { x = [-9.5, 13.9], y = [-13.4, -12.7], n = [28, 10] } }
[[bodies]]
name = "upper"
material = "plate"
plane = "stress"
thickness = 2.353
mesh = { rectangle = { x = [-7.8, 2.2], y = [-12.7, -7.0], n = [6, 2] } }
[[supports]]
body = "lower"
nodes = "bottom"
dofs = "uv"
[[loads]]
type = "gravity"
[[loads]]
type = "edge"
body = "upper"
edges = "top"
pressure = 3.5e-4
[[loads]]
type = "nodal"
body = "upper"
nodes = { near = [-7.8, -7.0] }
fy = -2.0e-3
[[interfaces]]
name = "joint"
a = { body = "upper", nodes = "bottom" }
b = { body = "lower", nodes = "top" }
normal = [0.0, 1.0]
tresca = 2.33e-4
gap = 9.1e-7
"""
    path = tmp_path / "light_on_tresca.toml"
    path.write_text(text)
    assert main(["solve", str(path), "--out", str(tmp_path / "out"), "--no-figures"]) == 0
    rows = read_rows(tmp_path / "out" / "contact.csv")
    x_t = np.array([float(r["x_t"]) for r in rows])
    res = load_model(path).solve()
    limit = 2.33e-4 * res.pairs.length * res.pairs.thickness
    opened = np.array([r["state"] == "open" for r in rows])
    assert opened.sum() >= 2
    # the open pairs slide on their limit, and the written shears balance the block
    assert np.allclose(np.abs(x_t[opened]), limit[opened], rtol=1e-9, atol=0)
    assert abs(x_t.sum()) <= 1e-9 * np.abs(x_t).sum()
    assert np.array_equal(x_t, res.table.x_t)


def test_open_pairs_report_zero_force_in_the_csv(block, tmp_path):
    results.write_contact_csv(block, tmp_path / "c.csv")
    rows = read_rows(tmp_path / "c.csv")
    opened = [r for r in rows if r["state"] == "open"]
    assert len(opened) == 1 and float(opened[0]["x_n [N]"]) == 0.0
    assert float(opened[0]["tau [Pa]"]) == 0.0


# ------------------------------------------------------------------------------ units

def test_units_derive_the_stress_and_say_consistent_without_a_table():
    assert units_of(None) == {"force": "", "length": "", "stress": "",
                              "system": "consistent units"}
    assert units_of({"force": "kN", "length": "m"})["stress"] == "kPa"
    assert units_of({"force": "N", "length": "mm"})["stress"] == "MPa"
    assert derived_stress("tf", "m") == "tf/m²"
    assert results.contact_columns(None)[6:9] == [("x", "x"), ("y", "y"), ("x_n", "x_n")]


@pytest.mark.parametrize("units", [{"force": "kN", "length": "m", "stress": "kPa"},
                                   {"force": "N", "length": "mm", "stress": "MPa"},
                                   {"force": "N", "length": "mm", "stress": "N/mm^2"},
                                   {"force": "tf", "length": "m", "stress": "tf/m^2"},
                                   {"force": "kip", "length": "in", "stress": "ksi"}])
def test_consistent_unit_tables_pass(units):
    check_units(units)


def test_an_inconsistent_stress_unit_is_an_error_naming_the_field(tmp_path):
    with pytest.raises(ModelError, match=r"units.stress = 'MPa' is not force / length² = "
                                         r"kN/m² \(= kPa\)"):
        check_units({"force": "kN", "length": "m", "stress": "MPa"})
    text = (EXAMPLES / "block_on_block.toml").read_text()
    assert "[units]" in text
    bad = tmp_path / "bad.toml"
    assert 'stress = "Pa"' in text
    bad.write_text(text.replace('stress = "Pa"', 'stress = "MPa"', 1))
    with pytest.raises(ModelError, match=r"bad.toml: units.stress: 'MPa' is not force / length² = N/m² \(= Pa\)"):
        load_model(bad)


def test_the_console_shows_stresses_in_the_display_unit(capsys):
    """--stress-unit scales the console's stresses as the figures' (Hertz: p0 = 549 MPa)."""
    hertz = str(EXAMPLES / "hertz.toml")
    assert main(["solve", hertz, "--stress-unit", "kPa"]) == 0
    kpa = capsys.readouterr().out
    assert main(["solve", hertz, "--stress-unit", "Pa"]) == 0
    pa = capsys.readouterr().out

    def peak(text):
        line = next(x for x in text.splitlines() if "largest normal stress" in x)
        return float(line.split()[4]), line.split()[5]

    (v_kpa, u_kpa), (v_pa, u_pa) = peak(kpa), peak(pa)
    assert (u_kpa, u_pa) == ("kPa", "Pa")
    assert v_kpa * 1e3 == pytest.approx(v_pa, rel=1e-4)
    assert 5.4e8 < v_pa < 5.6e8
    # a pascal unit for a model in tf: refused before solving
    assert main(["solve", str(EXAMPLES / "beam_on_supports.toml"), "--stress-unit",
                 "MPa"]) == 1


def test_a_model_without_units_writes_unit_free_headers(tmp_path, capsys):
    text = (EXAMPLES / "block_on_block.toml").read_text()
    start = text.index("[units]")
    end = text.index("\n[", start + 1)
    plain = tmp_path / "plain.toml"
    plain.write_text(text[:start] + text[end + 1:])
    out = tmp_path / "out"
    assert main(["solve", str(plain), "--out", str(out), "--no-figures"]) == 0
    printed = capsys.readouterr().out
    assert "units: consistent units (the model file has no [units] table)" in printed
    assert " Pa " not in printed and " N," not in printed
    with open(out / "contact.csv", newline="") as fh:
        head = next(csv.reader(fh))
    assert "x_n" in head and "sigma_n" in head and not any("[" in h for h in head)


def test_a_load_history_has_a_short_repr():
    hist = load_model(EXAMPLES / "retaining_wall_staged.toml").solve()
    text = repr(hist)
    assert len(text) < 1000, len(text)
    assert text.startswith("HistoryResult(status='mechanism', stages=3, events=")
    assert "load_factor=2.06667" in text and ".;" not in hist.message
    assert repr(hist.stages[2]).startswith("StageResult(\"stage 3 ('overload')\", "
                                           "status='mechanism'")
