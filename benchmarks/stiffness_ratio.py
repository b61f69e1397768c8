"""Accuracy of a stiff block resting on a soft one against the ratio of their moduli.

The upper block (2 m × 1 m, plane strain) has no support: all of its load, a pressure of
1 MPa and a shear of 0.45 MPa on its top (0.9 f N with f = 0.5: partial slip), must pass
the contact. Prints, per modulus ratio and algorithm, the relative error of ΣN and Σx_t
against the exact statics (2e6 N and −9e5 N, over the load 2e6 N), the tool's own
checks ("body equilibrium", "force consistency") and the zones.
Run:  .venv/bin/python benchmarks/stiffness_ratio.py [--ratios 1 1e4 1e8 1e12]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "contact"))

import contactlcp as cl  # noqa: E402
from test_stiffness_ratio import P, S, WIDTH, stiff_on_soft  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ratios", type=float, nargs="+",
                        default=[1.0, 1e2, 1e4, 1e6, 1e8, 1e10, 1e12])
    args = parser.parse_args()
    print(f"{'E ratio':>8} {'algorithm':>11} {'status':>9} {'ΣN error':>10} {'Σx_t error':>10} "
          f"{'body eq.':>9} {'force cons.':>11}  zones")
    for ratio in args.ratios:
        for algorithm in ("compression", "load"):
            res = cl.solve(stiff_on_soft(ratio), algorithm=algorithm)
            if res.table is None:
                print(f"{ratio:8.0e} {algorithm:>11} {res.status:>9}")
                continue
            load = P * WIDTH
            en = abs(res.table.x_n.sum() - load) / load
            et = abs(res.table.x_t.sum() + S * WIDTH) / load
            c = res.table.counts()
            print(f"{ratio:8.0e} {algorithm:>11} {res.status:>9} {en:10.1e} {et:10.1e} "
                  f"{res.checks['body equilibrium']:9.1e} {res.checks['force consistency']:11.1e}"
                  f"  {c['stick']} stick, {c['slip']} slip, {c['open']} open")


if __name__ == "__main__":
    main()
