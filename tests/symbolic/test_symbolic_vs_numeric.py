"""Symbolic and numeric dynamics are two implementations of one model: they must agree at random states.

The symbolic M, c, g (robodyn.symbolic, from the planar structure) are lambdified and compared with robodyn's
Newton-Euler based M, c, g of the same catalogue robot; random planar chains with revolute and prismatic
joints are compared with OpenChains built from the same link data.
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from symbolic_helpers import (
    ATOL,
    RTOL,
    numeric_c,
    numeric_g,
    numeric_M,
    numeric_twin,
    random_states,
    robot_pairs,
)

import robodyn as rd
import robodyn.symbolic as rs

PAIRS = robot_pairs()
IDS = [p[0] for p in PAIRS]


@pytest.mark.parametrize("name, chain, params, numeric", PAIRS, ids=IDS)
def test_lambdified_mass_matrix_equals_numeric_mass_matrix(name, chain, params, numeric, rng):
    theta, _, _ = random_states(rng, chain, 20)
    M_f = rs.to_numeric(rs.mass_matrix(chain), chain.q, params=params)
    np.testing.assert_allclose(M_f(theta), numeric_M(numeric, theta), rtol=RTOL, atol=ATOL)


@pytest.mark.parametrize("name, chain, params, numeric", PAIRS, ids=IDS)
def test_lambdified_velocity_products_equal_numeric_c(name, chain, params, numeric, rng):
    theta, dtheta, _ = random_states(rng, chain, 20)
    c_f = rs.to_numeric(rs.equations_of_motion(chain).c, chain.q, chain.dq, params=params)
    np.testing.assert_allclose(c_f(theta, dtheta)[..., 0], numeric_c(numeric, theta, dtheta),
                               rtol=RTOL, atol=ATOL)


@pytest.mark.parametrize("name, chain, params, numeric", PAIRS, ids=IDS)
def test_lambdified_gravity_forces_equal_numeric_g(name, chain, params, numeric, rng):
    theta, _, _ = random_states(rng, chain, 20)
    g_f = rs.to_numeric(rs.gravity_forces(chain), chain.q, params=params)
    np.testing.assert_allclose(g_f(theta)[..., 0], numeric_g(numeric, theta), rtol=RTOL, atol=ATOL)


@pytest.mark.parametrize("name, chain, params, numeric", PAIRS, ids=IDS)
def test_symbolic_equations_of_motion_reproduce_newton_euler_torques(name, chain, params, numeric, rng):
    theta, dtheta, ddtheta = random_states(rng, chain, 20)
    M, c, G = rs.equations_of_motion(chain)
    tau = M * sp.Matrix(chain.ddq) + c + G
    tau_f = rs.to_numeric(tau, chain.q, chain.dq, chain.ddq, params=params)
    np.testing.assert_allclose(tau_f(theta, dtheta, ddtheta)[..., 0],
                               rd.inverse_dynamics(numeric, theta, dtheta, ddtheta), rtol=RTOL, atol=ATOL)


@pytest.mark.parametrize("name, chain, params, numeric", PAIRS, ids=IDS)
def test_christoffel_symbols_equal_numeric_christoffel_symbols(name, chain, params, numeric, rng):
    theta, _, _ = random_states(rng, chain, 10)
    Gamma_f = rs.to_numeric(rs.christoffel_symbols(rs.mass_matrix(chain), chain.q), chain.q, params=params)
    np.testing.assert_allclose(Gamma_f(theta), rd.christoffel_symbols(numeric, theta), rtol=1e-8, atol=1e-9)


@pytest.mark.parametrize("name, chain, params, numeric", PAIRS, ids=IDS)
def test_end_effector_point_jacobian_equals_numeric(name, chain, params, numeric, rng):
    theta, _, _ = random_states(rng, chain, 10)
    J_f = rs.to_numeric(rs.point_jacobian(chain), chain.q, params=params)
    xy_rows = rd.point_jacobian(numeric, theta)[..., :2, :]
    np.testing.assert_allclose(J_f(theta), xy_rows, rtol=RTOL, atol=ATOL)


@pytest.mark.parametrize("name, chain, params, numeric", PAIRS[:2], ids=IDS[:2])
def test_task_space_mass_matrix_equals_numeric_for_two_joint_arms(name, chain, params, numeric, rng):
    theta, _, _ = random_states(rng, chain, 10)
    J = rs.point_jacobian(chain)
    Lam_f = rs.to_numeric(rs.task_space_mass_matrix(rs.mass_matrix(chain), J), chain.q, params=params)
    J_f = rs.to_numeric(J, chain.q, params=params)
    for th in theta:
        expected = rd.task_space_mass_matrix(numeric, th, J=J_f(th))
        np.testing.assert_allclose(Lam_f(th), expected, rtol=1e-8, atol=1e-9)


_link = st.builds(
    lambda joint, mass, inertia, length, com: rs.Link(joint, mass, inertia, length, com),
    st.sampled_from("RP"),
    st.floats(0.1, 3.0),
    st.one_of(st.just(0.0), st.floats(0.01, 0.5)),
    st.floats(0.0, 1.5),
    st.floats(0.0, 1.5),
)


@settings(max_examples=25, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(links=st.lists(_link, min_size=1, max_size=4), seed=st.integers(0, 2**31 - 1))
def test_random_planar_chains_with_revolute_and_prismatic_joints_match_newton_euler(links, seed):
    chain = rs.PlanarChain(links, g=9.81)
    numeric = numeric_twin(chain)
    rng = np.random.default_rng(seed)
    theta = rng.uniform(-np.pi, np.pi, (4, chain.n))
    dtheta = rng.normal(size=(4, chain.n))
    M, c, G = rs.equations_of_motion(chain)
    np.testing.assert_allclose(rs.to_numeric(M, chain.q)(theta), numeric_M(numeric, theta),
                               rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(rs.to_numeric(c, chain.q, chain.dq)(theta, dtheta)[..., 0],
                               numeric_c(numeric, theta, dtheta), rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(rs.to_numeric(G, chain.q)(theta)[..., 0], numeric_g(numeric, theta),
                               rtol=1e-9, atol=1e-9)
