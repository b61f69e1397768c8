"""Running a study: every case solved, its outputs a row; the work shared where the cases
allow it.

Each case applies its values to a deep copy of the document
(:func:`~contactlcp.study.paths.apply`), builds the model
(:func:`contactlcp.io.model_file.build`) and solves it with the file's solver settings.
A bad value (a negative friction) is a row with status ``"error"`` and the message; a
mechanism or a failed solve is a row with that status. Nothing a case does stops the
study; an unexpected exception is retried once, then recorded as an error too.

Sharing. Cases are grouped by the values of their *geometry* parameters
(:meth:`~contactlcp.study.paths.Target.sharing`): within a group the geometry and the
stiffness are the same, so one :func:`~contactlcp.analysis.prepare` — the factorization
of the basic system and ``R`` — serves every case:

* a Coulomb coefficient alone (``interfaces.<name>.friction``, staying > 0): the pairs'
  coefficients are set and the LCP matrix is rebuilt from the same ``R`` and ``R_F``
  (:func:`~contactlcp.contact.formulation.contact_lcp`); nothing is read again;
* loads, load factors, Tresca limits, stages, solver options: the case's model is built
  (so its values are checked as in any run), its pairs must have the same geometry,
  kinds and links as the group's; new loads give a new ``R_F`` from the same
  factorization (``BasicSystem.with_loads``), and the LCP is rebuilt;
* anything else (a modulus, a thickness, a gap, a mesh) is a group of its own.

Where a case does not fit its group (a coefficient set to 0 removes the friction links,
so ``R`` changes), it is prepared on its own. The result equals the unshared solve of
the same case to round-off (tests/study/test_runner.py).

Executors. :func:`run_study` hands the groups to a ``map``-like callable (the builtin
``map`` runs them here, one after the other; :class:`contactlcp.study.cluster.DaskMap`
runs them on the workers of a Dask cluster): :func:`run_group` is a module-level function
of picklable arguments. With ``chunk`` a group of more cases is split (:func:`split`) so
that one big group (a friction sweep) keeps every worker busy; each chunk prepares once.
A work unit that fails as a whole (its worker lost too often, a result that cannot be
sent back) is a row per case with status ``"failed"`` and the error
(:func:`failed_rows`), never a crash.
"""

from __future__ import annotations

import builtins
import functools
import math
import signal
import time
import traceback
from dataclasses import dataclass, field, replace

import numpy as np

from contactlcp import fem
from contactlcp.analysis import PreparedModel
from contactlcp.contact.formulation import contact_lcp
from contactlcp.contact.interface import COULOMB, MAX_FRICTION
from contactlcp.contact.pairs import build_pairs, without_fixed_pairs
from contactlcp.contact.sanity import model_warnings
from contactlcp.errors import Interrupted, ModelError
from contactlcp.io.fields import is_finite
from contactlcp.io.model_file import ModelFile, build
from contactlcp.study.outputs import case_outputs
from contactlcp.study.paths import SHARE_GEOMETRY, Target, apply
from contactlcp.study.spec import Study

__all__ = ["Case", "Group", "StudyResult", "plan", "split", "run_group", "failed_rows",
           "run_study", "solve_case", "SHARE_MODES", "TASK_FAILED"]

#: how a case reused its group's prepared model (the ``shared`` column)
SHARE_MODES = ("no", "friction", "loads")

#: the status of the cases of a work unit that failed as a whole (:func:`failed_rows`)
TASK_FAILED = "failed"

#: the pair arrays that must be equal for two models to share R (the links and geometry)
_GEOMETRY = ("node_a", "node_b", "normal", "tangent", "g0", "kind", "length", "thickness",
             "interface", "b_nodes", "b_weights")


@dataclass
class Case:
    """One case: its ``index`` in the study and ``values`` {Target: value}."""

    index: int
    values: dict


@dataclass
class Group:
    """Cases that share a prepared model (the same geometry values ``key``); ``share``
    False: every case is prepared on its own."""

    key: tuple
    cases: list[Case]
    share: bool = True


@dataclass
class StudyResult:
    """``rows`` one per case, in case order (``case``, the parameters by path, then the
    outputs of :func:`~contactlcp.study.outputs.case_outputs`, ``shared``, ``seconds``,
    ``error``); ``study`` the :class:`~contactlcp.study.spec.Study`; ``seconds`` the
    wall time; ``groups`` how many prepared models were built."""

    study: Study
    rows: list[dict]
    seconds: float = 0.0
    groups: int = 0
    share: bool = True
    units: dict = field(default_factory=dict)
    title: str = ""
    source: str = ""
    #: the signal that stopped the study before every case ran ("SIGINT", "SIGTERM"), or
    #: None: ``rows`` then holds the cases finished until then
    interrupted: str | None = None

    @property
    def complete(self) -> bool:
        """Every case of the study ran."""
        return self.interrupted is None and len(self.rows) == len(self.study.cases)

    def counts(self) -> dict[str, int]:
        out: dict[str, int] = {}
        for r in self.rows:
            out[r["status"]] = out.get(r["status"], 0) + 1
        return out

    @property
    def failed(self) -> int:
        """Cases without a solved state (a mechanism counts: it is a result, but not a
        solved one; an open-ended stage that ends on its mechanism is solved)."""
        return sum(1 for r in self.rows if r["status"] not in ("solved",))


def plan(study: Study, share: bool = True) -> list[Group]:
    """The groups of :func:`run_group`: by the values of the geometry parameters (each
    case alone without ``share``), in the order of their first case."""
    groups: dict[tuple, Group] = {}
    for i in range(len(study.cases)):
        values = study.values(i)
        if share:
            key = tuple((t.canonical, repr(v)) for t, v in values.items()
                        if t.sharing() == SHARE_GEOMETRY)
        else:
            key = (i,)
        groups.setdefault(key, Group(key, [], share)).cases.append(Case(i, values))
    return list(groups.values())


def split(groups: list[Group], size: int) -> list[Group]:
    """``groups`` with every group of more than ``size`` cases cut into consecutive chunks
    of at most ``size`` (as even as can be; each chunk a :class:`Group` of its own, with
    the same key: it prepares its own model)."""
    out = []
    for g in groups:
        n = len(g.cases)
        parts = max(1, math.ceil(n / max(1, size)))
        bounds = [round(k * n / parts) for k in range(parts + 1)]
        out += [Group(g.key, g.cases[a:b], g.share) for a, b in zip(bounds, bounds[1:])]
    return out


def _parameters(case: Case) -> dict:
    return {t.path: _number(v) for t, v in case.values.items()}


def failed_rows(group: Group, error: BaseException | str) -> list[dict]:
    """The rows of a work unit that failed as a whole (after its retry): status
    :data:`TASK_FAILED`, ``error`` the exception's type and text."""
    text = error if isinstance(error, str) else f"{type(error).__name__}: {error}"
    return [{"case": c.index, **_parameters(c), "status": TASK_FAILED,
             "message": "the case's task failed as a whole (after one retry): see error",
             "shared": "no", "error": text, "seconds": None} for c in group.cases]


# -- sharing -----------------------------------------------------------------------------

def _same_links(a, b) -> bool:
    for name in _GEOMETRY:
        x, y = getattr(a, name), getattr(b, name)
        if (x is None) != (y is None) or (x is not None and not np.array_equal(x, y)):
            return False
    return True


def _with_friction(prep: PreparedModel, changes: dict[int, float]) -> PreparedModel:
    """``prep`` with interface ``k``'s Coulomb pairs at coefficient ``changes[k]``: the
    same R, R_F and factorization, the LCP rebuilt."""
    def patched(pairs):
        f = pairs.friction.copy()
        for k, value in changes.items():
            f[(pairs.interface == k) & (pairs.kind == COULOMB)] = value
        return replace(pairs, friction=f)

    pairs = patched(prep.pairs)
    basic = replace(prep.basic, pairs=pairs)
    interfaces = [replace(iface, friction=changes[k]) if k in changes else iface
                  for k, iface in enumerate(prep.interfaces)]
    return replace(prep, interfaces=interfaces, pairs=pairs, basic=basic,
                   lcp=contact_lcp(basic.R, basic.R_F, pairs),
                   all_pairs=None if prep.all_pairs is None else patched(prep.all_pairs))


def _shared_prepare(base: PreparedModel, mf: ModelFile) -> PreparedModel | None:
    """``mf``'s model prepared on ``base``'s factorization, or None where its links,
    geometry or supported DOFs differ (then it is prepared on its own)."""
    model, cm = mf.model, mf.contact_model
    system0 = base.system
    dofs = system0.dofs
    if fem.number_dofs(model).n_dofs != dofs.n_dofs:
        return None
    all_pairs = build_pairs(model, dofs, cm.interfaces)
    pairs, notes = without_fixed_pairs(all_pairs, system0)
    if not _same_links(pairs, base.pairs):
        return None
    f = fem.load_vector(model, dofs, cm.case)
    fixed, values = fem.constraints(model, dofs, cm.case)
    if not np.array_equal(fixed, system0.fixed):
        return None
    basic = replace(base.basic, pairs=pairs)
    if not (np.array_equal(f, system0.f) and np.array_equal(values, system0.values)):
        basic = basic.with_loads(f, values)
    system = replace(basic.system, model=model, case=fem.combination(model, cm.case))
    basic = replace(basic, system=system)
    return replace(base, model=model, interfaces=list(cm.interfaces), system=system,
                   pairs=pairs, basic=basic, lcp=contact_lcp(basic.R, basic.R_F, pairs),
                   notes=notes, warnings=list(pairs.warnings) + model_warnings(system),
                   all_pairs=all_pairs, case=cm.case, stages=cm.stages, monitor=cm.monitor)


def _friction_only(case: Case, mf: ModelFile) -> dict[int, float] | None:
    """``{interface index: f}`` when every non-geometry value of ``case`` is a Coulomb
    coefficient in (0, MAX_FRICTION] of an interface that is Coulomb in ``mf`` (the
    group's model), else None."""
    out = {}
    for t, v in case.values.items():
        if t.sharing() == SHARE_GEOMETRY:
            continue
        if not t.is_friction() or not is_finite(v) or not 0.0 < float(v) <= MAX_FRICTION:
            return None
        k = t.parts[1]
        if mf.contact_model.interfaces[k].kind != COULOMB:
            return None
        out[k] = float(v)
    return out


class _Base:
    """A group's prepared model, made on first use (or the error it raised)."""

    def __init__(self, doc: dict, file: str, case: Case):
        self.doc, self.file, self.case = doc, file, case
        self.mf: ModelFile | None = None
        self.prep: PreparedModel | None = None
        self.error: ModelError | None = None

    def get(self) -> tuple[ModelFile, PreparedModel]:
        if self.error is not None:
            raise self.error
        if self.mf is None:
            geometry = {t: v for t, v in self.case.values.items()
                        if t.sharing() == SHARE_GEOMETRY}
            try:
                mf = build(apply(self.doc, geometry), self.file)
                self.prep = mf.prepare()
                self.mf = mf
            except ModelError as e:
                self.error = e
                raise
        return self.mf, self.prep


def solve_case(doc: dict, file: str, case: Case, base: _Base | None = None,
               algorithm: str | None = None, max_steps: int | None = None):
    """``(result, shared)``: the result of one case (``contactlcp.solve`` of its model, or
    on ``base``'s prepared model) and how it was shared (:data:`SHARE_MODES`)."""
    shared, mf = "no", None
    if base is not None:
        base_mf, base_prep = base.get()
        changes = _friction_only(case, base_mf)
        if changes is not None:
            mf = replace(base_mf, _prepared=_with_friction(base_prep, changes))
            shared = "friction"
        else:
            mf = build(apply(doc, case.values), file)
            prep = _shared_prepare(base_prep, mf)
            if prep is not None:
                mf._prepared = prep
                shared = "loads"
    if mf is None:
        mf = build(apply(doc, case.values), file)
    options = {k: v for k, v in (("algorithm", algorithm), ("max_steps", max_steps))
               if v is not None}
    return mf.solve(**options), shared


def _number(v):
    """A value for a row: floats as floats, numpy scalars as Python ones."""
    if isinstance(v, np.generic):
        return v.item()
    return v


def run_group(doc: dict, file: str, group: Group, algorithm: str | None = None,
              max_steps: int | None = None, open_ended: bool = False,
              progress=None, sink: list | None = None) -> list[dict]:
    """The rows of a group's cases (see :func:`run_study`). ``progress(case index)`` is
    called after each case; each row is also appended to ``sink`` when given (in this
    process: the cases finished before an interrupt are kept)."""
    base = _Base(doc, file, group.cases[0]) if group.share else None
    rows = []
    for case in group.cases:
        row = {"case": case.index, **_parameters(case)}
        t0 = time.perf_counter()
        for attempt in (1, 2):
            try:
                result, shared = solve_case(doc, file, case, base, algorithm, max_steps)
                row.update({k: _number(v) for k, v in case_outputs(result, open_ended).items()})
                row["shared"] = shared
                row["error"] = ""
                break
            except ModelError as e:            # bad input: the same every time
                row.update({"status": "error", "shared": "no", "error": str(e)})
                break
            except Exception as e:             # noqa: BLE001 — a case never stops a study
                if attempt == 2:
                    where = traceback.extract_tb(e.__traceback__)[-1]
                    row.update({"status": "error", "shared": "no",
                                "error": f"internal error: {type(e).__name__}: {e} "
                                         f"({where.filename.rsplit('/', 1)[-1]}:{where.lineno})"})
        row["seconds"] = time.perf_counter() - t0
        rows.append(row)
        if sink is not None:
            sink.append(row)
        if progress is not None:
            progress(case.index)
    return rows


def _open_ended(doc: dict) -> bool:
    stages = doc.get("stages")
    return isinstance(stages, list) and any(isinstance(s, dict) and "until" in s
                                            for s in stages)


def run_study(doc: dict, file: str, study: Study, *, share: bool = True, map=map,
              chunk: int | None = None, algorithm: str | None = None,
              max_steps: int | None = None, progress=None) -> StudyResult:
    """Solve every case of ``study`` on ``doc`` (the parsed model file ``file``). The
    groups of :func:`plan` (cut into chunks of at most ``chunk`` cases, :func:`split`) go
    to ``map(function, groups)``, which returns the rows of each (the builtin runs them
    in turn; a distributed executor's ``map`` may run them anywhere: the function is a
    ``functools.partial`` of :func:`run_group`). ``progress(case index)`` after each case,
    where the case runs (give it for serial runs; an executor reports its own)."""
    t0 = time.perf_counter()
    groups = plan(study, share)
    if chunk is not None:
        groups = split(groups, chunk)
    here = map is builtins.map              # the cases run in this process, in turn
    rows: list[dict] = []
    work = functools.partial(run_group, doc, file, algorithm=algorithm,
                             max_steps=max_steps, open_ended=_open_ended(doc),
                             progress=progress, sink=rows if here else None)
    interrupted = None
    try:
        for done in map(work, groups):   # an executor may give the groups in any order
            if not here:
                rows += done
    except (KeyboardInterrupt, Interrupted) as exc:  # the finished cases are kept
        interrupted = signal.Signals(getattr(exc, "signum", signal.SIGINT)).name
    rows.sort(key=lambda r: r["case"])
    units = doc.get("units") if isinstance(doc.get("units"), dict) else {}
    title = doc.get("title") if isinstance(doc.get("title"), str) else ""
    return StudyResult(study, rows, time.perf_counter() - t0, len(groups), share,
                       {k: v for k, v in units.items() if k != "note"}, title, file,
                       interrupted=interrupted)


def is_missing(v) -> bool:
    return v is None or (isinstance(v, float) and math.isnan(v))
