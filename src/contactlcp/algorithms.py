"""The algorithms :func:`contactlcp.solve` can use, in one table.

Each :class:`Algorithm` says how to run the LCP engine on a contact LCP and how to talk
about its path: the name of the path parameter, whether that parameter is the load
factor, whether the path starts with the initial gaps open. Everything that differs
between algorithms (the dispatch in :mod:`contactlcp.analysis`, the events in words, the
verification suite, the path figure, the CLI) reads it from here, so a new algorithm is
one entry of :data:`ALGORITHMS`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from contactlcp.contact.formulation import ContactLCP
from contactlcp.lcp import LCPResult, lemke, load_path

__all__ = ["Algorithm", "ALGORITHMS", "algorithm"]


@dataclass(frozen=True)
class Algorithm:
    """One way of solving the contact LCP.

    ``run(lcp, max_steps=..., progress=..., start=...)`` returns the engine's result;
    ``parameter`` names the path parameter in messages ("load factor"), ``symbol`` in
    figures; ``load_factor``: the parameter is the load factor (a mechanism is found *at*
    a load; figures show it linearly with full load at 1), else a force shown on a log
    scale; ``starts_open``: the path starts with every pair that has a gap open."""

    name: str
    description: str
    parameter: str
    symbol: str
    load_factor: bool
    starts_open: bool
    run: Callable[..., LCPResult]


def _compression(lcp: ContactLCP, *, max_steps=None, progress=None, start=None) -> LCPResult:
    return lemke(lcp.M, lcp.q, covering=lcp.covering, start=start, twins=lcp.twins,
                 max_steps=max_steps, progress=progress)


def _load(lcp: ContactLCP, *, max_steps=None, progress=None, start=None) -> LCPResult:
    return load_path(lcp.M, lcp.q_load, lcp.q_fixed, z_start=lcp.z_start, start=start,
                     twins=lcp.twins, max_steps=max_steps, progress=progress)


#: algorithm name -> :class:`Algorithm`, in the order they are shown
ALGORITHMS: dict[str, Algorithm] = {
    a.name: a for a in (
        Algorithm("compression",
                  "artificial pre-compression (Lemke, covering 1 on normal links)",
                  "pre-compression p", "p", load_factor=False, starts_open=False,
                  run=_compression),
        Algorithm("load", "increasing load (the load factor grows from 0 to 1)",
                  "load factor", "λ", load_factor=True, starts_open=True, run=_load),
    )
}


def algorithm(name: str) -> Algorithm:
    """The registered algorithm ``name`` (``KeyError`` with the choices otherwise)."""
    try:
        return ALGORITHMS[name]
    except KeyError:
        raise KeyError(f"algorithm = {name!r}: expected one of {list(ALGORITHMS)}") from None
