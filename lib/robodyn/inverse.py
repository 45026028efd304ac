"""Inverse dynamics by the recursive Newton-Euler algorithm (MR section 8.3.2, InverseDynamics).

tau = M(theta) ddtheta + c(theta, dtheta) + g(theta) + J^T(theta) F_tip (+ actuator terms, if any).

Forward iterations (i = 1..n), in the link frames:
    T_{i,i-1} = exp(-[A_i] theta_i) M_{i-1,i}^-1
    V_i  = [Ad_{T_{i,i-1}}] V_{i-1} + A_i dtheta_i
    dV_i = [Ad_{T_{i,i-1}}] dV_{i-1} + [ad_{V_i}] A_i dtheta_i + A_i ddtheta_i
Backward iterations (i = n..1), with F_{n+1} = F_tip:
    F_i   = [Ad_{T_{i+1,i}}]^T F_{i+1} + G_i dV_i - [ad_{V_i}]^T G_i V_i
    tau_i = F_i^T A_i
Gravity enters as a base acceleration dV_0 = (0, -g), so the links feel it without an explicit force term.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from . import _checks, _soa
from .chain import OpenChain
from .kinematics import _pose, _wrench_to_space
from .spatial import _ad

__all__ = ["inverse_dynamics", "rnea_trace", "RneaTrace"]


class RneaTrace(NamedTuple):
    """Every intermediate of one Newton-Euler pass, link i at index i (index 0 is the base {0}).

    T  : (..., n + 2, 4, 4)  T[i] = T_{i,i-1} for i = 1..n + 1 (T[n + 1] = T_{n+1,n}, the fixed end-effector
                             offset); T[0] is the identity.
    A  : (n + 1, 6)          A[i] = A_i, joint i's screw axis in frame {i} (A[0] is zero).
    V  : (..., n + 1, 6)     V[i] = V_i, the twist of link i in {i}; V[0] = 0.
    dV : (..., n + 1, 6)     dV[i] = dV_i; dV[0] = (0, 0, 0, -g).
    F  : (..., n + 2, 6)     F[i] = F_i, the wrench on link i from link i - 1, in {i}; F[n + 1] = F_tip.
    tau: (..., n)            the joint forces and torques.
    """

    T: np.ndarray
    A: np.ndarray
    V: np.ndarray
    dV: np.ndarray
    F: np.ndarray
    tau: np.ndarray


def _ad_T_times(V, F):
    """[ad_V]^T F on the last axis, batched."""
    return (np.swapaxes(_ad(V), -1, -2) @ F[..., None])[..., 0]


def _forward_pass(chain: OpenChain, theta, dtheta, ddtheta, dV0):
    """Link twists and accelerations for flat batches (B, n); returns Ad (B, n, 6, 6), R, p, V, dV (B, n, 6)."""
    Adm, R, p = chain._link_adjoints(theta)
    B, n = theta.shape
    A = chain.A
    adA = chain._adA
    V = np.empty((B, n, 6))
    dV = np.empty((B, n, 6))
    Vp = np.zeros((B, 6))
    dVp = np.broadcast_to(dV0, (B, 6))
    for i in range(n):
        Ai = Adm[:, i]
        Vi = (Ai @ Vp[:, :, None])[:, :, 0] + A[i] * dtheta[:, i, None]
        # [ad_{V_i}] A_i = -[ad_{A_i}] V_i
        dVi = (Ai @ dVp[:, :, None])[:, :, 0] + A[i] * ddtheta[:, i, None] - (Vi @ adA[i].T) * dtheta[:, i, None]
        V[:, i] = Vi
        dV[:, i] = dVi
        Vp, dVp = Vi, dVi
    return Adm, R, p, V, dV


def _rnea_links(chain: OpenChain, theta, dtheta, ddtheta, gvec, F_tip):
    """MR's link-frame recursion, step by step, on flat batches (B, n); F_tip (B, 6) or None. No input checks."""
    dV0 = np.concatenate([np.zeros(3), -gvec])
    Adm, R, p, V, dV = _forward_pass(chain, theta, dtheta, ddtheta, dV0)
    B, n = theta.shape
    G = chain.G_list
    GV = np.einsum("nij,bnj->bni", G, V)
    local = np.einsum("nij,bnj->bni", G, dV) - _ad_T_times(V, GV)
    F = np.empty((B, n, 6))
    Fi = None
    if F_tip is not None:
        Fi = F_tip @ chain._Ad_tip  # [Ad_{T_{n+1,n}}]^T F_tip, row-vector form
    for i in range(n - 1, -1, -1):
        if Fi is None:
            Fi = local[:, i].copy()
        else:
            Fi = Fi + local[:, i]
        F[:, i] = Fi
        if i > 0:
            Fi = (Fi[:, None, :] @ Adm[:, i])[:, 0]  # [Ad_{T_{i,i-1}}]^T F_i as a row vector
    tau = np.einsum("bni,ni->bn", F, chain.A)
    return Adm, R, p, V, dV, F, _with_actuators(chain, tau, dtheta, ddtheta)


def _with_actuators(chain: OpenChain, tau, dtheta, ddtheta):
    """Add the rotor inertia G^2 I_rotor ddtheta and joint friction when the chain carries actuators."""
    act = chain.actuators
    if act is None:
        return tau
    return tau + act.apparent_inertia * ddtheta + act.viscous * dtheta + act.coulomb * np.sign(dtheta)


def _rnea(chain: OpenChain, theta, dtheta, ddtheta, gvec, F_tip, rigid=False):
    """Newton-Euler in the base frame on flat batches (B, n); F_tip (B, 6) in {n+1} or None. No input checks.

    With spatial twists V_i = sum_{j<=i} S_j dtheta_j and accelerations
    dV_i = dV_0 + sum_{j<=i} (S_j ddtheta_j + [ad_{V_j}] S_j dtheta_j), each link's Newton-Euler wrench is
    evaluated in its own frame (where G_i is constant) and brought to the base frame; the wrench through
    joint i is the sum of those of links i..n plus F_tip, and tau_i = S_i^T F_i. Same result as MR's
    link-frame recursion (rnea_trace), with every step vectorized over links and states.
    """
    if theta.shape[0] >= _soa.SOA_MIN_BATCH:
        tau = _soa.rnea(chain, theta, dtheta, ddtheta, gvec, F_tip)
        return tau if rigid else _with_actuators(chain, tau, dtheta, ddtheta)
    pose = _pose(chain, theta)
    S, X, Xi = pose.S, pose.X, pose.Xi
    L = chain._L  # lower-triangular ones: L @ x sums links 1..i (a cumulative sum as one matrix product)
    V = L @ (S * dtheta[..., None])
    Vb = (Xi @ V[..., None])[..., 0]
    # [ad_{V_i}] S_i dtheta_i, computed in frame {i} as -[ad_{A_i}] V_b,i dtheta_i and brought to the base frame
    cor = (X @ (chain._adA @ Vb[..., None]))[..., 0] * dtheta[..., None]
    dV = L @ (S * ddtheta[..., None] - cor) + np.concatenate([np.zeros(3), -gvec])
    dVb = (Xi @ dV[..., None])[..., 0]
    G = chain.G_list
    GV = G @ Vb[..., None]
    Wb = G @ dVb[..., None] - np.swapaxes(_ad(Vb), -1, -2) @ GV
    W = (np.swapaxes(Xi, -1, -2) @ Wb)[..., 0]
    F = L.T @ W  # the wrench through joint i: links i..n
    if F_tip is not None:
        F = F + _wrench_to_space(pose.R[:, -1], pose.p[:, -1], F_tip)[:, None, :]
    tau = (S[..., None, :] @ F[..., :, None])[..., 0, 0]
    return tau if rigid else _with_actuators(chain, tau, dtheta, ddtheta)


def inverse_dynamics(chain: OpenChain, theta, dtheta, ddtheta, g=None, F_tip=None) -> np.ndarray:
    """tau = M(theta) ddtheta + c(theta, dtheta) + g(theta) + J^T(theta) F_tip, by recursive Newton-Euler.

    MR section 8.3 (InverseDynamics). theta, dtheta, ddtheta are (n,) or (..., n) with broadcasting batch
    dimensions; g is the gravity vector (default chain.gravity); F_tip is the wrench [m; f] the end effector
    applies to the environment, expressed in the end-effector frame {n+1}, (6,) or batched.

    When the chain carries actuators, tau also includes the rotor term G^2 I_rotor ddtheta and joint friction
    b_v dtheta + b_c sgn(dtheta) (see robodyn.actuation).

    Identities (tested): tau = M ddtheta + c + g + J_b^T F_tip (+ friction); with ddtheta = 0, g = 0,
    F_tip = 0 it is c; column i of M is tau for ddtheta = e_i with dtheta = 0, g = 0.

    Example: rd.inverse_dynamics(rd.robots.mr_3link(), [0.1, 0.1, 0.1], [0.1, 0.2, 0.3], [2, 1.5, 1],
    g=[0, 0, -9.8], F_tip=[1, 1, 1, 1, 1, 1]) -> [74.69616155, -33.06766016, -3.23057314] (MR's example).
    """
    batch, (theta, dtheta, ddtheta) = _checks.states(chain.n, theta=theta, dtheta=dtheta, ddtheta=ddtheta)
    gvec = _checks.gravity(g, chain.gravity)
    F = _checks.wrench("F_tip", F_tip, batch)
    n = chain.n
    flat = lambda a: a.reshape(-1, n)  # noqa: E731
    Ff = None if F is None else F.reshape(-1, 6)
    tau = _rnea(chain, flat(theta), flat(dtheta), flat(ddtheta), gvec, Ff)
    return tau.reshape(batch + (n,))


def rnea_trace(chain: OpenChain, theta, dtheta, ddtheta, g=None, F_tip=None) -> RneaTrace:
    """The same recursion as inverse_dynamics, returning every intermediate (see RneaTrace for shapes).

    Lets a notebook show each step of MR section 8.3.2 (and Exercise 9): T_{i,i-1}, A_i, V_i, dV_i, F_i, tau.
    """
    batch, (theta, dtheta, ddtheta) = _checks.states(chain.n, theta=theta, dtheta=dtheta, ddtheta=ddtheta)
    gvec = _checks.gravity(g, chain.gravity)
    Fw = _checks.wrench("F_tip", F_tip, batch)
    n = chain.n
    flat = lambda a: a.reshape(-1, n)  # noqa: E731
    Ff = None if Fw is None else Fw.reshape(-1, 6)
    Adm, R, p, V, dV, F, tau = _rnea_links(chain, flat(theta), flat(dtheta), flat(ddtheta), gvec, Ff)
    B = R.shape[0]
    T = np.zeros((B, n + 2, 4, 4))
    T[:, 0] = np.eye(4)
    T[:, 1 : n + 1, :3, :3] = R
    T[:, 1 : n + 1, :3, 3] = p
    T[:, 1 : n + 1, 3, 3] = 1.0
    Ttip = np.eye(4)
    Ttip[:3, :3] = chain._Minv_R[n]
    Ttip[:3, 3] = chain._Minv_p[n]
    T[:, n + 1] = Ttip
    A = np.vstack([np.zeros(6), chain.A])
    Vfull = np.concatenate([np.zeros((B, 1, 6)), V], axis=1)
    dV0 = np.concatenate([np.zeros(3), -gvec])
    dVfull = np.concatenate([np.broadcast_to(dV0, (B, 1, 6)), dV], axis=1)
    Ftip = np.zeros((B, 1, 6)) if Ff is None else Ff[:, None, :]
    Ffull = np.concatenate([np.zeros((B, 1, 6)), F, Ftip], axis=1)
    shape = lambda a: a.reshape(batch + a.shape[1:])  # noqa: E731
    return RneaTrace(shape(T), A, shape(Vfull), shape(dVfull), shape(Ffull), shape(tau))
