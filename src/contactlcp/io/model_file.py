"""Whole models as TOML files: :func:`load_model` reads one into a :class:`ModelFile`.

The format is documented field by field in ``docs/model-format.md``. A file describes
exactly the objects of the Python API — ``fem.Material``, ``fem.continuum`` /
``fem.frame`` bodies, ``fem.Joint``, ``fem.Support``, ``fem.NodalLoad``,
``fem.EdgeLoad``, ``fem.BeamLoad``, ``fem.Gravity``, ``contactlcp.Interface``, the
load combination of ``contactlcp.ContactModel`` or its load history
(``contactlcp.stages.Stage``, ``Monitor``) — and loading it builds them as a script
would, with the same sign conventions (method.md §2: the contact normal points from
side B into side A; edge pressure is positive into the body, edge shear positive
counter-clockwise around it).

The tables are read by ``bodies`` (materials, bodies, meshes, joints), ``actions``
(supports, loads), ``interfaces`` and ``stages`` (stages, history), on top of ``fields``
(typed reading, messages) and ``selections`` (nodes, edges, elements by group, index or
coordinates).

Everything is checked when the file is loaded, not when it is solved: every selection,
support, load and interface is tried on the model as it is read, so that an error names
the table it comes from (``model.toml: loads[3]: …``), including the errors of the fem
and contact layers, which are passed through with that prefix.
"""

from __future__ import annotations

import errno
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from contactlcp import fem
from contactlcp.analysis import (ALGORITHMS, ContactModel, ContactResult, PreparedModel,
                                 prepare, solve)
from contactlcp.contact.pairs import build_pairs
from contactlcp.contact.sanity import modulus_warnings
from contactlcp.errors import ModelError
from contactlcp.io.units import check_units, in_pascal, units_of
from contactlcp.io import actions, bodies, stages
from contactlcp.io.interfaces import interface
from contactlcp.io.fields import MAX_LINKING_TABLES, Table, listing, passing, quote, suggest
from contactlcp.stages import HistoryResult

__all__ = ["ModelFile", "load_model", "loads", "build", "read_document"]

#: ``study`` is read by ``contactlcp study`` (:mod:`contactlcp.study`) and ignored here
TOP_KEYS = ("title", "units", "solver", "materials", "bodies", "joints", "supports",
            "loads", "interfaces", "cases", "stages", "history", "study")
#: the largest model file read [bytes]
MAX_FILE_BYTES = 100_000_000
UNIT_KEYS = ("force", "length", "stress", "mass", "time", "density", "acceleration",
             "angle", "note")


@dataclass
class ModelFile:
    """A model read from a file.

    ``contact_model`` the finite-element model, its interfaces and the load case to
    solve, or its load history (``stages``, ``monitor``); ``solver``
    ``{"algorithm": "compression" | "load", "max_steps": int | None}``;
    ``units`` what the file says its units are (free text: the tool is unit-agnostic);
    ``title``; ``source`` the path read (or the name given to :func:`loads`).
    """

    contact_model: ContactModel
    solver: dict = field(default_factory=lambda: {"algorithm": "compression",
                                                  "max_steps": None})
    units: dict = field(default_factory=dict)
    title: str = ""
    source: str = "<string>"
    #: the files read: the model file and its mesh files (``--out`` must not replace one)
    inputs: tuple = ()
    _prepared: PreparedModel | None = field(default=None, repr=False, compare=False)

    @property
    def model(self) -> fem.Model:
        return self.contact_model.model

    def prepare(self) -> PreparedModel:
        """The model assembled up to the LCP (:func:`contactlcp.analysis.prepare`), once:
        later calls return the same object. A ``ModelError`` names the file."""
        if self._prepared is None:
            try:
                self._prepared = prepare(self.contact_model)
            except ModelError as e:
                # the few checks that need the assembled contact problem (e.g. a contact
                # link between two supported DOFs) come only now; say which file it was
                raise ModelError(f"{self.source}: {e}") from None
            # the file knows its units: E in MPa in a model in N and m is said now, once,
            # before solving (every result and stage carries the prepared model's warnings)
            self._prepared.warnings.extend(modulus_warnings(
                self.model, in_pascal(self.units), units_of(self.units)["stress"]))
        return self._prepared

    def solve(self, **options) -> ContactResult | HistoryResult:
        """``contactlcp.solve`` with the file's solver settings (``options`` override
        them: ``algorithm=``, ``max_steps=``; ``progress=`` is passed on) on the
        prepared model (:meth:`prepare`). With ``[[stages]]`` it follows the load history
        (``stages=``, ``monitor=`` of the contact model) and returns a
        :class:`~contactlcp.stages.HistoryResult`."""
        opts = {**self.solver, **options}
        prepared = self.prepare()
        history = {}
        algorithm = opts["algorithm"]
        if self.contact_model.stages is not None:
            history = {"stages": self.contact_model.stages,
                       "monitor": self.contact_model.monitor}
            # the file's [solver] algorithm is for single-shot solves; one asked for
            # here, for a load history, is refused by solve
            algorithm = options.get("algorithm")
        try:
            result = solve(prepared, algorithm=algorithm,
                           max_steps=opts["max_steps"], progress=opts.get("progress"),
                           **history)
        except ModelError as e:
            raise ModelError(f"{self.source}: {e}") from None
        if isinstance(result, (ContactResult, HistoryResult)):
            result.units = dict(self.units)    # the labels of its files and figures
            for stage in getattr(result, "stages", ()):
                if stage.result is not None:
                    stage.result.units = dict(self.units)
        return result


def load_model(path) -> ModelFile:
    """Read a model file (TOML, ``docs/model-format.md``). Bad input raises
    :class:`~contactlcp.errors.ModelError` naming the file, the table and the field."""
    return loads(_read_text(path), str(path))


def _read_text(path) -> str:
    """The text of a model file, or a ModelError naming it."""
    name = str(path)
    try:
        if Path(path).is_dir():
            raise IsADirectoryError(errno.EISDIR, "it is a directory; give the path of a "
                                                  ".toml file")
        with open(path, "rb") as fh:      # a device or a pipe is read too, up to the limit
            raw = fh.read(MAX_FILE_BYTES + 1)
    except (OSError, ValueError) as e:  # ValueError: a NUL byte in the path
        why = getattr(e, "strerror", None) or str(e)
        raise ModelError(f"{name}: cannot read the model file: {why}") from None
    if len(raw) > MAX_FILE_BYTES:
        raise ModelError(f"{name}: the model file is larger than {MAX_FILE_BYTES // 10**6} MB; "
                         "give large meshes as .msh files (mesh = { file = … })")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        raise ModelError(f"{name}: not UTF-8 text (byte {e.start}); save the model file "
                         "as UTF-8") from None
    return text


def loads(text: str, name: str = "<string>") -> ModelFile:
    """Read a model from TOML text; ``name`` stands for the file in messages."""
    return build(parse(text, name), name)


def read_document(path) -> dict:
    """The parsed TOML document of a model file (not yet built: :func:`build` makes the
    :class:`ModelFile` of it), with the errors of :func:`load_model` for a file that
    cannot be read or parsed."""
    return parse(_read_text(path), str(path))


def parse(text: str, name: str = "<string>") -> dict:
    """TOML text as a document; a syntax error names ``name`` and the line."""
    try:
        data = tomllib.loads(text)
    except RecursionError:
        raise ModelError(f"{name}: TOML syntax error: arrays or inline tables nested too "
                         "deeply to be read") from None
    except tomllib.TOMLDecodeError as e:
        # tomllib ends its message with "(at line L, column C)"; put the place first
        msg = str(e)
        at = re.search(r"\s*\(at line (\d+), column (\d+)\)$", msg)
        if at:
            raise ModelError(f"{name}: line {at[1]}, column {at[2]}: TOML syntax error: "
                             f"{msg[:at.start()]}") from None
        raise ModelError(f"{name}: TOML syntax error: {msg}") from None
    return data


def build(data: dict, file: str) -> ModelFile:
    """The :class:`ModelFile` of a parsed TOML document."""
    top = Table(data, "", file)
    top.allow(TOP_KEYS, "a model file")
    title = top.string("title", "", "a title (text)")
    units = _units(top)
    solver = _solver(top)
    materials = bodies.materials(top)

    model = fem.Model()
    body_tables = top.tables("bodies", "an array of body tables [[bodies]]")
    if not body_tables:
        raise top.error("bodies", "missing: a model needs at least one body ([[bodies]] "
                                  "with name, material and mesh)")
    for t in body_tables:
        model.add(bodies.body(t, materials, model))
    for t in top.tables("joints", "an array of joint tables [[joints]]", MAX_LINKING_TABLES):
        model.joints.append(bodies.joint(t, model))
    with passing(top, "joints"):
        dofmap = fem.number_dofs(model)

    for t in top.tables("supports", "an array of support tables [[supports]]"):
        support = actions.support(t, model, dofmap)
        model.supports.append(support)
        if support.case is not None:           # a case of its own when no load uses it
            model.load_cases.setdefault(support.case, [])
    with passing(top, "supports"):
        actions.supports_agree(model, dofmap)    # a DOF prescribed twice, differently
    for t in top.tables("loads", "an array of load tables [[loads]]"):
        load, case = actions.load(t, model, dofmap)
        model.add_load(load, case)

    interfaces = []
    for t in top.tables("interfaces", "an array of interface tables [[interfaces]]",
                        MAX_LINKING_TABLES):
        interfaces.append(interface(t, model, dofmap, interfaces))
    if interfaces:
        with passing(top, "interfaces"):
            build_pairs(model, dofmap, interfaces)   # a node on two interfaces

    case = _cases(top, model)
    history = stages.stages(top, model, case)
    monitor = stages.monitor(top, model, history is not None)
    return ModelFile(ContactModel(model, interfaces, case, history, monitor), solver, units,
                     title, file, inputs=_input_files(data, file))


def _input_files(data: dict, file: str) -> tuple[str, ...]:
    """The files a model file reads: itself and the meshes of its bodies (``mesh.file``,
    relative to the model file), for the check that no output replaces an input."""
    found = [str(file)]
    for b in data.get("bodies") or ():
        mesh = b.get("mesh") if isinstance(b, dict) else None
        spec = mesh.get("file") if isinstance(mesh, dict) else None
        where = spec.get("path") if isinstance(spec, dict) else spec
        if isinstance(where, str) and where.strip():
            path = Path(where)
            found.append(str(path if path.is_absolute() else Path(file).parent / path))
    return tuple(dict.fromkeys(found))


# -- top-level tables --------------------------------------------------------------------

def _units(top: Table) -> dict:
    t = top.table("units", None, "a table of unit names, e.g. { force = \"N\" }")
    if t is None:
        return {}
    t.allow(UNIT_KEYS, "the units table")
    units = {k: t.string(k, expected="the unit as text, e.g. \"N\"") for k in t.data}
    try:
        check_units(units, where="")
    except ModelError as e:
        raise t.error("stress", str(e)) from None
    return units


def _solver(top: Table) -> dict:
    t = top.table("solver", None, "a table { algorithm = \"compression\" }")
    if t is None:
        t = top.child("solver", {})
    t.allow(("algorithm", "max_steps"), "the solver table")
    return {
        "algorithm": t.string("algorithm", "compression", "the algorithm name",
                              choices=tuple(ALGORITHMS)),
        "max_steps": t.integer("max_steps", None, "a step limit, an integer >= 1",
                               minimum=1),
    }


def _cases(top: Table, model: fem.Model):
    """The combination to solve, ``{name: factor}``, or None (every case, factor 1)."""
    t = top.table("cases", None, "a table { <case name> = <factor> }")
    if t is None:
        return None
    if not t.data:
        raise t.error(None, "empty; give at least one { <case name> = <factor> } or leave "
                            "the table out (then every load case is applied once)")
    known = list(model.load_cases)
    out = {}
    for name in t.data:
        if name not in model.load_cases:
            raise t.error(name, f"no load case {quote(name)}{suggest(name, known)}; the "
                                f"[[loads]] define: {listing(known) or 'none'}")
        out[name] = t.number(name, expected="a load factor (a number)")
    return out
