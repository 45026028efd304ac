"""The task-space mass matrix Lambda = J^-T M J^-1 (MR section 8.6), e.g. at a point of a planar chain."""

from __future__ import annotations

import sympy as sp

from . import _core

__all__ = ["task_space_mass_matrix"]


def _small_simplify(e: sp.Expr) -> sp.Expr:
    """Readable form of a small rational-trigonometric entry: cancel, then trigsimp, then factor."""
    e = sp.cancel(sp.together(e))
    if e.has(sp.sin, sp.cos):
        e = sp.trigsimp(e)
    return sp.factor(e) if e.is_rational_function() else e


def task_space_mass_matrix(M, J, at=None) -> sp.Matrix:
    """Lambda(theta) = J^-T M J^-1: the apparent mass at a point, for J square (else (J M^-1 J^T)^-1).

    MR equation (8.87) and Exercise 10: with J the Jacobian of the point (point_jacobian), a force F applied
    there gives that point the acceleration a with F = Lambda a (at rest, ignoring gravity).

    Parameters
    ----------
    M : (n, n) sympy Matrix, the joint-space mass matrix.
    J : (k, n) sympy Matrix, k <= n, full row rank, (dx/dt, dy/dt, ...) = J dtheta.
    at : dict, optional
        Substitutions made in M and J before inverting, e.g. {theta1: 0} (Exercise 10); inverting the
        specialised matrices keeps the result small.

    Returns
    -------
    (k, k) sympy Matrix, each entry cancelled and factored (trigsimp where sines and cosines remain).

    Identities (tested)
    -------------------
    Symmetric; J^T Lambda J = M when J is square; for the RP arm at theta1 = 0 and the centre of mass of
    link 2, Lambda = diag(m2, (I1 + I2 + m1 L1^2 + m2 theta2^2) / theta2^2).

    Examples
    --------
    >>> from robodyn.symbolic import rp_arm, mass_matrix, point_jacobian, theta1
    >>> arm = rp_arm()
    >>> task_space_mass_matrix(mass_matrix(arm), point_jacobian(arm, 2, "com"), at={theta1: 0})
    Matrix([
    [m2,                                        0],
    [ 0, (I1 + I2 + L1**2*m1 + m2*theta2**2)/theta2**2]])
    """
    M = _core.matrix("M", M)
    if M.shape[0] != M.shape[1]:
        raise ValueError(f"M has shape {M.shape}, expected a square mass matrix")
    n = M.shape[0]
    J = _core.matrix("J", J)
    if J.shape[1] != n or J.shape[0] > n:
        raise ValueError(
            f"J has shape {J.shape}, expected (k, {n}) with k <= {n} to match M of shape {M.shape}"
        )
    if at:
        if not isinstance(at, dict):
            raise ValueError(f"at is a {type(at).__name__}, expected a dict such as {{theta1: 0}}")
        M, J = M.subs(at), J.subs(at)
    k = J.shape[0]
    if k == n:
        det = _small_simplify(J.det())
        if det == 0:
            raise ValueError("J is singular for every theta (det J = 0); Lambda does not exist")
        Jinv = J.adjugate() / det
        Lam = Jinv.T * M * Jinv
    else:
        Lam = (J * M.inv() * J.T).inv()
    Lam = Lam.applyfunc(_small_simplify)
    for i in range(k):
        for j in range(i + 1, k):
            Lam[j, i] = Lam[i, j]
    return Lam
