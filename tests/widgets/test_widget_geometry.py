"""The ellipse and arm-drawing geometry of robodyn.widgets, against numpy and closed-form kinematics."""

import numpy as np
import pytest

import robodyn as rd
from robodyn.widgets import arm_geometry, check_planar, ellipse

RNG_SEED = 20240608


def random_spd(rng, n=1):
    """SPD 2 x 2 matrices with eigenvalues in [0.05, 20] and random principal directions."""
    out = []
    for _ in range(n):
        lam = rng.uniform(0.05, 20.0, size=2)
        phi = rng.uniform(0, np.pi)
        R = np.array([[np.cos(phi), -np.sin(phi)], [np.sin(phi), np.cos(phi)]])
        out.append(R @ np.diag(lam) @ R.T)
    return out


@pytest.fixture
def spd_matrices():
    return random_spd(np.random.default_rng(RNG_SEED), 25)


def test_ellipse_points_satisfy_yT_A_inv_squared_y_equals_one(spd_matrices):
    for A in spd_matrices:
        y = ellipse(A).points
        Ainv2 = np.linalg.inv(A @ A)
        np.testing.assert_allclose(np.einsum("ki,ij,kj->k", y, Ainv2, y), 1.0, rtol=1e-10)


def test_ellipse_semi_axes_are_eigenvalues_along_eigenvectors(spd_matrices):
    for A in spd_matrices:
        e = ellipse(A)
        lam, V = np.linalg.eigh(A)
        np.testing.assert_allclose(e.lengths, lam[::-1], rtol=1e-12)
        for k in range(2):
            np.testing.assert_allclose(A @ e.axes[:, k], e.lengths[k] * e.axes[:, k], atol=1e-10 * lam[-1])
            assert abs(abs(e.axes[:, k] @ V[:, 1 - k]) - 1.0) < 1e-10  # the same line as numpy's eigenvector
        np.testing.assert_allclose(e.axes.T @ e.axes, np.eye(2), atol=1e-12)


def test_ellipse_extent_reaches_the_major_semi_axis_and_never_beyond(spd_matrices):
    for A in spd_matrices:
        e = ellipse(A, n_points=4001)
        r = np.linalg.norm(e.points, axis=1)
        assert r.max() <= e.lengths[0] * (1 + 1e-12)
        assert r.min() >= e.lengths[1] * (1 - 1e-12)
        # sampled every dt = 2 pi / 4000 on the circle: the nearest sample is within dt / 2 of each axis
        slack = (np.pi / 4000) ** 2 * (e.lengths[0] / e.lengths[1]) ** 2
        assert r.max() >= e.lengths[0] * (1 - slack)
        assert r.min() <= e.lengths[1] * (1 + slack)


def test_ellipse_of_a_diagonal_mass_matrix_has_its_axes_along_tau1_and_tau2():
    e = ellipse(np.diag([4.0, 1.0]))  # the RP arm's M at theta2 = 1 with unit parameters
    np.testing.assert_allclose(e.lengths, [4.0, 1.0])
    np.testing.assert_allclose(e.axes, np.eye(2), atol=1e-15)
    assert np.abs(e.points[:, 0]).max() == pytest.approx(4.0)
    assert np.abs(e.points[:, 1]).max() == pytest.approx(1.0, rel=1e-3)


def test_ellipse_rotates_with_the_matrix_R_A_RT():
    A = np.diag([3.0, 0.5])
    for phi in (0.3, 1.0, 2.5):
        R = np.array([[np.cos(phi), -np.sin(phi)], [np.sin(phi), np.cos(phi)]])
        e = ellipse(R @ A @ R.T)
        assert abs(e.axes[:, 0] @ R[:, 0]) == pytest.approx(1.0)
        np.testing.assert_allclose(e.lengths, [3.0, 0.5])


def test_ellipse_is_a_closed_curve_with_largest_axis_components_positive(spd_matrices):
    for A in spd_matrices:
        e = ellipse(A, n_points=50)
        assert e.points.shape == (50, 2)
        np.testing.assert_array_equal(e.points[0], e.points[-1])
        for k in range(2):
            assert e.axes[np.argmax(np.abs(e.axes[:, k])), k] > 0


@pytest.mark.parametrize(
    "A, words",
    [
        (np.eye(3), r"expected \(2, 2\)"),
        ([1.0, 2.0], r"expected \(2, 2\)"),
        ([[2.0, 1.0], [0.0, 2.0]], "not symmetric"),
        ([[1.0, 2.0], [2.0, 1.0]], "not positive definite"),
        ([[1.0, 1.0], [1.0, 1.0]], "not positive definite"),
        (-np.eye(2), "not positive definite"),
        ([[1.0, np.nan], [np.nan, 1.0]], "NaN"),
    ],
)
def test_ellipse_rejects_matrices_that_are_not_mass_matrices(A, words):
    with pytest.raises(ValueError, match=words):
        ellipse(A)


def test_ellipse_needs_enough_points():
    with pytest.raises(ValueError, match="n_points"):
        ellipse(np.eye(2), n_points=3)


def test_2r_arm_drawing_matches_forward_kinematics():
    L1, L2 = 1.2, 0.7
    chain = rd.robots.planar_2r(L1=L1, L2=L2)
    for th1, th2 in [(0.0, 0.0), (0.4, 1.1), (-2.0, 2.5)]:
        g = arm_geometry(chain, [th1, th2])
        elbow = L1 * np.array([np.cos(th1), np.sin(th1)])
        tip = elbow + L2 * np.array([np.cos(th1 + th2), np.sin(th1 + th2)])
        np.testing.assert_allclose(g.base, [0, 0], atol=1e-12)
        np.testing.assert_allclose(g.joints, [[0, 0], elbow], atol=1e-12)
        np.testing.assert_allclose(g.coms, [elbow, tip], atol=1e-12)  # point masses at the link ends
        np.testing.assert_allclose(g.end_effector, tip, atol=1e-12)
        np.testing.assert_allclose(g.links[0], [[0, 0], elbow, elbow], atol=1e-12)
        np.testing.assert_allclose(g.links[1], [elbow, tip, tip], atol=1e-12)


def test_rp_arm_drawing_slides_link_2_along_link_1():
    L1 = 0.8
    chain = rd.robots.rp_arm(L1=L1)
    for th1, th2 in [(0.0, 1.5), (0.7, 0.3), (2.0, 2.5)]:
        g = arm_geometry(chain, [th1, th2])
        u = np.array([np.cos(th1), np.sin(th1)])
        assert g.joint_types == ("R", "P")
        np.testing.assert_allclose(g.coms, [L1 * u, th2 * u], atol=1e-12)
        np.testing.assert_allclose(g.end_effector, th2 * u, atol=1e-12)  # {3} sits at link 2's CoM (x2, y2)
        np.testing.assert_allclose(g.joints, [[0, 0], [0, 0]], atol=1e-12)  # the slide's foot, on the arm
        for pts in g.links:  # every drawn point lies on the arm's line through joint 1
            np.testing.assert_allclose(u[0] * pts[:, 1] - u[1] * pts[:, 0], 0.0, atol=1e-12)


def test_planar_3r_links_join_joint_to_joint():
    chain = rd.robots.planar_nr(3, lengths=(1.0, 0.5, 0.3), com=0.5)
    g = arm_geometry(chain, [0.3, -0.4, 1.0])
    for i in range(2):
        np.testing.assert_allclose(g.links[i, 2], g.joints[i + 1], atol=1e-12)
        np.testing.assert_allclose(g.links[i, 1], (g.joints[i] + g.joints[i + 1]) / 2, atol=1e-12)
    np.testing.assert_allclose(g.links[2, 2], g.end_effector, atol=1e-12)


@pytest.mark.parametrize("robot", [rd.robots.ur5, rd.robots.mr_3link])
def test_arm_drawing_rejects_spatial_robots(robot):
    with pytest.raises(ValueError, match="not a planar arm"):
        check_planar(robot())
    with pytest.raises(ValueError, match="not a planar arm"):
        arm_geometry(robot(), np.zeros(robot().n))


def test_arm_drawing_checks_theta_shape():
    with pytest.raises(ValueError, match=r"theta has shape \(3,\), expected \(2,\)"):
        arm_geometry(rd.robots.planar_2r(), [0.0, 0.0, 0.0])


def test_geometry_imports_no_plotting_or_widget_package():
    import subprocess
    import sys

    code = ("import sys, robodyn.widgets as w; w.ellipse([[2, 0], [0, 1]]); "
            "print(any(m in sys.modules for m in ('matplotlib', 'ipywidgets')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_docstring_examples_hold():
    import doctest

    from robodyn.widgets import ellipses, geometry

    for module in (geometry, ellipses):
        result = doctest.testmod(module, extraglobs={"rd": rd, "np": np})
        assert result.attempted > 0 and result.failed == 0, module.__name__
