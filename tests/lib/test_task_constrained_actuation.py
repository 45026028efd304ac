"""Task-space dynamics, constrained dynamics and actuators: each checked against joint-space dynamics."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from randchains import chain as random_chain
from randchains import state

import robodyn as rd

seeds = st.integers(0, 2**31 - 1)


@pytest.mark.parametrize("seed", range(4))
def test_task_space_dynamics_reproduce_joint_space_dynamics_on_the_ur5(seed):
    ur5 = rd.robots.ur5()
    th, dth, ddth, *_ = state(np.random.default_rng(seed), 6)
    J = rd.body_jacobian(ur5, th)
    dV = J @ ddth + rd.body_jacobian_dot_dtheta(ur5, th, dth)
    F = rd.task_space_wrench(ur5, th, dth, dV)
    np.testing.assert_allclose(J.T @ F, rd.inverse_dynamics(ur5, th, dth, ddth), rtol=1e-7, atol=1e-7)
    M = rd.mass_matrix(ur5, th)
    Jinv = np.linalg.inv(J)
    np.testing.assert_allclose(rd.task_space_mass_matrix(ur5, th), Jinv.T @ M @ Jinv, rtol=1e-7, atol=1e-7)


@given(seeds)
def test_task_space_dynamics_of_a_planar_point_reproduce_joint_space_dynamics(seed):
    rng = np.random.default_rng(seed)
    arm = rd.robots.planar_2r(*rng.uniform(0.5, 2, 4))
    th = np.array([rng.uniform(-np.pi, np.pi), rng.uniform(0.3, 2.8) * rng.choice([-1, 1])])
    dth, ddth = rng.uniform(-2, 2, (2, 2))
    J = rd.point_jacobian(arm, th)[:2]
    Jd = rd.point_jacobian_dot_dtheta(arm, th, dth)[:2]
    a = J @ ddth + Jd
    f = rd.task_space_wrench(arm, th, dth, a, J=J, Jdot_dtheta=Jd)
    np.testing.assert_allclose(J.T @ f, rd.inverse_dynamics(arm, th, dth, ddth), rtol=1e-8, atol=1e-8)


def test_task_space_mass_matrix_is_the_dynamically_consistent_one_for_redundant_tasks():
    arm = rd.robots.planar_nr(3)
    th = np.array([0.3, 0.8, -0.5])
    J = rd.point_jacobian(arm, th)[:2]  # 2 x 3: redundant
    M = rd.mass_matrix(arm, th)
    Lam = rd.task_space_mass_matrix(arm, th, J=J)
    np.testing.assert_allclose(Lam, np.linalg.inv(J @ np.linalg.solve(M, J.T)), rtol=1e-12)
    np.testing.assert_allclose(Lam, Lam.T, atol=1e-12)
    assert np.all(np.linalg.eigvalsh(Lam) > 0)


def test_task_space_mass_matrix_refuses_singular_configurations():
    arm = rd.robots.planar_2r()
    J = rd.point_jacobian(arm, [0.4, 0.0])[:2]  # straight arm
    with pytest.raises(ValueError, match="singular"):
        rd.task_space_mass_matrix(arm, [0.4, 0.0], J=J)
    with pytest.raises(ValueError, match="not full row rank"):
        rd.task_space_mass_matrix(arm, [0.4, 1.0])  # default 6 x 2 body Jacobian


def _slider_constraint(th):
    """Keep the 2R arm's tip on the line y = 0.5: A = d(y_tip)/dtheta."""
    return rd.point_jacobian(rd.robots.planar_2r(), th)[1:2]


@given(seeds)
def test_constrained_accelerations_satisfy_the_constraint_and_P_annihilates_AT_lambda(seed):
    rng = np.random.default_rng(seed)
    arm = rd.robots.planar_2r()
    th = np.array([rng.uniform(-1, 1), rng.uniform(0.4, 2.5)])
    A = _slider_constraint(th)[0]
    free = np.array([A[1], -A[0]])  # a velocity along the constraint
    dth = free * rng.uniform(-1, 1)
    tau = rng.uniform(-3, 3, 2)
    dd, lam = rd.constrained_forward_dynamics(arm, th, dth, tau, _slider_constraint)
    H = 1e-6
    Adot = (_slider_constraint(th + H * dth) - _slider_constraint(th - H * dth)) / (2 * H)
    np.testing.assert_allclose(A @ dd + (Adot @ dth)[0], 0, atol=1e-6)
    P = rd.constraint_projector(arm, th, _slider_constraint)
    np.testing.assert_allclose(P @ A[:, None] * lam, 0, atol=1e-9)
    assert np.linalg.matrix_rank(P, tol=1e-9) == 1
    # tau = M dd + h + A^T lam, and constrained inverse dynamics returns the motion part P tau
    np.testing.assert_allclose(rd.inverse_dynamics(arm, th, dth, dd) + A * lam, tau, atol=1e-8)
    np.testing.assert_allclose(rd.constrained_inverse_dynamics(arm, th, dth, dd, _slider_constraint), P @ tau,
                               atol=1e-8)


def test_constrained_forward_dynamics_accepts_an_exact_Adot_function():
    arm = rd.robots.planar_2r()
    th, dth, tau = np.array([0.2, 1.1]), np.array([0.3, -0.3]), np.array([1.0, -0.5])
    A_lin = np.array([[1.0, 1.0]])  # theta1 + theta2 = const: the second link keeps its orientation
    dd, lam = rd.constrained_forward_dynamics(arm, th, dth, tau, A_lin, Adot_dtheta=lambda q, dq: np.zeros(1))
    np.testing.assert_allclose(dd[0] + dd[1], 0, atol=1e-12)


def test_rotor_inertia_adds_G2_Irotor_to_the_diagonal_of_M():
    ur5 = rd.robots.ur5()
    G = np.array([100, 100, 100, 50, 50, 50.0])
    Ir = np.full(6, 1e-5)
    geared = rd.geared(ur5, gear_ratio=G, rotor_inertia=Ir)
    th = np.linspace(-1, 1, 6)
    np.testing.assert_allclose(rd.mass_matrix(geared, th) - rd.mass_matrix(ur5, th), np.diag(G**2 * Ir), atol=1e-12)
    np.testing.assert_allclose(rd.mass_matrix(geared, th, method="columns"), rd.mass_matrix(geared, th), atol=1e-10)


@given(seeds)
def test_actuators_enter_inverse_and_forward_dynamics_consistently(seed):
    chain, (th, dth, ddth, tau, _) = random_chain(seed), state(np.random.default_rng(seed), 5)
    n = chain.n
    th, dth, ddth, tau = th[:n], dth[:n], ddth[:n], tau[:n]
    rng = np.random.default_rng(seed + 3)
    act = rd.Actuators.make(n, rng.uniform(1, 50, n), rng.uniform(0, 1e-3, n), rng.uniform(0, 0.5, n),
                            rng.uniform(0, 0.5, n))
    geared = chain.with_actuators(act)
    extra = act.gear_ratio**2 * act.rotor_inertia * ddth + act.viscous * dth + act.coulomb * np.sign(dth)
    np.testing.assert_allclose(rd.inverse_dynamics(geared, th, dth, ddth) - rd.inverse_dynamics(chain, th, dth, ddth),
                               extra, atol=1e-9)
    np.testing.assert_allclose(rd.actuation.friction_torques(geared, dth),
                               act.viscous * dth + act.coulomb * np.sign(dth))
    for method in ("aba", "solve"):
        dd = rd.forward_dynamics(geared, th, dth, tau, method=method)
        np.testing.assert_allclose(rd.inverse_dynamics(geared, th, dth, dd), tau, rtol=1e-8, atol=1e-8)
    np.testing.assert_allclose(rd.kinetic_energy(geared, th, dth), 0.5 * dth @ rd.mass_matrix(geared, th) @ dth,
                               rtol=1e-10)


def test_high_gearing_makes_the_mass_matrix_nearly_diagonal():
    arm = rd.robots.planar_2r()
    th = [0.3, 0.5]

    def coupling(G):
        M = rd.mass_matrix(rd.geared(arm, G, 1e-3), th)
        return abs(M[0, 1]) / np.sqrt(M[0, 0] * M[1, 1])

    assert coupling(100) < coupling(10) < coupling(1)
    assert coupling(100) < 0.2 * coupling(1)


def test_motor_torques_account_for_gear_ratio_and_efficiency():
    arm = rd.geared(rd.robots.planar_2r(), gear_ratio=[10, 20], rotor_inertia=0, efficiency=0.8)
    tau = np.array([4.0, -2.0])
    np.testing.assert_allclose(rd.actuation.motor_torques(arm, tau), tau / (0.8 * np.array([10, 20])))
    # the second joint is back-driven (tau . dtheta < 0): the gearbox loss now helps the motor
    mt = rd.actuation.motor_torques(arm, tau, dtheta=[1.0, 1.0])
    np.testing.assert_allclose(mt, [4 / (0.8 * 10), 0.8 * -2 / 20])
    np.testing.assert_allclose(rd.actuation.motor_speeds(arm, [1.0, 2.0]), [10, 40])
