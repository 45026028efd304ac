"""Printing with the course's dot notation, and every docstring example of robodyn.symbolic runs as shown."""

from __future__ import annotations

import doctest
import importlib

import pytest
import sympy as sp

import robodyn.symbolic as rs
from robodyn.symbolic import ddtheta2, dtheta1, theta1

MODULES = ["symbols", "lagrange", "terms", "planar", "robots", "numeric", "task_space", "printing"]


def test_rates_print_with_dots_and_coordinates_with_subscripts():
    assert rs.latex(theta1) == r"\theta_{1}"
    assert rs.latex(dtheta1) == r"\dot{\theta}_{1}"
    assert rs.latex(ddtheta2**2) == r"\ddot{\theta}_{2}^{2}"
    assert rs.latex(sp.Symbol("dx")) == r"\dot{x}"


def test_matrices_and_lists_print_their_rates_with_dots_too():
    c = rs.velocity_quadratic_forces(rs.planar_2r())
    for printed in (rs.latex(c), rs.latex([c[1], dtheta1])):
        assert r"\dot{\theta}_{1}" in printed and "dtheta" not in printed


def test_symbols_that_only_look_like_rates_keep_their_names():
    assert rs.latex(sp.Symbol("delta1")) == r"\delta_{1}"
    assert rs.latex(sp.Symbol("d")) == "d"
    assert rs.latex(sp.Symbol("dmass")) == sp.latex(sp.Symbol("dmass"))


def test_time_derivatives_print_with_dots():
    q, dq, ddq = rs.coordinates(1, time=True)
    assert rs.latex(dq[0]) == r"\dot{\theta}_{1}"
    assert rs.latex(ddq[0]) == r"\ddot{\theta}_{1}"


def test_term_table_renders_as_a_markdown_table_with_one_row_per_term():
    arm = rs.rp_arm()
    table = rs.classify_terms(rs.euler_lagrange(rs.lagrangian(arm), arm.q), arm.q)
    md = table._repr_markdown_().splitlines()
    assert md[0] == "| equation | term | kind |"
    assert len(md) == 2 + len(table) == 8
    assert r"$\tau_{2}$" in md[-1] and "gravity" in md[-1]


def test_course_symbols_are_the_symbols_students_type():
    symbols = rs.course_symbols()
    assert symbols["theta1"] is sp.Symbol("theta1") or symbols["theta1"] == sp.Symbol("theta1")
    assert symbols["ddtheta3"] == sp.Symbol("ddtheta3")
    assert {"g", "m", "t", "m6", "L6", "I6"} <= set(symbols)


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples_run_as_shown(name):
    module = importlib.import_module(f"robodyn.symbolic.{name}")
    globs = {"sp": sp, **{k: getattr(rs, k) for k in rs.__all__}}
    result = doctest.testmod(module, extraglobs=globs, optionflags=doctest.NORMALIZE_WHITESPACE, report=False)
    assert result.attempted > 0, f"{module.__name__} has no docstring examples"
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples failed in {module.__name__}"
