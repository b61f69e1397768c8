"""Our Lemke engine against Siconos' ``lcp_lexicolemke`` on the same LCPs.

Compares ``contactlcp.lcp.lemke(M, q, covering="ones")`` (revised method on the inverse
of the basis' k × k block of non-identity columns, compiled with numba) with Siconos numerics ``lcp_lexicolemke`` (C, full dense
tableau ``[q | I | -e | -M]``, lexicographic ratio test; covering vector ``e`` too) on

* random symmetric positive-definite LCPs, ``M = A Aᵀ / n + I``, ``q`` standard normal
  (about half negative), n = 100, 300, 1000, 2000;
* contact LCPs of the project's examples: the three plates (method.md §8 example 3) with
  elements of h = 0.25, 0.125 and 0.0625 m, the block on a block
  (examples/block_on_block.toml), the two bodies with gaps
  (examples/two_bodies_gaps.toml) and Hertz line contact with a/h = 20
  (contactlcp.verify.models.hertz_model(20)).

Columns: ``steps`` our pivots; ``iters`` Siconos' ``iparam[SICONOS_IPARAM_ITER_DONE]``,
which leaves out the first pivot (the covering variable entering), so on the same path
``steps = iters + 1``; ``ours [s]`` and ``sic [s]`` the best wall time (seconds) of
``--repeat`` runs, alternating which solver goes first so that machine noise hits both;
``ratio`` ours / Siconos; ``err`` :func:`contactlcp.lcp.lcp_error` (relative) of each
``z`` on the same ``M``, ``q``; ``dz`` ``max|z_ours - z_sic| / max|z_ours|``. Our time is
the whole ``lemke`` call in this process (setup, path, final solve and verification; the
data are loaded before); Siconos' is measured in the worker around the
``lcp_lexicolemke`` call only (the tableau is built inside it).

Siconos is the Debian package python3-siconos (``apt-get install -y python3-siconos``),
importable only from ``/usr/bin/python3``; it runs in a subprocess,
benchmarks/siconos_worker.py. Without it the script says so and prints our columns only.
The LCPs are cached as .npz files in ``$TMPDIR/contactlcp-lcp-vs-siconos`` (``--rebuild``
builds them again), so a second run spends its time solving.

``--profile [N ...]`` adds where our time goes on the random problems of n = 300 and
1000 (or the sizes given), in ms and µs per pivot: the compiled loop of plain steps, the
steps taken in Python, the refactorisations, twin detection, the final solve, the
verification and the rest. ``--basis`` adds, for the contact problems, the number of
basic ``z`` variables (basis entries ``n <= k < 2n``) at the end of the path, its mean
and maximum over the path (read from the history). ``--profile`` wraps internal
functions of ``contactlcp.lcp`` for the run and restores them.

``--blas-threads K`` limits our process's BLAS to K threads around each call (the engine
itself runs every solve on one thread). Siconos' lexicolemke is plain single-threaded C.

Run (from the repository root):

    PYTHONPATH=src .venv/bin/python benchmarks/lcp_vs_siconos.py [--quick] [--repeat K]
        [--only NAME ...] [--profile [N ...]] [--basis] [--blas-threads K] [--rebuild]

``--only`` keeps the problems whose name contains NAME (repeatable): spd-100 ... spd-2000,
plates-h0.25, plates-h0.125, plates-h0.0625, block_on_block, two_bodies_gaps,
hertz-a/h20. ``--quick`` leaves out spd-1000, spd-2000 and plates-h0.0625. The machine
is noisy: compare rows of one run, not runs on different days.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import json
import subprocess
import tempfile
import time
from collections import defaultdict
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

import contactlcp as cl
from contactlcp.analysis import ContactModel
from contactlcp.examples import three_plates
from contactlcp.io import load_model
from contactlcp.lcp import lcp_error, lemke
from contactlcp.verify.models import hertz_model

ROOT = Path(__file__).resolve().parents[1]
WORKER = Path(__file__).resolve().with_name("siconos_worker.py")
SYSTEM_PYTHON = "/usr/bin/python3"
CACHE = Path(tempfile.gettempdir()) / "contactlcp-lcp-vs-siconos"
CACHE_VERSION = 1  # bump when a problem's definition changes


# --------------------------------------------------------------------------- problems
def random_spd(n: int, seed: int):
    """``M = A Aᵀ / n + I``, ``q`` standard normal (as benchmarks/lcp_scaling.py)."""
    rng = np.random.default_rng([seed, n])
    A = rng.standard_normal((n, n))
    return A @ A.T / n + np.eye(n), rng.standard_normal(n)


def contact(build: Callable[[], ContactModel]):
    def lcp():
        prepared = cl.prepare(build())
        return prepared.lcp.M, prepared.lcp.q
    return lcp


@dataclass
class Problem:
    name: str
    build: Callable[[], tuple]  # () -> (M, q)
    quick: bool  # part of --quick
    is_contact: bool


def problems(seed: int) -> list[Problem]:
    out = [Problem(f"spd-{n}", (lambda n=n: random_spd(n, seed)), n <= 300, False)
           for n in (100, 300, 1000, 2000)]
    out += [Problem(f"plates-h{h:g}", contact(lambda h=h: three_plates(h=h)), h >= 0.125, True)
            for h in (0.25, 0.125, 0.0625)]
    for name in ("block_on_block", "two_bodies_gaps"):
        path = ROOT / "examples" / f"{name}.toml"
        out.append(Problem(name, contact(lambda p=path: load_model(p).contact_model), True, True))
    out.append(Problem("hertz-a/h20", contact(lambda: hertz_model(20)[0]), True, True))
    return out


def cached(problem: Problem, seed: int, rebuild: bool) -> tuple[np.ndarray, np.ndarray, Path]:
    """``M, q`` of a problem and the .npz file that holds them (built on first use)."""
    CACHE.mkdir(parents=True, exist_ok=True)
    tag = problem.name.replace("/", "") + (f"-seed{seed}" if not problem.is_contact else "")
    path = CACHE / f"v{CACHE_VERSION}-{tag}.npz"
    if rebuild or not path.exists():
        M, q = problem.build()
        tmp = path.with_suffix(".tmp.npz")
        np.savez(tmp, M=np.asarray(M, float), q=np.asarray(q, float))
        tmp.replace(path)
    data = np.load(path)
    return data["M"], data["q"], path


# --------------------------------------------------------------------------- Siconos
class Siconos:
    """The worker process (benchmarks/siconos_worker.py under /usr/bin/python3)."""

    def __init__(self):
        self.proc = None
        self.version = None
        self.why_not = None
        try:
            self.proc = subprocess.Popen([SYSTEM_PYTHON, str(WORKER)], stdin=subprocess.PIPE,
                                         stdout=subprocess.PIPE, text=True)
        except OSError as exc:
            self.why_not = f"cannot run {SYSTEM_PYTHON}: {exc}"
            return
        hello = self._read()
        if not hello or not hello.get("ready"):
            self.why_not = (f"{SYSTEM_PYTHON} cannot import siconos.numerics"
                            + (f" ({hello['error']})" if hello else ""))
            self.close()
        else:
            self.version = hello["version"]

    @property
    def available(self) -> bool:
        return self.proc is not None

    def _read(self):
        line = self.proc.stdout.readline()
        return json.loads(line) if line.strip() else None

    def solve(self, npz: Path) -> tuple[dict, np.ndarray]:
        out = npz.with_name(npz.stem + ".siconos-z.npy")
        self.proc.stdin.write(json.dumps({"npz": str(npz), "out": str(out)}) + "\n")
        self.proc.stdin.flush()
        reply = self._read()
        if reply is None:
            raise RuntimeError("the Siconos worker stopped (see its error output above)")
        return reply, np.load(out)

    def close(self) -> None:
        if self.proc is not None:
            with contextlib.suppress(OSError):
                self.proc.stdin.write("\n")
                self.proc.stdin.close()
            self.proc.wait(timeout=30)
            self.proc = None


# --------------------------------------------------------------------------- table
def compare(problem: Problem, M, q, npz: Path, siconos: Siconos, repeat: int) -> dict:
    ours_t, sic_t = [], []
    res = sic = z_sic = None
    for rep in range(repeat):
        order = ("ours", "sic") if rep % 2 == 0 else ("sic", "ours")
        for who in order:
            if who == "ours":
                t0 = time.perf_counter()
                res = lemke(M, q, covering="ones")
                ours_t.append(time.perf_counter() - t0)
            elif siconos.available:
                sic, z_sic = siconos.solve(npz)
                sic_t.append(sic["seconds"])
    row = dict(name=problem.name, n=q.size, steps=res.steps, status=res.status,
               ours=min(ours_t), err=lcp_error(M, q, res.z))
    if sic is not None:
        zmax = float(np.abs(res.z).max(initial=0.0))
        dz = float(np.abs(res.z - z_sic).max(initial=0.0))
        row.update(iters=sic["iterations"], info=sic["info"], sic=min(sic_t),
                   sic_err=lcp_error(M, q, z_sic), dz=dz / zmax if zmax > 0 else dz)
    return row


def print_header(with_sic: bool) -> None:
    cols = f"{'problem':<16} {'n':>5} {'steps':>6}"
    if with_sic:
        cols += f" {'iters':>6}"
    cols += f" {'ours [s]':>9}"
    if with_sic:
        cols += f" {'sic [s]':>9} {'ratio':>6}"
    cols += f" {'err ours':>9}"
    if with_sic:
        cols += f" {'err sic':>9} {'dz':>9}"
    cols += "  status"
    print(cols)
    print("-" * len(cols))


def print_row(r: dict, with_sic: bool) -> None:
    line = f"{r['name']:<16} {r['n']:>5} {r['steps']:>6}"
    if with_sic:
        line += f" {r['iters']:>6}"
    line += f" {r['ours']:>9.4f}"
    if with_sic:
        line += f" {r['sic']:>9.4f} {r['ours'] / r['sic']:>6.2f}"
    line += f" {r['err']:>9.1e}"
    if with_sic:
        line += f" {r['sic_err']:>9.1e} {r['dz']:>9.1e}"
    status = r["status"]
    if with_sic:
        status += "/" + ("ok" if r["info"] == 0 else f"info={r['info']}")
    print(line + "  " + status, flush=True)


# --------------------------------------------------------------------------- profile
@contextlib.contextmanager
def wrapped(targets, loop_key: str, outside: set):
    """Wrap ``(owner, attribute, key)`` callables with timers for the duration.

    Yields ``{key: [seconds of each call]}``. Calls of keys not in ``outside`` count only
    while ``loop_key``'s callable runs (the same functions are also called before and
    after the path loop, e.g. in the final solve). Restores the originals afterwards."""
    times = defaultdict(list)
    in_loop = [False]
    saved = []
    for owner, attr, key in targets:
        fn = getattr(owner, attr)
        saved.append((owner, attr, fn))

        def timer(*args, _fn=fn, _key=key, **kwargs):
            if _key != loop_key and _key not in outside and not in_loop[0]:
                return _fn(*args, **kwargs)
            in_loop[0] |= _key == loop_key
            t0 = time.perf_counter()
            try:
                return _fn(*args, **kwargs)
            finally:
                times[_key].append(time.perf_counter() - t0)
                if _key == loop_key:
                    in_loop[0] = False
        setattr(owner, attr, timer)
    try:
        yield times
    finally:
        for owner, attr, fn in reversed(saved):
            setattr(owner, attr, fn)


def profile(M, q, name: str, runs: int = 7) -> None:
    """Where the time of one ``lemke`` call goes, over ``runs`` instrumented runs: the
    compiled loop of plain steps, the steps taken in Python (ties the compiled loop left
    to it, the end of the path), refactorisations, twin detection, the final solve, the
    verification, and the rest (input checks, scaling, set-up). Each part is shown by
    the least of its totals over the runs."""
    path_mod = importlib.import_module("contactlcp.lcp.path")
    lemke_mod = importlib.import_module("contactlcp.lcp.lemke")
    basis_mod = importlib.import_module("contactlcp.lcp.basis")
    targets = [(path_mod.Path, "plain_steps", "compiled loop"),
               (path_mod.Path, "pivot", "Python steps"),
               (basis_mod.Basis, "refactor", "refactorisations"),
               (lemke_mod, "twin_array", "twin detection"),
               (lemke_mod, "_solution", "final solve"),
               (lemke_mod, "verified", "verification")]
    n = q.size
    plain = min(_timed(lambda: lemke(M, q)) for _ in range(runs))
    parts, totals = defaultdict(list), []
    for _ in range(runs):
        with wrapped(targets, "", {key for _, _, key in targets}) as times:
            t0 = time.perf_counter()
            res = lemke(M, q)
            total = time.perf_counter() - t0
        totals.append(total)
        spent = 0.0
        for _, _, key in targets:
            parts[key].append(sum(times.get(key, [])))
            spent += parts[key][-1]
        parts["rest (checks, scaling, set-up)"].append(total - spent)
    steps = res.steps
    print(f"\n{name}: n = {n}, {steps} pivots; lemke {plain:.4f} s uninstrumented "
          f"({1e6 * plain / max(steps, 1):.1f} µs per pivot)")
    print(f"  {'part (least over the runs)':<34} {'ms':>8} {'µs/pivot':>9}")
    for key, v in parts.items():
        print(f"  {key:<34} {1e3 * min(v):>8.3f} {1e6 * min(v) / max(steps, 1):>9.1f}")


def _timed(fn, times: int = 1) -> float:
    t0 = time.perf_counter()
    for _ in range(times):
        fn()
    return time.perf_counter() - t0


def basic_z(M, q, name: str) -> None:
    """Basic z variables (basis entries n <= k < 2n) along our path and at its end, from
    the history: a pivot adds one when a z enters in place of a w or of p, and removes
    one when a w (or p) takes the place of a z."""
    n = q.size
    res = lemke(M, q)
    counts, k = [], 0
    for s in res.history:
        k += (n <= s.entering < 2 * n) - (n <= s.leaving < 2 * n)
        counts.append(k)
    final = int(np.count_nonzero((res.basis >= n) & (res.basis < 2 * n)))
    positive = int(np.count_nonzero(res.z > 0))
    mean = float(np.mean(counts)) if counts else 0.0
    z_out = sum(n <= s.leaving < 2 * n for s in res.history)  # pivots where a z left
    print(f"{name:<16} {n:>5} {res.steps:>6} {counts[-1] if counts else 0:>9} {final:>9} "
          f"{positive:>7} {mean:>8.1f} {max(counts, default=0):>6} {100 * mean / n:>6.1f}% "
          f"{z_out:>6}")


# --------------------------------------------------------------------------- main
def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small problems only")
    parser.add_argument("--repeat", type=int, default=5, metavar="K",
                        help="repetitions of each solve; the best time is shown (default 5)")
    parser.add_argument("--only", action="append", default=[], metavar="NAME",
                        help="only the problems whose name contains NAME (repeatable)")
    parser.add_argument("--seed", type=int, default=0, help="of the random problems")
    parser.add_argument("--profile", type=int, nargs="*", metavar="N",
                        help="also where our time per pivot goes, on the random SPD problems "
                             "of these sizes (default 300 1000)")
    parser.add_argument("--basis", action="store_true",
                        help="also the basic z counts along our path (contact problems)")
    parser.add_argument("--rebuild", action="store_true", help="ignore the cached LCPs")
    parser.add_argument("--blas-threads", type=int, metavar="K",
                        help="limit our process's BLAS to K threads (default: the engine's own "
                             "policy, one thread in the path loop, all threads outside it)")
    args = parser.parse_args()
    if args.profile == []:
        args.profile = [300, 1000]
    if args.blas_threads is None:
        run(args, parser)
    else:
        from threadpoolctl import threadpool_limits
        with threadpool_limits(args.blas_threads, user_api="blas"):
            run(args, parser)


def run(args, parser) -> None:
    if args.repeat < 1:
        parser.error("--repeat must be at least 1")

    chosen = [p for p in problems(args.seed)
              if (p.quick or not args.quick)
              and (not args.only or any(s in p.name for s in args.only))]
    if not chosen:
        parser.error("no problem matches --only " + " ".join(args.only))

    lemke(np.eye(2), [-1.0, 1.0])  # first call: loads the BLAS controller, not timed
    siconos = Siconos()
    if siconos.available:
        print(f"Siconos {siconos.version} lcp_lexicolemke ({SYSTEM_PYTHON}, worker "
              f"{WORKER.name}); best of {args.repeat}, alternating which goes first")
    else:
        print(f"Siconos not available: {siconos.why_not}.\n"
              "Install it with `apt-get install -y python3-siconos`; printing our solver only.")
    with_sic = siconos.available
    threads = ("the engine's own BLAS threads" if args.blas_threads is None
               else f"our BLAS limited to {args.blas_threads} thread(s)")
    print(f"{threads}; LCPs cached in {CACHE}\n")
    print_header(with_sic)
    data = {}
    try:
        for p in chosen:
            M, q, npz = cached(p, args.seed, args.rebuild)
            data[p.name] = (M, q)
            print_row(compare(p, M, q, npz, siconos, args.repeat), with_sic)
    finally:
        siconos.close()
    if with_sic:
        print("\niters: Siconos' count, without its first pivot (steps = iters + 1 on the "
              "same path); err: lcp_error of each z; dz: max|z_ours - z_sic| / max|z_ours|")

    if args.profile:
        print("\nWhere our time goes (timers around the engine's internals; 'loop overhead' "
              "is the path loop less its timed parts,\nthe timers' own cost included)")
        for n in args.profile:
            p = Problem(f"spd-{n}", lambda n=n: random_spd(n, args.seed), False, False)
            M, q, _ = cached(p, args.seed, False)
            profile(M, q, p.name)

    if args.basis:
        print("\nBasic z variables on our path (basis entries n <= k < 2n)")
        print(f"{'problem':<16} {'n':>5} {'steps':>6} {'path end':>9} {'solution':>9} "
              f"{'z > 0':>7} {'mean':>8} {'max':>6} {'mean/n':>7} {'z out':>6}")
        for p in chosen:
            if p.is_contact:
                basic_z(*data[p.name], p.name)
        print("path end: after the last pivot; solution: the final complementary basis; "
              "z > 0: positive entries of the solution;\nmean, max: over the pivots of the "
              "path; z out: pivots at which a z left the basis")


if __name__ == "__main__":
    main()
