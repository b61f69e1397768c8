"""The one call users make: ``contactlcp.solve(model, algorithm=...)``.

A :class:`ContactModel` is a finite-element model (``contactlcp.fem.Model``) plus its
contact interfaces. :func:`solve` assembles it, builds the pairs, the contact stiffness
matrix and the friction LCP, solves the LCP with Lemke's method in the chosen physical
reading, and recovers forces, gaps, slips, displacements, stresses and reactions, with
the checks that every result carries.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Sequence

from contactlcp import fem
from contactlcp.contact.formulation import ContactLCP, contact_lcp
from contactlcp.contact.pairs import Interface, Pairs, build_pairs, without_fixed_pairs
from contactlcp.contact.recovery import (Event, Mechanism, PairTable, events, mechanism,
                                         recover)
from contactlcp.contact.stiffness import BasicSystem, basic_system
from contactlcp.errors import ModelError
from contactlcp.lcp import LCPResult, lemke, load_path

__all__ = ["ContactModel", "ContactResult", "solve", "ALGORITHMS", "CHECK_LIMITS"]

#: algorithm name -> what it is
ALGORITHMS = {
    "compression": "artificial pre-compression (Lemke, covering 1 on normal links)",
    "load": "increasing load (the load factor grows from 0 to 1)",
}

#: a result passes its checks when every check is at most this (relative values)
CHECK_LIMITS = {
    "equilibrium": 1e-8,
    "body equilibrium": 1e-8,
    "penetration": 1e-9,
    "tension": 1e-8,
    "cone violation": 1e-8,
    "gap consistency": 1e-9,
    "force consistency": 1e-8,
    "complementarity": 1e-8,
}


@dataclass
class ContactModel:
    """A finite-element model with contact interfaces and the load case to solve
    (``case``: a name, ``{name: factor}``, or None for every case with factor 1)."""

    model: fem.Model
    interfaces: list[Interface] = field(default_factory=list)
    case: str | dict | None = None

    def add_interface(self, interface: Interface) -> Interface:
        self.interfaces.append(interface)
        return interface


@dataclass
class ContactResult:
    """Everything a contact analysis returns.

    ``status``: ``"solved"`` (and every check passed); ``"mechanism"`` (the LCP ended on a
    ray: the structure
    cannot carry the load through its contacts; ``mechanism`` says which body moves how,
    ``load_factor`` at what load for the increasing-load algorithm); ``"max_steps"`` or
    ``"failed"`` (numerical trouble, including a path end whose result fails the checks:
    ``table`` and ``checks`` are then kept for inspection; the message says what). ``pairs`` the pair geometry
    and ``table`` the per-pair results; ``solution`` the displacement field and support
    reactions as a :class:`contactlcp.fem.Solution` (``stresses(body)`` from it);
    ``checks`` relative values, ``events`` the step history in words.
    """

    status: str
    message: str
    algorithm: str
    steps: int
    pairs: Pairs
    lcp: ContactLCP
    lcp_result: LCPResult
    basic: BasicSystem
    table: PairTable | None = None
    solution: fem.Solution | None = None
    checks: dict[str, float] = field(default_factory=dict)
    events: list[Event] = field(default_factory=list)
    load_factor: float | None = None
    mechanism: Mechanism | None = None
    timings: dict[str, float] = field(default_factory=dict)
    #: remarks on the model made while solving (e.g. pairs left out)
    notes: list[str] = field(default_factory=list)

    @property
    def success(self) -> bool:
        return self.status == "solved"

    @property
    def checks_pass(self) -> bool:
        """Every check was computed and is within its limit (False without a solution:
        a check that was never made has not passed)."""
        return (self.table is not None
                and all(k in self.checks and self.checks[k] <= v
                        for k, v in CHECK_LIMITS.items()))

    def stresses(self, body: str) -> fem.StressField:
        if self.solution is None:
            raise ModelError(f"no solution to take stresses from (status {self.status!r})")
        return fem.stresses(self.solution, body)

    def rows(self) -> list[dict]:
        """The per-pair table as records (for printing and CSV)."""
        if self.table is None:
            return []
        p, t = self.pairs, self.table
        return [
            {"pair": i, "interface": p.names[p.interface[i]], "node_a": int(p.node_a[i]),
             "node_b": int(p.node_b[i]), "x": float(p.coords[i, 0]),
             "y": float(p.coords[i, 1]), "x_n": float(t.x_n[i]), "x_t": float(t.x_t[i]),
             "gap": float(t.gap[i]), "slip": float(t.slip[i]), "state": str(t.state[i]),
             "direction": int(t.direction[i]), "sigma_n": float(t.sigma_n[i]),
             "tau": float(t.tau[i])}
            for i in range(p.m)
        ]


def solve(model: ContactModel | fem.Model, interfaces: Sequence[Interface] | None = None,
          algorithm: str = "compression", *, case=None, max_steps: int | None = None,
          progress=None) -> ContactResult:
    """Contact analysis of ``model`` (a :class:`ContactModel`, or a ``fem.Model`` with
    ``interfaces``), by ``algorithm="compression"`` (artificial pre-compression) or
    ``"load"`` (increasing load; the gaps stay fixed, the loads grow). Bad input raises
    :class:`~contactlcp.errors.ModelError`; numerical outcomes are statuses.
    ``progress(steps, parameter)`` is called after every LCP step (see
    :func:`contactlcp.lcp.lemke`), e.g. for a progress display."""
    if algorithm not in ALGORITHMS:
        raise ModelError(f"algorithm = {algorithm!r}: expected one of {sorted(ALGORITHMS)}")
    if isinstance(model, ContactModel):
        fem_model = model.model
        interfaces = list(model.interfaces) if interfaces is None else list(interfaces)
        case = model.case if case is None else case
    else:
        fem_model, interfaces = model, list(interfaces or [])
    timings = {}
    t0 = time.perf_counter()
    system = fem.assemble(fem_model, case)
    pairs, notes = without_fixed_pairs(build_pairs(fem_model, system.dofs, interfaces), system)
    t1 = time.perf_counter()
    timings["assembly"] = t1 - t0
    basic = basic_system(system, pairs)
    lcp = contact_lcp(basic.R, basic.R_F, pairs)
    t2 = time.perf_counter()
    timings["contact stiffness"] = t2 - t1
    if algorithm == "compression":
        res = lemke(lcp.M, lcp.q, covering=lcp.covering,
                    max_steps=max_steps, progress=progress)
    else:
        res = load_path(lcp.M, lcp.q_load, lcp.q_fixed, z_start=lcp.z_start,
                        max_steps=max_steps, progress=progress)
    t3 = time.perf_counter()
    timings["lcp"] = t3 - t2
    out = ContactResult(status="solved", message="", algorithm=algorithm, steps=res.steps,
                        pairs=pairs, lcp=lcp, lcp_result=res, basic=basic,
                        events=events(res.history, lcp, algorithm),
                        load_factor=res.load_factor, timings=timings, notes=notes)
    if res.success:
        table, u, reactions, checks = recover(basic, lcp, res.z, res.residual)
        out.table, out.checks = table, checks
        out.solution = fem.Solution(u, reactions, system)
        counts = table.counts()
        out.message = (f"Solved in {res.steps} steps ({ALGORITHMS[algorithm]}): "
                       f"{counts['stick']} pairs stick, {counts['slip']} slip, "
                       f"{counts['open']} are open.")
        if not out.checks_pass:
            # never a silent wrong answer: a solution that fails its checks is no solution
            bad = [f"{k} = {checks[k]:.2e} > {v:.0e}" for k, v in CHECK_LIMITS.items()
                   if checks.get(k, 0.0) > v]
            out.status = "failed"
            alt = "load" if algorithm == "compression" else "compression"
            out.message = (f"The LCP path ended after {res.steps} steps, but the result fails "
                           f"its checks ({', '.join(bad)}): numerical trouble, not a "
                           f"solution. Try algorithm={alt!r}.")
    elif res.status == "ray":
        mech = mechanism(basic, lcp, res.ray.z)
        out.status, out.mechanism = "mechanism", mech
        names = ", ".join(pairs.describe(i) for i in mech.pairs[:6])
        if mech.pairs.size > 6:
            names += f" and {mech.pairs.size - 6} more"
        if algorithm == "load":
            where = f" at load factor {res.load_factor:.4g}"
            if res.load_factor == 0.0:
                where += (" (all loads grow in proportion, so their ratio is the same at "
                          "every load factor: it moves from the first increment)")
        else:
            where = f" (the pre-compression could not be reduced below p = {res.parameter:.4g})"
        out.message = (f"The loads cannot be carried through the contacts{where}: "
                       f"{mech.description}; pairs involved: {names or 'none'}.")
    elif res.status == "returned":
        out.status = "failed"
        out.message = ("The increasing-load path turned back to zero load: " + res.message
                       + " Try algorithm='compression'.")
    else:
        out.status = "max_steps" if res.status == "max_steps" else "failed"
        out.message = res.message.replace("Use the pre-compression algorithm (lemke) instead.",
                                          "Use algorithm='compression' instead.")
    timings["recovery"] = time.perf_counter() - t3
    return out
