"""Symbolic twins of the numeric catalogue robodyn.robots: the same robots, the same conventions.

Each function returns a :class:`PlanarChain` whose parameters default to the course's symbols; pass numbers
(or other expressions) to fix some of them. Tests check that, with the same numbers, the lambdified M, c and
g equal those robodyn computes for ``robodyn.robots.<same name>(...)``.
"""

from __future__ import annotations

import sympy as sp

from . import _core
from .planar import Link, PlanarChain
from .symbols import I1, I2, L1, L2, coordinates, g, m1, m2

__all__ = ["rp_arm", "planar_2r", "planar_nr"]


def rp_arm(m1=m1, m2=m2, I1=I1, I2=I2, L1=L1, g=g, time=False) -> PlanarChain:
    """The RP arm of Exercise 1 (MR Practice Exercise 8.1, Figure 8.1), vertical plane, gravity g along -y.

    Joint 1 is revolute about z at the origin, theta1 measured from +x; joint 2 is prismatic along the arm,
    theta2 being the distance from joint 1 to the centre of mass of link 2. Link 1 has mass m1, scalar inertia
    I1 and its centre of mass L1 from joint 1; link 2 has mass m2 and scalar inertia I2. The end effector is
    link 2's centre of mass (x2, y2), as in Exercise 10 and in robodyn.robots.rp_arm.

    Results (Exercise 1(f), tested): M = diag(I1 + I2 + m1 L1^2 + m2 theta2^2, m2),
    c = (2 m2 theta2 dtheta1 dtheta2, -m2 theta2 dtheta1^2), g = ((m1 L1 + m2 theta2) g cos(theta1),
    m2 g sin(theta1)).

    time=True makes theta1, theta2 functions of time.

    Example
    -------
    >>> from robodyn.symbolic import mass_matrix
    >>> arm = rp_arm()
    >>> arm.joints, arm.q
    ('RP', (theta1, theta2))
    >>> mass_matrix(arm)
    Matrix([
    [I1 + I2 + L1**2*m1 + m2*theta2**2,  0],
    [                                0, m2]])
    """
    links = [
        Link("R", mass=m1, inertia=I1, length=0, com=L1),
        Link("P", mass=m2, inertia=I2, length=0, com=0),
    ]
    return PlanarChain(links, coordinates(2, time=time), g=g, end_effector=(2, "com"), name="RP arm")


def planar_2r(m1=m1, m2=m2, L1=L1, L2=L2, g=g, time=False) -> PlanarChain:
    """The course's 2R arm (Exercises 3 and 9, MR Figure 8.2): point masses m_i at the ends of links L_i.

    Vertical plane, gravity g along -y; the end effector at the tip of link 2 (at m2).

    Result (Exercise 3, tested): M = [[m1 L1^2 + m2 (L1^2 + 2 L1 L2 cos(theta2) + L2^2),
    m2 (L1 L2 cos(theta2) + L2^2)], [m2 (L1 L2 cos(theta2) + L2^2), m2 L2^2]].

    Example
    -------
    >>> from robodyn.symbolic import mass_matrix
    >>> mass_matrix(planar_2r())[0, 1]
    m2*(L1*L2*cos(theta2) + L2**2)
    """
    links = [Link("R", mass=m1, length=L1, com=L1), Link("R", mass=m2, length=L2, com=L2)]
    return PlanarChain(links, coordinates(2, time=time), g=g, name="planar 2R")


def _per_link(name: str, x, n: int, default_symbol: str | None):
    if x is None:
        if default_symbol is None:
            raise ValueError(f"{name} must be given")
        return list(sp.symbols(f"{default_symbol}1:{n + 1}"))
    if isinstance(x, (list, tuple)):
        if len(x) != n:
            raise ValueError(f"{name} has {len(x)} entries, expected {n} (one per link) or a single value")
        return list(x)
    return [x] * n


def planar_nr(n: int, lengths=None, masses=None, com=1, inertias=0, g=g, time=False) -> PlanarChain:
    """A planar chain of n revolute joints in the vertical plane, gravity g along -y (as robots.planar_nr).

    Parameters (each a single value for every link, or a sequence of n values)
    ----------
    lengths  : L_i, joint i to joint i + 1 (the last to the end effector); None (default) = symbols L1..Ln.
    masses   : m_i; None (default) = symbols m1..mn.
    com      : the centre of mass of link i as a fraction of L_i from joint i; 1 (default) puts a point mass
               at the end of the link as in the 2R arm; use sp.Rational(1, 2) for mid-link.
    inertias : scalar inertia I_i about the centre of mass; 0 (default) = point masses; None = symbols I1..In.
    g        : gravitational acceleration (default the symbol g).

    At theta = 0 the arm lies along +x; the end effector is the tip of link n.

    Example
    -------
    >>> from robodyn.symbolic import gravity_forces
    >>> gravity_forces(planar_nr(2, com=sp.Rational(1, 2)))[1]
    L2*g*m2*cos(theta1 + theta2)/2
    """
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise ValueError(f"n = {n!r}: the number of joints must be a positive integer")
    L = _per_link("lengths", lengths, n, "L")
    ms = _per_link("masses", masses, n, "m")
    f = _per_link("com", com, n, None)
    inertia = _per_link("inertias", inertias, n, "I")
    fractions = [_core.expr("com", x) for x in f]
    for x, e in zip(f, fractions, strict=True):
        if e.is_number and not (0 <= e <= 1):
            raise ValueError(f"com = {x!r} must lie in [0, 1], a fraction of the link length")
    links = [Link("R", mass=ms[i], inertia=inertia[i], length=L[i], com=fractions[i] * L[i])
             for i in range(n)]
    return PlanarChain(links, coordinates(n, time=time), g=g, name=f"planar {n}R")
