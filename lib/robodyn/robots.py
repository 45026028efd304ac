"""The catalogue of robots used by the course, its tests and its notebooks.

Every function returns an `OpenChain` in the MR code library's format and documents its frames. Planar
robots move in the x-y plane of the base frame, joints rotate about z, and gravity points along -y
("down the page"), as in the course's figures; their links are flat bodies (laminae), whose rotational
inertia diag(I/2, I/2, I) gives the scalar inertia I about the out-of-plane axis.
"""

from __future__ import annotations

import numpy as np

from . import _checks
from .chain import OpenChain

__all__ = ["rp_arm", "planar_2r", "planar_nr", "mr_3link", "ur5", "lamina", "translation"]

STANDARD_GRAVITY = 9.81


def translation(x=0.0, y=0.0, z=0.0) -> np.ndarray:
    """The homogeneous transform of a pure translation."""
    T = np.eye(4)
    T[:3, 3] = (x, y, z)
    return T


def lamina(m: float, I: float = 0.0) -> np.ndarray:
    """Spatial inertia of a planar link of mass m and scalar inertia I about its centre of mass (z out of plane).

    The rotational inertia is diag(I/2, I/2, I) (perpendicular-axis theorem for a flat body); I = 0 is a point
    mass. Only I_zz enters planar dynamics.
    """
    G = np.zeros((6, 6))
    G[:3, :3] = np.diag([I / 2.0, I / 2.0, I])
    G[3:, 3:] = m * np.eye(3)
    return G


def _per_link(name, x, n):
    a = _checks.as_array(name, x)
    if a.ndim == 0:
        a = np.full(n, float(a))
    if a.shape != (n,):
        raise ValueError(f"{name} has shape {a.shape}, expected a scalar or ({n},), one value per link")
    return _checks.finite(name, a)


def planar_nr(n: int, lengths=1.0, masses=1.0, com=1.0, inertias=0.0, g=STANDARD_GRAVITY, actuators=None):
    """A planar chain of n revolute joints (z axes) in the vertical x-y plane, gravity g along -y.

    Parameters (each a scalar for every link or an (n,) array)
    ----------
    lengths  : L_i, distance from joint i to joint i + 1 (the last one to the end effector).
    masses   : m_i.
    com      : where the centre of mass of link i sits, as a fraction of L_i from joint i
               (1.0, the default, puts a point mass at the end of the link, as in the course's 2R arm).
    inertias : scalar inertia I_i of link i about its centre of mass, out of the plane (0 = point mass).

    Frames: joint i sits at the end of link i - 1; at home (theta = 0) the arm lies along +x. Frame {i} is at
    link i's centre of mass, axes parallel to the base; the end-effector frame {n+1} at the tip of link n.
    """
    if not isinstance(n, (int, np.integer)) or n < 1:
        raise ValueError(f"n = {n!r}: the number of joints must be a positive integer")
    L = _per_link("lengths", lengths, n)
    m = _per_link("masses", masses, n)
    f = _per_link("com", com, n)
    I = _per_link("inertias", inertias, n)
    if np.any(L <= 0):
        raise ValueError("lengths must be positive")
    if np.any((f < 0) | (f > 1)):
        raise ValueError("com must lie in [0, 1], a fraction of the link length")
    if np.any(I < 0):
        raise ValueError("inertias must be non-negative")
    joint_x = np.concatenate([[0.0], np.cumsum(L)[:-1]])
    com_x = joint_x + f * L
    M_list = [translation(com_x[0])]
    for i in range(1, n):
        M_list.append(translation(com_x[i] - com_x[i - 1]))
    M_list.append(translation(joint_x[-1] + L[-1] - com_x[-1]))
    G_list = [lamina(m[i], I[i]) for i in range(n)]
    S_list = np.array([[0, 0, 1, 0, -x, 0] for x in joint_x], dtype=float).T
    return OpenChain(M_list, G_list, S_list, gravity=(0.0, -float(g), 0.0), actuators=actuators,
                     name=f"planar {n}R")


def planar_2r(m1=1.0, m2=1.0, L1=1.0, L2=1.0, g=STANDARD_GRAVITY, actuators=None):
    """The course's 2R arm (Exercises 3 and 9, MR Figure 8.2): point masses m_i at the ends of links of length L_i.

    Vertical x-y plane, gravity g along -y. Frame {1} at m1 (L1 from joint 1), frame {2} at m2, the end
    effector {3} coincident with {2}. Its mass matrix is
    M = [[m1 L1^2 + m2 (L1^2 + 2 L1 L2 cos th2 + L2^2), m2 (L1 L2 cos th2 + L2^2)],
         [m2 (L1 L2 cos th2 + L2^2), m2 L2^2]].
    """
    chain = planar_nr(2, lengths=(L1, L2), masses=(m1, m2), com=1.0, inertias=0.0, g=g, actuators=actuators)
    chain.name = "planar 2R"
    return chain


def rp_arm(m1=1.0, m2=1.0, I1=1.0, I2=1.0, L1=1.0, g=STANDARD_GRAVITY, actuators=None):
    """The RP arm of Exercise 1 (MR Practice Exercise 8.1, Figure 8.1), in the vertical x-y plane, gravity along -y.

    Joint 1 is revolute about z at the origin (theta1 from +x); joint 2 is prismatic along the arm, and its
    joint variable theta2 is the distance from joint 1 to link 2's centre of mass. Link 1: mass m1, scalar
    inertia I1, centre of mass L1 from joint 1. Link 2: mass m2, scalar inertia I2.

    Frames: {1} at link 1's centre of mass, {2} at link 2's centre of mass, and the end effector {3} coincident
    with {2} (Exercise 10 puts the "end effector" at (x2, y2)). Then
    M = diag(I1 + I2 + m1 L1^2 + m2 theta2^2, m2), c = (2 m2 theta2 dth1 dth2, -m2 theta2 dth1^2),
    g = ((m1 L1 + m2 theta2) g cos th1, m2 g sin th1).
    """
    M_list = [translation(L1), translation(-L1), np.eye(4)]
    G_list = [lamina(m1, I1), lamina(m2, I2)]
    S_list = np.array([[0, 0, 1, 0, 0, 0], [0, 0, 0, 1, 0, 0]], dtype=float).T
    return OpenChain(M_list, G_list, S_list, gravity=(0.0, -float(g), 0.0), actuators=actuators,
                     name="RP arm")


def mr_3link():
    """The 3-link robot of the MR code library's dynamics docstrings (InverseDynamics, MassMatrix, ...).

    Its first joint axis is S_1 = (1, 0, 1, 0, 1, 0), with |w| = sqrt(2), which the MR library exponentiates
    exactly. Gravity (0, 0, -9.8) as in those examples, so calls with g=None reproduce them.
    """
    M01 = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.089159], [0, 0, 0, 1]]
    M12 = [[0, 0, 1, 0.28], [0, 1, 0, 0.13585], [-1, 0, 0, 0], [0, 0, 0, 1]]
    M23 = [[1, 0, 0, 0], [0, 1, 0, -0.1197], [0, 0, 1, 0.395], [0, 0, 0, 1]]
    M34 = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.14225], [0, 0, 0, 1]]
    G1 = np.diag([0.010267, 0.010267, 0.00666, 3.7, 3.7, 3.7])
    G2 = np.diag([0.22689, 0.22689, 0.0151074, 8.393, 8.393, 8.393])
    G3 = np.diag([0.0494433, 0.0494433, 0.004095, 2.275, 2.275, 2.275])
    S_list = np.array([[1, 0, 1, 0, 1, 0], [0, 1, 0, -0.089, 0, 0], [0, 1, 0, -0.089, 0, 0.425]], dtype=float).T
    return OpenChain([M01, M12, M23, M34], [G1, G2, G3], S_list, gravity=(0.0, 0.0, -9.8), name="MR 3-link")


def ur5(actuators=None):
    """The Universal Robots UR5 as modelled in Modern Robotics (the book's UR5 dynamics data, link CoM frames).

    Six revolute joints; home configuration with the arm stretched up and out; gravity (0, 0, -9.81).
    """
    M01 = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.089159], [0, 0, 0, 1]]
    M12 = [[0, 0, 1, 0.28], [0, 1, 0, 0.13585], [-1, 0, 0, 0], [0, 0, 0, 1]]
    M23 = [[1, 0, 0, 0], [0, 1, 0, -0.1197], [0, 0, 1, 0.395], [0, 0, 0, 1]]
    M34 = [[0, 0, 1, 0], [0, 1, 0, 0], [-1, 0, 0, 0.14225], [0, 0, 0, 1]]
    M45 = [[1, 0, 0, 0], [0, 1, 0, 0.093], [0, 0, 1, 0], [0, 0, 0, 1]]
    M56 = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.09465], [0, 0, 0, 1]]
    M67 = [[1, 0, 0, 0], [0, 0, 1, 0.0823], [0, -1, 0, 0], [0, 0, 0, 1]]
    G = [
        np.diag([0.010267495893, 0.010267495893, 0.00666, 3.7, 3.7, 3.7]),
        np.diag([0.22689067591, 0.22689067591, 0.0151074, 8.393, 8.393, 8.393]),
        np.diag([0.049443313556, 0.049443313556, 0.004095, 2.275, 2.275, 2.275]),
        np.diag([0.111172755531, 0.111172755531, 0.21942, 1.219, 1.219, 1.219]),
        np.diag([0.111172755531, 0.111172755531, 0.21942, 1.219, 1.219, 1.219]),
        np.diag([0.0171364731454, 0.0171364731454, 0.033822, 0.1879, 0.1879, 0.1879]),
    ]
    S_list = np.array([
        [0, 0, 1, 0, 0, 0],
        [0, 1, 0, -0.089159, 0, 0],
        [0, 1, 0, -0.089159, 0, 0.425],
        [0, 1, 0, -0.089159, 0, 0.81725],
        [0, 0, -1, -0.10915, 0.81725, 0],
        [0, 1, 0, 0.005491, 0, 0.81725],
    ], dtype=float).T
    return OpenChain([M01, M12, M23, M34, M45, M56, M67], G, S_list, gravity=(0.0, 0.0, -9.81),
                     actuators=actuators, name="UR5")
