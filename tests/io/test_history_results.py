"""The files of a load history (contactlcp.io.history_results): summary.json carries
every stage's end state and the events, history.csv the curve, contact.csv the final
state, contact_stage<k>.csv every stage's."""

import csv
import json

import numpy as np
import pytest

from contactlcp import fem
from contactlcp.io import results
from contactlcp.io.history_results import (history_columns, write_history_all,
                                           write_history_csv)
from tests.history_cases import (BAR, FRICTION, H, N_BAR, V, W, bar_history,
                                 footing_history)

UNITS = {"force": "N", "length": "m", "stress": "Pa"}


def read_csv(path):
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    return rows[0], rows[1:]


@pytest.fixture(scope="module")
def bar_out(tmp_path_factory):
    out = tmp_path_factory.mktemp("bar")
    paths = write_history_all(bar_history(), out, UNITS, all_stages=True, title="bar")
    return out, paths


@pytest.fixture(scope="module")
def footing_out(tmp_path_factory):
    out = tmp_path_factory.mktemp("footing")
    write_history_all(footing_history(), out, UNITS)
    return out


def test_bar_summary_has_every_stage_with_its_factors_and_zones(bar_out):
    out, _ = bar_out
    s = json.loads((out / "summary.json").read_text())
    res = bar_history()
    assert s["analysis"] == "load history" and s["status"] == "solved" and s["success"]
    assert s["title"] == "bar"
    assert [st["stage"] for st in s["stages"]] == [1, 2, 3]
    assert [st["name"] for st in s["stages"]] == ["press", "pull", "release"]
    assert [st["factors_end"] for st in s["stages"]] == [
        {"pressure": 1.0, "pull": 0.0}, {"pressure": 1.0, "pull": 1.0},
        {"pressure": 1.0, "pull": 0.0}]
    assert s["stages"][2]["factors_start"] == {"pressure": 1.0, "pull": 1.0}
    assert all(st["status"] == "solved" and st["checks_pass"] for st in s["stages"])
    # loaded: slip where F − f q S > 0, S the weight from the end: F/(f q) = 204.4 m of
    # 260 m, the last 13 of 16 nodes (h = 16.25 m); unloaded to 0: reverse slip where
    # 2 f q S < F, S < 102.2 m: the last 6 nodes (S = 8.125, 24.375, …, 89.375)
    assert s["stages"][1]["zones"] == {"open": 0, "stick": 3, "slip": 13}
    assert s["stages"][2]["zones"] == {"open": 0, "stick": 10, "slip": 6}
    assert [st["events"] for st in s["stages"]] == [len(x.events) for x in res.stages]
    assert s["stages"][1]["events"] == 13        # each of the 13 pairs starts slipping once
    assert s["load_factor"] is None and all(st["load_factor"] is None for st in s["stages"])
    assert s["monitor"] == {"body": "bar", "node": N_BAR, "component": "u",
                            "label": f"u (node {N_BAR} of 'bar')"}
    assert s["stages"][1]["displacement"] == res.stages[1].curve["displacement"][-1]


def test_bar_summary_interface_resultants_balance_the_loads(bar_out):
    out, _ = bar_out
    s = json.loads((out / "summary.json").read_text())
    h = BAR["L"] / N_BAR
    # the clamped node carries q h / 2 of the pressure; the friction takes all of the pull
    # (no axial force reaches the stick zone at the clamp)
    normal = BAR["q"] * (BAR["L"] - h / 2)
    for st, pull in zip(s["stages"], (0.0, 1.0, 0.0)):
        base = st["interfaces"]["base"]
        assert base["N"] == pytest.approx(normal, rel=1e-12)
        assert base["T"] == pytest.approx(-pull * BAR["F"], rel=1e-9, abs=1e-9 * normal)


def test_bar_summary_lists_every_event_numbered_from_stage_one(bar_out):
    out, _ = bar_out
    s = json.loads((out / "summary.json").read_text())
    res = bar_history()
    assert len(s["events"]) == len(res.events) == 13 + 19
    first = s["events"][0]
    e = res.events[0]
    assert first == {"stage": e.stage + 1, "t": e.parameter, "factors": dict(e.factors),
                     "pair": e.pair, "kind": e.kind, "text": e.text}
    assert first["stage"] == 2 and first["kind"] == "starts slipping" and first["pair"] == 15
    # on release the 13 slipping pairs stick at once, then 6 slip back one by one
    kinds = [e["kind"] for e in s["events"] if e["stage"] == 3]
    assert kinds == ["stops slipping"] * 13 + ["starts slipping"] * 6


def test_history_csv_has_one_row_per_curve_point(bar_out):
    out, _ = bar_out
    header, rows = read_csv(out / "history.csv")
    res = bar_history()
    curve = res.curve()
    assert header == ["stage", "t", "factor pressure", "factor pull", "displacement [m]",
                      "N base [N]", "T base [N]", "events"]
    assert header == history_columns(res, UNITS)
    assert len(rows) == len(curve["parameter"]) == 2 + 15 + 8
    col = {h: [r[k] for r in rows] for k, h in enumerate(header)}
    # floats written with 12 significant digits (the digits beyond are round-off): the
    # columns read back to 5e-13 of each value
    for key, ref in (("displacement [m]", curve["displacement"]), ("factor pull", curve["pull"]),
                     ("t", curve["parameter"])):
        np.testing.assert_allclose(np.array(col[key], float), ref, rtol=5e-12, atol=0)
    digits = [len(x.split("e")[0].replace("-", "").replace(".", "").lstrip("0"))
              for x in col["t"] + col["factor pull"] + col["displacement [m]"]]
    assert max(digits) <= 12                    # 0.0099375, not 0.009937500000000061
    assert [int(k) for k in col["stage"]] == list(curve["stage"] + 1)
    assert sum(int(k) for k in col["events"]) == len(res.events)
    # the 13 re-sticks happen at the first point of the release stage
    release = [int(k) for k, st in zip(col["events"], col["stage"]) if st == "3"]
    assert release[0] == 13
    # the residual displacement after the release, the last row
    assert float(col["displacement [m]"][-1]) == pytest.approx(
        res.stages[2].curve["displacement"][-1], rel=5e-12)
    assert 0.4 < float(rows[-1][4]) / max(curve["displacement"]) < 0.6


def test_final_contact_csv_and_one_per_stage_with_all_stages(bar_out):
    out, paths = bar_out
    res = bar_history()
    names = [p.name for p in paths]
    assert names == ["summary.json", "history.csv", "contact.csv", "interfaces.csv",
                     "reactions.csv", "nodes.csv", "beam_forces.csv", "result.vtu",
                     "contact_stage1.csv", "contact_stage2.csv", "contact_stage3.csv"]
    assert json.loads((out / "summary.json").read_text())["files"] == names
    header, rows = read_csv(out / "contact.csv")
    xn = [float(r[header.index("x_n [N]")]) for r in rows]
    assert np.array_equal(xn, res.final.table.x_n)
    for k, st in enumerate(res.stages, start=1):
        header, rows = read_csv(out / f"contact_stage{k}.csv")
        state = [r[header.index("state")] for r in rows]
        assert state == list(st.result.table.state)
    header, rows = read_csv(out / "contact_stage2.csv")
    assert sum(r[header.index("state")] == "slip" for r in rows) == 13


def test_footing_summary_collapse_factor_is_friction_times_normal_over_push(footing_out):
    s = json.loads((footing_out / "summary.json").read_text())
    res = footing_history()
    assert s["status"] == "mechanism" and s["success"]
    assert len(s["stages"]) == 3
    push = s["stages"][2]
    assert push["status"] == "mechanism" and push["open_ended"] and push["grow"] == {"push": 1}
    assert push["load_factor"] == s["load_factor"] == res.load_factor
    assert push["limit"] == res.stages[2].limit
    assert push["factors_end"]["push"] == push["load_factor"]
    assert push["factors_end"]["column"] == 1.0 and push["factors_end"]["self-weight"] == 1.0
    # sliding: λ* H = f (W + V), and the base carries N = W + V, T = −λ* H
    assert push["load_factor"] == pytest.approx(FRICTION * (W + V) / H, rel=1e-6)
    base = push["interfaces"]["base"]
    assert base["N"] == pytest.approx(W + V, rel=1e-9)
    assert base["T"] == pytest.approx(-push["load_factor"] * H, rel=1e-9)
    assert push["mechanism"]["description"] == "body 'footing' slides along +x"
    assert push["mechanism"]["moving"] == ["footing"]
    assert push["zones"]["slip"] == res.final.pairs.m
    assert [st["status"] for st in s["stages"][:2]] == ["solved", "solved"]
    assert s["stages"][0]["interfaces"]["base"]["N"] == pytest.approx(W, rel=1e-9)
    assert s["stages"][0]["mechanism"] is None and s["stages"][0]["load_factor"] is None
    assert len(s["events"]) == len(res.events) == sum(st["events"] for st in s["stages"])


def test_the_push_of_the_footing_case_is_the_horizontal_edge_load():
    """H above is what the push case applies: the resultant of its edge load."""
    system = footing_history().final.internals.basic.system
    f = fem.load_vector(system.model, system.dofs, {"push": 1.0})
    assert fem.resultant(system.dofs, f)[0] == pytest.approx(H, rel=1e-12)


def test_history_csv_of_the_footing_matches_its_curve(footing_out, tmp_path):
    res = footing_history()
    header, rows = read_csv(footing_out / "history.csv")
    curve = res.curve()
    assert len(rows) == len(curve["parameter"])
    k = header.index("displacement [m]")
    np.testing.assert_allclose([float(r[k]) for r in rows], curve["displacement"],
                               rtol=5e-12, atol=0)
    k = header.index("factor push")
    assert float(rows[-1][k]) == pytest.approx(res.load_factor, rel=5e-12)
    assert len(rows[-1][k]) <= len("0.") + 12            # 12 significant digits at most
    # the file alone, in other units
    write_history_csv(res, tmp_path / "h.csv", {"force": "kN", "length": "mm"})
    assert read_csv(tmp_path / "h.csv")[0][5:9] == [
        "displacement [mm]", "N base [kN]", "T base [kN]", "events"]


def test_stage_files_of_an_earlier_run_are_removed_but_not_lookalikes(tmp_path):
    """Only what the earlier run's manifest lists goes, however alike the other names."""
    for name in ("contact_stage1.csv", "contact_stage12.csv", "contact_stage.csv",
                 "contact_stage01.csv", "contact_stage2.csv.bak", "history.csv",
                 "contact_stage7.csv"):
        (tmp_path / name).write_text("old")
    (tmp_path / "summary.json").write_text(json.dumps({"files": [
        "summary.json", "contact_stage1.csv", "contact_stage12.csv", "history.csv"]}))
    removed = results.clear_outputs(tmp_path)
    assert sorted(p.name for p in removed) == ["contact_stage1.csv", "contact_stage12.csv",
                                               "history.csv", "summary.json"]
    assert sorted(p.name for p in tmp_path.iterdir()) == [   # contact_stage7: the user's
        "contact_stage.csv", "contact_stage01.csv", "contact_stage2.csv.bak",
        "contact_stage7.csv"]


def test_a_history_run_after_another_leaves_no_stage_file_of_the_first(tmp_path):
    write_history_all(bar_history(), tmp_path, UNITS, all_stages=True)
    assert (tmp_path / "contact_stage3.csv").exists()
    write_history_all(bar_history(), tmp_path, UNITS)
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == ["beam_forces.csv", "contact.csv", "history.csv", "interfaces.csv",
                     "nodes.csv", "reactions.csv", "result.vtu", "summary.json"]
