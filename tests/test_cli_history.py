"""``contactlcp solve`` on a model with [[stages]]: every stage's end state printed,
λ* with the mechanism, the exit code of a history, the files of --out (--all-stages)."""

import re
import json
from pathlib import Path

import numpy as np
import pytest

from contactlcp.cli import main
from tests.history_cases import BAR, FRICTION, H, V, W

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
FOOTING_SLIDING = EXAMPLES / "footing" / "footing_sliding.toml"


#: the bar of method.md §8, example 1, with 16 elements, pressed, pulled and released
BAR_TOML = """
title = "Bar pressed, pulled and released"
[units]
force = "N"
length = "m"
[materials.bar]
E = 1.95e10
[[bodies]]
name = "bar"
material = "bar"
element = "truss"
area = 0.09361948717948718
mesh = {{ line = {{ from = [0.0, 0.0], to = [260.0, 0.0], n = 16 }} }}
[[supports]]
body = "bar"
nodes = "start"
dofs = "uv"
[[loads]]
case = "pressure"
type = "beam"
body = "bar"
qy = -3975.0
axes = "global"
[[loads]]
case = "pull"
type = "nodal"
body = "bar"
nodes = "end"
fx = 243750.0
[[interfaces]]
name = "base"
a = {{ body = "bar", nodes = {{ box = [0.1, 300.0, -1.0, 1.0] }} }}
normal = [0.0, 1.0]
friction = 0.3
[[stages]]
name = "press"
factors = {{ pressure = 1.0 }}
[[stages]]
name = "pull"
factors = {{ pull = {pull} }}
[[stages]]
name = "release"
factors = {{ pull = 0.0 }}
[history]
monitor = {{ body = "bar", node = "end", component = "u" }}
"""


def bar_file(tmp_path, pull: float = 1.0) -> Path:
    path = tmp_path / "bar_staged.toml"
    path.write_text(BAR_TOML.format(pull=pull))
    return path


def stage_block(printed: str, label: str) -> str:
    """The lines printed for one stage, up to the next stage (or the end)."""
    start = printed.index(f"\n{label}: ") + 1
    nxt = printed.find("\nstage ", start)
    return printed[start:nxt if nxt > 0 else None]


def test_bar_history_prints_every_stage_end_state(tmp_path, capsys):
    assert main(["solve", str(bar_file(tmp_path))]) == 0
    printed = capsys.readouterr().out
    assert "load history: solved after 3 stages, 32 events" in printed
    assert "  monitored displacement: u (node 16 of 'bar')" in printed
    pull = stage_block(printed, "stage 2 ('pull')")
    assert pull.startswith("stage 2 ('pull'): solved, 13 events in 14 steps")
    assert "  factors: pull 0 → 1, pressure 1\n" in pull
    # F/(f q) = 204.4 m of 260 m slips: the last 13 of the 16 nodes
    assert "  zones: 3 pairs stick, 13 slip, 0 are open\n" in pull
    assert "    cone violation" in pull and "FAILED" not in printed
    # ΣN = q (L − h/2) (the clamp takes q h/2), ΣT = −F: the friction takes the pull
    normal = BAR["q"] * (BAR["L"] - BAR["L"] / 32)
    assert f"; ΣN {normal:.6g} N, ΣT {-BAR['F']:.6g} N; N acts at " in pull
    release = stage_block(printed, "stage 3 ('release')")
    assert "  factors: pull 1 → 0, pressure 1\n" in release
    assert "  zones: 10 pairs stick, 6 slip, 0 are open\n" in release  # 2 f q S < F: 6 nodes
    u_end = float(release.split("u (node 16 of 'bar') at the end: ")[1].split()[0])
    u_max = float(pull.split("u (node 16 of 'bar') at the end: ")[1].split()[0])
    assert 0.4 < u_end / u_max < 0.6         # the residual slip: about half the maximum
    assert "λ*" not in printed and "Mechanism" not in printed


def test_bar_history_out_writes_the_final_state_the_history_and_every_stage(tmp_path,
                                                                           capsys):
    out = tmp_path / "out"
    assert main(["solve", str(bar_file(tmp_path)), "--out", str(out), "--all-stages"]) == 0
    files = ["summary.json", "history.csv", "contact.csv", "interfaces.csv", "reactions.csv",
             "nodes.csv", "beam_forces.csv", "result.vtu",
             "contact_stage1.csv", "contact_stage2.csv", "contact_stage3.csv",
             "contact_stress.png", "contact_zones.png", "deformed_shape.png",
             "beam_forces.png", "load_displacement.png", "load_loop.png"]  # a bar: no contour
    summary = json.loads((out / "summary.json").read_text())
    assert summary["files"] == files
    assert sorted(p.name for p in out.iterdir()) == sorted(files)
    assert f"written to {out}/: {', '.join(files)}" in capsys.readouterr().out
    assert [s["factors_end"]["pull"] for s in summary["stages"]] == [0.0, 1.0, 0.0]
    assert summary["source"] == str(bar_file(tmp_path))
    assert summary["title"] == "Bar pressed, pulled and released"
    rows = (out / "history.csv").read_text().splitlines()
    assert len(rows) - 1 == sum(s["steps"] + 1 for s in summary["stages"])
    for name in files:
        if name.endswith(".png"):
            assert (out / name).read_bytes()[:4] == b"\x89PNG"
    # a later run without --all-stages and --no-figures: no stale file of the first
    assert main(["solve", str(bar_file(tmp_path)), "--out", str(out), "--no-figures"]) == 0
    assert sorted(p.name for p in out.iterdir()) == sorted(
        ["summary.json", "history.csv", "contact.csv", "interfaces.csv", "reactions.csv",
         "nodes.csv", "beam_forces.csv", "result.vtu"])


def footing_pushed_to(tmp_path, push: float) -> Path:
    """footing_sliding.toml with a closed last stage: push 0 → ``push``."""
    text = FOOTING_SLIDING.read_text()
    grow = 'grow = { push = 1.0 }\nuntil = "mechanism"\n'
    assert text.count(grow) == 1 and text.count('path = "footing.msh"') == 2
    mesh = (FOOTING_SLIDING.parent / "footing.msh").as_posix()
    text = text.replace(grow, f"factors = {{ push = {push} }}\n").replace(
        "max_parameter = 10.0", "").replace('path = "footing.msh"', f'path = "{mesh}"')
    path = tmp_path / "footing_pushed.toml"
    path.write_text(text)
    return path


def test_mechanism_inside_a_closed_stage_is_exit_code_2(tmp_path, capsys):
    # push 0 → 3 exceeds the sliding factor f (W + V) / H = 2.108 at t = 2.108 / 3
    assert main(["solve", str(footing_pushed_to(tmp_path, 3.0))]) == 2
    captured = capsys.readouterr()
    line = [ln for ln in captured.out.splitlines() if ln.startswith("Mechanism in")][0]
    lam = FRICTION * (W + V) / H
    assert line.startswith(f"Mechanism in stage 3 ('push') at t = {lam / 3:.4g} (push 0 → "
                           f"{lam:.6g}, ")
    assert line.endswith(": body 'footing' slides along +x")
    assert "λ*" not in captured.out.split("Mechanism in")[1]
    assert "load history 'mechanism' (exit code 2)" in captured.err


def test_all_stages_needs_a_model_with_stages(capsys):
    assert main(["solve", str(EXAMPLES / "block_on_block.toml"), "--all-stages"]) == 1
    err = capsys.readouterr().err
    assert "--all-stages" in err and "no load history" in err


def test_footing_prints_the_collapse_factor_and_its_mechanism(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["solve", str(FOOTING_SLIDING), "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    lam = FRICTION * (W + V) / H                       # λ* H = f (W + V) = 2.108
    assert (f"Limit load reached: λ* = {lam:.4g} (push): body 'footing' slides along +x"
            in printed)
    assert "Limit load reached: λ* = 2.108 (push)" in printed
    assert printed.count("load history: limit load reached after 3 stages, ") == 1
    push = stage_block(printed, "stage 3 ('push')")
    assert push.startswith("stage 3 ('push'): limit load reached, ")
    assert "  zones: 0 pairs stick, 41 slip, 0 are open\n" in push
    # the printed resultants, read back (ΣT = −λ* H = −316186.5 N sits on a rounding
    # boundary of the 6 digits printed, so compare numbers, not text)
    found = re.search(r"ΣN (\S+) N, ΣT (\S+) N", push)
    assert found, push
    assert float(found.group(1)) == pytest.approx(W + V, rel=2e-6)
    assert float(found.group(2)) == pytest.approx(-lam * H, rel=2e-6)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["load_factor"] == pytest.approx(lam, rel=1e-6)
    assert summary["stages"][2]["mechanism"]["description"] == \
        "body 'footing' slides along +x"
    assert "load_loop.png" not in summary["files"]     # no case is unloaded
    assert "load_path.png" not in summary["files"]     # a single-shot figure
    disp = np.loadtxt(out / "history.csv", delimiter=",", skiprows=1,
                      usecols=[5])                     # stage, t, three factors, u
    assert disp[-1] == pytest.approx(summary["stages"][2]["displacement"], rel=1e-12)


# ---- issue 27: exit codes and verdicts that tell the truth -----------------------------

def test_a_history_at_its_step_limit_exits_3_with_the_stage_and_its_last_factor(tmp_path,
                                                                                capsys):
    # --max-steps 5: the pull stops after 5 steps of its own, at the 5th node from the end
    # starting to slip, t = 4.5 f q h / F = 0.35775 (it printed max_steps and exited 0)
    p = BAR
    t = 4.5 * p["f"] * p["q"] * (p["L"] / 16) / p["F"]
    assert f"{t:.6g}" == "0.35775"
    assert main(["solve", str(bar_file(tmp_path)), "--max-steps", "5"]) == 3
    captured = capsys.readouterr()
    pull = stage_block(captured.out, "stage 2 ('pull')")
    assert pull.startswith("stage 2 ('pull'): max_steps, 5 events in 5 steps")
    assert ("  stage 2 ('pull'): stopped at its step limit at t = 0.35775 (pressure = 1, "
            "pull = 0.35775): the step limit of 5 steps per stage (max_steps) is reached; "
            "raise max_steps" in pull)
    assert "load history: max_steps after 2 stages" in captured.out
    assert "load history 'max_steps' (exit code 3)" in captured.err
    # the press took 1 step: the limit is the stage's own, not the history's
    assert stage_block(captured.out, "stage 1 ('press')").startswith(
        "stage 1 ('press'): solved, 0 events in 1 step")


def test_a_history_whose_state_is_not_finite_exits_3_with_the_reason(tmp_path, capsys,
                                                                    monkeypatch):
    # an open-ended pull whose rates hold a NaN ran to its max_parameter: "solved",
    # exit 0
    from contactlcp.contact.evolution import Evolution
    rate_of = Evolution.rate_of

    def with_nan(self, rates):
        dq = rate_of(self, rates)
        if rates.get("pull"):
            dq[3] = np.nan
        return dq
    monkeypatch.setattr(Evolution, "rate_of", with_nan)
    text = BAR_TOML.format(pull=1.0).split("[[stages]]")
    path = tmp_path / "bar_open.toml"
    path.write_text(text[0] + "[[stages]]" + text[1] + '[[stages]]\nname = "pull"\n'
                    'grow = { pull = 1.0 }\nuntil = "mechanism"\nmax_parameter = 5.0\n'
                    "[history]" + text[3].split("[history]")[1])
    assert main(["solve", str(path)]) == 3
    captured = capsys.readouterr()
    assert "load history: failed after 2 stages" in captured.out
    assert ("stage 2 ('pull'): stopped at t = 0 (pressure = 1, pull = 0): the constant term "
            "of the LCP is not finite at t = 0 (1 of its 48 entries NaN or infinite)."
            in captured.out)
    assert "fails its checks ()" not in captured.out
    assert "load history 'failed' (exit code 3)" in captured.err


FLOATING_TOML = """
[materials.m]
E = 1e9
nu = 0.2
[[bodies]]
name = "base"
material = "m"
element = "q4"
plane = "strain"
mesh = { rectangle = { x = [0.0, 1.0], y = [-1.0, 0.0], n = [4, 2] } }
[[bodies]]
name = "block"
material = "m"
element = "q4"
plane = "strain"
mesh = { rectangle = { x = [0.0, 1.0], y = [0.0, 1.0], n = [4, 2] } }
[[supports]]
body = "base"
nodes = "bottom"
dofs = "uv"
[[loads]]
case = "press"
type = "edge"
body = "block"
edges = "top"
pressure = 1e5
[[interfaces]]
name = "j"
a = { body = "block", nodes = "bottom" }
b = { body = "base", nodes = "top" }
friction = 0.3
gap = 1e-3
[[stages]]
factors = { press = 1.0 }
"""


def test_a_history_that_cannot_start_is_bad_input_with_its_reason(tmp_path, capsys):
    # a block floating 1 mm above its base: it printed "failed after 0 stages", no
    # reason, and exited 3
    path = tmp_path / "floating.toml"
    path.write_text(FLOATING_TOML)
    out = tmp_path / "out"
    assert main(["solve", str(path), "--out", str(out)]) == 1
    err = capsys.readouterr().err
    assert err.startswith(f"error: {path}: stages: the load history cannot start: the "
                          "unloaded state is not unique: a body held only by contact can "
                          "move within its open gaps")
    assert "Close the gap where it rests (g0 = 0) or support it" in err
    assert not (out / "summary.json").exists()
    # and check, which promises a model that can be solved, says the same
    assert main(["check", str(path)]) == 1
    assert "stages: the load history cannot start" in capsys.readouterr().err
    assert main(["check", str(bar_file(tmp_path))]) == 0
    assert ("  load history: 3 stages, within the load limits; its unloaded state is unique, "
            "so it can start\n" in capsys.readouterr().out)


def test_loads_and_factors_too_large_to_solve_for_are_bad_input_before_solving(tmp_path,
                                                                             capsys):
    import math
    import sys
    # the bar: 34 DOFs, its end 260 m from the origin: sqrt(1.8e308 / 34) / 1e6 / 260
    bound = f"{math.sqrt(sys.float_info.max / 34) / 1e6 / 260.0:.3g}"
    assert bound == "8.84e+144"
    # a force of 1e165 (its square overflows) solved to garbage, then an OverflowError
    # in the reactions: exit 3 and no files
    path = bar_file(tmp_path)
    path.write_text(path.read_text().replace("fx = 243750.0", "fx = 1e165"))
    out = tmp_path / "out"
    assert main(["solve", str(path), "--out", str(out)]) == 1
    err = capsys.readouterr().err
    assert err.startswith(f"error: {path}: loads[1]: nodal load on body 'bar': fx = 1e+165: "
                          f"its nodal forces reach 1e+165, more than the largest this model "
                          f"can be solved for, {bound} (")
    assert "check the load and its units" in err and "Traceback" not in err
    assert not out.exists()
    # a stage factor of 1e300 on the 243750 N pull
    assert main(["solve", str(bar_file(tmp_path, pull=1e300))]) == 1
    err = capsys.readouterr().err
    assert (f"stages[1] ('pull'): factors.pull = 1e+300 (load case 'pull', its largest force "
            f"2.44e+05 at factor 1): its nodal forces reach 2.44e+305, more than the largest "
            f"this model can be solved for, {bound}" in err)
    assert main(["check", str(bar_file(tmp_path, pull=1e300))]) == 1
    assert "stages[1] ('pull'): factors.pull = 1e+300" in capsys.readouterr().err
    # the same load in µN (and E in µPa) is the same model: solved, as in N
    path.write_text(bar_file(tmp_path).read_text()
                    .replace("fx = 243750.0", "fx = 243750.0e6")
                    .replace("qy = -3975.0", "qy = -3975.0e6").replace("E = 1.95e10", "E = 1.95e16"))
    assert main(["solve", str(path)]) == 0
    assert "  zones: 3 pairs stick, 13 slip, 0 are open\n" in stage_block(
        capsys.readouterr().out, "stage 2 ('pull')")
