"""Read-only views of what a result shares with the prepared model it was solved on.

A result keeps the LCP, the factorized basic system and the pairs it worked with
(``res.internals``, ``res.pairs``) without copying them (on a large model ``M`` alone is
hundreds of MB): :func:`read_only` gives copies of the dataclasses and containers that
hold them, whose arrays are views of the same memory that cannot be written (writing
raises numpy's ``ValueError: assignment destination is read-only``). So editing a result
changes neither the prepared model nor the next solve of it, and a solver that received
the views cannot write into the prepared model either.

What is shared as it is: numbers, strings and other immutable values; objects that are
not dataclasses (the factorization: :class:`~contactlcp.contact.saddle.FloatingModes`,
the Schur space, the saddle solver); and the private fields of a dataclass other than
arrays (``BasicSystem._lazy``: the factorization made on first use, kept once for every
copy, which is the point of preparing).
"""

from __future__ import annotations

import copy
import dataclasses

import numpy as np
import scipy.sparse as sp

__all__ = ["read_only"]

#: the arrays of a sparse matrix (CSR/CSC, COO, DIA)
_SPARSE_ARRAYS = ("data", "indices", "indptr", "row", "col", "coords", "offsets")
_MISSING = object()


def read_only(obj, memo: dict | None = None):
    """``obj`` with every array it holds (in dataclass fields, dicts, lists, tuples,
    sparse matrices, recursively) replaced by a read-only view of it. ``memo`` (id →
    view) keeps one view per object across calls, so that objects shared inside ``obj``
    stay shared in the views (``lcp.pairs is pairs``)."""
    memo = {} if memo is None else memo
    hit = memo.get(id(obj))
    if hit is not None:
        return hit[1]
    if isinstance(obj, np.ndarray):
        out = obj.view()
        out.flags.writeable = False
    elif sp.issparse(obj):
        out = copy.copy(obj)                   # the same flags (sorted, canonical)
        for name in _SPARSE_ARRAYS:
            a = vars(obj).get(name)
            if isinstance(a, (np.ndarray, tuple)):     # a tuple: COO's coords
                setattr(out, name, read_only(a, memo))
    elif dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        out = copy.copy(obj)
        memo[id(obj)] = (obj, out)             # before the fields: a field may hold obj
        for f in dataclasses.fields(obj):
            value = getattr(obj, f.name, _MISSING)
            if value is _MISSING:
                continue
            if f.name.startswith("_") and not (isinstance(value, np.ndarray)
                                               or sp.issparse(value)):
                continue                       # a private cache: shared on purpose
            object.__setattr__(out, f.name, read_only(value, memo))
        return out
    elif type(obj) is dict:
        out = {k: read_only(v, memo) for k, v in obj.items()}
    elif type(obj) is list:
        out = [read_only(v, memo) for v in obj]
    elif type(obj) is tuple:
        out = tuple(read_only(v, memo) for v in obj)
    else:
        return obj
    memo[id(obj)] = (obj, out)
    return out
