"""Random valid open chains and states for property tests, drawn from a seed (numpy's generator).

Built valid by construction: proper rotations, revolute screws through random points (sometimes with |w| != 1,
as MR's 3-link example), prismatic screws, spatial inertias whose principal moments satisfy the triangle
inequality, sometimes with the link frame away from the centre of mass. Sizes are bounded so tolerances
stay meaningful.
"""

from __future__ import annotations

import numpy as np

import robodyn as rd


def rotation(rng) -> np.ndarray:
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def transform(rng, scale=0.5) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = rotation(rng)
    T[:3, 3] = rng.uniform(-scale, scale, 3)
    return T


def inertia(rng, com_offset: bool) -> np.ndarray:
    """A random spatial inertia: triangle-inequality principal moments, random axes, optional CoM offset."""
    a, b = rng.uniform(0.02, 0.5, 2)
    c = rng.uniform(abs(a - b) + 1e-3, a + b)
    R = rotation(rng)
    I = R @ np.diag([a, b, c]) @ R.T
    m = rng.uniform(0.5, 4.0)
    G = rd.spatial_inertia(m, I)
    if com_offset:
        G = rd.inertia_in_frame(G, rd.robots.translation(*rng.uniform(-0.2, 0.2, 3)))
    return G


def chain(seed: int, n: int | None = None, prismatic: bool = True, com_offset: bool = True) -> rd.OpenChain:
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 6)) if n is None else n
    M_list = [transform(rng) for _ in range(n + 1)]
    M_home = np.eye(4)
    S = np.zeros((6, n))
    for i in range(n):
        M_home = M_home @ M_list[i]
        if prismatic and rng.random() < 0.25:
            v = rng.normal(size=3)
            S[3:, i] = v / np.linalg.norm(v)
        else:
            w = rng.normal(size=3)
            w /= np.linalg.norm(w)
            if rng.random() < 0.3:
                w *= rng.uniform(0.5, 2.0)  # |w| != 1, exponentiated exactly
            q = M_home[:3, 3] + rng.uniform(-0.1, 0.1, 3)
            S[:3, i] = w
            S[3:, i] = -np.cross(w, q)
    G_list = [inertia(rng, com_offset and rng.random() < 0.5) for _ in range(n)]
    g = rng.normal(size=3) * 3
    return rd.OpenChain(M_list, G_list, S, gravity=g, name=f"random chain {seed}")


def state(rng, n, batch=()):
    """theta, dtheta, ddtheta, tau (each batch + (n,)) and F_tip (batch + (6,))."""
    th = rng.uniform(-np.pi, np.pi, batch + (n,))
    dth = rng.uniform(-2, 2, batch + (n,))
    ddth = rng.uniform(-2, 2, batch + (n,))
    tau = rng.uniform(-5, 5, batch + (n,))
    F = rng.uniform(-2, 2, batch + (6,))
    return th, dth, ddth, tau, F
