"""Pure linear complementarity: Lemke's method in two physical readings (no mechanics).

    from contactlcp.lcp import lemke, load_path
    res = lemke(M, q, covering="ones")          # artificial pre-compression
    res = load_path(M, q_load, q_fixed=None)    # increasing load, λ from 0 to 1
"""

from contactlcp.lcp.lemke import lemke, load_path
from contactlcp.lcp.result import (History, LCPResult, Ray, Status, Step, Tolerances, variable_kind,
                                   variable_name)
from contactlcp.lcp.verdicts import lcp_error

__all__ = ["lemke", "load_path", "lcp_error", "History", "LCPResult", "Ray", "Status", "Step",
           "Tolerances", "variable_kind", "variable_name"]
