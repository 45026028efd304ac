"""Helpers of the robodyn.symbolic tests: numeric references, parameter values, seeded states.

The numeric side is robodyn itself (Newton-Euler), an independent implementation: the symbolic results are
lambdified and compared with it at seeded random states. (A uniquely named module, so that test files can
import it next to other test folders' conftest files.)
"""

from __future__ import annotations

import numpy as np
import sympy as sp

import robodyn as rd
import robodyn.symbolic as rs

SEED = 20240613
RTOL = 1e-10
ATOL = 1e-10


def numeric_M(chain, theta):
    return rd.mass_matrix(chain, theta)


def numeric_c(chain, theta, dtheta):
    return rd.velocity_quadratic_forces(chain, theta, dtheta)


def numeric_g(chain, theta):
    return rd.gravity_forces(chain, theta)


def numeric_twin(chain: rs.PlanarChain) -> rd.OpenChain:
    """The robodyn OpenChain of a PlanarChain whose link data are numbers (same frames as robodyn.robots).

    At theta = 0 every link lies along +x: joint i at x = sum of the earlier lengths, link i's centre of mass
    at joint i + com_i; revolute screws (0, 0, 1, 0, -x_i, 0), prismatic screws (0, 0, 0, 1, 0, 0).
    """
    joint_x, com_x, x = [], [], 0.0
    for link in chain.links:
        joint_x.append(x)
        com_x.append(x + float(link.com))
        x += float(link.length)
    T = rd.robots.translation
    M_list = [T(com_x[0])] + [T(com_x[i] - com_x[i - 1]) for i in range(1, chain.n)] + [T(x - com_x[-1])]
    G_list = [rd.robots.lamina(float(link.mass), float(link.inertia)) for link in chain.links]
    S = [(0, 0, 1, 0, -jx, 0) if link.joint == rs.REVOLUTE else (0, 0, 0, 1, 0, 0)
         for link, jx in zip(chain.links, joint_x, strict=True)]
    return rd.OpenChain(M_list, G_list, np.array(S, dtype=float).T, gravity=(0.0, -float(chain.g), 0.0))


# The same robots, numeric and symbolic, with one set of parameter values (arbitrary, all different, so that a
# swapped symbol shows up).
RP_VALUES = dict(m1=1.3, m2=0.7, I1=0.21, I2=0.09, L1=0.8, g=9.81)
TWO_R_VALUES = dict(m1=1.1, m2=0.6, L1=0.9, L2=0.7, g=9.81)
THREE_R = dict(lengths=(0.9, 0.7, 0.5), masses=(1.1, 0.8, 0.6), inertias=(0.05, 0.03, 0.02), g=9.81)


def _by_name(values):
    return {sp.Symbol(k): v for k, v in values.items()}


def robot_pairs():
    """(id, symbolic PlanarChain, params, numeric OpenChain) for the RP arm, the 2R arm and a planar 3R."""
    three_params = {rs.g: THREE_R["g"]}
    for i in range(3):
        three_params[sp.Symbol(f"L{i + 1}")] = THREE_R["lengths"][i]
        three_params[sp.Symbol(f"m{i + 1}")] = THREE_R["masses"][i]
        three_params[sp.Symbol(f"I{i + 1}")] = THREE_R["inertias"][i]
    return [
        ("rp_arm", rs.rp_arm(), _by_name(RP_VALUES), rd.robots.rp_arm(**RP_VALUES)),
        ("planar_2r", rs.planar_2r(), _by_name(TWO_R_VALUES), rd.robots.planar_2r(**TWO_R_VALUES)),
        ("planar_3r", rs.planar_nr(3, com=sp.Rational(1, 2), inertias=None), three_params,
         rd.robots.planar_nr(3, lengths=THREE_R["lengths"], masses=THREE_R["masses"], com=0.5,
                             inertias=THREE_R["inertias"], g=THREE_R["g"])),
    ]


def random_states(rng, chain: rs.PlanarChain, count: int):
    """(theta, dtheta, ddtheta), each (count, n): angles in [-pi, pi], prismatic extensions in [0.2, 2]."""
    n = chain.n
    theta = rng.uniform(-np.pi, np.pi, (count, n))
    for j, link in enumerate(chain.links):
        if link.joint == rs.PRISMATIC:
            theta[:, j] = rng.uniform(0.2, 2.0, count)
    return theta, rng.normal(size=(count, n)), rng.normal(size=(count, n))


def expand_is_zero(x) -> bool:
    """True when every entry of x expands to zero: the exact comparison used for small results."""
    entries = list(x) if isinstance(x, (sp.MatrixBase, sp.NDimArray)) else [x]
    return all(sp.expand(e) == 0 for e in entries)
