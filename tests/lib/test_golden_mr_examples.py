"""Golden values: the examples in the docstrings of the Modern Robotics code library (modern_robotics 1.1.1,
core.py), reproduced by robodyn on the same robot (robots.mr_3link(), the docstrings' 3-link robot)."""

import numpy as np
import pytest

import robodyn as rd

THETA = [0.1, 0.1, 0.1]
DTHETA = [0.1, 0.2, 0.3]
DDTHETA = [2, 1.5, 1]
G = [0, 0, -9.8]
FTIP = [1, 1, 1, 1, 1, 1]


@pytest.fixture
def chain():
    return rd.robots.mr_3link()


def test_inverse_dynamics_matches_mr_docstring(chain):
    # core.py InverseDynamics, "Output"
    tau = rd.inverse_dynamics(chain, THETA, DTHETA, DDTHETA, g=G, F_tip=FTIP)
    np.testing.assert_allclose(tau, [74.69616155, -33.06766016, -3.23057314], atol=1e-8)


def test_rnea_trace_matches_mr_docstring(chain):
    tau = rd.rnea_trace(chain, THETA, DTHETA, DDTHETA, g=G, F_tip=FTIP).tau
    np.testing.assert_allclose(tau, [74.69616155, -33.06766016, -3.23057314], atol=1e-8)


@pytest.mark.parametrize("method", ["crba", "columns"])
def test_mass_matrix_matches_mr_docstring(chain, method):
    # core.py MassMatrix, "Output"
    expected = [[2.25433380e01, -3.07146754e-01, -7.18426391e-03],
                [-3.07146754e-01, 1.96850717e00, 4.32157368e-01],
                [-7.18426391e-03, 4.32157368e-01, 1.91630858e-01]]
    np.testing.assert_allclose(rd.mass_matrix(chain, THETA, method=method), expected, rtol=1e-8, atol=1e-10)


def test_velocity_quadratic_forces_match_mr_docstring(chain):
    # core.py VelQuadraticForces
    np.testing.assert_allclose(rd.velocity_quadratic_forces(chain, THETA, DTHETA),
                               [0.26453118, -0.05505157, -0.00689132], atol=1e-8)


def test_gravity_forces_match_mr_docstring(chain):
    # core.py GravityForces (g = (0, 0, -9.8), also the chain's own gravity)
    expected = [28.40331262, -37.64094817, -5.4415892]
    np.testing.assert_allclose(rd.gravity_forces(chain, THETA, g=G), expected, atol=1e-7)
    np.testing.assert_allclose(rd.gravity_forces(chain, THETA), expected, atol=1e-7)


def test_end_effector_forces_match_mr_docstring(chain):
    # core.py EndEffectorForces
    np.testing.assert_allclose(rd.end_effector_forces(chain, THETA, FTIP), [1.40954608, 1.85771497, 1.392409],
                               atol=1e-7)


@pytest.mark.parametrize("method", ["aba", "solve"])
def test_forward_dynamics_matches_mr_docstring(chain, method):
    # core.py ForwardDynamics, taulist = (0.5, 0.6, 0.7)
    dd = rd.forward_dynamics(chain, THETA, DTHETA, [0.5, 0.6, 0.7], g=G, F_tip=FTIP, method=method)
    np.testing.assert_allclose(dd, [-0.97392907, 25.58466784, -32.91499212], atol=1e-7)


def test_exp6_matches_mr_docstring():
    # core.py MatrixExp6: se3mat [[0,0,0,0],[0,0,-1.5708,2.3562],[0,1.5708,0,2.3562],[0,0,0,0]]
    # i.e. the screw S = (1, 0, 0, 0, 1.5, 1.5) (approximately pi/2 of rotation) at theta = 1.5708
    T = rd.exp6([1.5708, 0, 0, 0, 2.3562, 2.3562])
    np.testing.assert_allclose(T, [[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 3], [0, 0, 0, 1]], atol=1e-4)


def test_adjoint_and_little_ad_match_mr_docstrings():
    # core.py Adjoint with T = [[1,0,0,0],[0,0,-1,0],[0,1,0,3],[0,0,0,1]]; core.py ad with V = (1, 2, 3, 4, 5, 6)
    T = [[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 3], [0, 0, 0, 1]]
    np.testing.assert_allclose(rd.Ad(T), [[1, 0, 0, 0, 0, 0], [0, 0, -1, 0, 0, 0], [0, 1, 0, 0, 0, 0],
                                          [0, 0, 3, 1, 0, 0], [3, 0, 0, 0, 0, -1], [0, 0, 0, 0, 1, 0]])
    np.testing.assert_allclose(rd.ad([1, 2, 3, 4, 5, 6]),
                               [[0, -3, 2, 0, 0, 0], [3, 0, -1, 0, 0, 0], [-2, 1, 0, 0, 0, 0],
                                [0, -6, 5, 0, -3, 2], [6, 0, -4, 3, 0, -1], [-5, 4, 0, -2, 1, 0]])
