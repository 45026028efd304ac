"""robodyn: the dynamics of open-chain robots, as in Modern Robotics chapter 8.

    import robodyn as rd
    chain = rd.robots.ur5()
    tau = rd.inverse_dynamics(chain, theta, dtheta, ddtheta)

Conventions are MR's: twists [w; v], wrenches [m; f], chains as (M_list, G_list, S_list).
"""

from . import robots, spatial
from .chain import DEFAULT_GRAVITY, Actuators, OpenChain
from .inverse import RneaTrace, inverse_dynamics, rnea_trace
from .spatial import (
    Ad,
    ad,
    exp3,
    exp6,
    inertia_in_frame,
    kinetic_energy_of_body,
    parallel_axis,
    point_mass_inertia,
    principal_axes,
    rigid_body_acceleration,
    rigid_body_wrench,
    skew,
    spatial_inertia,
    trans_inv,
    unskew,
)

__version__ = "0.1.0"
