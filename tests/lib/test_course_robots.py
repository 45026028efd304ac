"""The course's robots: their closed-form dynamics (Exercise 1 (f), Exercise 3, Exercise 10) against the
numeric algorithms, for random parameter values."""

import numpy as np
import pytest

import robodyn as rd


@pytest.fixture(params=range(4))
def rng(request):
    return np.random.default_rng(request.param)


def test_rp_arm_matches_exercise_1f(rng):
    m1, m2, I1, I2, L1, g = rng.uniform(0.5, 3, 6)
    arm = rd.robots.rp_arm(m1=m1, m2=m2, I1=I1, I2=I2, L1=L1, g=g)
    th1, th2 = rng.uniform(-np.pi, np.pi), rng.uniform(0.1, 3)
    dth1, dth2 = rng.uniform(-2, 2, 2)
    th, dth = [th1, th2], [dth1, dth2]
    np.testing.assert_allclose(rd.mass_matrix(arm, th), np.diag([I1 + I2 + m1 * L1**2 + m2 * th2**2, m2]),
                               atol=1e-12)
    np.testing.assert_allclose(rd.velocity_quadratic_forces(arm, th, dth),
                               [2 * m2 * th2 * dth1 * dth2, -m2 * th2 * dth1**2], atol=1e-12)
    np.testing.assert_allclose(rd.gravity_forces(arm, th),
                               [(m1 * L1 + m2 * th2) * g * np.cos(th1), m2 * g * np.sin(th1)], atol=1e-12)
    # potential energy P = m1 g y1 + m2 g y2 with y1 = L1 sin th1, y2 = th2 sin th1 (Exercise 1 (b))
    np.testing.assert_allclose(rd.potential_energy(arm, th), (m1 * L1 + m2 * th2) * g * np.sin(th1), atol=1e-12)


def test_rp_arm_end_effector_is_the_centre_of_mass_of_link_2(rng):
    arm = rd.robots.rp_arm()
    th1, th2 = rng.uniform(-np.pi, np.pi), rng.uniform(0.1, 3)
    T = rd.end_effector_frame(arm, [th1, th2])
    np.testing.assert_allclose(T[:2, 3], [th2 * np.cos(th1), th2 * np.sin(th1)], atol=1e-12)
    # Exercise 10's Jacobian of (x2, y2)
    J = rd.point_jacobian(arm, [th1, th2])[:2]
    np.testing.assert_allclose(J, [[-th2 * np.sin(th1), np.cos(th1)], [th2 * np.cos(th1), np.sin(th1)]], atol=1e-12)


def test_rp_arm_task_space_mass_matrix_at_theta1_zero_is_exercise_10s(rng):
    m1, m2, I1, I2, L1 = rng.uniform(0.5, 3, 5)
    arm = rd.robots.rp_arm(m1=m1, m2=m2, I1=I1, I2=I2, L1=L1)
    th2 = rng.uniform(0.2, 5)
    th = [0.0, th2]
    J = rd.point_jacobian(arm, th)[:2]
    Lam = rd.task_space_mass_matrix(arm, th, J=J)
    np.testing.assert_allclose(Lam, np.diag([m2, (I1 + I2 + m1 * L1**2 + m2 * th2**2) / th2**2]), rtol=1e-12)


def test_planar_2r_mass_matrix_is_exercise_3s(rng):
    m1, m2, L1, L2 = rng.uniform(0.5, 3, 4)
    arm = rd.robots.planar_2r(m1=m1, m2=m2, L1=L1, L2=L2)
    th = rng.uniform(-np.pi, np.pi, 2)
    c2 = np.cos(th[1])
    M = [[m1 * L1**2 + m2 * (L1**2 + 2 * L1 * L2 * c2 + L2**2), m2 * (L1 * L2 * c2 + L2**2)],
         [m2 * (L1 * L2 * c2 + L2**2), m2 * L2**2]]
    np.testing.assert_allclose(rd.mass_matrix(arm, th), M, atol=1e-12)


def test_planar_2r_velocity_products_have_the_signs_the_course_explains(rng):
    # c = (-m2 L1 L2 s2 (2 dth1 dth2 + dth2^2), m2 L1 L2 s2 dth1^2) for the point-mass 2R arm
    m1, m2, L1, L2 = rng.uniform(0.5, 3, 4)
    arm = rd.robots.planar_2r(m1=m1, m2=m2, L1=L1, L2=L2)
    th = [rng.uniform(-np.pi, np.pi), rng.uniform(0.2, 2.9)]  # sin(theta2) > 0
    d1, d2 = rng.uniform(0.2, 2, 2)
    k = m2 * L1 * L2 * np.sin(th[1])
    np.testing.assert_allclose(rd.velocity_quadratic_forces(arm, th, [d1, d2]),
                               [-k * (2 * d1 * d2 + d2**2), k * d1**2], atol=1e-12)
    only1 = rd.velocity_quadratic_forces(arm, th, [d1, 0])
    only2 = rd.velocity_quadratic_forces(arm, th, [0, d2])
    assert abs(only1[0]) < 1e-12 and only1[1] > 0  # only dth1: joint 2 pushes, joint 1 needs nothing
    assert only2[0] < 0 and abs(only2[1]) < 1e-12  # only dth2: joint 1 needs a (negative) torque, joint 2 none


@pytest.mark.parametrize("n", [1, 2, 3, 5])
def test_planar_nr_with_point_masses_has_the_classical_mass_matrix(n):
    rng = np.random.default_rng(n)
    L, m = rng.uniform(0.5, 2, n), rng.uniform(0.5, 2, n)
    arm = rd.robots.planar_nr(n, lengths=L, masses=m)
    th = rng.uniform(-np.pi, np.pi, n)
    # M = sum_k m_k J_k^T J_k with J_k the Jacobian of mass k's position
    M = np.zeros((n, n))
    phi = np.cumsum(th)
    for k in range(n):
        Jk = np.zeros((2, n))
        for j in range(k + 1):
            Jk[0, j] = -np.sum(L[j:k + 1] * np.sin(phi[j:k + 1]))
            Jk[1, j] = np.sum(L[j:k + 1] * np.cos(phi[j:k + 1]))
        M += m[k] * Jk.T @ Jk
    np.testing.assert_allclose(rd.mass_matrix(arm, th), M, atol=1e-12)


def test_planar_nr_rods_have_inertia_m_L2_over_3_about_the_joint():
    L, m = 1.7, 2.3
    rod = rd.robots.planar_nr(1, lengths=L, masses=m, com=0.5, inertias=m * L**2 / 12)
    np.testing.assert_allclose(rd.mass_matrix(rod, [0.4]), [[m * L**2 / 3]], rtol=1e-12)


def test_ur5_at_home_has_the_mr_frames():
    ur5 = rd.robots.ur5()
    T = rd.end_effector_frame(ur5, np.zeros(6))
    # MR Example 4.5: the UR5's end effector at home, W1 = 0.109, W2 = 0.082, L1 = 0.425, L2 = 0.392, H1 = 0.089, H2 = 0.095
    np.testing.assert_allclose(T[:3, 3], [0.817, 0.191, -0.006], atol=2e-3)
