"""Bad expressions (found by fuzzing) give ExpressionError, and in a model file a
ModelError naming the field; never a Python error, never a silent wrong value."""

import numpy as np
import pytest

from contactlcp.errors import ModelError
from contactlcp.io import loads
from contactlcp.io import expressions
from contactlcp.io.expressions import ExpressionError, compile_expression
from tests.io.test_errors import edit

X = np.array([1.0, 0.0, 2.0, 3.0])
Y = np.array([5.0, 6.0, 7.0, 8.0])


def gap_file(expression: str) -> str:
    """The base model of test_errors with a gap on its interface (side A: the 5 bottom
    nodes of 'upper', x = 0, 0.5, …, 2 at y = 0)."""
    return edit("friction = 0.5", f"friction = 0.5\ngap = {expression}")


def file_message(expression: str) -> str:
    with pytest.raises(ModelError) as err:
        loads(gap_file(expression), "model.toml")
    return str(err.value)


@pytest.mark.parametrize("text", [
    "maximum(0*x, 0*y, x)",     # numpy's positional out: it wrote into x
    "sqrt(x, y)",               # ... into y
    "minimum(x)", "abs(x, y)", "sqrt()", "where(x < 1, 1e-3)", "where(x, y, x, y)",
    "clip(x, 0)", "clip(x, 0, 1, x)",
])
def test_functions_take_exactly_their_number_of_arguments(text):
    with pytest.raises(ExpressionError, match=r"takes exactly \d argument"):
        compile_expression(text)


def test_arities():
    assert expressions.ARITY == {"sqrt": 1, "abs": 1, "exp": 1, "log": 1, "sin": 1, "cos": 1,
                                 "tan": 1, "minimum": 2, "maximum": 2, "where": 3, "clip": 3}


def test_the_out_argument_in_a_file_is_an_error_and_leaves_the_coordinates_alone():
    m = file_message('"maximum(0*x, 0*y, x)"')
    assert m.startswith("model.toml: interfaces[0].gap: maximum takes exactly 2 arguments, "
                        "maximum(a, b); got 3")


def test_the_callers_arrays_are_never_written():
    x, y = X.copy(), Y.copy()
    x.flags.writeable = False
    y.flags.writeable = False       # any write would raise
    for text in ("x", "maximum(x, y)", "where(x > 1, x, y)", "clip(y, 0, 6)", "-x", "+y"):
        value = compile_expression(text)(x, y)
        value[0] = -99.0            # the result is the caller's to change ...
        assert x[0] == 1.0 and y[0] == 5.0   # ... and it is not x or y


@pytest.mark.parametrize("text, value, at", [
    ("1/0", "inf", "(1, 5)"),                   # Python: ZeroDivisionError
    ("10**10**10", "inf", "(1, 5)"),            # Python: OverflowError
    ("e**1000", "inf", "(1, 5)"),
    ("2**2000", "inf", "(1, 5)"),
    ("x**-1", "inf", "(0, 6)"),                 # only at the second point
    ("log(x - 1)", "-inf", "(1, 5)"),
    ("sqrt(1 - x)", "nan", "(2, 7)"),
    ("(-8) ** (1/3) + 0*x", "nan", "(1, 5)"),   # Python: a complex number
    ("x % 0", "nan", "(1, 5)"),
])
def test_a_value_that_is_not_finite_names_the_first_point(text, value, at):
    f = compile_expression(text)
    with pytest.raises(ExpressionError) as err:
        f(X, Y)
    assert str(err.value).startswith(f"the expression gives {value} at (x, y) = {at}")


@pytest.mark.parametrize("expression, value", [
    ('"1/0"', "inf"), ('"10**10**10"', "inf"), ('"e**1000"', "inf"),
    ('"log(x)"', "-inf"),           # x = 0 at the first node of side A
])
def test_a_value_that_is_not_finite_in_a_file_names_the_field_and_the_node(expression,
                                                                           value):
    m = file_message(expression)
    assert m.startswith(f"model.toml: interfaces[0].gap: the expression gives {value} at "
                        "(x, y) = (0, 0)")


def test_a_negative_gap_expression_names_the_field_and_the_node():
    m = file_message('"x - 1"')        # -1 at x = 0, -0.5 at x = 0.5
    assert m.startswith("model.toml: interfaces[0].gap: the expression gives -1 at (x, y) = "
                        "(0, 0); a gap is >= 0")


def test_numbers_are_evaluated_in_floating_point_not_folded_by_python():
    f = compile_expression("1/0 * 0 + x")       # inf * 0 = nan: an error, not 1 + x
    with pytest.raises(ExpressionError, match="gives nan"):
        f(X, Y)
    assert compile_expression("2**0.5 * x")(X, Y) == pytest.approx(np.sqrt(2) * X)


@pytest.mark.parametrize("text", ["1e400", "1" + "0" * 400, "x + 1e309"])
def test_a_number_too_large_for_a_float_is_an_error(text):
    with pytest.raises(ExpressionError, match="is too large"):
        compile_expression(text)


def test_a_boolean_combination_is_a_number():
    value = compile_expression("-((x > 1) & (y > 6)) + ((x < 1) | (y > 7))")(X, Y)
    assert value == pytest.approx([0.0, 1.0, -1.0, 0.0])


def test_deep_nesting_is_an_error_with_the_limit():
    assert expressions.MAX_DEPTH == 100
    for text in ("-" * 1000 + "x", "abs(" * 101 + "x" + ")" * 101,
                 "1 + (" * 150 + "x" + ")" * 150):
        with pytest.raises(ExpressionError, match="nested more than 100 levels"):
            compile_expression(text)
    # 99 calls around a sign: 100 levels, the most allowed
    assert compile_expression("abs(" * 99 + "-x" + ")" * 99)(X, Y) == pytest.approx(X)


def test_a_long_chain_of_operators_is_one_level():
    """A sum of 1500 terms was a RecursionError (the checker recursed)."""
    f = compile_expression(" + ".join(["x"] * 1500))
    assert f(X, Y) == pytest.approx(1500 * X)


def test_a_chain_too_long_for_the_parser_is_an_error():
    with pytest.raises(ExpressionError, match="too long or too deeply nested for the parser"):
        compile_expression("+".join(["x"] * 4000))


def test_the_length_is_bounded():
    assert expressions.MAX_LENGTH == 10_000
    with pytest.raises(ExpressionError, match="has 10001 characters; at most 10000"):
        compile_expression("x" + " " * 10_000)
    m = file_message('"x' + " " * 10_000 + '"')
    assert m.startswith("model.toml: interfaces[0].gap: the expression has 10001 characters")


def test_a_long_bad_expression_is_not_echoed_in_full():
    m = file_message('"' + "x + " * 300 + ')"')
    assert m.startswith("model.toml: interfaces[0].gap: not an expression: unmatched ')' in "
                        "'x + x + ")
    assert "…' (1,201 characters)" in m and len(m) < 400


def test_an_empty_expression_says_so():
    m = file_message('"  "')
    assert m.startswith("model.toml: interfaces[0].gap: empty; give an expression of x and y")


@pytest.mark.parametrize("gap, words", [
    ("inf", "got the number inf; give a finite number"),    # an IndexError in pairs.py
    ("nan", "got the number nan; give a finite number"),
    ("-1.0", "-1; a gap is >= 0"),
    ("1e300", "1e+300; a gap is >= 0 and at most 1e+100"),    # nan in the LCP at solve
    ("[0.0, 0.0, inf, 0.0, 0.0]", "(entry 2 is inf; give finite numbers)"),
    ("[0.0, 0.0, -1.0, 0.0, 0.0]", "entry 2 is -1; a gap is >= 0"),
])
def test_bad_gap_numbers_name_the_field(gap, words):
    m = file_message(gap)
    assert m.startswith("model.toml: interfaces[0].gap: ")
    assert words in m


def test_a_good_gap_expression_still_sets_the_gaps():
    mf = loads(gap_file('"where(x < 1, 1e-3, 0) + maximum(x - 1.5, 0) * 1e-2"'), "m.toml")
    res = mf.solve()
    assert res.success, res.message
    x = res.pairs.coords[:, 0]
    assert res.pairs.g0 == pytest.approx(np.where(x < 1, 1e-3, 0) + np.maximum(x - 1.5, 0)
                                         * 1e-2, abs=1e-15)


def test_an_expression_error_is_bad_input():
    """An ExpressionError that escapes a caller (a script's Interface(gap=f)) is still a
    ModelError: the command line reports it as bad input, not as an internal error."""
    assert issubclass(ExpressionError, ModelError)
    assert issubclass(ExpressionError, ValueError)
