"""The figures' mathematics, no plotting: ellipses of 2 x 2 SPD matrices and the drawing of a planar arm.

An SPD matrix A (a mass matrix M, a task-space mass matrix Lambda) maps the unit circle {x : |x| = 1} onto
the ellipse {A x : |x| = 1}. With A = V diag(lam) V^T (symmetric eigen-decomposition), the ellipse's
principal axes are the eigenvectors v_i and its semi-axis lengths the eigenvalues lam_i; its points y satisfy
y^T A^-2 y = 1. For M the unit circle is the set of unit joint accelerations and the ellipse the joint
forces and torques tau = M ddtheta they need (MR section 8.1.3); for Lambda it is the unit end-effector
accelerations a and the forces f = Lambda a (MR section 8.6).

Nothing here imports matplotlib or ipywidgets: the widgets draw what these functions compute, and the
tests check these functions against numpy's eigen-decompositions.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

import robodyn as rd

from .. import _checks

__all__ = ["Ellipse", "ellipse", "check_spd_2x2", "ArmGeometry", "arm_geometry", "check_planar"]

SYMMETRY_TOL = 1e-9  # relative: |A - A^T| <= tol * max|A|
DEFINITENESS_TOL = 1e-12  # relative: lam_min <= tol * lam_max counts as singular, not positive definite
PLANAR_TOL = 1e-9  # relative: out-of-plane screw components that count as zero
N_POINTS = 121


class Ellipse(NamedTuple):
    """The ellipse {A x : |x| = 1} of a 2 x 2 SPD matrix A.

    points  : (N, 2) the images A x_k of N points x_k = (cos t_k, sin t_k) evenly spaced on the unit circle,
              closed (the last point repeats the first), so it plots as one line.
    axes    : (2, 2) the principal directions as unit columns, axes[:, 0] the major one; each column's
              largest component is positive.
    lengths : (2,) the semi-axis lengths (the eigenvalues of A), major first.
    """

    points: np.ndarray
    axes: np.ndarray
    lengths: np.ndarray


def check_spd_2x2(A, name: str = "A") -> np.ndarray:
    """A as a float (2, 2) array, symmetrized; ValueError unless 2 x 2, symmetric and positive definite."""
    A = _checks.fixed(name, A, (2, 2), "an ellipse needs a 2 x 2 matrix")
    scale = float(np.max(np.abs(A)))
    if abs(A[0, 1] - A[1, 0]) > SYMMETRY_TOL * max(scale, 1e-300):
        raise ValueError(
            f"{name} is not symmetric ({name}[0, 1] = {A[0, 1]:.6g}, {name}[1, 0] = {A[1, 0]:.6g}): "
            "a mass matrix equals its transpose, and only then are its eigenvalues the ellipse's semi-axes"
        )
    A = 0.5 * (A + A.T)
    lam = np.linalg.eigvalsh(A)
    if lam[0] <= DEFINITENESS_TOL * max(abs(lam[1]), 1e-300):
        raise ValueError(
            f"{name} is not positive definite (its eigenvalues are {lam[0]:.6g} and {lam[1]:.6g}): "
            "a mass matrix gives every nonzero acceleration a positive kinetic energy"
        )
    return A


def ellipse(A, n_points: int = N_POINTS) -> Ellipse:
    """{A x : |x| = 1}: the image of the unit circle under a 2 x 2 SPD matrix A (points, axes, semi-axes).

    Parameters
    ----------
    A        : (2, 2) symmetric positive definite, e.g. M(theta) of a 2-joint arm or a planar Lambda(theta).
    n_points : how many points to sample on the unit circle (at least 5); the result is closed.

    The semi-axes lie along the eigenvectors of A with the eigenvalues as lengths, and every point y
    satisfies y^T A^-2 y = 1. ValueError for a matrix that is not 2 x 2, not symmetric or not positive
    definite.

    Example
    -------
    >>> e = ellipse([[4.0, 0.0], [0.0, 1.0]])      # M of the RP arm at theta2 = 1 (unit parameters)
    >>> e.lengths, e.axes[:, 0]
    (array([4., 1.]), array([1., 0.]))
    """
    A = check_spd_2x2(A)
    if not isinstance(n_points, (int, np.integer)) or n_points < 5:
        raise ValueError(f"n_points = {n_points!r}: expected an integer of at least 5")
    lam, V = np.linalg.eigh(A)  # ascending
    lam, V = lam[::-1].copy(), V[:, ::-1].copy()
    for i in range(2):
        if V[np.argmax(np.abs(V[:, i])), i] < 0:
            V[:, i] = -V[:, i]
    t = np.linspace(0.0, 2.0 * np.pi, n_points)
    t[-1] = 0.0  # close the curve exactly
    x = np.stack([np.cos(t), np.sin(t)], axis=-1)
    return Ellipse(points=x @ A.T, axes=V, lengths=lam)


class ArmGeometry(NamedTuple):
    """A planar arm at one configuration, as points in the base frame's x-y plane.

    base         : (2,) the base frame's origin.
    joints       : (n, 2) where each joint is drawn: a revolute joint where its axis meets the plane; a
                   prismatic joint (whose axis is only a direction) at the foot of the perpendicular from the
                   previous joint (or the base) to the line through its link's centre of mass along the axis.
    joint_types  : ("R" or "P", ...) as chain.joint_types.
    coms         : (n, 2) the link centres of mass (the origins of MR's link frames {1}..{n}).
    end_effector : (2,) the origin of the end-effector frame {n + 1}.
    links        : (n, 3, 2) link i drawn as the polyline joint i -> centre of mass i -> joint i + 1 (the end
                   effector after the last link).
    """

    base: np.ndarray
    joints: np.ndarray
    joint_types: tuple
    coms: np.ndarray
    end_effector: np.ndarray
    links: np.ndarray


def check_planar(chain) -> None:
    """ValueError unless every joint of chain moves its links in planes parallel to the base's x-y plane.

    Planar means: each revolute axis is along z (w = (0, 0, w_z)), each prismatic axis lies in the x-y plane
    (v_z = 0), as for robodyn.robots.rp_arm, planar_2r and planar_nr.
    """
    if not isinstance(chain, rd.OpenChain):
        raise ValueError(f"chain is a {type(chain).__name__}, expected an OpenChain, e.g. rd.robots.rp_arm()")
    S = chain.S_list
    for i, kind in enumerate(chain.joint_types):
        w, v = S[:3, i], S[3:, i]
        if kind == "R":
            bad = (np.hypot(w[0], w[1]) > PLANAR_TOL * np.linalg.norm(w)
                   or abs(v[2]) > PLANAR_TOL * max(1.0, np.linalg.norm(v)))
            what = "a revolute axis along z"
        else:
            bad = abs(v[2]) > PLANAR_TOL * np.linalg.norm(v)
            what = "a prismatic axis in the x-y plane"
        if bad:
            raise ValueError(
                f"{chain.name} is not a planar arm in the x-y plane: joint {i + 1} has "
                f"S = {S[:, i].tolist()}, "
                f"expected {what}; the widgets draw planar chains such as rd.robots.rp_arm() and planar_2r()"
            )


def arm_geometry(chain, theta) -> ArmGeometry:
    """The points that draw a planar arm at theta: base, joints, centres of mass, end effector, links (x-y).

    Parameters
    ----------
    chain : a planar OpenChain (see check_planar).
    theta : (n,) joint variables (radians for revolute joints, metres for prismatic ones).

    Frames come from rd.link_frames (T_0i for the base, the link centre-of-mass frames and the end effector),
    joint locations from the current screw axes rd.space_screw_axes: a revolute axis S = (w, v) passes
    through q = w x v / |w|^2.

    Example
    -------
    >>> g = arm_geometry(rd.robots.planar_2r(), [0.0, np.pi / 2])
    >>> g.joints.round(6).tolist(), g.end_effector.round(6).tolist()
    ([[0.0, 0.0], [1.0, 0.0]], [1.0, 1.0])
    """
    check_planar(chain)
    theta = _checks.fixed("theta", theta, (chain.n,), f"one value per joint of this {chain.n}-joint chain")
    T = rd.link_frames(chain, theta)
    S = rd.space_screw_axes(chain, theta)
    origins = T[:, :2, 3]
    base, coms, tip = origins[0], origins[1:-1], origins[-1]
    joints = np.empty((chain.n, 2))
    previous = base
    for i, kind in enumerate(chain.joint_types):
        w, v = S[:3, i], S[3:, i]
        if kind == "R":
            joints[i] = (np.cross(w, v) / (w @ w))[:2]
        else:
            d = v[:2] / np.linalg.norm(v[:2])
            joints[i] = coms[i] + ((previous - coms[i]) @ d) * d
        previous = joints[i]
    ends = np.vstack([joints[1:], tip[None]])
    links = np.stack([joints, coms, ends], axis=1)
    return ArmGeometry(base=base.copy(), joints=joints, joint_types=tuple(chain.joint_types),
                       coms=coms.copy(), end_effector=tip.copy(), links=links)
