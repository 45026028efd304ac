"""The identities robodyn.symbolic's docstrings promise, checked symbolically (entries expand to zero)."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from symbolic_helpers import expand_is_zero, random_states

import robodyn.symbolic as rs
from robodyn.symbolic import I1, I2, I3, L1, L2, L3, g, m1, m2, m3

HALF = sp.Rational(1, 2)


def _rpr_arm():
    """A revolute-prismatic-revolute chain with offset centres of mass: every branch of the planar code."""
    return rs.PlanarChain([
        rs.Link("R", mass=m1, inertia=I1, length=L1, com=L1 / 2),
        rs.Link("P", mass=m2, inertia=I2, length=L2, com=L2 / 3),
        rs.Link("R", mass=m3, inertia=I3, length=L3, com=L3),
    ], name="RPR")


CHAINS = {
    "rp_arm": rs.rp_arm,
    "planar_2r": rs.planar_2r,
    "planar_3r": lambda: rs.planar_nr(3, com=HALF, inertias=None),
    "rpr": _rpr_arm,
}


def _Mdot(M, chain):
    pairs = zip(chain.q, chain.dq, strict=True)
    return sum((M.diff(qk) * dqk for qk, dqk in pairs), sp.zeros(chain.n, chain.n))


@pytest.fixture(params=sorted(CHAINS), scope="module")
def derived(request):
    chain = CHAINS[request.param]()
    return chain, rs.equations_of_motion(chain)


def test_mass_matrix_is_symmetric_and_its_quadratic_form_is_the_kinetic_energy(derived):
    chain, (M, _, _) = derived
    assert expand_is_zero(M - M.T)
    dq = sp.Matrix(chain.dq)
    assert expand_is_zero((dq.T * M * dq)[0] / 2 - rs.kinetic_energy(chain))


def test_centre_of_mass_velocities_are_time_derivatives_of_their_positions(derived):
    chain, _ = derived
    for p, v in zip(rs.com_positions(chain), rs.com_velocities(chain), strict=True):
        assert expand_is_zero(rs.time_derivative(p, chain.q) - v)


def test_point_jacobian_times_joint_rates_is_the_velocity_of_the_point(derived):
    chain, _ = derived
    for link in range(1, chain.n + 1):
        for at in ("com", "tip", L1 / 5):
            J = rs.point_jacobian(chain, link, at)
            p = rs.point_position(chain, link, at)
            assert expand_is_zero(J * sp.Matrix(chain.dq) - rs.time_derivative(p, chain.q))


def test_gravity_forces_are_the_gradient_of_the_potential_energy(derived):
    chain, (_, _, G) = derived
    P = rs.potential_energy(chain)
    assert expand_is_zero(G - sp.Matrix([P.diff(qi) for qi in chain.q]))


def test_structured_derivation_equals_euler_lagrange_of_the_lagrangian(derived):
    chain, dyn = derived
    by_lagrange = rs.decompose(rs.euler_lagrange(rs.lagrangian(chain), chain.q), chain.q)
    for ours, theirs in zip(dyn, by_lagrange, strict=True):
        assert expand_is_zero(ours - theirs)


def test_velocity_products_equal_coriolis_matrix_times_joint_rates(derived):
    chain, (M, c, _) = derived
    C = rs.coriolis_matrix(M, chain.q)
    assert expand_is_zero(C * sp.Matrix(chain.dq) - c)


def test_velocity_products_are_the_quadratic_form_of_the_christoffel_symbols(derived):
    chain, (M, c, _) = derived
    Gamma = rs.christoffel_symbols(M, chain.q)
    dq = sp.Matrix(chain.dq)
    for i in range(chain.n):
        Gamma_i = sp.Matrix(Gamma[i].tolist())
        assert expand_is_zero((dq.T * Gamma_i * dq)[0] - c[i])


def test_christoffel_symbols_are_symmetric_in_their_last_two_indices(derived):
    chain, (M, _, _) = derived
    Gamma = rs.christoffel_symbols(M, chain.q)
    n = chain.n
    assert Gamma.shape == (n, n, n)
    assert all(sp.expand(Gamma[i, j, k] - Gamma[i, k, j]) == 0
               for i in range(n) for j in range(n) for k in range(n))


def test_Mdot_minus_2C_is_skew_symmetric(derived):
    chain, (M, _, _) = derived
    N = _Mdot(M, chain) - 2 * rs.coriolis_matrix(M, chain.q)
    assert expand_is_zero(N + N.T)
    assert not expand_is_zero(N)  # a real check: N is not zero for any of these chains


def test_decompose_reassembles_tau_and_separates_what_depends_on_rates(derived):
    chain, _ = derived
    tau = rs.euler_lagrange(rs.lagrangian(chain), chain.q)
    M, c, G = rs.decompose(tau, chain.q)
    assert expand_is_zero(M * sp.Matrix(chain.ddq) + c + G - tau)
    rates = set(chain.dq) | set(chain.ddq)
    assert not (M.free_symbols | G.free_symbols) & rates
    assert c.xreplace({d: 0 for d in chain.dq}) == sp.zeros(chain.n, 1)


def test_classified_terms_add_up_to_tau_and_match_M_c_g(derived):
    chain, (M, c, G) = derived
    tau = M * sp.Matrix(chain.ddq) + c + G
    table = rs.classify_terms(tau, chain.q)
    for i in range(chain.n):
        row = [t for t in table if t.row == i]
        assert expand_is_zero(sum((t.expr for t in row), sp.Integer(0)) - tau[i])
        mass = sum((t.expr for t in row if t.kind == rs.MASS_MATRIX), sp.Integer(0))
        velocity = sum((t.expr for t in row if t.kind in (rs.CORIOLIS, rs.CENTRIPETAL)), sp.Integer(0))
        gravity = sum((t.expr for t in row if t.kind == rs.GRAVITY), sp.Integer(0))
        assert expand_is_zero(mass - (M * sp.Matrix(chain.ddq))[i])
        assert expand_is_zero(velocity - c[i])
        assert expand_is_zero(gravity - G[i])
    for t in table.of_kind(rs.CENTRIPETAL):
        assert len(t.factor.free_symbols) == 1
    for t in table.of_kind(rs.CORIOLIS):
        assert len(t.factor.free_symbols) == 2


def test_time_function_coordinates_give_the_same_equations_as_plain_symbols():
    plain, timed = rs.rp_arm(), rs.rp_arm(time=True)
    to_plain = {}
    for a, b in ((timed.ddq, plain.ddq), (timed.dq, plain.dq), (timed.q, plain.q)):
        to_plain.update(zip(a, b, strict=True))
    for ours, theirs in zip(rs.equations_of_motion(timed), rs.equations_of_motion(plain), strict=True):
        assert expand_is_zero(ours.xreplace(to_plain) - theirs)
    tau_timed = rs.euler_lagrange(rs.lagrangian(timed), timed.q)
    tau_plain = rs.euler_lagrange(rs.lagrangian(plain), plain.q)
    assert expand_is_zero(tau_timed.xreplace(to_plain) - tau_plain)
    # and with time functions euler_lagrange is plain differentiation in t
    L = rs.lagrangian(timed)
    pairs = zip(timed.q, timed.dq, strict=True)
    by_hand = sp.Matrix([L.diff(dqi).diff(rs.t) - L.diff(qi) for qi, dqi in pairs])
    assert expand_is_zero(tau_timed - by_hand)


def test_task_space_mass_matrix_maps_back_to_the_joint_space_mass_matrix(rng):
    # J^T Lambda J = M for a square J, checked at random points (Lambda carries 1/theta2^2 and trig terms)
    arm = rs.rp_arm()
    M, J = rs.mass_matrix(arm), rs.point_jacobian(arm)
    Lam = rs.task_space_mass_matrix(M, J)
    assert expand_is_zero(Lam - Lam.T)
    values = {s: v for s, v in zip((I1, I2, L1, m1, m2, g), rng.uniform(0.5, 2.0, 6), strict=True)}
    back = rs.to_numeric(J.T * Lam * J - M, arm.q, params=values)
    theta, _, _ = random_states(rng, arm, 10)
    np.testing.assert_allclose(back(theta), 0.0, atol=1e-9)


def test_explicit_time_dependence_enters_through_the_partial_time_derivative():
    # a mass that grows in time, m(t) = m1 + m2 t: d/dt (m(t) dtheta1) = m2 dtheta1 + m(t) ddtheta1
    mass = m1 + m2 * rs.t
    tau_plain = rs.euler_lagrange(mass * rs.dtheta1**2 / 2, [rs.theta1])
    assert expand_is_zero(tau_plain[0] - (m2 * rs.dtheta1 + mass * rs.ddtheta1))
    q, dq, ddq = rs.coordinates(1, time=True)
    tau_timed = rs.euler_lagrange(mass * dq[0] ** 2 / 2, q)
    assert expand_is_zero(tau_timed[0] - (m2 * dq[0] + mass * ddq[0]))
