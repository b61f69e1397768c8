"""Warm starts (``start=``): a solve that begins at the basis of a nearby solved problem,
as a staged load does. Reference: the cold solve of the same LCP (an SPD LCP has one
solution, so both must give it to round-off)."""

import numpy as np
import pytest

from contactlcp.lcp import lcp_error, lemke, load_path


def _spd(n, seed):
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((n, n))
    return A @ A.T / n + np.eye(n), rng.standard_normal(n)


def test_the_solved_basis_of_the_same_problem_solves_it_in_zero_pivots():
    M, q = _spd(30, 1)
    cold = lemke(M, q)
    warm = lemke(M, q, start=cold.basis)
    assert cold.success and warm.success
    assert cold.steps > 5 and warm.steps == 0
    assert np.abs(warm.z - cold.z).max() <= 1e-12 * np.abs(cold.z).max()


@pytest.mark.parametrize("seed", range(5))
def test_a_nearby_problem_is_solved_from_the_old_basis_in_fewer_pivots(seed):
    M, q = _spd(40, seed)
    first = lemke(M, q)
    q2 = q + 0.05 * np.random.default_rng(100 + seed).standard_normal(q.size)
    cold = lemke(M, q2)
    warm = lemke(M, q2, start=first.basis)
    assert warm.success and lcp_error(M, q2, warm.z) <= 1e-12
    assert np.abs(warm.z - cold.z).max() <= 1e-10 * np.abs(cold.z).max()
    assert warm.steps < cold.steps, (warm.steps, cold.steps)


def test_staged_load_path_ends_where_one_stage_does():
    """Stage 1 to q_fixed + q1, then stage 2 adds q2 from the end of stage 1 (its basis
    and state): the end is the solution of (M, q_fixed + q1 + q2)."""
    n = 25
    M, q_fixed = _spd(n, 7)
    q_fixed = np.abs(q_fixed)                     # the start z = 0 solves (M, q_fixed)
    rng = np.random.default_rng(8)
    q1, q2 = rng.standard_normal(n), rng.standard_normal(n)
    s1 = load_path(M, q1, q_fixed)
    assert s1.success
    s2 = load_path(M, q2, q_fixed + q1, z_start=s1.z, start=s1.basis)
    assert s2.success and s2.start_steps == 0
    ref = lemke(M, q_fixed + q1 + q2)
    assert np.abs(s2.z - ref.z).max() <= 1e-10 * np.abs(ref.z).max()


def test_a_start_that_is_not_a_complementary_basis_is_refused_by_name():
    M, q = _spd(4, 2)
    with pytest.raises(ValueError, match=r"both w\[3\] and z\[3\]"):
        lemke(M, q, start=[0, 7, 2, 3])            # 7 is z[3], and w[3] is there too
    with pytest.raises(ValueError, match=r"start\[1\] = 9: variable numbers"):
        lemke(M, q, start=[0, 9, 2, 3])
    with pytest.raises(ValueError, match="start has 3 entries"):
        load_path(M, q, start=[0, 1, 2])


def test_a_singular_start_falls_back_to_the_cold_start():
    """z_0 and z_1 basic on a matrix whose first two columns are equal: singular."""
    M = np.array([[2.0, 2.0, 0.0], [1.0, 1.0, 0.0], [0.0, 0.0, 1.0]]) + np.eye(3) * [0, 0, 0]
    M[2, 2] = 3.0
    q = np.array([-1.0, 1.0, -2.0])
    res = lemke(M, q, start=[3, 4, 2])
    cold = lemke(M, q)
    assert res.status == cold.status
    if cold.success:
        assert np.allclose(res.z, cold.z, rtol=0, atol=1e-12)
