"""The memory the dense contact matrices of a model need, checked against the machine
before they are allocated.

The contact stiffness matrix ``R`` (links × links, ``m + m_t`` links for ``m`` pairs,
``m_t`` of them with a tangential part), the LCP matrix ``M`` and the block basis of
Lemke's method (``n × n`` each, ``n = m + 2 m_t``) are dense: together about
``8 ((m + m_t)² + 5 n²)`` bytes (docs/large-models.md: 6.1 GB measured at 4000 pairs
with friction; about 8000 such pairs fit in 24 GB). The mortar weights of an interface
are computed in a dense ``p × q`` matrix of its side A and side B nodes. A model whose
pairs need more than the memory the process can have (:func:`contactlcp.memory.
machine_bytes`) cannot be solved on this machine: that is bad input
(:class:`~contactlcp.errors.ModelError`) found before anything large is allocated,
saying which interface, how many pairs and how much memory, not a ``MemoryError`` after
the work.
"""

from __future__ import annotations

import math

from contactlcp import memory
from contactlcp.errors import ModelError

__all__ = ["dense_bytes", "mortar_bytes", "check_fits", "largest_fitting"]

#: bytes of a float64
_DOUBLE = 8
#: the LCP matrix and Lemke's block basis: about this many n × n arrays at once
_LCP_ARRAYS = 5


def dense_bytes(m: int, mt: int) -> int:
    """Bytes of the dense matrices of ``m`` pairs, ``mt`` of them tangential: ``R`` and
    the LCP matrix with Lemke's basis."""
    n = m + 2 * mt
    return _DOUBLE * ((m + mt) ** 2 + _LCP_ARRAYS * n ** 2)


def mortar_bytes(p: int, q: int) -> int:
    """Bytes of the dense mortar matrix of ``p`` side A nodes and ``q`` side B nodes."""
    return _DOUBLE * p * q


def largest_fitting(total: int, tangential: bool = True) -> int:
    """The most pairs (with friction, or frictionless) whose dense matrices fit in
    ``total`` bytes."""
    per = (4 + _LCP_ARRAYS * 9) if tangential else (1 + _LCP_ARRAYS)
    return int(math.sqrt(total / (_DOUBLE * per)))


def size_words(b: float) -> str:
    """``74.5 GB``, ``3.61 TB``, ``820 MB`` (powers of 1000, as :mod:`contactlcp.memory`)."""
    for unit, f in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if b >= f:
            return f"{b / f:.3g} {unit}"
    return f"{b:.0f} bytes"


def check_fits(need: int, what: str, fix: str, tangential: bool = True) -> None:
    """Raise :class:`ModelError` when ``need`` bytes (``what`` needs them, in words)
    exceed the memory the process can have; ``fix`` says what bounds it and what to do.
    Nothing is checked where the machine's memory cannot be read."""
    total, available = memory.machine_bytes()
    if total is None or need <= total:
        return
    now = f", {size_words(available)} available now" if available is not None else ""
    raise ModelError(
        f"{what} need about {size_words(need)} of memory, more than this machine has "
        f"({size_words(total)}{now}): the dense matrices grow as the square of the pairs, "
        f"so about {largest_fitting(total, tangential):,} "
        f"{'pairs with friction' if tangential else 'frictionless pairs'} fit in it. {fix}")
