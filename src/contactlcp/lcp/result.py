"""Result objects of the LCP solvers (no mechanics here).

A solver never raises for a numerical outcome: "no solution along this path" (a ray) or
"step limit reached" are statuses of the result, with a sentence that explains them.

Variables are numbered as in the basis: ``i`` for ``w_i``, ``n + j`` for ``z_j`` and ``2n``
for the driving variable (the pre-compression ``p`` of :func:`~contactlcp.lcp.lemke`, the
load factor ``λ`` of :func:`~contactlcp.lcp.load_path`). History records and rays carry
these integers; :func:`variable_name` turns one into words for a message.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum

import numpy as np

__all__ = ["Status", "Tolerances", "Step", "History", "Ray", "LCPResult", "variable_kind",
           "variable_name"]


class Status(StrEnum):
    """How a path ended. A ``StrEnum``: ``Status.SOLVED == "solved"`` holds."""

    SOLVED = "solved"
    #: the entering variable can grow without bound: no solution on this path
    RAY = "ray"
    MAX_STEPS = "max_steps"
    #: load_path only: the load factor came back to 0 (the path turned back)
    RETURNED = "returned"
    NUMERICAL = "numerical_failure"


SOLVED, RAY, MAX_STEPS, RETURNED, NUMERICAL = (Status.SOLVED, Status.RAY, Status.MAX_STEPS,
                                               Status.RETURNED, Status.NUMERICAL)


def variable_kind(var: int, n: int) -> tuple[str, int]:
    """``("w", i)``, ``("z", j)`` or ``("drive", 0)`` for variable number ``var``."""
    if var < n:
        return "w", int(var)
    if var < 2 * n:
        return "z", int(var - n)
    return "drive", 0


def variable_name(var: int, n: int, drive: str = "p") -> str:
    """``"w[3]"``, ``"z[0]"`` or the driving variable's name, for messages."""
    kind, i = variable_kind(var, n)
    return drive if kind == "drive" else f"{kind}[{i}]"


@dataclass(frozen=True)
class Tolerances:
    """Tolerances of the pivoting, all relative to the scale of the data.

    With ``s_q = max|q|`` and ``s_M = max|M|`` (``q`` is ``q_fixed`` and ``q_load`` together
    for the increasing-load algorithm), a basic variable counts as zero when
    ``|value| <= zero * scale``, where the scale is ``s_q`` for a ``w``, ``s_q / s_M`` for a
    ``z``, ``s_q / max|c|`` for the pre-compression ``p`` and ``1`` for the load factor.
    An entry ``d_i`` of the entering column counts as a pivot only when
    ``d_i > pivot * max|d|``. Entries of the lexicographic tie-break rows are compared to
    ``lex`` relative to their largest entry. Multiplying ``M`` and ``q`` by a constant
    therefore changes no decision of the solver. ``refine``: every direction ``B⁻¹ a``
    gets one step of iterative refinement (the confirming run of an ill-conditioned
    problem, :data:`~contactlcp.lcp.verdicts.TIGHT`).
    """

    zero: float = 1e-11
    pivot: float = 1e-10
    lex: float = 1e-10
    refine: bool = False

    def __post_init__(self) -> None:
        for name in ("zero", "pivot", "lex"):
            value = getattr(self, name)
            if not (np.isfinite(value) and 0.0 <= value < 1e-2):
                raise ValueError(
                    f"Tolerances.{name} = {value!r}: expected a small non-negative "
                    "relative tolerance (0 <= value < 1e-2)"
                )


@dataclass(frozen=True)
class Step:
    """One pivot: the variable that entered the basis, the one that left (variable
    numbers, see the module docstring), and the value of the path parameter right after
    it (``p`` for :func:`lemke`, ``λ`` for :func:`load_path`)."""

    index: int
    parameter: float
    entering: int
    leaving: int
    #: size of the LCP, to read the variable numbers
    n: int
    #: name of the driving variable in messages
    drive: str = "p"
    #: The state ``z`` after the pivot (only when the solver was asked to keep states).
    z: np.ndarray | None = None

    @property
    def entering_name(self) -> str:
        return variable_name(self.entering, self.n, self.drive)

    @property
    def leaving_name(self) -> str:
        return variable_name(self.leaving, self.n, self.drive)


@dataclass
class History:
    """The pivots of a path as arrays (cheap to keep; :meth:`steps` gives the records):
    per pivot the entering and the leaving variable and the path parameter after it;
    ``states`` the ``z`` after pivot ``i`` (1-based) when they were kept."""

    entering: np.ndarray
    leaving: np.ndarray
    parameter: np.ndarray
    n: int
    drive: str = "p"
    states: dict = field(default_factory=dict)

    def steps(self) -> list[Step]:
        return [Step(i + 1, float(self.parameter[i]), int(self.entering[i]),
                     int(self.leaving[i]), self.n, self.drive, self.states.get(i + 1))
                for i in range(self.entering.size)]

    def scaled(self, z_unit: float, p_unit: float) -> "History":
        return History(self.entering, self.leaving, self.parameter * p_unit, self.n,
                       self.drive, {i: z * z_unit for i, z in self.states.items()})


@dataclass(frozen=True)
class Ray:
    """Direction of an unbounded edge of the path: along it ``z``, ``w`` and the path
    parameter change by ``z``, ``w``, ``parameter`` per unit of the entering variable
    (a variable number)."""

    entering: int
    z: np.ndarray
    w: np.ndarray
    parameter: float
    drive: str = "p"

    @property
    def entering_name(self) -> str:
        return variable_name(self.entering, self.z.size, self.drive)


@dataclass
class LCPResult:
    """Outcome of :func:`~contactlcp.lcp.lemke` or :func:`~contactlcp.lcp.load_path`.

    ``z`` and ``w = M z + q`` are the solution when ``success``; otherwise the last state
    on the path (an almost-complementary point, with ``parameter`` > 0 for ``lemke``).
    ``residual`` is ``max_i |min(z_i, w_i)|``: zero for an exact LCP solution, it measures
    negative parts and complementarity violations together (in the units of ``z`` or
    ``w``, whichever is smaller in each row).
    """

    z: np.ndarray
    w: np.ndarray
    status: Status
    message: str
    steps: int
    residual: float
    algorithm: str
    #: the pivots (see :attr:`history` for them as records)
    record: History | None = None
    #: Final value of the path parameter: ``p`` for lemke, ``lambda`` for load_path.
    parameter: float = 0.0
    #: For load_path: the load factor reached (1.0 when solved; where the path stopped
    #: otherwise, e.g. the load factor at which the path becomes unbounded).
    load_factor: float | None = None
    ray: Ray | None = None
    #: Pivots spent solving the fixed part alone (load_path with a ``q_fixed``).
    start_steps: int = 0
    #: Relative error of a solution on the caller's data
    #: (:func:`~contactlcp.lcp.verdicts.lcp_error`); NaN when not solved.
    error: float = float("nan")
    #: Final basis: variable numbers, one per position. When solved, the complementary
    #: set, entry ``i`` being ``i`` (``w_i``) or ``n + i`` (``z_i``): pass it as
    #: ``start=`` to warm-start a solve of a nearby problem.
    basis: np.ndarray | None = None

    @property
    def success(self) -> bool:
        return self.status == SOLVED

    @property
    def history(self) -> list[Step]:
        """One :class:`Step` per pivot, in order."""
        return [] if self.record is None else self.record.steps()

    def __repr__(self) -> str:  # short: arrays can be large
        return (
            f"LCPResult(status={self.status.value!r}, steps={self.steps}, "
            f"residual={self.residual:.3g}, n={self.z.size}, message={self.message!r})"
        )
