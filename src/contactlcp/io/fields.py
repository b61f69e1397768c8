"""Typed reading of parsed TOML tables, with messages that name the file, the table path
and the field, and say what is expected.

A :class:`Table` wraps one parsed table (a ``dict``) and knows where it is in the file
(``bodies[1].mesh.rectangle``). Every getter checks the type and raises
:class:`~contactlcp.errors.ModelError` as ``file: path.field: what is wrong; expected …``.
Unknown keys are errors too, with a "did you mean" suggestion, because a misspelt optional
field would otherwise be silently replaced by its default.
"""

from __future__ import annotations

import difflib
import math
import re
import sys
from collections.abc import Iterable, Iterator, Sequence
from contextlib import contextmanager

from contactlcp.errors import ModelError

__all__ = ["Table", "FileError", "passing", "describe", "suggest", "is_number", "REQUIRED",
           "shorten", "quote", "quote_path", "listing", "is_finite", "integer_text",
           "MAX_ENTRIES", "MAX_TABLES", "MAX_LINKING_TABLES", "MAX_COORDINATE", "ECHO_LIMIT"]

#: the most characters of a user's value echoed in a message (longer ones end in "…")
ECHO_LIMIT = 80
#: the most entries of one array (node indices, edges, values, grid lines, names)
MAX_ENTRIES = 1_000_000
#: the most tables of one array of tables ([[bodies]], [[supports]], [[loads]])
MAX_TABLES = 10_000
#: the most [[joints]] and the most [[interfaces]] (each is tried on the whole model as
#: it is read)
MAX_LINKING_TABLES = 1_000
#: the largest magnitude of a mesh coordinate or a gap [L]: squares and products of
#: lengths must stay finite in the geometry checks and in the contact problem
MAX_COORDINATE = 1e100

_BARE_KEY = re.compile(r"^[A-Za-z0-9_-]+$")   # a TOML key that needs no quotes
#: a quoted run this long in a message passed on from the fem layer is shortened
_PASSED_LIMIT = 200
_LONG_QUOTED = re.compile(r"'[^'\n]{%d,}'" % (_PASSED_LIMIT + 1))


def shorten(text: str, limit: int = ECHO_LIMIT) -> str:
    """``text``, cut to ``limit`` characters ending in "…" when it is longer."""
    return text if len(text) <= limit else text[:limit - 1] + "…"


def quote(value, limit: int = ECHO_LIMIT) -> str:
    """``repr(value)`` for a message, at most about ``limit`` characters: a long string
    is cut inside its quotes and its length is given (``'ccc…' (100000 characters)``)."""
    if isinstance(value, str) and len(value) > limit:
        r = repr(value[:limit])
        return f"{r[:-1]}…{r[-1]} ({len(value):,} characters)"
    return shorten(repr(value), limit)


def quote_path(path, limit: int = 160) -> str:
    """A path for a message, quoted; a long one keeps its end (``'…/meshes/wall.msh'``)."""
    text = str(path)
    if len(text) > limit:
        text = "…" + text[-(limit - 1):]
    return repr(text)


def listing(names: Iterable[str], most: int = 20) -> str:
    """``a, b, c`` for a message: each name shortened, at most ``most`` of them."""
    names = [shorten(str(n), 40) for n in names]
    if len(names) <= most:
        return ", ".join(names)
    return ", ".join(names[:most]) + f", … ({len(names)} in all)"


class FileError(ModelError):
    """Bad input in a model file: a :class:`ModelError` that knows the ``file`` and the
    table ``path`` (``bodies[1].mesh``) it is about. A quoted value of more than 200
    characters in the message (e.g. a long name repeated by the fem layer) is shortened
    to :data:`ECHO_LIMIT`, and the message to 1600 characters."""

    def __init__(self, file: str, path: str, message: str):
        message = _LONG_QUOTED.sub(lambda m: m[0][:ECHO_LIMIT] + "…'", message)
        message = shorten(message, 20 * ECHO_LIMIT)
        super().__init__(f"{file}: {shorten(path, 4 * ECHO_LIMIT)}: {message}")
        self.file, self.path = file, path


class _Required:
    def __repr__(self):
        return "REQUIRED"


#: marker for a field without a default
REQUIRED = _Required()


def describe(value) -> str:
    """A value as the user wrote it, with its TOML type (for 'got …' in messages)."""
    if isinstance(value, bool):
        return f"the boolean {str(value).lower()}"
    if isinstance(value, str):
        return f"the string {quote(value)}"
    if isinstance(value, int):
        return f"the integer {integer_text(value)}"
    if isinstance(value, float):
        return f"the number {value!r}"
    if isinstance(value, list):
        text = shorten(_array_text(value), 60)
        return f"the array {text}" + (f" ({len(value):,} entries)" if len(value) > 10 else "")
    if isinstance(value, dict):
        keys = listing(value, 10) or "no keys"
        return f"a table (with {keys})"
    return f"{type(value).__name__} {quote(value, 60)}"


def integer_text(value: int) -> str:
    """An integer for a message: in full up to 30 digits, else its first digits and its
    length (``100000… (401 digits)``: a float could not even hold it)."""
    if abs(value) < 10 ** 30:
        return str(value)
    return f"{'-' if value < 0 else ''}{str(abs(value))[:6]}… ({len(str(abs(value)))} digits)"


def _array_text(value: list) -> str:
    """The start of an array as TOML-ish text, without formatting all of a huge one."""
    head = value[:20]
    text = repr(head)
    return text if len(head) == len(value) else text[:-1] + ", ...]"


def suggest(word: str, known: Iterable[str]) -> str:
    """``" (did you mean 'x'?)"`` for the closest known word, or ``""``."""
    if not isinstance(word, str) or len(word) > 200:
        return ""
    known = [k for k in known if len(k) <= 200]
    same = [k for k in known if k.casefold() == word.casefold()]   # 'T3' for 't3'
    close = same or difflib.get_close_matches(word, known, n=1, cutoff=0.6)
    return f" (did you mean {quote(close[0])}?)" if close else ""


def is_number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def is_finite(value) -> bool:
    """A number (not a boolean) that is finite as a float (an integer too large for a
    float, such as 10**400, is not)."""
    if not is_number(value):
        return False
    if isinstance(value, int):
        return abs(value) <= sys.float_info.max
    return math.isfinite(value)


def _first_not_finite(value) -> str:
    """``" (entry 3 is nan)"`` for the first number of an array that is not finite."""
    if isinstance(value, list):
        for i, v in enumerate(value):
            if is_number(v) and not is_finite(v):
                what = repr(v) if isinstance(v, float) else "too large"
                return f" (entry {i} is {what}; give finite numbers)"
    elif is_number(value) and not is_finite(value):
        return "; give a finite number"
    return ""


class Table:
    """One parsed TOML table and its place in the file."""

    def __init__(self, data: dict, path: str, file: str):
        self.data = data
        self.path = path
        self.file = file

    # -- paths and errors -------------------------------------------------------------
    def at(self, key: str | int | None = None) -> str:
        """The path of a field (``bodies[1].mesh``) or, with ``None``, of the table."""
        if key is None:
            return self.path or "(top level)"
        if isinstance(key, int):
            return f"{self.path}[{key}]"
        key = shorten(key, 40) if _BARE_KEY.match(key) else quote(key, 40).replace("'", '"')
        return f"{self.path}.{key}" if self.path else key

    def error(self, key: str | int | None, message: str) -> FileError:
        return FileError(self.file, self.at(key), message)

    def child(self, key: str, data: dict) -> "Table":
        return Table(data, self.at(key), self.file)

    # -- keys -------------------------------------------------------------------------
    def allow(self, keys: Sequence[str], what: str) -> None:
        """Reject keys not in ``keys`` (``what`` names the table kind, e.g. 'a body')."""
        for key in self.data:
            if key not in keys:
                raise self.error(key, f"unknown key {quote(key)} in {what}"
                                      f"{suggest(key, keys)}; known keys: {', '.join(keys)}")

    def has(self, key: str) -> bool:
        return key in self.data

    def raw(self, key: str, default=REQUIRED, expected: str = "", most: int = MAX_ENTRIES):
        """The value as parsed; an array of more than ``most`` entries is an error."""
        if key not in self.data:
            if default is REQUIRED:
                raise self.error(key, f"missing required field; expected {expected}")
            return default
        value = self.data[key]
        if isinstance(value, list) and len(value) > most:
            raise self.error(key, f"the array has {len(value):,} entries; at most {most:,} "
                                  "are allowed here")
        return value

    def _wrong(self, key: str, value, expected: str) -> FileError:
        return self.error(key, f"expected {expected}, got {describe(value)}")

    # -- typed getters ----------------------------------------------------------------
    def string(self, key: str, default=REQUIRED, expected: str = "a string",
               choices: Sequence[str] | None = None):
        value = self.raw(key, default, expected)
        if value is default and default is not REQUIRED:
            return value
        if not isinstance(value, str):
            raise self._wrong(key, value, expected)
        if choices is not None and value not in choices:
            raise self.error(key, f"unknown {key} {quote(value)}{suggest(value, choices)}; "
                                  f"expected one of {', '.join(choices)}")
        return value

    def number(self, key: str, default=REQUIRED, expected: str = "a number"):
        value = self.raw(key, default, expected)
        if value is default and default is not REQUIRED:
            return value
        if not is_finite(value):
            raise self._wrong(key, value, expected)
        return float(value)

    def integer(self, key: str, default=REQUIRED, expected: str = "an integer",
                minimum: int | None = None, maximum: int | None = None):
        value = self.raw(key, default, expected)
        if value is default and default is not REQUIRED:
            return value
        if not isinstance(value, int) or isinstance(value, bool) \
                or (minimum is not None and value < minimum):
            raise self._wrong(key, value, expected)
        if maximum is not None and value > maximum:
            raise self.error(key, f"{describe(value)} is too large: at most {maximum:,}")
        return value

    def numbers(self, key: str, length: int | None = None, default=REQUIRED,
                expected: str = "an array of numbers", allow_inf: bool = False):
        """An array of numbers (of ``length`` entries when given), as floats."""
        value = self.raw(key, default, expected)
        if value is default and default is not REQUIRED:
            return value
        ok = (isinstance(value, list) and all(is_number(v) for v in value)
              and (length is None or len(value) == length)
              and all(is_finite(v) or (allow_inf and isinstance(v, float) and math.isinf(v))
                      for v in value))
        if not ok:
            raise self.error(key, f"expected {expected}, got {describe(value)}"
                             + ("" if allow_inf else _first_not_finite(value)))
        return [float(v) for v in value]

    def coordinates(self, key: str, values) -> None:
        """Coordinates of ``key`` (already read) must be at most MAX_COORDINATE in
        magnitude, so that squared distances stay finite."""
        for v in values:
            if abs(v) > MAX_COORDINATE:
                raise self.error(key, f"the coordinate {v:g} is too large: a coordinate has a "
                                      f"magnitude of at most {MAX_COORDINATE:g}")

    def integers(self, key: str, length: int | None = None, default=REQUIRED,
                 expected: str = "an array of integers", minimum: int | None = None):
        value = self.raw(key, default, expected)
        if value is default and default is not REQUIRED:
            return value
        ok = (isinstance(value, list) and (length is None or len(value) == length)
              and all(isinstance(v, int) and not isinstance(v, bool)
                      and (minimum is None or v >= minimum) for v in value))
        if not ok:
            raise self._wrong(key, value, expected)
        return list(value)

    def points(self, key: str, length: int | None = None, default=REQUIRED,
               expected: str = "an array of points [x, y]"):
        """An array of points ``[[x, y], …]`` as a list of ``(x, y)`` float pairs."""
        value = self.raw(key, default, expected)
        if value is default and default is not REQUIRED:
            return value
        ok = (isinstance(value, list) and (length is None or len(value) == length)
              and all(isinstance(p, list) and len(p) == 2
                      and all(is_finite(c) for c in p) for p in value))
        if not ok:
            raise self._wrong(key, value, expected)
        return [(float(p[0]), float(p[1])) for p in value]

    def number_or_numbers(self, key: str, default=REQUIRED,
                          expected: str = "a number or an array of numbers"):
        """A number (as a float) or an array of numbers (as a list of floats)."""
        value = self.raw(key, default, expected)
        if value is default:
            return value
        if is_finite(value):
            return float(value)
        if isinstance(value, list) and all(is_finite(v) for v in value):
            return [float(v) for v in value]
        raise self.error(key, f"expected {expected}, got {describe(value)}"
                         + _first_not_finite(value))

    def table(self, key: str, default=REQUIRED, expected: str = "a table") -> "Table | None":
        value = self.raw(key, default, expected)
        if value is default and default is not REQUIRED:
            return value
        if not isinstance(value, dict):
            raise self._wrong(key, value, expected)
        return self.child(key, value)

    def tables(self, key: str, expected: str, most: int = MAX_TABLES) -> list["Table"]:
        """An array of tables (``[[key]]``) of at most ``most``; absent means none."""
        value = self.raw(key, [], expected, most=most)
        if not isinstance(value, list) or not all(isinstance(v, dict) for v in value):
            raise self._wrong(key, value, expected)
        return [Table(v, f"{self.at(key)}[{i}]", self.file) for i, v in enumerate(value)]

    def one_of(self, keys: Sequence[str], what: str) -> str:
        """The one key of ``keys`` this table has (e.g. the mesh generator)."""
        given = [k for k in keys if k in self.data]
        if len(given) != 1:
            got = f"got {', '.join(given)}" if given else "got none"
            raise self.error(None, f"{what}: give exactly one of {', '.join(keys)} ({got})")
        return given[0]


@contextmanager
def passing(t: Table, key: str | None = None) -> Iterator[None]:
    """Let an error of the fem or contact layer through, prefixed with where it is."""
    try:
        yield
    except FileError:
        raise
    except ModelError as e:
        raise t.error(key, str(e)) from None
