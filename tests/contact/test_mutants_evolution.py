"""Rules of the event-by-event evolution (contact/evolution.py) that a mutation left
unchecked (issue 27): when a pair is marked open, which rates are zero, and which pairs
stick after the rate problem. Units N, m, Pa."""

import numpy as np
import pytest

import contactlcp
from contactlcp import fem
from contactlcp.contact import Interface
from contactlcp.contact.evolution import ZERO, Evolution
from contactlcp.stages import Stage
from tests.test_history import staged_bar


def heel_block():
    """The README's staged example (test_history.py): a concrete block 2 m × 1 m on a
    base, f = 0.5, its weight, a column load of 5e5 Pa and a push of 2.2e5 Pa × λ on its
    top; 9 pairs 0.25 m apart."""
    model = fem.Model()
    mat = fem.Material(E=30e9, nu=0.2, density=2500.0)
    model.add(fem.continuum("lower", fem.rectangle(-0.5, 2.5, -1.0, 0.0, 12, 4), mat,
                            plane="strain"))
    model.add(fem.continuum("upper", fem.rectangle(0.0, 2.0, 0.0, 1.0, 8, 4), mat,
                            plane="strain"))
    model.fix("lower", "bottom", "uv")
    top = fem.selection.nodes_in_box(model.body("lower"), xmin=0.0, xmax=2.0, ymin=-1e-9)
    model.add_load(fem.Gravity(bodies=["upper"]), "self-weight")
    model.add_load(fem.EdgeLoad("upper", "top", pressure=5e5), "column")
    model.add_load(fem.EdgeLoad("upper", "top", shear=-2.2e5), "push")
    return contactlcp.ContactModel(model, [Interface("joint", "upper", "bottom", "lower", top,
                                                     friction=0.5)])


LOADED = [Stage("weight", {"self-weight": 1.0}), Stage("column", {"column": 1.0})]


def test_the_heel_opens_at_the_event_where_its_gap_starts_to_open():
    """Kills the mutant "the opening rate ignored" (evolution.py, ``decide``: ``self.open
    = has & ((beta > tz) | (rho > ZERO …)))`` without the rate).

    Pushed until it slides, the block lifts at its heel: pair 0 (x = 0) opens at λ =
    0.85406, before pair 3 starts slipping at 0.86265, and pair 1 opens at 1.18856, just
    before the collapse at λ* = f (W + V) / H = 1.19210. The opening event is where the
    pair's normal force reaches zero and its gap starts to grow (value 0, rate > 0). With
    the mutant each pair is marked open only at the next event, once its gap has a value:
    pair 0 "opens" at 0.86265 and pair 1's opening (the last event before the collapse)
    is not reported at all (9 changes instead of 10). The event parameter is checked
    independently: the history stopped at λ = 0.8540 leaves pair 0 pressed (slipping), at 0.8541
    open."""
    res = contactlcp.solve(heel_block(), stages=LOADED + [
        Stage("push", grow={"push": 1.0}, until="mechanism")])
    assert res.status == "mechanism", res.message
    w, v, h = 2.0 * 2500 * 9.81, 5e5 * 2.0, 2.2e5 * 2.0
    assert res.load_factor == pytest.approx(0.5 * (w + v) / h, rel=1e-9)
    push = res.stages[-1]
    opens = [(e.pair, e.parameter) for e in push.events if e.kind == "opens"]
    assert [p for p, _ in opens] == [0, 1]
    assert opens[0][1] == pytest.approx(0.85406, abs=1e-5)
    assert opens[1][1] == pytest.approx(1.18856, abs=1e-5)
    assert len(push.events) == 10
    slips = [e.parameter for e in push.events if e.kind == "starts slipping" and e.pair == 3]
    assert opens[0][1] < slips[0] == pytest.approx(0.86265, abs=1e-5)
    for lam, state in ((0.8540, "slip"), (0.8541, "open")):
        at = contactlcp.solve(heel_block(), stages=LOADED + [Stage("push", {"push": lam})])
        assert at.final.table.state[0] == state, (lam, at.final.table.state)


def floating_block_pressed():
    """A floating block 2 m × 1 m (3 cells along the interface, E = 1.3e9 Pa) pressed by
    848 kPa on a stiffer base (E = 30e9 Pa), f = 0.1: the case of
    tools/history_campaign.py seed 2, case 52 (its first stage), values as drawn there."""
    nx, E, ratio, p = 3, 30e9, 0.04391659863330175, 848077.3248839232
    model = fem.Model()
    h = 2.0 / nx
    model.add(fem.continuum("base", fem.rectangle(-2 * h, 2.0 + 2 * h, -1.0, 0.0, nx + 4, 3),
                            fem.Material(E, 0.2), plane="strain"))
    model.add(fem.continuum("block", fem.rectangle(0.0, 2.0, 0.0, 1.0, nx, 3),
                            fem.Material(E * ratio, 0.25), plane="strain"))
    model.fix("base", "bottom", "uv")
    top = fem.selection.nodes_in_box(model.body("base"), xmin=-1e-9, xmax=2.0 + 1e-9,
                                     ymin=-1e-9)
    model.add_load(fem.EdgeLoad("block", "top", pressure=p), "press")
    return contactlcp.ContactModel(model, [Interface("joint", "block", "bottom", "base", top,
                                                     friction=0.1)])


def test_a_monotone_press_from_zero_resticks_no_pair():
    """Kills the mutant "rates not zeroed at round-off" (evolution.py, ``_rate_lcp``:
    ``r[|r| <= tol] = 0``).

    One proportional stage from zero: the pairs that start slipping at t = 0 slip on to
    the end (nothing unloads), so the slip since each pair's reference is its whole slip:
    pairs 0, 1 and 3 slip by −1.1108e-4, −1.0891e-6 and 1.0999e-4 m, on their limit
    (|x_t| = 0.1 x_n). Pair 2 sits on its limit with no slip, its rate zero in exact
    arithmetic (the floating block's rigid shift is free between the slip bounds) and
    −1e-20 or so in floating point. With the mutant that round-off is a falling rate: at
    the end of the stage pairs 0, 1 and 3 are re-stuck, their slip since the reference is
    1e-20 m and they are reported as sticking, without an event saying so (measured on
    this case; a rule of round-off needs the case that has it)."""
    res = contactlcp.solve(floating_block_pressed(), stages=[Stage("press", {"press": 1.0})])
    assert res.status == "solved", res.message
    press = res.stages[0]
    assert press.steps == 1
    assert [(e.pair, e.kind) for e in press.events] == [
        (0, "starts slipping"), (1, "starts slipping"), (3, "starts slipping")]
    t = press.result.table
    slipping = [0, 1, 3]
    assert t.slip[slipping] == pytest.approx([-1.110789e-4, -1.089112e-6, 1.099898e-4],
                                             rel=1e-5)
    assert t.since_reference[slipping] == pytest.approx(t.slip[slipping], rel=1e-9)
    assert list(t.state[slipping]) == ["slip"] * 3
    assert np.abs(t.x_t / t.x_n) == pytest.approx(np.full(4, 0.1), rel=1e-9)
    assert press.result.checks_pass


def test_a_slip_without_value_or_rate_sticks_after_every_event(monkeypatch):
    """Kills the mutant "idle slips not re-stuck" (evolution.py, ``_rate_lcp``: the
    exchange ``for j in idle``).

    The bar of method.md §8, example 1 (n = 8) pressed, pulled, released and pulled the
    other way. After every event, a pair whose slip variable is basic with value 0 and
    rate 0 (it neither slips nor unloads) must stick (its friction reserve basic): there
    is none, at any of the 20 events. With the mutant such pairs stay basic on their
    limit: 5 right after the release starts (of the 6 pairs that stop slipping there),
    then 4, 3, 2, 2, 2, 1 at the next events. The states and the events are the same
    (1, 7, 4, 4 per stage, pinned below), but each later event decides those pairs again
    (the bar at n = 512 takes 5 times as long: 31 s against 6 s)."""
    idle_after_event = []
    decide = Evolution.decide

    def counted(self, *args, **kwargs):
        out = decide(self, *args, **kwargs)
        var = self.basis.basis
        tol = ZERO * self.scale[var]
        slip = var >= self.n + self.m
        idle = slip & (np.abs(self._beta) <= tol) & (np.abs(self._rho) <= tol)
        idle_after_event.append(int(idle.sum()))
        return out

    monkeypatch.setattr(Evolution, "decide", counted)
    res = contactlcp.solve(staged_bar(8), stages=[
        Stage("press", {"pressure": 1}), Stage("pull", {"pull": 1}),
        Stage("release", {"pull": 0.0}), Stage("reverse", {"pull": -1.0})])
    assert res.status == "solved", res.message
    assert [s.steps for s in res.stages] == [1, 7, 4, 4]
    assert len(idle_after_event) == 20
    assert max(idle_after_event) == 0, idle_after_event
