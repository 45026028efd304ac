"""The course's symbols, ready to import, and generalized coordinates made to order.

The names are the ones a student types: ``theta1``, ``dtheta1`` (the rate), ``ddtheta1`` (the acceleration),
``m1``, ``L1``, ``I1``, ``g``. They are plain sympy Symbols without assumptions, so ``sp.Symbol("theta1")``
typed in a notebook is the same symbol as ``robodyn.symbolic.theta1``. :func:`robodyn.symbolic.latex` prints
the rates with dots (``dtheta1`` as ``\\dot{\\theta}_{1}``); sympy itself already prints ``theta1`` as
``\\theta_{1}``.
"""

from __future__ import annotations

from typing import NamedTuple

import sympy as sp

__all__ = [
    "Coordinates", "coordinates", "rate_symbol", "acceleration_symbol", "course_symbols",
    "t", "g", "m",
    "theta1", "theta2", "theta3", "theta4", "theta5", "theta6",
    "dtheta1", "dtheta2", "dtheta3", "dtheta4", "dtheta5", "dtheta6",
    "ddtheta1", "ddtheta2", "ddtheta3", "ddtheta4", "ddtheta5", "ddtheta6",
    "m1", "m2", "m3", "m4", "m5", "m6",
    "L1", "L2", "L3", "L4", "L5", "L6",
    "I1", "I2", "I3", "I4", "I5", "I6",
]

t = sp.Symbol("t")  # time, the argument of coordinates made with time=True
g = sp.Symbol("g")  # gravitational acceleration, acting along -y in the planar models
m = sp.Symbol("m")  # the single mass of Exercise 2

theta1, theta2, theta3, theta4, theta5, theta6 = sp.symbols("theta1:7")
dtheta1, dtheta2, dtheta3, dtheta4, dtheta5, dtheta6 = sp.symbols("dtheta1:7")
ddtheta1, ddtheta2, ddtheta3, ddtheta4, ddtheta5, ddtheta6 = sp.symbols("ddtheta1:7")
m1, m2, m3, m4, m5, m6 = sp.symbols("m1:7")
L1, L2, L3, L4, L5, L6 = sp.symbols("L1:7")
I1, I2, I3, I4, I5, I6 = sp.symbols("I1:7")


class Coordinates(NamedTuple):
    """Generalized coordinates q, their rates dq and accelerations ddq, as three tuples of equal length n.

    Either plain Symbols (``theta1``, ``dtheta1``, ``ddtheta1``) or functions of time (``theta1(t)``,
    ``Derivative(theta1(t), t)``, ``Derivative(theta1(t), (t, 2))``). Unpacks as ``q, dq, ddq``.
    """

    q: tuple
    dq: tuple
    ddq: tuple

    @property
    def n(self) -> int:
        return len(self.q)


def rate_symbol(q: sp.Symbol) -> sp.Symbol:
    """The course's name for the rate of a plain coordinate: theta1 -> dtheta1."""
    return sp.Symbol("d" + q.name)


def acceleration_symbol(q: sp.Symbol) -> sp.Symbol:
    """The course's name for the acceleration of a plain coordinate: theta1 -> ddtheta1."""
    return sp.Symbol("dd" + q.name)


def coordinates(n: int, name: str = "theta", time: bool = False) -> Coordinates:
    """q = (name1, ..., name_n), rates dq, accelerations ddq: generalized coordinates of an n-joint chain.

    Parameters
    ----------
    n : int
        Number of coordinates, n >= 1.
    name : str
        Base name; coordinate i is ``f"{name}{i}"`` (1-based, as in the course).
    time : bool
        False (default): plain Symbols ``theta1``, ``dtheta1``, ``ddtheta1``. True: functions of time
        ``theta1(t)`` with ``dq = theta1(t).diff(t)`` and ``ddq = theta1(t).diff(t, 2)``, the form
        sympy.physics.mechanics uses.

    Returns
    -------
    Coordinates
        ``(q, dq, ddq)``, three tuples of length n.

    Examples
    --------
    >>> q, dq, ddq = coordinates(2)
    >>> q, dq, ddq
    ((theta1, theta2), (dtheta1, dtheta2), (ddtheta1, ddtheta2))
    >>> coordinates(1, time=True).dq
    (Derivative(theta1(t), t),)
    """
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise ValueError(f"n = {n!r}: the number of coordinates must be a positive integer")
    if not isinstance(name, str) or not name.isidentifier():
        raise ValueError(f"name = {name!r}: expected a base name such as 'theta' or 'q'")
    if time:
        q = tuple(sp.Function(f"{name}{i}")(t) for i in range(1, n + 1))
        return Coordinates(q, tuple(qi.diff(t) for qi in q), tuple(qi.diff(t, 2) for qi in q))
    q = tuple(sp.Symbol(f"{name}{i}") for i in range(1, n + 1))
    return Coordinates(q, tuple(map(rate_symbol, q)), tuple(map(acceleration_symbol, q)))


def course_symbols() -> dict[str, sp.Symbol]:
    """Every course symbol by name (theta1..6, dtheta1..6, ddtheta1..6, m1..6, L1..6, I1..6, g, m, t)."""
    return {name: globals()[name] for name in __all__ if isinstance(globals().get(name), sp.Symbol)}
