"""Unit names of a model file's ``[units]`` table: what the outputs are labelled with.

The tool is unit-agnostic: it never converts. A model in consistent units gives results in
the same units, so the only thing to get right is the labels. Without ``[units]`` the
outputs say "consistent units" and carry no unit names. With ``[units]``, the stress unit
is force / length² (``N`` and ``m``: ``Pa``; ``kN`` and ``m``: ``kPa``; ``N`` and ``mm``:
``MPa``); a ``stress`` entry that is not that is an error (the numbers would be labelled
with a unit they are not in). A display unit for stresses (``--stress-unit``, e.g. kPa
for a model in N and m) is a scale factor of the shown values only:
:func:`contactlcp.post.units.figure_units`.
"""

from __future__ import annotations

import math
import re

from contactlcp.errors import ModelError

__all__ = ["CONSISTENT", "FORCE_UNITS", "LENGTH_UNITS", "STRESS_UNITS", "derived_stress",
           "derived_density", "in_pascal", "check_units", "units_of", "label"]

#: what outputs say of a model without ``[units]``
CONSISTENT = "consistent units"

#: force units the tool recognises, in newtons
FORCE_UNITS = {"N": 1.0, "kN": 1e3, "MN": 1e6, "GN": 1e9, "mN": 1e-3, "tf": 9806.65,
               "kgf": 9.80665, "lbf": 4.4482216152605, "kip": 4448.2216152605}
#: length units the tool recognises, in metres
LENGTH_UNITS = {"m": 1.0, "mm": 1e-3, "cm": 1e-2, "dm": 0.1, "km": 1e3, "in": 0.0254,
                "ft": 0.3048}
#: stress units with names of their own, in pascals
STRESS_UNITS = {"Pa": 1.0, "kPa": 1e3, "MPa": 1e6, "GPa": 1e9, "psi": 6894.757293168361,
                "ksi": 6894757.293168361, "bar": 1e5}
#: the name of force / length² where it has one
_NAMED = {("N", "m"): "Pa", ("kN", "m"): "kPa", ("MN", "m"): "MPa", ("GN", "m"): "GPa",
          ("N", "mm"): "MPa", ("kN", "mm"): "GPa", ("lbf", "in"): "psi", ("kip", "in"): "ksi"}

_RATIO = re.compile(r"^\s*(?P<f>[A-Za-z]+)\s*/\s*(?P<l>[A-Za-z]+)\s*(\^\s*2|²|2)\s*$")


def derived_stress(force: str, length: str) -> str:
    """The stress unit of ``force`` and ``length``: ``Pa`` for N and m, ``kPa`` for kN and
    m, ``MPa`` for N and mm, otherwise ``force/length²`` (``tf/m²``)."""
    return _NAMED.get((force, length), f"{force}/{length}²")


#: the mass / length³ of a force and a length unit (mass = force · s² / length)
_DENSITY = {("N", "m"): "kg/m³", ("kN", "m"): "t/m³", ("N", "mm"): "t/mm³",
            ("kN", "mm"): "kt/mm³"}


def derived_density(force: str, length: str) -> str:
    """The density unit of a model in ``force`` and ``length`` (seconds for time):
    ``kg/m³`` for N and m, ``t/m³`` for kN and m, otherwise ``force·s²/length⁴``."""
    return _DENSITY.get((force, length), f"{force}·s²/{length}⁴")


def _in_pascal(name: str) -> float | None:
    """A stress unit's size in pascals (``kPa``, ``N/mm^2``, ``kN/m²``), None if unknown."""
    if name in STRESS_UNITS:
        return STRESS_UNITS[name]
    m = _RATIO.match(name)
    if m and m["f"] in FORCE_UNITS and m["l"] in LENGTH_UNITS:
        return FORCE_UNITS[m["f"]] / LENGTH_UNITS[m["l"]] ** 2
    return None


def in_pascal(units: dict | None) -> float | None:
    """The size in pascals of a ``[units]`` table's stress unit (its ``stress``, or force
    / length²); None without units or for a unit the tool does not know."""
    u = units_of(units)
    return _in_pascal(u["stress"]) if u["stress"] else None


def _field(where: str, stress: str) -> str:
    return f"{where}.stress = {stress!r}" if where else repr(stress)


def check_units(units: dict | None, where: str = "units") -> None:
    """A ``[units]`` table whose stress unit is not its force / length² is an error
    naming the field (``where.stress``; ``where`` empty: the value alone) and what it
    should be. Unknown unit names are accepted (the tool does not convert) as long as
    there is nothing to contradict."""
    units = dict(units or {})
    force, length, stress = units.get("force"), units.get("length"), units.get("stress")
    if stress is None or force is None or length is None:
        return
    if stress.replace(" ", "") in (f"{force}/{length}^2", f"{force}/{length}²"):
        return                                   # force / length² itself
    if force in FORCE_UNITS and length in LENGTH_UNITS:
        have = _in_pascal(stress)
        if have is not None and math.isclose(
                have, FORCE_UNITS[force] / LENGTH_UNITS[length] ** 2, rel_tol=1e-9):
            return
        name = derived_stress(force, length)
        raise ModelError(
            f"{_field(where, stress)} is not force / length² = {force}/{length}² "
            f"(= {name}): the tool does not convert units, so the stresses of a model in "
            f"{force} and {length} are in {name}; give stress = {name!r} or leave it out "
            "(to show stresses in another unit use --stress-unit)")
    if _in_pascal(stress) is not None:
        raise ModelError(
            f"{_field(where, stress)} cannot be checked against force = {force!r} and "
            f"length = {length!r} (a unit the tool does not know): write it as "
            f"'{force}/{length}^2' or leave it out")


def units_of(units: dict | None) -> dict[str, str]:
    """Force, length and stress names of a ``[units]`` table, and ``system``: the units
    in words. Without a table (or without force and length) the names are empty and
    ``system`` is "consistent units"; with force and length and no stress, the stress is
    :func:`derived_stress`."""
    units = dict(units or {})
    force, length = units.get("force", ""), units.get("length", "")
    if "stress" in units:
        stress = units["stress"]
    elif force and length:
        stress = derived_stress(force, length)
    else:
        stress = ""
    named = [u for u in (force, length, stress) if u]
    system = ", ".join(named) if named else CONSISTENT
    return {"force": force, "length": length, "stress": stress, "system": system}


def label(name: str) -> str:
    """`` [N]`` for a unit name, nothing for consistent units (a header suffix)."""
    return f" [{name}]" if name else ""
