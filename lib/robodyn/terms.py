"""The terms of tau = M(theta) ddtheta + c(theta, dtheta) + g(theta) + J^T(theta) F_tip, and the energies.

MR sections 8.1 and 8.4: mass matrix (composite rigid bodies, or the course's n inverse-dynamics calls),
velocity-product forces, gravity forces, end-effector forces, Christoffel symbols and the Coriolis matrix,
kinetic and potential energy. Every function accepts leading batch dimensions on its state arguments.
"""

from __future__ import annotations

import numpy as np

from . import _checks
from .chain import OpenChain
from .inverse import _rnea
from .kinematics import _pose

__all__ = [
    "mass_matrix",
    "velocity_quadratic_forces",
    "gravity_forces",
    "end_effector_forces",
    "christoffel_symbols",
    "coriolis_matrix",
    "kinetic_energy",
    "potential_energy",
    "total_energy",
]

_ZERO_G = np.zeros(3)


def _crba(chain: OpenChain, theta: np.ndarray, pose=None) -> np.ndarray:
    """Composite-rigid-body algorithm in the base frame, flat batches (B, n) -> (B, n, n). No input checks.

    With G_s,i = [Ad_{T_{0i}^-1}]^T G_i [Ad_{T_{0i}^-1}] the inertia of link i in the base frame and
    Ic_j = sum_{k >= j} G_s,k the composite inertia of links j..n, M_ij = S_i^T Ic_j S_j for i <= j.
    """
    if pose is None:
        pose = _pose(chain, theta)
    Xi, S = pose.Xi, pose.S
    Gs = np.swapaxes(Xi, -1, -2) @ chain.G_list @ Xi
    B, n = theta.shape
    Ic = (chain._L.T @ Gs.reshape(B, n, 36)).reshape(B, n, 6, 6)
    Z = (Ic @ S[..., None])[..., 0]  # Z_j = Ic_j S_j
    Mu = S @ np.swapaxes(Z, -1, -2)  # Mu_ij = S_i . Z_j, the true M_ij where i <= j
    M = np.triu(Mu) + np.swapaxes(np.triu(Mu, 1), -1, -2)
    if chain.actuators is not None:
        M = M + np.eye(chain.n) * chain.actuators.apparent_inertia
    return M


def mass_matrix(chain: OpenChain, theta, method: str = "crba") -> np.ndarray:
    """M(theta), the n x n mass matrix, with K = 1/2 dtheta^T M(theta) dtheta (MR eq. 8.12, MassMatrix).

    method="crba" (default): the composite-rigid-body algorithm, one pass over the links.
    method="columns": the course's route (MR section 8.5): column i is the inverse dynamics with
    ddtheta = e_i and dtheta = 0, g = 0, F_tip = 0 (n calls, done as one batched call).

    Includes the apparent rotor inertias G^2 I_rotor on the diagonal when the chain carries actuators.
    Shape (n, n), or (..., n, n) for batched theta. Identities (tested): symmetric positive definite; both
    methods agree; K from the link twists equals 1/2 dtheta^T M dtheta.
    """
    _checks.choice("method", method, ("crba", "columns"))
    batch, (th,) = _checks.states(chain.n, theta=theta)
    n = chain.n
    th = th.reshape(-1, n)
    if method == "crba":
        M = _crba(chain, th)
    else:
        B = th.shape[0]
        eye = np.eye(n)
        thr = np.repeat(th, n, axis=0)  # state b, column i at row b n + i
        dd = np.tile(eye, (B, 1))
        cols = _rnea(chain, thr, np.zeros_like(thr), dd, _ZERO_G, None)
        M = np.swapaxes(cols.reshape(B, n, n), -1, -2)
    return M.reshape(batch + (n, n))


def velocity_quadratic_forces(chain: OpenChain, theta, dtheta) -> np.ndarray:
    """c(theta, dtheta) = dtheta^T Gamma(theta) dtheta: Coriolis and centripetal terms (MR VelQuadraticForces).

    The inverse dynamics with ddtheta = 0, g = 0, F_tip = 0, rigid links only (friction is not a
    velocity-product term; see robodyn.actuation.friction_torques).
    """
    batch, (th, dth) = _checks.states(chain.n, theta=theta, dtheta=dtheta)
    n = chain.n
    th, dth = th.reshape(-1, n), dth.reshape(-1, n)
    c = _rnea(chain, th, dth, np.zeros_like(th), _ZERO_G, None, rigid=True)
    return c.reshape(batch + (n,))


def gravity_forces(chain: OpenChain, theta, g=None) -> np.ndarray:
    """g(theta) = dP/dtheta, the joint forces and torques that hold the robot still against gravity (MR GravityForces)."""
    batch, (th,) = _checks.states(chain.n, theta=theta)
    gvec = _checks.gravity(g, chain.gravity)
    n = chain.n
    th = th.reshape(-1, n)
    z = np.zeros_like(th)
    tg = _rnea(chain, th, z, z, gvec, None, rigid=True)
    return tg.reshape(batch + (n,))


def end_effector_forces(chain: OpenChain, theta, F_tip) -> np.ndarray:
    """J_b^T(theta) F_tip: the joint forces and torques that produce the end-effector wrench F_tip (MR EndEffectorForces).

    F_tip = [m; f] is expressed in the end-effector frame {n+1}.
    """
    batch, (th,) = _checks.states(chain.n, theta=theta)
    n = chain.n
    F = _checks.wrench("F_tip", F_tip, batch)
    if F is None:
        raise ValueError("F_tip is None, expected a wrench [m; f] of shape (6,)")
    th = th.reshape(-1, n)
    z = np.zeros_like(th)
    t = _rnea(chain, th, z, z, _ZERO_G, F.reshape(-1, 6), rigid=True)
    return t.reshape(batch + (n,))


def christoffel_symbols(chain: OpenChain, theta) -> np.ndarray:
    """Gamma(theta), (n, n, n): Gamma[i, j, k] = 1/2 (dM_ij/dtheta_k + dM_ik/dtheta_j - dM_jk/dtheta_i) (MR eq. 8.9).

    Computed without differentiating: c_i(theta, x) = x^T Gamma_i x is a quadratic form in x, symmetric in
    (j, k), so polarization gives Gamma_ijk = 1/2 (c_i(e_j + e_k) - c_i(e_j) - c_i(e_k)), all from one batched
    Newton-Euler call. Identities (tested): c = dtheta^T Gamma dtheta; Gamma equals the Christoffel symbols
    of M's derivatives (finite differences); Mdot - 2 C is skew-symmetric.
    """
    batch, (th,) = _checks.states(chain.n, theta=theta)
    n = chain.n
    th = th.reshape(-1, n)
    B = th.shape[0]
    eye = np.eye(n)
    jj, kk = np.triu_indices(n, 1)
    probes = np.concatenate([eye, eye[jj] + eye[kk]])  # e_j, then e_j + e_k for j < k
    P = probes.shape[0]
    c = _rnea(chain, np.repeat(th, P, axis=0), np.tile(probes, (B, 1)), np.zeros((B * P, n)), _ZERO_G, None,
              rigid=True).reshape(B, P, n)
    diag, pair = c[:, :n], c[:, n:]  # c(e_j)_i = Gamma_ijj; c(e_j + e_k)_i = Gamma_ijj + Gamma_ikk + 2 Gamma_ijk
    Gam = np.empty((B, n, n, n))
    d = np.arange(n)
    Gam[:, :, d, d] = np.swapaxes(diag, 1, 2)
    off = np.swapaxes(0.5 * (pair - diag[:, jj] - diag[:, kk]), 1, 2)
    Gam[:, :, jj, kk] = off
    Gam[:, :, kk, jj] = off
    return Gam.reshape(batch + (n, n, n))


def coriolis_matrix(chain: OpenChain, theta, dtheta) -> np.ndarray:
    """C(theta, dtheta) with C_ij = sum_k Gamma_ijk dtheta_k, so c = C dtheta and Mdot - 2C is skew-symmetric (MR eq. 8.10)."""
    batch, (th, dth) = _checks.states(chain.n, theta=theta, dtheta=dtheta)
    Gam = christoffel_symbols(chain, th)
    return np.einsum("...ijk,...k->...ij", Gam, dth)


def kinetic_energy(chain: OpenChain, theta, dtheta) -> np.ndarray:
    """K = sum_i 1/2 V_i^T G_i V_i over the link twists (MR eq. 8.43), plus 1/2 G^2 I_rotor dtheta^2 for geared rotors.

    Computed from the link twists, not from M, so that K = 1/2 dtheta^T M dtheta is a test of both.
    """
    batch, (th, dth) = _checks.states(chain.n, theta=theta, dtheta=dtheta)
    n = chain.n
    th, dth = th.reshape(-1, n), dth.reshape(-1, n)
    pose = _pose(chain, th)
    V = chain._L @ (pose.S * dth[..., None])
    Vb = (pose.Xi @ V[..., None])[..., 0]
    K = 0.5 * np.einsum("bni,nij,bnj->b", Vb, chain.G_list, Vb)
    if chain.actuators is not None:
        K = K + 0.5 * np.sum(chain.actuators.apparent_inertia * dth**2, axis=-1)
    return K.reshape(batch)


def potential_energy(chain: OpenChain, theta, g=None) -> np.ndarray:
    """P = -sum_i m_i g . r_i, with r_i the centre of mass of link i in the base frame (zero at r = 0)."""
    batch, (th,) = _checks.states(chain.n, theta=theta)
    gvec = _checks.gravity(g, chain.gravity)
    n = chain.n
    th = th.reshape(-1, n)
    pose = _pose(chain, th)
    r = (pose.R[:, :n] @ chain.com[:, :, None])[..., 0] + pose.p[:, :n]
    P = -np.einsum("n,bni,i->b", chain.mass, r, gvec)
    return P.reshape(batch)


def total_energy(chain: OpenChain, theta, dtheta, g=None) -> np.ndarray:
    """K + P, conserved by the unactuated, frictionless chain."""
    return kinetic_energy(chain, theta, dtheta) + potential_energy(chain, theta, g)
