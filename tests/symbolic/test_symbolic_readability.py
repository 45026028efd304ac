"""Results must read like the textbook: trigonometric terms combined, no sin/cos products, no theta1 in M.

The planar structure gives M as sums of cosines of sums of relative joint angles, c as sums of sines of the
same angles, and g as cosines of absolute link angles; these tests pin that shape down (structural equality
with the textbook forms for the 2R arm, and properties of every term for a planar 4R).
"""

from __future__ import annotations

import pytest
import sympy as sp

import robodyn.symbolic as rs
from robodyn.symbolic import L1, L2, dtheta1, dtheta2, g, m1, m2, theta1, theta2

cos, sin = sp.cos, sp.sin


def _trig_factors_per_term(e):
    """For each term of expand(e), the list of its trigonometric factors (powers kept as Pow)."""
    trig = sp.functions.elementary.trigonometric.TrigonometricFunction
    return [[f for f in sp.Mul.make_args(term) if isinstance(f.base if f.is_Pow else f, trig)]
            for term in sp.Add.make_args(sp.expand(e))]


def _assert_one_plain_trig_factor_per_term(e, allowed_func):
    for factors in _trig_factors_per_term(e):
        assert len(factors) <= 1, f"product of trigonometric factors {factors} in {e}"
        for f in factors:
            assert not f.is_Pow, f"power of a trigonometric function {f} in {e}"
            assert isinstance(f, allowed_func), f"{f} in {e}"


def test_2r_arm_results_have_the_textbook_form():
    M, c, G = rs.equations_of_motion(rs.planar_2r())
    # structural equality (==), not just equal values: the entries are grouped as the textbook groups them
    assert M[0, 0] == m1 * L1**2 + m2 * (L1**2 + 2 * L1 * L2 * cos(theta2) + L2**2)
    assert M[0, 1] == m2 * (L1 * L2 * cos(theta2) + L2**2)
    assert M[1, 1] == m2 * L2**2
    assert c[0] == (-2 * m2 * L1 * L2 * sin(theta2) * dtheta1 * dtheta2
                    - m2 * L1 * L2 * sin(theta2) * dtheta2**2)
    assert c[1] == m2 * L1 * L2 * sin(theta2) * dtheta1**2
    assert G[0] == (m1 + m2) * g * L1 * cos(theta1) + m2 * g * L2 * cos(theta1 + theta2)
    assert G[1] == m2 * g * L2 * cos(theta1 + theta2)


@pytest.fixture(scope="module")
def four_r():
    chain = rs.planar_nr(4, com=sp.Rational(1, 2), inertias=None)
    return chain, rs.equations_of_motion(chain)


def _relative_angle_sums(q, start):
    """theta_a + ... + theta_b for start <= a <= b (0-based indices)."""
    return {sp.Add(*q[a:b + 1]) for a in range(start, len(q)) for b in range(a, len(q))}


def test_planar_4r_mass_matrix_is_a_sum_of_cosines_of_relative_joint_angles(four_r):
    chain, (M, _, _) = four_r
    relative = _relative_angle_sums(chain.q, 1)  # theta2, theta2 + theta3, ..., theta4; never theta1
    for e in M:
        _assert_one_plain_trig_factor_per_term(e, sp.cos)
        assert {f.args[0] for f in e.atoms(sp.cos)} <= relative
        assert theta1 not in e.free_symbols


def test_planar_4r_velocity_products_are_sines_of_relative_joint_angles(four_r):
    chain, (_, c, _) = four_r
    relative = _relative_angle_sums(chain.q, 1)
    for e in c:
        _assert_one_plain_trig_factor_per_term(e, sp.sin)
        assert {f.args[0] for f in e.atoms(sp.sin)} <= relative
        assert theta1 not in e.free_symbols


def test_planar_4r_gravity_forces_are_cosines_of_absolute_link_angles(four_r):
    chain, (_, _, G) = four_r
    absolute = {sp.Add(*chain.q[:k + 1]) for k in range(chain.n)}  # phi_k = theta1 + ... + theta_k
    for j, e in enumerate(G):
        _assert_one_plain_trig_factor_per_term(e, sp.cos)
        assert {f.args[0] for f in e.atoms(sp.cos)} == {sp.Add(*chain.q[:k + 1]) for k in range(j, chain.n)}
        assert {f.args[0] for f in e.atoms(sp.cos)} <= absolute


def test_planar_4r_results_are_smaller_than_lagrange_plus_simplify_would_make_them(four_r):
    # a size budget measured against the plain route (bench/symbolic.py: LagrangesMethod + simplify gives
    # 1869 operations for M and forcing of this chain); ours must stay well below
    _, dyn = four_r
    assert sum(sp.count_ops(x) for x in dyn) < 1500


def test_lagrangian_route_results_are_combined_too():
    chain = rs.planar_2r()
    M, c, G = rs.decompose(rs.euler_lagrange(rs.lagrangian(chain), chain.q), chain.q)
    for e in M:
        _assert_one_plain_trig_factor_per_term(e, sp.cos)
        assert theta1 not in e.free_symbols
    for e in c:
        _assert_one_plain_trig_factor_per_term(e, sp.sin)
    for e in G:
        _assert_one_plain_trig_factor_per_term(e, sp.cos)
