"""The outputs of one case of a study: a flat record of numbers and words.

``status``, ``steps`` (pivots; of every stage for a load history), ``load factor`` (λ* of
an open-ended stage, :attr:`~contactlcp.stages.HistoryResult.load_factor`), per interface
``<name>: sum N``, ``sum T`` (ΣN > 0 compression, ΣT along t on side A), the pairs
``stick``, ``slip``, ``open``, ``closed``, the ``mobilised friction`` and the
``eccentricity`` of ΣN (:func:`~contactlcp.contact.resultants.interface_resultants`),
then ``peak sigma_n`` and ``peak tau`` (the value of largest magnitude, signed as in
``contact.csv``; :func:`~contactlcp.io.results.extremes`), ``max |u|``
(:func:`~contactlcp.contact.sanity.largest_displacement`) and ``checks`` (the verdict).
A case without a solved state (a mechanism, a failure, an error) has its status and
message, and no numbers. A number that is not finite (a value of the case beyond the
floating-point range, e.g. ``max |u|`` of a modulus of 1e-303) is no output: it is left
out and the case is ``"failed"``, its message naming the output.
"""

from __future__ import annotations

import math

import numpy as np

from contactlcp.contact.resultants import interface_resultants
from contactlcp.contact.sanity import largest_displacement
from contactlcp.io.results import extremes
from contactlcp.stages import HistoryResult

__all__ = ["case_outputs", "INTERFACE_OUTPUTS", "QUANTITY", "LOAD_FACTOR"]

LOAD_FACTOR = "load factor"
#: per interface: (key of interface_resultants, column name)
INTERFACE_OUTPUTS = (("N", "sum N"), ("T", "sum T"), ("stick", "stick"), ("slip", "slip"),
                     ("open", "open"), ("closed", "closed"),
                     ("mobilised", "mobilised friction"), ("eccentricity", "eccentricity"))
#: the unit kind of a column (its name after the interface's ``name: ``)
QUANTITY = {"sum N": "force", "sum T": "force", "eccentricity": "length",
            "peak sigma_n": "stress", "peak tau": "stress", "max |u|": "length",
            "seconds": None}


def case_outputs(result, open_ended: bool = False) -> dict:
    """The outputs of a :class:`~contactlcp.analysis.ContactResult` or a
    :class:`~contactlcp.stages.HistoryResult` (module docstring); ``open_ended``: the model
    has an open-ended stage, so ``load factor`` is a column."""
    if isinstance(result, HistoryResult):
        final = result.final
        steps = sum(s.steps for s in result.stages)
    else:
        final, steps = result, result.steps
    row = {"status": result.status, "steps": steps}
    if open_ended:
        row[LOAD_FACTOR] = getattr(result, "load_factor", None)
    if final is not None and final.table is not None:
        for rec in interface_resultants(final):
            for key, name in INTERFACE_OUTPUTS:
                row[f"{rec['name']}: {name}"] = rec[key]
        ext = extremes(final)
        row["peak sigma_n"] = ext["sigma_n"]["value"] if "sigma_n" in ext else None
        row["peak tau"] = ext["tau"]["value"] if "tau" in ext else None
        big = largest_displacement(final.solution) if final.solution is not None else None
        row["max |u|"] = None if big is None else big["value"]
        row["checks"] = final.checks_verdict()
    row["message"] = result.message
    bad = [k for k, v in row.items()
           if isinstance(v, (float, np.floating)) and not math.isfinite(v)]
    if bad:
        what = ", ".join(f"{k} = {row[k]}" for k in bad)
        for k in bad:
            row[k] = None
        row["message"] = (f"non-finite output{'s' * (len(bad) > 1)}: {what} (beyond the "
                          "floating-point range: a value of this case is too large or too "
                          f"small for the model's units); the solve ended {result.status!r}: "
                          f"{result.message}")
        row["status"] = "failed"
    return row
