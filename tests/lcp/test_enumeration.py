"""Both algorithms against brute-force enumeration of all 2ⁿ complementary bases."""

import numpy as np
import pytest

from contactlcp.lcp import lemke, load_path
from tests.lcp.reference import enumerate_solutions, random_p_matrix, random_spd

RTOL = 1e-10


def _close(z, ref):
    return np.abs(z - ref).max() <= RTOL * max(1.0, np.abs(ref).max())


@pytest.mark.parametrize("kind", ["spd", "p_matrix"])
@pytest.mark.parametrize("seed", range(40))
def test_both_algorithms_match_enumeration(kind, seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 9))
    M = random_spd(rng, n) if kind == "spd" else random_p_matrix(rng, n)
    q = rng.standard_normal(n)
    (ref,) = enumerate_solutions(M, q)  # a P-matrix LCP has exactly one solution
    for res in (lemke(M, q), load_path(M, q)):
        assert res.success, res.message
        assert _close(res.z, ref), (res.algorithm, res.z, ref)
        assert np.allclose(res.w, M @ ref + q, rtol=0, atol=RTOL * np.abs(q).max())
        assert res.residual <= 1e-12 * np.abs(q).max()


@pytest.mark.parametrize("seed", range(25))
def test_load_path_events_are_solutions_at_their_load_factor(seed):
    """At every recorded event λ_k the state solves LCP(M, q_fixed + λ_k q_load)."""
    rng = np.random.default_rng(100 + seed)
    n = int(rng.integers(2, 8))
    M = random_p_matrix(rng, n)
    q_fixed = rng.uniform(-0.5, 1.0, n)
    q_load = rng.standard_normal(n) * 2.0
    res = load_path(M, q_load, q_fixed, keep_states=True)
    assert res.success, res.message
    assert res.load_factor == 1.0
    lambdas = [s.parameter for s in res.history]
    assert all(b >= a - 1e-12 for a, b in zip(lambdas, lambdas[1:])), lambdas  # P: monotone
    for step in res.history:
        lam = step.parameter
        assert 0.0 <= lam <= 1.0
        (ref,) = enumerate_solutions(M, q_fixed + lam * q_load)
        assert _close(step.z, ref), (step, ref)
    (final,) = enumerate_solutions(M, q_fixed + q_load)
    assert _close(res.z, final)


def test_load_path_without_load_events_goes_straight_to_full_load():
    """q_fixed >= 0 solved by z = 0 and a load that keeps w >= 0: no event at all."""
    M = np.array([[2.0, 1.0], [1.0, 3.0]])
    res = load_path(M, q_load=[1.0, 0.5], q_fixed=[0.2, 0.1])
    assert res.success and res.steps == 0
    assert np.array_equal(res.z, [0.0, 0.0])
    assert np.allclose(res.w, [1.2, 0.6])


def test_load_path_first_event_at_the_right_load_factor():
    """w = M z + q_fixed + λ q_load with M = I: w_0 = 1 - 4λ reaches 0 at λ = 0.25."""
    res = load_path(np.eye(2), q_load=[-4.0, 1.0], q_fixed=[1.0, 1.0], keep_states=True)
    assert res.success
    assert [(s.entering_name, s.leaving_name) for s in res.history] == [("lambda", "w[0]")]
    assert res.history[0].parameter == pytest.approx(0.25, rel=1e-14)
    assert res.z == pytest.approx([3.0, 0.0], rel=1e-14)  # z_0 = 4λ - 1 at λ = 1
