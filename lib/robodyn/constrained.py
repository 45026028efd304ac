"""Constrained dynamics (MR section 8.7): Pfaffian constraints A(theta) dtheta = 0 and their forces A^T lambda.

tau = M(theta) ddtheta + h(theta, dtheta) + A^T(theta) lambda, with A ddtheta + Adot dtheta = 0. The
constraint forces do no work (A dtheta = 0), so only the projected torque P tau moves the robot, where
P = I - A^T (A M^-1 A^T)^-1 A M^-1 has rank n - k.
"""

from __future__ import annotations

import numpy as np

from . import _checks
from .chain import OpenChain
from .inverse import _rnea
from .terms import _crba

__all__ = ["constraint_projector", "constrained_forward_dynamics", "constrained_inverse_dynamics",
           "constraint_bias"]

# Step of the central difference that gives Adot dtheta when no function for it is supplied.
ADOT_STEP = 1e-6


def _eval_A(A_con, theta: np.ndarray, n: int) -> np.ndarray:
    """A(theta) for a single theta (n,), as a (k, n) array with k <= n independent rows."""
    A = A_con(theta) if callable(A_con) else A_con
    A = _checks.as_array("A_con", A)
    if A.ndim == 1:
        A = A[None, :]
    if A.ndim != 2 or A.shape[1] != n or A.shape[0] > n:
        raise ValueError(f"A_con gives shape {A.shape}, expected (k, {n}) with k <= {n}: one row per constraint")
    _checks.finite("A_con", A)
    return A


def constraint_bias(A_con, theta, dtheta, Adot_dtheta=None) -> np.ndarray:
    """Adot(theta, dtheta) dtheta, from Adot_dtheta(theta, dtheta) if given, else a central difference along dtheta.

    d/dt [A(theta(t))] dtheta = (A(theta + e dtheta) - A(theta - e dtheta)) dtheta / (2 e) up to O(e^2);
    a constant A gives zero.
    """
    theta = np.asarray(theta, float)
    dtheta = np.asarray(dtheta, float)
    n = theta.shape[-1]
    if Adot_dtheta is not None:
        out = _checks.as_array("Adot_dtheta", Adot_dtheta(theta, dtheta) if callable(Adot_dtheta) else Adot_dtheta)
        return _checks.finite("Adot_dtheta", np.atleast_1d(out))
    if not callable(A_con):
        return np.zeros(_eval_A(A_con, theta, n).shape[0])
    e = ADOT_STEP / max(1.0, float(np.max(np.abs(dtheta))))
    Ap = _eval_A(A_con, theta + e * dtheta, n)
    Am = _eval_A(A_con, theta - e * dtheta, n)
    return (Ap - Am) @ dtheta / (2 * e)


def _per_state(chain, f, **named):
    """Apply f(single states...) over any batch dimensions (A(theta) is a function of one configuration)."""
    batch, arrays = _checks.states(chain.n, **named)
    flat = [a.reshape(-1, chain.n) for a in arrays]
    outs = [f(*(a[b] for a in flat)) for b in range(flat[0].shape[0])]
    if isinstance(outs[0], tuple):
        return tuple(_stack(batch, [o[i] for o in outs]) for i in range(len(outs[0])))
    return _stack(batch, outs)


def _stack(batch, items):
    a = np.stack(items)
    return a.reshape(batch + a.shape[1:])


def _projector(M, A):
    Minv_AT = np.linalg.solve(M, A.T)
    S = A @ Minv_AT
    if np.linalg.cond(S) > 1e12:
        raise ValueError("the constraints are not independent at this configuration (A M^-1 A^T is singular): "
                         "remove the redundant rows of A_con")
    return np.eye(M.shape[0]) - A.T @ np.linalg.solve(S, Minv_AT.T)  # A M^-1 = (M^-1 A^T)^T, M symmetric


def constraint_projector(chain: OpenChain, theta, A_con) -> np.ndarray:
    """P(theta) = I - A^T (A M^-1 A^T)^-1 A M^-1 (MR eq. 8.100), (n, n) of rank n - k; P A^T = 0.

    A_con is the constraint matrix A(theta) (k, n), or a function theta -> A(theta).
    """
    n = chain.n

    def one(th):
        return _projector(_crba(chain, th[None])[0], _eval_A(A_con, th, n))

    return _per_state(chain, one, theta=theta)


def constrained_forward_dynamics(chain: OpenChain, theta, dtheta, tau, A_con, Adot_dtheta=None, g=None):
    """(ddtheta, lam) solving [[M, A^T], [A, 0]] [ddtheta; lam] = [tau - h; -Adot dtheta] (MR eq. 8.98).

    The accelerations keep A ddtheta + Adot dtheta = 0, so the constraint stays satisfied; lam (k,) are the
    Lagrange multipliers, the constraint forces being A^T lam. Adot_dtheta is a function (theta, dtheta) ->
    Adot dtheta, or None for a central difference of A_con along dtheta.
    """
    n = chain.n
    gvec = _checks.gravity(g, chain.gravity)

    def one(th, dth, tq):
        A = _eval_A(A_con, th, n)
        k = A.shape[0]
        M = _crba(chain, th[None])[0]
        h = _rnea(chain, th[None], dth[None], np.zeros((1, n)), gvec, None)[0]
        K = np.block([[M, A.T], [A, np.zeros((k, k))]])
        rhs = np.concatenate([tq - h, -constraint_bias(A_con, th, dth, Adot_dtheta)])
        if np.linalg.cond(K) > 1e12:
            raise ValueError("the constraints are not independent at this configuration: remove the redundant "
                             "rows of A_con")
        sol = np.linalg.solve(K, rhs)
        return sol[:n], sol[n:]

    return _per_state(chain, one, theta=theta, dtheta=dtheta, tau=tau)


def constrained_inverse_dynamics(chain: OpenChain, theta, dtheta, ddtheta, A_con, g=None) -> np.ndarray:
    """P tau = P (M ddtheta + h): the motion-producing part of the torque (MR eq. 8.101).

    Any torque A^T lam may be added without changing the motion: it is absorbed by the constraints.
    """
    n = chain.n
    gvec = _checks.gravity(g, chain.gravity)

    def one(th, dth, ddth):
        M = _crba(chain, th[None])[0]
        tau = _rnea(chain, th[None], dth[None], ddth[None], gvec, None)[0]
        return _projector(M, _eval_A(A_con, th, n)) @ tau

    return _per_state(chain, one, theta=theta, dtheta=dtheta, ddtheta=ddtheta)
