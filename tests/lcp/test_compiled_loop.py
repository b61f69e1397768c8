"""The compiled loop of plain steps (lcp.kernels.plain_steps) and the Python loop make
the same decisions: a path taken with ``keep_states=True`` (every step in Python) and the
default one (plain steps compiled) pivot on the same variables in the same order."""

import numpy as np
import pytest

from contactlcp.lcp import lemke, load_path


def _pairs(res):
    return [(s.entering, s.leaving) for s in res.history]


def _problems():
    rng = np.random.default_rng(11)
    out = []
    for n in (5, 12, 40, 90):
        A = rng.standard_normal((n, n))
        out.append(("spd", A @ A.T / n + np.eye(n), rng.standard_normal(n)))
        P = A + n ** 0.5 * np.eye(n)            # positive diagonal dominance: a P-matrix
        out.append(("diag-dominant", P, rng.standard_normal(n)))
    # friction type: twin columns (z_t+ / z_t-) of a 3-pair block, q from a load
    m = 6
    K = rng.standard_normal((2 * m, 2 * m))
    R = K @ K.T + 2 * m * np.eye(2 * m)
    f = 0.4
    rows = np.vstack([R[:m], f * R[:m] + R[m:], f * R[:m] - R[m:]])
    M = np.hstack([rows[:, :m], rows[:, m:], -rows[:, m:]])
    F = rng.standard_normal(2 * m)
    q = np.concatenate([F[:m], f * F[:m] + F[m:], f * F[:m] - F[m:]])
    out.append(("friction", M, q))
    return out


@pytest.mark.parametrize("name, M, q", _problems(), ids=lambda v: v if isinstance(v, str) else "")
def test_lemke_compiled_and_python_paths_are_the_same(name, M, q):
    fast, slow = lemke(M, q), lemke(M, q, keep_states=True)
    assert fast.status == slow.status
    assert fast.steps == slow.steps > 0
    assert _pairs(fast) == _pairs(slow)
    if fast.success:
        assert np.abs(fast.z - slow.z).max() <= 1e-12 * max(np.abs(slow.z).max(), 1.0)


@pytest.mark.parametrize("name, M, q", _problems(), ids=lambda v: v if isinstance(v, str) else "")
def test_load_path_compiled_and_python_paths_are_the_same(name, M, q):
    q_fixed = np.abs(q)
    fast = load_path(M, -q, q_fixed)
    slow = load_path(M, -q, q_fixed, keep_states=True)
    assert fast.status == slow.status
    assert fast.steps == slow.steps
    assert _pairs(fast) == _pairs(slow)
    assert fast.load_factor == pytest.approx(slow.load_factor, abs=1e-14)


def test_contact_lcp_compiled_and_python_paths_are_the_same():
    import contactlcp as cl
    from contactlcp.examples import three_plates

    lcp = cl.prepare(three_plates()).lcp
    fast = lemke(lcp.M, lcp.q, covering=lcp.covering, twins=lcp.twins)
    slow = lemke(lcp.M, lcp.q, covering=lcp.covering, twins=lcp.twins, keep_states=True)
    assert fast.success and slow.success and fast.steps == slow.steps == 118
    assert _pairs(fast) == _pairs(slow)
    fast = load_path(lcp.M, lcp.q_load, lcp.q_fixed, z_start=lcp.z_start, twins=lcp.twins)
    slow = load_path(lcp.M, lcp.q_load, lcp.q_fixed, z_start=lcp.z_start, twins=lcp.twins,
                     keep_states=True)
    assert fast.success and slow.success and fast.steps == slow.steps
    assert _pairs(fast) == _pairs(slow)
