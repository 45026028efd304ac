"""Task-space dynamics (MR section 8.6): the dynamics seen at the end effector, or at any task point.

With a task velocity V = J(theta) dtheta and acceleration dV = J ddtheta + Jdot dtheta, the joint-space
equation tau = M ddtheta + h becomes the task-space equation F = Lambda(theta) dV + eta(theta, dtheta), with
tau = J^T F when J is square and invertible. For any full-row-rank J (k x n, k <= n) the same formulas hold
with the dynamically consistent form Lambda = (J M^-1 J^T)^-1, eta = Lambda (J M^-1 h - Jdot dtheta),
which reduce to the course's Lambda = J^-T M J^-1 and eta = J^-T h - Lambda Jdot J^-1 V when J is square.
"""

from __future__ import annotations

import numpy as np

from . import _checks
from .chain import OpenChain
from .inverse import _rnea
from .kinematics import body_jacobian, body_jacobian_dot_dtheta
from .terms import _crba

__all__ = ["task_space_mass_matrix", "task_space_bias", "task_space_wrench", "SINGULAR_RCOND"]

# J is treated as singular when its smallest singular value is below this fraction of its largest.
SINGULAR_RCOND = 1e-9


def _task_jacobian(chain: OpenChain, theta: np.ndarray, J, batch) -> np.ndarray:
    n = chain.n
    if J is None:
        return body_jacobian(chain, theta)
    Ja = _checks.as_array("J", J)
    if Ja.ndim < 2 or Ja.shape[-1] != n or Ja.shape[-2] > n:
        raise ValueError(f"J has shape {_checks._shape_str(Ja.shape)}, expected (k, {n}) with k <= {n}: "
                         f"a task Jacobian with one column per joint and at most {n} rows")
    _checks.finite("J", Ja)
    try:
        return np.broadcast_to(Ja, batch + Ja.shape[-2:])
    except ValueError:
        raise ValueError(f"J has batch shape {Ja.shape[:-2]}, which does not match theta's {batch}") from None


def _check_rank(J: np.ndarray, default: bool) -> None:
    k, n = J.shape[-2:]
    sv = np.linalg.svd(J, compute_uv=False)
    small = k > n or np.any(sv[..., -1] <= SINGULAR_RCOND * np.maximum(sv[..., 0], 1e-300))
    if small:
        what = ("the end-effector body Jacobian (6 x n) is not full row rank: "
                f"a {n}-joint chain cannot move its end effector in all 6 directions; pass J= a task Jacobian "
                "with at most n independent rows (for a planar arm, rows 0 and 1 of point_jacobian)"
                if default and k > n else
                "J is singular (or not full row rank) at this configuration: the task-space mass matrix "
                "Lambda = (J M^-1 J^T)^-1 does not exist here (the end effector cannot be accelerated in some "
                "task direction); move away from the singularity")
        raise ValueError(what)


def task_space_mass_matrix(chain: OpenChain, theta, J=None) -> np.ndarray:
    """Lambda(theta) = (J M^-1 J^T)^-1, the task-space mass matrix (MR eq. 8.90); = J^-T M J^-1 when J is square.

    J is a full-row-rank task Jacobian (k x n, or batched), for example rows 0 and 1 of
    point_jacobian(chain, theta) for a planar arm's end-effector point; the default is the end effector's
    body Jacobian J_b (6 x n), which needs n >= 6. Raises ValueError at singular configurations.
    Shape (k, k), or (..., k, k). Identity (tested): J^T (Lambda dV + eta) = M ddtheta + h for square J.
    """
    batch, (th,) = _checks.states(chain.n, theta=theta)
    Jb = _task_jacobian(chain, th, J, batch)
    _check_rank(Jb, default=J is None)
    M = _crba(chain, th.reshape(-1, chain.n)).reshape(batch + (chain.n, chain.n))
    MinvJT = np.linalg.solve(M, np.swapaxes(Jb, -1, -2))
    return np.linalg.inv(Jb @ MinvJT)


def task_space_bias(chain: OpenChain, theta, dtheta, J=None, Jdot_dtheta=None, g=None) -> np.ndarray:
    """eta(theta, dtheta) = Lambda (J M^-1 h - Jdot dtheta), with h = c + g (MR eq. 8.91 for square J).

    With the default J (the body Jacobian) Jdot dtheta is computed exactly; with your own J, also pass
    Jdot_dtheta (for a point on a planar arm: point_jacobian_dot_dtheta(...)[:2]). Shape (k,) or (..., k).
    """
    batch, (th, dth) = _checks.states(chain.n, theta=theta, dtheta=dtheta)
    gvec = _checks.gravity(g, chain.gravity)
    Jb = _task_jacobian(chain, th, J, batch)
    _check_rank(Jb, default=J is None)
    k = Jb.shape[-2]
    if J is None:
        Jd = body_jacobian_dot_dtheta(chain, th, dth)
    else:
        if Jdot_dtheta is None:
            raise ValueError("Jdot_dtheta is needed with your own J: pass the task acceleration at ddtheta = 0 "
                             "(for a point, point_jacobian_dot_dtheta(chain, theta, dtheta, link, point))")
        Jd = np.broadcast_to(_checks.trailing("Jdot_dtheta", Jdot_dtheta, (k,)), batch + (k,))
    n = chain.n
    tf, dtf = th.reshape(-1, n), dth.reshape(-1, n)
    h = _rnea(chain, tf, dtf, np.zeros_like(tf), gvec, None).reshape(batch + (n,))
    M = _crba(chain, tf).reshape(batch + (n, n))
    MinvJT = np.linalg.solve(M, np.swapaxes(Jb, -1, -2))
    Lam = np.linalg.inv(Jb @ MinvJT)
    rhs = (np.swapaxes(MinvJT, -1, -2) @ h[..., None])[..., 0] - Jd
    return (Lam @ rhs[..., None])[..., 0]


def task_space_wrench(chain: OpenChain, theta, dtheta, dV, J=None, Jdot_dtheta=None, g=None) -> np.ndarray:
    """F = Lambda(theta) dV + eta(theta, dtheta): the task force (wrench) that produces the task acceleration dV."""
    Lam = task_space_mass_matrix(chain, theta, J)
    eta = task_space_bias(chain, theta, dtheta, J, Jdot_dtheta, g)
    k = Lam.shape[-1]
    dV = _checks.trailing("dV", dV, (k,))
    return (Lam @ dV[..., None])[..., 0] + eta
