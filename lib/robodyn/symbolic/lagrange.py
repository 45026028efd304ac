"""From a Lagrangian to tau = M(theta) ddtheta + c(theta, dtheta) + g(theta) (MR section 8.1).

:func:`euler_lagrange` works on any Lagrangian a student writes (a single term of it, as in Exercises 1(e) and
2, or the whole thing); :func:`decompose` splits the resulting torques into M, c and g by reading off
coefficients, which is exact and needs no simplification.
"""

from __future__ import annotations

from typing import NamedTuple

import sympy as sp

from . import _core
from .symbols import t

__all__ = ["Dynamics", "euler_lagrange", "decompose", "time_derivative"]


class Dynamics(NamedTuple):
    """The three parts of tau = M(theta) ddtheta + c(theta, dtheta) + g(theta); unpacks as ``M, c, g``.

    M : (n, n) sympy Matrix, symmetric, depends on theta only.
    c : (n, 1) sympy Matrix, the velocity-product (Coriolis and centripetal) terms.
    g : (n, 1) sympy Matrix, the gravity (potential) terms, depends on theta only.
    """

    M: sp.Matrix
    c: sp.Matrix
    g: sp.Matrix


def time_derivative(e, q, dq=None, ddq=None):
    """d/dt e(q, dq) = sum_j (de/dq_j dq_j + de/d(dq_j) ddq_j) (+ de/dt): the chain rule, plain coordinates.

    With time-function coordinates this is plain ``e.diff(t)``. e is a scalar expression or a Matrix; an
    explicit dependence on the time symbol ``robodyn.symbolic.t`` adds its partial derivative.

    Example: time_derivative(m*dtheta2*cos(theta2), (theta1, theta2))
    -> -m*dtheta2**2*sin(theta2) + m*ddtheta2*cos(theta2).
    """
    co = _core.resolve(q, dq, ddq)
    is_matrix = isinstance(e, sp.MatrixBase)
    x = _core.matrix("e", e) if is_matrix else _core.expr("e", e)
    co.check_uses("e", x, allow_accelerations=False)
    if co.time:
        return x.diff(co.t)
    return _dt(x, co)


def _dt(x, co: _core.Coords):
    """Time derivative in the plain-symbol form (the caller has already converted).

    The chain rule through q and dq, plus the explicit partial derivative in time if x has one (the time
    symbol is the argument of time-function coordinates, else robodyn.symbolic.t).
    """
    time = co.t if co.time else t
    out = x.diff(time) if time in x.free_symbols else 0 * x
    for qj, dqj, ddqj in zip(co.qs, co.dqs, co.ddqs, strict=True):
        out = out + x.diff(qj) * dqj + x.diff(dqj) * ddqj
    return out


def euler_lagrange(L, q, dq=None, ddq=None) -> sp.Matrix:
    """tau_i = d/dt (dL/d dq_i) - dL/dq_i: the Euler-Lagrange equations of a Lagrangian L(q, dq).

    MR equation (8.1). Works on any scalar sympy expression in the declared coordinates and their rates,
    including one term of a Lagrangian (Exercises 1(e) and 2).

    Parameters
    ----------
    L : sympy expression
        The Lagrangian K - P (or any part of it), a function of q and dq (and of parameters).
    q : sequence of n Symbols or of n functions of time
        The generalized coordinates, e.g. ``(theta1, theta2)`` or ``rs.coordinates(2, time=True).q``.
    dq, ddq : sequences of n Symbols, optional
        Rates and accelerations for plain-symbol coordinates; default the course's names ``dtheta1``,
        ``ddtheta1``. With time functions they are the time derivatives and need not be given.

    Returns
    -------
    (n, 1) sympy Matrix
        tau, each entry expanded and grouped by acceleration and velocity monomials.

    Identities (tested)
    -------------------
    For the Lagrangian of a planar chain (``lagrangian(chain)``), tau equals
    M ddq + c + g of ``equations_of_motion(chain)`` exactly; the equations are linear in the Lagrangian.

    Examples
    --------
    Exercise 1(e), the single term 1/2 m2 theta2^2 dtheta1^2:

    >>> from robodyn.symbolic import m2, theta1, theta2, dtheta1
    >>> euler_lagrange(m2 * theta2**2 * dtheta1**2 / 2, (theta1, theta2)).T
    Matrix([[ddtheta1*m2*theta2**2 + 2*dtheta1*dtheta2*m2*theta2, -dtheta1**2*m2*theta2]])
    """
    co = _core.resolve(q, dq, ddq)
    L = _core.expr("L", L)
    co.check_uses("L", L, allow_accelerations=False)
    Lp = co.plain(L)
    tau = []
    for qi, dqi in zip(co.qs, co.dqs, strict=True):
        p_i = Lp.diff(dqi)  # generalized momentum
        tau.append(_core.tidy(_dt(p_i, co) - Lp.diff(qi), co.dqs + co.ddqs))
    return co.user(sp.Matrix(tau))


def decompose(tau, q, dq=None, ddq=None) -> Dynamics:
    """tau = M(theta) ddtheta + c(theta, dtheta) + g(theta): split equations of motion into M, c and g.

    By coefficient extraction on the expanded tau: M_ij is the coefficient of ddq_j in tau_i, g_i collects the
    terms with neither rates nor accelerations, c_i the remaining terms (those with rates). Exact; no
    simplification is attempted beyond grouping (trigonometric factors collected, common factors pulled out).

    Parameters
    ----------
    tau : (n, 1) sympy Matrix or sequence of n expressions
        Joint forces/torques, linear in the accelerations (e.g. the output of :func:`euler_lagrange`).
    q, dq, ddq : as for :func:`euler_lagrange`.

    Returns
    -------
    Dynamics
        ``(M, c, g)``: (n, n), (n, 1), (n, 1) sympy Matrices.

    Identities (tested)
    -------------------
    expand(M ddq + c + g - tau) == 0; M does not depend on dq or ddq; g does not depend on dq or ddq;
    c vanishes at dq = 0.

    Examples
    --------
    Exercise 2(b), the component L^1 = m dtheta1 dtheta2 cos(theta2):

    >>> from robodyn.symbolic import m, theta1, theta2, dtheta1, dtheta2
    >>> tau = euler_lagrange(m * dtheta1 * dtheta2 * sp.cos(theta2), (theta1, theta2))
    >>> M, c, g = decompose(tau, (theta1, theta2))
    >>> M
    Matrix([
    [          0, m*cos(theta2)],
    [m*cos(theta2),           0]])
    """
    co = _core.resolve(q, dq, ddq)
    tau = _core.column("tau", tau, co.n)
    co.check_uses("tau", tau, allow_accelerations=True)
    taup = co.plain(tau)
    n = co.n
    gens = co.dqs + co.ddqs
    acc = set(co.ddqs)
    vel = set(co.dqs)
    M = sp.zeros(n, n)
    c = sp.zeros(n, 1)
    g = sp.zeros(n, 1)
    for i in range(n):
        c_terms, g_terms = [], []
        for mono, coeff in _core.coefficient_parts(taup[i], gens).items():
            powers, other = _core.degree_in(mono, gens)
            in_acc = {s: p for s, p in powers.items() if s in acc}
            hidden = sp.Mul(*other).free_symbols  # rates inside a function, e.g. sign(dtheta1)
            if hidden & acc:
                raise ValueError(
                    f"tau[{i}] has the term {co.user(mono * coeff)}, which is not of the form M(q) ddq: "
                    "the accelerations must enter linearly"
                )
            if in_acc:
                if hidden or len(powers) != 1 or next(iter(powers.values())) != 1:
                    raise ValueError(
                        f"tau[{i}] has the term {co.user(mono * coeff)}, which is not of the form M(q) ddq: "
                        "equations of motion are linear in the accelerations, with coefficients that "
                        "depend on q only"
                    )
                (s,) = in_acc
                M[i, co.ddqs.index(s)] = coeff
            elif hidden or any(s in vel for s in powers):
                c_terms.append(coeff * mono)
            else:
                g_terms.append(coeff)
        c[i] = sp.Add(*c_terms)
        g[i] = _core.tidy(sp.Add(*g_terms))
    return Dynamics(co.user(M), co.user(c), co.user(g))
