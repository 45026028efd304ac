"""Identities of the equations of motion, checked on random chains drawn with hypothesis and on the UR5.

Each test is named after the identity it proves. Finite differences (central, step 1e-6) are an
independent route to every derivative the library computes in closed form.
"""

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from randchains import chain as random_chain
from randchains import state

import robodyn as rd

seeds = st.integers(0, 2**31 - 1)
H = 1e-6


def _setup(seed):
    chain = random_chain(seed)
    return chain, state(np.random.default_rng(seed + 7), chain.n)


def _num_jac(f, x, h=H):
    """Central-difference Jacobian of f at x: column k is df/dx_k."""
    cols = []
    for k in range(x.size):
        e = np.zeros_like(x)
        e[k] = h
        cols.append((f(x + e) - f(x - e)) / (2 * h))
    return np.stack(cols, axis=-1)


@given(seeds)
def test_mass_matrix_columns_equal_rnea_with_unit_accelerations(seed):
    chain, (th, *_) = _setup(seed)
    n = chain.n
    for i in range(n):
        col = rd.inverse_dynamics(chain, th, np.zeros(n), np.eye(n)[i], g=np.zeros(3))
        np.testing.assert_allclose(rd.mass_matrix(chain, th)[:, i], col, rtol=1e-10, atol=1e-10)


@given(seeds)
def test_crba_equals_the_columns_route(seed):
    chain, (th, *_) = _setup(seed)
    np.testing.assert_allclose(rd.mass_matrix(chain, th), rd.mass_matrix(chain, th, method="columns"),
                               rtol=1e-10, atol=1e-10)


@given(seeds)
def test_mass_matrix_is_symmetric_positive_definite(seed):
    chain, (th, *_) = _setup(seed)
    M = rd.mass_matrix(chain, th)
    np.testing.assert_allclose(M, M.T, atol=1e-12)
    assert np.linalg.eigvalsh(M)[0] > 0


@given(seeds)
def test_inverse_dynamics_is_M_ddtheta_plus_c_plus_g_plus_JT_Ftip(seed):
    chain, (th, dth, ddth, _, F) = _setup(seed)
    tau = rd.inverse_dynamics(chain, th, dth, ddth, F_tip=F)
    parts = (rd.mass_matrix(chain, th) @ ddth + rd.velocity_quadratic_forces(chain, th, dth)
             + rd.gravity_forces(chain, th) + rd.body_jacobian(chain, th).T @ F)
    np.testing.assert_allclose(tau, parts, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(rd.end_effector_forces(chain, th, F), rd.body_jacobian(chain, th).T @ F, atol=1e-10)


@given(seeds)
def test_rnea_trace_is_the_same_recursion_as_inverse_dynamics(seed):
    chain, (th, dth, ddth, _, F) = _setup(seed)
    tr = rd.rnea_trace(chain, th, dth, ddth, F_tip=F)
    np.testing.assert_allclose(tr.tau, rd.inverse_dynamics(chain, th, dth, ddth, F_tip=F), rtol=1e-10, atol=1e-10)
    # T[i] = T_{i,i-1}: composing them gives the link frames; V[i] is link i's body twist
    frames = rd.link_frames(chain, th)
    T = np.eye(4)
    for i in range(1, chain.n + 2):
        T = T @ rd.trans_inv(tr.T[i])
        np.testing.assert_allclose(T, frames[i], atol=1e-10)
    Jb_last = rd.Ad(rd.trans_inv(frames[chain.n])) @ rd.space_jacobian(chain, th)
    np.testing.assert_allclose(tr.V[chain.n], Jb_last @ dth, atol=1e-10)
    np.testing.assert_allclose(tr.dV[0][3:], -chain.gravity)
    np.testing.assert_allclose(tr.F[chain.n + 1], F)


@given(seeds)
def test_forward_dynamics_inverts_inverse_dynamics(seed):
    chain, (th, dth, ddth, tau, F) = _setup(seed)
    for method in ("aba", "solve"):
        dd = rd.forward_dynamics(chain, th, dth, tau, F_tip=F, method=method)
        np.testing.assert_allclose(rd.inverse_dynamics(chain, th, dth, dd, F_tip=F), tau, rtol=1e-8, atol=1e-8)
        t2 = rd.inverse_dynamics(chain, th, dth, ddth, F_tip=F)
        np.testing.assert_allclose(rd.forward_dynamics(chain, th, dth, t2, F_tip=F, method=method), ddth,
                                   rtol=1e-7, atol=1e-7)


@given(seeds)
def test_c_equals_C_dtheta_equals_dtheta_Gamma_dtheta(seed):
    chain, (th, dth, *_) = _setup(seed)
    c = rd.velocity_quadratic_forces(chain, th, dth)
    Gam = rd.christoffel_symbols(chain, th)
    np.testing.assert_allclose(np.einsum("ijk,j,k->i", Gam, dth, dth), c, rtol=1e-9, atol=1e-10)
    np.testing.assert_allclose(rd.coriolis_matrix(chain, th, dth) @ dth, c, rtol=1e-9, atol=1e-10)


@given(seeds)
def test_christoffel_symbols_are_those_of_the_mass_matrix_derivatives(seed):
    chain, (th, *_) = _setup(seed)
    dM = _num_jac(lambda q: rd.mass_matrix(chain, q), th)  # dM[i, j, k] = dM_ij / dtheta_k
    expected = 0.5 * (dM + np.transpose(dM, (0, 2, 1)) - np.transpose(dM, (2, 0, 1)))
    np.testing.assert_allclose(rd.christoffel_symbols(chain, th), expected, atol=1e-6)


@given(seeds)
def test_Mdot_minus_2C_is_skew_symmetric(seed):
    chain, (th, dth, *_) = _setup(seed)
    Mdot = (rd.mass_matrix(chain, th + H * dth) - rd.mass_matrix(chain, th - H * dth)) / (2 * H)
    N = Mdot - 2 * rd.coriolis_matrix(chain, th, dth)
    np.testing.assert_allclose(N, -N.T, atol=1e-6)


@given(seeds)
def test_gravity_forces_are_the_gradient_of_potential_energy(seed):
    chain, (th, *_) = _setup(seed)
    grad = _num_jac(lambda q: np.atleast_1d(rd.potential_energy(chain, q)), th)[0]
    np.testing.assert_allclose(rd.gravity_forces(chain, th), grad, atol=1e-6)


@given(seeds)
def test_kinetic_energy_from_link_twists_equals_half_dtheta_M_dtheta(seed):
    chain, (th, dth, *_) = _setup(seed)
    np.testing.assert_allclose(rd.kinetic_energy(chain, th, dth), 0.5 * dth @ rd.mass_matrix(chain, th) @ dth,
                               rtol=1e-10, atol=1e-12)


@given(seeds)
def test_power_balance_dE_dt_equals_tau_dot_dtheta(seed):
    chain, (th, dth, _, tau, _) = _setup(seed)
    dd = rd.forward_dynamics(chain, th, dth, tau)

    def E(s):
        return rd.total_energy(chain, th + s * dth + 0.5 * s * s * dd, dth + s * dd)

    dEdt = (E(H) - E(-H)) / (2 * H)
    np.testing.assert_allclose(dEdt, tau @ dth, rtol=1e-5, atol=1e-5)


@given(seeds)
def test_point_jacobian_is_the_derivative_of_the_point_position(seed):
    chain, (th, dth, *_) = _setup(seed)
    pt = np.array([0.1, -0.2, 0.05])
    for link in range(1, chain.n + 2):
        def pos(q, link=link):
            T = rd.link_frames(chain, q)[link]
            return T[:3, :3] @ pt + T[:3, 3]
        J = rd.point_jacobian(chain, th, link=link, point=pt)
        np.testing.assert_allclose(J, _num_jac(pos, th), atol=1e-6)
        Jd = (rd.point_jacobian(chain, th + H * dth, link=link, point=pt)
              - rd.point_jacobian(chain, th - H * dth, link=link, point=pt)) / (2 * H)
        np.testing.assert_allclose(rd.point_jacobian_dot_dtheta(chain, th, dth, link=link, point=pt), Jd @ dth,
                                   atol=1e-5)


@given(seeds)
def test_body_jacobian_dot_dtheta_is_the_derivative_of_the_body_jacobian(seed):
    chain, (th, dth, *_) = _setup(seed)
    Jd = (rd.body_jacobian(chain, th + H * dth) - rd.body_jacobian(chain, th - H * dth)) / (2 * H)
    np.testing.assert_allclose(rd.body_jacobian_dot_dtheta(chain, th, dth), Jd @ dth, atol=1e-5)
