"""Planar chains described by their link geometry, and their dynamics derived from that structure.

Describe, then derive. A :class:`PlanarChain` is a list of :class:`Link` s in the vertical x-y plane, gravity
along -y. Joint i is revolute (it adds theta_i to the absolute angle of every later link) or prismatic (it
slides link i by theta_i along the current link direction). With phi_i the absolute angle of link i, every
point of the chain sits at

    p = sum_a r_a u(alpha_a),    u(alpha) = (cos alpha, sin alpha),

where each alpha_a is some phi_i and each r_a a length, possibly plus a prismatic coordinate. Its velocity and
Jacobian columns are sums of the same form (d/dt u(alpha) = dalpha u(alpha + pi/2)), and every dot product
has a closed form,

    u(alpha) . u(beta) = cos(alpha - beta),

so M = sum_i (m_i J_vi^T J_vi + I_i J_wi^T J_wi) comes out directly as sums of cosines of sums of joint angles
(cos(theta2), cos(theta2 + theta3), ...), with nothing left to simplify. c follows from the Christoffel
symbols of that M (derivatives of cosines stay readable) and g from the potential P = sum_i m_i g y_i.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from . import _core
from .lagrange import Dynamics
from .symbols import Coordinates, coordinates
from .symbols import g as g_symbol
from .terms import _christoffel, velocity_products

__all__ = [
    "Link", "PlanarChain", "REVOLUTE", "PRISMATIC",
    "com_positions", "com_velocities", "angular_velocities", "kinetic_energies", "potential_energies",
    "kinetic_energy", "potential_energy", "lagrangian",
    "point_position", "point_jacobian",
    "mass_matrix", "velocity_quadratic_forces", "gravity_forces", "equations_of_motion",
]

REVOLUTE = "R"
PRISMATIC = "P"
_JOINTS = {"R": REVOLUTE, "revolute": REVOLUTE, "P": PRISMATIC, "prismatic": PRISMATIC}
_HALF_PI = sp.pi / 2


def _param(name: str, x, nonnegative: bool = False) -> sp.Expr:
    e = _core.expr(name, x)
    if e.free_symbols == set() and e.is_real is False:
        raise ValueError(f"{name} = {e} is not a real number")
    if nonnegative and e.is_number and e.is_negative:
        raise ValueError(f"{name} = {x!r} must not be negative")
    return e


@dataclass(frozen=True)
class Link:
    """One link of a planar chain and the joint that moves it.

    joint   : "R" (revolute about z, at the joint) or "P" (prismatic, sliding along the link direction).
    mass    : m_i (a sympy expression or a number).
    inertia : scalar inertia I_i about the centre of mass, out of the plane (0 = point mass).
    length  : distance from joint i to joint i + 1 along the link (for a prismatic joint: at theta_i = 0).
    com     : distance from joint i to the centre of mass along the link (for a prismatic joint: at
              theta_i = 0, so the centre of mass sits at theta_i + com).
    """

    joint: str
    mass: sp.Expr
    inertia: sp.Expr = sp.Integer(0)
    length: sp.Expr = sp.Integer(0)
    com: sp.Expr = sp.Integer(0)

    def __post_init__(self):
        if not isinstance(self.joint, str) or self.joint not in _JOINTS:
            raise ValueError(f"joint={self.joint!r} is not known; expected 'R' (revolute) or 'P' (prismatic)")
        object.__setattr__(self, "joint", _JOINTS[self.joint])
        object.__setattr__(self, "mass", _param("mass", self.mass, nonnegative=True))
        object.__setattr__(self, "inertia", _param("inertia", self.inertia, nonnegative=True))
        object.__setattr__(self, "length", _param("length", self.length))
        object.__setattr__(self, "com", _param("com", self.com))


def _merge(terms):
    """Combine terms (r, alpha) that share an angle; drop zero ones. Order of first appearance is kept."""
    out: dict = {}
    for r, a in terms:
        out[a] = out.get(a, 0) + r
    return tuple((sp.factor_terms(r), a) for a, r in out.items() if r != 0)


def _dot(A, B) -> sp.Expr:
    """(sum_a r_a u(alpha_a)) . (sum_b s_b u(beta_b)) = sum_ab r_a s_b cos(alpha_a - beta_b)."""
    return sp.Add(*[ra * sb * sp.cos(a - b) for ra, a in A for sb, b in B])


def _norm2(A) -> sp.Expr:
    """|sum_a r_a u(alpha_a)|^2 = sum_a r_a^2 + 2 sum_{a<b} r_a r_b cos(alpha_a - alpha_b)."""
    terms = [ra**2 for ra, _ in A]
    for i, (ra, a) in enumerate(A):
        for rb, b in A[i + 1:]:
            terms.append(2 * ra * rb * sp.cos(a - b))
    return sp.Add(*terms)


def _xy(A) -> sp.Matrix:
    return sp.Matrix([sp.Add(*[r * sp.cos(a) for r, a in A]), sp.Add(*[r * sp.sin(a) for r, a in A])])


class PlanarChain:
    """A planar open chain in the vertical x-y plane, gravity g along -y: the description phase.

    Parameters
    ----------
    links : sequence of Link
        Link i is moved by joint i (1-based in the course's words; index i - 1 here).
    q : None, a Coordinates, or a sequence of n Symbols or functions of time
        The joint variables; default ``coordinates(n)``, i.e. theta1..thetan (use
        ``coordinates(n, time=True)`` for functions of time). With plain symbols, dq and ddq default to the
        course's names (dtheta1, ddtheta1).
    dq, ddq : optional sequences of Symbols (plain coordinates only).
    g : gravitational acceleration (default the symbol g), acting along -y: P_i = m_i g y_i.
    end_effector : (link, at), optional
        The point :func:`point_jacobian` uses by default: link number (1-based) and "com", "tip" or a distance
        along the link. Default (n, "tip"), the end of the last link.
    name : str, for display.

    Conventions
    -----------
    At theta = 0 the whole chain lies along +x. Joint 1 sits at the origin; a revolute joint i adds theta_i to
    the absolute angle phi_i of link i and every later link; a prismatic joint i moves link i (and everything
    after it) by theta_i along the direction of link i.
    """

    def __init__(self, links, q=None, dq=None, ddq=None, *, g=g_symbol, end_effector=None,
                 name="planar chain"):
        links = list(links) if not isinstance(links, (str, Link)) else [links]
        if not links:
            raise ValueError("links is empty, expected at least one Link")
        for i, link in enumerate(links):
            if not isinstance(link, Link):
                raise ValueError(f"links[{i}] is {_core._describe(link)}, expected a robodyn.symbolic.Link")
        self.links = tuple(links)
        n = len(links)
        if q is None:
            q = coordinates(n)
        self._co = _core.resolve(q, dq, ddq)
        if self._co.n != n:
            raise ValueError(f"q has {self._co.n} entries, expected {n} (one per link)")
        for i, link in enumerate(links):
            for field in ("mass", "inertia", "length", "com"):
                self._co.check_uses(f"links[{i}].{field}", getattr(link, field),
                                    allow_accelerations=False, allow_velocities=False)
                if getattr(link, field).free_symbols & self._co.declared():
                    raise ValueError(
                        f"links[{i}].{field} depends on a coordinate; link geometry must be constant"
                    )
        self.g = _param("g", g)
        if self.g.free_symbols & self._co.declared():
            raise ValueError("g depends on a coordinate; it must be a constant")
        self.end_effector = self._point_spec("end_effector", *(end_effector or (n, "tip")))
        self.name = name
        self._build_geometry()

    # ---- description --------------------------------------------------------------------------------
    @property
    def n(self) -> int:
        return len(self.links)

    @property
    def q(self) -> tuple:
        return self._co.q

    @property
    def dq(self) -> tuple:
        return self._co.dq

    @property
    def ddq(self) -> tuple:
        return self._co.ddq

    @property
    def coordinates(self) -> Coordinates:
        return Coordinates(self.q, self.dq, self.ddq)

    @property
    def joints(self) -> str:
        """The joint types as a string, e.g. "RP"."""
        return "".join(link.joint for link in self.links)

    @property
    def parameters(self) -> set:
        """Every free symbol of the description other than the coordinates (masses, lengths, inertias, g)."""
        out = set(self.g.free_symbols)
        for link in self.links:
            for field in ("mass", "inertia", "length", "com"):
                out |= getattr(link, field).free_symbols
        return out

    def __repr__(self) -> str:
        return f"PlanarChain({self.name!r}, joints={self.joints!r}, q=({', '.join(map(str, self.q))}))"

    # ---- geometry, in the internal plain symbols ------------------------------------------------------
    def _build_geometry(self):
        qs = self._co.qs
        phi = sp.Integer(0)
        origin: tuple = ()
        self._phi, self._origin, self._shift = [], [], []
        for link, qi in zip(self.links, qs, strict=True):
            shift = sp.Integer(0)
            if link.joint == REVOLUTE:
                phi = phi + qi
            else:
                shift = qi
            self._phi.append(phi)
            self._origin.append(origin)
            self._shift.append(shift)
            origin = _merge(origin + ((shift + link.length, phi),))
        self._com_terms = [self._terms(i, "com") for i in range(self.n)]
        self._com_columns = [self._columns(T) for T in self._com_terms]

    def _point_spec(self, name, link, at="com"):
        if isinstance(link, bool) or not isinstance(link, int) or not 1 <= link <= self.n:
            raise ValueError(f"{name}: link = {link!r}, expected a link number from 1 to {self.n}")
        if not (isinstance(at, str) and at in ("com", "tip")):
            at = _param(f"{name}: at", at)
            if at.free_symbols & self._co.declared():
                raise ValueError(
                    f"{name}: at = {at} depends on a coordinate; give a fixed distance along the link"
                )
        return (link, at)

    def _terms(self, i: int, at):
        """Position terms of a point of link i (0-based): 'com', 'tip', or a distance along the link."""
        link = self.links[i]
        s = link.com if at == "com" else link.length if at == "tip" else at
        return _merge(self._origin[i] + ((self._shift[i] + s, self._phi[i]),))

    def _columns(self, T):
        """dp/dq_j as term lists: d/dq_j (r u(alpha)) = dr/dq_j u(alpha) + r dalpha/dq_j u(alpha + pi/2)."""
        cols = []
        for qj in self._co.qs:
            col = []
            for r, a in T:
                dr, da = sp.diff(r, qj), sp.diff(a, qj)
                if dr != 0:
                    col.append((dr, a))
                if da != 0:
                    col.append((r * da, a + _HALF_PI))
            cols.append(_merge(col))
        return cols

    def _velocity_terms(self, cols):
        return _merge([(r * dqj, a) for col, dqj in zip(cols, self._co.dqs, strict=True) for r, a in col])

    def _angular_rate(self, i: int) -> sp.Expr:
        pairs = zip(self._co.qs, self._co.dqs, strict=True)
        return sp.Add(*[sp.diff(self._phi[i], qj) * dqj for qj, dqj in pairs])


def _chain(name: str, chain) -> PlanarChain:
    if not isinstance(chain, PlanarChain):
        raise ValueError(f"{name} is {_core._describe(chain)}, expected a robodyn.symbolic.PlanarChain "
                         "(e.g. robodyn.symbolic.rp_arm())")
    return chain


# ---- kinematics and energies ----------------------------------------------------------------------------


def com_positions(chain: PlanarChain) -> list[sp.Matrix]:
    """(x_i, y_i) of each link's centre of mass, a list of n (2, 1) Matrices (entry i - 1 is link i).

    Exercise 1(a): for the RP arm, x2 = theta2 cos(theta1), y2 = theta2 sin(theta1).
    """
    chain = _chain("chain", chain)
    return [chain._co.user(_xy(T)) for T in chain._com_terms]


def com_velocities(chain: PlanarChain) -> list[sp.Matrix]:
    """(dx_i/dt, dy_i/dt) of each centre of mass, a list of n (2, 1) Matrices, linear in dq.

    Identity (tested): equals the time derivative of com_positions.
    """
    chain = _chain("chain", chain)
    return [chain._co.user(_xy(chain._velocity_terms(cols))) for cols in chain._com_columns]


def angular_velocities(chain: PlanarChain) -> list[sp.Expr]:
    """omega_i = dphi_i/dt, the angular velocity of each link (the sum of the revolute rates up to link i)."""
    chain = _chain("chain", chain)
    return [chain._co.user(chain._angular_rate(i)) for i in range(chain.n)]


def kinetic_energies(chain: PlanarChain) -> list[sp.Expr]:
    """K_i = 1/2 m_i v_i^2 + 1/2 I_i omega_i^2 for each link, with v_i^2 in closed form (MR Exercise 8.1(c)).

    v_i^2 = sum_a r_a^2 + 2 sum_{a<b} r_a r_b cos(alpha_a - alpha_b) over the velocity terms of the centre of
    mass, so the result reads as the course writes it, e.g. K_2 = m2 (dtheta2^2 + theta2^2 dtheta1^2)/2 +
    I2 dtheta1^2/2 for the RP arm.

    Identity (tested): sum_i K_i = 1/2 dq^T M dq.
    """
    chain = _chain("chain", chain)
    out = []
    for i, (link, cols) in enumerate(zip(chain.links, chain._com_columns, strict=True)):
        v2 = _norm2(chain._velocity_terms(cols))
        out.append(chain._co.user(link.mass * v2 / 2 + link.inertia * chain._angular_rate(i) ** 2 / 2))
    return out


def potential_energies(chain: PlanarChain) -> list[sp.Expr]:
    """P_i = m_i g y_i for each link (gravity along -y)."""
    chain = _chain("chain", chain)
    pairs = zip(chain.links, chain._com_terms, strict=True)
    return [chain._co.user(link.mass * chain.g * _xy(T)[1]) for link, T in pairs]


def kinetic_energy(chain: PlanarChain) -> sp.Expr:
    """K = sum_i K_i."""
    return sp.Add(*kinetic_energies(chain))


def potential_energy(chain: PlanarChain) -> sp.Expr:
    """P = sum_i P_i."""
    return sp.Add(*potential_energies(chain))


def lagrangian(chain: PlanarChain) -> sp.Expr:
    """L = K - P = sum_i K_i - sum_i P_i (MR equation 8.1); feed it to euler_lagrange."""
    return kinetic_energy(chain) - potential_energy(chain)


# ---- points and Jacobians -------------------------------------------------------------------------------


def point_position(chain: PlanarChain, link: int | None = None, at="com") -> sp.Matrix:
    """(x, y) of a point on a link: its centre of mass ("com"), its far end ("tip") or a distance along it.

    link is 1-based; link=None means the chain's end_effector point.
    """
    chain = _chain("chain", chain)
    link, at = chain.end_effector if link is None else chain._point_spec("point", link, at)
    return chain._co.user(_xy(chain._terms(link - 1, at)))


def point_jacobian(chain: PlanarChain, link: int | None = None, at="com") -> sp.Matrix:
    """J(theta), 2 x n, with (dx/dt, dy/dt) = J(theta) dtheta for a point on a link (see point_position).

    Each column is a sum of terms r u(alpha) in closed form, so no simplification is needed.

    Identity (tested): J dq equals the time derivative of point_position.

    Example: for the RP arm at the centre of mass of link 2 (Exercise 10),
    J = [[-theta2 sin(theta1), cos(theta1)], [theta2 cos(theta1), sin(theta1)]].
    """
    chain = _chain("chain", chain)
    link, at = chain.end_effector if link is None else chain._point_spec("point", link, at)
    cols = chain._columns(chain._terms(link - 1, at))
    J = sp.zeros(2, chain.n)
    for j, col in enumerate(cols):
        J[:, j] = _xy(col)
    return chain._co.user(J)


# ---- dynamics -------------------------------------------------------------------------------------------


def _mass_matrix_plain(chain: PlanarChain) -> sp.Matrix:
    n = chain.n
    qs = chain._co.qs
    M = sp.zeros(n, n)
    for j in range(n):
        for k in range(j, n):
            parts = []
            for i, (link, cols) in enumerate(zip(chain.links, chain._com_columns, strict=True)):
                if link.mass != 0:
                    vv = _norm2(cols[j]) if j == k else _dot(cols[j], cols[k])
                    if vv != 0:
                        parts.append(link.mass * vv)
                if link.inertia != 0:
                    w = sp.diff(chain._phi[i], qs[j]) * sp.diff(chain._phi[i], qs[k])
                    if w != 0:
                        parts.append(link.inertia * w)
            M[j, k] = M[k, j] = sp.Add(*parts)
    return M


def mass_matrix(chain: PlanarChain) -> sp.Matrix:
    """M(theta) = sum_i (m_i J_vi^T J_vi + I_i J_wi^T J_wi), n x n, in closed form (MR section 8.1.3).

    Entries are grouped by link, each group a sum of cosines of sums of joint angles:
    for the 2R arm, M_11 = L1^2 m1 + m2 (L1^2 + 2 L1 L2 cos(theta2) + L2^2) (Exercise 3).

    Identities (tested): symmetric; 1/2 dq^T M dq = kinetic_energy(chain); equals robodyn.mass_matrix on the
    matching numeric robot.
    """
    chain = _chain("chain", chain)
    return chain._co.user(_mass_matrix_plain(chain))


def _gravity_plain(chain: PlanarChain) -> sp.Matrix:
    n = chain.n
    G = sp.zeros(n, 1)
    for j in range(n):
        parts = []
        for link, cols in zip(chain.links, chain._com_columns, strict=True):
            if link.mass != 0 and cols[j]:
                parts.append(link.mass * chain.g * _xy(cols[j])[1])  # dP_i/dq_j = m_i g dy_i/dq_j
        G[j] = _core.tidy(sp.Add(*parts))
    return G


def gravity_forces(chain: PlanarChain) -> sp.Matrix:
    """g(theta) = dP/dtheta with P = sum_i m_i g y_i, (n, 1), trigonometric terms collected.

    Identity (tested): equals the gradient of potential_energy(chain).

    Example: for the 2R arm, g = (L1 g (m1 + m2) cos(theta1) + L2 g m2 cos(theta1 + theta2),
    L2 g m2 cos(theta1 + theta2)).
    """
    chain = _chain("chain", chain)
    return chain._co.user(_gravity_plain(chain))


def velocity_quadratic_forces(chain: PlanarChain) -> sp.Matrix:
    """c(theta, dtheta) = dtheta^T Gamma(theta) dtheta from the Christoffel symbols of M, (n, 1).

    Each entry is grouped by velocity monomial (dtheta1^2, dtheta1 dtheta2, ...), each coefficient a sum of
    sines with factored coefficients. Identities (tested): c = C dq; equals robodyn's numeric c.
    """
    chain = _chain("chain", chain)
    c = velocity_products(_christoffel(_mass_matrix_plain(chain), chain._co.qs), chain._co.dqs)
    return chain._co.user(c)


def equations_of_motion(chain: PlanarChain) -> Dynamics:
    """tau = M(theta) ddtheta + c(theta, dtheta) + g(theta) of a planar chain, derived from its structure.

    M from the closed-form dot products of the link Jacobians, c from the Christoffel symbols of M, g from the
    potential. This is the fast route: it never calls simplify (a planar 4R takes about half a second), and
    the results are already readable.

    Returns
    -------
    Dynamics
        ``(M, c, g)``: (n, n), (n, 1), (n, 1) sympy Matrices in the chain's coordinates.

    Identities (tested)
    -------------------
    Equal (expand to zero) to decompose(euler_lagrange(lagrangian(chain), q), q); equal at random states to
    robodyn's numeric M, c and g of the matching catalogue robot; c = C dq; dM/dt - 2C skew-symmetric.

    Examples
    --------
    >>> from robodyn.symbolic import rp_arm
    >>> M, c, g = equations_of_motion(rp_arm())
    >>> c.T
    Matrix([[2*dtheta1*dtheta2*m2*theta2, -dtheta1**2*m2*theta2]])
    """
    chain = _chain("chain", chain)
    M = _mass_matrix_plain(chain)
    c = velocity_products(_christoffel(M, chain._co.qs), chain._co.dqs)
    G = _gravity_plain(chain)
    co = chain._co
    return Dynamics(co.user(M), co.user(c), co.user(G))
