"""Verification cases that run the bundled model files (the seed's examples 5 and 6).

The seed's examples 5 and 6 (``docs/method.md`` §8) survived extraction without their
geometry; ``examples/plate_on_plate.toml``, ``examples/plate_on_plate_too_large.toml`` and
``examples/retaining_wall.toml`` choose one and document it in their comments. The
references here are hand calculations of statics from that geometry, written out in
each case; they do not read the model, so a file that drifts from its comments fails.

Signs (method.md §2): on both interfaces side A is the upper body, the normal is
``n = (0, 1)`` (from B up into A) and ``t = (1, 0)``; ``x_n > 0`` presses, ``x_t`` is
the friction force on the upper body along +x. Units N, m, Pa, per metre of thickness.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from contactlcp import fem
from contactlcp.algorithms import ALGORITHMS as _REGISTRY
from contactlcp.verify.common import Row, example_file, solved

__all__ = ["case_plate_on_plate", "case_retaining_wall", "EXTRA_CASES"]

#: every registered algorithm; the first is the reference the others are compared with
ALGORITHMS = tuple(_REGISTRY)


def _agreement_rows(case: str, results: dict) -> list:
    """Every algorithm against the first: normal forces and pair states."""
    ref_name = ALGORITHMS[0]
    ref = results[ref_name]
    rows = []
    for alg in ALGORITHMS[1:]:
        rows.append(Row(case, f"max |x_n, {alg} − x_n, {ref_name}| / max x_n", 0.0,
                        _agreement(ref, results[alg]), 1e-6, "absolute"))
        rows.append(Row(case, f"pairs with the same state ({alg}, {ref_name})",
                        float(ref.pairs.m),
                        float(np.sum(ref.table.state == results[alg].table.state)), 0.0))
    return rows


def _load(name: str):
    """The ModelFile of an example (its own solver settings and source name)."""
    return example_file(name)


def _solved(mf, algorithm):
    return solved(mf.contact_model, algorithm)


def _agreement(a, b) -> float:
    """max |x_n(b) − x_n(a)| relative to the largest normal force."""
    return float(np.abs(a.table.x_n - b.table.x_n).max() / np.abs(a.table.x_n).max())


def _eccentricity(res, x0: float) -> float:
    """Position of the resultant of the normal forces relative to ``x0``: Σ x_n (x − x0)
    / Σ x_n (the tangential forces act on the line y = 0 and have no moment about it)."""
    x = res.pairs.coords[:, 0]
    return float(np.sum(res.table.x_n * (x - x0)) / np.sum(res.table.x_n))


def _zone_rows(case: str, res, algorithm: str, source: str = "") -> list:
    counts = res.table.counts()
    return [Row(case, f"{s} pairs ({algorithm})", np.nan, float(counts[s]), None, source)
            for s in ("open", "stick", "slip")] + [
        Row(case, f"steps ({algorithm})", np.nan, float(res.steps), None)]


# --- example 5: a plate resting freely on another -------------------------------------

#: the data of examples/plate_on_plate*.toml, for the hand calculation
PLATE = {"density": 2500.0, "g": 9.81, "b": 2.0, "h": 0.5, "thickness": 1.0,
         "f": 0.5, "H": 15.0e3, "V": 10.0e3, "H_too_large": 20.0e3,
         "force_at": (1.0, 0.5), "base_centre": 2.0}


def plate_hand(H: float | None = None) -> dict[str, float]:
    """Statics of the upper plate: weight, Σ x_n, Σ x_t, friction utilisation and the
    eccentricity of the normal resultant about the base centre (moments ccw)."""
    p = PLATE
    H = p["H"] if H is None else H
    W = p["density"] * p["g"] * p["b"] * p["h"] * p["thickness"]
    N = W + p["V"]
    x, y = p["force_at"]
    # moment about (x0, 0) of the point force (H, −V) at (x, y); the weight acts at x0
    M = (x - p["base_centre"]) * (-p["V"]) - y * H
    return {"W": W, "N": N, "T": -H, "utilisation": H / (p["f"] * N), "e": -M / N}


def case_plate_on_plate() -> list:
    """Seed example 5: a plate resting freely on a fixed plate, point force and weight."""
    case = "plate_on_plate"
    hand = plate_hand()
    f = PLATE["f"]
    mf = _load("plate_on_plate.toml")
    rows, results = [], {}
    for alg in ALGORITHMS:
        res = results[alg] = _solved(mf, alg)
        t = res.table
        rows += [
            Row(case, f"Σ x_n [N] ({alg})", hand["N"], float(t.x_n.sum()), 1e-9,
                 "W + V, W = ρ g b h t = 2500·9.81·2·0.5·1"),
            Row(case, f"Σ x_t [N] ({alg})", hand["T"], float(t.x_t.sum()), 1e-9,
                 "−H, friction against the push"),
            Row(case, f"|Σ x_t| / (f Σ x_n) ({alg})", hand["utilisation"],
                 float(abs(t.x_t.sum()) / (f * t.x_n.sum())), 1e-9,
                 "H / (f (W + V)) < 1: it holds"),
            Row(case, f"eccentricity of Σ x_n about x = 2 [m] ({alg})", hand["e"],
                 _eccentricity(res, PLATE["base_centre"]), 1e-9, "moment balance −M/N"),
            Row(case, f"max (|x_t| − f x_n) / max x_n ({alg})", 0.0,
                 float(max(0.0, np.max(np.abs(t.x_t) - f * t.x_n)) / t.x_n.max()), 1e-9,
                 "friction cone, every pair"),
        ]
        rows += _zone_rows(case, res, alg)
    rows += _agreement_rows(case, results)

    # the same plate pushed harder than friction can hold
    too = plate_hand(PLATE["H_too_large"])
    mf = _load("plate_on_plate_too_large.toml")
    system = fem.assemble(mf.contact_model.model, mf.contact_model.case)
    nd = system.dofs.node_dofs[system.dofs.nodes("upper")]
    Fx, Fy = float(system.f[nd[:, 0]].sum()), float(system.f[nd[:, 1]].sum())
    rows += [
        Row(case, "too large: H / (f (W + V)) of the file's loads on the upper plate",
             too["utilisation"], Fx / (f * -Fy), 1e-12, "by hand: 20 000 / 17 262.5"),
        Row(case, "too large: H > f (W + V) by hand", 1.0, float(too["utilisation"] > 1.0),
             0.0, "friction cannot hold it"),
    ]
    for alg in ALGORITHMS:
        res = mf.solve(algorithm=alg)
        rows.append(Row(case, f"too large: status is mechanism ({alg})", 1.0,
                         float(res.status == "mechanism"), 0.0, res.message[:70] + "…"))
        rows.append(Row(case, f"too large: the message names 'upper' sliding along +x ({alg})",
                         1.0, float("body 'upper' slides along +x" in res.message), 0.0))
        rows.append(Row(case, f"too large: steps to the ray ({alg})", np.nan,
                         float(res.steps), None))
    return rows


# --- example 6: a retaining wall on rock ----------------------------------------------

#: the data of examples/retaining_wall.toml, for the hand calculation
WALL = {"height": 4.0, "base": 2.5, "top": 0.6, "gamma": 24.0e3, "gamma_s": 18.0e3,
        "K0": 0.5, "f": 1.0, "thickness": 1.0}


def wall_hand() -> dict[str, float]:
    """Statics of the gravity wall (toe at x = 0, vertical back face at x = base): weight,
    earth thrust, moment about the base centre, eccentricity, sliding safety, rigid-base
    edge pressures."""
    w = WALL
    H, B, a = w["height"], w["base"], w["top"]
    rect, tri = a * H, 0.5 * (B - a) * H                  # back strip and front wedge
    A = rect + tri
    x_c = (rect * (B - a / 2) + tri * (2 / 3) * (B - a)) / A
    W = w["gamma"] * A * w["thickness"]
    P = 0.5 * w["K0"] * w["gamma_s"] * H ** 2 * w["thickness"]
    x0 = B / 2
    M = -W * (x_c - x0) + P * H / 3                      # ccw: the thrust (−x) acts at H/3
    e = -M / W
    mean = W / (B * w["thickness"])
    return {"A": A, "x_c": x_c, "W": W, "P": P, "M": M, "e": e, "middle_third": B / 6,
            "safety": w["f"] * W / P, "toe": mean * (1 - 6 * e / B),
            "heel": mean * (1 + 6 * e / B), "x0": x0}


def case_retaining_wall() -> list:
    """Seed example 6: a gravity retaining wall on rock, earth pressure at rest."""
    case = "retaining_wall"
    hand = wall_hand()
    f = WALL["f"]
    mf = _load("retaining_wall.toml")
    rows, results = [], {}
    for alg in ALGORITHMS:
        res = results[alg] = _solved(mf, alg)
        t = res.table
        counts = t.counts()
        x = res.pairs.coords[:, 0]
        rows += [
            Row(case, f"Σ x_n [N] ({alg})", hand["W"], float(t.x_n.sum()), 1e-9,
                 "W = γ A t, A = (2.5 + 0.6)/2 · 4 = 6.2 m²"),
            Row(case, f"Σ x_t [N] ({alg})", hand["P"], float(t.x_t.sum()), 1e-9,
                 "P = K0 γs H²/2, friction against the thrust"),
            Row(case, f"eccentricity of Σ x_n about the base centre [m] ({alg})", hand["e"],
                 _eccentricity(res, hand["x0"]), 1e-9, "−M/V, moment balance"),
            Row(case, f"sliding safety f Σ x_n / Σ x_t ({alg})", hand["safety"],
                 float(f * t.x_n.sum() / t.x_t.sum()), 1e-9, "f W / P > 1"),
            Row(case, f"the whole base slips ({alg})", 0.0,
                 float(counts["slip"] == res.pairs.m), 0.0, "f W / P > 1: it cannot"),
            Row(case, f"heel lift-off: open pairs ({alg})", 0.0, float(counts["open"]), 0.0,
                 f"|e| = {abs(hand['e']):.3f} m < B/6 = {hand['middle_third']:.3f} m: "
                 "no heel lift-off"),
            Row(case, f"σ_n at the toe, x = 0 [Pa] ({alg})", hand["toe"],
                 float(t.sigma_n[np.argmin(x)]), None,
                 "rigid-base trapezoid; the FE corner value is a stress concentration"),
            Row(case, f"σ_n at the heel, x = 2.5 [Pa] ({alg})", hand["heel"],
                 float(t.sigma_n[np.argmax(x)]), None, "rigid-base trapezoid"),
        ]
        rows += _zone_rows(case, res, alg)
    rows += _agreement_rows(case, results)
    return rows


EXTRA_CASES: dict[str, Callable[[], list]] = {
    "plate_on_plate": case_plate_on_plate,
    "retaining_wall": case_retaining_wall,
}
