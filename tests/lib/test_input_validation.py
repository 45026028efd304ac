"""Bad input gets a ValueError that names the argument and says what was expected, never a wrong answer."""

import numpy as np
import pytest

import robodyn as rd

UR5 = rd.robots.ur5()


def _data(chain=UR5):
    return [np.array(x) for x in (chain.M_list, chain.G_list, chain.S_list)]


def test_transposed_S_list_is_named_and_the_fix_suggested():
    M, G, S = _data(rd.robots.mr_3link())
    with pytest.raises(ValueError, match=r"S_list has shape \(3, 6\).*transposed"):
        rd.OpenChain(M, G, S.T)


def test_missing_end_effector_frame_is_named():
    M, G, S = _data()
    with pytest.raises(ValueError, match=r"M_list has shape \(6, 4, 4\), expected \(7, 4, 4\).*end-effector"):
        rd.OpenChain(M[:-1], G, S)


def test_negative_mass_is_refused():
    M, G, S = _data()
    G[2, 3:, 3:] = -np.eye(3)
    with pytest.raises(ValueError, match=r"G_list\[2\].*mass must be positive"):
        rd.OpenChain(M, G, S)


def test_rotational_inertia_that_is_not_positive_semidefinite_is_refused():
    M, G, S = _data()
    G[1, :3, :3] = np.diag([0.1, 0.1, -0.05])
    with pytest.raises(ValueError, match=r"G_list\[1\].*positive semi-definite"):
        rd.OpenChain(M, G, S)


def test_triangle_inequality_is_enforced_and_a_planar_link_gets_the_lamina_hint():
    M, G, S = _data(rd.robots.planar_2r())
    G[0, :3, :3] = np.diag([0.0, 0.0, 0.4])
    with pytest.raises(ValueError, match=r"triangle inequality.*diag\(I/2, I/2, I\) = diag\(0.2, 0.2, 0.4\)"):
        rd.OpenChain(M, G, S)
    G[0, :3, :3] = np.diag([0.1, 0.1, 0.5])
    with pytest.raises(ValueError, match="triangle inequality"):
        rd.OpenChain(M, G, S)


def test_point_masses_are_allowed():
    chain = rd.robots.planar_2r()
    assert np.all(chain.G_list[:, :3, :3] == 0)


def test_asymmetric_spatial_inertia_is_refused():
    M, G, S = _data()
    G[0, 0, 1] = 0.01
    with pytest.raises(ValueError, match=r"G_list\[0\] is not symmetric"):
        rd.OpenChain(M, G, S)


def test_non_rigid_transforms_are_refused():
    M, G, S = _data()
    M[3, :3, :3] *= 1.1
    with pytest.raises(ValueError, match=r"M_list\[3\] is not a rigid transform"):
        rd.OpenChain(M, G, S)
    M, G, S = _data()
    M[2, 3, 0] = 1
    with pytest.raises(ValueError, match=r"M_list\[2\] is not a homogeneous transform"):
        rd.OpenChain(M, G, S)


def test_helical_and_zero_screws_are_refused():
    M, G, S = _data()
    S[:, 1] = [0, 1, 0, 0, 0.3, 0]  # w . v != 0
    with pytest.raises(ValueError, match=r"S_list\[:, 1\].*neither revolute nor prismatic"):
        rd.OpenChain(M, G, S)
    S[:, 1] = 0
    with pytest.raises(ValueError, match=r"S_list\[:, 1\] is zero"):
        rd.OpenChain(M, G, S)


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_nan_or_inf_in_theta_is_refused(bad):
    th = np.zeros(6)
    th[2] = bad
    with pytest.raises(ValueError, match="theta contains NaN or infinite"):
        rd.inverse_dynamics(UR5, th, np.zeros(6), np.zeros(6))


def test_wrong_state_shapes_name_the_argument_and_the_expected_shape():
    with pytest.raises(ValueError, match=r"dtheta has shape \(5,\), expected \(6,\) or \(N, 6\)"):
        rd.inverse_dynamics(UR5, np.zeros(6), np.zeros(5), np.zeros(6))
    with pytest.raises(ValueError, match=r"theta has shape \(6, 2\)"):
        rd.mass_matrix(UR5, np.zeros((6, 2)))
    with pytest.raises(ValueError, match="batch dimensions do not match"):
        rd.inverse_dynamics(UR5, np.zeros((3, 6)), np.zeros((4, 6)), np.zeros(6))


def test_a_3_vector_where_a_wrench_is_expected_is_refused():
    with pytest.raises(ValueError, match=r"F_tip has shape \(3,\), expected \(6,\): a wrench \[m; f\]"):
        rd.inverse_dynamics(UR5, np.zeros(6), np.zeros(6), np.zeros(6), F_tip=[0, 0, 1])


def test_gravity_must_be_a_3_vector():
    with pytest.raises(ValueError, match=r"g has shape \(6,\), expected \(3,\)"):
        rd.gravity_forces(UR5, np.zeros(6), g=np.zeros(6))


def test_unknown_methods_are_named():
    with pytest.raises(ValueError, match="method='newton' is not known"):
        rd.mass_matrix(UR5, np.zeros(6), method="newton")
    with pytest.raises(ValueError, match="integrator='leapfrog' is not known"):
        rd.simulate(UR5, np.zeros(6), np.zeros(6), np.zeros(6), 0.01, 3, integrator="leapfrog")


def test_strings_and_none_are_refused_clearly():
    with pytest.raises(ValueError, match="theta is None"):
        rd.mass_matrix(UR5, None)
    with pytest.raises(ValueError, match="theta could not be read as an array of numbers"):
        rd.mass_matrix(UR5, ["a"] * 6)


def test_integer_inputs_are_not_truncated():
    arm = rd.robots.planar_2r()
    a = rd.inverse_dynamics(arm, [0, 1], [1, 2], [3, 4])
    b = rd.inverse_dynamics(arm, [0.0, 1.0], [1.0, 2.0], [3.0, 4.0])
    np.testing.assert_array_equal(a, b)
    assert a.dtype == np.float64 and np.any(a != np.round(a))
    np.testing.assert_array_equal(rd.mass_matrix(arm, [0, 1]), rd.mass_matrix(arm, [0.0, 1.0]))


def test_simulation_arguments_are_checked():
    arm = rd.robots.planar_2r()
    with pytest.raises(ValueError, match="dt = -0.1: the time step must be positive"):
        rd.simulate(arm, [0, 0], [0, 0], [0, 0], -0.1, 3)
    with pytest.raises(ValueError, match="steps = 2.5"):
        rd.simulate(arm, [0, 0], [0, 0], [0, 0], 0.1, 2.5)
    with pytest.raises(ValueError, match=r"tau has shape \(4, 2\), expected \(2,\), a \(3, 2\) schedule"):
        rd.simulate(arm, [0, 0], [0, 0], np.zeros((4, 2)), 0.1, 3)
    with pytest.raises(ValueError, match=r"tau\(t, theta, dtheta\) returned shape \(3,\)"):
        rd.simulate(arm, [0, 0], [0, 0], lambda t, q, dq: np.zeros(3), 0.1, 3)


def test_link_numbers_and_points_are_checked():
    arm = rd.robots.planar_2r()
    with pytest.raises(ValueError, match="link = 4: expected a link number 1..2, or 3 / None"):
        rd.point_jacobian(arm, [0, 0], link=4)
    with pytest.raises(ValueError, match=r"point has shape \(2,\), expected \(3,\)"):
        rd.point_jacobian(arm, [0, 0], point=[1, 0])


def test_task_jacobian_shape_is_checked_and_own_J_needs_its_Jdot():
    arm = rd.robots.planar_2r()
    with pytest.raises(ValueError, match=r"J has shape \(2, 3\), expected \(k, 2\)"):
        rd.task_space_mass_matrix(arm, [0, 1], J=np.ones((2, 3)))
    J = rd.point_jacobian(arm, [0, 1])[:2]
    with pytest.raises(ValueError, match="Jdot_dtheta is needed"):
        rd.task_space_bias(arm, [0, 1], [0, 0], J=J)


def test_constraint_matrix_shape_is_checked():
    arm = rd.robots.planar_2r()
    with pytest.raises(ValueError, match=r"A_con gives shape \(1, 3\), expected \(k, 2\)"):
        rd.constraint_projector(arm, [0, 1], np.ones((1, 3)))


def test_actuator_data_is_checked():
    with pytest.raises(ValueError, match=r"gear_ratio has shape \(3,\), expected a scalar or \(2,\)"):
        rd.Actuators.make(2, gear_ratio=[1, 2, 3])
    with pytest.raises(ValueError, match="efficiency must lie in"):
        rd.Actuators.make(2, efficiency=1.5)
    with pytest.raises(ValueError, match="carries no actuators"):
        rd.actuation.friction_torques(rd.robots.planar_2r(), [0, 0])


def test_spatial_functions_check_their_arguments():
    with pytest.raises(ValueError, match=r"I_b has shape \(2, 2\), expected \(3, 3\)"):
        rd.spatial_inertia(1.0, np.eye(2))
    with pytest.raises(ValueError, match="m = 0: a mass must be positive"):
        rd.spatial_inertia(0.0, np.eye(3))
    with pytest.raises(ValueError, match=r"V has shape \(3,\), expected \(\.\.\., 6\)"):
        rd.ad([1, 2, 3])
    with pytest.raises(ValueError, match="G_b is singular"):
        rd.rigid_body_acceleration(rd.spatial_inertia(1.0, np.zeros((3, 3))), np.zeros(6), np.ones(6))


def test_robot_parameters_are_checked():
    with pytest.raises(ValueError, match="n = 0"):
        rd.robots.planar_nr(0)
    with pytest.raises(ValueError, match="lengths must be positive"):
        rd.robots.planar_nr(2, lengths=[1, -1])
    with pytest.raises(ValueError, match="mass must be positive"):
        rd.robots.rp_arm(m1=-1)


def test_a_spatial_inertia_with_its_coupling_block_on_one_side_only_is_refused():
    # m [c] above the diagonal without its transpose below: no rigid body has it (G must equal G^T)
    M, G, S = _data()
    G[0, :3, 3:] = G[0, 3, 3] * rd.skew([0.01, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"G_list\[0\] is not symmetric"):
        rd.OpenChain(M, G, S)


def test_actuators_for_another_number_of_joints_are_refused():
    with pytest.raises(ValueError, match="actuators are given for 3 joints, expected 2"):
        rd.robots.planar_2r(actuators=rd.Actuators.make(3, gear_ratio=10.0))


def test_link_zero_is_the_base_not_a_link():
    with pytest.raises(ValueError, match="link = 0: expected a link number 1..2"):
        rd.point_jacobian(rd.robots.planar_2r(), [0, 0], link=0)


def test_a_zero_time_step_is_refused():
    # dt = 0 would "simulate" a motionless robot whatever the torques
    with pytest.raises(ValueError, match="dt = 0: the time step must be positive"):
        rd.simulate(rd.robots.planar_2r(), [0, 0], [0, 0], [1, 1], 0.0, 3)


def test_redundant_constraints_are_refused_with_the_fix():
    # theta1 + theta2 = const written twice: A M^-1 A^T (and the KKT matrix) is singular, lambda not unique
    arm = rd.robots.planar_2r()
    A = np.array([[1.0, 1.0], [2.0, 2.0]])
    with pytest.raises(ValueError, match="not independent.*remove the redundant rows"):
        rd.constraint_projector(arm, [0.2, 0.9], A)
    with pytest.raises(ValueError, match="not independent.*remove the redundant rows"):
        rd.constrained_forward_dynamics(arm, [0.2, 0.9], [0.5, -0.5], [1.0, 0.0], A)
