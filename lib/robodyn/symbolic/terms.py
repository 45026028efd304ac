"""Christoffel symbols, the Coriolis matrix, and what kind each term of an equation of motion is (MR 8.1.2).

c(theta, dtheta) = dtheta^T Gamma(theta) dtheta = C(theta, dtheta) dtheta, with the Christoffel symbols of the
first kind of the mass matrix

    Gamma_ijk = 1/2 (dM_ij/dtheta_k + dM_ik/dtheta_j - dM_jk/dtheta_i),    C_ij = sum_k Gamma_ijk dtheta_k.

A velocity product dtheta_j^2 is a centripetal term, dtheta_j dtheta_k (j != k) a Coriolis term.
"""

from __future__ import annotations

from typing import NamedTuple

import sympy as sp

from . import _core

__all__ = [
    "christoffel_symbols", "coriolis_matrix", "velocity_product_terms", "classify_terms", "Term", "TermTable",
    "MASS_MATRIX", "CORIOLIS", "CENTRIPETAL", "GRAVITY", "OTHER",
]

MASS_MATRIX = "mass matrix"
CORIOLIS = "Coriolis"
CENTRIPETAL = "centripetal"
GRAVITY = "gravity"
OTHER = "other"
_KINDS = (MASS_MATRIX, CORIOLIS, CENTRIPETAL, GRAVITY, OTHER)


def _mass_matrix_arg(M, co: _core.Coords) -> sp.Matrix:
    n = co.n
    M = _core.matrix("M", M, (n, n), f"one row and column per coordinate in q ({n} coordinates)")
    co.check_uses("M", M, allow_accelerations=False, allow_velocities=False)
    Mp = co.plain(M)
    for i in range(n):
        for j in range(i + 1, n):
            if sp.expand(Mp[i, j] - Mp[j, i]) != 0:
                raise ValueError(f"M is not symmetric: M[{i}, {j}] = {M[i, j]} but M[{j}, {i}] = {M[j, i]}")
    return Mp


def _christoffel(Mp: sp.Matrix, qs) -> list:
    """Gamma as nested lists [i][j][k] in plain symbols, each entry tidy; symmetric in j and k."""
    n = len(qs)
    dM = [Mp.diff(qk) for qk in qs]  # dM[k][i, j] = dM_ij / dq_k
    G = [[[None] * n for _ in range(n)] for _ in range(n)]
    for i in range(n):
        for j in range(n):
            for k in range(j, n):
                G[i][j][k] = G[i][k][j] = _core.tidy((dM[k][i, j] + dM[j][i, k] - dM[i][j, k]) / 2)
    return G


def christoffel_symbols(M, q) -> sp.ImmutableDenseNDimArray:
    """Gamma_ijk = 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i): the Christoffel symbols of the mass matrix.

    MR equation (8.4) and the course's "Option 2". Indexing ``Gamma[i, j, k]`` (or ``Gamma[i][j][k]``);
    ``Gamma[i]`` is the n x n matrix Gamma_i(theta) of c_i = dtheta^T Gamma_i dtheta.

    Parameters
    ----------
    M : (n, n) sympy Matrix, symmetric, a function of q only.
    q : sequence of n Symbols or functions of time.

    Returns
    -------
    sympy ImmutableDenseNDimArray of shape (n, n, n)

    Identities (tested)
    -------------------
    Gamma_ijk = Gamma_ikj; c_i = sum_jk Gamma_ijk dq_j dq_k equals the velocity-product terms of the
    Euler-Lagrange equations of K = 1/2 dq^T M dq.

    Examples
    --------
    >>> from robodyn.symbolic import theta1, theta2, I1, I2, L1, m1, m2
    >>> M = sp.diag(I1 + I2 + m1 * L1**2 + m2 * theta2**2, m2)
    >>> christoffel_symbols(M, (theta1, theta2))[0, 0, 1]
    m2*theta2
    """
    co = _core.resolve(q)
    Mp = _mass_matrix_arg(M, co)
    G = _christoffel(Mp, co.qs)
    n = co.n
    flat = [co.user(G[i][j][k]) for i in range(n) for j in range(n) for k in range(n)]
    return sp.ImmutableDenseNDimArray(flat, (n, n, n))


def coriolis_matrix(M, q, dq=None) -> sp.Matrix:
    """C_ij(theta, dtheta) = sum_k Gamma_ijk(theta) dtheta_k: the Coriolis matrix, with c = C dtheta.

    MR equation (8.3).

    Parameters
    ----------
    M : (n, n) sympy Matrix, symmetric, a function of q only.
    q, dq : coordinates and rates (dq defaults to the course's names, or time derivatives).

    Returns
    -------
    (n, n) sympy Matrix, linear in dq.

    Identities (tested)
    -------------------
    C dq = c (the velocity-product terms); dM/dt - 2 C is skew-symmetric, where dM/dt = sum_k dM/dq_k dq_k.

    Examples
    --------
    >>> from robodyn.symbolic import theta1, theta2, dtheta1, dtheta2, I1, I2, L1, m1, m2
    >>> C = coriolis_matrix(sp.diag(I1 + I2 + m1 * L1**2 + m2 * theta2**2, m2), (theta1, theta2))
    >>> C
    Matrix([
    [ dtheta2*m2*theta2, dtheta1*m2*theta2],
    [-dtheta1*m2*theta2,                 0]])
    """
    co = _core.resolve(q, dq)
    Mp = _mass_matrix_arg(M, co)
    G = _christoffel(Mp, co.qs)
    n = co.n
    C = sp.zeros(n, n)
    for i in range(n):
        for j in range(n):
            C[i, j] = _core.tidy(sp.Add(*[G[i][j][k] * co.dqs[k] for k in range(n)]), co.dqs)
    return co.user(C)


def velocity_products(Gamma_plain: list, dqs) -> sp.Matrix:
    """c_i = sum_jk Gamma_ijk dq_j dq_k, grouped by velocity monomial (plain symbols in and out)."""
    n = len(dqs)
    c = sp.zeros(n, 1)
    for i in range(n):
        terms = []
        for j in range(n):
            terms.append(Gamma_plain[i][j][j] * dqs[j] ** 2)
            for k in range(j + 1, n):
                terms.append(2 * Gamma_plain[i][j][k] * dqs[j] * dqs[k])
        c[i] = _core.tidy(sp.Add(*terms), dqs)
    return c


class Term(NamedTuple):
    """One term of an equation of motion: ``coefficient * factor`` in row ``row`` (0-based) of tau.

    kind   : "mass matrix" (factor an acceleration ddq_j), "Coriolis" (dq_j dq_k, j != k), "centripetal"
             (dq_j^2), "gravity" (factor 1: terms from the potential, configuration only) or "other"
             (anything else, e.g. a term linear in a rate).
    factor : the acceleration or velocity monomial (1 for gravity terms).
    coefficient : its coefficient, a function of the coordinates and parameters.
    """

    row: int
    kind: str
    factor: sp.Expr
    coefficient: sp.Expr

    @property
    def expr(self) -> sp.Expr:
        """The term itself, coefficient * factor."""
        return self.coefficient * self.factor


class TermTable(list):
    """A list of Terms that a notebook displays as a table (equation, term, kind)."""

    def of_kind(self, kind: str) -> list[Term]:
        """The terms of one kind, in order."""
        if kind not in _KINDS:
            raise ValueError(f"kind={kind!r} is not known; expected one of {', '.join(map(repr, _KINDS))}")
        return [t for t in self if t.kind == kind]

    def as_dict(self) -> dict[int, dict[str, sp.Expr]]:
        """{row: {kind: sum of that row's terms of that kind}}, rows 0-based, kinds present only."""
        out: dict[int, dict[str, sp.Expr]] = {}
        for t in self:
            row = out.setdefault(t.row, {})
            row[t.kind] = row.get(t.kind, sp.Integer(0)) + t.expr
        return out

    def _repr_markdown_(self) -> str:
        from .printing import latex

        lines = ["| equation | term | kind |", "|---|---|---|"]
        for t in self:
            lines.append(f"| $\\tau_{{{t.row + 1}}}$ | ${latex(t.expr)}$ | {t.kind} |")
        if not self:
            lines.append("| - | $0$ | - |")
        return "\n".join(lines)

    def __repr__(self) -> str:
        return "TermTable([\n" + "".join(f"  {t!r},\n" for t in self) + "])"


def _classify(e_plain, co: _core.Coords, i: int, allow_accelerations: bool) -> list[Term]:
    terms = []
    gens = co.dqs + co.ddqs
    acc, vel = set(co.ddqs), set(co.dqs)
    for mono, coeff in _core.coefficient_parts(e_plain, gens).items():
        powers, other = _core.degree_in(mono, gens)
        n_acc = sum(p for s, p in powers.items() if s in acc)
        n_vel = sum(p for s, p in powers.items() if s in vel)
        hidden = sp.Mul(*other).free_symbols  # rates inside a function, e.g. sign(dtheta1)
        if hidden:
            kind = OTHER
        elif n_acc == 1 and n_vel == 0:
            kind = MASS_MATRIX
        elif n_acc == 0 and n_vel == 2:
            kind = CENTRIPETAL if len(powers) == 1 else CORIOLIS
        elif n_acc == 0 and n_vel == 0:
            kind = GRAVITY
        else:
            kind = OTHER
        if not allow_accelerations and (n_acc or hidden & acc):
            raise ValueError(
                f"c[{i}] contains the acceleration term {co.user(coeff * mono)}; c depends on q and dq only "
                "(use classify_terms for a whole equation of motion)"
            )
        terms.append(Term(i, kind, co.user(mono), co.user(coeff)))
    order = {k: r for r, k in enumerate(_KINDS)}
    terms.sort(key=lambda t: order[t.kind])
    return terms


def velocity_product_terms(c, q, dq=None) -> TermTable:
    """c(theta, dtheta) term by term: centripetal (dtheta_j^2) or Coriolis (dtheta_j dtheta_k, j != k).

    Parameters
    ----------
    c : (n, 1) sympy Matrix or sequence of n expressions, quadratic in dq.
    q, dq : coordinates and rates.

    Returns
    -------
    TermTable
        One Term per (row, velocity monomial), with its coefficient; a term that is not a velocity product
        (not of degree 2 in dq) is labelled "other" (a gravity-like term with no rate is labelled "gravity").

    Identities (tested)
    -------------------
    The terms add up to c: expand(sum of t.expr over row i - c_i) == 0.

    Examples
    --------
    Exercise 1(f): c = (2 m2 theta2 dtheta1 dtheta2, -m2 theta2 dtheta1^2)

    >>> from robodyn.symbolic import theta1, theta2, dtheta1, dtheta2, m2
    >>> table = velocity_product_terms([2*m2*theta2*dtheta1*dtheta2, -m2*theta2*dtheta1**2], (theta1, theta2))
    >>> [(t.row, t.kind, t.factor) for t in table]
    [(0, 'Coriolis', dtheta1*dtheta2), (1, 'centripetal', dtheta1**2)]
    """
    return _term_table("c", c, _core.resolve(q, dq), allow_accelerations=False)


def classify_terms(tau, q, dq=None, ddq=None) -> TermTable:
    """Each term of tau = M ddtheta + c + g, labelled mass matrix, Coriolis, centripetal or gravity.

    What Exercise 1(e) and (f) ask: a term with an acceleration ddtheta_j is a mass-matrix term, dtheta_j^2 a
    centripetal term, dtheta_j dtheta_k (j != k) a Coriolis term, and a term with neither rates nor
    accelerations a gravity term. Anything else (a rate times an acceleration, a term linear in a rate) is
    "other".

    Parameters
    ----------
    tau : (n, 1) sympy Matrix or sequence of n expressions.
    q, dq, ddq : coordinates, rates and accelerations.

    Returns
    -------
    TermTable, one Term per (row, monomial), sorted by kind within each row.

    Identities (tested)
    -------------------
    The terms add up to tau; the mass-matrix coefficients are the entries of M, the velocity-product ones
    those of c and the gravity ones g, as returned by :func:`robodyn.symbolic.decompose`.

    Examples
    --------
    Exercise 1(e):

    >>> from robodyn.symbolic import theta1, theta2, dtheta1, m2
    >>> tau = euler_lagrange(m2 * theta2**2 * dtheta1**2 / 2, (theta1, theta2))
    >>> kinds = classify_terms(tau, (theta1, theta2)).as_dict()
    >>> kinds[0]
    {'mass matrix': ddtheta1*m2*theta2**2, 'Coriolis': 2*dtheta1*dtheta2*m2*theta2}
    >>> kinds[1]
    {'centripetal': -dtheta1**2*m2*theta2}
    """
    return _term_table("tau", tau, _core.resolve(q, dq, ddq), allow_accelerations=True)


def _term_table(name, exprs, co, allow_accelerations: bool) -> TermTable:
    """The classified terms of each row of the column `exprs` (checked as the argument `name`)."""
    exprs = _core.column(name, exprs, co.n)
    co.check_uses(name, exprs, allow_accelerations=allow_accelerations)
    plain = co.plain(exprs)
    table = TermTable()
    for i in range(co.n):
        table.extend(_classify(plain[i], co, i, allow_accelerations=allow_accelerations))
    return table
