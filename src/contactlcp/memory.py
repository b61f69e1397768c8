"""Peak memory of a phase: :class:`PeakMemory`, a context manager.

What it measures: the **resident set size (RSS) of the whole process**, in MB
(10**6 bytes), the largest value seen while the block ran. That is every page of the
process held in RAM, whoever allocated it: numpy and scipy arrays, and also memory of C
and Fortran libraries such as SuperLU's factors or BLAS work space, which
:mod:`tracemalloc` (Python allocations only) would not see. It is the process's figure,
not the block's own: it includes what was resident before the block (``start_mb``) and
what other threads allocate meanwhile; ``peak_mb - start_mb`` is how much the block
added at most.

How: on Linux it reads ``/proc/self/statm`` on enter and on exit (in the calling
thread) and, in between, every ``interval`` seconds (2 ms by default) from one daemon
thread shared by all blocks. A peak shorter than the interval can be missed; an
allocation still held at exit is always seen. While the block runs pure Python code
(holding the GIL) the readings come only as often as the interpreter switches threads,
every 5 ms (``sys.getswitchinterval()``); in numpy, scipy or SuperLU code, which
releases the GIL, every ``interval``. The thread is started once per process and sleeps,
without a wake-up, while no block runs, so a block costs about 30 µs (two reads) and no
thread start or join; while it runs, a reading costs the thread a wake-up (some 30 µs
of CPU time, mostly the kernel's) and the GIL for 2 µs: on a 0.05 s phase under 1 ms
of CPU time, on another core, and no wall-clock difference beyond the noise of the
phase's own timing. Blocks can be nested (every running block gets every reading); one
instance runs one block at a time.

Where ``/proc`` is absent (macOS, BSD) it falls back to
``resource.getrusage(RUSAGE_SELF).ru_maxrss``: the largest RSS of the process's whole
life so far, so ``peak_mb`` is then the high-water mark up to the block's end (exact
for the phase that set it, an upper bound for the others). Without either (Windows)
``peak_mb`` is NaN.

Typical use::

    with PeakMemory() as mem:
        factorize()
    print(f"{mem.peak_mb:.0f} MB")
"""

from __future__ import annotations

import math
import os
import sys
import threading

__all__ = ["PeakMemory", "rss_mb", "machine_bytes"]

_STATM = "/proc/self/statm"
_PAGE = os.sysconf("SC_PAGE_SIZE") if hasattr(os, "sysconf") else 4096
_MB = 1e6


def _maxrss_mb() -> float:
    """The process's largest RSS so far [MB] (``ru_maxrss``: kB on Linux, bytes on
    macOS), or NaN where :mod:`resource` is absent."""
    try:
        import resource
    except ImportError:
        return math.nan
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return peak / _MB if sys.platform == "darwin" else peak * 1024 / _MB


def _open_statm() -> int | None:
    try:
        return os.open(_STATM, os.O_RDONLY)
    except OSError:
        return None


def _read(fd: int | None) -> float:
    """The RSS [MB] from an open ``/proc/self/statm`` (its second field, in pages), or
    the fallback without one."""
    if fd is None:
        return _maxrss_mb()
    return int(os.pread(fd, 128, 0).split()[1]) * _PAGE / _MB


def rss_mb() -> float:
    """The process's RSS now [MB] (where ``/proc`` is absent: its peak so far)."""
    fd = _open_statm()
    try:
        return _read(fd)
    finally:
        if fd is not None:
            os.close(fd)


_MEMINFO = "/proc/meminfo"
#: cgroup limits of the process's memory (v2, then v1): a container's share of the machine
_CGROUP_LIMITS = ("/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes")


def machine_bytes() -> tuple[int | None, int | None]:
    """``(total, available)``: the memory this process can have [bytes] (the machine's
    physical memory, or a container's limit when that is smaller) and how much of it is
    available now (``MemAvailable``); None where it cannot be read."""
    total = available = None
    try:
        with open(_MEMINFO) as fh:
            info = {k: int(v.split()[0]) * 1024 for k, v in
                    (line.split(":", 1) for line in fh if ":" in line)
                    if v.split() and v.split()[0].isdigit()}
        total, available = info.get("MemTotal"), info.get("MemAvailable")
    except OSError:
        pass
    if total is None and hasattr(os, "sysconf"):
        try:
            total = os.sysconf("SC_PHYS_PAGES") * _PAGE
        except (ValueError, OSError):
            total = None
    for path in _CGROUP_LIMITS:
        try:
            with open(path) as fh:
                text = fh.read().strip()
        except OSError:
            continue
        if text.isdigit() and total is not None and int(text) < total:
            total = int(text)
            available = min(available, total) if available is not None else None
        break
    return total, available


# the shared sampler: the running blocks, and the thread that reads for them
_cond = threading.Condition()
_active: list[PeakMemory] = []
_thread: threading.Thread | None = None


def _sampler() -> None:
    fd = _open_statm()              # this process's (a fork starts its own thread)
    while True:
        with _cond:
            while not _active:
                _cond.wait()        # idle: no wake-ups while no block runs
            _cond.wait(min(m.interval for m in _active))
            if not _active:
                continue
        value = _read(fd)
        with _cond:
            for m in _active:
                m._seen(value)


def _after_fork() -> None:          # the child has no sampler thread, and a fresh lock
    global _cond, _active, _thread
    _cond, _active, _thread = threading.Condition(), [], None


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_after_fork)


class PeakMemory:
    """The peak RSS of the process while the ``with`` block runs (see the module).

    After the block: ``peak_mb`` the largest RSS seen [MB], ``start_mb`` the RSS on
    entry, ``samples`` how many readings were taken (entry and exit included).
    ``interval`` seconds between the sampling thread's readings (with nested blocks the
    shortest interval of those running)."""

    def __init__(self, interval: float = 0.002):
        self.interval = interval
        self.start_mb = math.nan
        self.peak_mb = math.nan
        self.samples = 0

    def _seen(self, value: float) -> None:
        self.samples += 1
        if not value <= self.peak_mb:      # also replaces the initial NaN
            self.peak_mb = value

    def __enter__(self) -> PeakMemory:
        global _thread
        value = rss_mb()
        with _cond:
            if self in _active:
                raise RuntimeError("PeakMemory: this instance is already running; use one "
                                   "instance per block")
            self.start_mb, self.peak_mb, self.samples = value, value, 1
            if _thread is None or not _thread.is_alive():
                _thread = threading.Thread(target=_sampler, name="PeakMemory", daemon=True)
                _thread.start()
            _active.append(self)
            _cond.notify()                 # the sampler takes this block's interval
        return self

    def __exit__(self, *exc) -> None:
        value = rss_mb()
        with _cond:
            _active.remove(self)
            self._seen(value)
