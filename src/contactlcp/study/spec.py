"""Study specifications: which parameters vary over which values, and the cases.

A parameter's values are given as

* ``"a:b:n"`` — ``n`` points from ``a`` to ``b`` (``numpy.linspace``);
* ``"v1,v2,…"`` (or a TOML array) — the values as listed (numbers, or text such as
  ``compression,load``);
* a table ``{ normal = [mean, sd], n = 500, seed = 1 }`` or
  ``{ uniform = [lo, hi], n = 500, seed = 1 }`` — ``n`` random draws of a
  ``numpy.random.Generator`` seeded with ``seed`` (default 0), the same draws every run.

The cases: by default the grid (cartesian product) of the listed parameters, crossed with
the sampled ones, which are drawn together (case ``i`` has draw ``i`` of each: they must
have the same ``n``). With ``zip`` every parameter has the same number of values and case
``i`` takes the ``i``-th of each.

In a model file the same as a table (``contactlcp solve`` ignores it)::

    [study]
    zip = false                                   # optional
    [study.vary]
    "interfaces.joint.friction" = "0.2:0.6:9"
    "loads.push.factor" = [0.5, 1.0, 1.5]
    "interfaces.base.friction" = { normal = [0.45, 0.05], n = 500, seed = 1 }

On the command line, ``--vary PATH=VALUES`` (repeatable) and ``--zip``; ``--vary``
replaces the file's ``[study.vary]``.
"""

from __future__ import annotations

import itertools
import math
import tomllib
from dataclasses import dataclass, field

import numpy as np

from contactlcp.errors import ModelError
from contactlcp.io.fields import FileError, Table, describe, is_finite, quote
from contactlcp.study.paths import Target, resolve

__all__ = ["Parameter", "Study", "parse_values", "parse_vary", "parse_vary_options",
           "study_table", "make_study", "DISTRIBUTIONS", "MAX_CASES"]

#: the random distributions of a sampled parameter and their two numbers
DISTRIBUTIONS = {"normal": "[mean, standard deviation]", "uniform": "[low, high]"}
#: the most cases of one study
MAX_CASES = 1_000_000
_SAMPLE_KEYS = tuple(DISTRIBUTIONS) + ("n", "seed")
_zip = zip          # make_study's argument ``zip`` hides the builtin


@dataclass
class Parameter:
    """A varied parameter: its ``target`` in the document, its ``values`` (a list), and for
    a sampled one the ``sampling`` as given (``{"normal": [m, s], "n": 500, "seed": 1}``)."""

    target: Target
    values: list
    sampling: dict | None = None

    @property
    def path(self) -> str:
        return self.target.path

    @property
    def sampled(self) -> bool:
        return self.sampling is not None


@dataclass
class Study:
    """The parameters and the cases (``cases[i]`` one value per parameter, in order)."""

    parameters: list[Parameter]
    cases: list[tuple]
    zip: bool = False
    notes: list[str] = field(default_factory=list)

    @property
    def sampled(self) -> bool:
        return any(p.sampled for p in self.parameters)

    def values(self, i: int) -> dict[Target, object]:
        return {p.target: v for p, v in zip(self.parameters, self.cases[i])}


def _number(text: str, what: str):
    try:
        v = float(text)
    except ValueError:
        raise ModelError(f"{what}: {quote(text)} is not a number") from None
    if not math.isfinite(v):
        raise ModelError(f"{what}: {quote(text)} is not a finite number")
    return v


def _item(text: str):
    """A listed value: a number where it reads as one, else the text (``load``)."""
    text = text.strip()
    try:
        v = float(text)
    except ValueError:
        if text.lower() in ("true", "false"):
            return text.lower() == "true"
        return text.strip('"')
    if not math.isfinite(v):
        raise ModelError(f"{quote(text)} is not a finite number")
    return int(text) if text.lstrip("+-").isdigit() else v


def _sample(spec: dict, what: str) -> list[float]:
    unknown = [k for k in spec if k not in _SAMPLE_KEYS]
    if unknown:
        raise ModelError(f"{what}: unknown key {quote(unknown[0])} of a sampled parameter; "
                         f"known: {', '.join(_SAMPLE_KEYS)}")
    kinds = [k for k in DISTRIBUTIONS if k in spec]
    if len(kinds) != 1:
        raise ModelError(f"{what}: give exactly one distribution: "
                         + ", ".join(f"{k} = {v}" for k, v in DISTRIBUTIONS.items()))
    kind = kinds[0]
    pair = spec[kind]
    if not (isinstance(pair, list) and len(pair) == 2 and all(is_finite(v) for v in pair)):
        raise ModelError(f"{what}: {kind} = {DISTRIBUTIONS[kind]}, two numbers; got "
                         f"{describe(pair)}")
    n, seed = spec.get("n"), spec.get("seed", 0)
    if not (isinstance(n, int) and not isinstance(n, bool) and 1 <= n <= MAX_CASES):
        raise ModelError(f"{what}: n = the number of draws, an integer 1 … {MAX_CASES:,}; "
                         f"got {describe(n) if 'n' in spec else 'none'}")
    if not (isinstance(seed, int) and not isinstance(seed, bool) and seed >= 0):
        raise ModelError(f"{what}: seed = an integer >= 0; got {describe(seed)}")
    a, b = (float(v) for v in pair)
    rng = np.random.default_rng(seed)
    if kind == "normal":
        if b < 0:
            raise ModelError(f"{what}: the standard deviation {b:g} is negative")
        draws = rng.normal(a, b, n)
    else:
        if b < a:
            raise ModelError(f"{what}: uniform = [low, high] with low <= high; got [{a:g}, {b:g}]")
        draws = rng.uniform(a, b, n)
    return [float(v) for v in draws]


def parse_values(value, what: str) -> tuple[list, dict | None]:
    """``(values, sampling)`` of one parameter's specification: a string ``a:b:n`` or
    ``v1,v2,…``, a number, an array, or a sampling table (module docstring)."""
    if isinstance(value, dict):
        return _sample(value, what), dict(value)
    if isinstance(value, list):
        if not value:
            raise ModelError(f"{what}: the array is empty; give at least one value")
        bad = [v for v in value if isinstance(v, (list, dict))
               or (isinstance(v, float) and not math.isfinite(v))]
        if bad:
            raise ModelError(f"{what}: a value is {describe(bad[0])}; give numbers or text")
        return list(value), None
    if isinstance(value, bool) or is_finite(value):
        return [value], None
    if not isinstance(value, str):
        raise ModelError(f"{what}: expected \"a:b:n\", \"v1,v2,…\", an array or a sampling "
                         f"table, got {describe(value)}")
    text = value.strip()
    if text.startswith("{"):
        try:
            spec = tomllib.loads(f"v = {text}")["v"]
        except tomllib.TOMLDecodeError as e:
            raise ModelError(f"{what}: {quote(text)} is not a TOML inline table ({e}); "
                             "e.g. {normal = [0.45, 0.05], n = 500, seed = 1}") from None
        return _sample(spec, what), spec
    if text.count(":") == 2 and "," not in text:
        a, b, n = text.split(":")
        a, b = _number(a, what), _number(b, what)
        try:
            count = int(n)
        except ValueError:
            count = 0
        if not 1 <= count <= MAX_CASES:
            raise ModelError(f"{what}: in \"a:b:n\" n is the number of points, an integer "
                             f"1 … {MAX_CASES:,}; got {quote(n)}")
        return [float(v) for v in np.linspace(a, b, count)], None
    if not text:
        raise ModelError(f"{what}: no values; give \"a:b:n\" or \"v1,v2,…\"")
    items = text.split(",")
    if any(not s.strip() for s in items):
        raise ModelError(f"{what}: an empty value in {quote(text)}")
    try:
        return [_item(s) for s in items], None
    except ModelError as e:
        raise ModelError(f"{what}: {e}") from None


def parse_vary(option: str) -> tuple[str, str]:
    """``PATH=VALUES`` of ``--vary`` as ``(path, values text)``."""
    path, eq, values = option.partition("=")
    if not eq or not path.strip():
        raise ModelError(f"--vary {quote(option)}: expected PATH=VALUES, e.g. "
                         "interfaces.joint.friction=0.2:0.6:9")
    return path.strip(), values.strip()


def parse_vary_options(options) -> dict[str, str]:
    """``{path: values text}`` of the repeated ``--vary`` options. A path given twice is
    an error naming it (a dict would keep the last one and drop the others silently);
    two spellings of one parameter are found by :func:`make_study`."""
    out: dict[str, str] = {}
    for option in options:
        path, values = parse_vary(option)
        if path in out:
            raise ModelError(f"--vary {path}: given twice ({quote(path + '=' + out[path])} and "
                             f"{quote(option.strip())}); give all its values in one --vary, "
                             f"a list v1,v2,… or a range a:b:n")
        out[path] = values
    return out


def study_table(doc: dict, file: str) -> tuple[dict, bool] | None:
    """The ``[study]`` table of a model file as ``(vary {path: spec}, zip)``, checked with
    field-path errors (``model.toml: study.vary."interfaces.joint.friction": …``), or None
    without one."""
    top = Table(doc, "", file)
    t = top.table("study", None, "a table [study] with vary = { \"<path>\" = \"a:b:n\" }")
    if t is None:
        return None
    t.allow(("vary", "zip"), "the study table")
    zipped = t.raw("zip", False)
    if not isinstance(zipped, bool):
        raise t.error("zip", f"expected true or false, got {describe(zipped)}")
    v = t.table("vary", expected="a table of parameters { \"<path>\" = \"a:b:n\" | [v1, v2] "
                                 "| { normal = [m, sd], n = 500, seed = 1 } }")
    if not v.data:
        raise v.error(None, "empty; give at least one parameter, e.g. "
                            "\"interfaces.joint.friction\" = \"0.2:0.6:9\"")
    return dict(v.data), zipped


def make_study(doc: dict, vary: dict, zip: bool = False, file: str = "",
               where: str = "--vary") -> Study:
    """The :class:`Study` of ``vary`` (``{path: spec}``) on ``doc``: every path resolved
    and every specification read before anything runs. ``where`` says where the
    parameters came from in messages (``--vary``, or ``study.vary`` of ``file``)."""
    params = []
    for path, spec in vary.items():
        label = (f"{file}: {Table({}, 'study.vary', file).at(path)}" if where == "study.vary"
                 else f"--vary {path}")
        try:
            target = resolve(doc, path)
        except ModelError as e:
            raise ModelError(f"{file + ': ' if where == 'study.vary' else ''}{e}") from None
        if any(p.target.canonical == target.canonical for p in params):
            raise ModelError(f"{label}: the parameter {target.canonical} is given twice")
        values, sampling = parse_values(spec, label)
        params.append(Parameter(target, values, sampling))
    if not params:
        raise ModelError("a study needs at least one parameter (--vary PATH=VALUES, or "
                         "[study.vary] in the model file)")
    if zip:
        sizes = {p.path: len(p.values) for p in params}
        if len(set(sizes.values())) > 1:
            raise ModelError("--zip pairs the parameters' values, so each needs the same "
                             "number of values; got " + ", ".join(f"{k}: {n}"
                                                                 for k, n in sizes.items()))
        cases = list(_zip(*[p.values for p in params]))
    else:
        sampled = [p for p in params if p.sampled]
        sizes = {p.path: len(p.values) for p in sampled}
        if len(set(sizes.values())) > 1:
            raise ModelError("sampled parameters are drawn together (case i takes draw i "
                             "of each), so each needs the same n; got "
                             + ", ".join(f"{k}: n = {n}" for k, n in sizes.items()))
        listed = [p for p in params if not p.sampled]
        total = math.prod(len(p.values) for p in listed) * (len(sampled[0].values)
                                                           if sampled else 1)
        if total > MAX_CASES:
            raise ModelError(f"the study has {total:,} cases; at most {MAX_CASES:,}")
        draws = list(_zip(*[p.values for p in sampled])) if sampled else [()]
        cases = []
        for combo in itertools.product(*[p.values for p in listed]):
            for draw in draws:
                by = dict(_zip([id(p) for p in listed], combo))
                by.update(_zip([id(p) for p in sampled], draw))
                cases.append(tuple(by[id(p)] for p in params))
    return Study(params, cases, zip)


