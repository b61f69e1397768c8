"""Input checking: clear ValueErrors naming the argument; q >= 0 needs no pivot."""

import numpy as np
import pytest

from contactlcp.lcp import Tolerances, lemke, load_path


def test_nonnegative_q_returns_zero_in_zero_steps():
    res = lemke(np.array([[1.0, 2.0], [3.0, -4.0]]), [0.5, 0.0])
    assert res.success and res.steps == 0 and res.history == []
    assert np.array_equal(res.z, [0.0, 0.0]) and np.array_equal(res.w, [0.5, 0.0])


def test_user_covering_vector():
    M = np.array([[2.0, 1.0], [1.0, 2.0]])
    q = np.array([-3.0, -3.0])
    res = lemke(M, q, covering=[1.0, 3.0])
    assert res.success and res.z == pytest.approx([1.0, 1.0], rel=1e-14)
    assert res.history[0].parameter == pytest.approx(3.0)  # max(-q_i / c_i) = 3 / 1


@pytest.mark.parametrize(
    "covering, words",
    [([0.0, 1.0], r"c\[0\] = 0"), ([1.0, -1.0], "covering vector"), ([1.0], "covering has 1"),
     ("twos", "expected 'ones'")],
)
def test_infeasible_or_malformed_covering(covering, words):
    with pytest.raises(ValueError, match=words):
        lemke(np.eye(2), [-1.0, 0.5] if covering == [1.0, -1.0] else [-1.0, -1.0],
              covering=covering)


def test_negative_covering_entry_on_a_positive_row_is_rejected_when_it_breaks_the_start():
    with pytest.raises(ValueError, match="row 1 has q \\+ c p"):
        lemke(np.eye(2), [-2.0, 0.5], covering=[1.0, -1.0])


@pytest.mark.parametrize(
    "M, q, words",
    [(np.ones((2, 3)), [1.0, 1.0], "square"), (np.eye(2), [1.0], "q has 1 entries"),
     (np.array([[1.0, np.nan], [0.0, 1.0]]), [1.0, 1.0], r"M\[0, 1\]"),
     (np.eye(2), [1.0, np.inf], r"q\[1\]"), ("abc", [1.0], "square")],
)
def test_bad_arrays(M, q, words):
    with pytest.raises(ValueError, match=words):
        lemke(M, q)


def test_bad_z_start():
    with pytest.raises(ValueError, match="z_start is not a solution"):
        load_path(np.eye(2), [1.0, 1.0], q_fixed=[-1.0, 0.0], z_start=[0.0, 0.0])


def test_tolerances_are_checked_and_overridable():
    with pytest.raises(ValueError, match="Tolerances.zero"):
        Tolerances(zero=-1.0)
    res = lemke(np.eye(2), [-1.0, -2.0], tolerances=Tolerances(zero=1e-8, pivot=1e-8))
    assert res.success and res.z == pytest.approx([1.0, 2.0])


def test_history_names_variables():
    M = np.array([[2.0, 1.0], [1.0, 2.0]])
    res = lemke(M, [-1.0, 1.0])
    assert [(s.entering_name, s.leaving_name) for s in res.history] == [("p", "w[0]"), ("z[0]", "p")]
    assert res.z == pytest.approx([0.5, 0.0])


def test_progress_is_called_at_least_every_64_pivots_and_at_the_end():
    calls = []
    M = np.eye(3) + np.ones((3, 3))
    res = lemke(M, -np.ones(3), progress=lambda k, p: calls.append((k, p)))
    assert calls[-1] == (res.steps, 0.0)  # p reached 0 at the last pivot
    calls.clear()
    res = load_path(M, -np.ones(3), progress=lambda k, lam: calls.append((k, lam)))
    assert calls[-1][0] == res.steps
    # a long path: step counts increase, at most 64 apart, the last one the end
    rng = np.random.default_rng(3)
    A = rng.standard_normal((300, 300))
    calls.clear()
    res = lemke(A @ A.T / 300 + np.eye(300), -np.abs(rng.standard_normal(300)),
                progress=lambda k, p: calls.append(k))
    assert res.steps > 200
    gaps = np.diff([0] + calls)
    assert gaps.min() >= 1 and gaps.max() <= 64 and calls[-1] == res.steps