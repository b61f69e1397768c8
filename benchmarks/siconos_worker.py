"""Worker of benchmarks/lcp_vs_siconos.py: solves LCPs with Siconos ``lcp_lexicolemke``.

Siconos (Debian package python3-siconos) is importable only from the system interpreter,
so the benchmark runs this file as ``/usr/bin/python3 siconos_worker.py`` and talks to
it through one JSON object per line:

* on start the worker writes ``{"ready": true, "version": "..."}``, or
  ``{"ready": false, "error": "..."}`` and exits when ``siconos.numerics`` cannot be
  imported;
* request ``{"npz": PATH, "out": PATH}``: solve the LCP ``w = M z + q`` whose arrays
  ``M`` and ``q`` are in the .npz file (loaded once and kept while the same file is asked
  for again), write ``z`` to ``out`` (.npy) and reply ``{"seconds": t, "iterations": k,
  "info": i}``. ``t`` is wall time (``time.perf_counter``) around the
  ``lcp_lexicolemke`` call only: not the loading, not the building of the ``LCP``
  object. ``k`` is ``iparam[SICONOS_IPARAM_ITER_DONE]``; ``i`` is 0 on success;
* an empty line or end of input ends the worker.

Needs numpy only besides Siconos; uses no ContactLCP code (it runs outside the venv).
"""

import json
import sys
import time


def _reply(obj) -> None:
    sys.stdout.write(json.dumps(obj) + "\n")
    sys.stdout.flush()


def main() -> None:
    try:
        import numpy as np
        import siconos
        import siconos.numerics as sn
    except Exception as exc:  # any failure to import means: no Siconos here
        _reply({"ready": False, "error": f"{type(exc).__name__}: {exc}"})
        return
    _reply({"ready": True, "version": str(getattr(siconos, "version", "?"))})

    loaded_path, problem, n = None, None, 0
    for line in sys.stdin:
        line = line.strip()
        if not line:
            break
        request = json.loads(line)
        if request["npz"] != loaded_path:
            data = np.load(request["npz"])
            M = np.asfortranarray(data["M"], dtype=float)  # Siconos' dense storage
            q = np.ascontiguousarray(data["q"], dtype=float)
            n = q.size
            problem = sn.LCP(M, q)
            loaded_path = request["npz"]
        options = sn.SolverOptions(sn.SICONOS_LCP_LEMKE)  # lcp_lexicolemke's options
        options.iparam[sn.SICONOS_IPARAM_MAX_ITER] = 50 * n  # as our default max_steps
        z = np.zeros(n)
        w = np.zeros(n)
        t0 = time.perf_counter()
        info = sn.lcp_lexicolemke(problem, z, w, options)
        seconds = time.perf_counter() - t0
        np.save(request["out"], z)
        _reply({"seconds": seconds, "iterations": int(options.iparam[sn.SICONOS_IPARAM_ITER_DONE]),
                "info": int(info)})


if __name__ == "__main__":
    main()
