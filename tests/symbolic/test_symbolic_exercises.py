"""The course's worked results (Exercises 1, 2, 3 and 10), reproduced exactly by robodyn.symbolic.

Expected expressions are typed from the course text's solutions (../shared/seed, "Solutions", Exercise 1
(a)-(f), Exercise 2 (a)-(b), Exercise 3, Exercise 10 / 8.1(h)); "exactly" means
expand(result - expected) == 0.
"""

from __future__ import annotations

import sympy as sp
from symbolic_helpers import expand_is_zero

import robodyn.symbolic as rs
from robodyn.symbolic import (
    I1,
    I2,
    L1,
    L2,
    ddtheta1,
    ddtheta2,
    dtheta1,
    dtheta2,
    g,
    m,
    m1,
    m2,
    theta1,
    theta2,
)

q = (theta1, theta2)
cos, sin = sp.cos, sp.sin

# Exercise 1(f), from the course's solution
M_RP = sp.Matrix([[I1 + I2 + m1 * L1**2 + m2 * theta2**2, 0], [0, m2]])
C_RP = sp.Matrix([2 * m2 * theta2 * dtheta1 * dtheta2, -m2 * theta2 * dtheta1**2])
G_RP = sp.Matrix([(m1 * L1 + m2 * theta2) * g * cos(theta1), m2 * g * sin(theta1)])


def test_exercise_1a_rp_arm_centres_of_mass_and_their_velocities():
    p1, p2 = rs.com_positions(rs.rp_arm())
    v1, v2 = rs.com_velocities(rs.rp_arm())
    assert expand_is_zero(p1 - sp.Matrix([L1 * cos(theta1), L1 * sin(theta1)]))
    assert expand_is_zero(p2 - sp.Matrix([theta2 * cos(theta1), theta2 * sin(theta1)]))
    assert expand_is_zero(v1 - sp.Matrix([-L1 * dtheta1 * sin(theta1), L1 * dtheta1 * cos(theta1)]))
    assert expand_is_zero(v2 - sp.Matrix([dtheta2 * cos(theta1) - theta2 * dtheta1 * sin(theta1),
                                          dtheta2 * sin(theta1) + theta2 * dtheta1 * cos(theta1)]))


def test_exercise_1b_rp_arm_potential_energies_are_m_g_y():
    P1, P2 = rs.potential_energies(rs.rp_arm())
    assert expand_is_zero(P1 - m1 * g * L1 * sin(theta1))
    assert expand_is_zero(P2 - m2 * g * theta2 * sin(theta1))


def test_exercise_1c_rp_arm_kinetic_energies_include_rotation_of_both_links():
    K1, K2 = rs.kinetic_energies(rs.rp_arm())
    assert expand_is_zero(K1 - (I1 + m1 * L1**2) * dtheta1**2 / 2)
    assert expand_is_zero(K2 - ((I2 + m2 * theta2**2) * dtheta1**2 + m2 * dtheta2**2) / 2)


def test_exercise_1d_lagrangian_is_K1_plus_K2_minus_P1_minus_P2():
    arm = rs.rp_arm()
    K1, K2 = rs.kinetic_energies(arm)
    P1, P2 = rs.potential_energies(arm)
    assert expand_is_zero(rs.lagrangian(arm) - (K1 + K2 - P1 - P2))


def test_exercise_1e_single_lagrangian_term_gives_the_course_torques():
    tau = rs.euler_lagrange(m2 * theta2**2 * dtheta1**2 / 2, q)
    assert expand_is_zero(tau[0] - (m2 * theta2**2 * ddtheta1 + 2 * m2 * theta2 * dtheta1 * dtheta2))
    assert expand_is_zero(tau[1] - (-m2 * theta2 * dtheta1**2))


def test_exercise_1e_terms_are_mass_matrix_coriolis_and_centripetal_with_no_gravity():
    tau = rs.euler_lagrange(sp.Rational(1, 2) * m2 * theta2**2 * dtheta1**2, q)
    kinds = rs.classify_terms(tau, q).as_dict()
    assert set(kinds) == {0, 1}
    assert set(kinds[0]) == {rs.MASS_MATRIX, rs.CORIOLIS}
    assert expand_is_zero(kinds[0][rs.MASS_MATRIX] - m2 * theta2**2 * ddtheta1)
    assert expand_is_zero(kinds[0][rs.CORIOLIS] - 2 * m2 * theta2 * dtheta1 * dtheta2)
    assert set(kinds[1]) == {rs.CENTRIPETAL}
    assert expand_is_zero(kinds[1][rs.CENTRIPETAL] + m2 * theta2 * dtheta1**2)


def test_exercise_1f_full_lagrangian_gives_the_course_M_c_g():
    arm = rs.rp_arm()
    M, c, G = rs.decompose(rs.euler_lagrange(rs.lagrangian(arm), arm.q), arm.q)
    assert expand_is_zero(M - M_RP)
    assert expand_is_zero(c - C_RP)
    assert expand_is_zero(G - G_RP)


def test_exercise_1f_structured_derivation_gives_the_course_M_c_g():
    M, c, G = rs.equations_of_motion(rs.rp_arm())
    assert expand_is_zero(M - M_RP)
    assert expand_is_zero(c - C_RP)
    assert expand_is_zero(G - G_RP)


def test_exercise_1f_c_has_a_coriolis_term_in_tau1_and_a_centripetal_term_in_tau2():
    arm = rs.rp_arm()
    table = rs.velocity_product_terms(rs.equations_of_motion(arm).c, arm.q)
    assert [(t.row, t.kind, t.factor) for t in table] == [
        (0, rs.CORIOLIS, dtheta1 * dtheta2), (1, rs.CENTRIPETAL, dtheta1**2)]
    assert expand_is_zero(table[0].coefficient - 2 * m2 * theta2)
    assert expand_is_zero(table[1].coefficient + m2 * theta2)


def test_exercise_1f_gravity_terms_are_the_configuration_only_terms():
    arm = rs.rp_arm()
    gravity = rs.classify_terms(rs.euler_lagrange(rs.lagrangian(arm), arm.q), arm.q).of_kind(rs.GRAVITY)
    assert [t.row for t in gravity] == [0, 1]
    assert expand_is_zero(sp.Matrix([t.expr for t in gravity]) - G_RP)


def test_exercise_2a_component_torques():
    tau = rs.euler_lagrange(m * dtheta1 * dtheta2 * cos(theta2), q)
    assert expand_is_zero(tau[0] - (m * ddtheta2 * cos(theta2) - m * dtheta2**2 * sin(theta2)))
    assert expand_is_zero(tau[1] - m * ddtheta1 * cos(theta2))


def test_exercise_2b_component_mass_matrix_velocity_products_and_no_gravity():
    M1, c1, g1 = rs.decompose(rs.euler_lagrange(m * dtheta1 * dtheta2 * cos(theta2), q), q)
    assert expand_is_zero(M1 - sp.Matrix([[0, m * cos(theta2)], [m * cos(theta2), 0]]))
    assert expand_is_zero(c1 - sp.Matrix([-m * dtheta2**2 * sin(theta2), 0]))
    assert g1 == sp.zeros(2, 1)


def test_exercise_2_components_of_the_lagrangian_add_up_to_M_c_g():
    # M = M^1 + M^2 + ..., c = c^1 + c^2 + ...: the Euler-Lagrange equations are linear in L
    arm = rs.planar_2r()
    L = rs.lagrangian(arm)
    L1_part = m2 * L1 * L2 * cos(theta2) * dtheta1 * (dtheta1 + dtheta2)
    whole = rs.decompose(rs.euler_lagrange(L, q), q)
    parts = [rs.decompose(rs.euler_lagrange(x, q), q) for x in (L1_part, L - L1_part)]
    for k in range(3):
        assert expand_is_zero(whole[k] - parts[0][k] - parts[1][k])


def test_exercise_3_mass_matrix_of_the_2r_arm_with_point_masses():
    M = rs.mass_matrix(rs.planar_2r())
    expected = sp.Matrix([
        [m1 * L1**2 + m2 * (L1**2 + 2 * L1 * L2 * cos(theta2) + L2**2), m2 * (L1 * L2 * cos(theta2) + L2**2)],
        [m2 * (L1 * L2 * cos(theta2) + L2**2), m2 * L2**2],
    ])
    assert expand_is_zero(M - expected)


def test_2r_arm_spinning_joint_1_needs_a_centripetal_torque_at_joint_2_only():
    # course, Lagrangian part 2: with only dtheta1 != 0 joint 2 must push (c2 ~ dtheta1^2), joint 1 need not
    arm = rs.planar_2r()
    table = rs.velocity_product_terms(rs.velocity_quadratic_forces(arm), arm.q)
    kinds = {(t.row, t.factor): t.kind for t in table}
    assert kinds == {(0, dtheta1 * dtheta2): rs.CORIOLIS, (0, dtheta2**2): rs.CENTRIPETAL,
                     (1, dtheta1**2): rs.CENTRIPETAL}
    c2 = next(t for t in table if t.row == 1)
    assert expand_is_zero(c2.coefficient - m2 * L1 * L2 * sin(theta2))


def test_exercise_10_jacobian_of_the_rp_arm_at_the_centre_of_mass_of_link_2():
    J = rs.point_jacobian(rs.rp_arm(), 2, "com")
    expected = sp.Matrix([[-theta2 * sin(theta1), cos(theta1)], [theta2 * cos(theta1), sin(theta1)]])
    assert expand_is_zero(J - expected)
    assert J == rs.point_jacobian(rs.rp_arm())  # the RP arm's end effector is that point


def test_exercise_10_task_space_mass_matrix_of_the_rp_arm_at_theta1_zero():
    arm = rs.rp_arm()
    Lam = rs.task_space_mass_matrix(rs.mass_matrix(arm), rs.point_jacobian(arm, 2, "com"), at={theta1: 0})
    expected = sp.diag(m2, (I1 + I2 + m1 * L1**2 + m2 * theta2**2) / theta2**2)
    assert all(sp.cancel(e) == 0 for e in Lam - expected)


def test_exercise_10_apparent_mass_grows_without_bound_near_joint_1_and_tends_to_m2_far_away():
    arm = rs.rp_arm()
    Lam = rs.task_space_mass_matrix(rs.mass_matrix(arm), rs.point_jacobian(arm), at={theta1: 0})
    # the course's k = I1 + I2 + m1 L1^2 is a positive constant: say so to sympy
    positive = {s: sp.Symbol(s.name, positive=True) for s in (I1, I2, L1, m1, m2)}
    tangential = Lam[1, 1].xreplace(positive)
    assert sp.limit(tangential, theta2, 0, "+") == sp.oo
    assert sp.limit(tangential, theta2, sp.oo) == positive[m2]
    assert sp.limit(Lam[0, 0].xreplace(positive), theta2, sp.oo) == positive[m2]  # radial: m2 at every theta2
    assert Lam[0, 1] == 0 and Lam[1, 0] == 0  # principal axes along x and y
