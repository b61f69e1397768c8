"""Every rule of the pivoting engine earned by a test (lcp/lemke.py, method.md §5).

Each test is the smallest LCP found (by a systematic search, see the docstrings) that the
engine solves and that fails once the named rule is taken out of ``contactlcp/lcp/lemke.py``
(the rest of the code unchanged). The failure without the rule was measured on the engine
of commit c04862d; it is quoted in the docstring and not asserted, since the rule can't be
switched off from the public API. Only the public API is used: ``lemke``, ``load_path``,
``lcp_error`` and the result fields.

The searches: exhaustive over all LCPs of size 2 with entries in {-2, ..., 2} and of size 3
with entries in {-1, 0, 1} (both algorithms), random integer, P, PSD and twin-column
(friction-type) LCPs of size 2-8, every m = 1 friction LCP from an integer R (2 × 2, SPD),
integer R_F and f in {0.5, 1, 2}, random real and ill-conditioned ones; every failure found
was then shrunk (rows deleted, entries moved towards 0) while it still failed.

Rule 9 (``clean()`` setting basic values within tolerance to zero) has no test: no LCP
was found that fails without it. Rule 3 ("the driving variable leaves first") changes no
solution; its test pins the one effect found, at the step limit.
"""

import numpy as np
import pytest
import scipy.linalg

from contactlcp.lcp import lcp_error, lemke, load_path


def _solves(M, q, res, tol=1e-10):
    assert res.status == "solved", res.message
    assert lcp_error(np.asarray(M, float), np.asarray(q, float), res.z) <= tol


# ----------------------------------------------------------------- (1) twin swap
def test_rule_1_twin_swap_load_path():
    """Rule: the zero-length swap of twins (``_follow_path``, ``block is None`` and the
    entering z has a basic twin at zero).

    Columns 0 and 2 of M are exact negatives (twins). At λ = 0 (all w zero) λ enters
    and w[2] leaves, z[2] enters and w[0] leaves; then z[0] enters and nothing blocks it,
    since its twin z[2] is basic (at zero) and grows with it. The intact engine swaps
    z[0] for z[2] (a pivot of length zero) and goes on: solved in 5 pivots. Without the
    rule: status 'ray' after 2 pivots, at load factor 0.

    The numbers: smallest failure of the exhaustive search over 3 × 3 twin-column LCPs
    with entries in {-1, 0, 1}, then shrunk. The unique solution is z = (0, 1, 0), w = 0."""
    M = np.array([[1.0, 0.0, -1.0],
                  [0.0, 1.0, 0.0],
                  [0.0, 1.0, 0.0]])
    q = np.array([0.0, -1.0, -1.0])
    res = load_path(M, q)
    _solves(M, q, res)
    assert res.z == pytest.approx([0.0, 1.0, 0.0], abs=1e-14)
    assert res.steps == 5


def test_rule_1_twin_swap_lemke():
    """Rule: the zero-length swap of twins, with Lemke (pre-compression).

    Columns 2 and 3 of M are twins. Without the rule: status 'ray' after 3 pivots (z[3]
    enters with its twin z[2] basic at zero); the intact engine swaps the twins and
    solves in 8 pivots. No 3 × 3 LCP fails this way with Lemke (all of entries {-1, 0, 1},
    and 40 000 random ones with entries in {-3, ..., 3}): the smallest found, from a random
    search over 4 × 4 twin-column LCPs with entries in {-1, 0, 1}, shrunk. The unique
    solution is z = (0, 1, 0, 1), w = 0."""
    M = np.array([[0.0, 1.0, 0.0, 0.0],
                  [1.0, 0.0, -1.0, 1.0],
                  [-1.0, 0.0, 0.0, 0.0],
                  [0.0, 0.0, -1.0, 1.0]])
    q = np.array([-1.0, -1.0, 0.0, -1.0])
    res = lemke(M, q)
    _solves(M, q, res)
    assert res.z == pytest.approx([0.0, 1.0, 0.0, 1.0], abs=1e-14)
    assert np.abs(res.w).max() <= 1e-14


# ----------------------------------------------------------------- (2) restart of load_path
def test_rule_2_load_path_restarts_when_it_returns_to_zero_load():
    """Rule: the restart loop of ``load_path`` (status RETURNED: start again from the
    current basis, ``set_start``, and follow again).

    w = M z + λ q. At λ = 0 every w is zero (fully degenerate start); the path lets w[0]
    leave, z[0] enters and λ leaves again at once: the path is back at λ = 0 on another
    basis of the same zero-load state. Without the rule: status 'returned' after 2
    pivots. The intact engine starts again from that basis and solves in 3 pivots.
    (Lemke on the same LCP ends on a ray after 1 pivot: M is not copositive-plus.)

    The numbers: smallest failure of the exhaustive search over 2 × 2 LCPs with entries
    in {-2, ..., 2}, shrunk. The unique solution is z = (0, 1), w = 0."""
    M = np.array([[-1.0, 1.0],
                  [1.0, 0.0]])
    q = np.array([-1.0, 0.0])
    res = load_path(M, q)
    _solves(M, q, res)
    assert res.z == pytest.approx([0.0, 1.0], abs=1e-15)
    assert res.load_factor == 1.0
    assert res.steps == 3


# ----------------------------------------------------------------- (3) p leaves first
def test_rule_3_driving_variable_leaves_first_on_the_last_allowed_pivot():
    """Rule: "the driving variable leaves first" (``_follow_path``, mode lemke:
    ``if drive_row in tied: row = drive_row``).

    Covering c = (1, 2): p starts at 1 with w[0] leaving, z[0] enters, and p and w[1]
    reach zero together at z[0] = 1. The rule lets p leave: solved in 2 pivots. Without
    it the lexicographic rule lets w[1] leave and p stays basic at 0; the next turn of the
    loop would see p = 0 and end solved through rule 4, but the step limit is checked
    first: with ``max_steps=2`` status 'max_steps' after 2 pivots. With the default step
    limit the result is the same without the rule (the same z, the same 2 pivots): this
    is the only effect of the rule found. With covering e the rule never changes the
    choice at all (in 12 000 random LCPs), since the ε e column of the tie-break is then
    p's own column: p's row is always the lexicographic minimum; with a covering of
    integers 1-3 it did in 327 of 25 000, always with the same solution.

    The numbers: the exhaustive search over 2 × 2 LCPs with entries in {-1, 0, 1} and
    coverings in {1, 2}², with max_steps = the intact number of pivots; a P-matrix among
    the smallest. The unique solution is z = (1, 0), w = 0."""
    M = np.array([[1.0, 0.0],
                  [1.0, 1.0]])
    q = np.array([-1.0, -1.0])
    res = lemke(M, q, covering=[1.0, 2.0], max_steps=2)
    _solves(M, q, res)
    assert res.z == pytest.approx([1.0, 0.0], abs=1e-15)
    assert res.steps == 2


# ----------------------------------------------------------------- (4) p basic at round-off
def test_rule_4_precompression_stays_basic_at_zero():
    """Rule: the fix-up when the path stops with p basic at round-off (``_lemke_on``,
    status SOLVED with ``path.row_of[path.drive] >= 0``: a member of the missing pair takes
    p's row and the complementary basis is solved again).

    M = [[1, 2], [2, 4 + δ]] with δ = 2⁻³³ (SPD, condition 2e11). At the third pivot z[0]
    enters and both z[1] and p reach zero at t = 2, but p's entry in the entering column
    is 1.5e-11, below the pivot tolerance (1e-10 of its largest entry): z[1] leaves, and p
    stays basic at exactly 0. Without the rule (the ``if r >= 0`` block deleted):
    IndexError in ``_finish`` (the basis holds p, variable 2n). With "take the current
    state" instead of the fix-up, this one is solved as well.

    The numbers: the smallest that reaches the fix-up in a scan of M = B + 2⁻ᵏ diag(D)
    (B singular 2 × 2 or 3 × 3 integer, D in {0, 1, 2}ⁿ, k = 24..46) with q in
    {-2, ..., 2}ⁿ; k = 32..34 reach it. The unique solution is z = (1, 0), w = 0."""
    M = np.array([[1.0, 2.0],
                  [2.0, 4.0 + 2.0 ** -33]])
    q = np.array([-1.0, -2.0])
    res = lemke(M, q)
    _solves(M, q, res)
    assert res.z == pytest.approx([1.0, 0.0], abs=1e-12)
    assert res.steps == 3


# ----------------------------------------------------------------- (5) covering (1, f, f)
# one pair pulled apart without shear: R = I, R_F = (-1, 0), f = 2; the rows of
# method.md eq. (8), (x_n, f x_n + x_t, f x_n - x_t), not divided by max(1, f)
M_PULL = np.array([[1.0, 0.0, 0.0],
                   [2.0, 1.0, -1.0],
                   [2.0, -1.0, 1.0]])
Q_PULL = np.array([-1.0, -2.0, -2.0])


def test_rule_5_covering_max_1_f_on_the_reserves():
    """Rule: the covering (1, max(1, f), max(1, f)) on the (normal, t⁺, t⁻) rows, as
    contact/formulation.py builds it (reserve rows divided by max(1, f), covering ones).

    One pair, R = I, pulled apart (R_F = (-1, 0)) with f = 2: it opens, z_n = 1 and
    the slip is free (z_t⁺ = z_t⁻). With the covering (1, 2, 2), x_t⁺ + x_t⁻ = 2 f x_n
    holds along the path, so the normal force and the reserves reach zero together and
    the pair opens: solved in 3 pivots. Without the rule (covering ones on these rows):
    x_t⁺ + x_t⁻ = 2 f x_n - 2 p, the reserve w[1] runs out while the pair still presses,
    and the path ends on the free slip: status 'ray' after 4 pivots (asserted below: it
    is the public API). With the covering (1, 2, 2) the normal row and a reserve tie at
    the second pivot, and the pass-over (rule 6) lets the normal force leave.

    The numbers: the smallest failure of a scan of every m = 1 friction LCP from an
    integer SPD R, integer R_F and f in {1.5, 2, 3} (1995 of them fail with ones)."""
    c = np.array([1.0, 2.0, 2.0])
    res = lemke(M_PULL, Q_PULL, covering=c)
    _solves(M_PULL, Q_PULL, res)
    assert res.z[0] == pytest.approx(1.0, abs=1e-15)
    assert res.z[1] - res.z[2] == pytest.approx(0.0, abs=1e-15)
    assert np.abs(res.w).max() <= 1e-15
    assert res.steps == 3
    # the same with the rows divided by max(1, f) and covering ones (the formulation's way)
    s = np.array([1.0, 2.0, 2.0])
    res = lemke(M_PULL / s[:, None], Q_PULL / s)
    _solves(M_PULL, Q_PULL, res)
    assert res.z[0] == pytest.approx(1.0, abs=1e-15)
    # without the rule
    assert lemke(M_PULL, Q_PULL).status == "ray"


# ----------------------------------------------------------------- (6) pass-over
@pytest.mark.parametrize("solver", ["lemke", "load_path"])
def test_rule_6_tied_reserve_with_a_basic_twin_is_passed_over(solver):
    """Rule: the pass-over in ``_Path.choose`` (a tied w_j whose complement z_j has a twin
    that is basic, or entering, is passed over when another tied row can leave).

    One pair, R = I, pulled apart (R_F = (-1, 0)), f = 1. Its normal force and its
    reserves reach zero at the same step (x_t⁺ + x_t⁻ = 2 f x_n): the pair must open
    (x_n leaves). Without the rule the reserve leaves and z_t enters on the free slip:
    lemke: status 'ray' after 4 pivots (the intact engine: solved in 3); load_path:
    status 'returned' after 10 pivots (intact: 2).

    The numbers: the smallest failure of the scan of every m = 1 friction LCP (integer
    SPD R, integer R_F, f in {0.5, 1, 2}, with and without a gap): 7794 of them fail."""
    M = np.array([[1.0, 0.0, 0.0],
                  [1.0, 1.0, -1.0],
                  [1.0, -1.0, 1.0]])
    q = np.array([-1.0, -1.0, -1.0])
    res = lemke(M, q) if solver == "lemke" else load_path(M, q)
    _solves(M, q, res)
    assert res.z[0] == pytest.approx(1.0, abs=1e-15)
    assert res.z[1] - res.z[2] == pytest.approx(0.0, abs=1e-15)
    assert np.abs(res.w).max() <= 1e-15
    assert res.steps == (3 if solver == "lemke" else 2)


# ----------------------------------------------------------------- (7) lexicographic rule
def test_rule_7_lexicographic_tie_break_at_the_first_pivot():
    """Rule: the lexicographic tie-break (``_Path.lexmin``), here at the first pivot.

    q = -e: w[0] and w[1] both become feasible last as p enters. The lexicographic rule
    lets w[1] leave; z[1] enters and p leaves with it: solved in 2 pivots. With the tied
    row of smallest index (or of smallest variable number) instead: w[0] leaves, z[0]
    enters and nothing blocks it (p and w[1] grow with it): status 'ray' after 1 pivot.
    (The Kostreva example in test_degenerate.py: with the first row, the engine cycles to
    the step limit, 150 pivots. A last-row tie-break fails rule 8's LCP below: 'returned'
    after 4 pivots.)

    The numbers: smallest failure of the exhaustive search over 2 × 2 LCPs with entries
    in {-1, 0, 1}. The unique solution is z = (0, 1), w = 0."""
    M = np.array([[-1.0, 1.0],
                  [0.0, 1.0]])
    q = np.array([-1.0, -1.0])
    res = lemke(M, q)
    _solves(M, q, res)
    assert res.z == pytest.approx([0.0, 1.0], abs=1e-15)
    assert res.steps == 2


# ----------------------------------------------------------------- (8) the ε e column
def test_rule_8_uniform_precompression_column_of_the_tie_break():
    """Rule: the leading ``ε e`` column of the lexicographic tie-break (``first`` in
    ``_Path.lexmin``, the infinitesimal uniform pre-compression B₀ ε e), before the
    columns of B₀.

    load_path from the fully degenerate start (q_fixed = 0). λ enters, w[1] leaves;
    z[1] enters and λ leaves at once (back at λ = 0: rule 2 restarts from there). From
    that start the ε e column lets w[0] leave: solved in 3 pivots. Without it (starting
    with the B₀ columns) z[1] leaves again and the path comes back to a start seen
    before: status 'returned' after 4 pivots. The same LCP fails with a last-row
    tie-break ('returned' after 4) and with a first-row or smallest-variable one ('ray'
    after 1).

    The numbers: smallest failure of the exhaustive search over 2 × 2 LCPs with entries
    in {-1, 0, 1}. The unique solution is z = (2, 1), w = 0."""
    M = np.array([[0.0, 1.0],
                  [1.0, -1.0]])
    q = np.array([-1.0, -1.0])
    res = load_path(M, q)
    _solves(M, q, res)
    assert res.z == pytest.approx([2.0, 1.0], abs=1e-15)
    assert res.steps == 3


# ----------------------------------------------------------------- (10) final re-solve
@pytest.mark.parametrize("solver", ["lemke", "load_path"])
def test_rule_10_final_solution_is_solved_again_from_its_basis(solver):
    """Rule: the final solution solved again from its complementary basis
    (``_finish`` → ``_solve_basis``: one eta update and two steps of iterative
    refinement, a fresh LU if that does not reach round-off).

    The Hilbert matrix of order 8 (condition 1.5e10) with q = -M e: the solution is
    z = e, every z basic. The intact engine: lcp_error 1e-15 (lemke, 19 pivots;
    load_path, 16). Without the two refinement steps (the eta-updated B⁻¹ taken as it
    is): 'numerical_failure' with both algorithms (the verification on the data fails).
    With the path's own state instead of the re-solve (lemke): lcp_error 8.4e-10.
    A fresh LU without refinement instead of ``_solve_basis`` is as good (not pinned).

    The numbers: Hilbert matrices of order 3-12 with q = -M x for x = e, (1, 2, ...),
    (0, 1, 0, 1, ...); order 8 is the smallest where both variants fail and the intact
    result is at round-off."""
    n = 8
    M = scipy.linalg.hilbert(n)
    q = -M.sum(axis=1)
    res = lemke(M, q) if solver == "lemke" else load_path(M, q)
    _solves(M, q, res, tol=1e-13)
    assert res.z == pytest.approx(np.ones(n), abs=1e-5)  # condition 1.5e10


# ----------------------------------------------------------------- (11) set_start refusal
def test_rule_11_ill_conditioned_start_basis_is_refused():
    """Rule: ``set_start`` refuses a start basis of condition above 1e12.

    Three nodes on a chain of springs (M = L + δ I, L the chain's Laplacian, δ = 2⁻⁴²:
    its rigid motion is held by δ only), every gap open at zero load: z_start = (1, 2, 1),
    q_fixed = -M z_start. The support basis of z_start is M itself, of condition 1.8e13
    (1-norm). The intact engine refuses it, finds the zero-load state again with Lemke
    on (M, q_fixed) (a vertex of regular basis; 2 pivots) and solves in 1 pivot.
    Without the rule: status 'numerical_failure' after 0 pivots (the solution from the
    ill-conditioned basis fails its check on the data).

    The numbers: from a scan of M = B + 2⁻ᵏ I (B in [[1,-1],[-1,1]], [[1,1],[1,1]],
    diag(0, 1), L; k = 36..46), z_start, w_start in {0, 1, 2}, q_load in {-1, 0, 1}:
    only B = L fails; k = 38, 40, ..., 46 with this z_start and q_load."""
    L = np.array([[1.0, -1.0, 0.0],
                  [-1.0, 2.0, -1.0],
                  [0.0, -1.0, 1.0]])
    M = L + 2.0 ** -42 * np.eye(3)
    z_start = np.array([1.0, 2.0, 1.0])
    q_fixed = -M @ z_start
    q_load = np.array([1.0, 0.0, -1.0])
    res = load_path(M, q_load, q_fixed, z_start=z_start)
    _solves(M, q_load + q_fixed, res, tol=1e-13)
    assert res.z == pytest.approx([0.0, 2.0, 2.0], abs=1e-11)
    assert res.start_steps == 2


# ----------------------------------------------------------------- (12) confirming run
@pytest.mark.parametrize("solver", ["lemke", "load_path"])
def test_rule_12_a_ray_is_confirmed_with_tight_tolerances(solver):
    """Rule: ``confirmed`` (a ray or a numerical failure is run once more with the tight
    tolerances 1e-14, and a verified solution found then is taken).

    M = [[1, -1], [-1, 1 + δ]], δ = 2⁻³⁶ (SPD, condition 2.7e11), q = (-1, 0): the unique
    solution is z = (2³⁶ + 1, 2³⁶), w = 0, exact in floating point. The pivot on δ is
    below the default pivot tolerance: the first run ends on a 'ray' (after 2 pivots,
    both algorithms), which is the result without the rule. The confirming run solves it
    exactly (lemke 3 pivots, load_path 2).

    The numbers: a scan of k = 20..49 for δ = 2⁻ᵏ: k = 34..39 fail for both algorithms
    without the rule (33 for lemke only); k = 36 is the middle."""
    M = np.array([[1.0, -1.0],
                  [-1.0, 1.0 + 2.0 ** -36]])
    q = np.array([-1.0, 0.0])
    res = lemke(M, q) if solver == "lemke" else load_path(M, q)
    _solves(M, q, res, tol=1e-15)
    # relative 1e-9: the exact solution, well inside what the condition number allows
    assert res.z == pytest.approx([2.0 ** 36 + 1.0, 2.0 ** 36], rel=1e-9)
    assert "default tolerances ended with status 'ray'" in res.message


# ----------------------------------------------------------------- (13) start by load_path
def test_rule_13_zero_load_state_by_load_path_when_lemke_fails():
    """Rule: ``_load_path_scaled`` finds the state at zero load by following q_fixed as a
    load from zero when Lemke on (M, q_fixed) fails.

    Lemke on (M, q_fixed) ends on a ray after 1 pivot (M is not copositive-plus);
    load_path(M, q_fixed) solves it in 2, and from that state the full load needs no
    pivot: 3 start pivots in all. Without the rule: status 'numerical_failure' (the
    message: no solution at load factor 0).

    The numbers: smallest failure of the exhaustive search over 2 × 2 LCPs with entries
    of M, q_load, q_fixed in {-1, 0, 1} (every failure there has 0 pivots after the
    start), chosen among those where the start itself needs no restart (rule 2). The
    unique solution is z = (0, 2), w = 0."""
    M = np.array([[-1.0, 1.0],
                  [-1.0, 0.0]])
    q_load = np.array([-1.0, 0.0])
    q_fixed = np.array([-1.0, 0.0])
    assert lemke(M, q_fixed).status == "ray"
    res = load_path(M, q_load, q_fixed)
    _solves(M, q_load + q_fixed, res)
    assert res.z == pytest.approx([0.0, 2.0], abs=1e-15)
    assert res.start_steps == 3
