"""A staged solve: the load history of a contact model followed exactly.

:func:`solve_history` splits the loads into their cases (one ``R_F`` per case, from the
one factorization of the basic system: a load history changes factors, never
stiffness), follows every stage with :class:`~contactlcp.contact.evolution.Evolution`
and recovers the state at the end of each stage as a full
:class:`~contactlcp.analysis.ContactResult` (pair table, displacements, reactions and
every check), so that everything printed about a stage is checked like a single-shot
result.
"""

from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from contactlcp import fem
from contactlcp.analysis import (CHECK_LIMITS, ContactResult, Internals, PreparedModel,
                                 failing_checks)
from contactlcp.contact.evolution import JUMP, Change, Evolution, _Singular
from contactlcp.contact.formulation import limit_term, load_term
from contactlcp.contact.mechanism import mechanism, pairs_words
from contactlcp.contact.recovery import recover
from contactlcp.contact.sanity import not_finite, result_warnings, said_before
from contactlcp.errors import ModelError
from contactlcp.fem.checks import load_limits
from contactlcp.lcp import LCPResult, Status, lemke
from contactlcp.memory import PeakMemory
from contactlcp.readonly import read_only
from contactlcp.stages import (HistoryEvent, HistoryResult, Monitor, StageResult, as_stages)

__all__ = ["solve_history", "check_history", "LoadParts"]


class LoadParts:
    """The loads of a prepared model split by case: for every case at factor 1 its load
    vector, prescribed values and ``R_F``; and the part that belongs to no case (the
    prescribed displacements of supports without a case)."""

    def __init__(self, prep: PreparedModel):
        model, system, basic = prep.model, prep.system, prep.basic
        dofs = system.dofs
        self.cases = list(model.load_cases)
        fixed, self.values_zero = fem.constraints(model, dofs, {})
        if not np.array_equal(fixed, system.fixed):
            raise ModelError("the supported DOFs differ between load cases")
        n = dofs.n_dofs
        self.basic_zero = basic.with_loads(np.zeros(n), self.values_zero)
        self.f, self.values, self.basic = {}, {}, {}
        for c in self.cases:
            f = fem.load_vector(model, dofs, {c: 1.0})
            v = fem.constraints(model, dofs, {c: 1.0})[1] - self.values_zero
            self.f[c], self.values[c] = f, v
            self.basic[c] = basic.with_loads(f, v)
        self.prep = prep
        #: the read-only views the stages' results hold (:func:`~contactlcp.readonly.
        #: read_only`), one per shared object across the history
        self.views: dict = {}

    def q_zero(self) -> np.ndarray:
        return self.prep.lcp.q_fixed + load_term(self.basic_zero.R_F, self.prep.pairs)

    def force_scale(self) -> float:
        """The largest force the loads give a link (every case at factor 1, the
        prescribed displacements of no case, the Tresca limits); the gaps' forces
        ``R g0`` are left out (they cancel in every state)."""
        q = [load_term(self.basic_zero.R_F, self.prep.pairs)] + list(self.q_cases().values())
        limits = limit_term(self.prep.pairs)
        big = max([float(np.abs(v).max(initial=0.0)) for v in q] +
                  [float(np.abs(limits).max(initial=0.0))])
        return big if big > 0 else 1.0

    def q_cases(self) -> dict[str, np.ndarray]:
        return {c: load_term(b.R_F, self.prep.pairs) for c, b in self.basic.items()}

    def loaded(self, factors: dict[str, float]):
        """The basic system under the loads of ``factors``."""
        n = self.prep.system.dofs.n_dofs
        f, v = np.zeros(n), self.values_zero.copy()
        for c, k in factors.items():
            if k:
                f += k * self.f[c]
                v += k * self.values[c]
        return self.prep.basic.with_loads(f, v)

    def rate(self, rates: dict[str, float]) -> np.ndarray:
        """The load vector growing at ``rates`` (factor per unit of a stage's parameter)."""
        out = np.zeros(self.prep.system.dofs.n_dofs)
        for c, r in rates.items():
            if r:
                out += r * self.f[c]
        return out

    def displacement(self, d: np.ndarray, factors: dict[str, float]) -> np.ndarray:
        """Nodal displacements for dislocations ``d`` under ``factors`` (one solve)."""
        u = self.prep.basic.response(d, load=False)[0] + self._loads_u()[0]
        for c, k in factors.items():
            if k:
                u = u + k * self._loads_u()[1][c]
        return u

    def _loads_u(self):
        """The displacements of the loads at ``d = 0``: of the part in no case, and of
        each case at factor 1 (cached)."""
        if not hasattr(self, "_u_case"):
            zero = np.zeros(self.prep.basic.n_links)
            self._u_zero = self.basic_zero.response(zero)[0]
            self._u_case = {c: b.response(zero)[0] - self._u_zero
                            for c, b in self.basic.items()}
        return self._u_zero, self._u_case

    def functional(self, c: np.ndarray):
        """``value(d, factors)`` of the displacement functional ``c · u``: one adjoint
        solve here, then a dot product per state."""
        g = self.prep.basic.displacement_functional(c)
        u0, uc = self._loads_u()
        c0 = float(c @ u0)
        cc = {k: float(c @ v) for k, v in uc.items()}

        def value(d, factors):
            return float(g @ d) + c0 + sum(k * cc[n] for n, k in factors.items() if k)
        return value


def _monitor_vector(monitor: Monitor, dofs) -> np.ndarray:
    """``c`` with ``c · u`` the monitored displacement."""
    comp = "uv".index(monitor.component)
    nodes = dofs.nodes(monitor.body) if monitor.node is None else \
        dofs.nodes(monitor.body, [monitor.node])
    c = np.zeros(dofs.n_dofs)
    np.add.at(c, dofs.node_dofs[nodes, comp], 1.0 / nodes.size)
    return c


def _check_monitor(monitor: Monitor | None, model) -> None:
    if monitor is None:
        return
    if not isinstance(monitor, Monitor):
        raise ModelError(f"monitor: expected a contactlcp.stages.Monitor, got {monitor!r:.60}")
    body = model.body(monitor.body)
    if monitor.component not in ("u", "v"):
        raise ModelError(f"monitor: component = {monitor.component!r}: expected 'u' or 'v'")
    if monitor.node is not None:
        body.node_ids([monitor.node])


def _default_monitor(model, stages) -> Monitor:
    """The mean of the first body without a support in the direction the history's
    last stage loads most (else the first body)."""
    names = [b.name for b in model.bodies]
    supported = {s.body for s in model.supports}
    body = next((b for b in names if b not in supported), names[0])
    return Monitor(body, None, "u")


def _state(evo: Evolution, parts: LoadParts, factors, status_text: str, steps: int,
           timings: dict, ray_z: np.ndarray | None = None,
           memory: dict | None = None) -> ContactResult:
    """The state of ``evo`` recovered as a :class:`ContactResult`. At a mechanism
    (``ray_z`` its free motion) a closed pair that the motion slides is slipping, even
    the last one to reach its limit, whose slip so far is zero."""
    prep = parts.prep
    lcp, pairs = prep.lcp, prep.pairs
    m, mt, n = evo.m, evo.mt, evo.n
    beta = evo._beta
    z = evo.z_of(beta)
    # values within the evolution's zero are zeros (a slip variable basic at 1e-22 m is
    # a pair on its limit that has not slipped yet, not a slipping one)
    z[np.abs(z) <= evo._tol_z()] = 0.0
    q_now = evo.q_of(factors)
    free = np.zeros(n, bool)
    k_open = np.flatnonzero(evo.open[evo.tan] & evo.free_when_open)
    free[m + k_open] = free[m + mt + k_open] = True
    ds = z[m:m + mt] - z[m + mt:]
    d = np.concatenate([z[:m] - pairs.g0, evo.s_ref + ds])
    ref = np.zeros(m)
    ref[evo.tan] = evo.s_ref
    ref[evo.tan[k_open]] = d[m + k_open]
    total = np.zeros(m)
    moved = ds.copy()
    moved[k_open] = 0.0
    total[evo.tan] = evo.slipped + moved
    w = lcp.M @ z + q_now
    zz = np.where(free, 0.0, z)
    residual = float(np.abs(np.minimum(zz, np.where(free, 0.0, w))).max(initial=0.0))
    basic = parts.loaded(factors)
    lcp_now = replace(lcp, q_load=q_now - lcp.q_fixed)
    # the result holds read-only views: editing it cannot change the prepared model
    lcp_now, basic, pairs = read_only((lcp_now, basic, pairs), parts.views)
    lres = LCPResult(z=zz, w=w, status=Status.SOLVED, message=status_text, steps=steps,
                     residual=residual, algorithm="history")
    out = ContactResult(status="solved", message=status_text, algorithm="history",
                        steps=steps, pairs=pairs,
                        internals=Internals(lcp_now, lres, basic),
                        timings=dict(timings), memory=dict(memory or {}),
                        notes=list(prep.notes),
                        warnings=list(prep.warnings))
    table, u, reactions, checks = recover(basic, lcp_now, zz, residual, d=d,
                                          slip_reference=ref, slip_total=total)
    if ray_z is not None and mt:
        slide = np.zeros(m)
        slide[evo.tan] = ray_z[m:m + mt] - ray_z[m + mt:]
        big = np.abs(ray_z).max(initial=0.0)
        moving = (np.abs(slide) > 1e-9 * big) & np.isin(table.state, ("stick",))
        table.state[moving] = "slip"
        table.direction[moving] = np.sign(slide[moving]).astype(int)
    out.table, out.checks = table, checks
    out.solution = fem.Solution(u, reactions, basic.system)
    if not out.checks_pass:
        bad = [f"{k} = {checks.get(k, float('nan')):.2e} > {CHECK_LIMITS[k]:.0e}"
               for k in failing_checks(checks, pairs)]
        out.status = "failed"
        out.message = (f"{status_text} But the state fails its checks ({', '.join(bad)}): "
                       "numerical trouble, not a solution.")
    infinite = not_finite(out)
    if infinite:      # a NaN passes no check, and hides in none: say which number it is
        out.status = "failed"
        out.message = (f"{status_text} But the state is not finite: {'; '.join(infinite)} "
                       "NaN or infinite: numerical trouble, not a solution.")
    out.warnings.extend(result_warnings(out))
    return out


def _words(f: dict) -> str:
    return ", ".join(f"{c} = {v:.6g}" for c, v in sorted(f.items())) or "no load"


def solve_history(prep: PreparedModel, stages, monitor: Monitor | None = None,
                  max_steps: int | None = None, progress=None) -> HistoryResult:
    """Follow the load history ``stages`` on a prepared model (see
    :mod:`contactlcp.stages`). Every case starts at factor 0."""
    t_start = time.perf_counter()
    with PeakMemory() as mem:
        model = prep.model
        stages = as_stages(stages, list(model.load_cases))
        _check_monitor(monitor, model)
        if monitor is None:
            monitor = _default_monitor(model, stages)
        parts = LoadParts(prep)
        _check_stage_sizes(stages, parts)
    t_parts = time.perf_counter()
    timings, memory = dict(prep.timings), dict(prep.memory)
    timings["load cases"], memory["load cases"] = t_parts - t_start, mem.peak_mb
    with PeakMemory() as mem:
        pairs, dofs = prep.pairs, prep.system.dofs
        monitored = parts.functional(_monitor_vector(monitor, dofs))
        evo = _evolution(parts, max_steps)
        results: list[StageResult] = []
        factors = {c: 0.0 for c in parts.cases}
        status, message = "solved", ""
        for i, stage in enumerate(stages):
            t0 = time.perf_counter()
            events_before, pivots_before = evo.events, evo.pivots
            jumps_before = len(evo.jumps)
            start = dict(factors)
            if stage.open_ended:
                rates, t_end = dict(stage.grow), stage.max_parameter
            else:
                end = stage.factors_at(start, 1.0)
                rates, t_end = {c: end[c] - start.get(c, 0.0) for c in end}, 1.0
            rec: list[HistoryEvent] = []
            curve_t, curve_f, curve_u = [], {c: [] for c in parts.cases}, []
            curve_n, curve_tt = [], []

            def on_event(t: float, changes: list[Change], i=i, start=start, rates=rates):
                f_now = {c: start.get(c, 0.0) + t * rates.get(c, 0.0) for c in parts.cases}
                for ch in changes:
                    text = (f"{stage.label(i)}, t = {t:.6g} ({_words(f_now)}): "
                            f"{pairs.describe(ch.pair)} {ch.words}")
                    rec.append(HistoryEvent(i, t, f_now, ch.pair, _kind(ch), text))
                z = evo.z_of(evo._beta)
                m, mt = evo.m, evo.mt
                d = np.concatenate([z[:m] - pairs.g0, evo.s_ref + z[m:m + mt] - z[m + mt:]])
                curve_t.append(t)
                for c in parts.cases:
                    curve_f[c].append(f_now[c])
                curve_u.append(monitored(d, f_now))
                x_n, x_t = evo.link_forces(evo._beta)
                k = len(pairs.names)
                sn = np.bincount(pairs.interface, x_n, minlength=k)
                st = np.bincount(pairs.interface, x_t, minlength=k)
                curve_n.append(sn)
                curve_tt.append(st)
                if progress is not None:
                    progress(evo.events, t)

            end_state = evo.run(start, rates, t_end, on_event)
            factors = {c: start.get(c, 0.0) + end_state.t * rates.get(c, 0.0)
                       for c in parts.cases}
            steps = evo.events - events_before
            label = stage.label(i)
            res = StageResult(stage, i, "solved", "", start, factors, rec, steps=steps)
            res.curve = {"parameter": np.array(curve_t), "displacement": np.array(curve_u),
                         "factors": {c: np.array(v) for c, v in curve_f.items()},
                         "normal": _per_interface(curve_n, pairs.names),
                         "tangential": _per_interface(curve_tt, pairs.names)}
            if end_state.status == "end":
                if stage.open_ended:
                    res.status = "no_limit"
                    res.message = (f"{label}: no mechanism up to the stage parameter "
                                   f"{t_end:g} ({_words(factors)}): the loads can grow further.")
                else:
                    changes = len(rec)
                    res.message = (f"{label}: reached its end ({_words(factors)}) in {steps} "
                                   f"step{'s' * (steps != 1)}, {changes} pair "
                                   f"change{'s' * (changes != 1)}.")
            elif end_state.status == "mechanism":
                res.status = "mechanism"
                res.limit = end_state.t
                mech = mechanism(parts.loaded(factors), prep.lcp, end_state.ray_z,
                                 rate=parts.rate(rates))
                res.mechanism = mech
                unconfirmed = _beyond(evo, start, rates, end_state.t)
                what = "collapse" if stage.open_ended else "a mechanism forms"
                res.message = (f"{label}: {what} at t = {end_state.t:.6g} ({_words(factors)}): "
                               f"{mech.description}"
                               + ("." if stage.open_ended else f"; {pairs_words(mech, pairs)}."))
                if res.load_factor is not None:
                    res.message += f" Collapse load factor λ* = {res.load_factor:.6g}."
                if unconfirmed:
                    res.status = "failed"
                    res.mechanism = None
                    res.message = (f"{label}: at t = {end_state.t:.6g} ({_words(factors)}) the "
                                   "rates of the next step have no solution, but "
                                   f"{unconfirmed}: not a mechanism. Either the evolution jumps "
                                   "there (a body that rocks or snaps onto another contact), "
                                   "which an event-by-event path cannot follow, or the rate "
                                   "problem is numerically singular.")
            elif end_state.status == "max_steps":
                res.status = "max_steps"
                res.message = (f"{label}: stopped at its step limit at t = {end_state.t:.6g} "
                               f"({_words(factors)}): {end_state.message}; raise max_steps "
                               "([solver] max_steps, or --max-steps) to go on.")
            elif end_state.status == "stalled":
                res.status = "failed"
                res.message = (f"{label}: {end_state.message}, at {_words(factors)}: "
                               "numerical trouble, not a property of the structure.")
            else:
                res.status = "failed"
                res.message = (f"{label}: stopped at t = {end_state.t:.6g} ({_words(factors)}): "
                               f"{end_state.message}.")
            infinite = _infinite_curve(res.curve)
            if infinite and res.status != "failed":
                res.status = "failed"
                res.message = (f"{label}: its curve is not finite ({infinite} NaN or "
                               "infinite): numerical trouble, not a solution.")
            text = f"{res.message}"
            try:
                res.result = _state(evo, parts, factors, text, steps, timings,
                                    ray_z=end_state.ray_z if res.status == "mechanism" else None,
                                    memory=memory)
            except Exception as e:  # a state that cannot be recovered is a failure, said so
                res.status = "failed"
                res.message += f" Its state could not be recovered: {e}."
            if res.result is not None and res.result.status != "solved":
                if res.status in ("solved", "no_limit") or (
                        res.status == "mechanism" and not_finite(res.result)):
                    # a stage whose end state fails (a NaN, a check) has no result
                    res.status = "failed"
                    res.message = res.result.message
                elif res.status == "mechanism":
                    bad = [f"{k} = {res.result.checks.get(k, float('nan')):.1e}"
                           for k in failing_checks(res.result.checks, res.result.pairs)]
                    res.message += (f" The state at that load fails its checks ({', '.join(bad)}):"
                                    " near a mechanism the state is ill-conditioned, so its "
                                    "forces are approximate (the load factor comes from the path, not from this state).")
            res.seconds = time.perf_counter() - t0
            if res.result is not None and res.status in ("failed", "max_steps"):
                # where a stage stopped short is a state, not its solution: say so there too
                res.result.status = res.status
            jumped = evo.jumps[jumps_before:]
            if jumped:
                where = ", ".join(f"{t:.6g}" for t in jumped[:5])
                res.notes.append(
                    f"{label}: the state jumps at t = {where}: no rates continue it there (e.g. "
                    "a rough pair that snaps open, a body that rocks), so the path goes on from "
                    f"the solution {JUMP:g} × t beyond; the physical path there is dynamic")
            results.append(res)
            if res.status not in ("solved", "no_limit"):
                status, message = res.status, res.message
                break
        else:
            message = results[-1].message if results else ""
            status = results[-1].status if results else "solved"
            if status == "no_limit":
                status = "solved"
    timings["history"], memory["history"] = time.perf_counter() - t_parts, mem.peak_mb
    if status == "mechanism" and not stages[len(results) - 1].open_ended:
        pass  # a mechanism inside a closed stage: the history ends there (said in message)
    summary = " ".join(r.message if r.message.endswith(".") else r.message + "."
                       for r in results)
    out = HistoryResult(results, status, summary if status != "failed" else message, monitor,
                        timings, list(prep.notes), list(prep.warnings), memory=memory)
    for r in results:
        out.warnings.extend(r.notes)
    named = {c for s in stages for c in (*s.factors, *s.grow)}
    for c in parts.cases:
        if c not in named and (np.any(parts.f[c]) or np.any(parts.values[c])):
            out.warnings.append(f"load case {c!r} is named by no stage, so it is never "
                                "applied (every case starts at factor 0): name it in a "
                                "stage, e.g. a first stage with factors = {" + f"{c!r}: 1" + "}")
    for r in results:   # a kind once (the large displacement of every stage: the first)
        for w in (r.result.warnings if r.result is not None else ()):
            if not said_before(w, out.warnings):
                out.warnings.append(w)
    return out


def _beyond(evo: Evolution, start: dict, rates: dict, t: float) -> str | None:
    """Confirm a mechanism: the LCP from the current state (its references held) just
    beyond ``t`` must have no solution either (a ray of the rate problem alone is no
    proof). Returns None when confirmed, else what was found."""
    dt = 1e-6 * max(abs(t), 1.0)
    f = {c: start.get(c, 0.0) + (t + dt) * rates.get(c, 0.0) for c in set(start) | set(rates)}
    res = lemke(evo.M, evo.q_of(f))
    if res.success:
        return (f"the problem just beyond it (t = {t + dt:.6g}) has a solution (Lemke's "
                "method from the current references)")
    return None


def _per_interface(curve: list, names) -> dict[str, np.ndarray]:
    """``{interface: its curve}`` from rows of one value per interface (none for a
    linear model)."""
    if not names:
        return {}
    return dict(zip(names, np.array(curve).reshape(-1, len(names)).T))


def _evolution(parts: LoadParts, max_steps: int | None = None) -> Evolution:
    """The evolution of ``parts``' prepared model at its unloaded state; a
    :class:`ModelError` where there is none: a property of the model (a body free to
    move within its open gaps), not of a path, so bad input, said as such."""
    prep = parts.prep
    try:
        return Evolution(prep.lcp, parts.q_zero(), parts.q_cases(), max_events=max_steps,
                         force_scale=parts.force_scale())
    except _Singular as e:
        raise ModelError(f"stages: the load history cannot start: {e}") from None


def check_history(prep: PreparedModel, stages, monitor: Monitor | None = None) -> int:
    """What :func:`solve_history` finds wrong before its first event, without following
    the history (``contactlcp check`` runs it): the stages against the model's cases,
    the monitor, the stage factors against the load limits, and a history that cannot
    start. Raises :class:`ModelError`; returns the number of stages."""
    stages = as_stages(stages, list(prep.model.load_cases))
    _check_monitor(monitor, prep.model)
    parts = LoadParts(prep)
    _check_stage_sizes(stages, parts)
    _evolution(parts)
    return len(stages)


def _check_stage_sizes(stages, parts: LoadParts) -> None:
    """A stage whose factors (or an open-ended stage's ``max_parameter``) take the loads
    beyond what the solve can hold (:func:`~contactlcp.fem.checks.load_limits`) is bad
    input: a :class:`ModelError` naming the stage, the field and the case. The factors
    of every case at the end of each stage are checked, summed over the cases as their
    largest nodal forces (and prescribed displacements) at factor 1 would add."""
    prep = parts.prep
    limits = load_limits(prep.model, prep.system.dofs)
    force = {c: float(np.abs(parts.f[c]).max(initial=0.0)) for c in parts.cases}
    shift = {c: float(np.abs(parts.values[c]).max(initial=0.0)) for c in parts.cases}
    factors = {c: 0.0 for c in parts.cases}
    for i, stage in enumerate(stages):
        where = f"stages[{i}]" + (f" ({stage.name!r})" if stage.name else "")
        if stage.open_ended:
            t = stage.max_parameter
            field = {c: f"max_parameter = {t:g} with grow.{c} = {r:g}"
                     for c, r in stage.grow.items()}
        else:
            t = 1.0
            field = {c: f"factors.{c} = {v:g}" for c, v in stage.factors.items()}
        factors = stage.factors_at(factors, t)
        for size, check in ((force, limits.check_force),
                            (shift, limits.check_displacement)):
            total = sum(abs(factors.get(c, 0.0)) * size[c] for c in size)
            if not total <= (limits.force if size is force else limits.displacement):
                c = max(size, key=lambda c: abs(factors.get(c, 0.0)) * size[c])
                what = field.get(c, f"the factor {factors[c]:g} of load case {c!r} held "
                                    "from an earlier stage")
                fix = ("give a smaller max_parameter (the stage ends at its mechanism "
                       "anyway: a bound a few times the expected collapse factor is enough)"
                       if stage.open_ended and c in stage.grow
                       else "give a smaller factor, or check the load case's loads and units")
                check(total, where, f"{what} (load case {c!r}, its largest "
                                    f"{'force' if size is force else 'displacement'} "
                                    f"{size[c]:.3g} at factor 1)", fix)


def _infinite_curve(curve: dict) -> str:
    """What of a stage's curve (:attr:`StageResult.curve`) is not finite, in words, or
    ``""``."""
    bad = []
    for key in ("parameter", "displacement"):
        v = np.asarray(curve.get(key, ()), dtype=float)
        if not np.all(np.isfinite(v)):
            bad.append(f"the {'stage parameter' if key == 'parameter' else 'monitored displacement'} "
                       f"at {v.size - np.count_nonzero(np.isfinite(v))} points")
    for key, what in (("factors", "the factor of case"), ("normal", "ΣN of interface"),
                      ("tangential", "ΣT of interface")):
        for name, v in curve.get(key, {}).items():
            v = np.asarray(v, dtype=float)
            if not np.all(np.isfinite(v)):
                bad.append(f"{what} {name!r} at {v.size - np.count_nonzero(np.isfinite(v))} "
                           "points")
    return "; ".join(bad)


def _kind(ch: Change) -> str:
    if ch.jump:
        return "jumps"
    w = ch.words
    for k in ("opens", "closes", "stops slipping", "starts slipping", "reverses"):
        if w.startswith(k):
            return k
    return w
