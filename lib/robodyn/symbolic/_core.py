"""Shared machinery of robodyn.symbolic: input checks, coordinate bookkeeping and the tidy-up of results.

Every public function resolves its coordinates once, with :func:`resolve`, into a :class:`Coords` that knows
both the caller's form (plain Symbols, or functions of time) and a plain-Symbol form used internally, so that
derivations never differentiate with respect to a Derivative and never substitute into one.
"""

from __future__ import annotations

import re
from collections.abc import Iterable

import numpy as np
import sympy as sp
from sympy.core.function import AppliedUndef
from sympy.functions.elementary.trigonometric import TrigonometricFunction

from .symbols import Coordinates, acceleration_symbol, rate_symbol


def _names(items) -> str:
    return ", ".join(str(x) for x in items)


def _describe(x) -> str:
    """'an int (1)', 'a list ([1, 2])': the type and a short repr, for error messages."""
    text = repr(x)
    if len(text) > 40:
        text = text[:37] + "..."
    name = type(x).__name__
    article = "an" if name[:1].lower() in "aeiou" else "a"
    return f"{article} {name} ({text})"


def expr(name: str, x) -> sp.Expr:
    """x as a scalar sympy expression; Python numbers are accepted, strings and other objects are not."""
    if isinstance(x, str):
        raise ValueError(
            f"{name} is the string {x!r}, expected a sympy expression; build it from sympy symbols "
            "(e.g. m2 * theta2**2 * dtheta1**2 / 2)"
        )
    if isinstance(x, sp.MatrixBase) or isinstance(x, sp.NDimArray):
        raise ValueError(f"{name} is a matrix of shape {x.shape}, expected a scalar sympy expression")
    if isinstance(x, sp.Basic):
        if not isinstance(x, sp.Expr):
            raise ValueError(f"{name} is a sympy {type(x).__name__}, expected a scalar sympy expression")
        return x
    if isinstance(x, (int, float)) and not isinstance(x, bool):
        return sp.sympify(x)
    if isinstance(x, np.number):
        return sp.sympify(x.item())
    raise ValueError(f"{name} is {_describe(x)}, expected a sympy expression")


def matrix(name: str, x, shape: tuple[int, int] | None = None, hint: str = "") -> sp.Matrix:
    """x as a sympy Matrix of sympy expressions (a list of lists or of expressions also works)."""
    if isinstance(x, str) or isinstance(x, sp.Basic) and not isinstance(x, sp.MatrixBase):
        raise ValueError(f"{name} is {_describe(x)}, expected a sympy Matrix")
    if isinstance(x, sp.MatrixBase):
        M = sp.Matrix(x)
    elif isinstance(x, (list, tuple)):
        rows = [list(r) if isinstance(r, (list, tuple)) else [r] for r in x]
        if rows and len({len(r) for r in rows}) != 1:
            raise ValueError(f"{name} has rows of different lengths")
        M = sp.Matrix([[expr(f"{name}[{i}][{j}]", e) for j, e in enumerate(r)] for i, r in enumerate(rows)])
    else:
        raise ValueError(f"{name} is {_describe(x)}, expected a sympy Matrix")
    for e in M:
        expr(name + " entry", e)
    if shape is not None and M.shape != tuple(shape):
        extra = f"; {hint}" if hint else ""
        raise ValueError(f"{name} has shape {M.shape}, expected {tuple(shape)}{extra}")
    return M


def column(name: str, x, n: int, what: str = "coordinate in q") -> sp.Matrix:
    """x as an n x 1 column (a list, a row or a column Matrix of n entries)."""
    if isinstance(x, sp.MatrixBase):
        if 1 not in x.shape:
            raise ValueError(f"{name} has shape {x.shape}, expected a column of {n} entries")
        entries = list(x)
    elif isinstance(x, (list, tuple)):
        entries = list(x)
    else:
        entries = [x]
    if len(entries) != n:
        raise ValueError(f"{name} has {len(entries)} entries, expected {n} (one per {what})")
    return sp.Matrix([expr(f"{name}[{i}]", e) for i, e in enumerate(entries)])


def _is_time_function(x) -> bool:
    return isinstance(x, AppliedUndef) and len(x.args) == 1 and isinstance(x.args[0], sp.Symbol)


def _base(name: str) -> str:
    return re.match(r"^(.*?)(\d*)$", name).group(1)


def _coordinate_pattern(names):
    """A regex for names of the same family as the coordinates (theta3, dtheta3, ddtheta3 for theta1)."""
    bases = {_base(name) for name in names} - {""}
    if not bases:
        return None
    return re.compile(r"^(d{0,2})(" + "|".join(map(re.escape, sorted(bases))) + r")\d+$")


class Coords:
    """Resolved coordinates: the caller's q, dq, ddq and the plain Symbols qs, dqs, ddqs used internally."""

    def __init__(self, q, dq, ddq, time_var=None):
        self.q, self.dq, self.ddq = tuple(q), tuple(dq), tuple(ddq)
        self.n = len(self.q)
        self.t = time_var
        if time_var is None:
            self.qs, self.dqs, self.ddqs = self.q, self.dq, self.ddq
            self._to_plain = {}
            self._to_user = {}
        else:
            self.qs = tuple(sp.Dummy(qi.func.__name__) for qi in self.q)
            self.dqs = tuple(sp.Dummy("d" + qi.func.__name__) for qi in self.q)
            self.ddqs = tuple(sp.Dummy("dd" + qi.func.__name__) for qi in self.q)
            # xreplace matches whole nodes top-down, so Derivative(theta1(t), (t, 2)) becomes ddtheta1 before
            # its inner theta1(t) is ever looked at.
            user = self.ddq + self.dq + self.q
            self._to_plain = dict(zip(user, self.ddqs + self.dqs + self.qs, strict=True))
            self._to_user = {v: k for k, v in self._to_plain.items()}

    @property
    def time(self) -> bool:
        return self.t is not None

    def plain(self, x):
        """x with time functions replaced by the internal plain symbols (unchanged for plain coordinates)."""
        if not self._to_plain:
            return x
        return _map(x, lambda e: e.xreplace(self._to_plain))

    def user(self, x):
        """x with the internal plain symbols replaced by the caller's coordinates."""
        if not self._to_user:
            return x
        return _map(x, lambda e: e.xreplace(self._to_user))

    def declared(self) -> set:
        return set(self.qs) | set(self.dqs) | set(self.ddqs)

    def check_uses(self, name: str, x, allow_accelerations: bool, allow_velocities: bool = True) -> None:
        """Reject expressions that use coordinates not declared in q (or accelerations where none belong)."""
        entries = list(x) if isinstance(x, (sp.MatrixBase, sp.NDimArray)) else [x]
        for e in entries:
            self._check_one(name, e, allow_accelerations, allow_velocities)

    def _check_one(self, name, e, allow_acc, allow_vel):
        qnames = _names(self.q)
        if self.time:
            for f in e.atoms(AppliedUndef):
                if f not in self.q:
                    raise ValueError(
                        f"{name} uses {f}, which is not among the declared coordinates q = ({qnames})"
                    )
            for d in e.atoms(sp.Derivative):
                if d in self.ddq:
                    if not allow_acc:
                        raise ValueError(
                            f"{name} depends on the acceleration {d}; it may depend on q and dq only"
                        )
                elif d not in self.dq:
                    raise ValueError(
                        f"{name} contains {d}, which is not a rate or acceleration of q = ({qnames})"
                    )
                elif not allow_vel:
                    raise ValueError(
                        f"{name} depends on the rate {d}; it may depend on the coordinates q only"
                    )
            pattern = _coordinate_pattern(qi.func.__name__ for qi in self.q)
            for s in e.free_symbols:
                if pattern is not None and pattern.match(s.name):
                    raise ValueError(
                        f"{name} uses the plain symbol {s}, but q = ({qnames}) are functions of time; "
                        "use one kind of coordinate throughout"
                    )
            return
        undefs = e.atoms(AppliedUndef)
        if undefs:
            raise ValueError(
                f"{name} contains the function {next(iter(undefs))}, but q = ({qnames}) are plain symbols; "
                "use one kind of coordinate throughout"
            )
        if e.atoms(sp.Derivative):
            d = next(iter(e.atoms(sp.Derivative)))
            raise ValueError(
                f"{name} contains {d}; with plain-symbol coordinates write the rates as symbols "
                f"({_names(self.dq)})"
            )
        pattern = _coordinate_pattern(s.name for s in self.qs)
        for s in e.free_symbols:
            if s in self.ddqs and not allow_acc:
                raise ValueError(f"{name} depends on the acceleration {s}; it may depend on q and dq only")
            if s in self.dqs and not allow_vel:
                raise ValueError(f"{name} depends on the rate {s}; it may depend on the coordinates q only")
            if s in self.declared():
                continue
            if pattern is not None and pattern.match(s.name):
                raise ValueError(
                    f"{name} uses {s}, which is not among the declared coordinates q = ({qnames}) or their "
                    f"rates dq = ({_names(self.dq)}); add it to q or rename it"
                )


def _map(x, f):
    if isinstance(x, sp.NDimArray):
        if not x.rank():
            return f(x)
        return sp.ImmutableDenseNDimArray([f(e) for e in sp.flatten(x.tolist())], x.shape)
    if isinstance(x, sp.MatrixBase):
        return x.applyfunc(f)
    if isinstance(x, (list, tuple)):
        return type(x)(_map(e, f) for e in x)
    return f(x)


def _sequence(name: str, x) -> list:
    if isinstance(x, str):
        raise ValueError(
            f"{name} is the string {x!r}, expected a sequence of sympy symbols such as (theta1, theta2)"
        )
    if isinstance(x, sp.MatrixBase):
        return list(x)
    if isinstance(x, sp.Basic):
        return [x]
    if isinstance(x, Iterable):
        return list(x)
    raise ValueError(f"{name} is {_describe(x)}, expected a sequence of sympy symbols")


def resolve(q, dq=None, ddq=None) -> Coords:
    """Check q (and dq, ddq if given) and return the resolved coordinates.

    q is a sequence of distinct plain Symbols (rates default to the course names: theta1 -> dtheta1 ->
    ddtheta1), or of functions of one time symbol (rates default to time derivatives), or a Coordinates.
    """
    if isinstance(q, Coordinates):
        q, dq, ddq = q.q, dq if dq is not None else q.dq, ddq if ddq is not None else q.ddq
    items = _sequence("q", q)
    if not items:
        raise ValueError("q is empty, expected at least one coordinate")
    if all(isinstance(x, sp.Symbol) for x in items):
        time_var = None
        default_dq = [rate_symbol(x) for x in items]
        default_ddq = [acceleration_symbol(x) for x in items]
    elif all(_is_time_function(x) for x in items):
        ts = {x.args[0] for x in items}
        if len(ts) != 1:
            raise ValueError(f"q = ({_names(items)}) are functions of different variables {_names(ts)}")
        (time_var,) = ts
        default_dq = [x.diff(time_var) for x in items]
        default_ddq = [x.diff(time_var, 2) for x in items]
    else:
        bad = next(x for x in items if not (isinstance(x, sp.Symbol) or _is_time_function(x)))
        raise ValueError(
            f"q contains {_describe(bad)}; each coordinate must be a sympy Symbol (theta1) or a function of "
            "time (theta1(t)), all of one kind"
        )
    if len(set(items)) != len(items):
        dup = next(x for x in items if items.count(x) > 1)
        raise ValueError(f"q contains {dup} more than once")
    n = len(items)
    dq = default_dq if dq is None else _sequence("dq", dq)
    ddq = default_ddq if ddq is None else _sequence("ddq", ddq)
    for name, seq in (("dq", dq), ("ddq", ddq)):
        if len(seq) != n:
            raise ValueError(f"{name} has {len(seq)} entries, expected {n} (one per coordinate in q)")
        if time_var is None:
            bad = [x for x in seq if not isinstance(x, sp.Symbol)]
            if bad:
                raise ValueError(
                    f"{name} contains {_describe(bad[0])}; with plain coordinates it must be Symbols"
                )
    every = list(items) + list(dq) + list(ddq)
    if len(set(every)) != len(every):
        raise ValueError(
            f"q, dq and ddq must be distinct symbols, got q = ({_names(items)}), dq = ({_names(dq)}), "
            f"ddq = ({_names(ddq)})"
        )
    if time_var is not None:
        for i, (qi, di, ddi) in enumerate(zip(items, dq, ddq, strict=True)):
            if di != qi.diff(time_var) or ddi != qi.diff(time_var, 2):
                raise ValueError(
                    f"with time functions, dq[{i}] and ddq[{i}] must be the time derivatives of {qi}"
                )
    return Coords(items, dq, ddq, time_var)


# ---- tidying results so that they stay readable ---------------------------------------------------------


def _split(term: sp.Expr, gens: frozenset):
    """term = monomial in gens * product of trigonometric factors * the rest (parameters, numbers).

    A factor that depends on gens in any other way (sign(dtheta1), cos(dtheta1)) goes with the monomial, so
    that it is never mistaken for a coefficient.
    """
    mono, trig, rest = [], [], []
    for f in sp.Mul.make_args(term):
        b = f.base if f.is_Pow else f
        if b in gens or f.free_symbols & gens:
            mono.append(f)
        elif isinstance(b, TrigonometricFunction):
            trig.append(f)
        else:
            rest.append(f)
    return sp.Mul(*mono), sp.Mul(*trig), sp.Mul(*rest)


def grouped_terms(e: sp.Expr, gens=()) -> dict:
    """{monomial in gens: {trigonometric factor: [parameter coefficients]}} of expand(e): an exact split."""
    gens = frozenset(gens)
    table: dict = {}
    for term in sp.Add.make_args(sp.expand(e)):
        mono, trig, rest = _split(term, gens)
        table.setdefault(mono, {}).setdefault(trig, []).append(rest)
    return table


def tidy(e: sp.Expr, gens=()) -> sp.Expr:
    """e expanded and regrouped: by monomial in gens, then by trigonometric factor, common factors pulled out.

    An exact rewrite (expand(tidy(e) - e) == 0): no trigonometric identity is applied, so it is cheap and
    predictable. Sums of cosines stay sums of cosines; the coefficient of each is factored
    (g*L1*m1 + g*L1*m2 -> L1*g*(m1 + m2)).
    """
    out = []
    for mono, row in grouped_terms(e, gens).items():
        inner = sp.Add(*[sp.factor_terms(sp.Add(*rests)) * trig for trig, rests in row.items()])
        out.append(inner * mono)
    return sp.Add(*out)


def coefficient_parts(e: sp.Expr, gens) -> dict:
    """{monomial in gens: tidy coefficient} of expand(e), zero coefficients dropped."""
    parts = {}
    for mono, row in grouped_terms(e, gens).items():
        coeff = sp.Add(*[sp.factor_terms(sp.Add(*rests)) * trig for trig, rests in row.items()])
        if coeff != 0:
            parts[mono] = coeff
    return parts


def degree_in(mono: sp.Expr, gens) -> tuple[dict, list]:
    """({gen: power}, [other factors]) of a monomial from grouped_terms (other factors hide gens inside)."""
    powers, other = {}, []
    for f in sp.Mul.make_args(mono):
        if f == 1:
            continue
        b, p = (f.base, f.exp) if f.is_Pow else (f, sp.Integer(1))
        if b in gens and p.is_Integer and p > 0:
            powers[b] = powers.get(b, 0) + p
        else:
            other.append(f)
    return powers, other
