"""The linear finite-element model: materials, bodies, supports, loads, load cases.

Everything here is plain data. Units are the user's, but must be consistent; the
docstrings use N, m, Pa (so a density is in kg/m³ and gravity in m/s²).

Conventions
-----------
* Coordinates ``(x, y)``; DOFs per node ``(u, v)`` for continuum and bar nodes and
  ``(u, v, θ)`` for beam nodes (``θ`` counter-clockwise, rad). A node shared by a beam
  and a continuum has three DOFs.
* Continuum elements are ordered counter-clockwise.
* Nodes, edges and elements are referred to by *local* indices of their body; the
  model numbers nodes globally (see :class:`~contactlcp.fem.dofs.DofMap`).
* Wherever nodes are expected, a node-group name (a key of ``mesh.node_groups``) is
  accepted too; wherever edges are expected, an edge-group name.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Union

import numpy as np

from contactlcp.errors import ModelError
from contactlcp.fem import elements
from contactlcp.fem.mesh import Mesh

__all__ = [
    "Material", "Body", "continuum", "frame", "Support", "NodalLoad", "EdgeLoad",
    "BeamLoad", "Gravity", "Joint", "Model", "CONTINUUM_ELEMENTS", "FRAME_ELEMENTS",
]

#: element kind -> number of nodes (from the registry, :mod:`contactlcp.fem.elements`)
CONTINUUM_ELEMENTS = {n: k.nodes for n, k in elements.CONTINUUM.items()}
FRAME_ELEMENTS = {n: k.nodes for n, k in elements.FRAME.items()}

NodeRef = Union[int, str, Sequence[int], np.ndarray]
EdgeRef = Union[str, Sequence[Sequence[int]], np.ndarray]
#: a distributed intensity: a constant, values at the (start, end) of every edge or
#: element, an ``(m, 2)`` array of such pairs, or a function ``q(x, y)`` of position
Intensity = Union[float, Sequence[float], np.ndarray, Callable]


@dataclass(frozen=True)
class Material:
    """Linear-elastic isotropic material.

    ``E`` Young's modulus [Pa] (> 0), ``nu`` Poisson's ratio (−1 < ν < 0.5; ν < 0.5 in
    plane strain too), ``density`` [kg/m³] (≥ 0, used only for self-weight); ``name``
    what the outputs call it (a model file's ``[materials.<name>]``; None: unnamed), a
    label that takes no part in comparing two materials.
    """

    E: float
    nu: float = 0.0
    density: float = 0.0
    name: str | None = field(default=None, compare=False)


@dataclass
class Body:
    """One body: a mesh, a material and an element kind.

    ``element`` names a kind of the registry :data:`contactlcp.fem.elements.KINDS`:
    ``"q4"`` (bilinear quadrilateral, 2×2 Gauss), ``"q4i"`` (quadrilateral with
    incompatible bending modes, Taylor's QM6), ``"t3"`` (constant-strain triangle),
    ``"q8"`` (eight-node serendipity quadrilateral, 3×3 Gauss), ``"t6"`` (six-node
    quadratic triangle), ``"beam"`` (Euler–Bernoulli beam with axial stiffness) or
    ``"truss"`` (two-node bar, axial only); :attr:`kind` is its
    :class:`~contactlcp.fem.elements.kind.ElementKind`.

    Continua use ``thickness`` [m] and ``plane`` (``"stress"`` or ``"strain"``; in plane
    strain the thickness is the length of the slice, 1 by default). Frames use the
    cross-section ``area`` [m²] and, for beams, the second moment of area ``inertia``
    [m⁴].
    """

    name: str
    mesh: Mesh
    material: Material
    element: str
    thickness: float = 1.0
    plane: str = "stress"
    area: float | None = None
    inertia: float | None = None

    def __post_init__(self):
        from contactlcp.fem.checks import check_body_data
        check_body_data(self)

    @property
    def kind(self):
        """The element kind (:class:`~contactlcp.fem.elements.kind.ElementKind`)."""
        return elements.kind(self.element)

    @property
    def is_continuum(self) -> bool:
        k = elements.KINDS.get(self.element)
        return k is not None and k.is_continuum

    @property
    def is_frame(self) -> bool:
        k = elements.KINDS.get(self.element)
        return k is not None and k.is_frame

    @property
    def nodes(self) -> np.ndarray:
        return self.mesh.nodes

    @property
    def elements(self) -> np.ndarray:
        return self.mesh.elements

    def node_ids(self, nodes: NodeRef) -> np.ndarray:
        """Local node indices from indices or a node-group name, checked to exist."""
        if isinstance(nodes, str):
            if nodes not in self.mesh.node_groups:
                raise ModelError(
                    f"body {self.name!r}: no node group {nodes!r}; "
                    f"known groups: {sorted(self.mesh.node_groups) or 'none'}")
            ids = self.mesh.node_groups[nodes]
        else:
            ids = np.atleast_1d(np.asarray(nodes)).ravel()
            if ids.size and not np.issubdtype(ids.dtype, np.integer):
                raise ModelError(f"body {self.name!r}: node indices must be integers, "
                                 f"got {ids[:5]!r}")
            ids = ids.astype(np.int64)
        bad = ids[(ids < 0) | (ids >= self.mesh.n_nodes)]
        if bad.size:
            raise ModelError(
                f"body {self.name!r}: node {int(bad[0])} is referenced but not defined "
                f"(the body has nodes 0 … {self.mesh.n_nodes - 1})")
        return ids

    def edge_ids(self, edges: EdgeRef) -> np.ndarray:
        """Edges ``(m, 2)`` from node pairs or an edge-group name, checked to exist."""
        if isinstance(edges, str):
            if edges not in self.mesh.edge_groups:
                raise ModelError(
                    f"body {self.name!r}: no edge group {edges!r}; "
                    f"known groups: {sorted(self.mesh.edge_groups) or 'none'}")
            e = self.mesh.edge_groups[edges]
        else:
            e = np.asarray(edges)
            if e.size == 0:
                e = np.zeros((0, 2), np.int64)
            if e.ndim == 1 and e.size == 2:
                e = e.reshape(1, 2)
            if e.ndim != 2 or e.shape[1] != 2:
                raise ModelError(f"body {self.name!r}: edges must be pairs of node indices, "
                                 f"an (m, 2) array, got shape {e.shape}")
            e = self.node_ids(e.ravel()).reshape(-1, 2)
        self.node_ids(e.ravel())
        return e


def continuum(name: str, mesh: Mesh, material: Material, element: str | None = None,
              thickness: float = 1.0, plane: str = "stress") -> Body:
    """A plane-stress or plane-strain body; ``element`` defaults to the kind of the
    mesh's node count: ``"q4"`` (4 nodes), ``"t3"`` (3), ``"q8"`` (8), ``"t6"`` (6)."""
    if element is None:
        k = mesh.elements.shape[1]
        default = elements.default_kind(k)
        if default is None:
            if mesh.n_elements == 0:
                raise ModelError(f"body {name!r}: the mesh has no elements; a body needs "
                                 "at least one element")
            by_nodes: dict[int, list[str]] = {}
            for c in elements.CONTINUUM.values():
                by_nodes.setdefault(c.nodes, []).append(repr(c.name))
            choices = "; ".join(f"{n} nodes: {', '.join(v)}" for n, v in by_nodes.items())
            raise ModelError(f"body {name!r}: no continuum element has {k} nodes; the mesh "
                             f"needs elements of {choices}")
        element = default.name
    return Body(name, mesh, material, element, thickness=thickness, plane=plane)


def frame(name: str, mesh: Mesh, material: Material, area: float,
          inertia: float | None = None, element: str = "beam") -> Body:
    """A plane frame (``element="beam"``, needs ``inertia``) or bar (``"truss"``) body."""
    return Body(name, mesh, material, element, area=area, inertia=inertia)


@dataclass(frozen=True)
class Support:
    """Fixed or prescribed displacements of some nodes of one body.

    ``dofs`` names the constrained components, a string of ``u``, ``v``, ``t`` (θ)
    such as ``"uv"``. ``value`` is the prescribed displacement [m] or rotation [rad]:
    a scalar for all, one value per component, an ``(n_nodes, n_components)`` array,
    or a function ``value(x, y)`` returning one array per component.

    ``case``: a prescribed displacement that belongs to a load case is multiplied by
    that case's factor (0 when the case is not applied), so that stages can apply,
    hold and remove it like a load; without a case it is applied in full always.

    ``label``: how result files name the support's reactions (a model file gives its
    entry, ``supports[2] (nodes { y = 0.0 } of body 'base', uv)``); None: made from
    the support's place in ``Model.supports`` and its selection
    (:func:`contactlcp.fem.reactions.support_groups`). Two supports that differ only in
    their label are equal.
    """

    body: str
    nodes: NodeRef
    dofs: str = "uv"
    value: float | Sequence[float] | np.ndarray | Callable = 0.0
    case: str | None = None
    label: str | None = field(default=None, compare=False)   # presentation, not data


@dataclass(frozen=True)
class NodalLoad:
    """Force ``(fx, fy)`` [N] and moment ``m`` [N·m, counter-clockwise] at each of the
    given nodes (a moment needs a beam node)."""

    body: str
    nodes: NodeRef
    fx: float = 0.0
    fy: float = 0.0
    m: float = 0.0


@dataclass(frozen=True)
class EdgeLoad:
    """Distributed load on continuum boundary edges, as consistent nodal forces.

    ``pressure`` [Pa] acts normal to the edge and is positive when it pushes into the
    body; ``shear`` [Pa] acts along the edge, positive in the counter-clockwise sense
    of the boundary (the body on the left). Both are multiplied by the thickness.
    Each is an :data:`Intensity`: constant, ``(start, end)`` values, per-edge pairs,
    or a function of position ``q(x, y)`` evaluated at the edge nodes and varying
    linearly between them. Edges may be given in either direction.
    """

    body: str
    edges: EdgeRef
    pressure: Intensity = 0.0
    shear: Intensity = 0.0


@dataclass(frozen=True)
class BeamLoad:
    """Distributed load on beam or bar elements, force per unit length [N/m].

    ``axes="local"``: ``qx`` along the element axis (from its first to its second
    node) and ``qy`` normal to it, 90° counter-clockwise from the axis.
    ``axes="global"``: ``qx``, ``qy`` are global components per unit length of the
    element. Intensities as in :class:`EdgeLoad`; ``elements=None`` means all.
    """

    body: str
    elements: Sequence[int] | np.ndarray | None = None
    qx: Intensity = 0.0
    qy: Intensity = 0.0
    axes: str = "local"


@dataclass(frozen=True)
class Gravity:
    """Self-weight: body force ``density · g`` per unit volume, ``g`` in m/s²
    (``bodies=None`` means every body)."""

    g: tuple[float, float] = (0.0, -9.81)
    bodies: Sequence[str] | None = None


@dataclass(frozen=True)
class Joint:
    """Make coincident nodes of two bodies one node (e.g. a beam on a plate).

    Nodes of ``body_b`` (all, or ``nodes_b``) that lie within ``tol`` of a node of
    ``body_a`` (all, or ``nodes_a``) are merged with it. ``tol=None`` is 1e-9 of the
    model size. Bodies that are not joined never share nodes, even when their nodes
    coincide (that is how contact surfaces are meshed).
    """

    body_a: str
    body_b: str
    nodes_a: NodeRef | None = None
    nodes_b: NodeRef | None = None
    tol: float | None = None


Load = Union[NodalLoad, EdgeLoad, BeamLoad, Gravity]


@dataclass
class Model:
    """Bodies, joints, supports and named load cases.

    ``load_cases`` maps a case name to its list of loads; solutions and assembly take a
    case name or a combination ``{name: factor}``.
    """

    bodies: list[Body] = field(default_factory=list)
    joints: list[Joint] = field(default_factory=list)
    supports: list[Support] = field(default_factory=list)
    load_cases: dict[str, list[Load]] = field(default_factory=dict)

    def add(self, body: Body) -> Body:
        """Add a body (names must be unique) and return it."""
        if any(b.name == body.name for b in self.bodies):
            raise ModelError(f"a body named {body.name!r} already exists; "
                             "give every body a unique name")
        self.bodies.append(body)
        return body

    def body(self, name: str) -> Body:
        for b in self.bodies:
            if b.name == name:
                return b
        raise ModelError(f"no body named {name!r}; bodies: "
                         f"{[b.name for b in self.bodies] or 'none'}")

    def join(self, body_a: str, body_b: str, nodes_a: NodeRef | None = None,
             nodes_b: NodeRef | None = None, tol: float | None = None) -> Joint:
        """Merge coincident nodes of two bodies (see :class:`Joint`)."""
        j = Joint(body_a, body_b, nodes_a, nodes_b, tol)
        self.joints.append(j)
        return j

    def fix(self, body: str, nodes: NodeRef, dofs: str = "uv",
            value: float | Sequence[float] | np.ndarray | Callable = 0.0,
            case: str | None = None) -> Support:
        """Fix (``value=0``) or prescribe the displacement of nodes (see :class:`Support`;
        with ``case``, the value is scaled by that load case's factor)."""
        s = Support(body, nodes, dofs, value, case)
        if case is not None:
            self.load_cases.setdefault(case, [])
        self.supports.append(s)
        return s

    def add_load(self, load: Load, case: str = "default") -> Load:
        """Add a load to a load case (created on first use)."""
        self.load_cases.setdefault(case, []).append(load)
        return load
