"""The files of a study: ``study.csv`` (one row per case: ``case``, the parameters by
path, then the outputs) and ``study.json`` (the study, the counts per status, the
statistics of every output; for a sampled study the exceedance probabilities).

Headers carry the units of the model file's ``[units]`` (:func:`contactlcp.io.units.label`:
``base: sum N [N]``; nothing in consistent units). Floats are written with ``repr``; a
value that does not exist (the resultants of a case without a solved state) is an empty
cell in CSV, ``null`` in JSON.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np

from contactlcp.io.units import label, units_of
from contactlcp.study.outputs import QUANTITY
from contactlcp.study.runner import StudyResult

__all__ = ["columns", "header", "write_csv", "summary", "write_json", "numeric_outputs",
           "STUDY_FILES", "PARAMETER_QUANTITY"]

STUDY_FILES = ("study.csv", "study.json")
#: the unit kind of a parameter by its last key
PARAMETER_QUANTITY = {"E": "stress", "pressure": "stress", "shear": "stress",
                      "tresca": "stress", "fx": "force", "fy": "force", "thickness": "length",
                      "gap": "length", "value": "length", "match_tol": None}
_TAIL = ("status", "shared", "seconds", "checks", "message", "error")


def columns(result: StudyResult) -> list[str]:
    """``case``, the parameters, the outputs in the order first met, then ``shared``,
    ``seconds``, ``checks``, ``message``, ``error``."""
    params = [p.path for p in result.study.parameters]
    head = ["case"] + params + ["status"]
    seen = dict.fromkeys(head)
    for r in result.rows:
        for k in r:
            if k not in seen and k not in _TAIL:
                seen[k] = None
    return list(seen) + [k for k in _TAIL[1:]]


def header(key: str, result: StudyResult) -> str:
    """A column's header with its unit: ``base: sum N [N]``, ``materials.soil.E [Pa]``."""
    units = units_of(result.units)
    params = {p.path: p for p in result.study.parameters}
    if key in params:
        kind = PARAMETER_QUANTITY.get(params[key].target.key)
    else:
        kind = QUANTITY.get(key.rsplit(": ", 1)[-1])
    if key == "seconds":
        return "seconds [s]"
    return key + (label(units.get(kind, "")) if kind else "")


def _cell(v):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return ""
    if isinstance(v, float):
        return repr(v)
    return v


def write_csv(result: StudyResult, path) -> Path:
    path = Path(path)
    cols = columns(result)
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow([header(c, result) for c in cols])
        for r in result.rows:
            w.writerow([_cell(r.get(c)) for c in cols])
    return path


def numeric_outputs(result: StudyResult) -> list[str]:
    """The outputs with a number in some row (not the parameters, not ``case``,
    ``seconds``)."""
    params = {p.path for p in result.study.parameters}
    out = []
    for c in columns(result):
        if c in params or c in ("case", "seconds", "steps"):
            continue
        vals = [r.get(c) for r in result.rows]
        if any(isinstance(v, (int, float)) and not isinstance(v, bool) for v in vals):
            out.append(c)
    return out


def _values(result: StudyResult, key: str) -> np.ndarray:
    return np.array([float(v) for v in (r.get(key) for r in result.rows)
                     if isinstance(v, (int, float)) and not isinstance(v, bool)
                     and math.isfinite(v)])


def summary(result: StudyResult, **extra) -> dict:
    """The study as a JSON-ready dict."""
    s = result.study
    stats = {}
    for key in numeric_outputs(result):
        v = _values(result, key)
        if v.size:
            stats[header(key, result)] = _stats(v)
    out = {
        "source": result.source, "title": result.title,
        "units": units_of(result.units)["system"],
        # an interrupted study keeps its finished cases: "complete" says whether that is all
        "complete": result.complete, "cases_planned": len(s.cases),
        "interrupted": result.interrupted,
        "cases": len(result.rows), "status": result.counts(),
        "cases_without_solution": result.failed,
        "parameters": [{"path": p.path, "resolved": p.target.canonical,
                        "in_file": p.target.current, "sharing": p.target.sharing(),
                        "values": len(p.values),
                        **({"sampling": p.sampling} if p.sampled else
                           {"min": _min(p.values), "max": _max(p.values)})}
                       for p in s.parameters],
        "combination": "zip" if s.zip else "grid",
        "shared": result.share, "prepared_models": result.groups,
        "seconds": result.seconds,
        "seconds_per_case": result.seconds / max(1, len(result.rows)),
        "outputs": stats,
    }
    if s.sampled:
        out["probabilities"] = probabilities(result)
    errors = {}
    for r in result.rows:
        if r.get("error"):
            errors.setdefault(r["error"], []).append(r["case"])
    out["errors"] = [{"error": e, "cases": c} for e, c in errors.items()]
    out.update(extra)
    return out


def _stats(v: np.ndarray) -> dict:
    """``cases``, ``min``, ``mean``, ``max``, ``std`` of finite values ``v``, finite too:
    the mean and the spread are taken on ``v`` divided by a power of two near ``max|v|``
    (exact), so values near the floating-point limit (a load factor of 1e300) do not
    overflow in their sum or their squares."""
    big = float(np.abs(v).max())
    scale = math.ldexp(1.0, math.frexp(big)[1] - 1) if big > 0 else 1.0
    u = v / scale
    return {"cases": int(v.size), "min": float(v.min()), "mean": float(u.mean()) * scale,
            "max": float(v.max()), "std": float(u.std()) * scale}


def _min(values):
    nums = [v for v in values if isinstance(v, (int, float)) and not isinstance(v, bool)]
    return min(nums) if nums else None


def _max(values):
    nums = [v for v in values if isinstance(v, (int, float)) and not isinstance(v, bool)]
    return max(nums) if nums else None


def probabilities(result: StudyResult) -> dict:
    """Of a sampled study, the fraction of all cases: ``mechanism`` (the loads cannot be
    carried), and per interface ``<name>: sliding`` (mobilised friction >= 1 - 1e-9, or a
    mechanism) and ``<name>: lifting`` (some pair open)."""
    n = len(result.rows)
    if not n:
        return {}
    out = {"mechanism": sum(r["status"] == "mechanism" for r in result.rows) / n,
           "error": sum(r["status"] == "error" for r in result.rows) / n}
    names = [c[:-len(": open")] for c in columns(result) if c.endswith(": open")]
    for name in names:
        mob = [r.get(f"{name}: mobilised friction") for r in result.rows]
        out[f"{name}: sliding"] = sum(
            1 for r, m in zip(result.rows, mob)
            if r["status"] == "mechanism" or (isinstance(m, float) and m >= 1 - 1e-9)) / n
        out[f"{name}: lifting"] = sum(1 for r in result.rows
                                      if (r.get(f"{name}: open") or 0) > 0) / n
    return out


def write_json(result: StudyResult, path, **extra) -> Path:
    path = Path(path)
    path.write_text(json.dumps(summary(result, **extra), indent=2, allow_nan=False,
                               default=float) + "\n")
    return path
