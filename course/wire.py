"""Answers as data: how an answer leaves the student's kernel and how the trusted side rebuilds it.

The student's kernel runs `encode` (course/emit.py) on each answer a hidden test grades; the trusted scorer runs
`decode` on what arrives. Everything on the wire is JSON of tagged values `{"t": tag, "v": value}`:

    none, bool, int, float, complex [re, im], str, list, tuple, set, dict [[k, v], ...],
    nd {shape, dtype, data}            a numpy array (dtype b, i, f, c or O; O holds wire values),
    sym tree                           a sympy expression by its structure (see below),
    symmat [rows, cols, [tree, ...]]   a sympy matrix,
    fn {handle, params}                a function: the trusted side calls it through the kernel,
    opaque type-name                   anything else: only its type's name travels.

A sympy tree is [head, arg, ...]: ["S", name] a symbol, ["I", "12"] an integer, ["Q", "1", "2"] a rational,
["F", "0.5"] a float, ["C", "pi"] a constant, ["U", name, arg...] an undefined function applied (theta1(t)),
and [ClassName, arg...] for the node types in `_NODES`.

`decode` never evaluates student data: no sympify, parse_expr or eval. It rebuilds sympy nodes unevaluated
from a whitelist of node types, with caps on size, depth and number magnitudes; anything else becomes an
`Unreadable` with a message for the student, never an exception. The kernel side (`encode`) is untrusted by
construction: whatever it sends is only ever the student's own claim about their answer.
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass

MAX_NODES = 50_000  # sympy nodes (or list items) in one answer
MAX_DEPTH = 60  # nesting of sympy nodes or containers
MAX_STR = 20_000  # characters of one string
MAX_ARRAY = 1_000_000  # entries of one array
MAX_INT_DIGITS = 30  # digits of one integer (numerator, denominator)
MAX_EXPONENT = 1_000  # |n| of an integer or rational exponent in a sympy power
MAX_BYTES = 8_000_000  # one JSON message
MIME = "application/vnd.robodyn.answers+json"
_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]{0,79}$")
_SYMBOL = re.compile(r"^[A-Za-z_\\{}^'.0-9]{1,80}$")


@dataclass(frozen=True)
class Unreadable:
    """An answer the trusted side cannot use: missing, malformed, too large. `reason` is shown to the student."""

    reason: str

    def __repr__(self) -> str:
        return f"Unreadable({self.reason!r})"


@dataclass(frozen=True)
class Opaque:
    """An answer of a type that does not travel (a figure, a robot model): only its type's name is known."""

    type_name: str

    def __repr__(self) -> str:
        return f"<a {self.type_name}>"


class WireError(Exception):
    """Raised inside `decode` for malformed data; turned into an Unreadable at the boundary."""


# ------------------------------------------------------------------------------------------------------------
# Encoding (runs in the student's kernel, and on the trusted side for inputs of function calls)


def encode(value, handles: dict | None = None, _depth: int = 0):
    """A JSON-able tagged value for `value`. Callables get a handle in `handles` (kernel side only)."""
    if _depth > MAX_DEPTH:
        raise WireError("nested too deeply")
    d = _depth + 1
    if value is None:
        return {"t": "none"}
    if isinstance(value, bool):
        return {"t": "bool", "v": value}
    if isinstance(value, int):
        return {"t": "int", "v": str(value) if abs(value) < 10**MAX_INT_DIGITS else "overflow"}
    if isinstance(value, float):
        return {"t": "float", "v": _float_text(value)}
    if isinstance(value, complex):
        return {"t": "complex", "v": [_float_text(value.real), _float_text(value.imag)]}
    if isinstance(value, str):
        return {"t": "str", "v": str(value)[: MAX_STR + 1]}
    np = _module("numpy")
    sp = _module("sympy")
    if np is not None:
        if isinstance(value, np.bool_):
            return {"t": "bool", "v": bool(value)}
        if isinstance(value, np.integer):
            return encode(int(value), handles, d)
        if isinstance(value, np.floating):
            return encode(float(value), handles, d)
        if isinstance(value, np.complexfloating):
            return encode(complex(value), handles, d)
        if isinstance(value, np.ndarray):
            return _encode_array(value, handles, d)
    if sp is not None:
        if isinstance(value, sp.MatrixBase):
            if value.rows * value.cols > MAX_ARRAY:
                raise WireError("matrix too large")
            return {"t": "symmat", "v": [value.rows, value.cols, [_tree(e, sp, d) for e in value]]}
        if isinstance(value, sp.Basic):
            return {"t": "sym", "v": _tree(value, sp, d)}
    if isinstance(value, (list, tuple, set, frozenset)):
        items = list(value)
        if len(items) > MAX_ARRAY:
            raise WireError("too many items")
        tag = "tuple" if isinstance(value, tuple) else "list" if isinstance(value, list) else "set"
        return {"t": tag, "v": [encode(x, handles, d) for x in items]}
    if isinstance(value, dict):
        if len(value) > MAX_ARRAY:
            raise WireError("too many items")
        return {"t": "dict", "v": [[encode(k, handles, d), encode(v, handles, d)] for k, v in value.items()]}
    if callable(value) and handles is not None:
        handle = f"h{len(handles) + 1}"
        handles[handle] = value
        return {"t": "fn", "v": {"handle": handle, "params": _params(value)}}
    return {"t": "opaque", "v": type(value).__name__[:80]}


def _module(name):
    import sys

    return sys.modules.get(name)


def _float_text(x: float):
    return x if math.isfinite(x) else repr(x)  # 'nan', 'inf', '-inf' as strings


def _encode_array(a, handles, depth):
    if a.size > MAX_ARRAY or a.ndim > 8:
        raise WireError("array too large")
    kind = a.dtype.kind
    if kind == "b":
        data = [bool(x) for x in a.ravel()]
    elif kind in "iu":
        data = [int(x) for x in a.ravel()]
    elif kind == "f":
        data = [_float_text(float(x)) for x in a.ravel()]
    elif kind == "c":
        data = [[_float_text(float(x.real)), _float_text(float(x.imag))] for x in a.ravel()]
    else:
        kind = "O"
        data = [encode(x, handles, depth) for x in a.ravel()]
    return {"t": "nd", "v": {"shape": list(a.shape), "dtype": {"u": "i"}.get(kind, kind), "data": data}}


def _params(f):
    import inspect

    try:
        sig = inspect.signature(f)
    except (TypeError, ValueError):
        return None
    out = []
    for p in list(sig.parameters.values())[:50]:
        out.append([p.name[:80], int(p.kind), p.default is not inspect.Parameter.empty])
    return out


def _tree(e, sp, depth):
    """[head, args...] for a sympy object, iteratively bounded in depth by the recursion itself."""
    if depth > MAX_DEPTH:
        raise WireError("expression nested too deeply")
    d = depth + 1
    if isinstance(e, sp.Symbol):
        return ["S", e.name[:80]]
    if isinstance(e, sp.Integer):
        return ["I", str(int(e)) if abs(int(e)) < 10**MAX_INT_DIGITS else "overflow"]
    if isinstance(e, sp.Rational):
        return ["Q", str(e.p), str(e.q)]
    if isinstance(e, sp.Float):
        return ["F", str(e)]
    if isinstance(e, sp.NumberSymbol) or e in (sp.I, sp.oo, -sp.oo, sp.zoo, sp.nan):
        return ["C", str(e)]
    from sympy.core.function import AppliedUndef

    if isinstance(e, AppliedUndef):
        return ["U", str(e.func)[:80], *[_tree(a, sp, d) for a in e.args]]
    if isinstance(e, sp.MatrixBase):
        return ["Matrix", e.rows, e.cols, *[_tree(a, sp, d) for a in e]]
    head = type(e).__name__
    args = getattr(e, "args", ())
    return [head[:80], *[_tree(a, sp, d) for a in args]]


def dumps(value) -> str:
    return json.dumps(value, allow_nan=True, separators=(",", ":"))


# ------------------------------------------------------------------------------------------------------------
# Decoding (trusted side)


class _Budget:
    def __init__(self):
        self.nodes = 0

    def take(self, k: int = 1):
        self.nodes += k
        if self.nodes > MAX_NODES:
            raise WireError(f"it is too large to grade (more than {MAX_NODES:,} parts)")


def decode(data, *, name: str = "the answer", remote=None):
    """The answer rebuilt from wire data; an `Unreadable` (never an exception) when that is not possible.

    `remote(handle, params)` makes the object standing for a function answer (course.scorer.RemoteFunction);
    without it a function answer is an Opaque "function".
    """
    try:
        return _value(data, _Budget(), 0, remote)
    except WireError as e:
        return Unreadable(f"{name} could not be read: {e}.")
    except RecursionError:
        return Unreadable(f"{name} could not be read: it is nested too deeply.")
    except Exception as e:  # anything malformed the checks above did not foresee
        return Unreadable(f"{name} could not be read ({type(e).__name__}).")


def loads(text: str):
    if not isinstance(text, str) or len(text) > MAX_BYTES:
        raise WireError("the message is too large")
    return json.loads(text)


def _need(cond, what="malformed data"):
    if not cond:
        raise WireError(what)


def _num(x) -> float:
    if isinstance(x, bool):
        raise WireError("malformed number")
    if isinstance(x, (int, float)):
        return float(x)
    if x in ("nan", "inf", "-inf"):
        return float(x)
    raise WireError("malformed number")


def _int(text) -> int:
    _need(
        isinstance(text, str) and re.fullmatch(r"-?\d{1,%d}" % MAX_INT_DIGITS, text) is not None,
        f"an integer has more than {MAX_INT_DIGITS} digits",
    )
    return int(text)


def _value(data, budget: _Budget, depth: int, remote):
    _need(depth <= MAX_DEPTH, "it is nested too deeply")
    _need(isinstance(data, dict) and isinstance(data.get("t"), str))
    budget.take()
    t, v = data["t"], data.get("v")
    d = depth + 1
    if t == "none":
        return None
    if t == "bool":
        _need(isinstance(v, bool))
        return v
    if t == "int":
        return _int(v)
    if t == "float":
        return _num(v)
    if t == "complex":
        _need(isinstance(v, list) and len(v) == 2)
        return complex(_num(v[0]), _num(v[1]))
    if t == "str":
        _need(isinstance(v, str))
        _need(len(v) <= MAX_STR, f"a text is longer than {MAX_STR:,} characters")
        return v
    if t in ("list", "tuple", "set"):
        _need(isinstance(v, list))
        budget.take(len(v))
        items = [_value(x, budget, d, remote) for x in v]
        if t == "list":
            return items
        if t == "tuple":
            return tuple(items)
        _need(all(_hashable(x) for x in items), "a set holds something that cannot be in a set")
        return set(items)
    if t == "dict":
        _need(isinstance(v, list))
        budget.take(len(v))
        out = {}
        for pair in v:
            _need(isinstance(pair, list) and len(pair) == 2)
            key = _value(pair[0], budget, d, remote)
            _need(_hashable(key), "a dictionary key cannot be used as a key")
            out[key] = _value(pair[1], budget, d, remote)
        return out
    if t == "nd":
        return _array(v, budget, d, remote)
    if t == "sym":
        import sympy as sp

        return _sym(v, sp, budget, d)
    if t == "symmat":
        import sympy as sp

        _need(isinstance(v, list) and len(v) == 3)
        rows, cols, entries = v
        _need(isinstance(rows, int) and isinstance(cols, int) and rows >= 0 and cols >= 0)
        _need(
            isinstance(entries, list) and len(entries) == rows * cols,
            "a matrix has the wrong number of entries",
        )
        budget.take(len(entries))
        return sp.Matrix(rows, cols, [_sym(e, sp, budget, d) for e in entries])
    if t == "fn":
        _need(isinstance(v, dict) and isinstance(v.get("handle"), str) and _NAME.match(v["handle"]))
        params = _params_of(v.get("params"))
        if remote is None:
            return Opaque("function")
        return remote(v["handle"], params)
    if t == "opaque":
        _need(isinstance(v, str))
        return Opaque(v[:80] if _NAME.match(v[:80]) else "object")
    raise WireError(f"unknown kind of value {t[:20]!r}")


def _hashable(x) -> bool:
    try:
        hash(x)
        return True
    except TypeError:
        return False


def _params_of(params):
    if params is None:
        return None
    _need(isinstance(params, list) and len(params) <= 50)
    out = []
    for p in params:
        _need(isinstance(p, list) and len(p) == 3)
        nm, kind, has_default = p
        _need(isinstance(nm, str) and _NAME.match(nm) and isinstance(kind, int) and 0 <= kind <= 4)
        out.append((nm, kind, bool(has_default)))
    return out


def _array(v, budget, depth, remote):
    import numpy as np

    _need(isinstance(v, dict))
    shape, dtype, data = v.get("shape"), v.get("dtype"), v.get("data")
    _need(isinstance(shape, list) and len(shape) <= 8 and all(isinstance(s, int) and s >= 0 for s in shape))
    size = math.prod(shape)
    _need(size <= MAX_ARRAY, "an array is too large")
    _need(isinstance(data, list) and len(data) == size, "an array has the wrong number of entries")
    budget.take(max(1, size // 100))
    if dtype == "b":
        _need(all(isinstance(x, bool) for x in data))
        out = np.array(data, dtype=bool)
    elif dtype == "i":
        _need(all(isinstance(x, int) and not isinstance(x, bool) and abs(x) < 2**63 for x in data))
        out = np.array(data, dtype=np.int64)
    elif dtype == "f":
        out = np.array([_num(x) for x in data], dtype=float)
    elif dtype == "c":
        _need(all(isinstance(x, list) and len(x) == 2 for x in data))
        out = np.array([complex(_num(a), _num(b)) for a, b in data], dtype=complex)
    elif dtype == "O":
        budget.take(size)
        out = np.empty(size, dtype=object)
        for k, x in enumerate(data):
            out[k] = _value(x, budget, depth + 1, remote)
    else:
        raise WireError("an array has an unknown type")
    return out.reshape(shape)


def _node_table(sp):
    """Head name -> sympy class (or function), each rebuilt with evaluate=False."""
    names = (
        "Add Mul Pow sin cos tan cot sec csc asin acos atan atan2 acot sinh cosh tanh asinh acosh atanh exp log "
        "Abs sign re im conjugate floor ceiling Min Max Heaviside sqrt Piecewise ExprCondPair "
        "Equality Unequality StrictLessThan LessThan StrictGreaterThan GreaterThan Derivative Tuple "
        "BooleanTrue BooleanFalse"
    ).split()
    table = {}
    for nm in names:
        obj = getattr(sp, nm, None)
        if obj is None:
            obj = getattr(sp.core.relational, nm, None) or getattr(sp.logic.boolalg, nm, None)
        if obj is not None:
            table[nm] = obj
    return table


_TABLE: dict | None = None
_CONSTANTS = ("pi", "E", "I", "oo", "-oo", "zoo", "nan", "EulerGamma", "GoldenRatio")


def _sym(tree, sp, budget: _Budget, depth: int):
    global _TABLE
    if _TABLE is None:
        _TABLE = _node_table(sp)
    _need(depth <= MAX_DEPTH, "the expression is nested too deeply")
    _need(isinstance(tree, list) and tree and isinstance(tree[0], str))
    budget.take()
    head, args = tree[0], tree[1:]
    if head == "S":
        _need(
            len(args) == 1 and isinstance(args[0], str) and _SYMBOL.match(args[0]),
            "a symbol has a strange name",
        )
        return sp.Symbol(args[0])
    if head == "I":
        _need(len(args) == 1)
        return sp.Integer(_int(args[0]))
    if head == "Q":
        _need(len(args) == 2)
        p, q = _int(args[0]), _int(args[1])
        _need(q != 0, "a fraction has a zero denominator")
        return sp.Rational(p, q)
    if head == "F":
        _need(len(args) == 1 and isinstance(args[0], str) and len(args[0]) <= 60)
        _need(
            re.fullmatch(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d{1,4})?|[-+]?inf|nan", args[0]) is not None,
            "a number is malformed",
        )
        return sp.Float(args[0])
    if head == "C":
        _need(len(args) == 1 and args[0] in _CONSTANTS, "a constant is unknown")
        return {
            "pi": sp.pi,
            "E": sp.E,
            "I": sp.I,
            "oo": sp.oo,
            "-oo": -sp.oo,
            "zoo": sp.zoo,
            "nan": sp.nan,
            "EulerGamma": sp.EulerGamma,
            "GoldenRatio": sp.GoldenRatio,
        }[args[0]]
    d = depth + 1
    if head == "U":
        _need(
            len(args) >= 1 and isinstance(args[0], str) and _NAME.match(args[0]),
            "a function has a strange name",
        )
        _need(len(args) <= 9)
        return sp.Function(args[0])(*[_sym(a, sp, budget, d) for a in args[1:]])
    if head == "Matrix":
        _need(len(args) >= 2 and isinstance(args[0], int) and isinstance(args[1], int))
        rows, cols = args[0], args[1]
        _need(rows >= 0 and cols >= 0 and rows * cols == len(args) - 2)
        return sp.ImmutableMatrix(rows, cols, [_sym(a, sp, budget, d) for a in args[2:]])
    cls = _TABLE.get(head)
    _need(cls is not None, f"it uses {head[:40]}, which the grader does not accept in answers")
    _need(len(args) <= MAX_NODES)
    built = [_sym(a, sp, budget, d) for a in args]
    if head == "Pow":
        _need(len(built) == 2, "a power is malformed")
        e = built[1]
        if e.is_Rational:
            _need(abs(e.p) <= MAX_EXPONENT and e.q <= MAX_EXPONENT, "an exponent is too large")
        return sp.Pow(built[0], e, evaluate=False)
    if head in ("Add", "Mul"):
        return cls(*built, evaluate=False)
    if head == "Derivative":
        _need(len(built) >= 2)
        return sp.Derivative(built[0], *built[1:], evaluate=False)
    if head in ("Tuple", "ExprCondPair", "Piecewise"):
        return cls(*built)
    if head in ("BooleanTrue", "BooleanFalse"):
        return sp.true if head == "BooleanTrue" else sp.false
    try:
        return cls(*built, evaluate=False)
    except TypeError:
        return cls(*built)
