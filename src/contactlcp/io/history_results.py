"""Result files of a load history (:class:`~contactlcp.stages.HistoryResult`).

``contactlcp solve --out`` on a staged model writes:

* ``summary.json``: the history's status and message, the monitored displacement, and
  per stage its end state (:func:`stage_record`: status, message, factors at its start
  and end, the number of events, ``λ*``, the limit parameter, the mechanism, the pair
  counts, the checks, the resultants ``ΣN``, ``ΣT`` of every interface, the monitored
  displacement at its end), plus every event (stage, ``t``, factors, pair, kind, text);
* ``contact.csv``, ``nodes.csv``, ``result.vtu``: the final state, as for a single-shot
  solve (:mod:`contactlcp.io.results`);
* ``history.csv``: one row per point of the history's curve (the start of every stage
  and every event after it): stage, stage parameter ``t``, every case's factor, the
  monitored displacement, the resultants ``ΣN``, ``ΣT`` of every interface and the
  number of pair changes there;
* with ``all_stages``: ``contact_stage<k>.csv``, the pair table at the end of stage
  ``k`` (numbered from 1 as in the stage labels).

Stages are numbered from 1 in every file (``"stage": 1`` is ``stage 1``), as they are
printed. Units, number format and the output folder as in :mod:`contactlcp.io.results`.
Nothing here prints.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from contactlcp.contact.reactions import reactions as reaction_groups
from contactlcp.contact.resultants import ROUND_OFF
from contactlcp.contact.sanity import largest_displacement
from contactlcp.io.units import label
from contactlcp.io.results import (_finite, of_result, _write_csv, extremes, mechanism_record,
                                   units_of, write_contact_csv, write_interfaces_csv,
                                   solution_steps, write_outputs)

__all__ = ["stage_record", "interface_resultants", "round_off", "HISTORY_DIGITS", "event_record",
           "history_summary", "history_columns",
           "history_records", "write_history_csv", "write_history_all",
           "stage_contact_name", "HISTORY_CSV"]

HISTORY_CSV = "history.csv"


def stage_contact_name(number: int) -> str:
    """The per-stage contact file of stage ``number`` (from 1): ``contact_stage1.csv``."""
    return f"contact_stage{number}.csv"


def _monitor_record(monitor) -> dict | None:
    if monitor is None:
        return None
    return {"body": monitor.body, "node": monitor.node, "component": monitor.component,
            "label": monitor.label()}


def stage_record(stage, floors: dict | None = None) -> dict:
    """One stage of ``summary.json`` (a :class:`~contactlcp.stages.StageResult`).

    ``stage`` its number (from 1), ``name``, ``label``, ``open_ended``, ``status``
    (solved / mechanism / no_limit / failed), ``message``, ``factors_start``,
    ``factors_end``, ``events`` (the number of pair changes), ``steps`` (the events of the
    evolution: instants at which something changed), ``load_factor`` (``λ*`` of an
    open-ended stage with one growing case), ``limit`` (the stage parameter at a
    mechanism), ``mechanism`` (or None), ``displacement`` (the monitored displacement at
    its end) and, from the state at its end: ``state_status`` (that state's own status:
    ``failed`` when it fails a check), ``checks_pass``, ``checks``, ``zones`` (stick /
    slip / open counts), ``interfaces`` (per interface ``N = Σ x_n``, ``T = Σ x_t``
    at its end, :func:`interface_resultants`), ``extremes``, ``max_displacement``,
    ``reactions`` (:func:`contactlcp.contact.reactions.reactions`)."""
    s = stage.stage
    disp = stage.curve.get("displacement", np.zeros(0))
    out = {
        "stage": stage.index + 1, "name": s.name, "label": s.label(stage.index),
        "open_ended": s.open_ended, "status": stage.status, "message": stage.message,
        "factors_start": dict(stage.factors_start), "factors_end": dict(stage.factors_end),
        "events": len(stage.events), "steps": int(stage.steps),
        "load_factor": stage.load_factor, "limit": stage.limit,
        "mechanism": (mechanism_record(stage.mechanism) if stage.mechanism is not None
                      else None),
        "displacement": float(disp[-1]) if len(disp) else None,
        "interfaces": interface_resultants(stage, floors),
        "seconds": stage.seconds,
    }
    if s.open_ended:
        out["grow"] = dict(s.grow)
        out["max_parameter"] = s.max_parameter
    res = stage.result
    if res is not None:
        out["state_status"] = res.status
        out["checks_pass"] = res.checks_pass
        out["checks"] = dict(res.checks)
        if res.table is not None:
            out["zones"] = res.table.counts()
            out["extremes"] = extremes(res)
        if res.solution is not None:
            out["max_displacement"] = largest_displacement(res.solution)
            out["reactions"] = reaction_groups(res)
    return out


def interface_resultants(stage, floors: dict | None = None) -> dict[str, dict[str, float]]:
    """``{interface: {"N": ΣN, "T": ΣT}}`` at the end of a stage (the last point of its
    curve: ``ΣN`` of the normal forces, > 0 compression, ``ΣT`` of the tangential forces
    on side A along ``t``); a value within ``floors[interface]`` (:func:`round_off`) is
    0."""
    c = stage.curve
    floors = floors or {}

    def rep(v, name):
        return 0.0 if abs(v) <= floors.get(name, 0.0) else float(v)

    return {name: {"N": rep(n[-1], name), "T": rep(c["tangential"][name][-1], name)}
            for name, n in c.get("normal", {}).items() if len(n)}


def round_off(history) -> dict[str, float]:
    """``{interface: floor}``: a curve's ``ΣN`` or ``ΣT`` within
    :data:`~contactlcp.contact.resultants.ROUND_OFF` of the interface's largest |ΣN|,
    |ΣT| along the whole history is round-off (9e-12 N of a base that carries 148 800 N),
    written as 0 in history.csv, summary.json and the report's stage table."""
    out: dict[str, float] = {}
    for s in history.stages:
        for key in ("normal", "tangential"):
            for name, v in s.curve.get(key, {}).items():
                v = np.asarray(v, float)
                big = float(np.nanmax(np.abs(v), initial=0.0)) if v.size else 0.0
                out[name] = max(out.get(name, 0.0), ROUND_OFF * big)
    return out


#: significant digits of history.csv: the event instants are found to about 1e-12
#: relative, the digits beyond are round-off (1.0000000000000004 is 1)
HISTORY_DIGITS = 12


def _digits(v: float) -> float:
    return float(f"{v:.{HISTORY_DIGITS}g}")


def event_record(event) -> dict:
    """One event of ``summary.json``: ``stage`` (from 1), ``t`` (the stage parameter),
    ``factors``, ``pair``, ``kind``, ``text``."""
    return {"stage": event.stage + 1, "t": event.parameter, "factors": dict(event.factors),
            "pair": int(event.pair), "kind": str(event.kind), "text": event.text}


def history_summary(history, units: dict | None = None, **extra) -> dict:
    """What ``summary.json`` holds for a load history: ``extra`` first, then
    ``analysis: "load history"``, status, message, success, ``load_factor`` (``λ*`` of
    the last stage), ``monitor``, timings [s], ``memory`` (peak resident memory per phase
    [MB]), ``stages`` (:func:`stage_record`), ``events``
    (:func:`event_record`), warnings, notes, units."""
    out = dict(extra)
    floors = round_off(history)
    out.update({
        "analysis": "load history", "status": history.status, "message": history.message,
        "success": history.success, "load_factor": history.load_factor,
        "monitor": _monitor_record(history.monitor), "timings": dict(history.timings),
        "memory": dict(history.memory),
        "stages": [stage_record(s, floors) for s in history.stages],
        "events": [event_record(e) for e in history.events],
        "warnings": list(history.warnings), "notes": list(history.notes),
        "units": units_of(of_result(history, units)),
    })
    return _finite(out)


def _cases(history) -> list[str]:
    return sorted({c for s in history.stages for c in s.curve.get("factors", {})})


def _interfaces(history) -> list[str]:
    return list(dict.fromkeys(n for s in history.stages for n in s.curve.get("normal", {})))


def history_columns(history, units: dict | None = None) -> list[str]:
    """Headers of ``history.csv``: ``stage``, ``t``, ``factor <case>`` for every case
    (sorted by name), ``displacement [<length>]`` (the monitor, named in
    ``summary.json``), ``N <interface> [<force>]`` and ``T <interface> [<force>]`` (the
    resultants ``ΣN``, ``ΣT`` of every interface), ``events``."""
    u = units_of(of_result(history, units))
    L, F = u["length"], u["force"]
    return (["stage", "t"] + [f"factor {c}" for c in _cases(history)]
            + [f"displacement{label(L)}"]
            + [f"{k} {name}{label(F)}" for name in _interfaces(history) for k in ("N", "T")]
            + ["events"])


def history_records(history) -> list[list]:
    """Rows of ``history.csv``, one per curve point (``HistoryResult.curve()`` in
    order): stage number (from 1), stage parameter, the factors, the monitored
    displacement, ``ΣN`` and ``ΣT`` of every interface, the number of pair changes at
    that point. Numbers with :data:`HISTORY_DIGITS` significant digits, round-off of
    ``ΣN`` and ``ΣT`` 0 (:func:`round_off`)."""
    cases, names = _cases(history), _interfaces(history)
    floors = round_off(history)
    rows = []
    for s in history.stages:
        c = s.curve
        if not c:
            continue
        t = c["parameter"]
        changes = np.bincount(s.event_points(), minlength=len(t)) if s.events else \
            np.zeros(len(t), int)
        for k in range(len(t)):
            f = [_digits(c["factors"][n][k]) if n in c["factors"] else 0.0 for n in cases]
            nt = [(0.0 if abs(c[key][name][k]) <= floors.get(name, 0.0)
                   else _digits(c[key][name][k])) if name in c.get(key, {}) else None
                  for name in names for key in ("normal", "tangential")]
            rows.append([s.index + 1, _digits(t[k]), *f, _digits(c["displacement"][k]),
                         *nt, int(changes[k])])
    return rows


def write_history_csv(history, path, units: dict | None = None) -> Path:
    """``history.csv`` (see :func:`history_columns`, :func:`history_records`)."""
    return _write_csv(path, history_columns(history, units), history_records(history))


def write_history_all(history, out_dir, units: dict | None = None, figures=None,
                      all_stages: bool = False, **extra) -> list[Path]:
    """Every file of a load history into ``out_dir`` (created if needed), through
    :func:`~contactlcp.io.results.write_outputs` (an earlier run's files removed first,
    ``summary.json`` last with the list of files): ``history.csv``; of the final state
    ``contact.csv`` and ``interfaces.csv`` (with a pair table), ``reactions.csv``,
    ``nodes.csv``, ``beam_forces.csv`` (frames) and ``result.vtu`` (with a displacement
    field); with ``all_stages`` ``contact_stage<k>.csv`` for every stage
    with a pair table; then ``figures(out_dir)`` if given (e.g.
    :func:`contactlcp.post.save_history_figures`). ``extra`` goes into the summary.
    Returns the paths written, ``summary.json`` first."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    final = history.final
    steps = [lambda d: write_history_csv(history, d / HISTORY_CSV, units)]
    if final is not None and final.table is not None and final.pairs.m:
        steps.append(lambda d: write_contact_csv(final, d / "contact.csv", units))
        steps.append(lambda d: write_interfaces_csv(final, d / "interfaces.csv", units))
    if final is not None and final.solution is not None:
        steps += solution_steps(final, units)
    if all_stages:
        for s in history.stages:
            if s.result is not None and s.result.table is not None and s.result.pairs.m:
                steps.append(lambda d, s=s: write_contact_csv(
                    s.result, d / stage_contact_name(s.index + 1), units))
    if figures is not None:
        steps.append(figures)
    return write_outputs(out, steps, history_summary(history, units, **extra))
