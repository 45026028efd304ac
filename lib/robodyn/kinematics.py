"""Forward kinematics and Jacobians of an OpenChain, and the space-frame kernel the dynamics share.

MR chapters 4 and 5: the product of exponentials T_{0i}(theta) = e^{[S_1] theta_1} ... e^{[S_i] theta_i} M_i,
the space Jacobian (its columns are the screw axes S_i(theta) at the current configuration), the body
Jacobian J_b = [Ad_{T_{0,n+1}^-1}] J_s, and the linear-velocity Jacobian of a point on a link.

The dynamics algorithms (inverse.py, terms.py, forward.py) run in the base frame on the quantities computed
here: every link's pose, the current screw axes and the spatial twists V_s,i = sum_{j <= i} S_j dtheta_j.
Written this way the Newton-Euler recursions become cumulative sums over the links, which numpy evaluates
for all links and all states at once. rnea_trace keeps MR's link-frame recursion, step by step.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from . import _checks
from .chain import OpenChain
from .spatial import _adjoints, _homogeneous, _skew

__all__ = [
    "link_frames",
    "end_effector_frame",
    "space_screw_axes",
    "space_jacobian",
    "body_jacobian",
    "point_jacobian",
    "point_jacobian_dot_dtheta",
    "body_jacobian_dot_dtheta",
]


def _cross(a, b):
    """a x b on the last axis, as [a] b (two numpy calls fewer than np.cross on small batched arrays)."""
    return (_skew(a) @ b[..., None])[..., 0]


class _Pose(NamedTuple):
    """The configuration-dependent kinematics of flat batches (B states, n joints)."""

    R: np.ndarray  # (B, n + 1, 3, 3) rotation of T_{0i}, i = 1..n + 1 (links, then the end effector)
    p: np.ndarray  # (B, n + 1, 3)    position of T_{0i}
    X: np.ndarray  # (B, n, 6, 6)     [Ad_{T_{0i}}], link frame -> base frame, for the links
    Xi: np.ndarray  # (B, n, 6, 6)    [Ad_{T_{0i}^-1}], base frame -> link frame
    S: np.ndarray  # (B, n, 6)        screw axes S_i(theta) = [Ad_{T_{0i}}] A_i in the base frame


def _pose(chain: OpenChain, theta: np.ndarray) -> _Pose:
    """Link poses, their adjoints and the current screw axes for theta of shape (B, n). No input checks."""
    n = theta.shape[1]
    E = chain._exp_S(theta)
    for i in range(1, n):  # E_i <- e^{[S_1] theta_1} ... e^{[S_i] theta_i}
        E[:, i] = E[:, i - 1] @ E[:, i]
    T = np.concatenate([E, E[:, -1:]], axis=1) @ chain._M_home4  # T_{0i} = P_i M_i; the end effector P_n M_{n+1}
    R, p = T[..., :3, :3], T[..., :3, 3]
    X, Xi = _adjoints(R[:, :n], p[:, :n])
    S = (X @ chain.A[:, :, None])[..., 0]
    return _Pose(R, p, X, Xi, S)


def _to_body(R, p, X):
    """Twists X expressed in the base frame -> in the frame (R, p): [Ad_{T^-1}] X = (R^T w, R^T (v - p x w))."""
    w, v = X[..., :3], X[..., 3:]
    Rt = np.swapaxes(R, -1, -2)
    return np.concatenate([(Rt @ w[..., None])[..., 0], (Rt @ (v - _cross(p, w))[..., None])[..., 0]], axis=-1)


def _wrench_to_space(R, p, F):
    """Wrenches F expressed in the frame (R, p) -> in the base frame: [Ad_{T^-1}]^T F = (R m + p x R f, R f)."""
    Rm = (R @ F[..., :3, None])[..., 0]
    Rf = (R @ F[..., 3:, None])[..., 0]
    return np.concatenate([Rm + _cross(p, Rf), Rf], axis=-1)


def _twists(S: np.ndarray, dtheta: np.ndarray):
    """Spatial twists V_i = sum_{j <= i} S_j dtheta_j and velocity-product accelerations [ad_{V_i}] S_i dtheta_i."""
    V = np.cumsum(S * dtheta[..., None], axis=1)
    w, v = V[..., :3], V[..., 3:]
    Sw, Sv = S[..., :3], S[..., 3:]
    cor = np.concatenate([_cross(w, Sw), _cross(v, Sw) + _cross(w, Sv)], axis=-1) * dtheta[..., None]
    return V, cor


def _flat(chain, theta):
    batch, (theta,) = _checks.states(chain.n, theta=theta)
    return batch, theta.reshape(-1, chain.n)


def link_frames(chain: OpenChain, theta) -> np.ndarray:
    """T_{0i}(theta) for i = 0 (the base, identity), 1..n (link frames) and n + 1 (the end effector).

    Shape (..., n + 2, 4, 4). T_{0i} = e^{[S_1] theta_1} ... e^{[S_i] theta_i} M_i (MR eq. 4.14).
    """
    batch, th = _flat(chain, theta)
    pose = _pose(chain, th)
    T = _homogeneous(pose.R, pose.p)
    T = np.concatenate([np.broadcast_to(np.eye(4), (th.shape[0], 1, 4, 4)), T], axis=1)
    return T.reshape(batch + T.shape[1:])


def end_effector_frame(chain: OpenChain, theta) -> np.ndarray:
    """T_{0,n+1}(theta), the end-effector pose (MR FKinSpace)."""
    return link_frames(chain, theta)[..., -1, :, :]


def space_screw_axes(chain: OpenChain, theta) -> np.ndarray:
    """S_i(theta) = [Ad_{e^{[S_1] theta_1} ... e^{[S_{i-1}] theta_{i-1}}}] S_i, as columns: (..., 6, n)."""
    batch, th = _flat(chain, theta)
    S = np.swapaxes(_pose(chain, th).S, -1, -2)
    return S.reshape(batch + S.shape[1:])


def space_jacobian(chain: OpenChain, theta) -> np.ndarray:
    """J_s(theta), with V_s = J_s dtheta the end effector's spatial twist (MR eq. 5.11, JacobianSpace): (..., 6, n)."""
    return space_screw_axes(chain, theta)


def body_jacobian(chain: OpenChain, theta) -> np.ndarray:
    """J_b(theta) = [Ad_{T_{0,n+1}^-1}] J_s, with V_b = J_b dtheta the twist in the end-effector frame (MR eq. 5.18)."""
    batch, th = _flat(chain, theta)
    pose = _pose(chain, th)
    J = _to_body(pose.R[:, -1:], pose.p[:, -1:], pose.S)  # (B, n, 6)
    J = np.swapaxes(J, -1, -2)
    return J.reshape(batch + J.shape[1:])


def _link_index(chain: OpenChain, link) -> int:
    """Link number 1..n, or None / n + 1 for the end-effector frame, as an index into _Pose.R (0-based)."""
    if link is None:
        return chain.n
    if isinstance(link, (bool, np.bool_)) or not isinstance(link, (int, np.integer)) or not 1 <= link <= chain.n + 1:
        raise ValueError(
            f"link = {link!r}: expected a link number 1..{chain.n}, or {chain.n + 1} / None for the end-effector frame"
        )
    return int(link) - 1


def _point(point) -> np.ndarray:
    return np.zeros(3) if point is None else _checks.fixed("point", point, (3,), "a point (x, y, z) in the link frame")


def _point_world(pose: _Pose, k: int, point: np.ndarray) -> np.ndarray:
    return (pose.R[:, k] @ point) + pose.p[:, k]


def point_jacobian(chain: OpenChain, theta, link=None, point=None) -> np.ndarray:
    """J_p(theta), with pdot = J_p dtheta the velocity of a point fixed on a link, in base-frame coordinates: (..., 3, n).

    link is 1..n, or None (or n + 1) for the end-effector frame; point is given in that frame's coordinates
    (default its origin). Column j is v_j + w_j x p for the joints j that move the link (S_j = (w_j, v_j)
    at theta, p the point in the base frame), and zero for the joints beyond it. For a planar arm in the
    x-y plane, rows 0 and 1 are the Jacobian of (x, y).
    """
    k = _link_index(chain, link)
    pt = _point(point)
    batch, th = _flat(chain, theta)
    pose = _pose(chain, th)
    pw = _point_world(pose, k, pt)  # (B, 3)
    S = pose.S
    J = S[..., 3:] + _cross(S[..., :3], pw[:, None, :])  # (B, n, 3)
    J[:, min(k + 1, chain.n):] = 0.0  # joints beyond link k do not move it (the end effector moves with link n)
    J = np.swapaxes(J, -1, -2)
    return J.reshape(batch + J.shape[1:])


def point_jacobian_dot_dtheta(chain: OpenChain, theta, dtheta, link=None, point=None) -> np.ndarray:
    """Jdot_p dtheta: the point's acceleration in base-frame coordinates when ddtheta = 0, (..., 3).

    So that pddot = J_p ddtheta + Jdot_p dtheta. Computed exactly from the spatial twist (w, v) and spatial
    acceleration (dw, dv) of the link: pddot = dv + dw x p + w x (v + w x p).
    """
    k = _link_index(chain, link)
    kv = min(k, chain.n - 1)  # the end effector moves with link n
    pt = _point(point)
    batch, (th, dth) = _checks.states(chain.n, theta=theta, dtheta=dtheta)
    th, dth = th.reshape(-1, chain.n), dth.reshape(-1, chain.n)
    pose = _pose(chain, th)
    V, cor = _twists(pose.S, dth)
    dV = np.cumsum(cor, axis=1)
    pw = _point_world(pose, k, pt)
    w, v = V[:, kv, :3], V[:, kv, 3:]
    dw, dv = dV[:, kv, :3], dV[:, kv, 3:]
    a = dv + _cross(dw, pw) + _cross(w, v + _cross(w, pw))
    return a.reshape(batch + (3,))


def body_jacobian_dot_dtheta(chain: OpenChain, theta, dtheta) -> np.ndarray:
    """Jdot_b dtheta: the end effector's body acceleration when ddtheta = 0, (..., 6), so dV_b = J_b ddtheta + Jdot_b dtheta."""
    batch, (th, dth) = _checks.states(chain.n, theta=theta, dtheta=dtheta)
    th, dth = th.reshape(-1, chain.n), dth.reshape(-1, chain.n)
    pose = _pose(chain, th)
    _, cor = _twists(pose.S, dth)
    dVs = np.sum(cor, axis=1)  # spatial acceleration of the last link
    a = _to_body(pose.R[:, -1], pose.p[:, -1], dVs)
    return a.reshape(batch + (6,))
