"""robodyn.symbolic: sympy derivations of robot dynamics that a student can follow (MR chapter 8.1).

Describe, then derive::

    import robodyn.symbolic as rs
    from robodyn.symbolic import theta1, theta2, dtheta1, m2

    arm = rs.rp_arm()                          # the RP arm of Exercise 1 (a PlanarChain)
    rs.com_positions(arm)                      # (x_i, y_i)                       Exercise 1(a)
    rs.kinetic_energies(arm)                   # K_i = 1/2 m v^2 + 1/2 I w^2      Exercise 1(c)
    L = rs.lagrangian(arm)                     # L = K - P                        Exercise 1(d)
    tau = rs.euler_lagrange(L, arm.q)          # tau_i = d/dt dL/d dq_i - dL/dq_i
    M, c, g = rs.decompose(tau, arm.q)         # tau = M ddq + c + g              Exercise 1(f)
    rs.classify_terms(tau, arm.q)              # mass matrix / Coriolis / centripetal / gravity
    M, c, g = rs.equations_of_motion(arm)      # the same, fast, from the chain's structure
    Gamma = rs.christoffel_symbols(M, arm.q)   # Gamma[i, j, k]
    C = rs.coriolis_matrix(M, arm.q)           # c = C dq
    J = rs.point_jacobian(arm, 2, "com")
    Lam = rs.task_space_mass_matrix(M, J, at={theta1: 0})   # Exercise 10
    M_f = rs.to_numeric(M, arm.q, params={...})             # numpy, batched

The course's symbols (theta1..6, dtheta1..6, ddtheta1..6, m1..6, L1..6, I1..6, g, m, t) are importable from
here; they are plain sympy Symbols, equal to the ones a student types. ``rs.init_printing()`` shows rates
with dots.
"""

from .lagrange import Dynamics, decompose, euler_lagrange, time_derivative
from .numeric import NumericFunction, to_numeric
from .planar import (
    PRISMATIC,
    REVOLUTE,
    Link,
    PlanarChain,
    angular_velocities,
    com_positions,
    com_velocities,
    equations_of_motion,
    gravity_forces,
    kinetic_energies,
    kinetic_energy,
    lagrangian,
    mass_matrix,
    point_jacobian,
    point_position,
    potential_energies,
    potential_energy,
    velocity_quadratic_forces,
)
from .printing import init_printing, latex
from .robots import planar_2r, planar_nr, rp_arm
from .symbols import (
    I1,
    I2,
    I3,
    I4,
    I5,
    I6,
    L1,
    L2,
    L3,
    L4,
    L5,
    L6,
    Coordinates,
    acceleration_symbol,
    coordinates,
    course_symbols,
    ddtheta1,
    ddtheta2,
    ddtheta3,
    ddtheta4,
    ddtheta5,
    ddtheta6,
    dtheta1,
    dtheta2,
    dtheta3,
    dtheta4,
    dtheta5,
    dtheta6,
    g,
    m,
    m1,
    m2,
    m3,
    m4,
    m5,
    m6,
    rate_symbol,
    t,
    theta1,
    theta2,
    theta3,
    theta4,
    theta5,
    theta6,
)
from .task_space import task_space_mass_matrix
from .terms import (
    CENTRIPETAL,
    CORIOLIS,
    GRAVITY,
    MASS_MATRIX,
    OTHER,
    Term,
    TermTable,
    christoffel_symbols,
    classify_terms,
    coriolis_matrix,
    velocity_product_terms,
)

__all__ = [
    # description
    "Link", "PlanarChain", "REVOLUTE", "PRISMATIC", "rp_arm", "planar_2r", "planar_nr",
    "Coordinates", "coordinates", "rate_symbol", "acceleration_symbol", "course_symbols",
    # kinematics and energies
    "com_positions", "com_velocities", "angular_velocities", "kinetic_energies", "potential_energies",
    "kinetic_energy", "potential_energy", "lagrangian", "point_position", "point_jacobian",
    # derivation
    "euler_lagrange", "time_derivative", "decompose", "Dynamics", "equations_of_motion", "mass_matrix",
    "velocity_quadratic_forces", "gravity_forces",
    "christoffel_symbols", "coriolis_matrix", "velocity_product_terms", "classify_terms", "Term", "TermTable",
    "MASS_MATRIX", "CORIOLIS", "CENTRIPETAL", "GRAVITY", "OTHER",
    "task_space_mass_matrix",
    # numbers and printing
    "to_numeric", "NumericFunction", "latex", "init_printing",
    # the course's symbols
    "t", "g", "m",
    "theta1", "theta2", "theta3", "theta4", "theta5", "theta6",
    "dtheta1", "dtheta2", "dtheta3", "dtheta4", "dtheta5", "dtheta6",
    "ddtheta1", "ddtheta2", "ddtheta3", "ddtheta4", "ddtheta5", "ddtheta6",
    "m1", "m2", "m3", "m4", "m5", "m6",
    "L1", "L2", "L3", "L4", "L5", "L6",
    "I1", "I2", "I3", "I4", "I5", "I6",
]
