"""Verdicts of the engine are confirmed on the caller's own data (issue 9, point 3):
a "solved" z must solve the given LCP, a ray must hold on it, and a ray reached only
because a real pivot fell below the default tolerance is run again with tight ones."""

import numpy as np
import pytest

from contactlcp.lcp import lcp_error, lemke, load_path

# U^T diag(U) U with U upper triangular: symmetric with positive pivots (a P-matrix) of
# condition 1.9e21; the default path "solves" it with a z that leaves w far below zero
M_SINGULAR = np.array([[ 1.9154971242864413e-05, -1.9195579067103394e+00,
         1.1343410454640916e+00, -1.5360901769219169e+00,
        -3.9963478684099241e-01, -9.7928763147192895e-03],
       [-1.9195579067103397e+00,  1.9236272978414423e+05,
        -1.1367458061508731e+05,  1.5393466307755298e+05,
         4.0048199767613623e+04,  9.8136368470709101e+02],
       [ 1.1343410454640916e+00, -1.1367458061508730e+05,
         6.7174865237285907e+04, -9.0970306078586102e+04,
        -2.3688597687407942e+04, -5.8848724301913035e+02],
       [-1.5360901769219169e+00,  1.5393466307755298e+05,
        -9.0970306078586102e+04,  1.3024984667624431e+05,
         6.9190600910595822e+04,  1.4016529934921959e+04],
       [-3.9963478684099241e-01,  4.0048199767613616e+04,
        -2.3688597687407942e+04,  6.9190600910595822e+04,
         2.0708350686860905e+05, -4.8356294704186612e+03],
       [-9.7928763147192895e-03,  9.8136368470709101e+02,
        -5.8848724301913046e+02,  1.4016529934921960e+04,
        -4.8356294704186548e+03,  1.6066321732339943e+06]])
Q_SINGULAR = np.array([-0.012369142755455488, -0.06067489197361887 ,
       -0.153286684358687   , -0.014739506327479111,
        0.00179870764007859 , -0.04373864759857874 ])


@pytest.mark.parametrize("solver", [lemke, load_path])
def test_a_numerically_singular_problem_is_a_numerical_failure_not_solved(solver):
    res = solver(M_SINGULAR, Q_SINGULAR)
    # before: lemke returned "solved" with a relative error of 1.0
    if res.status == "solved":
        assert lcp_error(M_SINGULAR, Q_SINGULAR, res.z) <= 1e-8
    else:
        assert res.status in ("numerical_failure", "ray")


def _spd(rng, n, cond):
    Q, _ = np.linalg.qr(rng.normal(size=(n, n)))
    return Q @ np.diag(np.logspace(0, -np.log10(cond), n)) @ Q.T


@pytest.mark.parametrize("solver", [lemke, load_path])
def test_ill_conditioned_spd_problems_are_solved_never_a_ray(solver):
    """An SPD LCP always has a unique solution; up to condition 1e12 every one of 150
    random instances must be solved, and the solution must be one on the given data
    (before the confirming run, 4 of 150 ended on a "ray" with lemke and 1 with
    load_path)."""
    rng = np.random.default_rng(7)
    statuses = []
    for _ in range(150):
        n = int(rng.integers(2, 12))
        M = _spd(rng, n, 10 ** rng.uniform(6, 12))
        q = rng.normal(size=n)
        res = solver(M, q)
        statuses.append(res.status)
        if res.status == "solved":
            assert lcp_error(M, q, res.z) <= 1e-8
    assert statuses.count("solved") == 150, {s: statuses.count(s) for s in set(statuses)}


def test_lcp_error_measures_a_wrong_solution():
    M = np.array([[2.0, 1.0], [1.0, 2.0]])
    q = np.array([-1.0, -1.0])
    z = np.array([1.0, 1.0]) / 3.0          # the solution: w = 0
    assert lcp_error(M, q, z) <= 1e-15
    # z·0.9 leaves w = −0.1 against the scale max|q| = 1
    assert lcp_error(M, q, z * 0.9) == pytest.approx(0.1, rel=1e-12)
    assert lcp_error(M, q, np.array([-0.1, 0.5])) > 1e-2


def test_a_ray_is_checked_on_the_given_data():
    from contactlcp.lcp.verdicts import ray_error as _ray_error
    from contactlcp.lcp.result import Ray
    # w = M z + q with M = [[0, -1], [1, 0]] (PSD) and q = (-1, -1) is infeasible
    M = np.array([[0.0, -1.0], [1.0, 0.0]])
    q = np.array([-1.0, -1.0])
    res = lemke(M, q)
    assert res.status == "ray"
    assert _ray_error(M, np.ones(2), res.ray) <= 1e-12
    # the same direction with a w that M does not give is not a ray of this problem
    bad = Ray(res.ray.entering, res.ray.z, res.ray.w + 0.5, res.ray.parameter)
    assert _ray_error(M, np.ones(2), bad) > 1e-2
