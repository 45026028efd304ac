"""Spatial algebra in the Modern Robotics conventions (MR chapters 3 and 8).

Twists are V = [w; v], wrenches F = [m; f]. Every function accepts leading batch dimensions: a (..., 3)
array of vectors gives a (..., 3, 3) array of skew matrices, and so on.
"""

from __future__ import annotations

import numpy as np

from . import _checks

__all__ = [
    "skew",
    "unskew",
    "exp3",
    "exp6",
    "trans_inv",
    "Ad",
    "ad",
    "spatial_inertia",
    "inertia_in_frame",
    "principal_axes",
    "point_mass_inertia",
    "parallel_axis",
    "rigid_body_wrench",
    "rigid_body_acceleration",
    "kinetic_energy_of_body",
]


def skew(w) -> np.ndarray:
    """[w]: the 3 x 3 skew-symmetric matrix with [w] p = w x p (MR eq. 3.30)."""
    w = _checks.trailing("w", w, (3,))
    return _skew(w)


# Index tables: a skew matrix (or an ad matrix) is a gather of the vector's entries times fixed signs, two numpy
# operations whatever the batch shape. The algorithms call these on small arrays thousands of times, where
# the number of numpy calls, not the arithmetic, sets the speed.
_SKEW_IDX = np.array([0, 2, 1, 2, 0, 0, 1, 0, 0])
_SKEW_SIGN = np.array([0.0, -1, 1, 1, 0, -1, -1, 1, 0])
_AD_IDX = np.zeros(36, dtype=int)
_AD_SIGN = np.zeros(36)
for _r in range(3):
    for _c in range(3):
        _k = 3 * _r + _c
        for _off, _src in ((0, 0), (21, 0), (18, 3)):  # [w] top-left, [w] bottom-right, [v] bottom-left
            _pos = 6 * (_r + (3 if _off else 0)) + _c + (3 if _off == 21 else 0)
            _AD_IDX[_pos] = _SKEW_IDX[_k] + _src
            _AD_SIGN[_pos] = _SKEW_SIGN[_k]


def _skew(w: np.ndarray) -> np.ndarray:
    return (w[..., _SKEW_IDX] * _SKEW_SIGN).reshape(w.shape[:-1] + (3, 3))


def unskew(W) -> np.ndarray:
    """The vector w of a skew-symmetric matrix [w] (MR so3ToVec)."""
    W = _checks.trailing("W", W, (3, 3))
    return np.stack([W[..., 2, 1], W[..., 0, 2], W[..., 1, 0]], axis=-1)


class _ExpTable:
    """exp([X_i] t_i) for fixed screws X_i (rows of an (n, 6) array), as a product with precomputed bases.

    With phi = |w| t and u = w / |w|: R = I + sin(phi) [u] + (1 - cos(phi)) [u]^2 and
    p = t v + (1 - cos(phi)) / |w| [u] v + (t - sin(phi) / |w|) [u]^2 v, the exact se(3) exponential for any |w|
    (MR eq. 3.88 when |w| = 1). A prismatic screw (w = 0) has [u] = 0, so the same formula gives R = I, p = t v.
    The 4 x 4 matrix is linear in the coefficients (1, sin, 1 - cos, t, (1 - cos)/|w|, t - sin/|w|), so all
    joints and states are one matrix product with a per-joint (6, 16) basis.
    """

    def __init__(self, X: np.ndarray):
        n = X.shape[0]
        w, v = X[:, :3], X[:, 3:]
        wn = np.linalg.norm(w, axis=1)
        rev = wn > _checks.SCREW_TOL
        self.wn0 = np.where(rev, wn, 0.0)  # phi = 0 for prismatic joints
        self.wn = np.where(rev, wn, 1.0)
        U = _skew(w / self.wn[:, None]) * rev[:, None, None]
        U2 = U @ U
        basis = np.zeros((n, 6, 4, 4))
        basis[:, 0, :3, :3] = np.eye(3)
        basis[:, 0, 3, 3] = 1.0
        basis[:, 1, :3, :3] = U
        basis[:, 2, :3, :3] = U2
        basis[:, 3, :3, 3] = v
        basis[:, 4, :3, 3] = (U @ v[:, :, None])[..., 0]
        basis[:, 5, :3, 3] = (U2 @ v[:, :, None])[..., 0]
        self.basis = basis.reshape(n, 6, 16)

    def __call__(self, t: np.ndarray) -> np.ndarray:
        """t (B, n) -> exp([X_i] t_i) as (B, n, 4, 4)."""
        phi = t * self.wn0
        s = np.sin(phi)
        coef = np.empty(t.shape + (1, 6))
        coef[..., 0, 0] = 1.0
        coef[..., 0, 1] = s
        omc = coef[..., 0, 2]
        np.subtract(1.0, np.cos(phi), out=omc)
        coef[..., 0, 3] = t
        coef[..., 0, 4] = omc / self.wn
        coef[..., 0, 5] = t - s / self.wn
        return (coef @ self.basis).reshape(t.shape + (4, 4))


def exp3(w_theta) -> np.ndarray:
    """exp([w theta]) in SO(3) by Rodrigues' formula (MR eq. 3.51); input is the 3-vector w theta."""
    wt = _checks.trailing("w_theta", w_theta, (3,))
    S = np.concatenate([wt, np.zeros_like(wt)], axis=-1)
    return exp6(S)[..., :3, :3]


def exp6(S, theta=1.0) -> np.ndarray:
    """T = exp([S] theta) in SE(3) for a screw S = [w; v] (MR eq. 3.88, MatrixExp6 of VecTose3(S theta)).

    Exact for any |w|, as MR's MatrixExp6 is (its 3-link example has an axis with |w| = sqrt(2)).
    S is (..., 6), theta broadcasts against S's batch shape.
    """
    S = _checks.trailing("S", S, (6,), "a screw axis [w; v]")
    theta = _checks.finite("theta", _checks.as_array("theta", theta))
    batch = np.broadcast_shapes(S.shape[:-1], theta.shape)
    S = np.broadcast_to(S, batch + (6,)).reshape(-1, 6)
    theta = np.broadcast_to(theta, batch).reshape(1, -1)
    return _ExpTable(S)(theta).reshape(batch + (4, 4))


def _homogeneous(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    T = np.zeros(R.shape[:-2] + (4, 4))
    T[..., :3, :3] = R
    T[..., :3, 3] = p
    T[..., 3, 3] = 1.0
    return T


def trans_inv(T) -> np.ndarray:
    """T^-1 = [[R^T, -R^T p], [0, 1]] (MR eq. 3.64)."""
    T = _checks.trailing("T", T, (4, 4))
    return _trans_inv(T)


def _trans_inv(T: np.ndarray) -> np.ndarray:
    Rt = np.swapaxes(T[..., :3, :3], -1, -2)
    return _homogeneous(Rt, -(Rt @ T[..., :3, 3:])[..., 0])


def Ad(T) -> np.ndarray:
    """[Ad_T] = [[R, 0], [[p] R, R]]: maps twists in {b} to twists in {a} for T = T_ab (MR def. 3.20)."""
    T = _checks.trailing("T", T, (4, 4), "a homogeneous transform")
    return _Ad(T)


def _Ad(T: np.ndarray) -> np.ndarray:
    R = T[..., :3, :3]
    out = np.zeros(T.shape[:-2] + (6, 6))
    out[..., :3, :3] = R
    out[..., 3:, 3:] = R
    out[..., 3:, :3] = _skew(T[..., :3, 3]) @ R
    return out


# [Ad_T] = [[R, 0], [[p] R, R]] and [Ad_T^-1] = [[R^T, 0], [([p] R)^T, R^T]] (since -R^T [p] = ([p] R)^T) are
# both gathers from the 19 numbers (R, [p] R, 0): one indexing operation each, whatever the batch.
_AD_GATHER = np.full(36, 18)
_ADINV_GATHER = np.full(36, 18)
for _r in range(3):
    for _c in range(3):
        for _blk_r, _blk_c in ((0, 0), (3, 3)):
            _AD_GATHER[6 * (_r + _blk_r) + _c + _blk_c] = 3 * _r + _c
            _ADINV_GATHER[6 * (_r + _blk_r) + _c + _blk_c] = 3 * _c + _r
        _AD_GATHER[6 * (_r + 3) + _c] = 9 + 3 * _r + _c
        _ADINV_GATHER[6 * (_r + 3) + _c] = 9 + 3 * _c + _r


_BOTH_GATHER = np.concatenate([_AD_GATHER, _ADINV_GATHER])


def _adjoints(R, p):
    """[Ad_T] and [Ad_T^-1] for T = (R, p), batched: (..., 6, 6) each."""
    lead = R.shape[:-2]
    src = np.empty(lead + (19,))
    src[..., :9] = R.reshape(lead + (9,))
    np.matmul(_skew(p), R, out=src[..., 9:18].reshape(lead + (3, 3)))
    src[..., 18] = 0.0
    both = src[..., _BOTH_GATHER]
    return both[..., :36].reshape(lead + (6, 6)), both[..., 36:].reshape(lead + (6, 6))


def ad(V) -> np.ndarray:
    """[ad_V] = [[[w], 0], [[v], [w]]], so that ad_V1 V2 = [V1, V2], the Lie bracket (MR eq. 8.38)."""
    V = _checks.trailing("V", V, (6,), "a twist [w; v]")
    return _ad(V)


def _ad(V: np.ndarray) -> np.ndarray:
    return (V[..., _AD_IDX] * _AD_SIGN).reshape(V.shape[:-1] + (6, 6))


def spatial_inertia(m, I_b) -> np.ndarray:
    """G_b = [[I_b, 0], [0, m I]] for a body frame at the centre of mass (MR eq. 8.32).

    Raises ValueError unless m > 0 and I_b is a valid rotational inertia (symmetric, positive semi-definite,
    principal moments satisfying the triangle inequality).
    """
    m = float(_checks.fixed("m", m, ()))
    I_b = _checks.fixed("I_b", I_b, (3, 3), "the 3 x 3 rotational inertia about the centre of mass")
    check_mass(m, "m")
    check_rotational_inertia(I_b, "I_b")
    G = np.zeros((6, 6))
    G[:3, :3] = I_b
    G[3:, 3:] = m * np.eye(3)
    return G


def check_mass(m: float, name: str) -> None:
    if not m > 0:
        raise ValueError(f"{name} = {m:g}: a mass must be positive")


def check_rotational_inertia(I: np.ndarray, name: str) -> None:
    """Symmetric, positive semi-definite, triangle inequality on the principal moments (point masses allowed)."""
    scale = max(1.0, float(np.max(np.abs(I))))
    tol = _checks.INERTIA_TOL * scale
    if np.max(np.abs(I - I.T)) > tol:
        raise ValueError(f"{name} is not symmetric: a rotational inertia must equal its transpose")
    lam = np.linalg.eigvalsh(0.5 * (I + I.T))
    if lam[0] < -tol:
        raise ValueError(
            f"{name} has a negative principal moment ({lam[0]:.3g}): a rotational inertia must be positive "
            "semi-definite"
        )
    if lam[0] + lam[1] < lam[2] - tol:
        hint = ""
        off = I - np.diag(np.diag(I))
        if np.allclose(off, 0) and abs(I[0, 0]) <= tol and abs(I[1, 1]) <= tol and I[2, 2] > tol:
            Izz = I[2, 2]
            hint = (
                f"; a planar link with scalar inertia I = {Izz:g} about z is the lamina "
                f"diag(I/2, I/2, I) = diag({Izz / 2:g}, {Izz / 2:g}, {Izz:g}), which gives the same planar dynamics"
            )
        raise ValueError(
            f"{name} has principal moments {lam[0]:.4g}, {lam[1]:.4g}, {lam[2]:.4g}, which break the triangle "
            f"inequality (the two smaller must add up to at least the largest): no physical body has it{hint}"
        )


def inertia_in_frame(G_b, T_ba) -> np.ndarray:
    """G_a = [Ad_{T_ba}]^T G_b [Ad_{T_ba}]: the spatial inertia expressed in frame {a} (MR eq. 8.42)."""
    G_b = _checks.trailing("G_b", G_b, (6, 6))
    T_ba = _checks.trailing("T_ba", T_ba, (4, 4))
    A = _Ad(T_ba)
    return np.swapaxes(A, -1, -2) @ G_b @ A


def principal_axes(I_b):
    """Principal moments (ascending) and R_bp, whose columns are the principal axes, with I_p = R_bp^T I_b R_bp.

    R_bp is a rotation (det = +1), so it can be used as a frame. MR section 8.2.1.
    """
    I_b = _checks.fixed("I_b", I_b, (3, 3))
    check_rotational_inertia(I_b, "I_b")
    lam, R = np.linalg.eigh(0.5 * (I_b + I_b.T))
    if np.linalg.det(R) < 0:
        R[:, 2] = -R[:, 2]
    return lam, R


def point_mass_inertia(m, p) -> np.ndarray:
    """I = -m [p]^2: rotational inertia about the origin of a point mass m at p (MR eq. 8.24, one term)."""
    p = _checks.trailing("p", p, (3,))
    m = _checks.as_array("m", m)
    P = _skew(p)
    return -np.asarray(m)[..., None, None] * (P @ P)


def parallel_axis(I_c, m, q) -> np.ndarray:
    """I_q = I_c + m (q^T q I - q q^T): inertia about a point displaced by q from the centre of mass (MR eq. 8.27).

    The rotational inertia about the new point, in axes parallel to those of I_c (Steiner's theorem).
    """
    I_c = _checks.fixed("I_c", I_c, (3, 3))
    q = _checks.fixed("q", q, (3,))
    m = float(_checks.fixed("m", m, ()))
    return I_c + m * (q @ q * np.eye(3) - np.outer(q, q))


def rigid_body_wrench(G_b, V_b, dV_b) -> np.ndarray:
    """F_b = G_b dV_b - [ad_{V_b}]^T G_b V_b: the Newton-Euler equation of one rigid body (MR eq. 8.41)."""
    G_b = _checks.trailing("G_b", G_b, (6, 6))
    V_b = _checks.trailing("V_b", V_b, (6,))
    dV_b = _checks.trailing("dV_b", dV_b, (6,))
    GV = (G_b @ V_b[..., None])[..., 0]
    return (G_b @ dV_b[..., None])[..., 0] - (np.swapaxes(_ad(V_b), -1, -2) @ GV[..., None])[..., 0]


def rigid_body_acceleration(G_b, V_b, F_b) -> np.ndarray:
    """dV_b = G_b^-1 (F_b + [ad_{V_b}]^T G_b V_b): the forward counterpart of rigid_body_wrench.

    Needs an invertible G_b (a body with positive principal moments; a point mass cannot be spun).
    """
    G_b = _checks.trailing("G_b", G_b, (6, 6))
    V_b = _checks.trailing("V_b", V_b, (6,))
    F_b = _checks.trailing("F_b", F_b, (6,))
    if np.any(np.linalg.eigvalsh(0.5 * (G_b + np.swapaxes(G_b, -1, -2)))[..., 0] <= 0):
        raise ValueError("G_b is singular (a point mass or a thin rod has no inverse): dV_b is not determined")
    GV = (G_b @ V_b[..., None])[..., 0]
    rhs = F_b + (np.swapaxes(_ad(V_b), -1, -2) @ GV[..., None])[..., 0]
    return np.linalg.solve(G_b, rhs[..., None])[..., 0]


def kinetic_energy_of_body(G_b, V_b) -> np.ndarray:
    """K = 1/2 V_b^T G_b V_b (MR eq. 8.43)."""
    G_b = _checks.trailing("G_b", G_b, (6, 6))
    V_b = _checks.trailing("V_b", V_b, (6,))
    return 0.5 * np.einsum("...i,...ij,...j->...", V_b, G_b, V_b)
