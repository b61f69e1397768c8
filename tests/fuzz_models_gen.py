"""The one generator of random model files for the model-file fuzzing, and the
independent re-verification of a result from its files.

Used by the campaign script ``tools/fuzz_models.py`` (random cases, subprocesses) and by
the hypothesis test ``tests/test_fuzz_models.py`` (in-process). Nothing here imports
``contactlcp``: the generator writes TOML text from its own data, and the verifier reads
``contact.csv`` / ``nodes.csv`` / ``summary.json`` and compares them with what the
generator knows analytically about the model it wrote (applied load resultants and
moments per body, contact normals, friction laws, initial gaps, which bodies are held only
by contact). So a check here is independent of the tool's own ``checks``.

Every random decision goes through a *chooser* (``RandomChooser`` for the campaign,
``HypothesisChooser`` for hypothesis, which can then shrink a failing model).

Sign conventions (docs/method.md §2): the normal ``n`` points from side B into side A,
``t = (n_y, -n_x)``, the contact force on A is ``x_n n + x_t t``, on B the opposite;
``x_n > 0`` is compression, ``gap > 0`` open, ``slip`` (of A relative to B) along ``t``.
"""

from __future__ import annotations

import collections
import copy
import csv
import dataclasses
import json
import math
import random
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

__all__ = ["RandomChooser", "HypothesisChooser", "Case", "generate", "to_toml",
           "read_results", "verify", "classify", "held_tangentially", "case_from_header", "EXIT_MEANING", "FAMILIES", "MUTATIONS"]

EXIT_MEANING = {0: "solved", 1: "bad input", 2: "mechanism", 3: "failed/max_steps/internal",
                4: "verification failed"}


# --------------------------------------------------------------------------- choosers

class RandomChooser:
    """Random decisions from ``random.Random(seed)`` (the campaign)."""

    def __init__(self, seed):
        self.rng = random.Random(seed)

    def choice(self, label, options, weights=None):
        options = list(options)
        if weights is None:
            return self.rng.choice(options)
        return self.rng.choices(options, weights=weights)[0]

    def uniform(self, label, lo, hi):
        return self.rng.uniform(lo, hi)

    def log_uniform(self, label, lo, hi):
        return 10.0 ** self.rng.uniform(math.log10(lo), math.log10(hi))

    def integer(self, label, lo, hi):
        return self.rng.randint(lo, hi)

    def boolean(self, label, p=0.5):
        return self.rng.random() < p


class HypothesisChooser:
    """The same decisions drawn from a hypothesis ``data`` object (``st.data()``), so a
    failing model shrinks (towards the first option, the lower bound, False)."""

    def __init__(self, data):
        from hypothesis import strategies as st
        self.data, self.st = data, st

    def choice(self, label, options, weights=None):
        return self.data.draw(self.st.sampled_from(list(options)), label=label)

    def uniform(self, label, lo, hi):
        return self.data.draw(self.st.floats(lo, hi, allow_nan=False, allow_infinity=False),
                              label=label)

    def log_uniform(self, label, lo, hi):
        return 10.0 ** self.uniform(label, math.log10(lo), math.log10(hi))

    def integer(self, label, lo, hi):
        return self.data.draw(self.st.integers(lo, hi), label=label)

    def boolean(self, label, p=0.5):
        return self.data.draw(self.st.booleans(), label=label)


# --------------------------------------------------------------------------- TOML writer

def _key(k: str) -> str:
    k = str(k)
    if k and all(c.isalnum() and c.isascii() or c in "_-" for c in k):
        return k
    return json.dumps(k)


def _value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        v = float(v)
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{_key(k)} = {_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(f"no TOML for {v!r}")


def to_toml(doc: dict) -> str:
    """TOML text of ``doc``: top-level values, then ``[table]`` (``[t.sub]`` for a table of
    tables such as ``materials``), then ``[[array of tables]]``; deeper values inline."""
    out = []
    for k, v in doc.items():
        if isinstance(v, dict) or (isinstance(v, list) and v and all(isinstance(x, dict)
                                                                      for x in v)):
            continue
        out.append(f"{_key(k)} = {_value(v)}")
    for k, v in doc.items():
        if isinstance(v, dict):
            if v and all(isinstance(x, dict) for x in v.values()):
                for name, sub in v.items():
                    out.append(f"\n[{_key(k)}.{_key(name)}]")
                    out += [f"{_key(a)} = {_value(b)}" for a, b in sub.items()]
            else:
                out.append(f"\n[{_key(k)}]")
                out += [f"{_key(a)} = {_value(b)}" for a, b in v.items()]
    for k, v in doc.items():
        if isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
            for t in v:
                out.append(f"\n[[{_key(k)}]]")
                out += [f"{_key(a)} = {_value(b)}" for a, b in t.items()]
    return "\n".join(out) + "\n"


# --------------------------------------------------------------------------- geometry

def _cross(a, b) -> float:
    return a[0] * b[1] - a[1] * b[0]


def _rot(p, theta, pivot=(0.0, 0.0)):
    c, s = math.cos(theta), math.sin(theta)
    x, y = p[0] - pivot[0], p[1] - pivot[1]
    return (pivot[0] + c * x - s * y, pivot[1] + s * x + c * y)


def _clean(v: float) -> float:
    """A coordinate as written (not rounded: the generator's own gaps and moments are
    computed from exactly these numbers)."""
    return float(v)


@dataclass
class BodyInfo:
    name: str
    kind: str                      # "continuum" | "frame"
    size: float
    corners: list | None = None    # continua: p0 … p3 (counter-clockwise)
    n: tuple = (1, 1)              # cells (n1, n2), or (n, 0) for a frame
    thickness: float = 1.0
    area: float = 0.0              # frames: cross-section area
    density: float = 0.0
    contact_only: bool = True      # no support, no joint: held only by contact
    support: str = "none"


@dataclass
class IfaceInfo:
    name: str
    a: str
    b: str | None                  # None: a rigid base
    normal: tuple                  # unit, from B into A
    kind: str                      # "coulomb" | "tresca" | "frictionless"
    f: float = 0.0
    tresca: float = 0.0            # limit shear stress
    thickness: float = 1.0         # of the pair (for the Tresca limit)
    gap: object = None             # callable (x, y) -> g0 for the side-A node at (x, y)
    n_pairs: int | None = None     # expected number of pairs
    center: tuple = (0.0, 0.0)     # centre of the contact face (for the tipping check)
    width: float = 0.0             # length of the contact face
    varying_gap: bool = False
    face: tuple | None = None      # (p0, unit direction, cell length, cells) of side A


def _face_tributary(face, x, y) -> float:
    """Tributary length of the side-A node at (x, y) on a face meshed with equal cells:
    half a cell at the ends of the face, a cell inside (the tool's definition: half the
    adjacent side edges, or for a frame half the adjacent elements)."""
    p0, d, h, n = face
    s = ((x - p0[0]) * d[0] + (y - p0[1]) * d[1]) / h
    return 0.5 * h if (abs(s) < 1e-6 or abs(s - n) < 1e-6) else h


@dataclass
class Case:
    """A generated model: its TOML ``text`` (and the ``doc`` it was written from), a flat
    ``params`` description, ``broken`` (the mutation, or None for a valid model), the exit
    codes a correct tool may give (``expect``; None when the generator cannot tell) and
    why, and what the verifier needs to know (``bodies``, ``interfaces``, resultants)."""

    family: str
    doc: dict
    text: str
    params: dict
    broken: str | None = None
    broken_class: str | None = None
    expect: frozenset | None = None
    expect_why: str = ""
    bodies: dict = field(default_factory=dict)
    interfaces: dict = field(default_factory=dict)
    loads: dict = field(default_factory=dict)     # body -> (Fx, Fy, M about the origin)


class _Builder:
    """Writes the document and keeps the analytic data of every load."""

    def __init__(self, title):
        self.doc = {"title": title}
        self.materials, self.bodies, self.supports = {}, [], []
        self.loads, self.interfaces = [], []
        self.binfo: dict[str, BodyInfo] = {}
        self.iinfo: dict[str, IfaceInfo] = {}
        self.contrib = []          # (case, body, Fx, Fy, M about the origin)
        self.cases = None
        self.gravity_g = None      # (gx, gy) of the gravity load, if any
        self.gravity_bodies = None
        self.gravity_case = "default"

    # -- tables
    def material(self, name, E, nu, density):
        t = {"E": E}
        if nu != 0.0:
            t["nu"] = nu
        if density != 0.0:
            t["density"] = density
        self.materials[name] = t

    def block(self, ch, name, corners, n, E, nu, density, thickness=None, plane=None,
              element=None, force_quad=False):
        self.material("m_" + name, E, nu, density)
        p0, p1, p2, p3 = corners
        axis = (p0[1] == p1[1] and p2[1] == p3[1] and p0[0] == p3[0] and p1[0] == p2[0])
        if axis and not force_quad:
            mesh = {"rectangle": {"x": [p0[0], p1[0]], "y": [p0[1], p3[1]], "n": list(n)}}
        else:
            mesh = {"quadrilateral": {"corners": [list(p) for p in corners], "n": list(n)}}
        t = {"name": name, "material": "m_" + name}
        if element is not None:
            t["element"] = element
        if plane is not None:
            t["plane"] = plane
        if thickness is not None:
            t["thickness"] = thickness
        t["mesh"] = mesh
        self.bodies.append(t)
        size = max(math.dist(p0, p2), math.dist(p1, p3))
        self.binfo[name] = BodyInfo(name, "continuum", size, list(corners), tuple(n),
                                    1.0 if thickness is None else thickness, 0.0, density)

    def frame(self, name, p0, p1, n, E, nu, density, element, area, inertia):
        self.material("m_" + name, E, nu, density)
        t = {"name": name, "material": "m_" + name, "element": element, "area": area}
        if element == "beam":
            t["inertia"] = inertia
        t["mesh"] = {"line": {"from": list(p0), "to": list(p1), "n": n}}
        self.bodies.append(t)
        self.binfo[name] = BodyInfo(name, "frame", math.dist(p0, p1), [p0, p1], (n, 0),
                                    1.0, area, density)

    def support(self, body, nodes, dofs="uv", value=None, kind="fixed"):
        t = {"body": body, "nodes": nodes, "dofs": dofs}
        if value is not None:
            t["value"] = value
        self.supports.append(t)
        self.binfo[body].contact_only = False
        if self.binfo[body].support == "none":
            self.binfo[body].support = kind

    # -- loads (each also adds its resultant and moment about the origin)
    def _segment_load(self, case, body, r0, e, h, w0, w1, d, thk=1.0):
        """A load linear from w0 to w1 per length along r0 + s e, 0 <= s <= h, in the
        direction d (unit): resultant and moment about the origin."""
        Fm = thk * h * (w0 + w1) / 2.0
        first = thk * h * h * (w0 / 6.0 + w1 / 3.0)       # ∫ s w(s) ds
        M = _cross(r0, d) * Fm + _cross(e, d) * first
        self.contrib.append((case, body, Fm * d[0], Fm * d[1], M))

    def top_load(self, body, pressure=0.0, shear=0.0, case="default"):
        """``edge`` load on the ``top`` group (edges p2 -> p3, counter-clockwise)."""
        b = self.binfo[body]
        p0, p1, p2, p3 = b.corners
        n1 = b.n[0]
        L = math.dist(p2, p3)
        e = ((p3[0] - p2[0]) / L, (p3[1] - p2[1]) / L)
        inward = (-e[1], e[0])
        h = L / n1
        for k in range(n1):
            r0 = (p2[0] + k * h * e[0], p2[1] + k * h * e[1])
            for value, d in ((pressure, inward), (shear, e)):
                w0, w1 = (value, value) if not isinstance(value, list) else value
                if w0 or w1:
                    self._segment_load(case, body, r0, e, h, w0, w1, d, b.thickness)
        t = {"type": "edge", "body": body, "edges": "top"}
        if pressure != 0.0:
            t["pressure"] = pressure
        if shear != 0.0:
            t["shear"] = shear
        if case != "default":
            t["case"] = case
        self.loads.append(t)

    def beam_load(self, body, qx=0.0, qy=0.0, case="default"):
        """``beam`` load, global axes, on every element (first -> second node)."""
        b = self.binfo[body]
        p0, p1 = b.corners
        n = b.n[0]
        L = math.dist(p0, p1)
        e = ((p1[0] - p0[0]) / L, (p1[1] - p0[1]) / L)
        h = L / n
        for k in range(n):
            r0 = (p0[0] + k * h * e[0], p0[1] + k * h * e[1])
            for value, d in ((qx, (1.0, 0.0)), (qy, (0.0, 1.0))):
                w0, w1 = (value, value) if not isinstance(value, list) else value
                if w0 or w1:
                    self._segment_load(case, body, r0, e, h, w0, w1, d)
        t = {"type": "beam", "body": body, "axes": "global"}
        if qx != 0.0:
            t["qx"] = qx
        if qy != 0.0:
            t["qy"] = qy
        if case != "default":
            t["case"] = case
        self.loads.append(t)

    def nodal(self, body, point, fx=0.0, fy=0.0, case="default", selector=None):
        t = {"type": "nodal", "body": body,
             "nodes": selector if selector is not None else {"near": list(point)}}
        if fx != 0.0:
            t["fx"] = fx
        if fy != 0.0:
            t["fy"] = fy
        if case != "default":
            t["case"] = case
        self.loads.append(t)
        self.contrib.append((case, body, fx, fy, _cross(point, (fx, fy))))

    def gravity(self, g=(0.0, -9.81), bodies=None, write_g=True, case="default"):
        t = {"type": "gravity"}
        if write_g:
            t["g"] = list(g)
        if bodies is not None:
            t["bodies"] = list(bodies)
        if case != "default":
            t["case"] = case
        self.loads.append(t)
        self.gravity_g, self.gravity_bodies, self.gravity_case = g, bodies, case
        for name, b in self.binfo.items():
            if bodies is not None and name not in bodies:
                continue
            if b.density == 0.0:
                continue
            if b.kind == "continuum":
                p0, p1, p2, p3 = b.corners
                A = abs(_cross((p1[0] - p0[0], p1[1] - p0[1]), (p3[0] - p0[0], p3[1] - p0[1])))
                mass = b.density * A * b.thickness
                c = ((p0[0] + p1[0] + p2[0] + p3[0]) / 4, (p0[1] + p1[1] + p2[1] + p3[1]) / 4)
            else:
                p0, p1 = b.corners
                mass = b.density * b.area * math.dist(p0, p1)
                c = ((p0[0] + p1[0]) / 2, (p0[1] + p1[1]) / 2)
            F = (mass * g[0], mass * g[1])
            self.contrib.append((case, name, F[0], F[1], _cross(c, F)))

    def totals(self) -> dict:
        cases = {c for c, *_ in self.contrib} | {t.get("case", "default") for t in self.loads}
        factors = self.cases if self.cases is not None else {c: 1.0 for c in cases}
        out = {name: [0.0, 0.0, 0.0] for name in self.binfo}
        for case, body, fx, fy, m in self.contrib:
            k = factors.get(case, 0.0)
            out[body][0] += k * fx
            out[body][1] += k * fy
            out[body][2] += k * m
        return {k: tuple(v) for k, v in out.items()}

    def finish(self, solver: dict | None):
        if solver:
            self.doc["solver"] = solver
        self.doc["materials"] = self.materials
        self.doc["bodies"] = self.bodies
        if self.supports:
            self.doc["supports"] = self.supports
        if self.loads:
            self.doc["loads"] = self.loads
        self.doc["interfaces"] = self.interfaces
        if self.cases is not None:
            used = {t.get("case", "default") for t in self.loads}
            self.cases = {k: v for k, v in self.cases.items() if k in used}
            self.doc["cases"] = dict(self.cases)
        return self.doc


# --------------------------------------------------------------------------- choices

def _modulus_ratio(ch) -> float:
    """log10 of a Young's modulus ratio between touching bodies: 0 … ±12."""
    kind = ch.choice("E ratio kind", ["same", "moderate", "large", "extreme"],
                     weights=[3, 3, 2, 3])
    if kind == "same":
        return 0.0
    sign = ch.choice("E ratio sign", [1.0, -1.0])
    lo, hi = {"moderate": (0.0, 3.0), "large": (3.0, 8.0), "extreme": (8.0, 12.0)}[kind]
    return sign * ch.uniform("E ratio exponent", lo, hi)


def _friction(ch, label="friction"):
    """(kind, f): Coulomb 0.01 … 2, frictionless, or Tresca (its stress is set later)."""
    kind = ch.choice(label + " law", ["coulomb", "frictionless", "tresca"],
                     weights=[7, 1.5, 1.5])
    if kind != "coulomb":
        return kind, 0.0
    band = ch.choice(label + " f band", ["small", "mid", "large", "one", "two"],
                     weights=[2, 4, 2, 1, 1])
    if band == "one":
        f = 1.0
    elif band == "two":
        f = 2.0
    else:
        lo, hi = {"small": (0.01, 0.1), "mid": (0.1, 0.8), "large": (0.8, 2.0)}[band]
        f = ch.uniform(label + " f", lo, hi)
    return "coulomb", float(f"{f:.6g}")


def _gap_spec(ch, face_p0, face_t, width, scale, allow_expr=True):
    """An initial-gap choice for a face starting at face_p0 along face_t of length
    ``width``: (mode, value for the file or None, python g0(x, y), offset for the
    geometry, varying). ``mode``: none | geom | const | expr | array."""
    modes = ["none", "geom", "const"] + (["expr", "array"] if allow_expr else [])
    weights = [4, 2, 2] + ([2, 1] if allow_expr else [])
    mode = ch.choice("gap mode", modes, weights=weights)
    if mode == "none":
        return mode, None, (lambda x, y: 0.0), 0.0, False
    g = scale * ch.log_uniform("gap size", 1e-6, 1e-1)
    g = float(f"{g:.6g}")
    if mode == "geom":
        return mode, None, (lambda x, y: g), g, False
    if mode == "const":
        return mode, g, (lambda x, y: g), 0.0, False
    xc = face_p0[0] + 0.5 * width * face_t[0]
    if mode == "expr":
        form = ch.choice("gap expression", ["parabola", "abs", "step", "linear", "sin"])
        xc_s = f"{xc:.12g}"
        w = width
        if form == "parabola":
            R = float(f"{w * w / (8 * g):.6g}")   # g at the ends of the face
            text = f"(x - {xc_s})**2 / (2 * {R!r})"
            fn = lambda x, y: (x - float(xc_s)) ** 2 / (2 * R)
        elif form == "abs":
            a = float(f"{2 * g / w:.6g}")
            text = f"{a!r} * abs(x - {xc_s})"
            fn = lambda x, y: a * abs(x - float(xc_s))
        elif form == "step":
            text = f"where(x < {xc_s}, {g!r}, 0.0)"
            fn = lambda x, y: g if x < float(xc_s) else 0.0
        elif form == "linear":
            x0 = f"{face_p0[0]:.12g}"
            a = float(f"{g / w:.6g}")
            text = f"{a!r} * abs(x - {x0}) + 0 * y"
            fn = lambda x, y: a * abs(x - float(x0))
        else:
            k = float(f"{2 * math.pi / w:.6g}")
            text = f"{g!r} * (1 + sin({k!r} * x)) / 2"
            fn = lambda x, y: g * (1 + math.sin(k * x)) / 2
        return mode, text, fn, 0.0, True
    return mode, "array", None, 0.0, True     # values filled in by the caller


# --------------------------------------------------------------------------- families

FAMILIES = ("base", "block", "layer", "stack3", "plates", "beam_base", "beam_block")


def _regime(ch):
    return ch.choice("regime", ["hold", "zero", "near", "slide", "lift"],
                     weights=[5, 2, 1.5, 1.5, 1])


def _stack(ch, B: _Builder, family: str, small: bool, params: dict):
    """Blocks stacked bottom to top: ``base`` (one block on a rigid base), ``block`` (a
    block on a fixed block), ``layer`` (a block on a thin wide fixed layer), ``stack3``
    (three blocks; the lowest fixed, or itself on a rigid base)."""
    nblocks = {"base": 1, "block": 2, "layer": 2, "stack3": 3}[family]
    rigid = family == "base" or (family == "stack3" and ch.boolean("stack on rigid base", 0.3))
    L0 = ch.log_uniform("length scale", 0.01, 100.0)
    theta = 0.0
    if ch.boolean("rotated", 0.25):
        theta = round(ch.uniform("theta", -0.6, 0.6), 4)
    max_n1, max_n2 = (20, 10) if small else (60, 24)
    # bottom block
    n_cells = [ch.integer("n1 bottom", 1 if nblocks == 1 else 2, max_n1)]
    W0 = L0 * ch.log_uniform("width bottom", 0.3, 3.0)
    dx = [W0 / n_cells[0]]
    offsets = [0]          # in cells of the block below
    ks = [1]
    for i in range(1, nblocks):
        below = n_cells[i - 1]
        k = ch.choice(f"spacing ratio {i}", [1, 1, 2, 3])
        if below // k < 1:
            k = 1
        n_i = ch.integer(f"n1 block {i}", 1, max(1, below // k))
        n_cells.append(n_i)
        ks.append(k)
        dx.append(dx[i - 1] * k)
        room = below - n_i * k
        offsets.append(ch.integer(f"offset {i}", 0, room) if room > 0 else 0)
    widths = [n * d for n, d in zip(n_cells, dx)]
    heights, n2 = [], []
    for i in range(nblocks):
        if family == "layer" and i == 0:
            aspect = ch.log_uniform("layer aspect", 0.02, 0.3)
        else:
            aspect = ch.log_uniform(f"aspect {i}", 0.05, 4.0)
        heights.append(widths[i] * aspect)
        n2.append(ch.integer(f"n2 block {i}", 1, max_n2))
    # moduli
    E0 = ch.log_uniform("E bottom", 1e3, 1e11)
    r = [0.0]
    for i in range(1, nblocks):
        r.append(r[-1] + _modulus_ratio(ch))
    span = max(r) - min(r)
    if span > 12.0:        # at most 1e12 between any two bodies
        r = [x * 12.0 / span for x in r]
    E = [float(f"{E0 * 10.0 ** x:.6g}") for x in r]
    params["E_ratio_log10"] = round(math.log10(max(E) / min(E)), 3) if nblocks > 1 else 0.0
    params["E_top_over_below"] = (round(math.log10(E[-1] / E[-2]), 3) if nblocks > 1
                                  else None)
    nus = [ch.choice(f"nu {i}", [0.0, 0.2, 0.3, 0.45, 0.49, -0.3]) for i in range(nblocks)]
    plane = ch.choice("plane", [None, "stress", "strain"])
    element = ch.choice("element", [None, "q4", "q4i", "t3"], weights=[3, 1, 1, 1])
    thick = [None if ch.boolean(f"thickness default {i}", 0.6)
             else float(f"{L0 * ch.log_uniform(f'thickness {i}', 0.05, 5):.6g}")
             for i in range(nblocks)]
    force_quad = theta != 0.0 or ch.boolean("quadrilateral mesh", 0.15)
    gravity_mode = ch.choice("gravity", ["gravity+density", "gravity, no density",
                                         "density, no gravity", "none"], weights=[4, 1, 1, 2])
    g_mag = ch.choice("g magnitude", [9.81, 9810.0, 1.0])
    params.update(family=family, n_blocks=nblocks, rigid_base=rigid, theta=theta,
                  length_scale=round(L0, 6), n_cells="/".join(f"{a}x{b}" for a, b in
                                                             zip(n_cells, n2)),
                  E="/".join(f"{e:.3g}" for e in E), element=element or "q4",
                  plane=plane or "stress", gravity=gravity_mode)

    # loads: the total pressing force P (log-uniform 1e-6 … 1e9 [F])
    P = ch.log_uniform("load P", 1e-6, 1e9)
    params["P"] = float(f"{P:.4g}")
    alpha = 0.0
    if gravity_mode == "gravity+density":
        alpha = ch.uniform("weight share", 0.05, 1.0)
    # densities: the free blocks share the weight alpha*P; the fixed bottom any density
    x_origin = ch.uniform("x origin", -2.0, 2.0) * L0
    y_origin = ch.uniform("y origin", -2.0, 2.0) * L0
    n_t = (math.cos(theta), math.sin(theta))           # along the faces
    n_n = (-math.sin(theta), math.cos(theta))          # up, normal to the faces
    pivot = (x_origin, y_origin)

    def at(s, h):   # local (along, up) -> global
        return (_clean(pivot[0] + s * n_t[0] + h * n_n[0]),
                _clean(pivot[1] + s * n_t[1] + h * n_n[1]))

    free_blocks = [i for i in range(nblocks) if i > 0 or rigid]
    # gaps: one per interface, below block i (i = 0 only on a rigid base)
    gaps = {}
    lefts = [0.0]
    for i in range(1, nblocks):
        lefts.append(lefts[i - 1] + offsets[i] * dx[i - 1])
    bottoms = [0.0]
    for i in range(nblocks):
        if i in free_blocks:
            face_p0 = at(lefts[i], bottoms[i])
            spec = _gap_spec(ch, face_p0, n_t, widths[i], L0 * 0.01, allow_expr=(theta == 0.0))
            if rigid and i == 0 and spec[0] == "geom":
                spec = ("base_point",) + spec[1:]
            gaps[i] = spec
        # a gap from the geometry lifts the block; a base point leaves it where it is
        bottoms[i] += gaps[i][3] if i in gaps and gaps[i][0] == "geom" else 0.0
        if i + 1 < nblocks:
            bottoms.append(bottoms[i] + heights[i])
    names = {1: ["block"], 2: ["lower", "upper"], 3: ["bottom", "middle", "top"]}[nblocks]
    # top-block supports: none (held by contact only), a roller on its left side, or a
    # prescribed displacement of its top
    top = nblocks - 1
    sup_top = ch.choice("top support", ["none", "roller", "prescribed"], weights=[7, 1.5, 1.5])
    if top == 0 and not rigid:
        sup_top = "none"
    params["top_support"] = sup_top
    # weight of each free block
    for i in range(nblocks):
        corners = [at(lefts[i], bottoms[i]), at(lefts[i] + widths[i], bottoms[i]),
                   at(lefts[i] + widths[i], bottoms[i] + heights[i]),
                   at(lefts[i], bottoms[i] + heights[i])]
        area = widths[i] * heights[i]
        tk = thick[i] if thick[i] is not None else 1.0
        if i in free_blocks:
            if gravity_mode == "gravity+density":
                dens = alpha * P / len(free_blocks) / (g_mag * area * tk)
            elif gravity_mode in ("gravity, no density", "none"):
                dens = 0.0
            else:
                dens = ch.log_uniform(f"density {i}", 1.0, 1e4)
        else:
            dens = 0.0 if gravity_mode in ("gravity, no density", "none") else \
                ch.log_uniform(f"density {i}", 1.0, 1e4) * (P / (g_mag * area * tk * 1e3) if
                                                             ch.boolean("bottom heavy", 0.5)
                                                             else 1.0)
        dens = float(f"{dens:.6g}")
        B.block(ch, names[i], corners, (n_cells[i], n2[i]), E[i], nus[i], dens, thick[i],
                plane, element, force_quad)
    # supports
    if not rigid:
        mode = ch.choice("bottom support", ["bottom uv", "bottom v + corner u", "box"])
        if mode == "bottom uv":
            B.support(names[0], "bottom", "uv")
        elif mode == "bottom v + corner u":
            B.support(names[0], "bottom", "v" if theta == 0.0 else "uv")
            B.support(names[0], {"near": list(B.binfo[names[0]].corners[0])}, "u")
        else:
            B.support(names[0], "bottom", "uv")
            B.support(names[0], "left", "u")
            B.support(names[0], "right", "u")
    if sup_top == "roller":
        B.support(names[top], "left", "u", kind="roller")
    elif sup_top == "prescribed":
        delta = float(f"{L0 * ch.log_uniform('prescribed', 1e-7, 1e-3):.6g}")
        B.support(names[top], "top", "uv",
                  value=[_clean(-delta * n_n[0]), _clean(-delta * n_n[1])], kind="prescribed")
    # gravity load
    g_vec = (_clean(-g_mag * 0.0), -g_mag)
    if gravity_mode in ("gravity+density", "gravity, no density"):
        write_g = not (g_mag == 9.81 and ch.boolean("default g", 0.5))
        restrict = None
        if ch.boolean("gravity body list", 0.3):
            restrict = [names[i] for i in free_blocks] or None
        B.gravity(g_vec, restrict, write_g=write_g)
    # the pressing loads on the free blocks
    regime = _regime(ch)
    params["regime"] = regime
    kinds = {}
    for i in range(nblocks):
        kinds[i] = _friction(ch, f"iface{i}")      # (kinds[0] unused on a fixed bottom)
    rest = (1.0 - alpha) * P if regime != "lift" else -(alpha + ch.uniform("lift", 0.2, 2.0)) * P
    share_p = ch.uniform("pressure share", 0.0, 1.0)
    topc = B.binfo[names[top]].corners
    tk_top = thick[top] if thick[top] is not None else 1.0
    if free_blocks or sup_top != "none":
        p_mean = share_p * rest / (widths[top] * tk_top)
        if p_mean != 0.0:
            if ch.boolean("linear pressure", 0.3):
                gam = ch.uniform("pressure slope", -1.0, 1.0)
                pressure = [float(f"{p_mean * (1 + gam):.8g}"), float(f"{p_mean * (1 - gam):.8g}")]
            else:
                pressure = float(f"{p_mean:.8g}")
            B.top_load(names[top], pressure=pressure)
        fpt = (1.0 - share_p) * rest
        if fpt != 0.0:
            where = ch.choice("point load at", ["top left", "top right", "top middle"])
            pt = {"top left": topc[3], "top right": topc[2],
                  "top middle": ((topc[2][0] + topc[3][0]) / 2, (topc[2][1] + topc[3][1]) / 2)
                  }[where]
            if where == "top middle" and n_cells[top] % 2:
                pt = topc[3]
            pt = (_clean(pt[0]), _clean(pt[1]))
            B.nodal(names[top], pt, _clean(-fpt * n_n[0]) if n_n[0] else 0.0,
                    float(f"{-fpt * n_n[1]:.8g}"))
    # the pushing (tangential) load on the top block, from the regime
    tot = B.totals()
    free_set = [names[i] for i in free_blocks]
    V = -sum(tot[n][0] * n_n[0] + tot[n][1] * n_n[1] for n in free_set) if free_set else 0.0
    H_now = sum(tot[n][0] * n_t[0] + tot[n][1] * n_t[1] for n in free_set) if free_set else 0.0
    # capacity of the interfaces (Tresca: set the stress so the capacity is ~ f V)
    tresca_stress = {}
    for i in range(nblocks):
        kd, f = kinds[i]
        if kd == "tresca":
            f_eq = ch.uniform(f"tresca equivalent f {i}", 0.05, 2.0)
            tk = thick[i] if thick[i] is not None else 1.0
            tresca_stress[i] = float(f"{f_eq * abs(P) / (widths[i] * tk):.6g}")
    cap_top = None
    if free_blocks:
        kd, f = kinds[top]
        if kd == "coulomb":
            cap_top = f * abs(P)
        elif kd == "tresca":
            cap_top = tresca_stress[top] * widths[top] * (thick[top] or 1.0)
        else:
            cap_top = 0.0
        r = {"hold": ch.uniform("H ratio", -0.5, 0.5), "zero": 0.0,
             "near": ch.choice("H sign", [1, -1]) * ch.uniform("H ratio", 0.5, 2.0),
             "slide": ch.choice("H sign", [1, -1]) * ch.uniform("H ratio", 2.0, 10.0),
             "lift": ch.uniform("H ratio", -0.5, 0.5)}[regime]
        H_target = r * cap_top if cap_top else (r * abs(P) if regime in ("near", "slide") else 0.0)
        H_extra = H_target - H_now
        if abs(H_extra) > 1e-12 * abs(P):
            how = ch.choice("push by", ["shear", "corner force", "both"])
            case = "push" if ch.boolean("push in own case", 0.25) else "default"
            factor = 1.0
            if case == "push":
                factor = ch.choice("push factor", [0.5, 1.0, 2.0])
                B.cases = {"default": 1.0, "push": factor}
            part = H_extra / factor
            share = {"shear": 1.0, "corner force": 0.0, "both": 0.5}[how]
            if share:
                s = float(f"{-share * part / (widths[top] * tk_top):.8g}")
                if s != 0.0:
                    B.top_load(names[top], shear=s, case=case)
            if share < 1.0:
                fpart = (1 - share) * part
                corner = topc[3] if ch.boolean("push corner left", 0.5) else topc[2]
                corner = (_clean(corner[0]), _clean(corner[1]))
                B.nodal(names[top], corner, float(f"{fpart * n_t[0]:.8g}"),
                        float(f"{fpart * n_t[1]:.8g}") if n_t[1] else 0.0, case=case)
            if case == "push" and not any(t.get("case") == "push" for t in B.loads):
                B.cases = None
    # interfaces
    for i in range(nblocks):
        if i == 0 and not rigid:
            continue
        kd, f = kinds[i]
        A = names[i]
        bA = B.binfo[A]
        face_p0 = at(lefts[i], bottoms[i])
        mode, gval, gfun, goff, varying = gaps[i]
        t = {"name": f"{A}|{names[i - 1]}" if i > 0 else f"{A}|base"}
        sel_a = ch.choice(f"side a selection {i}", ["bottom", "line", "box"],
                          weights=[4, 1, 1])
        if sel_a == "line" and theta == 0.0:
            t["a"] = {"body": A, "nodes": {"y": face_p0[1]}}
        elif sel_a == "box" and theta == 0.0:
            tol = 1e-6 * heights[i]
            box = {"box": [-math.inf, math.inf, face_p0[1] - tol, face_p0[1] + tol]}
            # every other interface: the same nodes as a composed selection (no draw)
            t["a"] = {"body": A, "nodes": box if i % 2 == 0 else
                      {"group": "bottom", "within": box}}
        else:
            t["a"] = {"body": A, "nodes": "bottom"}
        normal = n_n
        if i > 0:
            Bn = names[i - 1]
            if ch.boolean(f"side b segment {i}", 0.3):
                q0 = at(lefts[i], bottoms[i - 1] + heights[i - 1])
                q1 = at(lefts[i] + widths[i], bottoms[i - 1] + heights[i - 1])
                seg = {"segment": [list(q0), list(q1)]}
                t["b"] = {"body": Bn, "nodes": seg if i % 2 == 0 else {"all": ["top", seg]}}
            else:
                t["b"] = {"body": Bn, "nodes": "top"}
            if ch.boolean(f"explicit normal {i}", 0.25):
                t["normal"] = [_clean(n_n[0]), _clean(n_n[1])]
        else:
            if theta != 0.0 or ch.boolean("explicit base normal", 0.4):
                t["normal"] = [_clean(n_n[0]), _clean(n_n[1])]
        if kd == "coulomb":
            t["friction"] = f
        elif kd == "tresca":
            t["tresca"] = tresca_stress[i]
        elif ch.boolean("write friction 0", 0.5):
            t["friction"] = 0.0
        if mode in ("const", "expr"):
            t["gap"] = gval
        elif mode == "array":
            vals = [float(f"{L0 * 0.01 * ch.log_uniform(f'gap value {i} {j}', 1e-6, 1e-1):.6g}")
                    if ch.boolean(f"gap nonzero {i} {j}", 0.7) else 0.0
                    for j in range(n_cells[i] + 1)]
            t["gap"] = vals
            s0, ww, nn = face_p0, widths[i], n_cells[i]

            def gfun(x, y, s0=s0, ww=ww, nn=nn, vals=vals):
                s = (x - s0[0]) * n_t[0] + (y - s0[1]) * n_t[1]
                return vals[min(max(int(round(s / ww * nn)), 0), nn)]
        elif mode == "base_point":
            gap_v = gaps[i][3]
            bp = (face_p0[0] - gap_v * n_n[0], face_p0[1] - gap_v * n_n[1])
            t["base_point"] = [_clean(bp[0]), _clean(bp[1])]
        B.interfaces.append(t)
        thk_pair = bA.thickness
        center = at(lefts[i] + widths[i] / 2, bottoms[i])
        B.iinfo[t["name"]] = IfaceInfo(
            t["name"], A, names[i - 1] if i > 0 else None, n_n, kd, f,
            tresca_stress.get(i, 0.0), thk_pair, gfun, n_cells[i] + 1, center, widths[i],
            varying, (face_p0, n_t, dx[i], n_cells[i]))
    params["friction"] = "/".join(f"{k}:{v:g}" if k == "coulomb" else k
                                  for i, (k, v) in sorted(kinds.items())
                                  if i > 0 or rigid)
    params["gaps"] = "/".join(gaps[i][0] for i in sorted(gaps))
    return names, free_blocks, sup_top, n_n, n_t


def _judge_stack(B: _Builder, names, free_blocks, sup_top, n_n, n_t):
    """Expected exit codes of a stack from its analytic loads (rigid-body statics, with
    wide margins): {0} clearly carried, {2} clearly a mechanism, {0, 2} an unloaded free
    direction, None unknown."""
    tot = B.totals()
    top = len(names) - 1
    if sup_top == "prescribed":
        if len(names) <= 2 or top not in free_blocks:
            return frozenset({0}), "every body is supported or squeezed by a prescribed top"
        return None, "prescribed top over a free middle block"
    verdicts = []
    for i in free_blocks:
        above = [names[j] for j in range(i, len(names))]
        if sup_top == "roller":
            if len(names) > 2 and i != top:
                return None, "roller on the top block over a free block"
            Fx = sum(tot[n][0] for n in above)
            Fy = sum(tot[n][1] for n in above)
            # the roller (u held on the left side) takes any x force, so the contact
            # carries the y load alone: N n_y = −Fy (the normal force along an inclined
            # interface; F · n was wrong there: a shear on an inclined top that lifts
            # the block while pushing it into the slope read "pressed on")
            V = -Fy / n_n[1] if abs(n_n[1]) > 0.2 else 0.0
            scale = math.hypot(Fx, Fy)
            if scale == 0.0 or abs(V) <= 1e-9 * scale:
                verdicts.append(("ambiguous", "no pressing load on a roller-guided block"))
            elif V < 0:
                verdicts.append(("mechanism", "the roller-guided block is pulled off"))
            else:
                verdicts.append(("solvable", "roller-guided block pressed on"))
            continue
        Fx = sum(tot[n][0] for n in above)
        Fy = sum(tot[n][1] for n in above)
        M = sum(tot[n][2] for n in above)
        iface = B.iinfo[[k for k, v in B.iinfo.items() if v.a == names[i]][0]]
        V = -(Fx * n_n[0] + Fy * n_n[1])
        H = Fx * n_t[0] + Fy * n_t[1]
        c = iface.center
        Mc = M - _cross(c, (Fx, Fy))
        W = iface.width
        scale = math.hypot(Fx, Fy)
        if scale == 0.0:
            verdicts.append(("ambiguous", f"{names[i]}: unloaded free body"))
            continue
        if V < -1e-6 * scale:
            verdicts.append(("mechanism", f"{names[i]}: pulled off (V = {V:.3g})"))
            continue
        if V <= 1e-6 * scale:
            verdicts.append(("ambiguous" if abs(H) <= 1e-9 * scale else "mechanism",
                             f"{names[i]}: no pressing force"))
            continue
        e = -Mc / V
        if iface.kind == "coulomb":
            cap = iface.f * V
        elif iface.kind == "tresca":
            cap = iface.tresca * W * iface.thickness
        else:
            cap = 0.0
        if abs(e) > 0.55 * W:
            verdicts.append(("mechanism", f"{names[i]}: tips (e/W = {e / W:.3g})"))
        elif cap == 0.0 and abs(H) <= 1e-6 * scale:    # the file's 8 digits
            verdicts.append(("ambiguous", f"{names[i]}: frictionless, |H|/V = "
                             f"{abs(H) / V:.1e}"))
        elif abs(H) > 1.02 * cap + 1e-6 * scale:
            verdicts.append(("mechanism", f"{names[i]}: slides (|H|/cap = "
                             f"{abs(H) / cap if cap else math.inf:.3g})"))
        elif cap == 0.0:
            verdicts.append(("ambiguous", f"{names[i]}: frictionless, no tangential load"))
        elif abs(H) <= 0.5 * cap and abs(e) <= 0.25 * W and not iface.varying_gap:
            verdicts.append(("solvable", f"{names[i]}: |H|/cap = {abs(H) / cap:.2g}, "
                             f"e/W = {e / W:.2g}"))
        else:
            verdicts.append(("unknown", f"{names[i]}: |H|/cap = {abs(H) / cap:.2g}, "
                             f"e/W = {e / W:.2g}" + (", varying gap" if iface.varying_gap
                                                     else "")))
    if not verdicts:
        return frozenset({0}), "no free body"
    why = "; ".join(w for _, w in verdicts)
    kinds = {v for v, _ in verdicts}
    if "mechanism" in kinds:
        return frozenset({2}), why
    if kinds == {"solvable"}:
        return frozenset({0}), why
    if kinds <= {"solvable", "ambiguous"}:
        return frozenset({0, 2}), why
    return None, why


def _plates(ch, B: _Builder, small: bool, params: dict):
    """Two or three vertical plates side by side with gaps, bases fixed, pushed at the top
    of the left one (the seed's example 3): always carried."""
    count = ch.choice("plates", [2, 3])
    L0 = ch.log_uniform("length scale", 0.01, 100.0)
    H = L0 * ch.log_uniform("plate height", 0.5, 4.0)
    ny = ch.integer("ny", 1, 10 if small else 32)
    names = ["left", "middle", "right"][:count] if count == 3 else ["left", "right"]
    E0 = ch.log_uniform("E", 1e3, 1e11)
    r = [0.0] + [_modulus_ratio(ch) for _ in range(count - 1)]
    span = max(r) - min(r)
    if span > 12.0:        # at most 1e12 between any two bodies
        r = [v * 12.0 / span for v in r]
    x = 0.0
    xs = []
    gaps = []
    for i in range(count):
        W = L0 * ch.log_uniform(f"plate width {i}", 0.1, 1.0)
        nx = ch.integer(f"nx {i}", 1, 10 if small else 16)
        E = float(f"{E0 * 10.0 ** r[i]:.6g}")
        B.block(ch, names[i], [(x, 0.0), (_clean(x + W), 0.0), (_clean(x + W), H), (x, H)],
                (nx, ny), E, ch.choice(f"nu {i}", [0.0, 0.27, 0.45]), 0.0)
        B.support(names[i], "bottom", "uv")
        xs.append((x, x + W))
        g = 0.0 if ch.boolean(f"plate gap zero {i}", 0.3) else \
            float(f"{L0 * ch.log_uniform(f'plate gap {i}', 1e-6, 1e-2):.6g}")
        gaps.append(g)
        x = _clean(x + W + g)
    P = float(f"{ch.log_uniform('load P', 1e-6, 1e9):.4g}")
    params.update(family="plates", n_plates=count, P=P, length_scale=round(L0, 6),
                  E_ratio_log10=round(max(r) - min(r), 3),
                  E="/".join(f"{E0 * 10.0 ** v:.3g}" for v in r))
    B.nodal("left", (0.0, H), P, 0.0)
    if ch.boolean("plate weights", 0.3):
        for name in names:
            B.binfo[name].density = float(f"{P / (9.81 * H * L0) * 0.1:.6g}")
            B.materials["m_" + name]["density"] = B.binfo[name].density
        B.gravity((0.0, -9.81), None, write_g=False)
    frics = []
    for i in range(count - 1):
        kd, f = _friction(ch, f"plates iface{i}")
        if kd == "tresca":
            kd, f = "coulomb", 0.19
        t = {"name": f"{names[i]}|{names[i + 1]}", "a": {"body": names[i], "nodes": "right"},
             "b": {"body": names[i + 1], "nodes": "left"}}
        if kd == "coulomb":
            t["friction"] = f
        B.interfaces.append(t)
        g = gaps[i]
        frics.append(f"{kd}:{f:g}")
        B.iinfo[t["name"]] = IfaceInfo(t["name"], names[i], names[i + 1], (-1.0, 0.0), kd, f,
                                       0.0, 1.0, (lambda x, y, g=g: g), ny, (xs[i][1], H / 2),
                                       H, False, ((xs[i][1], 0.0), (0.0, 1.0), H / ny, ny))
    params["friction"] = "/".join(frics)
    params["gaps"] = "/".join(f"{g:g}" for g in gaps[:count - 1])
    return frozenset({0}), "plates with fixed bases carry any load"


def _beams(ch, B: _Builder, family: str, small: bool, params: dict):
    """A beam or truss on a rigid base (``beam_base``) or lying on a fixed block
    (``beam_block``)."""
    L0 = ch.log_uniform("length scale", 0.1, 100.0)
    Lb = L0 * ch.log_uniform("beam length", 0.5, 5.0)
    element = ch.choice("frame element", ["beam", "truss"])
    E = float(f"{ch.log_uniform('E beam', 1e6, 1e12):.6g}")
    hb = Lb * ch.log_uniform("section depth", 0.005, 0.2)
    area = float(f"{hb:.6g}")
    inertia = float(f"{hb ** 3 / 12:.6g}")
    n = ch.integer("beam elements", 1, 20 if small else 64)
    kd, f = _friction(ch, "beam iface")
    P = float(f"{ch.log_uniform('load P', 1e-6, 1e9):.4g}")
    regime = _regime(ch)
    gravity_mode = ch.choice("gravity", ["gravity+density", "none"])
    clamp = ch.boolean("clamped start", 0.3)
    params.update(family=family, element=element, n_cells=str(n), P=P, regime=regime,
                  length_scale=round(L0, 6), gravity=gravity_mode,
                  top_support="clamped" if clamp else "none")
    x0, y0 = 0.0, 0.0
    gap = 0.0
    if family == "beam_block":
        k = ch.choice("block spacing ratio", [1, 2])
        nb = n * k
        hB = Lb * ch.log_uniform("block depth", 0.05, 1.0)
        ny = ch.integer("block ny", 1, 10 if small else 16)
        Eb = float(f"{E * 10.0 ** _modulus_ratio(ch):.6g}")
        params["E_ratio_log10"] = round(abs(math.log10(E / Eb)), 3)
        params["E"] = f"{Eb:.3g}/{E:.3g}"
        thick = None if ch.boolean("block thickness default", 0.6) else \
            float(f"{ch.log_uniform('block thickness', 0.1, 2):.6g}")
        B.block(ch, "block", [(0.0, -hB), (Lb, -hB), (Lb, 0.0), (0.0, 0.0)], (nb, ny), Eb,
                0.2, 0.0, thick)
        B.support("block", "bottom", "uv")
        if ch.boolean("beam gap", 0.4):
            gap = float(f"{L0 * ch.log_uniform('beam gap size', 1e-7, 1e-3):.6g}")
            y0 = gap
    else:
        params["E"] = f"{E:.3g}"
    alpha = ch.uniform("weight share", 0.05, 1.0) if gravity_mode != "none" else 0.0
    dens = float(f"{alpha * P / (9.81 * area * Lb):.6g}")
    B.frame("beam", (x0, y0), (Lb, y0), n, E, 0.0, dens, element, area, inertia)
    if clamp:
        B.support("beam", "start", "uvt" if element == "beam" else "uv", kind="clamped")
    if gravity_mode != "none":
        B.gravity((0.0, -9.81), None, write_g=ch.boolean("write g", 0.5))
    rest = (1 - alpha) * P if regime != "lift" else -(alpha + ch.uniform("lift", 0.2, 2.0)) * P
    q = float(f"{-rest / Lb:.8g}")
    if q != 0.0:
        if ch.boolean("linear q", 0.3):
            gam = ch.uniform("q slope", -1.0, 1.0)
            B.beam_load("beam", qy=[float(f"{q * (1 + gam):.8g}"), float(f"{q * (1 - gam):.8g}")])
        else:
            B.beam_load("beam", qy=q)
    tresca = 0.0
    if kd == "coulomb":
        cap = f * P
    elif kd == "tresca":
        tresca = float(f"{ch.uniform('tresca equivalent f', 0.05, 2.0) * P / Lb:.6g}")
        cap = tresca * Lb
    else:
        cap = 0.0
    r = {"hold": ch.uniform("H ratio", -0.5, 0.5), "zero": 0.0,
         "near": ch.choice("H sign", [1, -1]) * ch.uniform("H ratio", 0.5, 2.0),
         "slide": ch.choice("H sign", [1, -1]) * ch.uniform("H ratio", 2.0, 10.0),
         "lift": 0.0}[regime]
    H = r * cap if cap else (r * P if regime in ("near", "slide") else 0.0)
    H = float(f"{H:.8g}")
    if H != 0.0:
        B.nodal("beam", (Lb, y0), H, 0.0, selector="end")
    # the interface: every node of the beam (but a clamped start)
    idx = list(range(1 if clamp else 0, n + 1))
    sel = ch.choice("beam side a", ["indices", "box"])
    if sel == "box":
        nodes = {"box": [(Lb / n) / 2 if clamp else -math.inf, math.inf, -math.inf, math.inf]}
    else:
        nodes = idx
    t = {"name": "beam|" + ("block" if family == "beam_block" else "base"),
         "a": {"body": "beam", "nodes": nodes}}
    if family == "beam_block":
        t["b"] = {"body": "block", "nodes": "top"}
        if ch.boolean("beam explicit normal", 0.5):
            t["normal"] = [0.0, 1.0]
    else:
        t["normal"] = [0.0, 1.0]
    if kd == "coulomb":
        t["friction"] = f
    elif kd == "tresca":
        t["tresca"] = tresca
    B.interfaces.append(t)
    thk = 1.0
    if family == "beam_block":
        thk = B.binfo["block"].thickness
    B.iinfo[t["name"]] = IfaceInfo(t["name"], "beam", "block" if family == "beam_block" else None,
                                   (0.0, 1.0), kd, f, tresca, thk, (lambda x, y, g=gap: g),
                                   len(idx), (Lb / 2, y0), Lb, False,
                                   ((x0, y0), (1.0, 0.0), Lb / n, n))
    params["friction"] = f"{kd}:{f:g}" if kd == "coulomb" else kd
    params["gaps"] = "geom" if gap else "none"
    # expectations: a free beam on a flat support, loads on its axis
    if clamp:
        return None, "clamped beam: not judged"
    tot = B.totals()["beam"]
    V, Hx = -tot[1], tot[0]
    scale = math.hypot(*tot[:2])
    if scale == 0.0:
        return frozenset({0, 2}), "unloaded free beam"
    if V < -1e-6 * scale:
        return frozenset({2}), "beam pulled off"
    cap = f * V if kd == "coulomb" else (tresca * Lb if kd == "tresca" else 0.0)
    if cap == 0.0 and abs(Hx) <= 1e-6 * scale:
        return frozenset({0, 2}), "frictionless free beam, no axial load"
    if abs(Hx) > 1.02 * cap + 1e-6 * scale:
        return frozenset({2}), f"beam slides (|H|/cap = {abs(Hx) / cap if cap else math.inf:.3g})"
    if cap == 0.0:
        return frozenset({0, 2}), "frictionless free beam, no axial load"
    if abs(Hx) <= 0.5 * cap and V > 0:
        return frozenset({0}), f"free beam, |H|/cap = {abs(Hx) / cap:.2g}"
    return None, f"free beam, |H|/cap = {abs(Hx) / cap:.2g}"


# --------------------------------------------------------------------------- mutations

def _ifaces(doc):
    return doc.get("interfaces", [])


def _body(doc, name):
    return next(b for b in doc["bodies"] if b["name"] == name)


def _m_syntax(ch, doc, text, case):
    how = ch.choice("syntax", ["unclosed", "garbage", "dup key", "bad number"])
    lines = text.splitlines()
    if how == "unclosed":
        i = next(i for i, l in enumerate(lines) if l.startswith("[[bodies]]"))
        lines[i] = "[[bodies]"
    elif how == "garbage":
        lines.insert(ch.integer("garbage line", 1, len(lines) - 1), "this is not toml")
    elif how == "dup key":
        i = next(i for i, l in enumerate(lines) if l.startswith("material = "))
        lines.insert(i + 1, lines[i])
    else:
        i = next(i for i, l in enumerate(lines) if l.startswith("E = "))
        lines[i] = "E = 1.0e"
    return "syntax: " + how, "\n".join(lines) + "\n"


def _m_type(ch, doc, text, case):
    opts = ["E string", "n float", "friction string", "thickness string", "nodes float",
            "g string", "pressure bool", "bodies table", "gap bool", "name int",
            "normal string", "density list"]
    how = ch.choice("wrong type", opts)
    b0 = doc["bodies"][0]
    mats = doc["materials"]
    m0 = next(iter(mats.values()))
    ifs = _ifaces(doc)
    if how == "E string":
        m0["E"] = "stiff"
    elif how == "n float":
        mesh = next(iter(b0["mesh"].values()))
        if "n" not in mesh:
            return None
        mesh["n"] = [x + 0.5 for x in mesh["n"]] if isinstance(mesh["n"], list) else mesh["n"] + 0.5
    elif how == "friction string":
        ifs[0]["friction"] = "high"
        ifs[0].pop("tresca", None)
    elif how == "thickness string":
        if "line" in b0["mesh"]:
            return None
        b0["thickness"] = "1.0"
    elif how == "nodes float":
        ifs[0]["a"]["nodes"] = 3.5
    elif how == "g string":
        g = [t for t in doc.get("loads", []) if t["type"] == "gravity"]
        if not g:
            return None
        g[0]["g"] = "down"
    elif how == "pressure bool":
        e = [t for t in doc.get("loads", []) if t["type"] == "edge"]
        if not e:
            return None
        e[0]["pressure"] = True
    elif how == "bodies table":
        doc["bodies"] = {"x": doc["bodies"][0]}
    elif how == "gap bool":
        ifs[0]["gap"] = True
        ifs[0].pop("base_point", None)
    elif how == "name int":
        ifs[0]["name"] = 7
    elif how == "normal string":
        ifs[0]["normal"] = "up"
    else:
        m0["density"] = [1.0, 2.0]
    return "type: " + how


def _m_missing(ch, doc, text, case):
    how = ch.choice("missing", ["E", "mesh", "body name", "material", "side a", "load type",
                                "materials", "interface name", "rectangle n", "load body",
                                "support nodes", "side a nodes", "beam area"])
    b0 = doc["bodies"][0]
    ifs = _ifaces(doc)
    if how == "E":
        next(iter(doc["materials"].values())).pop("E")
    elif how == "mesh":
        b0.pop("mesh")
    elif how == "body name":
        b0.pop("name")
    elif how == "material":
        b0.pop("material")
    elif how == "side a":
        ifs[0].pop("a")
    elif how == "load type":
        if not doc.get("loads"):
            return None
        doc["loads"][0].pop("type")
    elif how == "materials":
        doc.pop("materials")
    elif how == "interface name":
        ifs[0].pop("name")
    elif how == "rectangle n":
        if "rectangle" not in b0["mesh"]:
            return None
        b0["mesh"]["rectangle"].pop("n")
    elif how == "load body":
        nl = [t for t in doc.get("loads", []) if t["type"] != "gravity"]
        if not nl:
            return None
        nl[0].pop("body")
    elif how == "support nodes":
        if not doc.get("supports"):
            return None
        doc["supports"][0].pop("nodes")
    elif how == "side a nodes":
        ifs[0]["a"].pop("nodes")
    else:
        fr = [b for b in doc["bodies"] if "line" in b["mesh"]]
        if not fr:
            return None
        fr[0].pop("area")
    return "missing: " + how


def _m_name(ch, doc, text, case):
    how = ch.choice("bad name", ["material typo", "side body", "load body", "group",
                                 "load type", "element", "algorithm", "unknown key",
                                 "plane", "case", "support body", "dofs", "edge group",
                                 "gravity body", "top-level key", "mesh kind"])
    b0 = doc["bodies"][0]
    ifs = _ifaces(doc)
    loads = doc.get("loads", [])
    if how == "material typo":
        b0["material"] = b0["material"] + "x"
    elif how == "side body":
        ifs[0]["a"]["body"] = "nobody"
    elif how == "load body":
        nl = [t for t in loads if t["type"] != "gravity"]
        if not nl:
            return None
        nl[0]["body"] = nl[0]["body"].upper() + "_"
    elif how == "group":
        if not isinstance(ifs[0]["a"]["nodes"], str):
            return None
        ifs[0]["a"]["nodes"] = ifs[0]["a"]["nodes"][:-1]
    elif how == "load type":
        if not loads:
            return None
        loads[0]["type"] = "pressure"
    elif how == "element":
        b0["element"] = "q9"   # no such element (q8 is one since issue 13)
    elif how == "algorithm":
        doc["solver"] = {"algorithm": "newton"}
    elif how == "unknown key":
        ifs[0]["fricton"] = ifs[0].pop("friction", 0.3)
    elif how == "plane":
        if "line" in b0["mesh"]:
            return None
        b0["plane"] = "stres"
    elif how == "case":
        doc["cases"] = {"dead": 1.0}
    elif how == "support body":
        if not doc.get("supports"):
            return None
        doc["supports"][0]["body"] = "ghost"
    elif how == "dofs":
        if not doc.get("supports"):
            return None
        doc["supports"][0]["dofs"] = "uw"
    elif how == "edge group":
        e = [t for t in loads if t["type"] == "edge"]
        if not e:
            return None
        e[0]["edges"] = "roof"
    elif how == "gravity body":
        g = [t for t in loads if t["type"] == "gravity"]
        if not g:
            return None
        g[0]["bodies"] = ["nobody"]
    elif how == "top-level key":
        doc["interface"] = copy.deepcopy(ifs)
    else:
        k = next(iter(b0["mesh"]))
        b0["mesh"] = {"rectangel" if k == "rectangle" else k + "s": b0["mesh"][k]}
    return "name: " + how


def _m_value(ch, doc, text, case):
    how = ch.choice("bad value", ["E negative", "E zero", "nu 0.5", "nu -1", "density negative",
                                  "thickness zero", "n zero", "x reversed", "friction negative",
                                  "tresca negative", "friction and tresca", "gap negative",
                                  "gap expression negative", "gap expression forbidden",
                                  "gap expression syntax", "gap array length", "normal zero",
                                  "match_tol negative", "max_steps zero", "duplicate body",
                                  "duplicate interface", "self contact", "node on two interfaces",
                                  "empty selection", "base_point with b", "empty cases",
                                  "area on continuum", "corners clockwise", "inertia negative"])
    b0 = doc["bodies"][0]
    m0 = next(iter(doc["materials"].values()))
    ifs = _ifaces(doc)
    i0 = ifs[0]
    if how == "E negative":
        m0["E"] = -abs(m0["E"])
    elif how == "E zero":
        m0["E"] = 0.0
    elif how == "nu 0.5":
        m0["nu"] = 0.5
    elif how == "nu -1":
        m0["nu"] = -1.0
    elif how == "density negative":
        m0["density"] = -1000.0
    elif how == "thickness zero":
        if "line" in b0["mesh"]:
            return None
        b0["thickness"] = 0.0
    elif how == "n zero":
        mesh = next(iter(b0["mesh"].values()))
        if "n" not in mesh:
            return None
        mesh["n"] = [0, mesh["n"][1]] if isinstance(mesh["n"], list) else 0
    elif how == "x reversed":
        if "rectangle" not in b0["mesh"]:
            return None
        r = b0["mesh"]["rectangle"]
        r["x"] = r["x"][::-1]
    elif how == "friction negative":
        i0.pop("tresca", None)
        i0["friction"] = -0.2
    elif how == "tresca negative":
        i0.pop("friction", None)
        i0["tresca"] = -1.0
    elif how == "friction and tresca":
        i0["friction"] = 0.3
        i0["tresca"] = 1.0e5
    elif how == "gap negative":
        i0.pop("base_point", None)
        i0["gap"] = -1e-3
    elif how == "gap expression negative":
        i0.pop("base_point", None)
        i0["gap"] = "x - 1.0e12"
    elif how == "gap expression forbidden":
        i0.pop("base_point", None)
        i0["gap"] = "__import__('os').getcwd()"
    elif how == "gap expression syntax":
        i0.pop("base_point", None)
        i0["gap"] = "x**"
    elif how == "gap array length":
        i0.pop("base_point", None)
        i0["gap"] = [0.0, 0.0]  # every side has more than two nodes? not always
        if _n_side_nodes(doc, i0) == 2:
            i0["gap"] = [0.0, 0.0, 0.0]
    elif how == "normal zero":
        i0["normal"] = [0.0, 0.0]
    elif how == "match_tol negative":
        i0["match_tol"] = -0.05
    elif how == "max_steps zero":
        doc["solver"] = {"max_steps": 0}
    elif how == "duplicate body":
        doc["bodies"].append(copy.deepcopy(b0))
    elif how == "duplicate interface":
        d = copy.deepcopy(i0)
        ifs.append(d)
    elif how == "self contact":
        if "b" not in i0:
            return None
        i0["b"]["body"] = i0["a"]["body"]
    elif how == "node on two interfaces":
        d = copy.deepcopy(i0)
        d["name"] = i0["name"] + "#2"
        ifs.append(d)
    elif how == "empty selection":
        i0["a"]["nodes"] = {"box": [1e9, 2e9, 1e9, 2e9]}
    elif how == "base_point with b":
        if "b" not in i0:
            return None
        i0["base_point"] = [0.0, 0.0]
    elif how == "empty cases":
        doc["cases"] = {}
    elif how == "area on continuum":
        if "line" in b0["mesh"]:
            return None
        b0["area"] = 1.0
    elif how == "corners clockwise":
        if "quadrilateral" not in b0["mesh"]:
            return None
        b0["mesh"]["quadrilateral"]["corners"] = b0["mesh"]["quadrilateral"]["corners"][::-1]
    else:
        fr = [b for b in doc["bodies"] if b.get("element") == "beam"]
        if not fr:
            return None
        fr[0]["inertia"] = -1.0
    return "value: " + how


def _n_side_nodes(doc, iface) -> int:
    b = _body(doc, iface["a"]["body"])
    mesh = b["mesh"]
    if "line" in mesh:
        return mesh["line"]["n"] + 1
    k = next(iter(mesh.values()))
    return k["n"][0] + 1 if "n" in k else 2


def _m_nonfinite(ch, doc, text, case):
    how = ch.choice("non-finite", ["E nan", "E inf", "pressure nan", "pressure inf",
                                   "friction inf", "friction nan", "gap nan", "gap inf",
                                   "fx inf", "g nan", "density inf", "coordinate nan",
                                   "tresca inf", "thickness inf", "nu nan", "factor nan"])
    m0 = next(iter(doc["materials"].values()))
    ifs = _ifaces(doc)
    loads = doc.get("loads", [])
    b0 = doc["bodies"][0]
    if how == "E nan":
        m0["E"] = math.nan
    elif how == "E inf":
        m0["E"] = math.inf
    elif how in ("pressure nan", "pressure inf"):
        e = [t for t in loads if t["type"] in ("edge", "beam")]
        if not e:
            return None
        key = "pressure" if e[0]["type"] == "edge" else "qy"
        e[0][key] = math.nan if how.endswith("nan") else math.inf
    elif how == "friction inf":
        ifs[0].pop("tresca", None)
        ifs[0]["friction"] = math.inf
    elif how == "friction nan":
        ifs[0].pop("tresca", None)
        ifs[0]["friction"] = math.nan
    elif how in ("gap nan", "gap inf"):
        ifs[0].pop("base_point", None)
        ifs[0]["gap"] = math.nan if how.endswith("nan") else math.inf
    elif how == "fx inf":
        n = [t for t in loads if t["type"] == "nodal"]
        if not n:
            return None
        n[0]["fx"] = math.inf
    elif how == "g nan":
        g = [t for t in loads if t["type"] == "gravity"]
        if not g:
            return None
        g[0]["g"] = [math.nan, -9.81]
    elif how == "density inf":
        m0["density"] = math.inf
    elif how == "coordinate nan":
        mesh = next(iter(b0["mesh"].values()))
        if "x" in mesh:
            mesh["x"] = [mesh["x"][0], math.nan]
        elif "to" in mesh:
            mesh["to"] = [math.nan, mesh["to"][1]]
        else:
            mesh["corners"][1] = [math.nan, mesh["corners"][1][1]]
    elif how == "tresca inf":
        ifs[0].pop("friction", None)
        ifs[0]["tresca"] = math.inf
    elif how == "thickness inf":
        if "line" in b0["mesh"]:
            return None
        b0["thickness"] = math.inf
    elif how == "nu nan":
        m0["nu"] = math.nan
    else:
        cases = {t.get("case", "default") for t in loads} or {"default"}
        if not loads:
            return None
        doc["cases"] = {c: math.nan for c in cases}
    return "non-finite: " + how


def _m_geometry(ch, doc, text, case):
    """Inputs that build but are geometrically wrong for contact (the mesh mismatch with
    node-to-node contact asked for)."""
    two = [t for t in _ifaces(doc) if "b" in t]
    how = ch.choice("geometry", ["mesh mismatch", "overhang", "penetration",
                                 "reversed normal", "side a wrong face", "side b wrong face"])
    if how in ("mesh mismatch", "overhang", "penetration", "side b wrong face") and not two:
        return None
    if how == "mesh mismatch":
        b = _body(doc, two[0]["a"]["body"])
        if "rectangle" not in b["mesh"]:
            return None
        r = b["mesh"]["rectangle"]
        # shift side A by 0.3 of its element size: no node faces a node of B, which is
        # an error where node-to-node contact is asked for (by default mortar links it)
        dx = (r["x"][1] - r["x"][0]) / r["n"][0]
        r["x"] = [r["x"][0] + 0.3 * dx, r["x"][1] + 0.3 * dx]
        two[0].pop("gap", None)
        two[0]["method"] = "node-to-node"
        if isinstance(two[0]["b"]["nodes"], dict):
            two[0]["b"]["nodes"] = "top"
    elif how == "overhang":
        b = _body(doc, two[0]["a"]["body"])
        lower = _body(doc, two[0]["b"]["body"])
        if "rectangle" not in b["mesh"] or "rectangle" not in lower["mesh"]:
            return None
        r, rl = b["mesh"]["rectangle"], lower["mesh"]["rectangle"]
        dx = (r["x"][1] - r["x"][0]) / r["n"][0]
        x0 = rl["x"][1] - (r["n"][0] - 1) * dx     # the last node one cell beyond B
        r["x"] = [x0, x0 + r["n"][0] * dx]
        two[0]["b"]["nodes"] = "top"
    elif how == "penetration":
        b = _body(doc, two[0]["a"]["body"])
        if "rectangle" not in b["mesh"]:
            return None
        r = b["mesh"]["rectangle"]
        if isinstance(two[0]["a"]["nodes"], dict):
            two[0]["a"]["nodes"] = "bottom"
        # move side A into B along the interface's normal by 1 % of A's size that way
        # (A's bottom face down, its right face to the right, ...): a shift along the
        # face only offsets the meshes, which mortar links (valid input since issue 13)
        axis, sign = {"bottom": ("y", -1.0), "top": ("y", 1.0), "left": ("x", -1.0),
                      "right": ("x", 1.0)}.get(two[0]["a"]["nodes"], ("y", -1.0))
        size = r[axis][1] - r[axis][0]
        r[axis] = [r[axis][0] + sign * 0.01 * size, r[axis][1] + sign * 0.01 * size]
        two[0].pop("gap", None)
    elif how == "reversed normal":
        t = _ifaces(doc)[0]
        n = case.interfaces[t["name"]].normal
        t["normal"] = [-n[0], -n[1]]
        if "base_point" in t:
            t.pop("base_point")
    elif how == "side a wrong face":
        t = _ifaces(doc)[0]
        a = _body(doc, t["a"]["body"])
        if "line" in a["mesh"]:
            return None
        flip = {"bottom": "top", "right": "left"}
        cur = t["a"]["nodes"] if isinstance(t["a"]["nodes"], str) else "bottom"
        t["a"]["nodes"] = flip.get(cur, "top")
        t.pop("gap", None)
        t.pop("base_point", None)
        for s in doc.get("supports", []):
            if s["body"] == a["name"] and s["nodes"] == t["a"]["nodes"]:
                return None
    else:
        t = two[0]
        b = _body(doc, t["b"]["body"])
        flip = {"top": "bottom", "left": "right"}
        cur = t["b"]["nodes"] if isinstance(t["b"]["nodes"], str) else "top"
        t["b"]["nodes"] = flip.get(cur, "bottom")
        t.pop("normal", None)
    return "geometry: " + how


MUTATIONS = {"syntax": _m_syntax, "type": _m_type, "missing": _m_missing, "name": _m_name,
             "value": _m_value, "non-finite": _m_nonfinite, "geometry": _m_geometry}


# --------------------------------------------------------------------------- generate

def generate(ch, *, small: bool = False, broken: bool | None = None,
             family: str | None = None, broken_rate: float = 0.25) -> Case:
    """A random model. ``broken``: True for a deliberately broken input, False for a valid
    one, None to decide at random (``broken_rate``). ``small``: meshes of at most about
    20 × 10 cells (the hypothesis test)."""
    fam = family or ch.choice("family", FAMILIES, weights=[3, 3, 2, 2, 1.5, 1.5, 1])
    params = {"family": fam}
    B = _Builder(f"fuzz {fam}")
    if fam in ("base", "block", "layer", "stack3"):
        names, free, sup_top, n_n, n_t = _stack(ch, B, fam, small, params)
        expect_fn = lambda: _judge_stack(B, names, free, sup_top, n_n, n_t)
    elif fam == "plates":
        res = _plates(ch, B, small, params)
        expect_fn = lambda: res
    else:
        res = _beams(ch, B, fam, small, params)
        expect_fn = lambda: res
    solver = {}
    alg = ch.choice("file algorithm", [None, "compression", "load"], weights=[2, 1, 1])
    if alg:
        solver["algorithm"] = alg
    small_steps = ch.boolean("small max_steps", 0.05)
    if small_steps:
        solver["max_steps"] = ch.integer("max_steps", 1, 3)
    elif ch.boolean("max_steps", 0.1):
        solver["max_steps"] = 100000
    doc = B.finish(solver)
    expect, why = expect_fn()
    if small_steps and expect is not None:
        expect = frozenset(expect | {3})
        why += "; small max_steps"
    params["file_algorithm"] = alg or "compression"
    totals = B.totals()
    case = Case(fam, doc, to_toml(doc), params, None, None, expect, why,
                dict(B.binfo), dict(B.iinfo), totals)
    if broken is None:
        broken = ch.boolean("broken", broken_rate)
    if broken:
        for _ in range(30):
            cls = ch.choice("broken class", list(MUTATIONS))
            d = copy.deepcopy(doc)
            if cls == "syntax":
                kind, text = _m_syntax(ch, d, to_toml(d), case)
            else:
                kind = MUTATIONS[cls](ch, d, None, case)
                text = to_toml(d) if kind else None
            if kind:
                break
        else:   # always applicable
            d = copy.deepcopy(doc)
            next(iter(d["materials"].values()))["E"] = -1.0
            kind, text, cls = "value: E negative", to_toml(d), "value"
        case.doc, case.text, case.broken, case.broken_class = d, text, kind, cls
        case.expect, case.expect_why = frozenset({1}), "deliberately broken input"
    case.params["broken"] = case.broken or ""
    return case


# --------------------------------------------------------------------------- results

def _key_of(header: str) -> str:
    return header.split(" [")[0].strip()


def _float(s):
    try:
        return float(s) if s != "" else math.nan
    except ValueError:
        return math.nan


def read_results(out: Path) -> dict:
    """contact.csv, nodes.csv and summary.json of a result directory."""
    out = Path(out)
    res = {"pairs": [], "nodes": {}, "summary": None}
    with open(out / "contact.csv", newline="") as fh:
        rows = list(csv.reader(fh))
    head = [_key_of(h) for h in rows[0]]
    for r in rows[1:]:
        d = dict(zip(head, r))
        for k in ("x", "y", "x_n", "x_t", "gap", "slip", "sigma_n", "tau"):
            d[k] = _float(d.get(k, ""))
        for k in ("pair", "node_a", "node_b", "direction"):
            d[k] = int(d[k]) if d.get(k, "") not in ("", None) else None
        res["pairs"].append(d)
    with open(out / "nodes.csv", newline="") as fh:
        rows = list(csv.reader(fh))
    head = [_key_of(h) for h in rows[0]]
    for r in rows[1:]:
        d = dict(zip(head, r))
        node = int(d["node"])
        res["nodes"][node] = (d["body"], _float(d["x"]), _float(d["y"]), _float(d["ux"]),
                              _float(d["uy"]))
    try:
        res["summary"] = json.loads((out / "summary.json").read_text())
    except (OSError, ValueError):
        res["summary"] = None
    return res


# Tolerances of the independent re-verification. Every check is a relative value; it
# fails *severely* (a silent wrong answer) above SEVERE, and *strictly* (an imprecise
# answer: worse than the 1e-8 the tool's own checks promise; 1e-9 for penetration, as
# the tool's own limit) above STRICT.
STRICT = {"tension": 1e-8, "cone": 1e-8, "penetration": 1e-9, "complementarity": 1e-8,
          "gap vs u": 1e-8, "slip vs u": 1e-8, "slip law": 1e-8, "equilibrium": 1e-8,
          "moment": 1e-8}
SEVERE = 1e-6
CONE_REL = 1e-6             # |x_t| <= f x_n (1 + CONE_REL) + slack


def verify(case: Case, res: dict) -> tuple[list[str], dict]:
    """Re-verify a solved result against what the generator knows. Returns the failed
    checks (text, each starting with "SEVERE" or "strict") and the worst relative value
    of every check.

    Scales: forces relative to ``Fs`` = the largest of the applied load resultants and
    the contact forces; lengths relative to ``U`` = max |u| (nodes.csv) + the largest
    initial gap. Checks: (a) equilibrium (forces per direction and moment) of every body
    held only by contact, against its applied loads; (b) x_n >= 0 and the friction cone
    (Coulomb f x_n, Tresca τ × tributary length × thickness, frictionless 0); (c) no
    penetration; (d) complementarity x_n·gap; (e) gap and slip against g0 + n·δ and t·δ
    from the displacements; (f) a closed pair that slipped is at the friction limit,
    against the slip; the number of pairs per interface; finite values."""
    fails, worst = [], {}
    pairs, nodes = res["pairs"], res["nodes"]

    def check(key, value, text):
        worst[key] = max(worst.get(key, 0.0), value)
        if value > SEVERE:
            fails.append(f"SEVERE {key}: {text} (rel {value:.2e})")
        elif value > STRICT[key]:
            fails.append(f"strict {key}: {text} (rel {value:.2e})")

    loads = case.loads
    load_scale = max([math.hypot(v[0], v[1]) for v in loads.values()] + [0.0])
    X = max([abs(p["x_n"]) for p in pairs if math.isfinite(p["x_n"])] + [0.0])
    T = max([abs(p["x_t"]) for p in pairs if math.isfinite(p["x_t"])] + [0.0])
    Fs = max(load_scale, X, T, 1e-300)
    umax = max([math.hypot(n[3], n[4]) for n in nodes.values()
                if math.isfinite(n[3]) and math.isfinite(n[4])] + [0.0])
    g0s = []
    for p in pairs:
        info = case.interfaces.get(p["interface"])
        g0s.append(info.gap(p["x"], p["y"]) if info is not None and info.gap else 0.0)
    # a gap is known to the round-off of the coordinates it comes from: below 16 eps
    # |x| (a beam lying on a base at every node, all sticking, moves by nothing) that
    # resolution is the displacement scale, not the round-off of zero
    xmax = max([max(abs(n[1]), abs(n[2])) for n in nodes.values()
                if math.isfinite(n[1]) and math.isfinite(n[2])] + [0.0])
    U = max(umax + max(g0s + [0.0]), 16 * 2.220446049250313e-16 * xmax) + 1e-300
    worst["F scale"], worst["U scale"] = Fs, U
    size = max([b.size for b in case.bodies.values()] + [1e-300])
    worst["u/size"] = umax / size          # >> 1: a "solution" far outside small strains
    bad = [p["pair"] for p in pairs
           if not all(math.isfinite(p[k]) for k in ("x", "y", "x_n", "x_t", "gap", "slip"))]
    if bad:
        fails.append(f"SEVERE finite: non-finite contact values at pairs {bad[:5]}")
    badn = [k for k, n in nodes.items() if not (math.isfinite(n[3]) and math.isfinite(n[4]))]
    if badn:
        fails.append(f"SEVERE finite: non-finite displacements at nodes {badn[:5]}")
    if bad or badn:
        return fails, worst
    counts = {}
    for p in pairs:
        counts[p["interface"]] = counts.get(p["interface"], 0) + 1
    for name, info in case.interfaces.items():
        if info.n_pairs is not None and counts.get(name, 0) != info.n_pairs:
            fails.append(f"SEVERE pairs: {name} has {counts.get(name, 0)} pairs, expected "
                         f"{info.n_pairs}")
    unknown = set(counts) - set(case.interfaces)
    if unknown:
        fails.append(f"SEVERE pairs: unknown interfaces {sorted(unknown)}")
        return fails, worst
    acc = collections.defaultdict(lambda: [0.0, 0.0, 0.0])  # contact Fx, Fy, M on a body
    mag = collections.defaultdict(float)                     # Σ |pair force| on a body
    trib = _tributary(pairs, case)
    # the pairs the tool took the friction link from (its notes say where: a node that
    # can move one way only, or whose tangential motion is supported): frictionless there
    notes = (res.get("summary") or {}).get("notes") or []
    no_friction = set()
    for note in notes:
        found = re.match(r"the pair of (.+) at x = (\S+), y = (\S+) has no friction link",
                         note)
        if found:
            no_friction.add((found.group(1), found.group(2), found.group(3).rstrip(",")))
    for i, p in enumerate(pairs):
        info = case.interfaces[p["interface"]]
        if (p["interface"], f"{p['x']:.4g}", f"{p['y']:.4g}") in no_friction:
            info = dataclasses.replace(info, kind="frictionless")
        n = info.normal
        t = (n[1], -n[0])
        xn, xt, gap, slip = p["x_n"], p["x_t"], p["gap"], p["slip"]
        g0 = g0s[i]
        tag = f"pair {p['pair']} ({p['interface']}, x = {p['x']:.4g}, y = {p['y']:.4g})"
        # (b) sign of x_n and the friction cone
        check("tension", max(0.0, -xn) / Fs, f"{tag} x_n = {xn:.6g}")
        if info.kind == "coulomb":
            lim = info.f * max(xn, 0.0)
        elif info.kind == "tresca":
            lim = info.tresca * trib[i] * info.thickness
        else:
            lim = 0.0
        check("cone", max(0.0, abs(xt) - lim * (1 + CONE_REL)) / Fs,
              f"{tag} |x_t| = {abs(xt):.6g} > {info.kind} limit {lim:.6g}")
        # (c) penetration, (d) complementarity
        check("penetration", max(0.0, -gap) / U, f"{tag} gap = {gap:.6g}")
        check("complementarity", max(xn, 0.0) / Fs * max(gap, 0.0) / U,
              f"{tag} x_n = {xn:.6g} with gap = {gap:.6g}")
        # (e) kinematics from nodes.csv
        na = nodes.get(p["node_a"])
        nb = nodes.get(p["node_b"]) if p["node_b"] is not None and p["node_b"] >= 0 else None
        if na is None or (p["node_b"] is not None and p["node_b"] >= 0 and nb is None):
            fails.append(f"SEVERE kinematics: {tag}: nodes not in nodes.csv")
            continue
        ub = (nb[3], nb[4]) if nb is not None else (0.0, 0.0)
        d = (na[3] - ub[0], na[4] - ub[1])
        g_u = g0 + n[0] * d[0] + n[1] * d[1]
        s_u = t[0] * d[0] + t[1] * d[1]
        check("gap vs u", abs(gap - g_u) / U, f"{tag} gap {gap:.6g} but g0 + n·δ = {g_u:.6g}")
        if info.kind != "frictionless":
            check("slip vs u", abs(slip - s_u) / U, f"{tag} slip {slip:.6g} but t·δ = {s_u:.6g}")
            # (f) a closed pair that slipped is at the limit, against the slip
            closed = info.kind == "tresca" or xn > 1e-6 * Fs
            if closed and abs(slip) > 1e-6 * U:
                check("slip law", max(0.0, lim * (1 - CONE_REL) - abs(xt)) / Fs,
                      f"{tag} slips {slip:.3g} with |x_t| = {abs(xt):.6g} below the limit "
                      f"{lim:.6g}")
                if xt * slip > 0:
                    check("slip law", abs(xt) / Fs, f"{tag} x_t = {xt:.6g} along the slip "
                                                    f"{slip:.3g}")
        # (a) the forces on the bodies
        f = (xn * n[0] + xt * t[0], xn * n[1] + xt * t[1])
        acc[info.a][0] += f[0]
        acc[info.a][1] += f[1]
        acc[info.a][2] += _cross((na[1], na[2]), f)
        mag[info.a] += math.hypot(*f)
        if info.b is not None:
            mag[info.b] += math.hypot(*f)
            acc[info.b][0] -= f[0]
            acc[info.b][1] -= f[1]
            acc[info.b][2] -= _cross((nb[1], nb[2]), f)
    for name, b in case.bodies.items():
        if not b.contact_only:
            continue
        F = loads.get(name, (0.0, 0.0, 0.0))
        res_f = (F[0] + acc[name][0], F[1] + acc[name][1])
        res_m = F[2] + acc[name][2]
        # the scale: the applied load, or the sum of the pair forces on the body (a
        # middle block passes on more than its own load); at least a millionth of the
        # model's load (an unloaded body's forces are round-off of its neighbours')
        scale = max(math.hypot(F[0], F[1]), mag[name], 1e-6 * Fs, 1e-300)
        for k, comp in ((0, "x"), (1, "y")):
            check("equilibrium", abs(res_f[k]) / scale,
                  f"body {name!r}: applied F{comp} = {F[k]:.6g}, contact {acc[name][k]:.6g}")
        check("moment", abs(res_m) / (scale * b.size),
              f"body {name!r}: applied M = {F[2]:.6g}, contact {acc[name][2]:.6g}")
    return fails, worst


def _tributary(pairs, case) -> list[float]:
    """Tributary length of every pair: from the generator's face (half a cell at the
    ends of the side, else a cell), or else half the distances to its neighbours along
    the face (side-A nodes of one interface, sorted along the tangent)."""
    out = [0.0] * len(pairs)
    by = {}
    for i, p in enumerate(pairs):
        info = case.interfaces.get(p["interface"])
        if info is not None and info.face is not None:
            out[i] = _face_tributary(info.face, p["x"], p["y"])
            continue
        by.setdefault(p["interface"], []).append(i)
    for name, idx in by.items():
        info = case.interfaces.get(name)
        if info is None:
            continue
        n = info.normal
        t = (n[1], -n[0])
        s = sorted(((pairs[i]["x"] * t[0] + pairs[i]["y"] * t[1], i) for i in idx))
        for k, (sk, i) in enumerate(s):
            left = (sk - s[k - 1][0]) / 2 if k > 0 else 0.0
            right = (s[k + 1][0] - sk) / 2 if k + 1 < len(s) else 0.0
            out[i] = left + right
    return out


def case_from_header(text: str, name: str = "reproducer") -> Case:
    """A :class:`Case` from the comment header of a reproducer file
    (``tools/fuzz_cases/*.toml``)::

        # expect-exit: 0            (the exit codes a correct tool may give)
        # expect-body: upper Fx=0 Fy=-2000 M=-4000 size=2.2   (a body held only by
        #              contact: its applied load resultant, moment about the origin)
        # expect-interface: upper|lower a=upper b=lower normal=0,1 law=coulomb f=0.5
        #              [tresca=<stress> thickness=1 gap=<g0>]   (b=- for a rigid base)
        # run: --algorithm load     (extra options of contactlcp solve)
        # expect-warning: TEXT      (a warning line of the output must contain TEXT)
    """
    case = Case(name, {}, text, {"family": name})
    case.expect, case.run = None, []
    case.warning = None
    for line in text.splitlines():
        if not line.startswith("#"):
            continue
        body = line[1:].strip()
        key, _, rest = body.partition(":")
        words = rest.split()
        if key == "expect-exit":
            case.expect = frozenset(int(w) for w in words)
        elif key == "run":
            case.run = words
        elif key == "expect-warning":
            case.warning = body.split(":", 1)[1].strip()
        elif key == "expect-body":
            kv = dict(w.split("=", 1) for w in words[1:])
            F = (float(kv.get("Fx", 0)), float(kv.get("Fy", 0)), float(kv.get("M", 0)))
            case.bodies[words[0]] = BodyInfo(words[0], "continuum", float(kv.get("size", 1)))
            case.loads[words[0]] = F
        elif key == "expect-interface":
            kv = dict(w.split("=", 1) for w in words[1:])
            n = tuple(float(v) for v in kv["normal"].split(","))
            g = float(kv.get("gap", 0.0))
            case.interfaces[words[0]] = IfaceInfo(
                words[0], kv["a"], None if kv.get("b", "-") == "-" else kv["b"], n,
                kv.get("law", "coulomb"), float(kv.get("f", 0)), float(kv.get("tresca", 0)),
                float(kv.get("thickness", 1)), (lambda x, y, g=g: g))
    return case


def held_tangentially(case: Case) -> dict:
    """Which bodies are held along their contact faces: a support, or a friction
    (Coulomb f > 0, Tresca) interface to a held body or a rigid base."""
    held = {n: not b.contact_only for n, b in case.bodies.items()}
    for _ in range(len(held) + 1):
        for i in case.interfaces.values():
            if i.kind == "frictionless":
                continue
            if i.b is None or held.get(i.b):
                held[i.a] = True
            if held.get(i.a) and i.b is not None:
                held[i.b] = True
    return held


#: the warnings of the tool that name suspect geometry (contact/pairs.py)
SUSPECT_WARNINGS = ("faces away from side B", "points from side A into side B",
                    "more than half the depth of the body")


def classify(case: Case, rc: int | None, stdout: str, stderr: str, timed_out: bool,
             verification: list[str] | None) -> list[str]:
    """The failure classes of one run (empty: as it should be)."""
    out = []
    if timed_out:
        return ["timeout"]
    if "Traceback" in stderr:
        out.append("traceback")
    if "internal error" in stderr:
        out.append("internal error")
    if rc not in (0, 1, 2, 3):
        out.append(f"undocumented exit code {rc}")
    if case.broken:
        # valid-but-suspect geometry (a reversed normal, side A on the wrong face) may
        # load and solve if a warning names the mistake (issue 9: "a warning printed
        # with the result, or an error")
        warned = any(w in stdout for w in SUSPECT_WARNINGS)
        if rc == 3 and not warned:
            out.append("exit 3 on bad input")
        elif rc in (0, 2) and not warned:
            out.append(f"bad input accepted (exit {rc}): {case.broken}")
        return out
    free = [n for n, h in held_tangentially(case).items() if not h]
    if rc == 1:
        # a body free to slide on frictionless contacts: rejecting it as a mechanism
        # of the model (exit 1, "can move freely" / "singular") is accepted behaviour
        if not (free and ("freely" in stderr or "singular" in stderr)):
            out.append("valid input rejected (exit 1)")
    elif rc == 3 and "internal error" not in stderr and (case.expect is None
                                                         or 3 not in case.expect):
        small_limit = (case.doc.get("solver", {}).get("max_steps") or 10**9) <= 3
        if not (small_limit and "step limit" in stdout):
            out.append("failed on a valid model (exit 3)")
    elif case.expect is not None and rc in (0, 2) and rc not in case.expect:
        out.append("false mechanism (exit 2)" if rc == 2 else "false solved (exit 0)")
    if rc == 0 and verification:
        if any(v.startswith("SEVERE") for v in verification):
            out.append("silent wrong answer")
        else:
            out.append("imprecise answer")
    return out
