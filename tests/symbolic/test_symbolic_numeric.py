"""to_numeric: lambdified results agree with exact evaluation, batch like the numeric library, and accept
coordinates given as functions of time."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from symbolic_helpers import random_states

import robodyn.symbolic as rs
from robodyn.symbolic import I1, I2, L1, g, m1, m2

PARAMS = {m1: 1.3, m2: 0.7, I1: 0.21, I2: 0.09, L1: 0.8, g: 9.81}


def _exact(expr, chain, theta, dtheta=None):
    values = dict(PARAMS)
    values.update(zip(chain.q, theta, strict=True))
    if dtheta is not None:
        values.update(zip(chain.dq, dtheta, strict=True))
    return np.array(sp.Matrix(expr).xreplace({k: sp.Float(v, 30) for k, v in values.items()}).evalf(20),
                    dtype=float)


def test_lambdified_results_equal_exact_evaluation_at_random_states(rng):
    arm = rs.rp_arm()
    M, c, G = rs.equations_of_motion(arm)
    theta, dtheta, _ = random_states(rng, arm, 5)
    M_f = rs.to_numeric(M, arm.q, params=PARAMS)
    c_f = rs.to_numeric(c, arm.q, arm.dq, params=PARAMS)
    for th, dth in zip(theta, dtheta, strict=True):
        np.testing.assert_allclose(M_f(th), _exact(M, arm, th), rtol=1e-13)
        np.testing.assert_allclose(c_f(th, dth), _exact(c, arm, th, dth), rtol=1e-13, atol=1e-13)


def test_a_batch_of_states_gives_the_batch_of_results(rng):
    chain = rs.planar_nr(3, com=sp.Rational(1, 2), inertias=None)
    params = {s: v for s, v in zip(sorted(chain.parameters, key=str), rng.uniform(0.5, 2.0, 10), strict=True)}
    M, c, _ = rs.equations_of_motion(chain)
    M_f = rs.to_numeric(M, chain.q, params=params)
    c_f = rs.to_numeric(c, chain.q, chain.dq, params=params)
    theta, dtheta, _ = random_states(rng, chain, 6)
    batch = M_f(theta.reshape(2, 3, 3))
    assert batch.shape == (2, 3, 3, 3)
    np.testing.assert_allclose(batch.reshape(6, 3, 3), np.stack([M_f(th) for th in theta]), rtol=1e-14)
    # batch dimensions broadcast between arguments: one dtheta for every theta
    one_by_one = np.stack([c_f(th, dtheta[0]) for th in theta])
    np.testing.assert_allclose(c_f(theta, dtheta[0]), one_by_one, rtol=1e-14)


def test_constant_entries_are_broadcast_over_the_batch():
    arm = rs.rp_arm()
    M_f = rs.to_numeric(rs.mass_matrix(arm), arm.q, params=PARAMS)
    out = M_f(np.zeros((4, 2)))
    np.testing.assert_array_equal(out[:, 1, 1], [PARAMS[m2]] * 4)
    np.testing.assert_array_equal(out[:, 0, 1], 0.0)


def test_scalar_expression_with_scalar_arguments_gives_a_float():
    K = rs.kinetic_energy(rs.rp_arm())
    K_f = rs.to_numeric(K, rs.theta2, rs.dtheta1, rs.dtheta2, params=PARAMS)
    value = K_f(2.0, 1.0, 0.0)
    assert isinstance(value, float)
    inertia_about_joint_1 = PARAMS[I1] + PARAMS[I2] + PARAMS[m1] * PARAMS[L1] ** 2 + PARAMS[m2] * 2.0**2
    assert value == pytest.approx(inertia_about_joint_1 / 2)
    assert K_f(np.array([1.0, 2.0]), 1.0, 0.0).shape == (2,)


def test_time_function_coordinates_lambdify_like_plain_ones(rng):
    plain, timed = rs.rp_arm(), rs.rp_arm(time=True)
    theta, dtheta, _ = random_states(rng, plain, 5)
    f_plain = rs.to_numeric(rs.equations_of_motion(plain).c, plain.q, plain.dq, params=PARAMS)
    f_timed = rs.to_numeric(rs.equations_of_motion(timed).c, timed.q, timed.dq, params=PARAMS)
    np.testing.assert_allclose(f_timed(theta, dtheta), f_plain(theta, dtheta), rtol=1e-14)


def test_christoffel_symbols_lambdify_to_an_n_by_n_by_n_array(rng):
    arm = rs.rp_arm()
    Gamma = rs.christoffel_symbols(rs.mass_matrix(arm), arm.q)
    out = rs.to_numeric(Gamma, arm.q, params=PARAMS)([0.3, 1.5])
    assert out.shape == (2, 2, 2)
    assert out[0, 0, 1] == pytest.approx(PARAMS[m2] * 1.5)  # Gamma_112 = m2 theta2 (dM_11/dtheta2 / 2)
