"""The one call users make: ``contactlcp.solve(model, algorithm=...)``.

A :class:`ContactModel` is a finite-element model (``contactlcp.fem.Model``) plus its
contact interfaces. :func:`solve` assembles it, builds the pairs, the contact stiffness
matrix and the friction LCP, solves the LCP with Lemke's method in the chosen physical
reading, and recovers forces, gaps, slips, displacements, stresses and reactions, with
the checks that every result carries.
"""

from __future__ import annotations

import numbers
import time
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from contactlcp import fem
from contactlcp.contact.events import Event, events
from contactlcp.contact.formulation import ContactLCP, contact_lcp
from contactlcp.contact.mechanism import Mechanism, mechanism, pairs_words
from contactlcp.contact.pairs import Interface, Pairs, build_pairs, without_fixed_pairs
from contactlcp.contact.recovery import LINEAR_CHECKS, PairTable, recover
from contactlcp.contact.sanity import model_warnings, not_finite, result_warnings
from contactlcp.contact.stiffness import BasicSystem, basic_system
from contactlcp.errors import ModelError
from contactlcp.algorithms import ALGORITHMS, algorithm as registered
from contactlcp.lcp import LCPResult, Status
from contactlcp.memory import PeakMemory
from contactlcp.readonly import read_only

__all__ = ["ContactModel", "ContactResult", "Internals", "PreparedModel", "prepare", "solve", "ALGORITHMS",
           "CHECK_LIMITS", "failing_checks"]

#: a result passes its checks when every check is at most this (relative values). They
#: are checks of the reported result itself (the final working scheme solved in the
#: finite-element space); "gap consistency" and "force consistency" compare it with the
#: LCP's own values and are shown for information: with gaps far larger than the elastic
#: displacements the LCP's forces carry round-off of R g0 that the result does not.
#: "nodal residual" (K u − f − f_contact node by node, contact/checks.py) comes first:
#: at most 1.6e-13 on every correct result of the examples, the verification suite and
#: the contact tests, 5e-2 on a prescribed rotation with the wrong sign, 3e-7 for one
#: pair force off by 1e-6 of the load
CHECK_LIMITS = {
    "nodal residual": 1e-10,
    "equilibrium": 1e-8,
    "body equilibrium": 1e-8,
    "penetration": 1e-9,
    "tension": 1e-8,
    "cone violation": 1e-8,
    "complementarity": 1e-8,
}


def failing_checks(checks: dict[str, float], pairs=None) -> list[str]:
    """The checks of :data:`CHECK_LIMITS` that ``checks`` does not pass: above their
    limit, not a number (a check that overflowed is no pass), or missing. A model
    without contact pairs (``pairs.m == 0``: a linear model) needs only the checks of
    its equilibrium (:data:`~contactlcp.contact.recovery.LINEAR_CHECKS`)."""
    need = (LINEAR_CHECKS if pairs is not None and pairs.m == 0 else CHECK_LIMITS)
    return [k for k in need if not (k in checks and checks[k] <= CHECK_LIMITS[k])]


@dataclass
class ContactModel:
    """A finite-element model with contact interfaces and the load case to solve
    (``case``: a name, ``{name: factor}``, or None for every case with factor 1).

    ``stages``: a load history (:class:`~contactlcp.stages.Stage` list); when given,
    :func:`solve` follows it and returns a :class:`~contactlcp.stages.HistoryResult`
    (``case`` must then be None: every case starts at factor 0 and the stages set the
    factors). ``monitor`` the displacement its curves are drawn against."""

    model: fem.Model
    interfaces: list[Interface] = field(default_factory=list)
    case: str | dict | None = None
    stages: list | None = None
    monitor: object | None = None

    def add_interface(self, interface: Interface) -> Interface:
        self.interfaces.append(interface)
        return interface


@dataclass(repr=False)
class Internals:
    """What a solve worked with, kept for inspection and for continuing from it (a load
    history, a mechanism's reading): ``lcp`` the friction LCP (the dense matrix ``M``,
    ``q``), ``lcp_result`` the LCP solver's outcome (``z``, ``w``, the final basis, the
    pivots, the residual), ``basic`` the factorized basic system (``R``, ``R_F``, the
    assembled finite-element ``system``)."""

    lcp: ContactLCP
    lcp_result: LCPResult | None
    basic: BasicSystem

    def __repr__(self) -> str:
        n = self.lcp.M.shape[0] if self.lcp is not None else 0
        steps = getattr(self.lcp_result, "steps", None)
        return (f"Internals(lcp: {n}x{n} LCP, lcp_result: {steps} pivots, "
                f"basic: {self.basic.system.dofs.n_dofs} DOFs)")


@dataclass(repr=False)
class ContactResult:
    """Everything a contact analysis returns (like scipy's ``OptimizeResult``: the fields
    a user reads are flat, what the solver worked with is under ``internals``).

    ``status``: ``"solved"`` (and every check passed); ``"mechanism"`` (the LCP ended on a
    ray: the structure cannot carry the load through its contacts; ``mechanism`` says
    which body moves how, ``load_factor`` at what load for the increasing-load
    algorithm); ``"max_steps"`` or ``"failed"`` (numerical trouble, including a path end
    whose result fails the checks: ``table`` and ``checks`` are then kept for
    inspection; the message says what). ``success`` is ``status == "solved"``.

    ``message`` the verdict in words; ``algorithm`` and ``steps`` (pivots); ``pairs`` the
    pair geometry and ``table`` the per-pair results
    (:class:`~contactlcp.contact.recovery.PairTable`); ``zones`` the pair counts per
    state; ``solution`` the displacement field and support reactions
    (:class:`contactlcp.fem.Solution`; ``stresses(body)`` from it); ``checks`` relative
    values, each within :data:`CHECK_LIMITS`; ``events`` the step history in words;
    ``timings`` [s] and ``memory`` [MB] per phase; ``notes`` and ``warnings``;
    ``internals`` (:class:`Internals`) the LCP, the solver's outcome and the basic system.
    The per-pair table as records: :func:`contactlcp.io.results.pair_records`.
    """

    status: str
    message: str
    algorithm: str
    steps: int
    pairs: Pairs
    internals: Internals
    table: PairTable | None = None
    solution: fem.Solution | None = None
    checks: dict[str, float] = field(default_factory=dict)
    events: list[Event] = field(default_factory=list)
    load_factor: float | None = None
    mechanism: Mechanism | None = None
    timings: dict[str, float] = field(default_factory=dict)
    #: peak resident memory of the process during each phase of ``timings`` [MB]
    #: (:class:`~contactlcp.memory.PeakMemory`)
    memory: dict[str, float] = field(default_factory=dict)
    #: remarks on the model made while solving (e.g. pairs left out)
    notes: list[str] = field(default_factory=list)
    #: likely mistakes in the data (valid, but probably not what was meant), with what
    #: to do; printed with the result and written to summary.json
    warnings: list[str] = field(default_factory=list)
    #: the algorithm whose run confirmed this verdict, when another one was run
    confirmed_by: str | None = None
    #: the ``[units]`` its files and figures are labelled with (a model file's table;
    #: empty: consistent units, no names)
    units: dict = field(default_factory=dict)

    @property
    def success(self) -> bool:
        return self.status == "solved"

    @property
    def checks_pass(self) -> bool:
        """Every check was computed and is within its limit (False without a solution:
        a check that was never made has not passed)."""
        return self.table is not None and not failing_checks(self.checks, self.pairs)

    @property
    def zones(self) -> dict[str, int]:
        """Pairs per state (``open``, ``stick``, ``slip``, ``closed``: a frictionless pair
        in contact); empty without a pair table."""
        return {} if self.table is None else self.table.counts()

    def checks_verdict(self) -> str:
        """``all 7 checks within their limits`` or the checks that are not (or ``not
        checked`` without a solution)."""
        if self.table is None:
            return "not checked"
        bad = [f"{k} {self.checks[k]:.1e} > {CHECK_LIMITS[k]:.0e}" if k in self.checks
               else f"{k} missing" for k in failing_checks(self.checks, self.pairs)]
        return (f"all {len(CHECK_LIMITS)} checks within their limits" if not bad
                else "FAILED: " + ", ".join(bad))

    def stresses(self, body: str) -> fem.StressField:
        if self.solution is None:
            raise ModelError(f"no solution to take stresses from (status {self.status!r})")
        return fem.stresses(self.solution, body)

    def __repr__(self) -> str:
        lines = [f"ContactResult(status={self.status!r}, algorithm={self.algorithm!r}, "
                 f"steps={self.steps}, pairs={self.pairs.m},",
                 f"  message={self.message!r},",
                 f"  checks={self.checks_verdict()!r},"]
        if self.table is not None:
            lines.append(f"  zones={self.zones},")
        if self.load_factor is not None:
            lines.append(f"  load_factor={self.load_factor:.6g},")
        if self.mechanism is not None:
            lines.append(f"  mechanism={self.mechanism.description!r},")
        if self.warnings:
            lines.append(f"  warnings={len(self.warnings)},")
        lines[-1] = lines[-1].rstrip(",") + ")"
        return "\n".join(lines)


@dataclass
class PreparedModel:
    """A contact model assembled up to the LCP: everything :func:`solve` does before it
    pivots, done once (:func:`prepare`). ``system`` the assembled finite-element
    problem, ``pairs`` the contact pairs (supported pairs left out, see ``notes``),
    ``basic`` the factorized basic system with ``R`` and ``R_F``, ``lcp`` the friction
    LCP; ``warnings`` likely mistakes in the data (the model is valid, but probably not
    what was meant); ``timings`` seconds per phase, ``memory`` the peak resident memory
    of the process in each [MB]; ``case`` the load case it was assembled for (as given
    to :func:`prepare`), ``stages`` and ``monitor`` the load history of its
    :class:`ContactModel`, which :func:`solve` follows."""

    model: fem.Model
    interfaces: list[Interface]
    system: fem.LinearSystem
    pairs: Pairs
    basic: BasicSystem
    lcp: ContactLCP
    notes: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    timings: dict[str, float] = field(default_factory=dict)
    #: every pair matched, before the supported ones were left out
    all_pairs: Pairs | None = None
    memory: dict[str, float] = field(default_factory=dict)
    case: str | dict | None = None
    stages: list | None = None
    monitor: object | None = None

    def load_resultants(self) -> dict[str, np.ndarray]:
        """Resultant ``(Fx, Fy, M about the origin)`` of each load case of the model
        (factor 1) and of the combination solved (key ``"combination"``), round-off
        (1e-12 of the loads' size) 0."""
        out = {}
        for name in self.model.load_cases:
            f = fem.load_vector(self.model, self.system.dofs, {name: 1.0})
            out[name] = fem.resultant(self.system.dofs, f, 1e-12)
        out["combination"] = fem.resultant(self.system.dofs, self.system.f, 1e-12)
        return out


def _split(model, interfaces, case):
    if isinstance(model, PreparedModel):
        raise ModelError("model: this model is prepared already; solve it with "
                         "contactlcp.solve(prepared)")
    if not isinstance(model, (ContactModel, fem.Model)):
        raise ModelError(f"model: expected a contactlcp.ContactModel, a fem.Model with its "
                         f"interfaces, or (to solve) a PreparedModel from contactlcp.prepare; "
                         f"got {_short(model)}")
    if isinstance(model, ContactModel):
        fem_model = model.model
        interfaces = list(model.interfaces) if interfaces is None else list(interfaces)
        case = model.case if case is None else case
    else:
        fem_model, interfaces = model, list(interfaces or [])
    return fem_model, interfaces, case


def zones_phrase(counts: dict) -> str:
    """``39 pairs stick, 2 slip, 0 are open`` (``1 pair sticks, 1 slips, 1 is open``);
    frictionless pairs in contact: ``33 pairs are closed, 52 are open``; both kinds:
    ``3 pairs stick, 1 slips, 2 are closed, 0 are open``."""
    st, sl, op, cl = (counts.get(k, 0) for k in ("stick", "slip", "open", "closed"))
    parts = []
    if st or sl or not cl:
        parts += [f"{st} {'pair sticks' if st == 1 else 'pairs stick'}",
                  f"{sl} {'slips' if sl == 1 else 'slip'}"]
    if cl:
        parts.append(f"{cl} {'is' if cl == 1 else 'are'} closed" if parts
                     else f"{cl} {'pair is' if cl == 1 else 'pairs are'} closed")
    parts.append(f"{op} {'is' if op == 1 else 'are'} open")
    return ", ".join(parts)


_CASE_WITH_STAGES = ("case: a load history starts every case at factor 0 and its stages set "
                     "the factors, so it takes no case; leave case out (None), or name the "
                     "case in a stage's factors, e.g. Stage(\"weight\", {\"weight\": 1.0})")


def _short(value) -> str:
    """``value`` for a message: its repr, cut at 60 characters."""
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _positive_int(value, name: str) -> int | None:
    """``value`` as an int: a positive integer (a numpy integer too, not a bool), or
    None (the default)."""
    if value is None:
        return None
    if (isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral)
            or value < 1):
        raise ModelError(f"{name} must be a positive integer (or None for the default), got "
                         f"{_short(value)}")
    return int(value)


def _one(given, own, name: str):
    """``given`` or, when None, the model's ``own``; both given is an error unless they
    are the same (one would be ignored)."""
    if given is None:
        return own
    if own is not None and given is not own and not _same(given, own):
        raise ModelError(f"{name}: given to solve, but the model has its own {name} "
                         f"(ContactModel.{name}, kept by prepare): give them in one place (for "
                         f"another {name} on the same prepared model: "
                         f"dataclasses.replace(prepared, {name}=...))")
    return given


def _same(a, b) -> bool:
    try:
        return bool(a == b)
    except Exception:  # noqa: BLE001 — objects that do not compare are not the same
        return False


def prepare(model: ContactModel | fem.Model, interfaces: Sequence[Interface] | None = None,
            *, case=None) -> PreparedModel:
    """Assemble a contact model up to the LCP: the finite-element system, the pairs,
    the factorized basic system (``R``, ``R_F``) and the LCP. Everything that can be
    wrong with the input is found here (:class:`~contactlcp.errors.ModelError`), so a
    prepared model can be solved; ``contactlcp check`` runs exactly this."""
    fem_model, interfaces, case = _split(model, interfaces, case)
    stages, monitor = ((model.stages, model.monitor) if isinstance(model, ContactModel)
                       else (None, None))
    if stages is not None and case is not None:
        raise ModelError(_CASE_WITH_STAGES)
    timings, memory = {}, {}
    t0 = time.perf_counter()
    with PeakMemory() as mem:
        system = fem.assemble(fem_model, case)
        all_pairs = build_pairs(fem_model, system.dofs, interfaces)
        pairs, notes = without_fixed_pairs(all_pairs, system)
        notes = list(all_pairs.side_notes) + notes
    t1 = time.perf_counter()
    timings["assembly"], memory["assembly"] = t1 - t0, mem.peak_mb
    with PeakMemory() as mem:
        try:
            basic = basic_system(system, pairs)
        except ModelError as e:
            # a likely mistake in the data (side A on the wrong face, a reversed normal)
            # is often why the system is a mechanism: say it with the error
            if not pairs.warnings:
                raise
            raise ModelError(f"{str(e).rstrip('.')}. Likely mistakes in the data: "
                             + "; ".join(w.rstrip(".") for w in pairs.warnings)
                             + ".") from None
    t2 = time.perf_counter()
    timings["contact stiffness"], memory["contact stiffness"] = t2 - t1, mem.peak_mb
    with PeakMemory() as mem:
        lcp = contact_lcp(basic.R, basic.R_F, pairs)
    timings["lcp matrix"] = time.perf_counter() - t2
    memory["lcp matrix"] = mem.peak_mb
    warnings = list(pairs.warnings) + model_warnings(system)
    return PreparedModel(fem_model, interfaces, system, pairs, basic, lcp, notes, warnings,
                         timings, all_pairs, memory, case, stages, monitor)


#: the message of a model without contact pairs (solved as a linear model)
LINEAR_MODEL = "no contact pairs: solved as a linear model"


def _run(prep: PreparedModel, algorithm: str, max_steps, progress) -> ContactResult:
    """One algorithm on a prepared model, its verdict as it stands."""
    timings, memory = dict(prep.timings), dict(prep.memory)
    # the solver and the result get read-only views: neither can write into the
    # prepared model, which the next solve of it reuses
    lcp, basic, pairs = read_only((prep.lcp, prep.basic, prep.pairs))
    t2 = time.perf_counter()
    alg = registered(algorithm)
    with PeakMemory() as mem:
        if len(lcp.q):
            res = alg.run(lcp, max_steps=max_steps, progress=progress)
        else:                  # no contact pair: the linear model, nothing to pivot
            res = LCPResult(z=np.zeros(0), w=np.zeros(0), status=Status.SOLVED,
                            message=LINEAR_MODEL, steps=0, residual=0.0,
                            algorithm=algorithm)
    t3 = time.perf_counter()
    timings["lcp"], memory["lcp"] = t3 - t2, mem.peak_mb
    with PeakMemory() as mem:
        out = ContactResult(status="solved", message="", algorithm=algorithm,
                            steps=res.steps, pairs=pairs,
                            internals=Internals(lcp, res, basic),
                            events=events(res.history, lcp, alg.parameter, alg.starts_open),
                            load_factor=res.load_factor, timings=timings, memory=memory,
                            notes=list(prep.notes), warnings=list(prep.warnings))
        _verdict(out, res, alg)
    timings["recovery"], memory["recovery"] = time.perf_counter() - t3, mem.peak_mb
    return out


def _verdict(out: ContactResult, res: LCPResult, alg) -> None:
    """The status and message of ``out`` from where the LCP ``res`` of ``alg`` ended,
    and (solved) the state recovered from it."""
    lcp, basic, pairs = out.internals.lcp, out.internals.basic, out.pairs
    if res.success:
        table, u, reactions, checks = recover(basic, lcp, res.z, res.residual)
        out.table, out.checks = table, checks
        out.solution = fem.Solution(u, reactions, basic.system)
        counts = table.counts()
        out.message = (f"Solved in {res.steps} steps ({alg.description}): "
                       f"{zones_phrase(counts)}." if pairs.m else
                       "Solved as a linear model: the model has no contact interface.")
        if not out.checks_pass:
            # never a silent wrong answer: a solution that fails its checks is no solution
            bad = [f"{k} = {checks.get(k, float('nan')):.2e} > {CHECK_LIMITS[k]:.0e}"
                   for k in failing_checks(checks, pairs)]
            out.status = "failed"
            out.message = (f"The LCP path ended after {res.steps} steps, but the result fails "
                           f"its checks ({', '.join(bad)}): numerical trouble, not a "
                           "solution.")
        infinite = not_finite(out)
        if infinite:          # a NaN passes no check and hides in none: name the number
            out.status = "failed"
            out.message = (f"The LCP path ended after {res.steps} steps, but the result is "
                           f"not finite: {'; '.join(infinite)} NaN or infinite: numerical "
                           "trouble, not a solution.")
    elif res.status == Status.RAY and res.ray is None:       # no direction to read
        out.status = "failed"
        out.message = "The LCP ended on a ray without a direction: " + res.message
    elif res.status == Status.RAY:
        mech = mechanism(basic, lcp, res.ray.z)
        out.status, out.mechanism = "mechanism", mech
        if alg.load_factor:
            where = f" at load factor {res.load_factor:.4g}"
            if res.load_factor == 0.0:
                where += (" (all loads grow in proportion, so their ratio is the same at "
                          "every load factor: it moves from the first increment)")
        else:
            where = (f" (the {alg.parameter} could not be reduced below "
                     f"{alg.symbol} = {res.parameter:.4g})")
        out.message = (f"The loads cannot be carried through the contacts{where}: "
                       f"{mech.description}; {pairs_words(mech, pairs)}.")
    elif res.status == Status.RETURNED:
        out.status = "failed"
        out.message = (f"The path turned back to {alg.parameter} 0 (no continuation to full "
                       "load along it; the contact problem may have several solutions): "
                       + res.message)
    elif res.status == Status.MAX_STEPS:
        out.status = "max_steps"
        out.message = res.message
    else:
        out.status = "failed"
        out.message = ("A numerical problem, not a property of the structure: "
                       + res.message)


def _other(algorithm: str) -> str:
    """The algorithm that confirms a verdict of ``algorithm``: the first other one."""
    return next(name for name in ALGORITHMS if name != algorithm)


def _confirmed(prep: PreparedModel, first: ContactResult, max_steps, progress) -> ContactResult:
    """A verdict other than "solved" is checked by the other algorithm before it is
    given. A solution that passes its checks is a solution of the discrete problem,
    whichever path found it, so it is taken (with a note). A mechanism stands when the
    other algorithm also ends on one; when it ends otherwise, the mechanism stands only
    if its ray moves a body (a real free motion), else the verdict is "failed"."""
    if first.status == "solved":
        return first
    other = _run(prep, _other(first.algorithm), max_steps, progress)
    t = {k: first.timings.get(k, 0.0) + other.timings.get(k, 0.0) for k in ("lcp", "recovery")}
    # the two runs' phases: their seconds add up, their peaks do not
    peak = {k: max(first.memory[k], other.memory[k]) for k in ("lcp", "recovery")
            if k in first.memory and k in other.memory}
    if other.status == "solved":
        other.notes.append(
            f"the {first.algorithm!r} algorithm ended with status {first.status!r} "
            f"({first.message}); the {other.algorithm!r} algorithm solved the model and its "
            "result passes every check, so that is the result given")
        other.timings.update(t)
        other.memory.update(peak)
        other.confirmed_by = other.algorithm
        return other
    first.timings.update(t)
    first.memory.update(peak)
    if first.status == "mechanism":
        if other.status == "mechanism":
            first.confirmed_by = other.algorithm
            first.message += f" (Confirmed by the {other.algorithm!r} algorithm.)"
            return first
        if first.mechanism is not None and first.mechanism.moving:
            first.message += (f" (The {other.algorithm!r} algorithm ended with status "
                              f"{other.status!r}; the ray itself moves a body freely.)")
            return first
        first.status = "failed"
        first.message = (f"The {first.algorithm!r} algorithm ended on a ray that moves no "
                         f"body, and the {other.algorithm!r} algorithm did not confirm a "
                         f"mechanism (status {other.status!r}: {other.message}): a numerical "
                         "problem, not a mechanism.")
        return first
    if other.status == "mechanism" and other.mechanism is not None and other.mechanism.moving:
        # the first path failed; the other ends on a ray that moves a body freely
        other.notes.append(f"the {first.algorithm!r} algorithm ended with status "
                           f"{first.status!r} ({first.message}); the {other.algorithm!r} "
                           "algorithm ends on a ray that moves a body freely, so that is "
                           "the verdict")
        other.timings.update(t)
        other.memory.update(peak)
        other.confirmed_by = other.algorithm
        return other
    first.message += (f" The {other.algorithm!r} algorithm did not solve it either (status "
                      f"{other.status!r}: {other.message})")
    return first


def solve(model: ContactModel | fem.Model | PreparedModel,
          interfaces: Sequence[Interface] | None = None,
          algorithm: str | None = None, *, case=None, max_steps: int | None = None,
          progress=None, confirm: bool | None = None, stages=None, monitor=None):
    """Contact analysis of ``model`` (a :class:`ContactModel`, a ``fem.Model`` with
    ``interfaces``, or a :class:`PreparedModel`), by ``algorithm="compression"``
    (artificial pre-compression, the default) or ``"load"`` (increasing load; the gaps
    stay fixed, the loads grow). Bad input raises :class:`~contactlcp.errors.ModelError`; numerical
    outcomes are statuses. A verdict other than "solved" is confirmed by the other
    algorithm before it is returned (``confirm=False``: as the algorithm ended; see
    :func:`_confirmed`). ``progress(steps, parameter)`` is called after every LCP step
    (see :func:`contactlcp.lcp.lemke`), e.g. for a progress display.

    ``stages`` (or ``model.stages``): a load history (:mod:`contactlcp.stages`), followed
    exactly, event by event (:mod:`contactlcp.history`); the result is then a
    :class:`~contactlcp.stages.HistoryResult` (``monitor``: the displacement of its
    curves). Without stages the single-shot algorithms run as they always have.

    Nothing given is ignored: ``case`` and ``interfaces`` go to :func:`prepare` (a
    prepared model has them), stages come from the model or from ``stages`` (not
    both, unless the same), ``monitor`` needs stages and a history takes no ``case``.
    ``max_steps`` is a positive integer (a numpy integer too) or None for the default
    limit. ``algorithm`` and ``confirm`` are those of a single-shot solve: a load
    history follows its stages event by event, and refuses them."""
    if algorithm is not None and not (isinstance(algorithm, str) and algorithm in ALGORITHMS):
        raise ModelError(f"algorithm = {_short(algorithm)}: expected one of {list(ALGORITHMS)}")
    max_steps = _positive_int(max_steps, "max_steps")
    if progress is not None and not callable(progress):
        raise ModelError(f"progress: expected a function progress(steps, parameter) or None, "
                         f"got {_short(progress)}")
    if confirm is not None and not isinstance(confirm, (bool, np.bool_)):
        raise ModelError(f"confirm: expected True or False, got {_short(confirm)}")
    if isinstance(model, PreparedModel):
        for name, value in (("interfaces", interfaces), ("case", case)):
            if value is not None:
                raise ModelError(f"{name}: the model is prepared already, with its {name}; "
                                 f"give {name} to contactlcp.prepare(model, ..., {name}=...), "
                                 "not to solve")
        prep = model
    else:
        prep = prepare(model, interfaces, case=case)
    stages = _one(stages, prep.stages, "stages")
    monitor = _one(monitor, prep.monitor, "monitor")
    if stages is None and monitor is not None:
        raise ModelError("monitor: the displacement a load history's curves are drawn "
                         "against; there are no stages, so there is no history: give "
                         "stages=[...], or leave monitor out")
    if stages is not None:
        if prep.case is not None:
            raise ModelError(_CASE_WITH_STAGES)
        for name, value in (("algorithm", algorithm), ("confirm", confirm)):
            if value is not None:
                raise ModelError(
                    f"{name} = {_short(value)}: a load history follows the exact "
                    "quasi-static evolution of its stages, event by event; the single-shot "
                    f"algorithms (and their confirmation) do not apply: leave {name} out")
        from contactlcp.history import solve_history
        return solve_history(prep, stages, monitor, max_steps=max_steps, progress=progress)
    result = _run(prep, algorithm or "compression", max_steps, progress)
    if confirm is None or confirm:
        result = _confirmed(prep, result, max_steps, progress)
    if result.solution is not None:
        result.warnings.extend(result_warnings(result))
    return result
