"""A seeded, bounded campaign over the Python API (issue 27): random arguments, good and
bad, to ``contactlcp.solve`` on a model and on its prepared form, single-shot and staged.
After every call:

* the call returned a result whose status is one of the documented ones, or raised
  ``ModelError`` naming the argument; never another exception;
* a result holds no writable array of the prepared model, and the prepared model solves
  again to the same numbers, bit for bit (nothing the call did changed it);
* every number of a solved result is finite, and a staged result is "solved" only when
  every stage ran to its end.

``CAMPAIGN_RUNS`` (default 40) and ``CAMPAIGN_SEED`` (default 27) choose the size and the
draw; a failing run prints its arguments.
"""

from __future__ import annotations

import os

import numpy as np
import pytest

import contactlcp as cl
from contactlcp import fem
from contactlcp.errors import ModelError
from contactlcp.stages import HistoryResult, Stage

RUNS = int(os.environ.get("CAMPAIGN_RUNS", "40"))
SEED = int(os.environ.get("CAMPAIGN_SEED", "27"))
STATUSES = {"solved", "mechanism", "failed", "max_steps"}


def blocks(staged: bool) -> cl.ContactModel:
    """A block (2 m × 1 m, E 30 GPa) resting unsupported on a fixed one, friction 0.5,
    a pressure on its top (case ``press``) and a shear (case ``push``); units N, m, Pa."""
    model = fem.Model()
    mat = fem.Material(E=30e9, nu=0.2)
    model.add(fem.continuum("lower", fem.rectangle(-0.5, 2.5, -1.0, 0.0, 6, 2), mat,
                            plane="strain"))
    model.add(fem.continuum("upper", fem.rectangle(0.0, 2.0, 0.0, 1.0, 4, 2), mat,
                            plane="strain"))
    model.fix("lower", "bottom", "uv")
    model.add_load(fem.EdgeLoad("upper", "top", pressure=5e5), "press")
    model.add_load(fem.EdgeLoad("upper", "top", shear=-1e5), "push")
    top = fem.selection.nodes_in_box(model.body("lower"), xmin=0.0, xmax=2.0, ymin=-1e-9)
    joint = cl.Interface("joint", "upper", "bottom", "lower", top, friction=0.5)
    stages = ([Stage("press", {"press": 1.0}), Stage("push", {"push": 1.0})]
              if staged else None)
    return cl.ContactModel(model, [joint], stages=stages)


#: values drawn for each argument: (good ones, the misuse seen by users)
POOL = {
    "algorithm": (["compression", "load"], ["Load", "", None, 3]),
    "max_steps": ([None, 1, 2, 50, 10_000, np.int64(40)], [0, -3, "5", 2.5, True,
                                                           float("nan")]),
    "confirm": ([True, False], ["yes", None]),
    "case": ([None, {"press": 1.0}, {"press": 1.0, "push": 0.5},
              {"press": np.float32(1.0)}], [{"nope": 1.0}, {"press": "1"},
                                            {"press": float("inf")}, 5]),
    "stages": ([None, [Stage("p", {"press": 1.0})],
                [Stage("p", {"press": 1.0}), Stage("q", {"push": 1.0})],
                [Stage("p", {"press": 1.0}), Stage("up", grow={"push": 1.0},
                                                   until="mechanism")]],
               [[], 5, "stage", [Stage("p", {"nope": 1.0})]]),
}


def draw(k: int) -> tuple[bool, bool, dict]:
    rng = np.random.default_rng([SEED, k])
    staged = bool(rng.random() < 0.4)
    prepared = bool(rng.random() < 0.5)
    kwargs = {}
    for name, (good, bad) in POOL.items():
        if rng.random() < 0.45:
            values = bad if rng.random() < 0.2 else good
            kwargs[name] = values[int(rng.integers(len(values)))]
    return staged, prepared, kwargs


_BASE = {}


def baseline(staged: bool):
    """The prepared model and its result, once per kind."""
    if staged not in _BASE:
        prep = cl.prepare(blocks(staged))
        _BASE[staged] = (prep, numbers(cl.solve(prep)))
    return _BASE[staged]


def numbers(res) -> list[np.ndarray]:
    """The numbers that say what a result is (forces, displacements, load factors)."""
    states = [s.result for s in res.stages] if isinstance(res, HistoryResult) else [res]
    out = []
    for r in states:
        if r is not None and r.table is not None:
            out += [np.array(r.table.x_n), np.array(r.table.x_t), np.array(r.solution.u)]
    if isinstance(res, HistoryResult):
        out.append(np.array([s.parameter if hasattr(s, "parameter") else 0.0
                             for s in res.stages], float))
    return out


def writable_arrays(obj, seen=None, depth=0) -> list[str]:
    """Writable numpy arrays reachable from a result's internals (a few levels deep)."""
    seen = set() if seen is None else seen
    if id(obj) in seen or depth > 4:
        return []
    seen.add(id(obj))
    if isinstance(obj, np.ndarray):
        return [f"{obj.shape}"] if obj.flags.writeable and obj.size > 1 else []
    out = []
    fields = getattr(obj, "__dataclass_fields__", None)
    if fields:
        for name in fields:
            out += [f"{name}.{w}" for w in writable_arrays(getattr(obj, name, None), seen,
                                                          depth + 1)]
    return out


@pytest.mark.parametrize("k", range(RUNS))
def test_api_campaign(k):
    staged, prepared, kwargs = draw(k)
    prep, reference = baseline(staged)
    target = prep if prepared else blocks(staged)
    said = f"staged={staged} prepared={prepared} {kwargs}"
    try:
        res = cl.solve(target, **kwargs)
    except ModelError as e:
        text = str(e)
        named = [n for n in kwargs if n.replace("_", " ") in text or n in text] + [
            w for w in ("stage", "case", "factor", "prepare") if w in text]
        assert named, f"{said}: ModelError names no argument: {text}"
    else:
        assert res.status in STATUSES, said
        if isinstance(res, HistoryResult):
            ran = all(s.status in ("solved", "mechanism") for s in res.stages)
            if res.status == "solved":
                assert ran, f"{said}: 'solved' with stages {[s.status for s in res.stages]}"
        if res.status == "solved":
            assert all(np.all(np.isfinite(v)) for v in numbers(res)), said
        internals = getattr(res, "internals", None)
        if internals is not None:
            shared = writable_arrays(internals.lcp) + writable_arrays(internals.basic)
            assert not shared, f"{said}: writable arrays in the result: {shared[:5]}"
    again = numbers(cl.solve(prep))          # the prepared model is as it was
    assert len(again) == len(reference), said
    assert all(np.array_equal(a, b) for a, b in zip(again, reference)), said
