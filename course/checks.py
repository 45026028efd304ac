"""Check helpers for the test cells of the course notebooks: points earned as a plain float, kind feedback.

A test cell ends with one call to a helper of this module; nbgrader reads the printed value of the cell as the
points earned. That reading has traps (measured with nbgrader 0.9.6): `np.float64(0.0)`, `False`, a negative
number, NaN or any text that is not a plain number give FULL marks, a value above the cell's points makes
autograde raise, and anything written to stderr gives ZERO. So every `check_*` function (and `total`)

- returns a finite Python `float` clamped to [0, points];
- never raises (except KeyboardInterrupt, so a person can still interrupt), never writes to stderr, silences
  warnings and numpy floating-point errors;
- never hangs: a student's function, and the evaluation of a student's expression, run under a timeout
  (SIGALRM in the kernel's main thread, a watchdog thread elsewhere); a student's call of `os._exit` or
  `os.abort` inside a checked function is turned into an error instead of killing the kernel;
- accepts lists, tuples, numpy arrays and sympy objects, and never uses `simplify` (it can hang): symbolic
  answers are compared by evaluating both sides at seeded random points, matching symbols by name (so a
  student's `Symbol("m1")` matches the key's `Symbol("m1", positive=True)`);
- prints one short, specific line per check and a score line to stdout, never the key.

Visible checks (`check_format`, `check_structure`) look at the form of an answer; hidden checks
(`check_expr`, `check_array`, `check_function`, `check_choice`, `check_choices`) compare with a key that the
hidden test computes. Hidden tests never run in the student's kernel: the grader runs them in a trusted scorer
(course/scorer.py) where `ck` is this module and the answers arrive as data (course/wire.py); an answer that
could not be read arrives as a `wire.Unreadable`, and every check scores it 0 with its reason. A function
answer arrives as a handle that `call_with_timeout` calls back through the student's kernel.

Examples (doctested in tests/course/test_checks.py):

>>> import sympy as sp
>>> from course import checks as ck
>>> x, y = sp.symbols("x y")
>>> ck.check_expr(sp.sin(x)**2 + sp.cos(x)**2 + y, 1 + y, points=1, name="s", symbols=[x, y])
s matches the expected value at all 8 test points.
s: 1 of 1 point
1.0
>>> ck.check_expr(sp.Matrix([[x, 0], [0, -y]]), sp.Matrix([[x, 0], [0, y]]), points=2, name="A")
A[1, 1] has the right size but the opposite sign.
A: 1.5 of 2 points
1.5
>>> ck.check_structure(sp.Matrix([[x, y], [y, 1]]), points=1, name="M", shape=(2, 2), not_depending_on=[y])
M[0, 1] should not depend on y.
M[1, 0] should not depend on y.
M: 0 of 1 point (this visible check looks at the form only; the grader also checks the values)
0.0
>>> ck.check_choices({"a", "b"}, {"a", "c"}, points=1, name="q2", options="abcd")
q2: 1 of your choices is right and 1 is not; 1 right choice is missing.
q2: 0 of 1 point
0.0
>>> ck.check_function(lambda a, b: a == b, lambda a, b: a == b and abs(a) < 2, [(0, 0), (3, 3)],
...                   points=2, name="is_valid")
is_valid gives the expected result for 1 of 2 test inputs.
is_valid: 1 of 2 points
1.0
"""

from __future__ import annotations

import contextlib
import functools
import inspect
import io
import math
import os
import re
import signal
import threading
import time
import warnings
from dataclasses import dataclass
from typing import Any, Callable, Iterable

import numpy as np
import sympy as sp
from sympy.core.function import AppliedUndef

from . import diagnose
from .wire import Opaque, Unreadable

#: Names of the helpers that return points; the notebook lint requires every test cell to end in one of them.
CHECKS = (
    "check_expr",
    "check_structure",
    "check_array",
    "check_function",
    "check_choice",
    "check_choices",
    "check_format",
    "total",
)

__all__ = ["CHECKS", *CHECKS, "call_with_timeout", "quiz"]

CALL_TIMEOUT_S = 2.0  # one call of a student's function
BUDGET_S = 10.0  # one whole check; well below nbgrader's per-cell timeout (nbgrader_config.py)
N_POINTS = 8  # random evaluation points for symbolic comparisons
RTOL, ATOL = 1e-6, 1e-9
VISIBLE_NOTE = "this visible check looks at the form only; the grader also checks the values"
MAX_LINES = 3  # feedback lines per check before "... and k more"


# ------------------------------------------------------------------------------------------------------------
# Running student code: bounded time, no stderr, no kernel exits


class _TimedOut(BaseException):
    """Raised in a student's code by the alarm; a BaseException, so `except Exception` cannot swallow it."""


class _ExitRefusedError(Exception):
    """What `os._exit` / `os.abort` raise while a student's function runs under a check."""


def _refuse_exit(*args, **kwargs):
    raise _ExitRefusedError("os._exit and os.abort are not allowed inside a checked function")


class StudentError(Exception):
    """An exception raised in the student's kernel, known by its name only."""

    def __init__(self, ename: str):
        super().__init__(ename)
        self.ename = ename


class _Unreturnable:
    """A result of a student's function that could not be sent to the grader."""

    def __init__(self, why: str):
        self.why = why


@dataclass(frozen=True)
class Call:
    """Outcome of `call_with_timeout`: status "ok", "error" or "timeout"; value: the result or exception."""

    status: str
    value: Any = None
    printed: str = ""

    @property
    def ok(self) -> bool:
        return self.status == "ok"


def call_with_timeout(f: Callable, *args, timeout: float = CALL_TIMEOUT_S, **kwargs) -> Call:
    """Call f(*args, **kwargs) for at most `timeout` seconds, capturing its output; never raises (bar Ctrl-C).

    >>> call_with_timeout(lambda: 1 / 0).status
    'error'
    """
    remote = getattr(f, "call", None) if type(f).__name__ == "RemoteFunction" else None
    if remote is not None:  # a student's function in the kernel: the grader enforces the time limit there
        status, value, printed = remote(args, timeout)
        if status == "error":
            value = StudentError(str(value))
        elif status == "dead":
            status, value = "error", StudentError("an error that stopped the notebook's kernel")
        elif status == "bad":
            status, value = "ok", _Unreturnable(str(value or ""))
        elif status != "ok":
            status, value = "timeout", None
        return Call(status, value, "(printed)" if printed else "")
    sink = io.StringIO()
    saved = os._exit, os.abort
    os._exit = os.abort = _refuse_exit
    try:
        with contextlib.redirect_stdout(sink), contextlib.redirect_stderr(sink):
            if threading.current_thread() is threading.main_thread() and hasattr(signal, "setitimer"):
                status, value = _call_with_alarm(f, args, kwargs, timeout)
            else:
                status, value = _call_in_thread(f, args, kwargs, timeout)
    finally:
        os._exit, os.abort = saved
    return Call(status, value, sink.getvalue())


def _call_with_alarm(f, args, kwargs, timeout):
    def on_alarm(signum, frame):
        raise _TimedOut()

    outer_left, _ = signal.getitimer(signal.ITIMER_REAL)  # an enclosing call's alarm, if any
    started = time.monotonic()
    previous = signal.signal(signal.SIGALRM, on_alarm)
    try:
        # The interval re-arms the alarm in case the student's code catches the first one with a bare except.
        signal.setitimer(signal.ITIMER_REAL, max(min(timeout, outer_left or timeout), 1e-3), 0.1)
        try:
            value = f(*args, **kwargs)
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0)
        return "ok", value
    except _TimedOut:
        return "timeout", None
    except KeyboardInterrupt:
        raise
    except BaseException as e:  # SystemExit from sys.exit() included
        return "error", e
    finally:
        signal.signal(signal.SIGALRM, previous)
        if outer_left:
            signal.setitimer(signal.ITIMER_REAL, max(outer_left - (time.monotonic() - started), 1e-3), 0.1)


def _call_in_thread(f, args, kwargs, timeout):
    box: dict = {}

    def target():
        try:
            box["value"] = f(*args, **kwargs)
            box["status"] = "ok"
        except BaseException as e:
            box["value"], box["status"] = e, "error"

    worker = threading.Thread(target=target, daemon=True)
    worker.start()
    worker.join(timeout)
    if worker.is_alive():  # a thread cannot be killed; it is left running as a daemon
        return "timeout", None
    return box.get("status", "error"), box.get("value")


# ------------------------------------------------------------------------------------------------------------
# Feedback lines and the float contract


class _Feedback:
    def __init__(self, name: str):
        self.name = name
        self.lines: list[str] = []
        self.hidden = 0

    def say(self, line: str) -> None:
        if len(self.lines) < MAX_LINES:
            self.lines.append(line)
        else:
            self.hidden += 1

    def emit(self, earned: float, points: float, note: str = "") -> None:
        lines = list(self.lines)
        if self.hidden:
            lines.append(f"... and {self.hidden} more like this.")
        unit = "point" if points == 1 else "points"
        score = f"{self.name}: {_num(earned)} of {_num(points)} {unit}"
        lines.append(f"{score} ({note})" if note else score)
        print("\n".join(lines))


def _num(x: float) -> str:
    return f"{x:.2f}".rstrip("0").rstrip(".") if x != int(x) else str(int(x))


def _clamp(x: Any, points: float) -> float:
    try:
        x = float(x)
    except Exception:
        return 0.0
    if not math.isfinite(x):
        return 0.0
    # Rounding first keeps sums of fractions (2/3 + 1/3) from landing a hair above the cell's points.
    return float(min(points, max(0.0, round(x, 6))))


def _fraction(x: Any) -> float:
    try:
        x = float(x)
    except Exception:
        return 0.0
    return min(1.0, max(0.0, x)) if math.isfinite(x) else 0.0


def _as_points(points: Any) -> float | None:
    try:
        p = float(points)
    except Exception:
        return None
    return p if math.isfinite(p) and p >= 0 else None


@contextlib.contextmanager
def _quiet():
    with warnings.catch_warnings(), np.errstate(all="ignore"), contextlib.redirect_stderr(io.StringIO()):
        warnings.simplefilter("ignore")
        yield


def _graded(visible: bool = False):
    """Wrap a check body `f(..., fb, started) -> fraction in [0, 1]` into the float contract above."""

    def decorate(body):
        @functools.wraps(body)
        def check(*args, points=None, name: str | None = None, **kwargs) -> float:
            fb = _Feedback(str(name) if name is not None else "your answer")
            pts = _as_points(points)
            if pts is None:
                fb.say(
                    f"this check is set up without valid points ({points!r}); please tell your instructor."
                )
                fb.emit(0.0, 0.0)
                return 0.0
            started = time.monotonic()
            if args and isinstance(args[0], Unreadable):
                fb.say(args[0].reason)
                fb.emit(0.0, pts, VISIBLE_NOTE if visible else "")
                return 0.0
            try:
                with _quiet():
                    fraction = body(*args, fb=fb, started=started, **kwargs)
            except KeyboardInterrupt:
                raise
            except BaseException as e:
                fb.say(f"the checker could not finish ({type(e).__name__}); please tell your instructor.")
                fraction = 0.0
            earned = _clamp(_fraction(fraction) * pts, pts)
            fb.emit(earned, pts, VISIBLE_NOTE if visible else "")
            return earned

        # help() and the lint see the public signature: the body's arguments minus fb/started, plus points.
        params = [p for p in inspect.signature(body).parameters.values() if p.name not in ("fb", "started")]
        kw = inspect.Parameter.KEYWORD_ONLY
        public = [p for p in params if p.kind != kw] + [
            inspect.Parameter("points", kw),
            inspect.Parameter("name", kw, default=None),
        ]
        check.__signature__ = inspect.Signature(public + [p for p in params if p.kind == kw])
        del check.__wrapped__
        return check

    return decorate


# ------------------------------------------------------------------------------------------------------------
# Turning answers into sympy matrices


class _AnswerError(Exception):
    """An answer that cannot be read; the message is shown to the student."""


def _kind(x) -> str:
    return x.type_name if isinstance(x, Opaque) else type(x).__name__


def _to_matrix(answer, name: str) -> tuple[sp.Matrix, bool]:
    """(matrix, is_scalar) for a sympy-like answer, or _AnswerError with a kind message."""
    if answer is None:
        raise _AnswerError(f"{name} is still None: replace None with your answer.")
    if isinstance(answer, str):
        raise _AnswerError(f"{name} is text in quotes; write it as a sympy expression instead (no quotes).")
    if isinstance(answer, (bool, np.bool_)):
        raise _AnswerError(f"{name} is {answer}, a truth value; it should be an expression.")
    if isinstance(answer, sp.core.relational.Relational):
        raise _AnswerError(
            f"{name} is an equation or a comparison; give only the expression (its right-hand side)."
        )
    if isinstance(answer, sp.MatrixBase):
        return sp.Matrix(answer), False
    if isinstance(answer, sp.NDimArray):
        if answer.rank() > 2:
            raise _AnswerError(f"{name} has {answer.rank()} indices; expected a vector or a matrix.")
        return _to_matrix(answer.tolist(), name)
    if isinstance(answer, sp.Basic):
        if not isinstance(answer, sp.Expr):
            raise _AnswerError(f"{name} is a sympy {_kind(answer)}, not an expression.")
        return sp.Matrix([[answer]]), True
    if isinstance(answer, (int, float, complex, np.number)):
        return sp.Matrix([[sp.sympify(answer)]]), True
    if isinstance(answer, (list, tuple, np.ndarray)):
        rows = answer.tolist() if isinstance(answer, np.ndarray) else list(answer)
        if len(rows) == 0:
            raise _AnswerError(f"{name} is empty.")
        if all(isinstance(r, (list, tuple, np.ndarray, sp.MatrixBase)) for r in rows):
            rows = [list(r) for r in rows]
            if len({len(r) for r in rows}) != 1:
                raise _AnswerError(f"the rows of {name} have different lengths.")
            if any(isinstance(e, (list, tuple, np.ndarray)) for r in rows for e in r):
                raise _AnswerError(
                    f"{name} has more than two levels of brackets; expected a vector or a matrix."
                )
            return sp.Matrix([[_entry(e, name) for e in r] for r in rows]), False
        if any(isinstance(r, (list, tuple, np.ndarray, sp.MatrixBase)) for r in rows):
            raise _AnswerError(f"{name} mixes numbers and lists; expected a vector or a matrix.")
        return sp.Matrix([_entry(e, name) for e in rows]), False
    raise _AnswerError(f"{name} should be a sympy expression or matrix, but it is a {_kind(answer)}.")


def _entry(e, name):
    if isinstance(e, str):
        raise _AnswerError(f"{name} contains text in quotes ({e!r}); write entries as sympy expressions.")
    if e is None:
        raise _AnswerError(f"{name} still contains None.")
    try:
        value = sp.sympify(e, strict=True)
    except Exception:
        raise _AnswerError(f"{name} contains a {_kind(e)}, which is not a number or an expression.") from None
    if not isinstance(value, sp.Expr):
        raise _AnswerError(f"{name} contains a {_kind(value)}, which is not a number or an expression.")
    return value


def _shape_text(shape) -> str:
    return " x ".join(str(s) for s in shape)


def _fit_shape(A: sp.Matrix, shape: tuple, name: str, scalar_ok: bool = True) -> sp.Matrix:
    """A reshaped to `shape` when it is the same vector as a row, a column or a list; else _AnswerError."""
    shape = tuple(shape) if len(shape) == 2 else (int(shape[0]), 1)  # (n,) means a vector of n entries
    if A.shape == shape:
        return A
    if 1 in A.shape and 1 in shape and A.rows * A.cols == shape[0] * shape[1]:
        return A.reshape(*shape)
    if shape == (1, 1) and scalar_ok:
        raise _AnswerError(f"{name} should be a single expression, not a {_shape_text(A.shape)} matrix.")
    raise _AnswerError(f"{name} has shape {_shape_text(A.shape)}; expected {_shape_text(shape)}.")


def _labels(name: str, shape: tuple, labels) -> list[str]:
    n = shape[0] * shape[1]
    if labels is not None:
        labels = [str(s) for s in labels]
        if len(labels) == n:
            return labels
    if n == 1:
        return [name]
    if 1 in shape:
        return [f"{name}[{i}]" for i in range(n)]
    return [f"{name}[{i}, {j}]" for i in range(shape[0]) for j in range(shape[1])]


# ------------------------------------------------------------------------------------------------------------
# Evaluating sympy objects at random points, symbols matched by name


def _variables(A: sp.Matrix) -> dict[str, sp.Basic]:
    """Everything that needs a value, by name: symbols, undefined functions theta(t), derivatives of them."""
    found: dict[str, sp.Basic] = {}
    for atom in A.atoms(sp.Derivative):
        found[str(atom)] = atom
    for atom in A.atoms(AppliedUndef):
        found.setdefault(str(atom), atom)
    for atom in A.free_symbols:
        found.setdefault(str(atom), atom)
    return found


def _sampler(reference: dict[str, sp.Basic], ranges: dict | None, seed: int):
    rng = np.random.default_rng(seed)
    ranges = {str(k): v for k, v in (ranges or {}).items()}

    def sample(names: Iterable[str]) -> dict[str, float]:
        values = {}
        for nm in sorted(names):
            if nm in ranges:
                lo, hi = ranges[nm]
            elif getattr(reference.get(nm), "is_positive", False) or getattr(
                reference.get(nm), "is_nonnegative", False
            ):
                lo, hi = 0.5, 2.0
            else:
                lo, hi = -2.0, 2.0
            values[nm] = float(rng.uniform(lo, hi))
        return values

    return sample


def _substitute(A: sp.Matrix, values: dict[str, float]) -> sp.Matrix:
    variables = _variables(A)
    # Derivatives first, then functions, then symbols: replacing theta(t) first leaves Derivative(0.3, t).
    for kind in (sp.Derivative, AppliedUndef, sp.Symbol):
        mapping = {
            atom: sp.Float(values[nm], 17)
            for nm, atom in variables.items()
            if isinstance(atom, kind) and nm in values
        }
        if mapping:
            A = A.xreplace(mapping)
    return A


def _numbers(A: sp.Matrix) -> np.ndarray:
    """Complex values of the entries of A, NaN where an entry does not evaluate to a finite number."""
    out = np.full(A.rows * A.cols, np.nan, dtype=complex)
    for k, e in enumerate(A):
        try:
            v = complex(sp.N(e, 15))
        except Exception:
            continue
        if math.isfinite(v.real) and math.isfinite(v.imag):
            out[k] = v
    return out


def _evaluate(A: sp.Matrix, points: list[dict[str, float]], deadline: float) -> np.ndarray:
    """(len(points), entries) complex values; raises _AnswerError when the evaluation runs out of time."""
    rows = []
    for values in points:
        left = deadline - time.monotonic()
        call = call_with_timeout(lambda v=values: _numbers(_substitute(A, v)), timeout=max(left, 0.05))
        if call.status == "timeout":
            raise _AnswerError("evaluating your answer took too long; is it a very large expression?")
        if not call.ok:
            raise _AnswerError(f"your answer could not be evaluated ({type(call.value).__name__}).")
        rows.append(call.value)
    return np.array(rows)


def _close(a: np.ndarray, k: np.ndarray, rtol: float, atol: float) -> np.ndarray:
    scale = max(1.0, float(np.nanmax(np.abs(k)))) if np.any(np.isfinite(k)) else 1.0
    with np.errstate(invalid="ignore"):
        return np.abs(a - k) <= atol * scale + rtol * np.abs(k)


def _key_points(K: sp.Matrix, names, sample, n, deadline) -> tuple[list[dict], np.ndarray]:
    """n sample points at which the key is finite (resampling around singularities), and its values there."""
    points, values = [], []
    for _ in range(3 * n):
        p = sample(names)
        v = _evaluate(K, [p], deadline)[0]
        if np.all(np.isfinite(v)):
            points.append(p)
            values.append(v)
            if len(points) == n:
                break
    if not points:
        raise RuntimeError("the key does not evaluate to finite numbers")
    return points, np.array(values)


def _slip(answer, key, av, kv, points, values, close) -> str | None:
    """diagnose.slip, or None when the diagnosis itself cannot finish (time, an odd expression)."""
    try:
        return diagnose.slip(answer, key, av, kv, points, values, close)
    except Exception:
        return None


def _unknown_names(A: sp.Matrix, allowed: set[str]) -> list[str]:
    return sorted(set(_variables(_without_function_args(A))) - allowed)


def _without_function_args(A: sp.Matrix) -> sp.Matrix:
    """A with theta(t) and its derivatives replaced by plain symbols, so their t is not a 'variable'."""
    mapping = {atom: sp.Symbol(str(atom)) for atom in (*A.atoms(sp.Derivative), *A.atoms(AppliedUndef))}
    return A.xreplace(mapping) if mapping else A


def _names_list(names) -> str:
    names = list(names)
    return ", ".join(names[:8]) + (", ..." if len(names) > 8 else "")


# ------------------------------------------------------------------------------------------------------------
# The checks


@_graded()
def check_expr(
    answer,
    key,
    *,
    fb,
    started,
    symbols=(),
    labels=None,
    n=N_POINTS,
    seed=0,
    rtol=RTOL,
    atol=ATOL,
    ranges=None,
):
    """Points for a sympy expression, vector or matrix equal to `key` at `n` seeded random points.

    check_expr(answer, key, *, points, name="your answer", symbols=(), labels=None, n=8, seed=0,
               rtol=1e-6, atol=1e-9, ranges=None) -> float

    Symbols are matched by name; the answer may use the key's symbols and any in `symbols`, and an entry that
    uses another symbol is wrong (the message names it). Symbols assumed positive (in the key or `symbols`)
    are drawn from (0.5, 2), others from (-2, 2); `ranges={"theta2": (0.1, 3)}` overrides. Points where the
    key is not finite are redrawn. Partial credit: the fraction of entries that match at every point. `labels`
    names the entries in feedback (e.g. ["tau1", "tau2"]).
    """
    deadline = started + BUDGET_S
    name = fb.name
    K, key_scalar = _to_matrix(key, "the key")
    try:
        A, _ = _to_matrix(answer, name)
        A = _fit_shape(A, K.shape, name)
    except _AnswerError as e:
        fb.say(str(e))
        return 0.0
    reference = {**_variables(K), **{str(s): s for s in symbols}}
    allowed = set(_variables(_without_function_args(K))) | {str(s) for s in symbols} | set(_variables(K))
    unknown = _unknown_names(A, allowed)
    sample = _sampler(reference, ranges, seed)
    points, kv = _key_points(K, _variables(K).keys() | reference.keys(), sample, n, deadline)
    try:
        av = _evaluate(A, points, deadline)
    except _AnswerError as e:
        fb.say(str(e))
        return 0.0
    names = _labels(name, K.shape, labels)
    right = 0

    def close(a, b):
        return _close(a, b, rtol, atol)

    def values(expr, pts):
        return _evaluate(sp.Matrix([[expr]]), pts, deadline)[:, 0]

    wrong = [k for k in range(kv.shape[1]) if not close(av[:, k], kv[:, k]).all()]
    explained = set()
    for i, j in diagnose.swapped(av, kv, wrong, close):
        fb.say(f"{names[i]} and {names[j]} are the right entries in each other's places.")
        explained |= {i, j}
    for k in range(kv.shape[1]):
        entry_unknown = _unknown_names(sp.Matrix([A[k]]), allowed) if unknown else []
        ok = _close(av[:, k], kv[:, k], rtol, atol)
        if k in explained:
            continue
        if entry_unknown:
            fb.say(
                f"{names[k]} uses {_names_list(entry_unknown)}, which "
                f"{'is not a symbol' if len(entry_unknown) == 1 else 'are not symbols'} of this exercise."
            )
        elif ok.all():
            right += 1
        elif np.isfinite(av[:, k]).all() and (slip := _slip(A[k], K[k], av[:, k], kv[:, k], points, values,
                                                            close)):
            fb.say(f"{names[k]} {slip}.")
        elif not np.isfinite(av[:, k]).all():
            fb.say(
                f"{names[k]} does not evaluate to a finite number at {int((~np.isfinite(av[:, k])).sum())} "
                f"of {len(points)} test points."
            )
        else:
            fb.say(
                f"{names[k]} differs from the expected value at {int((~ok).sum())} of {len(points)} "
                "test points."
            )
    if right == kv.shape[1]:
        fb.say(f"{name} matches the expected value at all {len(points)} test points.")
    return right / kv.shape[1]


@_graded(visible=True)
def check_structure(
    answer,
    *,
    fb,
    started,
    shape=None,
    symbols=None,
    not_depending_on=(),
    quadratic_in=(),
    symmetric=False,
    positive_definite=False,
    labels=None,
    n=N_POINTS,
    seed=0,
    ranges=None,
):
    """Points for the structure of a sympy answer: the fraction of the requested properties it has.

    check_structure(answer, *, points, name="your answer", shape=None, symbols=None, not_depending_on=(),
                    quadratic_in=(), symmetric=False, positive_definite=False, labels=None, n=8, seed=0,
                    ranges=None) -> float

    Properties: `shape` (a wrong shape scores 0 at once), `symbols` (uses only these, by name),
    `not_depending_on` (no entry changes when one of these symbols changes), `quadratic_in` (homogeneous of
    degree 2 in these, like c(theta, dtheta) in dtheta), `symmetric`, `positive_definite` (at every test
    point). Dependence is tested numerically, so terms that cancel do not count.
    """
    deadline = started + BUDGET_S
    name = fb.name
    try:
        A, _ = _to_matrix(answer, name)
        if shape is not None:
            A = _fit_shape(A, tuple(shape), name)
    except _AnswerError as e:
        fb.say(str(e))
        return 0.0
    reference = {**_variables(A), **{str(s): s for s in (*(symbols or ()), *not_depending_on, *quadratic_in)}}
    names = _labels(name, A.shape, labels)
    sample = _sampler(reference, ranges, seed)
    all_names = set(_variables(A)) | set(reference)
    points = [sample(all_names) for _ in range(n)]
    results: list[bool] = []
    try:
        if symbols is not None:
            unknown = _unknown_names(A, {str(s) for s in symbols})
            results.append(not unknown)
            if unknown:
                fb.say(
                    f"{name} uses {_names_list(unknown)}; it should use only "
                    f"{_names_list(map(str, symbols))}."
                )
        base = (
            _evaluate(A, points, deadline)
            if (not_depending_on or quadratic_in or symmetric or positive_definite)
            else None
        )
        if not_depending_on:
            bad = []
            for s in map(str, not_depending_on):
                moved = [{**p, s: p.get(s, 0.0) + 0.7} for p in points]
                changed = ~_close(_evaluate(A, moved, deadline), base, 1e-8, 1e-10)
                bad += [(k, s) for k in range(A.rows * A.cols) if changed[:, k].any()]
            results.append(not bad)
            for k, s in sorted(bad):
                fb.say(f"{names[k]} should not depend on {s}.")
        if quadratic_in:
            qs = [str(s) for s in quadratic_in]
            ok = True
            for factor in (2.0, -0.5):
                scaled = [{**p, **{q: factor * p.get(q, 0.0) for q in qs}} for p in points]
                ok &= bool(_close(_evaluate(A, scaled, deadline), factor**2 * base, 1e-7, 1e-9).all())
            results.append(ok)
            if not ok:
                fb.say(
                    f"{name} is not quadratic in {_names_list(qs)}: doubling them should multiply it by 4."
                )
        if symmetric or positive_definite:
            square = A.rows == A.cols
            mats = base.reshape(len(points), A.rows, A.cols) if square else None
            sym = square and bool(_close(mats, np.swapaxes(mats, 1, 2), 1e-8, 1e-10).all())
            if symmetric:
                results.append(sym)
                if not square:
                    fb.say(f"{name} is not square, so it cannot be symmetric.")
                elif not sym:
                    i, j = next(
                        (i, j)
                        for i in range(A.rows)
                        for j in range(i + 1, A.cols)
                        if not _close(mats[:, i, j], mats[:, j, i], 1e-8, 1e-10).all()
                    )
                    fb.say(f"{name} is not symmetric: {name}[{i}, {j}] and {name}[{j}, {i}] differ.")
            if positive_definite:
                if not sym:
                    results.append(False)
                    fb.say(f"{name} must be symmetric to be positive definite.")
                else:
                    real = np.abs(mats.imag).max() < 1e-9
                    eig = np.linalg.eigvalsh(mats.real) if real else None
                    bad = len(points) if eig is None else int((eig.min(axis=1) <= 1e-12).sum())
                    results.append(bad == 0)
                    if bad:
                        fb.say(f"{name} is not positive definite at {bad} of {len(points)} test points.")
    except _AnswerError as e:
        fb.say(str(e))
        return 0.0
    if all(results):
        what = f"a {_shape_text(A.shape)} matrix" if A.shape != (1, 1) else "an expression"
        fb.say(f"{name} is {what} with the expected structure.")
    return sum(results) / len(results) if results else 1.0


def _to_array(answer, name: str) -> np.ndarray:
    if answer is None:
        raise _AnswerError(f"{name} is still None: replace None with your answer.")
    if isinstance(answer, str):
        raise _AnswerError(f"{name} is text in quotes; it should be numbers.")
    if isinstance(answer, (bool, np.bool_)):
        raise _AnswerError(f"{name} is {answer}, a truth value; it should be numbers.")
    if callable(answer) and not isinstance(answer, (np.ndarray, sp.Basic, sp.MatrixBase)):
        raise _AnswerError(f"{name} is a function; it should be numbers (did you forget to call it?).")
    if isinstance(answer, (sp.Basic, sp.MatrixBase, sp.NDimArray)):
        M, _ = _to_matrix(answer, name)
        free = sorted(_variables(_without_function_args(M)))
        if free:
            raise _AnswerError(f"{name} still contains {_names_list(free)}; all entries should be numbers.")
        values = _numbers(M)
        if np.abs(values.imag).max() > 0:
            raise _AnswerError(f"{name} has complex entries; expected real numbers.")
        scalar = isinstance(answer, sp.Basic) and not isinstance(answer, sp.MatrixBase)
        return values.real.reshape(() if scalar else M.shape)
    try:
        arr = np.asarray(answer, dtype=float)
    except (TypeError, ValueError):
        try:
            np.asarray(answer, dtype=complex)
        except (TypeError, ValueError):
            raise _AnswerError(
                f"{name} could not be read as an array of numbers (are all rows the same length, "
                "and all entries numbers?)."
            ) from None
        raise _AnswerError(f"{name} has complex entries; expected real numbers.") from None
    return arr


def _array_labels(name, shape):
    if len(shape) == 0:
        return lambda idx: name
    return lambda idx: f"{name}[{', '.join(str(int(i)) for i in idx)}]"


@_graded()
def check_array(answer, key, *, fb, started, rtol=RTOL, atol=ATOL, partial=True):
    """Points for a numeric array (or number) close to `key`.

    check_array(answer, key, *, points, name="your answer", rtol=1e-6, atol=1e-9, partial=True) -> float

    Accepts lists, tuples, numpy arrays and sympy matrices of numbers; a vector may be a row, a column or a
    list.
    With `partial`, credit is the fraction of right entries among those that matter (the key's non-zero
    entries and any entry the answer gets wrong), so an all-zero answer earns nothing for a mostly-zero key.
    """
    name = fb.name
    k = np.asarray(key, dtype=float)
    try:
        a = _to_array(answer, name)
    except _AnswerError as e:
        fb.say(str(e))
        return 0.0
    if a.shape != k.shape:
        if a.size == k.size and (a.ndim <= 1 or 1 in a.shape) and (k.ndim <= 1 or 1 in k.shape):
            a = a.reshape(k.shape)
        else:
            want = "a single number" if k.ndim == 0 else f"shape {k.shape}"
            fb.say(f"{name} has shape {a.shape}; expected {want}.")
            return 0.0
    bad_values = ~np.isfinite(a)
    ok = _close(a, k, rtol, atol) & ~bad_values
    if ok.all():
        fb.say(f"{name} has the expected value{'s' if a.size > 1 else ''}.")
        return 1.0
    if bad_values.any():
        n_bad = int(bad_values.sum())
        fb.say(f"{name} has {n_bad} entr{'y that is' if n_bad == 1 else 'ies that are'} NaN or infinite.")
    label = _array_labels(name, a.shape)
    if a.size == 1:
        fb.say(f"{name} is not the expected value yet.")
        return 0.0
    wrong = [label(idx) for idx in zip(*np.nonzero(~ok), strict=True)] if a.ndim else [name]
    matter = (np.abs(k) > atol * max(1.0, float(np.abs(k).max()))) | ~ok
    fb.say(
        f"{int(ok[matter].sum())} of {int(matter.sum())} entries of {name} that matter are right; "
        f"not yet: {_names_list(wrong[:4])}{' ...' if len(wrong) > 4 else ''}."
    )
    return float(ok[matter].sum() / matter.sum()) if partial else 0.0


def _same(got, want, rtol, atol) -> tuple[bool, str | None]:
    """(equal?, a complaint about the type of `got` or None)."""
    if isinstance(want, (bool, np.bool_)):
        if not isinstance(got, (bool, np.bool_)):
            return False, f"returned a {_kind(got)}; it should return True or False"
        return bool(got) == bool(want), None
    if isinstance(got, _Unreturnable):
        return False, "returned something the grader could not read" + (f" ({got.why})" if got.why else "")
    if isinstance(want, str):
        return (got == want if type(got) is str else False), None
    try:
        w = np.asarray(want, dtype=float)
    except (TypeError, ValueError):
        try:
            return bool(got == want), None
        except Exception:
            return False, None
    if got is None:
        return False, "returned None (is a return statement missing?)"
    try:
        g = _to_array(got, "the result")
    except _AnswerError:
        return False, f"returned a {_kind(got)}; it should return numbers"
    if g.shape != w.shape:
        if g.size == w.size and (g.ndim <= 1 or 1 in g.shape) and (w.ndim <= 1 or 1 in w.shape):
            g = g.reshape(w.shape)
        else:
            return False, f"returned shape {g.shape}; expected {w.shape if w.ndim else 'a single number'}"
    return bool(np.all(_close(g, w, rtol, atol) & np.isfinite(g))), None


@_graded()
def check_function(
    answer,
    reference,
    inputs,
    *,
    fb,
    started,
    rtol=RTOL,
    atol=ATOL,
    timeout=CALL_TIMEOUT_S,
    budget=BUDGET_S,
    balanced=False,
):
    """Points for a function that agrees with `reference` on `inputs`: the fraction of inputs it gets right.

    check_function(answer, reference, inputs, *, points, name="your function", rtol=1e-6, atol=1e-9,
                   timeout=2.0, budget=10.0, balanced=False) -> float

    `inputs` is a list of argument tuples (a non-tuple is one argument). Results are compared as truth values
    when the reference returns a bool (the answer must return True/False), as numbers or arrays within the
    tolerances otherwise. Each call runs under `timeout` seconds; once `budget` seconds are spent (or one call
    times out) the remaining inputs count as wrong. Exceptions from the student's function count as wrong.
    With `balanced` (a reference returning True/False), the score is the smaller of the fractions right on the
    inputs where the reference says True and where it says False, so a constant answer earns nothing.
    The inputs are chosen before the key is known and every one is tried: a student's function sees its
    inputs, so they must not reveal the key.
    """
    name = fb.name
    if answer is None:
        fb.say(f"{name} is still None: define it with def.")
        return 0.0
    if not callable(answer):
        fb.say(f"{name} should be a function (def ...), but it is a {_kind(answer)}.")
        return 0.0
    cases = [c if isinstance(c, tuple) else (c,) for c in inputs]
    if not cases:
        raise RuntimeError("check_function needs at least one input")
    try:
        inspect.signature(answer).bind(*cases[0])
    except TypeError:
        fb.say(
            f"{name} should take {len(cases[0])} argument{'s' if len(cases[0]) != 1 else ''}; "
            f"yours takes {_arity(answer)}."
        )
        return 0.0
    except ValueError:  # no signature available (some builtins); just call it
        pass
    right, errors, complaints, untried, printed = 0, {}, {}, 0, False
    groups: dict[bool, list[int]] = {True: [0, 0], False: [0, 0]}  # key truth -> [right, usable]
    deadline = started + min(budget, BUDGET_S)
    timed_out = False
    usable = 0
    for args in cases:
        want = call_with_timeout(reference, *args, timeout=BUDGET_S)
        if not want.ok:  # a broken key is the instructor's problem, not the student's
            continue
        usable += 1
        group = groups[bool(want.value)] if isinstance(want.value, (bool, np.bool_)) else groups[True]
        group[1] += 1
        left = deadline - time.monotonic()
        if timed_out or left <= 0:
            untried += 1
            continue
        got = call_with_timeout(answer, *args, timeout=min(timeout, left))
        printed |= bool(got.printed)
        if got.status == "timeout":
            timed_out = True
            untried += 1
            continue
        if got.status == "error":
            ename = getattr(got.value, "ename", None) or type(got.value).__name__
            if isinstance(got.value, _ExitRefusedError):
                ename = "an error: it tried to stop Python (os._exit), which would end the notebook,"
            errors[ename] = errors.get(ename, 0) + 1
            continue
        same, complaint = _same(got.value, want.value, rtol, atol)
        if complaint:
            complaints[complaint] = complaints.get(complaint, 0) + 1
        right += same
        group[0] += same
    if usable == 0:
        raise RuntimeError("the reference function failed on every input")
    if timed_out:
        fb.say(
            f"{name} did not finish within {_num(timeout)} s (an endless loop?); "
            f"{untried} test input{'s were' if untried != 1 else ' was'} not tried."
        )
    elif untried:
        fb.say(f"{name} ran out of time; {untried} test inputs were not tried.")
    for ename, count in errors.items():
        fb.say(f"{name} raised {ename} for {count} of {usable} test inputs.")
    for complaint, count in complaints.items():
        fb.say(f"{name} {complaint} ({count} of {usable} test inputs).")
    if right == usable:
        fb.say(f"{name} gives the expected result for all {usable} test inputs.")
    elif not (errors or complaints or timed_out):
        fb.say(f"{name} gives the expected result for {right} of {usable} test inputs.")
    if printed:
        fb.say(f"(what {name} printed while being tested is not shown)")
    if balanced:
        fractions = [r / n for r, n in groups.values() if n]
        return min(fractions)
    return right / usable


def _arity(f) -> str:
    try:
        params = inspect.signature(f).parameters.values()
    except (TypeError, ValueError):
        return "a different number"
    if any(p.kind in (p.VAR_POSITIONAL, p.VAR_KEYWORD) for p in params):
        return "a variable number"
    n = len(list(params))
    return f"{n} argument{'s' if n != 1 else ''}"


def _norm_option(x) -> str | None:
    if isinstance(x, (bool, np.bool_)):
        return None
    if isinstance(x, (int, np.integer)):
        return str(int(x))
    if isinstance(x, str):
        s = x.strip().strip("()[]{}.:'\" ").strip().lower()
        return s or None
    return None


def _options(options) -> list[str] | None:
    if options is None:
        return None
    if isinstance(options, str):
        return [c.lower() for c in options if not c.isspace() and c != ","]
    return [_norm_option(o) for o in options]


def _show(options) -> str:
    return ", ".join(f'"{o}"' for o in options)


@_graded()
def check_choice(answer, key, *, fb, started, options=None, hint=None):
    """Points for a single-answer question: all if `answer` is the option `key`, else 0.

    check_choice(answer, key, *, points, name="your answer", options=None, hint=None) -> float

    Options are letters or numbers; "B", " b ", "(b)" and "b." all read as "b"; a set or list holding exactly
    one option is accepted. `options` ("abcd" or a list) lets the message say what is allowed; `hint` is
    printed when the answer is wrong.
    """
    name = fb.name
    opts = _options(options)
    if answer is None:
        fb.say(f"{name} is still None: choose one of {_show(opts)}." if opts else f"{name} is still None.")
        return 0.0
    if isinstance(answer, (set, frozenset, list, tuple)):
        if len(answer) != 1:
            fb.say(f"{name} takes exactly one option; you gave {len(answer)}.")
            return 0.0
        answer = next(iter(answer))
    choice = _norm_option(answer)
    if choice is None:
        fb.say(f"{name} should be one option, its letter in quotes, but it is a {_kind(answer)}.")
        return 0.0
    if opts is not None and choice not in opts:
        fb.say(f"{name} should be one of {_show(opts)}; {answer!r} is not among them.")
        return 0.0
    if choice == _norm_option(key):
        fb.say(f"{name}: right.")
        return 1.0
    fb.say(f"{name}: not the right option yet." + (f" Hint: {hint}" if hint else ""))
    return 0.0


def _choice_set(answer, name) -> set[str]:
    if isinstance(answer, str):
        parts = [p for p in re.split(r"[,;\s]+", answer) if p]
        items = parts if len(parts) > 1 else [answer]
    elif isinstance(answer, (set, frozenset, list, tuple, np.ndarray)):
        items = list(answer)
    else:
        items = [answer]
    chosen = set()
    for item in items:
        norm = _norm_option(item)
        if norm is None:
            raise _AnswerError(
                f"{name} should be a set of options (letters in quotes inside {{ }}); it contains a "
                f"{_kind(item)}."
            )
        chosen.add(norm)
    return chosen


@_graded()
def check_choices(answer, key, *, fb, started, options=None, hint=None):
    """Points for a select-all-that-apply question: (right choices - wrong choices) / |key|, clamped at 0.

    check_choices(answer, key, *, points, name="your answer", options=None, hint=None) -> float

    `answer` is a set, list or tuple of options (a comma-separated string works too). An option outside
    `options` counts as wrong and is named. When the key is empty (none applies), only an empty set is right.
    """
    name = fb.name
    opts = _options(options)
    if answer is None:
        fb.say(
            f"{name} is still None: give the set of options that apply, their letters in quotes inside {{ }}."
        )
        return 0.0
    try:
        chosen = _choice_set(answer, name)
    except _AnswerError as e:
        fb.say(str(e))
        return 0.0
    right_set = {_norm_option(k) for k in key}
    if opts is not None:
        strange = sorted(chosen - set(opts))
        if strange:
            fb.say(
                f"{name} contains {_show(strange)}, which {'is' if len(strange) == 1 else 'are'} not among "
                f"the options {_show(opts)}."
            )
    if not right_set:
        fb.say(
            f"{name}: right."
            if not chosen
            else f"{name}: not right yet." + (f" Hint: {hint}" if hint else "")
        )
        return 1.0 if not chosen else 0.0
    good, bad = len(chosen & right_set), len(chosen - right_set)
    missing = len(right_set - chosen)
    if not bad and not missing:
        fb.say(f"{name}: right.")
        return 1.0
    if not chosen:
        fb.say(f"{name} is empty: choose the options that apply.")
        return 0.0
    parts = [f"{good} of your choices {'is' if good == 1 else 'are'} right"]
    if bad:
        parts[0] += f" and {bad} {'is' if bad == 1 else 'are'} not"
    if missing:
        parts.append(f"{missing} right choice{' is' if missing == 1 else 's are'} missing")
    fb.say(f"{name}: " + "; ".join(parts) + "." + (f" Hint: {hint}" if hint else ""))
    return max(0.0, (good - bad) / len(right_set))


_FORMATS = ("expr", "matrix", "array", "number", "function", "choice", "choices")


@_graded(visible=True)
def check_format(
    answer,
    kind,
    *,
    fb,
    started,
    shape=None,
    symbols=None,
    options=None,
    n_args=None,
    sample=None,
    returns=None,
):
    """Points (all or nothing) for an answer of the right form; a visible check that never looks at values.

    check_format(answer, kind, *, points, name="your answer", shape=None, symbols=None, options=None,
                 n_args=None, sample=None, returns=None) -> float

    kind: "expr" (a sympy expression or number), "matrix" (sympy matrix or nested list; `shape`, `symbols`),
    "array" (numbers; `shape`), "number" (one real number), "function" (callable with `n_args` arguments; if
    `sample` (an argument tuple) is given it is called once and must return an instance of `returns`),
    "choice" (one of `options`), "choices" (a set of `options`).
    """
    name = fb.name
    if kind not in _FORMATS:
        raise RuntimeError(f"unknown format kind {kind!r}")
    if answer is None:
        fb.say(f"{name} is still None: replace None with your answer.")
        return 0.0
    try:
        if kind in ("expr", "matrix"):
            M, scalar = _to_matrix(answer, name)
            if kind == "expr" and not scalar:
                raise _AnswerError(
                    f"{name} should be a single expression, not a {_shape_text(M.shape)} matrix."
                )
            if shape is not None:
                M = _fit_shape(M, tuple(shape), name)
            if symbols is not None:
                unknown = _unknown_names(M, {str(s) for s in symbols})
                if unknown:
                    raise _AnswerError(
                        f"{name} uses {_names_list(unknown)}; it should use only "
                        f"{_names_list(map(str, symbols))}."
                    )
            what = "an expression" if scalar else f"a {_shape_text(M.shape)} matrix"
        elif kind in ("array", "number"):
            a = _to_array(answer, name)
            if kind == "number" and a.size != 1:
                raise _AnswerError(f"{name} should be a single number, not shape {a.shape}.")
            if shape is not None and a.shape != tuple(shape):
                if not (
                    a.size == math.prod(shape)
                    and (a.ndim <= 1 or 1 in a.shape)
                    and (len(shape) <= 1 or 1 in shape)
                ):
                    raise _AnswerError(f"{name} has shape {a.shape}; expected {tuple(shape)}.")
            if not np.isfinite(a).all():
                raise _AnswerError(f"{name} contains NaN or infinite values.")
            what = "a number" if a.size == 1 else f"an array of shape {a.shape}"
        elif kind == "function":
            if not callable(answer):
                raise _AnswerError(f"{name} should be a function (def ...), but it is a {_kind(answer)}.")
            if n_args is not None:
                try:
                    inspect.signature(answer).bind(*range(n_args))
                except TypeError:
                    raise _AnswerError(
                        f"{name} should take {n_args} argument{'s' if n_args != 1 else ''}; "
                        f"yours takes {_arity(answer)}."
                    ) from None
                except ValueError:
                    pass
            if sample is not None:
                got = call_with_timeout(answer, *(sample if isinstance(sample, tuple) else (sample,)))
                if got.status == "timeout":
                    raise _AnswerError(
                        f"{name} did not finish within {_num(CALL_TIMEOUT_S)} s (an endless loop?)."
                    )
                if got.status == "error":
                    raise _AnswerError(
                        f"{name} raised {type(got.value).__name__} when called with {sample!r}."
                    )
                if returns is not None and not isinstance(got.value, returns):
                    want = (returns,) if isinstance(returns, type) else returns
                    raise _AnswerError(
                        f"{name} returned a {_kind(got.value)}; it should return "
                        f"{' or '.join(t.__name__ for t in want)}."
                    )
            what = "a function"
        elif kind == "choice":
            opts = _options(options)
            value = (
                next(iter(answer))
                if isinstance(answer, (set, frozenset, list, tuple)) and len(answer) == 1
                else answer
            )
            norm = _norm_option(value)
            if norm is None or (opts is not None and norm not in opts):
                raise _AnswerError(
                    f"{name} should be one of {_show(opts)}." if opts else f"{name} should be one option."
                )
            what = "one of the options"
        else:
            opts = _options(options)
            chosen = _choice_set(answer, name)
            strange = sorted(chosen - set(opts)) if opts is not None else []
            if strange:
                raise _AnswerError(f"{name} contains {_show(strange)}, not among the options {_show(opts)}.")
            what = "a set of options"
    except _AnswerError as e:
        fb.say(str(e))
        return 0.0
    fb.say(f"{name} is {what}, as expected.")
    return 1.0


def total(*scores, points=None, name=None) -> float:
    """The sum of several check results, clamped to [0, points]; anything that is not a finite number counts
    0.

    >>> total(0.5, 1.0, points=2)
    1.5
    """
    pts = _as_points(points)
    if pts is None:
        print(
            f"{name or 'total'}: this check is set up without valid points ({points!r}); "
            "please tell your instructor."
        )
        return 0.0
    earned = 0.0
    for s in scores:
        if isinstance(s, (bool, np.bool_)):
            continue
        try:
            v = float(s)
        except Exception:
            continue
        earned += v if math.isfinite(v) and v > 0 else 0.0
    earned = _clamp(earned, pts)
    if name:
        print(f"{name}: {_num(earned)} of {_num(pts)} point{'s' if pts != 1 else ''}")
    return earned


def quiz(question: str, options: dict, *, multiple: bool = False):
    """The question and its options as rendered Markdown (math included), for a notebook cell's output.

    quiz("Which is true?", {"a": "$M$ is symmetric", "b": "$M$ is constant"}) -> IPython Markdown
    The key is never passed here: it lives only in the hidden test.
    """
    from IPython.display import Markdown

    how = (
        "Choose all that apply; answer with the set of their letters, in quotes inside `{ }`."
        if multiple
        else "Choose one; answer with its letter in quotes."
    )
    lines = [question.strip(), ""] + [f"- **({k})** {v}" for k, v in options.items()] + ["", f"_{how}_"]
    return Markdown("\n".join(lines))
