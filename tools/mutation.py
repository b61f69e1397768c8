"""Mutation testing of the rules that decide a result (issue 27, "checks that a wrong
answer cannot pass"): one-line changes to the deciding modules, each applied alone to a
temporary copy of the package, each followed by a chosen pytest subset. A mutant is
*killed* when its subset fails (or runs past its timeout), *survived* when it passes.

    .venv/bin/python tools/mutation.py                  # every mutant, the score at the end
    .venv/bin/python tools/mutation.py --list           # the mutants and their tests
    .venv/bin/python tools/mutation.py checks-moment mortar-farthest-face
    .venv/bin/python tools/mutation.py --existing-only  # without the tests written for them
    .venv/bin/python tools/mutation.py --source HEAD    # the last commit, not the work tree
    .venv/bin/python tools/mutation.py schur-fallback-ratio --run probe.py   # measure

The working tree is never written: ``src/contactlcp`` is copied (with its ``__pycache__``,
so numba's cached kernels of the unmutated modules are reused) into a temporary
directory, the mutation is applied there, and pytest runs from the repository root with
that copy first on ``PYTHONPATH`` (``contactlcp.__file__`` is checked to be the copy's).
Before the mutants, the same subsets run once on the unmutated copy (``--no-baseline``
skips it): a subset that fails there would "kill" every mutant, and is reported instead.

Not part of ``make test`` or CI: the 17 mutants take 3 min 15 s on 2 cores (a mutant
that survives runs its whole subset; one in lcp/kernels.py recompiles that module's numba
kernels, 20 s). Exit status 0 when every mutant is killed, 1 otherwise, 2 when a subset
fails on the unmutated copy.

Why not mutmut: mutmut 3.10 (``pip install mutmut``, optional, not a dependency of the
project; configured by ``[tool.mutmut]`` in pyproject.toml, e.g. ``source_paths =
["src/"]``, ``only_mutate = ["src/contactlcp/lcp/ratio.py"]``,
``pytest_add_cli_args_test_selection = ["tests/lcp/..."]``, run in a scratch copy of the
repository, since it writes a ``mutants/`` folder) works with the src layout on the
pure-Python modules (lcp/ratio.py: 150 mutants, 121 killed by tests/lcp/test_rules.py and
tests/lcp/test_mutants_rules.py, in 2 min 45 s). On lcp/kernels.py it stops at once,
"could not find any test case for any mutant": its functions are numba ``njit`` kernels,
which never call mutmut's trampolines. And its mutants are every operator of every
line. This runner holds a curated list instead, the rules that decide a verdict, each
with the tests meant to kill it, and mutates the kernels like any other module (numba
compiles the mutated kernel again). Add a mutant with :class:`Mutant` (its original text
must occur exactly once in its file).
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "src" / "contactlcp"


@dataclass(frozen=True)
class Mutant:
    """``file`` relative to ``src/contactlcp``; ``original`` the exact text (a line or a
    part of one, occurring once in the file), ``mutated`` its replacement; ``tests`` the
    pytest arguments (files or node ids) meant to kill it."""

    name: str
    file: str
    original: str
    mutated: str
    tests: tuple[str, ...]
    what: str = ""
    timeout: float = field(default=300.0, compare=False)


# the subsets: the tests written to kill these mutants first (pytest -x stops at their
# failure), then the existing tests of the module
T_CHECKS = ("tests/contact/test_mutants_checks.py", "tests/contact/test_stiffness_ratio.py",
            "tests/contact/test_verdicts.py")
T_MORTAR = ("tests/contact/test_mutants_mortar.py", "tests/contact/test_mortar.py",
            "tests/contact/test_mortar_pairs.py")
T_EVOL = ("tests/contact/test_mutants_evolution.py", "tests/test_history.py")
T_SCHUR = ("tests/contact/test_mutants_schur.py", "tests/contact/test_pipe_on_bedding.py")
T_LCP = ("tests/lcp/test_mutants_rules.py", "tests/lcp/test_rules.py",
         "tests/lcp/test_degenerate.py", "tests/lcp/test_twins.py")
T_SADDLE = ("tests/contact/test_stiffness_ratio.py", "tests/contact/test_zero_load_mechanism.py",
            "tests/contact/test_block.py")

MUTANTS: list[Mutant] = [
    # ------------------------------------------------------------------ contact/checks.py
    Mutant("checks-moment", "contact/checks.py",
           "return max(abs(fx.sum()) / sx, abs(fy.sum()) / sy, abs(mz.sum()) / sm)",
           "return max(abs(fx.sum()) / sx, abs(fy.sum()) / sy)",
           T_CHECKS, "moment balance dropped from the equilibrium checks"),
    Mutant("checks-rough-cone", "contact/checks.py",
           "coulomb = (pairs.kind == COULOMB) | (pairs.kind == ROUGH)\n    cone",
           "coulomb = (pairs.kind == COULOMB)\n    cone",
           T_CHECKS, "rough pairs left out of the cone check"),
    Mutant("checks-floor", "contact/checks.py",
           "floor = max(1e-4 * fscale, scales.round_off)",
           "floor = max(1e-1 * fscale, scales.round_off)",
           T_CHECKS, "the floor of an unloaded direction 1e-4 -> 1e-1 of the load"),
    Mutant("checks-balance-round-off", "contact/checks.py",
           "BALANCE_ROUND_OFF = 10.0",
           "BALANCE_ROUND_OFF = 1e6",
           ("tests/contact/test_body_balance_round_off.py",) + tuple(T_CHECKS),
           "a body balance's round-off allowance 10 -> 1e6 eps of its internal forces"),
    # ------------------------------------------------------------------ contact/mortar.py
    Mutant("mortar-farthest-face", "contact/mortar.py",
           "j = cand[np.argmin(np.abs(h[cand]))]",
           "j = cand[np.argmax(np.abs(h[cand]))]",
           T_MORTAR, "node to segment projects on the farthest face"),
    Mutant("mortar-rim-cover", "contact/mortar.py",
           "keep = np.flatnonzero((covered >= min_cover) &",
           "keep = np.flatnonzero((covered > 0) &",
           T_MORTAR, "a node covered on any share of its length keeps its link"),
    Mutant("mortar-end-normal", "contact/mortar.py",
           "n = normal_a[e[0]] + normal_a[e[-1]]",
           "n = 2.0 * normal_a[e[0]]",
           T_MORTAR, "an A edge mapped along its first node's normal, not the mean"),
    # ------------------------------------------------------------------ contact/pairs.py
    Mutant("pairs-penetration-tol", "contact/pairs.py",
           "\n    if np.any(g < -1e-9 * size):\n",
           "\n    if np.any(g < -1e-3 * size):\n",
           T_MORTAR, "an initial overlap below 1e-3 of the size clipped silently"),
    # ------------------------------------------------------------------ contact/evolution.py
    Mutant("evolution-opening-rate", "contact/evolution.py",
           "self.open = has & ((beta[p] > tz) | (rho[p] > ZERO * self.scale[n]))",
           "self.open = has & (beta[p] > tz)",
           T_EVOL, "a pair whose gap starts to open is marked open one event late"),
    Mutant("evolution-rate-roundoff", "contact/evolution.py",
           "r[np.abs(r) <= tol[D]] = 0.0",
           "r[np.abs(r) <= 0.0 * tol[D]] = 0.0",
           T_EVOL, "rates at round-off not zeroed in the rate problem"),
    Mutant("evolution-idle-restick", "contact/evolution.py",
           "for j in idle:",
           "for j in idle[:0]:",
           T_EVOL, "slip variables with zero rate not re-stuck"),
    # ------------------------------------------------------------------ contact/schur.py
    Mutant("schur-fallback-ratio", "contact/schur.py",
           "if np.any((other > 0) & (chosen > 1e2 * other)):",
           "if np.any((other > 0) & (chosen > 1e12 * other)):",
           T_SCHUR, "a pivot on a side 1e12 (not 1e2) times stiffer kept"),
    # ------------------------------------------------------------------ lcp/kernels.py
    Mutant("kernels-exact-lex", "lcp/kernels.py",
           "allowance = vals if col < 0 else err",
           "allowance = 0.0 * (vals if col < 0 else err)",
           T_LCP, "exact lexicographic comparison (ties decided by round-off)",
           timeout=600.0),
    # ------------------------------------------------------------------ lcp/ratio.py
    Mutant("ratio-natural-order", "lcp/ratio.py",
           "        if twin is None:\n            self.order = _natural(n)",
           "        if True:\n            self.order = _natural(n)",
           T_LCP, "reserves-first lexicographic order replaced by the natural order"),
    # ---------------------------------------------- beyond the 13 of issue 27 (existing tests)
    Mutant("kernels-no-pass-over", "lcp/kernels.py",
           "if free == 0 or free == m or not is_free:",
           "if True:",
           T_LCP, "a tied reserve whose twin is basic is not passed over (rule 6)",
           timeout=600.0),
    Mutant("degeneracy-no-twin-swap", "lcp/degeneracy.py",
           "return int(r) if r >= 0 and beta[r] <= var_tol[tw + n] else -1",
           "return -1",
           T_LCP, "no zero-length swap of twins (rule 1)"),
    Mutant("degeneracy-given-twins-unchecked", "lcp/degeneracy.py",
           "bad = np.abs(M[:, j] + M[:, twin[j]]).max(axis=0) > 1e-12 * scale",
           "bad = np.abs(M[:, j] + M[:, twin[j]]).max(axis=0) > 1e12 * scale",
           T_LCP, "given twin columns not checked to be exact negatives"),
    Mutant("saddle-no-equilibration", "contact/saddle.py",
           "piv.size and piv.min() > 1e-13 * piv.max():",
           "piv.size and piv.min() > 0.0 * piv.max():",
           T_SADDLE, "a tiny pivot of the diagonally scaled basic system accepted (no "
           "equilibrated fallback)"),
]


def _snapshot(dest: Path, source: str) -> Path:
    """The package as of ``source`` in ``dest/contactlcp``: ``"worktree"`` copies
    ``src/contactlcp`` (with its byte and numba caches, file times kept, so the caches of
    unchanged modules stay valid); anything else is a git revision (``HEAD``: the last
    commit, unaffected by edits in progress), extracted with ``git archive``."""
    target = dest / "contactlcp"
    if source == "worktree":
        shutil.copytree(PACKAGE, target)
        return target
    archive = subprocess.run(["git", "archive", source, "src/contactlcp"], cwd=ROOT,
                             capture_output=True, check=True).stdout
    subprocess.run(["tar", "-x", "-C", str(dest)], input=archive, check=True)
    shutil.move(str(dest / "src" / "contactlcp"), str(target))
    shutil.rmtree(dest / "src")
    return target


def _copy_package(base: Path, dest: Path) -> Path:
    """The snapshot ``base/contactlcp`` copied to ``dest/contactlcp`` with its caches
    (warmed by the baseline run) and file times."""
    target = dest / "contactlcp"
    shutil.copytree(base / "contactlcp", target)
    return target


def _apply(package: Path, mutant: Mutant) -> None:
    path = package / mutant.file
    text = path.read_text()
    count = text.count(mutant.original)
    if count != 1:
        raise SystemExit(f"mutant {mutant.name}: the original text occurs {count} times in "
                         f"src/contactlcp/{mutant.file} (expected once); update the list")
    path.write_text(text.replace(mutant.original, mutant.mutated))


def _one_line(text: str) -> str:
    return " | ".join(s.strip() for s in text.strip().splitlines())


def _env(src: Path) -> dict:
    """The environment that imports the package copy under ``src`` first."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(src), str(ROOT)] + (
        [env["PYTHONPATH"]] if env.get("PYTHONPATH") else []))
    env.setdefault("OMP_NUM_THREADS", "1")
    return env


def _pytest(src: Path, tests, timeout: float) -> tuple[str, float, str]:
    """Run pytest on ``tests`` with the package of ``src`` first; ``(outcome, seconds,
    last line)``, outcome ``passed``, ``failed``, ``timeout`` or ``error``."""
    env = _env(src)
    cmd = [sys.executable, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider",
           "-o", "addopts=", *tests]
    probe = [sys.executable, "-c", "import contactlcp; print(contactlcp.__file__)"]
    where = subprocess.run(probe, env=env, cwd=ROOT, capture_output=True, text=True)
    if not where.stdout.strip().startswith(str(src)):
        raise SystemExit(f"the copy is not imported first: {where.stdout or where.stderr}")
    t0 = time.perf_counter()
    try:
        out = subprocess.run(cmd, env=env, cwd=ROOT, capture_output=True, text=True,
                             timeout=timeout)
    except subprocess.TimeoutExpired:
        return "timeout", time.perf_counter() - t0, f"over {timeout:.0f} s"
    dt = time.perf_counter() - t0
    lines = [s for s in out.stdout.strip().splitlines() if s.strip()]
    last = lines[-1] if lines else out.stderr.strip()[-200:]
    why = [s.strip() for s in lines if s.startswith("E ")]
    if why:                                    # the first line of the failed assertion
        last = f"{last} | {why[0][:160]}"
    # pytest: 0 all passed, 1 some failed; anything else is an error of the run itself
    outcome = {0: "passed", 1: "failed"}.get(out.returncode, "error")
    return outcome, dt, last


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("names", nargs="*", help="mutants to run (default: all)")
    ap.add_argument("--list", action="store_true", help="list the mutants and exit")
    ap.add_argument("--tests", nargs="+",
                    help="one pytest subset for every mutant (after the mutants' names)")
    ap.add_argument("--timeout", type=float, help="seconds per run (default: the mutant's)")
    ap.add_argument("--source", default="worktree",
                    help="the package to mutate: 'worktree' (src/contactlcp as it is, "
                         "the default) or a git revision such as HEAD")
    ap.add_argument("--no-baseline", action="store_true",
                    help="skip the run of the subsets on the unmutated copy")
    ap.add_argument("--existing-only", action="store_true",
                    help="leave the tests written for these mutants (test_mutants_*) out "
                         "of the subsets: what the rest of the suite kills")
    ap.add_argument("--run", metavar="SCRIPT",
                    help="instead of pytest, run this Python script with each mutant "
                         "(and once without), its output shown: to measure what a "
                         "mutant changes")
    args = ap.parse_args(argv)
    by_name = {m.name: m for m in MUTANTS}
    unknown = [n for n in args.names if n not in by_name]
    if unknown:
        ap.error(f"unknown mutants {unknown}; --list shows them")
    chosen = [by_name[n] for n in args.names] if args.names else MUTANTS
    w = max(len(m.name) for m in chosen)
    if args.list:
        for m in chosen:
            print(f"{m.name:{w}s} src/contactlcp/{m.file}: {m.what}")
            print(f"{'':{w}s}   - {_one_line(m.original)}")
            print(f"{'':{w}s}   + {_one_line(m.mutated)}")
            print(f"{'':{w}s}   tests: {' '.join(m.tests)}")
        return 0

    def subset(m: Mutant):
        tests = tuple(args.tests) if args.tests else m.tests
        if args.existing_only:
            tests = tuple(t for t in tests if "test_mutants_" not in t)
        return tests

    rows = []
    with tempfile.TemporaryDirectory(prefix="contactlcp-mutation-") as tmp:
        base = Path(tmp) / "base"
        base.mkdir()
        _snapshot(base, args.source)
        if args.run:
            script = str(Path(args.run).resolve())
            for label, m in [("unmutated", None)] + [(m.name, m) for m in chosen]:
                src = base
                if m is not None:
                    src = Path(tmp) / m.name
                    src.mkdir()
                    _apply(_copy_package(base, src), m)
                out = subprocess.run([sys.executable, script], env=_env(src), cwd=ROOT,
                                     capture_output=True, text=True)
                print(f"--- {label}\n{out.stdout}{out.stderr[-2000:]}", flush=True)
            return 0
        if not args.no_baseline:
            for tests in dict.fromkeys(subset(m) for m in chosen):
                outcome, dt, last = _pytest(base, tests, args.timeout or 600.0)
                print(f"baseline {' '.join(tests)}: {outcome} ({dt:.1f} s) {last}", flush=True)
                if outcome != "passed":
                    print("the subset fails without a mutant: fix it first", file=sys.stderr)
                    return 2
        for m in chosen:
            work = Path(tmp) / m.name
            work.mkdir()
            pkg = _copy_package(base, work)
            _apply(pkg, m)
            outcome, dt, last = _pytest(work, subset(m), args.timeout or m.timeout)
            verdict = {"failed": "killed", "timeout": "killed (timeout)",
                       "passed": "SURVIVED"}.get(outcome, "error")
            rows.append((m, verdict, dt, last))
            print(f"{m.name:{w}s} {verdict:17s} {dt:6.1f} s  {last}", flush=True)
            shutil.rmtree(work, ignore_errors=True)
    killed = sum(v.startswith("killed") for _, v, _, _ in rows)
    errors = sum(v == "error" for _, v, _, _ in rows)
    print()
    print(f"{'mutant':{w}s} {'file':22s} verdict")
    for m, v, _, _ in rows:
        print(f"{m.name:{w}s} {m.file:22s} {v}")
    scored = len(rows) - errors
    score = killed / scored if scored else 0.0
    print(f"\nmutation score: {killed}/{scored} killed ({100 * score:.0f} %)"
          + (f", {errors} run(s) in error" if errors else ""))
    return 0 if killed == scored and not errors else 1


if __name__ == "__main__":
    sys.exit(main())
