"""From symbolic results to fast numpy functions (sympy.lambdify, with batching and parameter values)."""

from __future__ import annotations

import numpy as np
import sympy as sp

from . import _core

__all__ = ["to_numeric", "NumericFunction"]


def _target(expr):
    """(flat list of entries, shape) of a scalar expression, a Matrix or an N-dim Array."""
    if isinstance(expr, sp.MatrixBase):
        return [_core.expr("expr entry", e) for e in expr], tuple(expr.shape)
    if isinstance(expr, sp.NDimArray):
        if not expr.rank():
            return [_core.expr("expr", expr[()])], ()
        return [_core.expr("expr entry", e) for e in sp.flatten(expr.tolist())], tuple(expr.shape)
    return [_core.expr("expr", expr)], ()


def _group(name: str, arg) -> tuple[list, bool]:
    """(symbols, is_vector): a single Symbol/function is a scalar argument, a sequence a vector one."""
    if isinstance(arg, (sp.Symbol, sp.Derivative)) or _core._is_time_function(arg):
        return [arg], False
    items = _core._sequence(name, arg)
    if not items:
        raise ValueError(f"{name} is empty")
    for x in items:
        if not (isinstance(x, (sp.Symbol, sp.Derivative)) or _core._is_time_function(x)):
            raise ValueError(
                f"{name} contains {x!r}, expected Symbols (or functions of time and their derivatives)"
            )
    return items, True


class NumericFunction:
    """A lambdified sympy result: call it with one array per argument group; batch dimensions broadcast.

    For an argument group of k symbols pass an array of shape (k,) or (..., k); for a single-symbol argument
    pass a scalar or an array. The result has shape batch + shape of the expression (a float when both are
    empty).
    """

    def __init__(self, f, groups, shape, names):
        self._f = f
        self._groups = groups  # list of (size, is_vector)
        self.shape = shape
        self._names = names

    def __call__(self, *arrays):
        if len(arrays) != len(self._groups):
            names = ", ".join(f"({name})" for name in self._names)
            raise ValueError(f"expected {len(self._groups)} arguments {names}, got {len(arrays)}")
        flat, batches = [], []
        for name, a, (k, is_vector) in zip(self._names, arrays, self._groups, strict=True):
            x = np.asarray(a, dtype=float)
            if is_vector:
                if x.ndim == 0 or x.shape[-1] != k:
                    raise ValueError(
                        f"the argument for ({name}) has shape {x.shape}, expected ({k},) or (N, {k})"
                    )
                batches.append(x.shape[:-1])
                flat.extend(x[..., i] for i in range(k))
            else:
                batches.append(x.shape)
                flat.append(x)
        try:
            batch = np.broadcast_shapes(*batches)
        except ValueError:
            raise ValueError(f"batch dimensions do not match: {batches}") from None
        values = self._f(*flat)
        size = int(np.prod(self.shape, dtype=int)) if self.shape else 1
        out = np.empty(batch + (size,))
        for i, v in enumerate(values):
            out[..., i] = v
        out = out.reshape(batch + self.shape)
        return float(out) if out.ndim == 0 else out

    def __repr__(self) -> str:
        return f"NumericFunction({', '.join(self._names)}) -> shape {self.shape}"


def to_numeric(expr, *args, params=None) -> NumericFunction:
    """f(*arrays) = expr evaluated with numpy: a sympy result lambdified into a fast, batched function.

    Parameters
    ----------
    expr : sympy expression, Matrix or N-dim Array (e.g. M, c, g, Gamma, Lambda).
    *args : argument groups, each a sequence of symbols (e.g. ``chain.q``, ``chain.dq``) or a single symbol.
    params : dict {symbol: number}, optional
        Values for the remaining symbols (masses, lengths, g, ...), substituted before lambdifying.

    Returns
    -------
    NumericFunction
        Call as f(theta) or f(theta, dtheta): each vector argument (k,) or (..., k), batch dimensions
        broadcast; the output has shape batch + expr.shape.

    Identities (tested)
    -------------------
    f(x) equals expr evaluated exactly at x (subs + evalf); f on a batch equals f on each row; the M, c, g
    of the catalogue robots equal robodyn's numeric ones.

    Examples
    --------
    >>> from robodyn.symbolic import rp_arm, equations_of_motion, m1, m2, I1, I2, L1, g
    >>> arm = rp_arm()
    >>> M, c, G = equations_of_motion(arm)
    >>> M_f = to_numeric(M, arm.q, params={m1: 1, m2: 2, I1: 0.5, I2: 0.25, L1: 1, g: 9.81})
    >>> M_f([0.3, 2.0])
    array([[9.75, 0.  ],
           [0.  , 2.  ]])
    >>> M_f([[0.3, 2.0], [0.3, 1.0]]).shape
    (2, 2, 2)
    """
    entries, shape = _target(expr)
    groups, names, symbols = [], [], []
    for i, arg in enumerate(args):
        items, is_vector = _group(f"args[{i}]", arg)
        groups.append((len(items), is_vector))
        names.append(", ".join(map(str, items)) if is_vector else str(items[0]))
        symbols.extend(items)
    if len(set(symbols)) != len(symbols):
        raise ValueError("args contain a symbol more than once")
    values = {}
    for k, v in (params or {}).items():
        if not isinstance(k, sp.Basic):
            raise ValueError(f"params has the key {k!r}, expected sympy symbols as keys")
        values[k] = _core.expr(f"params[{k}]", v)
    entries = [e.xreplace(values) for e in entries] if values else entries
    # each argument (a Symbol, a function of time, a Derivative) becomes a fresh Dummy; xreplace works
    # top-down, so a Derivative node is replaced whole before the function inside it is reached
    dummies = [sp.Dummy(f"x{i}") for i in range(len(symbols))]
    replace = dict(zip(symbols, dummies, strict=True))
    entries = [e.xreplace(replace) for e in entries]
    left = set().union(*(e.free_symbols for e in entries)) - set(dummies)
    undef = set().union(*(e.atoms(sp.Function) for e in entries))
    undef = {f for f in undef if _core._is_time_function(f) or isinstance(f, sp.core.function.AppliedUndef)}
    if left or undef:
        missing = sorted(map(str, left | undef))
        raise ValueError(
            f"expr depends on {', '.join(missing)}, which are neither in args nor in params; "
            "pass them as an argument group or give their values in params"
        )
    f = sp.lambdify(dummies, entries, modules="numpy", cse=True)
    return NumericFunction(f, groups, shape, names)
