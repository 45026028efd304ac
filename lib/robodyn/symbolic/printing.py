"""LaTeX that looks like the course: rates with dots, accelerations with two dots.

The course's rate symbols are plain Symbols named ``dtheta1`` and ``ddtheta1`` (so students can type them),
which sympy alone prints as ``dtheta_{1}``. :func:`latex` prints them as ``\\dot{\\theta}_{1}`` and
``\\ddot{\\theta}_{1}``, and time derivatives of coordinates given as functions of time the same way.
"""

from __future__ import annotations

import re

import sympy as sp

__all__ = ["latex", "init_printing"]

_GREEK = {
    "alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "iota", "kappa", "lambda", "mu",
    "nu", "xi", "omicron", "pi", "rho", "sigma", "tau", "upsilon", "phi", "chi", "psi", "omega",
}
_RATE = re.compile(r"^(d{1,2})([A-Za-z]+)(\d*)$")


def _dotted_name(s: sp.Symbol) -> str | None:
    m = _RATE.match(s.name)
    if m is None:
        return None
    d, base, digits = m.groups()
    if base.lower() not in _GREEK and len(base) != 1:
        return None
    inner = sp.latex(sp.Symbol(base))
    sub = f"_{{{digits}}}" if digits else ""
    return ("\\dot" if d == "d" else "\\ddot") + "{" + inner + "}" + sub


def _symbols_in(x) -> set:
    """Free symbols of a sympy object (Matrices included) or of a list, tuple or dict of them."""
    if isinstance(x, (list, tuple, set)):
        return set().union(*(_symbols_in(e) for e in x)) if x else set()
    if isinstance(x, dict):
        return _symbols_in(list(x.keys())) | _symbols_in(list(x.values()))
    return set(getattr(x, "free_symbols", set()))


def latex(expr, **settings) -> str:
    """LaTeX of a sympy object with the course's dot notation for rates (dtheta1 -> \\dot{\\theta}_{1}).

    Symbols named d<name><digits> or dd<name><digits>, where <name> is a Greek letter name or a single
    letter, print with one or two dots; functions of time print without "(t)" and their derivatives with dots
    (as sympy.physics.vector's vlatex does). Other settings are passed to sympy's LaTeX printer.

    Examples
    --------
    >>> from robodyn.symbolic import dtheta1, ddtheta2, theta2, m2
    >>> latex(m2 * theta2 * dtheta1**2 + ddtheta2)
    '\\\\ddot{\\\\theta}_{2} + \\\\dot{\\\\theta}_{1}^{2} m_{2} \\\\theta_{2}'
    """
    names = dict(settings.pop("symbol_names", None) or {})
    for s in _symbols_in(expr):
        if isinstance(s, sp.Symbol) and s not in names:
            dotted = _dotted_name(s)
            if dotted is not None:
                names[s] = dotted
    from sympy.physics.vector.printing import vlatex  # imported here: it pulls in sympy.physics (slow)

    return vlatex(expr, symbol_names=names, **settings)


def init_printing(**settings) -> None:
    """sympy.init_printing with :func:`latex` as the LaTeX printer, so notebook output uses dots for rates.

    Defaults suit JupyterLab: LaTeX rendered by MathJax (sympy's default renders PNG images, which JupyterLab
    prefers and which are slow) and plain Python numbers left alone, so a check cell's score stays "1.0".
    """
    settings.setdefault("use_latex", "mathjax")
    settings.setdefault("print_builtin", False)
    sp.init_printing(latex_printer=latex, **settings)
