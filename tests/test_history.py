"""The staged solve (contactlcp.history, contact/evolution): the exact quasi-static
evolution against closed forms and against its own invariants."""

import dataclasses

import numpy as np
import pytest

import contactlcp
from contactlcp import fem
from contactlcp.contact import Interface
from contactlcp.errors import ModelError
from contactlcp.examples import three_plates
from contactlcp.stages import Monitor, Stage
from contactlcp.verify.models import BAR, bar_on_base
from tests.history_cases import staged_footing_file



def staged_bar(n: int) -> contactlcp.ContactModel:
    cm = bar_on_base(n)
    qy, pull = cm.model.load_cases.pop("default")
    cm.model.load_cases.update(pressure=[qy], pull=[pull])
    return cm


def bar_closed_form(n: int, levels) -> list[float]:
    """u(L) of the exact discrete bar after each pull level (F* = F first, then the
    unloading levels, each from F*): N_e = max(0, F* − f q S_e) on loading and
    ΔN_e = min(0, (F − F*) + 2 f q S_e) on unloading (friction lumped at the nodes)."""
    p = BAR
    h = p["L"] / n
    w = np.full(n, h)
    w[-1] = h / 2
    S = np.cumsum(w[::-1])[::-1]
    F, fq = p["F"], p["f"] * p["q"]
    N1 = np.maximum(0.0, F - fq * S)
    out = [N1.sum() * h / p["EA"]]
    for level in levels:
        N = N1 + np.minimum(0.0, (level * F - F) + 2 * fq * S)
        out.append(N.sum() * h / p["EA"])
    return out


def end_u(result) -> float:
    dofs = result.solution.dofs
    return float(result.solution.u[dofs.node_dofs[dofs.nodes("bar")[-1], 0]])


@pytest.mark.parametrize("n", [8, 32])
def test_bar_loaded_unloaded_reversed_matches_the_exact_discrete_answer(n):
    stages = [Stage("q", {"pressure": 1}), Stage("pull", {"pull": 1}),
              Stage("half", {"pull": 0.5}), Stage("off", {"pull": 0.0}),
              Stage("reverse", {"pull": -1.0})]
    res = contactlcp.solve(staged_bar(n), stages=stages, monitor=Monitor("bar", n, "u"))
    assert res.status == "solved", res.message
    # every unloading level is measured from F* = F, so the stages after 'pull' restart
    # from the loaded state; compare the half and zero levels as unloading from F*
    ref = bar_closed_form(n, [0.5, 0.0, -1.0])
    got = [end_u(s.result) for s in res.stages[1:]]
    assert np.allclose(got, ref, rtol=1e-9, atol=0.0), (got, ref)
    # the residual is half the maximum in the continuum limit (the lumped end weight h/2
    # makes the discrete one differ by O(h))
    assert got[2] == pytest.approx(0.5 * got[0], rel=1.0 / n)
    for s in res.stages:
        assert s.result.checks_pass, s.result.checks
    # the monitored curve ends each stage at the displacement of its end state
    for s in res.stages[1:]:
        assert s.curve["displacement"][-1] == pytest.approx(end_u(s.result), rel=1e-12)


def test_unloading_resticks_every_slipping_pair_then_reverses_at_the_end():
    n = 16
    res = contactlcp.solve(staged_bar(n), stages=[
        Stage("q", {"pressure": 1}), Stage("pull", {"pull": 1}), Stage("off", {"pull": 0.0})])
    loaded, off = res.stages[1].result.table, res.stages[2]
    slipping = set(np.flatnonzero(loaded.state == "slip"))
    assert len(slipping) > n // 2
    # at the start of unloading every slipping pair sticks (in rate form it cannot slip
    # back at once), then pairs from the loaded end slip the other way
    at_start = {e.pair for e in off.events if e.parameter == 0.0 and e.kind == "stops slipping"}
    assert at_start == slipping
    reversed_ = {e.pair for e in off.events if e.kind == "starts slipping" and e.parameter > 0}
    assert reversed_ and reversed_ <= slipping
    table = off.result.table
    # reversed-slip zone (F* − 0)/(2 f q) long, from the loaded end; slip in -t there
    p = BAR
    zone = p["F"] / (2 * p["f"] * p["q"])
    x = res.stages[2].result.pairs.coords[:, 0]
    back = x[(table.state == "slip") & (table.direction < 0)]
    h = p["L"] / n
    # the zone ends within the tributary length of the next pair: the lumped friction of
    # the pairs slipping back (tributary h, h/2 at the end) is less than the zone's, and
    # one more pair's would be more
    length = p["L"] - back.min() + h / 2
    assert length <= zone <= length + h
    # the accumulated slip is what slipped, forward then back: at a pair that slipped
    # both ways it is less than the forward slip
    i = int(np.argmax(x))
    assert 0 < table.slip[i] < loaded.slip[i]


def footing(friction=0.5):
    cm = staged_footing_file().contact_model
    cm.interfaces[0] = dataclasses.replace(cm.interfaces[0], friction=friction)
    return cm


W, V, H = 1.32 * 2500 * 9.81, 600_000.0, 150_000.0


def test_footing_collapse_factor_is_friction_times_vertical_load_over_push():
    res = contactlcp.solve(footing(0.5), stages=[
        Stage("weight", {"self-weight": 1}), Stage("column", {"column": 1}),
        Stage("push", grow={"push": 1}, until="mechanism")])
    assert res.status == "mechanism", res.message
    assert res.load_factor == pytest.approx(0.5 * (W + V) / H, rel=1e-6)
    end = res.stages[-1]
    assert end.result.checks_pass
    assert end.result.table.counts()["slip"] == end.result.pairs.m
    assert "footing" in end.mechanism.moving and "+x" in end.mechanism.description


def test_a_mechanism_inside_a_closed_stage_ends_the_history_there():
    res = contactlcp.solve(footing(0.5), stages=[
        Stage("weight", {"self-weight": 1, "column": 1}), Stage("push", {"push": 3.0}),
        Stage("back", {"push": 0.0})])
    assert res.status == "mechanism"
    assert len(res.stages) == 2
    lam = 0.5 * (W + V) / H
    assert res.stages[1].limit == pytest.approx(lam / 3.0, rel=1e-6)
    assert res.stages[1].factors_end["push"] == pytest.approx(lam, rel=1e-6)


def test_open_ended_stage_without_mechanism_says_so():
    res = contactlcp.solve(footing(0.5), stages=[
        Stage("weight", {"self-weight": 1}),
        Stage("press", grow={"column": 1}, until="mechanism", max_parameter=5.0)])
    end = res.stages[-1]
    assert end.status == "no_limit", end.message
    assert end.factors_end["column"] == pytest.approx(5.0)
    assert end.result.checks_pass


def test_monotone_single_stage_equals_the_holonomic_solution_where_nothing_resticks():
    cm = three_plates()
    prep = contactlcp.prepare(cm)
    hol = contactlcp.solve(prep, algorithm="load")
    ex = contactlcp.solve(prep, stages=[Stage("all", {c: 1.0 for c in cm.model.load_cases})])
    a, b = hol.table, ex.final.table
    scale = np.abs(a.x_n).max()
    assert np.abs(a.x_n - b.x_n).max() <= 1e-9 * scale
    assert np.abs(a.x_t - b.x_t).max() <= 1e-9 * scale
    assert (a.state == b.state).all()
    # but the slip differs: tangential motion while open is not slip. Where a pair closed
    # during the history its exact slip is the holonomic one less its motion while open
    closing = [e for e in ex.events if e.kind == "closes"]
    assert closing
    diff = a.slip - b.slip
    assert np.abs(diff).max() > 1e-3 * np.abs(a.slip).max()
    e = max(closing, key=lambda e: abs(diff[e.pair]))
    # the state at the closing load factor, from a history stopped there
    at = contactlcp.solve(prep, stages=[Stage("to close", {c: e.parameter for c in
                                                           cm.model.load_cases})])
    open_motion = at.final.table.slip[e.pair] + 0.0
    delta = at.final.solution
    dofs = delta.dofs
    pairs = prep.pairs
    ua = delta.u[dofs.node_dofs[pairs.node_a[e.pair], :2]]
    ub = delta.u[dofs.node_dofs[pairs.node_b[e.pair], :2]] if pairs.node_b[e.pair] >= 0 else 0.0
    motion = float(np.dot(ua - ub, pairs.tangent[e.pair]))
    assert open_motion == pytest.approx(0.0, abs=1e-12 * abs(motion) + 1e-300)
    assert diff[e.pair] == pytest.approx(motion, rel=1e-6)


def test_stage_errors_name_the_stage_and_field():
    cm = footing()
    with pytest.raises(ModelError, match=r"stages\[1\].*no load case 'wind'"):
        contactlcp.solve(cm, stages=[Stage("a", {"push": 1}), Stage("b", {"wind": 1})])
    with pytest.raises(ModelError, match="must be the last stage"):
        contactlcp.solve(cm, stages=[Stage("a", grow={"push": 1}, until="mechanism"),
                                     Stage("b", {"push": 0})])
    with pytest.raises(ModelError, match="until"):
        contactlcp.solve(cm, stages=[Stage("a", grow={"push": 1})])
    with pytest.raises(ModelError, match="monitor"):
        contactlcp.solve(cm, stages=[Stage("a", {"push": 1})], monitor=Monitor("footing", 0, "w"))


def test_a_floating_body_that_touches_nowhere_cannot_start_and_is_told_why():
    model = fem.Model()
    mat = fem.Material(1e9, 0.2)
    model.add(fem.continuum("base", fem.rectangle(0, 1, -1, 0, 4, 2), mat))
    model.add(fem.continuum("block", fem.rectangle(0, 1, 0, 1, 4, 2), mat))
    model.fix("base", "bottom", "uv")
    model.add_load(fem.EdgeLoad("block", "top", pressure=1e5), "press")
    cm = contactlcp.ContactModel(model, [Interface("j", "block", "bottom", "base", "top",
                                                   friction=0.3, gap=1e-3)])
    # the cause is the input (a body free within its gaps): bad input, not a status
    with pytest.raises(ModelError, match=r"^stages: the load history cannot start: the "
                                         r"unloaded state is not unique: .*Close the gap"):
        contactlcp.solve(cm, stages=[Stage("p", {"press": 1})])


def test_prescribed_displacement_as_a_case_is_scaled_by_its_factor():
    model = fem.Model()
    mat = fem.Material(1e9, 0.2)
    model.add(fem.continuum("base", fem.rectangle(0, 1, -1, 0, 4, 2), mat))
    model.add(fem.continuum("block", fem.rectangle(0, 1, 0, 1, 4, 2), mat))
    model.fix("base", "bottom", "uv")
    model.fix("block", "top", "v", -1e-4, case="press")
    model.fix("block", "top", "u", 0.0)
    cm = contactlcp.ContactModel(model, [Interface("j", "block", "bottom", "base", "top",
                                                   friction=0.3)])
    res = contactlcp.solve(cm, stages=[Stage("half", {"press": 0.5}), Stage("full", {"press": 1.0})])
    assert res.status == "solved", res.message
    half, full = (s.result.table.x_n.sum() for s in res.stages)
    assert half > 0 and full == pytest.approx(2 * half, rel=1e-9)


def test_interface_resultants_along_the_history_balance_the_loads():
    res = contactlcp.solve(footing(0.5), stages=[
        Stage("weight", {"self-weight": 1}), Stage("column", {"column": 1}),
        Stage("push", {"push": 1.0})])
    assert res.status == "solved", res.message
    for s in res.stages:
        n, t = s.curve["normal"]["base"], s.curve["tangential"]["base"]
        f = s.curve["factors"]
        # the footing is held only by the base: ΣN = W + V λ_column, ΣT = −H λ_push
        assert np.allclose(n, W * f["self-weight"] + V * f["column"], rtol=1e-9)
        assert np.allclose(t, -H * f["push"], rtol=1e-9, atol=1e-9 * V)
        assert s.result.table.x_n.sum() == pytest.approx(n[-1], rel=1e-9)


def test_block_that_lifts_at_its_heel_then_slides_collapses_at_the_friction_limit():
    """The README's staged example: the push lifts the heel (pairs open while the others
    slip), and the block slides when H = f (W + V), the open pairs carrying nothing."""
    model = fem.Model()
    mat = fem.Material(E=30e9, nu=0.2, density=2500.0)
    model.add(fem.continuum("lower", fem.rectangle(-0.5, 2.5, -1.0, 0.0, 12, 4), mat,
                            plane="strain"))
    model.add(fem.continuum("upper", fem.rectangle(0.0, 2.0, 0.0, 1.0, 8, 4), mat,
                            plane="strain"))
    model.fix("lower", "bottom", "uv")
    top = fem.selection.nodes_in_box(model.body("lower"), xmin=0.0, xmax=2.0, ymin=-1e-9)
    joint = Interface("joint", "upper", "bottom", "lower", top, friction=0.5)
    model.add_load(fem.Gravity(bodies=["upper"]), "self-weight")
    model.add_load(fem.EdgeLoad("upper", "top", pressure=5e5), "column")
    model.add_load(fem.EdgeLoad("upper", "top", shear=-2.2e5), "push")
    res = contactlcp.solve(model, [joint], stages=[
        Stage("weight", {"self-weight": 1.0}), Stage("column", {"column": 1.0}),
        Stage("push", grow={"push": 1.0}, until="mechanism")],
        monitor=Monitor("upper", None, "u"))
    assert res.status == "mechanism", res.message
    w, v, h = 2.0 * 2500 * 9.81, 5e5 * 2.0, 2.2e5 * 2.0
    assert res.load_factor == pytest.approx(0.5 * (w + v) / h, rel=1e-9)
    assert any(e.kind == "opens" for e in res.stages[-1].events)
    assert res.stages[-1].mechanism.moving == ["upper"]
    assert res.stages[-1].result.checks_pass
    # the monitored mean u grows with the push: a monotone load-displacement curve
    u = res.stages[-1].curve["displacement"]
    assert np.all(np.diff(u) >= -1e-12 * np.abs(u).max())


def test_a_case_no_stage_names_is_a_warning():
    res = contactlcp.solve(footing(0.5), stages=[Stage("weight", {"self-weight": 1})])
    assert res.status == "solved"
    text = " ".join(res.warnings)
    assert "'column'" in text and "'push'" in text and "never applied" in text
    assert res.final.table.x_n.sum() == pytest.approx(W, rel=1e-9)


def test_rate_problem_with_a_solution_where_lemke_stops_on_a_ray():
    """A closing pair under rough friction (tools/history_campaign.py, seed 3, case 303):
    the 2 × 2 rate problem has the solution z ≈ (1.777, 1.777) (both complements enter),
    but Lemke's method ends on a ray; the history then called the cantilever a
    mechanism at 0.14 % of its load."""
    from contactlcp.contact.evolution import solve_rate_lcp
    from contactlcp.lcp import lemke
    T = np.array([[-575121.067, 575298.806], [-437188.65, 437246.18]])
    r = np.array([-280.711, -75.559])
    assert lemke(T, r).status == "ray"
    res = solve_rate_lcp(T, r)
    assert res.success
    w = T @ res.z + r
    assert res.z.min() >= 0 and w.min() >= -1e-9 * np.abs(r).max()
    assert abs(res.z @ w) <= 1e-9 * np.abs(r).max() * np.abs(res.z).max()
    assert res.z == pytest.approx([1.7766, 1.7766], abs=1e-3)


def _campaign():
    import importlib.util
    from pathlib import Path
    path = Path(__file__).resolve().parents[1] / "tools" / "history_campaign.py"
    spec = importlib.util.spec_from_file_location("history_campaign", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.parametrize("seed, case", [(3, 303), (2, 209), (2, 173), (4, 330), (4, 164)])
def test_campaign_cases_that_failed_once(seed, case):
    """Random histories that once ended wrongly: 303 a false mechanism (above), 209 a
    Tresca pair on its limit read as slipping by 1e-22 m (complementarity 2e-2), 173 a
    soft block tipping over its corner under rough friction (its collapse state), 330 a
    block slipping on all pairs but one when the load turned (the slipping pairs must be
    decided with the others), 164 rough pairs that snap open (the state jumps)."""
    cm, stages, label = _campaign().random_case(np.random.default_rng([seed, case]))
    res = contactlcp.solve(cm, stages=stages)
    assert res.status in ("solved", "mechanism"), (label, res.message)
    for s in res.stages[:-1]:
        assert s.result.checks_pass, (label, s.message)
    if res.status == "solved":
        assert res.stages[-1].result.checks_pass, (label, res.message)


def test_a_state_without_rates_jumps_to_the_solution_beyond_and_says_so():
    cm, stages, _ = _campaign().random_case(np.random.default_rng([4, 164]))
    res = contactlcp.solve(cm, stages=stages)
    assert res.status == "mechanism", res.message
    jumps = [e for e in res.events if e.kind == "jumps"]
    assert jumps and all("jumps from stick to open" in e.text for e in jumps)
    assert any("the state jumps at t" in w for w in res.warnings)
    assert res.final.checks_pass


# ---- issue 27: exit codes and verdicts that tell the truth -----------------------------

def _bar_cycles(n: int, cycles: int) -> list[Stage]:
    return [Stage("q", {"pressure": 1})] + [
        Stage(f"cycle {i}", {"pull": 1.0 if i % 2 == 0 else 0.0}) for i in range(cycles)]


def test_the_step_limit_applies_to_each_stage_not_to_the_whole_history():
    # ten pulls and releases of the bar (n = 8): 7 steps for the first pull, then 4 per
    # stage, 44 in all. With the limit counted over the history, 12 steps stopped it in
    # stage 4 (and the default limit stopped 1000 cycles of the 16-element bar in stage
    # 321 of 1001)
    n = 8
    res = contactlcp.solve(staged_bar(n), stages=_bar_cycles(n, 10),
                           monitor=Monitor("bar", n, "u"), max_steps=12)
    assert res.status == "solved", res.message
    steps = [s.steps for s in res.stages]
    assert len(steps) == 11 and steps == [1, 7] + [4] * 9
    assert max(steps) <= 12 < sum(steps) == 44
    # every pull gives back the loaded state, every release the residual (closed form)
    loaded, residual = bar_closed_form(n, [0.0])
    got = [end_u(s.result) for s in res.stages[1:]]
    assert np.allclose(got[0::2], loaded, rtol=1e-9, atol=0.0), (got, loaded)
    assert np.allclose(got[1::2], residual, rtol=1e-9, atol=0.0), (got, residual)


def _scaled_bar_history(factor: float):
    stages = [Stage("press", {"pressure": factor}), Stage("pull", {"pull": factor}),
              Stage("release", {"pull": 0.0})]
    return contactlcp.solve(staged_bar(16), stages=stages, monitor=Monitor("bar", 16, "u"))


def test_factors_of_1e16_follow_the_same_path_as_factors_of_1():
    # the evolution's zero follows the size of the loads at their factors: with the zero
    # of the loads at factor 1, the round-off of 1e21 N (3e4) was 1e5 times the zero and
    # the pull stalled at t = 0.59625 until its step limit, 2400 steps
    one, big = _scaled_bar_history(1.0), _scaled_bar_history(1e16)
    assert big.status == one.status == "solved", big.message
    path = [(s.steps, len(s.events)) for s in one.stages]
    assert path == [(1, 0), (14, 13), (7, 19)]
    assert [(s.steps, len(s.events)) for s in big.stages] == path
    for a, b in zip(one.stages[1:], big.stages[1:]):
        assert end_u(b.result) == pytest.approx(1e16 * end_u(a.result), rel=1e-9)
        assert b.result.checks_pass


def test_a_stage_whose_load_factor_stops_growing_fails_and_says_where(monkeypatch):
    # without the zero following the factors (the state before the fix) the pull of
    # factors 1e16 reaches t = 0.59625 (the 8th node from the end starts to slip:
    # 7.5 f q h / F) and then its next step, 1.3e-17, is below the resolution of t: the
    # stall is found after 20 events instead of running 2400 to the step limit
    from contactlcp.contact.evolution import Evolution
    monkeypatch.setattr(Evolution, "_rescale", lambda self, factors: None)
    res = _scaled_bar_history(1e16)
    assert res.status == "failed" and not res.success
    pull = res.stages[1]
    assert len(res.stages) == 2 and pull.status == "failed"
    p = BAR
    t = 7.5 * p["f"] * p["q"] * (p["L"] / 16) / p["F"]
    assert f"{t:.6g}" == "0.59625"
    assert pull.message.startswith(
        "stage 2 ('pull'): the load factor stopped growing at t = 0.59625 after 20 events "
        "with no change of state")
    assert "pull = 5.9625e+15" in pull.message
    assert pull.steps == 30 and len(pull.events) == 7
    assert pull.factors_end["pull"] == pytest.approx(t * 1e16, rel=1e-12)


def _nan_in_the_pull_rate(monkeypatch):
    from contactlcp.contact.evolution import Evolution
    rate_of = Evolution.rate_of

    def with_nan(self, rates):
        dq = rate_of(self, rates)
        if rates.get("pull"):
            dq[3] = np.nan
        return dq
    monkeypatch.setattr(Evolution, "rate_of", with_nan)


def test_a_history_whose_state_is_not_finite_fails_with_the_reason(monkeypatch):
    # a NaN in the rate of the pull (an overflowed product, say): the open-ended stage
    # ran on to its max_parameter and the history was "solved", its curve garbage
    _nan_in_the_pull_rate(monkeypatch)
    res = contactlcp.solve(staged_bar(16), stages=[
        Stage("press", {"pressure": 1}),
        Stage("pull", grow={"pull": 1}, until="mechanism", max_parameter=5.0)])
    assert res.status == "failed" and not res.success
    end = res.stages[1]
    assert end.status == "failed" and end.result.status == "failed"
    # 16 pairs with friction: 48 LCP rows
    assert end.message == ("stage 2 ('pull'): stopped at t = 0 (pressure = 1, pull = 0): the "
                           "constant term of the LCP is not finite at t = 0 (1 of its 48 "
                           "entries NaN or infinite).")


def test_a_stage_state_with_a_nan_fails_naming_the_number(monkeypatch):
    # a NaN in the recovered displacements passed every check (they were computed before
    # it) and was written as the stage's solution
    import contactlcp.history as history
    recover = history.recover

    def with_nan(basic, *args, **kw):
        table, u, reactions, checks = recover(basic, *args, **kw)
        dofs = basic.system.dofs
        u = u.copy()
        u[dofs.node_dofs[dofs.nodes("bar")[-1], 0]] = np.nan
        return table, u, reactions, checks
    monkeypatch.setattr(history, "recover", with_nan)
    res = _scaled_bar_history(1.0)
    assert res.status == "failed" and len(res.stages) == 1
    press = res.stages[0]
    assert press.status == "failed" and press.result.status == "failed"
    assert ("But the state is not finite: the displacement at 1 DOF (first: u of node 16 "
            "of body 'bar') NaN or infinite" in press.message)


def test_stage_factors_the_solve_cannot_hold_are_bad_input_naming_the_field():
    import math
    import sys
    # the bar: 17 nodes, 34 DOFs, its end 260 m from the origin; the largest force the
    # solve holds is sqrt(1.8e308 / 34) / 1e6 (its squared sums), over the lever 260
    bound = math.sqrt(sys.float_info.max / 34) / 1e6 / 260.0
    assert f"{bound:.3g}" == "8.84e+144"
    cm = staged_bar(16)
    with pytest.raises(ModelError, match=(
            r"^stages\[1\] \('pull'\): factors\.pull = 1e\+300 \(load case 'pull', its "
            r"largest force 2\.44e\+05 at factor 1\): its nodal forces reach 2\.44e\+305, "
            r"more than the largest this model can be solved for, 8\.84e\+144 .*give a "
            r"smaller factor")):
        contactlcp.solve(cm, stages=[Stage("press", {"pressure": 1}),
                                     Stage("pull", {"pull": 1e300})])
    with pytest.raises(ModelError, match=(
            r"^stages\[1\] \('pull'\): max_parameter = 1e\+300 with grow\.pull = 1 .*"
            r"reach 2\.44e\+305, .* give a smaller max_parameter")):
        contactlcp.solve(cm, stages=[
            Stage("press", {"pressure": 1}),
            Stage("pull", grow={"pull": 1}, until="mechanism", max_parameter=1e300)])
    # 1e16, well inside: solved (above)
