"""Run both Lemke readings on a saved contact LCP (tools/lcp_cases/*.npz).

    PYTHONPATH=src python tools/lcp_cases/run.py tools/lcp_cases/case47-unprojected.npz

Each file holds the LCP of one campaign case (``tools/lcp_campaign.py --case K
--save-lcp FILE``): ``M``, ``q`` (= q_load + q_fixed), ``q_load``, ``q_fixed``,
``covering`` and ``z_start``, exactly as ``contactlcp.analysis._run`` passes them to
``lemke`` and ``load_path``. See README.md for what each one shows.
"""

import sys

import numpy as np

from contactlcp.lcp import lcp_error, lemke, load_path

for name in sys.argv[1:]:
    d = np.load(name)
    c = lemke(d["M"], d["q"], covering=d["covering"])
    lp = load_path(d["M"], d["q_load"], d["q_fixed"], z_start=d["z_start"])
    print(name, f"n = {d['M'].shape[0]}")
    for label, r in (("compression", c), ("load", lp)):
        zmax = float(np.abs(r.z).max())
        print(f"  {label:<12} {r.status:<18} steps {r.steps:<4} max|z| {zmax:.3e}  {r.message[:110]}")
    if c.success and lp.success:
        scale = max(float(np.abs(c.z).max()), float(np.abs(lp.z).max()), 1e-300)
        print(f"  max|z_c - z_l| / max|z| = {np.abs(c.z - lp.z).max() / scale:.2e}")
