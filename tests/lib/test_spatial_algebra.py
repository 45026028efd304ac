"""Spatial algebra and single rigid bodies (MR section 8.2): identities, and the course's Exercises 6 and 7."""

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from randchains import inertia, rotation, transform

import robodyn as rd

seeds = st.integers(0, 2**31 - 1)


@given(seeds)
def test_Ad_is_a_group_homomorphism_and_ad_is_the_lie_bracket(seed):
    rng = np.random.default_rng(seed)
    T1, T2 = transform(rng), transform(rng)
    np.testing.assert_allclose(rd.Ad(T1 @ T2), rd.Ad(T1) @ rd.Ad(T2), atol=1e-12)
    np.testing.assert_allclose(rd.Ad(rd.trans_inv(T1)), np.linalg.inv(rd.Ad(T1)), atol=1e-10)
    V1, V2 = rng.normal(size=(2, 6))
    # [V1, V2] = [V1]^ [V2]^ - [V2]^ [V1]^ in se(3)

    def hat(V):
        X = np.zeros((4, 4))
        X[:3, :3] = rd.skew(V[:3])
        X[:3, 3] = V[3:]
        return X

    br = hat(V1) @ hat(V2) - hat(V2) @ hat(V1)
    np.testing.assert_allclose(rd.ad(V1) @ V2, np.r_[rd.unskew(br[:3, :3]), br[:3, 3]], atol=1e-12)


@given(seeds)
def test_exp6_is_the_matrix_exponential(seed):
    rng = np.random.default_rng(seed)
    S = rng.normal(size=6)
    S[3:] -= (S[3:] @ S[:3]) / (S[:3] @ S[:3]) * S[:3]
    th = rng.uniform(-2, 2)
    X = np.zeros((4, 4))
    X[:3, :3] = rd.skew(S[:3] * th)
    X[:3, 3] = S[3:] * th
    series, term = np.eye(4), np.eye(4)
    for k in range(1, 40):
        term = term @ X / k
        series = series + term
    np.testing.assert_allclose(rd.exp6(S, th), series, atol=1e-9)
    np.testing.assert_allclose(rd.exp6([0, 0, 0, 1, 2, 3], 0.5)[:3, 3], [0.5, 1.0, 1.5])  # prismatic


@given(seeds)
def test_rigid_body_wrench_and_acceleration_are_inverses(seed):
    rng = np.random.default_rng(seed)
    G = inertia(rng, com_offset=False)
    V, dV = rng.normal(size=(2, 6))
    F = rd.rigid_body_wrench(G, V, dV)
    np.testing.assert_allclose(rd.rigid_body_acceleration(G, V, F), dV, atol=1e-9)


@given(seeds)
def test_rigid_body_wrench_is_newton_and_euler_in_the_centre_of_mass_frame(seed):
    rng = np.random.default_rng(seed)
    m = rng.uniform(0.5, 3)
    a, b = rng.uniform(0.1, 1, 2)
    R = rotation(rng)
    I = R @ np.diag([a, b, rng.uniform(abs(a - b), a + b)]) @ R.T
    G = rd.spatial_inertia(m, I)
    w, v, dw, dv = rng.normal(size=(4, 3))
    F = rd.rigid_body_wrench(G, np.r_[w, v], np.r_[dw, dv])
    np.testing.assert_allclose(F[:3], I @ dw + np.cross(w, I @ w), atol=1e-12)  # m_b = I dw + w x I w
    np.testing.assert_allclose(F[3:], m * (dv + np.cross(w, v)), atol=1e-12)  # f_b = m (dv + w x v)


@given(seeds)
def test_wrench_transforms_like_the_inertia_between_frames(seed):
    # F_a = [Ad_{T_ba}]^T F_b with G_a = [Ad_{T_ba}]^T G_b [Ad_{T_ba}] and V_b = [Ad_{T_ba}] V_a
    rng = np.random.default_rng(seed)
    G_b = inertia(rng, com_offset=False)
    T_ba = transform(rng)
    A = rd.Ad(T_ba)
    V_a, dV_a = rng.normal(size=(2, 6))
    F_a = rd.rigid_body_wrench(rd.inertia_in_frame(G_b, T_ba), V_a, dV_a)
    F_b = rd.rigid_body_wrench(G_b, A @ V_a, A @ dV_a)
    np.testing.assert_allclose(F_a, A.T @ F_b, atol=1e-10)
    np.testing.assert_allclose(rd.kinetic_energy_of_body(rd.inertia_in_frame(G_b, T_ba), V_a),
                               rd.kinetic_energy_of_body(G_b, A @ V_a), rtol=1e-12)


@given(seeds)
def test_principal_axes_diagonalize_the_inertia(seed):
    rng = np.random.default_rng(seed)
    G = inertia(rng, com_offset=False)
    lam, R = rd.principal_axes(G[:3, :3])
    np.testing.assert_allclose(R.T @ G[:3, :3] @ R, np.diag(lam), atol=1e-12)
    np.testing.assert_allclose(np.linalg.det(R), 1.0)
    assert np.all(np.diff(lam) >= 0)


def test_ring_of_exercise_6():
    # a ring of mass 10, radius 3, in the y-z plane, as 360 equal point masses (exact for these moments)
    pts = [(0, 3 * np.cos(a), 3 * np.sin(a)) for a in np.linspace(0, 2 * np.pi, 360, endpoint=False)]
    I = sum(rd.point_mass_inertia(10 / 360, p) for p in pts)
    G = rd.spatial_inertia(10, I)
    np.testing.assert_allclose(np.diag(G), [90, 45, 45, 10, 10, 10], rtol=1e-12)
    np.testing.assert_allclose(G - np.diag(np.diag(G)), 0, atol=1e-12)


def test_cube_and_sphere_of_exercise_7():
    # cube (m 2, side 2) centred at z = 1, sphere (m 1, r 1) on top, centred at z = 3: CoM at z = 5/3
    Ic, Is = 2 * 2**2 / 6 * np.eye(3), 2 * 1 * 1**2 / 5 * np.eye(3)
    com = (2 * 1 + 1 * 3) / 3
    Gc = rd.inertia_in_frame(rd.spatial_inertia(2, Ic), rd.robots.translation(0, 0, com - 1))
    Gs = rd.inertia_in_frame(rd.spatial_inertia(1, Is), rd.robots.translation(0, 0, com - 3))
    G = Gc + Gs
    I_par = rd.parallel_axis(Ic, 2, [0, 0, 1 - com]) + rd.parallel_axis(Is, 1, [0, 0, 3 - com])
    np.testing.assert_allclose(G[:3, :3], I_par, atol=1e-12)
    np.testing.assert_allclose(np.diag(G), [4.4, 4.4, 26 / 15, 3, 3, 3], atol=1e-12)


@given(seeds)
def test_kinetic_energy_of_a_body_is_half_m_v2_plus_half_w_I_w_in_its_centre_of_mass_frame(seed):
    # MR eq. 8.43 in the centre-of-mass frame: K = 1/2 m |v|^2 + 1/2 w^T I w (translation plus rotation)
    rng = np.random.default_rng(seed)
    m = rng.uniform(0.5, 3)
    a, b = rng.uniform(0.1, 1, 2)
    R = rotation(rng)
    I = R @ np.diag([a, b, rng.uniform(abs(a - b), a + b)]) @ R.T
    w, v = rng.normal(size=(2, 3))
    K = rd.kinetic_energy_of_body(rd.spatial_inertia(m, I), np.r_[w, v])
    np.testing.assert_allclose(K, 0.5 * m * v @ v + 0.5 * w @ I @ w, rtol=1e-12)
