"""Oracle: robodyn agrees with the modern_robotics package (the book's own code, an independent
implementation) to 1e-9 on random states of the UR5, the MR 3-link robot and random chains."""

import modern_robotics as mr
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from randchains import chain as random_chain
from randchains import state

import robodyn as rd

ROBOTS = {"ur5": rd.robots.ur5, "mr_3link": rd.robots.mr_3link}
TOL = dict(rtol=1e-9, atol=1e-9)


def _mr(chain):
    return chain.M_list, chain.G_list, chain.S_list


def _check_all(chain, rng):
    th, dth, ddth, tau, F = state(rng, chain.n)
    g = chain.gravity
    data = _mr(chain)
    np.testing.assert_allclose(rd.inverse_dynamics(chain, th, dth, ddth, F_tip=F),
                               mr.InverseDynamics(th, dth, ddth, g, F, *data), **TOL)
    Mref = mr.MassMatrix(th, *data)
    np.testing.assert_allclose(rd.mass_matrix(chain, th), Mref, **TOL)
    np.testing.assert_allclose(rd.mass_matrix(chain, th, method="columns"), Mref, **TOL)
    np.testing.assert_allclose(rd.velocity_quadratic_forces(chain, th, dth), mr.VelQuadraticForces(th, dth, *data),
                               **TOL)
    np.testing.assert_allclose(rd.gravity_forces(chain, th), mr.GravityForces(th, g, *data), **TOL)
    np.testing.assert_allclose(rd.end_effector_forces(chain, th, F), mr.EndEffectorForces(th, F, *data), **TOL)
    ref = mr.ForwardDynamics(th, dth, tau, g, F, *data)
    scale = max(1.0, float(np.max(np.abs(ref))))
    for method in ("aba", "solve"):
        np.testing.assert_allclose(rd.forward_dynamics(chain, th, dth, tau, F_tip=F, method=method), ref,
                                   rtol=1e-9, atol=1e-9 * scale)


@pytest.mark.parametrize("robot", sorted(ROBOTS))
@pytest.mark.parametrize("seed", range(5))
def test_dynamics_agree_with_modern_robotics(robot, seed):
    _check_all(ROBOTS[robot](), np.random.default_rng(seed))


@given(seed=st.integers(0, 2**31 - 1))
def test_dynamics_agree_with_modern_robotics_on_random_chains(seed):
    _check_all(random_chain(seed), np.random.default_rng(seed + 1))


@pytest.mark.parametrize("seed", range(3))
def test_kinematics_agree_with_modern_robotics(seed):
    chain = rd.robots.ur5()
    th = np.random.default_rng(seed).uniform(-np.pi, np.pi, 6)
    M_ee = chain.M_home[-1]
    np.testing.assert_allclose(rd.end_effector_frame(chain, th), mr.FKinSpace(M_ee, chain.S_list, th), atol=1e-12)
    np.testing.assert_allclose(rd.space_jacobian(chain, th), mr.JacobianSpace(chain.S_list, th), atol=1e-12)
    B_list = mr.Adjoint(mr.TransInv(M_ee)) @ chain.S_list
    np.testing.assert_allclose(rd.body_jacobian(chain, th), mr.JacobianBody(B_list, th), atol=1e-12)


@given(seed=st.integers(0, 2**31 - 1))
def test_spatial_algebra_agrees_with_modern_robotics(seed):
    rng = np.random.default_rng(seed)
    S = rng.normal(size=6)
    theta = rng.uniform(-3, 3)
    w = S[:3]
    S[3:] -= (S[3:] @ w) / (w @ w) * w  # a revolute screw (w . v = 0), |w| != 1 in general
    T = rd.exp6(S, theta)
    np.testing.assert_allclose(T, mr.MatrixExp6(mr.VecTose3(S * theta)), atol=1e-10)
    np.testing.assert_allclose(rd.Ad(T), mr.Adjoint(T), atol=1e-12)
    np.testing.assert_allclose(rd.trans_inv(T), mr.TransInv(T), atol=1e-12)
    np.testing.assert_allclose(rd.ad(S), mr.ad(S), atol=0)
    np.testing.assert_allclose(rd.exp3(w * theta), mr.MatrixExp3(mr.VecToso3(w * theta)), atol=1e-12)
    np.testing.assert_allclose(rd.skew(w), mr.VecToso3(w), atol=0)


def test_simulation_agrees_with_mr_forward_dynamics_trajectory_for_euler():
    chain = rd.robots.mr_3link()
    rng = np.random.default_rng(4)
    th0, dth0 = rng.uniform(-1, 1, (2, 3))
    steps, dt = 20, 0.01
    taus = rng.uniform(-1, 1, (steps, 3))
    Ftips = np.zeros((steps, 6))
    ref_th, ref_dth = mr.ForwardDynamicsTrajectory(th0, dth0, taus, chain.gravity, Ftips, *_mr(chain), dt, 1)
    traj = rd.simulate(chain, th0, dth0, taus, dt, steps, integrator="euler")
    # MR records the state before each step: rows 0..steps-1 of ours
    np.testing.assert_allclose(traj.theta[:steps], ref_th, atol=1e-10)
    np.testing.assert_allclose(traj.dtheta[:steps], ref_dth, atol=1e-10)


def test_simulation_with_a_tip_wrench_agrees_with_mr_forward_dynamics_trajectory():
    # the same Euler steps as MR's ForwardDynamicsTrajectory, now with a nonzero constant Ftipmat
    chain = rd.robots.mr_3link()
    rng = np.random.default_rng(6)
    th0, dth0 = rng.uniform(-1, 1, (2, 3))
    steps, dt = 20, 0.01
    taus = rng.uniform(-1, 1, (steps, 3))
    F_tip = np.array([1.0, -2.0, 0.5, 8.0, -5.0, 6.0])
    ref_th, ref_dth = mr.ForwardDynamicsTrajectory(th0, dth0, taus, chain.gravity, np.tile(F_tip, (steps, 1)),
                                                   *_mr(chain), dt, 1)
    traj = rd.simulate(chain, th0, dth0, taus, dt, steps, integrator="euler", F_tip=F_tip)
    np.testing.assert_allclose(traj.theta[:steps], ref_th, atol=1e-10)
    np.testing.assert_allclose(traj.dtheta[:steps], ref_dth, atol=1e-10)
    free = rd.simulate(chain, th0, dth0, taus, dt, steps, integrator="euler")
    assert np.abs(free.dtheta[:steps] - ref_dth).max() > 1e-2  # the wrench matters at this size


@pytest.mark.parametrize("seed", range(3))
def test_dynamics_use_the_gravity_they_are_given_as_modern_robotics_does(seed):
    # g differs from chain.gravity (direction and size), so a function that fell back to chain.gravity fails
    chain = rd.robots.ur5()
    rng = np.random.default_rng(seed)
    th, dth, ddth, tau, F = state(rng, chain.n)
    g = rng.normal(size=3) * 5
    data = _mr(chain)
    np.testing.assert_allclose(rd.inverse_dynamics(chain, th, dth, ddth, g=g, F_tip=F),
                               mr.InverseDynamics(th, dth, ddth, g, F, *data), **TOL)
    np.testing.assert_allclose(rd.gravity_forces(chain, th, g=g), mr.GravityForces(th, g, *data), **TOL)
    ref = mr.ForwardDynamics(th, dth, tau, g, F, *data)
    for method in ("aba", "solve"):
        np.testing.assert_allclose(rd.forward_dynamics(chain, th, dth, tau, g=g, F_tip=F, method=method), ref,
                                   rtol=1e-9, atol=1e-9 * max(1.0, float(np.max(np.abs(ref)))))
