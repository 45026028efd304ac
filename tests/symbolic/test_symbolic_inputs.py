"""Bad input fails at the boundary with a ValueError that names the argument and says what was expected."""

from __future__ import annotations

import pytest
import sympy as sp

import robodyn.symbolic as rs
from robodyn.symbolic import (
    L1,
    ddtheta1,
    dtheta1,
    dtheta2,
    dtheta3,
    m,
    m1,
    m2,
    theta1,
    theta2,
    theta3,
)

q = (theta1, theta2)
L = m2 * theta2**2 * dtheta1**2 / 2


def test_wrong_number_of_rates_is_rejected():
    with pytest.raises(ValueError, match=r"dq has 1 entries, expected 2"):
        rs.euler_lagrange(L, q, dq=(dtheta1,))


def test_torques_with_the_wrong_number_of_entries_are_rejected():
    with pytest.raises(ValueError, match=r"tau has 2 entries, expected 3"):
        rs.decompose([dtheta1, dtheta2], (theta1, theta2, theta3))


def test_mass_matrix_of_the_wrong_size_is_rejected():
    with pytest.raises(ValueError, match=r"M has shape \(2, 2\), expected \(3, 3\)"):
        rs.christoffel_symbols(sp.eye(2), (theta1, theta2, theta3))
    with pytest.raises(ValueError, match=r"M has shape"):
        rs.coriolis_matrix(sp.eye(3), q)


def test_chain_with_the_wrong_number_of_coordinates_is_rejected():
    with pytest.raises(ValueError, match=r"q has 3 entries, expected 2"):
        rs.PlanarChain([rs.Link("R", m1, length=L1), rs.Link("R", m2)], q=(theta1, theta2, theta3))


@pytest.mark.parametrize("garbage, expected", [
    ("m2*theta2**2*dtheta1**2/2", r"L is the string"),
    (object(), r"L is an object"),
    ([theta1, theta2], r"L is a list"),
    (sp.Eq(m, 1), r"L is a sympy Equality"),
    (sp.Matrix([theta1]), r"L is a matrix"),
])
def test_a_lagrangian_that_is_not_a_sympy_expression_is_rejected(garbage, expected):
    with pytest.raises(ValueError, match=expected):
        rs.euler_lagrange(garbage, q)


@pytest.mark.parametrize("bad_q, expected", [
    ([1, 2], r"q contains an int"),
    ("theta1", r"q is the string"),
    ([], r"q is empty"),
    ([theta1, theta1], r"q contains theta1 more than once"),
    ([theta1, theta2 + 1], r"q contains an Add"),
])
def test_coordinates_must_be_distinct_symbols(bad_q, expected):
    with pytest.raises(ValueError, match=expected):
        rs.euler_lagrange(L, bad_q)


@pytest.mark.parametrize("undeclared", [theta3, dtheta3])
def test_a_lagrangian_using_an_undeclared_coordinate_is_rejected(undeclared):
    with pytest.raises(ValueError, match=rf"L uses {undeclared}, which is not among the declared coord"):
        rs.euler_lagrange(L + m * undeclared**2, q)


def test_a_lagrangian_depending_on_accelerations_is_rejected():
    with pytest.raises(ValueError, match=r"L depends on the acceleration ddtheta1"):
        rs.euler_lagrange(L + m * ddtheta1 * dtheta1, q)


def test_mixing_plain_symbols_with_time_functions_is_rejected():
    timed = rs.coordinates(2, time=True)
    with pytest.raises(ValueError, match=r"L uses the plain symbol theta1"):
        rs.euler_lagrange(m * timed.dq[0] ** 2 + theta1, timed.q)
    with pytest.raises(ValueError, match=r"L contains the function"):
        rs.euler_lagrange(m * timed.q[0], q)


def test_equations_that_are_not_linear_in_the_accelerations_are_rejected():
    with pytest.raises(ValueError, match=r"tau\[0\] has the term .* not of the form M\(q\) ddq"):
        rs.decompose([m * ddtheta1 * dtheta1, 0], q)
    with pytest.raises(ValueError, match=r"tau\[1\] has the term"):
        rs.decompose([0, m * ddtheta1**2], q)
    with pytest.raises(ValueError, match=r"tau\[0\] has the term .* the accelerations must enter linearly"):
        rs.decompose([m * sp.sin(ddtheta1), 0], q)


def test_rates_inside_functions_are_velocity_terms_not_gravity():
    # joint friction b sign(dtheta1) is no gravity term: decompose puts it in c, classify_terms says "other"
    tau = [m * ddtheta1 + L1 * sp.sign(dtheta1) + m1 * sp.cos(theta1), 0]
    M, c, G = rs.decompose(tau, q)
    assert c[0] == L1 * sp.sign(dtheta1) and G[0] == m1 * sp.cos(theta1)
    kinds = rs.classify_terms(tau, q).as_dict()[0]
    assert kinds == {rs.MASS_MATRIX: m * ddtheta1, rs.GRAVITY: m1 * sp.cos(theta1),
                     rs.OTHER: L1 * sp.sign(dtheta1)}


def test_an_asymmetric_mass_matrix_is_rejected():
    with pytest.raises(ValueError, match=r"M is not symmetric: M\[0, 1\]"):
        rs.christoffel_symbols(sp.Matrix([[1, theta2], [0, 1]]), q)


def test_a_mass_matrix_depending_on_rates_is_rejected():
    with pytest.raises(ValueError, match=r"M depends on the rate dtheta1"):
        rs.christoffel_symbols(sp.diag(m * dtheta1, m), q)
    timed = rs.coordinates(2, time=True)
    with pytest.raises(ValueError, match=r"M depends on the rate Derivative\(theta1\(t\), t\)"):
        rs.coriolis_matrix(sp.diag(m * timed.dq[0], m), timed.q)


def test_velocity_products_with_accelerations_are_rejected():
    with pytest.raises(ValueError, match=r"c depends on the acceleration ddtheta1"):
        rs.velocity_product_terms([m * ddtheta1, 0], q)


@pytest.mark.parametrize("make, expected", [
    (lambda: rs.Link("X", mass=1), r"joint='X' is not known"),
    (lambda: rs.Link("R", mass=-1), r"mass = -1 must not be negative"),
    (lambda: rs.Link("R", mass=1, inertia=-0.5), r"inertia = -0.5 must not be negative"),
    (lambda: rs.Link("R", mass="m1"), r"mass is the string"),
    (lambda: rs.PlanarChain([]), r"links is empty"),
    (lambda: rs.PlanarChain([1, 2]), r"links\[0\] is an int \(1\)"),
    (lambda: rs.PlanarChain([rs.Link("R", m1, length=theta1)]), r"links\[0\].length depends on a coordinate"),
    (lambda: rs.planar_nr(0), r"n = 0"),
    (lambda: rs.planar_nr(2, lengths=[1, 2, 3]), r"lengths has 3 entries, expected 2"),
    (lambda: rs.planar_nr(2, com=1.5), r"com = 1.5 must lie in \[0, 1\]"),
    (lambda: rs.coordinates(0), r"n = 0"),
    (lambda: rs.point_jacobian(rs.rp_arm(), 3), r"link = 3, expected a link number from 1 to 2"),
    (lambda: rs.point_jacobian(rs.rp_arm(), 1, "middle"), r"at is the string 'middle'"),
    (lambda: rs.mass_matrix("RP arm"), r"chain is a str \('RP arm'\), expected a robodyn.symbolic.Planar"),
])
def test_bad_descriptions_are_rejected(make, expected):
    with pytest.raises(ValueError, match=expected):
        make()


def test_task_space_mass_matrix_checks_shapes_and_singularity():
    M = sp.diag(m1, m2)
    with pytest.raises(ValueError, match=r"J has shape \(2, 3\), expected \(k, 2\)"):
        rs.task_space_mass_matrix(M, sp.zeros(2, 3))
    with pytest.raises(ValueError, match=r"J is singular"):
        rs.task_space_mass_matrix(M, sp.Matrix([[1, theta1], [1, theta1]]))
    with pytest.raises(ValueError, match=r"at is a list"):
        rs.task_space_mass_matrix(M, sp.eye(2), at=[theta1])


def test_to_numeric_names_missing_parameters_and_bad_arrays():
    M = rs.mass_matrix(rs.rp_arm())
    with pytest.raises(ValueError, match=r"expr depends on I1, I2, L1, m1, m2, which are neither in args"):
        rs.to_numeric(M, q)
    f = rs.to_numeric(M, q, params={s: 1.0 for s in M.free_symbols - set(q)})
    with pytest.raises(ValueError, match=r"\(theta1, theta2\) has shape \(3,\), expected \(2,\)"):
        f([0.1, 0.2, 0.3])
    with pytest.raises(ValueError, match=r"expected 1 arguments"):
        f([0.1, 0.2], [0.3, 0.4])
    with pytest.raises(ValueError, match=r"params\[m1\] is the string"):
        rs.to_numeric(M, q, params={m1: "heavy"})
