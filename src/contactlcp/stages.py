"""Load histories: stages, and what a staged solve returns.

A :class:`Stage` moves the factors of named load cases (and of prescribed displacements,
supports with a ``case``) linearly from their values at the end of the previous stage to
new ones; cases it does not name keep their factors. An open-ended stage
(``until="mechanism"``) lets the cases of ``grow`` increase at the given rates until the
structure can carry no more: its collapse factor ``λ*`` is the safety factor against
sliding or lifting with the other loads held.

Along a stage the exact quasi-static evolution of the discrete problem is followed event
by event (:mod:`contactlcp.contact.evolution`): slip is counted from each pair's
reference, which is reset when a pair closes and moved on when a slipping pair sticks
again, so that unloading re-sticks and reverses slip as Coulomb's law in rate form
requires.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field, replace
from typing import Iterable, Mapping, Sequence

import numpy as np

from contactlcp.errors import ModelError

__all__ = ["Stage", "Monitor", "HistoryEvent", "StageResult", "HistoryResult", "as_stages",
           "UNTIL"]

#: the ends an open-ended stage can have
UNTIL = ("mechanism",)
#: the largest parameter of an open-ended stage unless it gives its own
MAX_PARAMETER = 1e6


def _is_number(value) -> bool:
    """A finite real number: a Python or numpy int or float, not a bool."""
    return (isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))
            and math.isfinite(value))


@dataclass(frozen=True)
class Stage:
    """One stage of a load history.

    ``factors``: case name → its factor at the end of the stage (a closed stage: the
    factors go linearly from their values at the start to these). ``grow``: case name →
    its rate, factor per unit of the stage parameter, for an open-ended stage
    (``until="mechanism"``): the cases grow from their current factors until a mechanism
    forms (or ``max_parameter`` is reached). Cases named in neither keep their factors.
    """

    name: str = ""
    factors: Mapping[str, float] = field(default_factory=dict)
    grow: Mapping[str, float] = field(default_factory=dict)
    until: str | None = None
    #: the largest parameter an open-ended stage goes to before it stops without a
    #: mechanism (its cases then carry start + max_parameter × rate)
    max_parameter: float = MAX_PARAMETER

    @property
    def open_ended(self) -> bool:
        return self.until is not None

    def check(self, cases: Sequence[str], where: str) -> None:
        """Raise :class:`ModelError` naming ``where`` and the field when the stage does
        not fit the model's load cases ``cases``."""
        known = sorted(cases)
        for key, table in (("factors", self.factors), ("grow", self.grow)):
            if not isinstance(table, Mapping):
                raise ModelError(f"{where}: {key} must be a mapping {{case: number}}, e.g. "
                                 f"{{\"push\": 1.0}}; got {table!r:.60}")
            for name, value in table.items():
                if name not in cases:
                    raise ModelError(f"{where}: {key}: no load case {name!r}; the model's "
                                     f"cases are {known or 'none'} (a load or support takes "
                                     "a case with case = \"<name>\")")
                if not _is_number(value):
                    raise ModelError(f"{where}: {key}.{name} must be a finite number, got "
                                     f"{value!r}")
        if self.until is None:
            if self.grow:
                raise ModelError(f"{where}: grow is for an open-ended stage; add "
                                 "until = \"mechanism\", or give the end factors in factors")
            if not self.factors:
                raise ModelError(f"{where}: the stage changes nothing; give the factors at "
                                 "its end, e.g. factors = {push = 1.0}")
            if self.max_parameter != MAX_PARAMETER:
                raise ModelError(f"{where}: max_parameter is for an open-ended stage (until = "
                                 "\"mechanism\"); a closed stage ends where its cases reach "
                                 "the values in factors: leave max_parameter out")
            return
        if self.until not in UNTIL:
            raise ModelError(f"{where}: until = {self.until!r}: expected one of {list(UNTIL)}")
        if self.factors:
            raise ModelError(f"{where}: an open-ended stage (until = {self.until!r}) takes "
                             "the rates of the growing cases in grow, not end factors")
        if not self.grow or not any(v != 0 for v in self.grow.values()):
            raise ModelError(f"{where}: an open-ended stage needs a growing case, e.g. "
                             "grow = {push = 1.0}")
        if not (_is_number(self.max_parameter) and self.max_parameter > 0):
            raise ModelError(f"{where}: max_parameter must be a positive finite number (the "
                             "largest stage parameter before the stage stops without a "
                             f"mechanism; default {MAX_PARAMETER:g}), got "
                             f"{self.max_parameter!r}")

    def factors_at(self, start: Mapping[str, float], t: float) -> dict[str, float]:
        """The factors at parameter ``t`` of the stage (``t`` in [0, 1] for a closed
        stage), from those at its start."""
        out = dict(start)
        if self.open_ended:
            for name, rate in self.grow.items():
                out[name] = start.get(name, 0.0) + t * rate
        else:
            for name, end in self.factors.items():
                s = start.get(name, 0.0)
                out[name] = s + t * (end - s)
        return out

    def label(self, index: int) -> str:
        return f"stage {index + 1}" + (f" ({self.name!r})" if self.name else "")


def as_stages(stages, cases: Sequence[str]) -> list[Stage]:
    """Stages from :class:`Stage` objects or mappings with the same fields, checked
    against the model's load cases; their numbers as Python floats (a numpy ``float32``
    computes in its own precision)."""
    if isinstance(stages, (Stage, Mapping)):
        stages = [stages]
    if isinstance(stages, (str, bytes)) or not isinstance(stages, Iterable):
        raise ModelError(f"stages: expected a list of Stage objects (or of mappings with "
                         f"their fields: name, factors, grow, until, max_parameter), got "
                         f"{stages!r:.60}")
    out = []
    for i, s in enumerate(stages):
        if isinstance(s, Mapping):
            unknown = set(s) - {"name", "factors", "grow", "until", "max_parameter"}
            if unknown:
                raise ModelError(f"stages[{i}]: unknown field {sorted(unknown)[0]!r}; a stage "
                                 "has name, factors, grow, until, max_parameter")
            s = Stage(**s)
        elif not isinstance(s, Stage):
            raise ModelError(f"stages[{i}]: expected a Stage or a mapping, got {s!r:.60}")
        s.check(cases, f"stages[{i}]" + (f" ({s.name!r})" if s.name else ""))
        out.append(replace(s, factors={k: float(v) for k, v in s.factors.items()},
                           grow={k: float(v) for k, v in s.grow.items()},
                           max_parameter=float(s.max_parameter)))
    if not out:
        raise ModelError("stages: empty; give at least one stage")
    for s in out[:-1]:
        if s.open_ended:
            raise ModelError(f"stages: {s.name or 'an open-ended stage'!r} is open-ended "
                             "(until = 'mechanism'), so it must be the last stage")
    return out


@dataclass(frozen=True)
class Monitor:
    """The displacement a load history is plotted against: component ``"u"`` or
    ``"v"`` of one node of ``body`` (``node``, a local index), or the mean over the
    body's nodes (``node=None``)."""

    body: str
    node: int | None = None
    component: str = "u"

    def label(self) -> str:
        where = f"node {self.node} of {self.body!r}" if self.node is not None else \
            f"mean of body {self.body!r}"
        return f"{self.component} ({where})"


@dataclass(frozen=True)
class HistoryEvent:
    """One event of a stage: at the stage parameter ``parameter`` (load factors
    ``factors``) ``pair`` changed: ``kind`` (an :class:`~contactlcp.contact.recovery.
    EventKind` value, or ``"stage start"``, ``"limit"``), ``text`` in words."""

    stage: int
    parameter: float
    factors: Mapping[str, float]
    pair: int
    kind: str
    text: str


@dataclass(repr=False)
class StageResult:
    """A stage as it ended. ``status``: ``"solved"`` (its end reached, every check of
    the end state passed), ``"mechanism"`` (a mechanism formed: for an open-ended stage
    that is its end, at ``limit``), ``"no_limit"`` (an open-ended stage reached
    ``max_parameter`` without one) or ``"failed"``. ``result`` the state at the end of
    the stage as a :class:`~contactlcp.analysis.ContactResult` (pair table, solution,
    checks); ``events`` what changed along it; ``curve`` per event the stage parameter,
    the factors and the monitored displacement."""

    stage: Stage
    index: int
    status: str
    message: str
    factors_start: dict[str, float]
    factors_end: dict[str, float]
    events: list[HistoryEvent]
    result: object | None = None
    #: open-ended stage: the stage parameter at collapse, and the factors there
    limit: float | None = None
    mechanism: object | None = None
    #: at every event: "parameter" (n,), "factors" {case: (n,)}, "displacement" (n,)
    #: the monitored displacement, "normal" and "tangential" {interface: (n,)} the
    #: resultants ΣN, ΣT of its pairs' forces
    curve: dict = field(default_factory=dict)
    steps: int = 0
    seconds: float = 0.0
    #: remarks on the stage (e.g. where the state jumped)
    notes: list[str] = field(default_factory=list)

    def __repr__(self) -> str:
        lam = f", load_factor={self.load_factor:.6g}" if self.load_factor is not None else ""
        return (f"StageResult({self.stage.label(self.index)!r}, status={self.status!r}, "
                f"events={len(self.events)}{lam})")

    def factor_changes(self) -> tuple[list[tuple[str, float, float]], list[tuple[str, float]]]:
        """``(changed, held)``: the cases whose factor the stage changed, as ``(case,
        start, end)``, then the others, as ``(case, factor)`` (in the order of
        ``factors_end``)."""
        start, end = self.factors_start, self.factors_end
        changed = [(c, start.get(c, 0.0), end[c]) for c in end if end[c] != start.get(c, 0.0)]
        moved = {c for c, _, _ in changed}
        return changed, [(c, end[c]) for c in end if c not in moved]

    def event_points(self) -> np.ndarray:
        """For every event of :attr:`events`, the index of its point on :attr:`curve`:
        the first point from the previous event's on with the same stage parameter
        (the events of one instant share the point recorded after them)."""
        t = np.asarray(self.curve.get("parameter", ()), float)
        out = np.zeros(len(self.events), int)
        k = 0
        for j, e in enumerate(self.events):
            while k < t.size - 1 and t[k] != e.parameter:
                k += 1
            out[j] = k
        return out

    @property
    def limit_reached(self) -> bool:
        """An open-ended stage (``until = "mechanism"``) that reached its collapse: the
        limit load it was run for (a planned end, not an alarm)."""
        return self.status == "mechanism" and self.stage.open_ended

    @property
    def load_factor(self) -> float | None:
        """``λ*`` of an open-ended stage with one growing case: that case's factor at
        collapse (else None)."""
        if self.limit is None or len(self.stage.grow) != 1:
            return None
        (name,) = self.stage.grow
        return float(self.factors_end[name])


@dataclass(repr=False)
class HistoryResult:
    """A staged solve: every stage's result, in order (a failed stage ends the
    history). ``status`` that of the last stage run, ``final`` its end state."""

    stages: list[StageResult]
    status: str
    message: str
    monitor: Monitor | None = None
    timings: dict[str, float] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    #: peak resident memory of the process during each phase of ``timings`` [MB]
    #: (:class:`~contactlcp.memory.PeakMemory`)
    memory: dict[str, float] = field(default_factory=dict)
    #: the ``[units]`` its files and figures are labelled with (empty: consistent units)
    units: dict = field(default_factory=dict)

    def __repr__(self) -> str:
        lines = [f"HistoryResult(status={self.status!r}, stages={len(self.stages)}, "
                 f"events={len(self.events)},", f"  message={self.message!r},"]
        if self.load_factor is not None:
            lines.append(f"  load_factor={self.load_factor:.6g},")
        lines += [f"  {s!r}," for s in self.stages]
        lines[-1] = lines[-1].rstrip(",") + ")"
        return "\n".join(lines)

    @property
    def success(self) -> bool:
        return self.status in ("solved", "mechanism") and all(
            s.status in ("solved", "mechanism", "no_limit") for s in self.stages)

    @property
    def limit_reached(self) -> bool:
        """The history ended as planned on the collapse of its open-ended last stage
        (:attr:`StageResult.limit_reached`): its answer is the limit load, ``λ*``."""
        return self.status == "mechanism" and bool(self.stages) and \
            self.stages[-1].limit_reached

    @property
    def final(self):
        """The :class:`~contactlcp.analysis.ContactResult` of the last stage's end."""
        for s in reversed(self.stages):
            if s.result is not None:
                return s.result
        return None

    @property
    def load_factor(self) -> float | None:
        return self.stages[-1].load_factor if self.stages else None

    @property
    def events(self) -> list[HistoryEvent]:
        return [e for s in self.stages for e in s.events]

    def curve(self) -> dict[str, np.ndarray]:
        """The whole history's curve: stage index, parameter, the factors and the
        monitored displacement at every event, concatenated over the stages."""
        keys = sorted({k for s in self.stages for k in s.curve.get("factors", {})})
        parts = [s for s in self.stages if s.curve]
        out = {"stage": np.concatenate([np.full(len(s.curve["parameter"]), s.index)
                                        for s in parts]) if parts else np.zeros(0, int),
               "parameter": np.concatenate([s.curve["parameter"] for s in parts])
               if parts else np.zeros(0),
               "displacement": np.concatenate([s.curve["displacement"] for s in parts])
               if parts else np.zeros(0)}
        for k in keys:
            out[k] = np.concatenate([s.curve["factors"].get(k, np.zeros(len(s.curve["parameter"])))
                                     for s in parts]) if parts else np.zeros(0)
        return out
