"""Newton-Euler for large batches, with the batch as the last (contiguous) axis ("structure of arrays").

numpy multiplies stacks of tiny matrices one matrix at a time, at about 0.1 us each, which caps the
array-of-matrices kernel in inverse.py near 15 us per UR5 state however large the batch. Here every
quantity is stored component-first, (links, components, states), so each product is a handful of
elementwise operations over all states at once, and a whole trajectory costs a few microseconds per state.
Same algorithm and same conventions as inverse._rnea (base-frame twists, link-frame wrenches); the tests
check the two (and MR's link-frame recursion) against each other.
"""

from __future__ import annotations

import numpy as np

# At or above this many states inverse_dynamics uses this kernel (measured crossover on the UR5).
SOA_MIN_BATCH = 48


def _cross(a, b):
    """a x b for component-first arrays (..., 3, B)."""
    a0, a1, a2 = a[..., 0, :], a[..., 1, :], a[..., 2, :]
    b0, b1, b2 = b[..., 0, :], b[..., 1, :], b[..., 2, :]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-2)


def rnea(chain, theta, dtheta, ddtheta, gvec, F_tip):
    """tau for flat batches theta, dtheta, ddtheta (B, n); F_tip (B, 6) in {n+1} or None. Rigid links only."""
    n = chain.n
    th, dth, ddth = theta.T, dtheta.T, ddtheta.T  # (n, B)
    B = th.shape[1]
    tab = chain._exp_S
    phi = th * tab.wn0[:, None]
    s = np.sin(phi)
    omc = 1.0 - np.cos(phi)
    wn = tab.wn[:, None]
    coef = np.empty((n, 5, B))  # the exponential's coefficients (see chain._ExpTable), but the constant 1
    coef[:, 0], coef[:, 1], coef[:, 2] = s, omc, th
    np.divide(omc, wn, out=coef[:, 3])
    np.subtract(th, s / wn, out=coef[:, 4])
    basis = chain._exp_S_basis_T  # (n, 16, 6): rows are the 4 x 4 entries, columns the coefficients
    E = (basis[:, :12, 1:] @ coef + basis[:, :12, :1]).reshape(n, 3, 4, B)  # top three rows of each 4 x 4
    PR = np.empty((n, 3, 3, B))
    Pp = np.empty((n, 3, B))
    PR[0], Pp[0] = E[0, :, :3], E[0, :, 3]
    for i in range(1, n):
        PR[i] = np.einsum("ikb,kjb->ijb", PR[i - 1], E[i, :, :3])
        Pp[i] = np.einsum("ikb,kb->ib", PR[i - 1], E[i, :, 3]) + Pp[i - 1]
    MR = chain._M_home4[:n, :3, :3]
    Mp = chain._M_home4[:n, :3, 3]
    R = np.einsum("nikb,nkj->nijb", PR, MR)  # link frames T_0i = P_i M_i
    p = np.einsum("nikb,nk->nib", PR, Mp) + Pp
    A = chain.A
    Sw = np.einsum("nijb,nj->nib", R, A[:, :3])
    Sv = np.einsum("nijb,nj->nib", R, A[:, 3:]) + _cross(p, Sw)
    d = dth[:, None, :]
    w = np.cumsum(Sw * d, axis=0)
    v = np.cumsum(Sv * d, axis=0)
    dw = np.cumsum(Sw * ddth[:, None, :] + _cross(w, Sw) * d, axis=0)
    dv = np.cumsum(Sv * ddth[:, None, :] + (_cross(v, Sw) + _cross(w, Sv)) * d, axis=0)
    dv -= gvec[:, None]
    # to the link frames: (R^T w, R^T (v - p x w))
    wb = np.einsum("njib,njb->nib", R, w)
    vb = np.einsum("njib,njb->nib", R, v - _cross(p, w))
    dwb = np.einsum("njib,njb->nib", R, dw)
    dvb = np.einsum("njib,njb->nib", R, dv - _cross(p, dw))
    # G V with G = [[G_ww, G_wv], [G_wv^T, m I]]; G_wv = m [c] vanishes in MR's centre-of-mass frames
    G = chain.G_list
    m = chain.mass[:, None, None]
    hm = np.einsum("nij,njb->nib", G[:, :3, :3], wb)
    Wm = np.einsum("nij,njb->nib", G[:, :3, :3], dwb)
    hf = m * vb
    Wf = m * dvb
    if chain._com_offset:
        hm += np.einsum("nij,njb->nib", G[:, :3, 3:], vb)
        Wm += np.einsum("nij,njb->nib", G[:, :3, 3:], dvb)
        hf += np.einsum("nji,njb->nib", G[:, :3, 3:], wb)
        Wf += np.einsum("nji,njb->nib", G[:, :3, 3:], dwb)
    # G dV - [ad_V]^T G V, where [ad_V]^T h = (-(w x hm) - v x hf, -(w x hf))
    mb = Wm + _cross(wb, hm) + _cross(vb, hf)
    fb = Wf + _cross(wb, hf)
    # back to the base frame: (R m + p x R f, R f), then the wrench through joint i sums links i..n
    Rf = np.einsum("nijb,njb->nib", R, fb)
    Fm = np.einsum("nijb,njb->nib", R, mb) + _cross(p, Rf)
    Fm = np.cumsum(Fm[::-1], axis=0)[::-1]
    Ff = np.cumsum(Rf[::-1], axis=0)[::-1]
    if F_tip is not None:
        Ree = np.einsum("ikb,kj->ijb", PR[-1], chain._M_home4[n, :3, :3])
        pee = np.einsum("ikb,k->ib", PR[-1], chain._M_home4[n, :3, 3]) + Pp[-1]
        Ft = F_tip.T
        Rft = np.einsum("ijb,jb->ib", Ree, Ft[3:])
        Fm = Fm + (np.einsum("ijb,jb->ib", Ree, Ft[:3]) + _cross(pee, Rft))[None]
        Ff = Ff + Rft[None]
    tau = np.einsum("nib,nib->nb", Sw, Fm) + np.einsum("nib,nib->nb", Sv, Ff)
    return tau.T
