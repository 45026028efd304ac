"""The open-chain model: the MR code library's data (M_list, G_list, S_list), validated once on construction.

An `OpenChain` is a description, never a workspace: algorithms take it as their first argument and leave it
unchanged. On construction it checks the physics (rigid transforms, revolute or prismatic screws, valid
spatial inertias) and precomputes what every algorithm needs, in the link frames:

- `M_home[i]`: the home pose M_i of frame {i} in the base frame, i = 0 (base) .. n + 1 (end effector);
- `A[i - 1]`: the screw axis A_i of joint i expressed in frame {i} (MR eq. 8.50: A_i = Ad_{M_i^-1} S_i).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _checks
from .spatial import _Ad, _ad, _adjoints, _ExpTable, _skew, _trans_inv, check_mass, check_rotational_inertia

__all__ = ["OpenChain", "Actuators", "DEFAULT_GRAVITY"]

DEFAULT_GRAVITY = (0.0, 0.0, -9.81)


@dataclass(frozen=True)
class Actuators:
    """Geared motors at the joints (MR section 8.9), each field an (n,) array.

    gear_ratio G (joint speed times G is rotor speed), rotor_inertia I_rotor (about the rotor axis),
    viscous b_v and coulomb b_c friction at the joint (tau_fric = b_v dtheta + b_c sgn(dtheta)) and the gearbox
    efficiency eta in (0, 1] (motor torque = tau / (eta G) when the motor drives the joint).

    The course's model: the rotor adds the apparent inertia G^2 I_rotor to the diagonal of the mass matrix.
    Like the course, it neglects the rotor's gyroscopic coupling with the moving links (the rotor's own
    angular momentum about axes other than its spin axis), which is small next to G^2 I_rotor for large G.
    """

    gear_ratio: np.ndarray
    rotor_inertia: np.ndarray
    viscous: np.ndarray
    coulomb: np.ndarray
    efficiency: np.ndarray

    @classmethod
    def make(cls, n: int, gear_ratio=1.0, rotor_inertia=0.0, viscous=0.0, coulomb=0.0, efficiency=1.0):
        """Actuator data for n joints; each argument is a scalar (same for every joint) or an (n,) array."""
        vals = {}
        for name, x in dict(
            gear_ratio=gear_ratio, rotor_inertia=rotor_inertia, viscous=viscous, coulomb=coulomb,
            efficiency=efficiency,
        ).items():
            a = _checks.as_array(name, x)
            if a.ndim == 0:
                a = np.full(n, float(a))
            if a.shape != (n,):
                raise ValueError(f"{name} has shape {a.shape}, expected a scalar or ({n},), one value per joint")
            _checks.finite(name, a)
            vals[name] = a.copy()
        if np.any(vals["gear_ratio"] <= 0):
            raise ValueError("gear_ratio must be positive at every joint")
        for name in ("rotor_inertia", "viscous", "coulomb"):
            if np.any(vals[name] < 0):
                raise ValueError(f"{name} must be non-negative at every joint")
        if np.any((vals["efficiency"] <= 0) | (vals["efficiency"] > 1)):
            raise ValueError("efficiency must lie in (0, 1] at every joint")
        for a in vals.values():
            a.setflags(write=False)
        return cls(**vals)

    @property
    def apparent_inertia(self) -> np.ndarray:
        """G^2 I_rotor, the rotor inertia as felt at each joint."""
        return self.gear_ratio**2 * self.rotor_inertia


class OpenChain:
    """An n-joint open chain in the MR code library's format.

    Parameters
    ----------
    M_list : (n + 1, 4, 4)
        M_{i-1,i}, the pose of frame {i} in frame {i-1} at the home configuration. Frames 1..n are the link
        centre-of-mass frames, frame n + 1 the end-effector frame.
    G_list : (n, 6, 6)
        Spatial inertia G_i of link i in frame {i} (MR eq. 8.32); usually [[I_b, 0], [0, m I]].
    S_list : (6, n)
        Space-frame screw axes S_i = [w; v], one column per joint: revolute (w != 0, w . v = 0) or prismatic
        (w = 0, v != 0). |w| need not be 1; exponentials are exact (as MR's MatrixExp6).
    gravity : (3,)
        The gravity vector in the base frame; algorithms use it whenever their g argument is None.
    actuators : Actuators, optional
        Gear ratios, rotor inertias and friction; see `Actuators` and `robodyn.actuation`.
    name, joint_names : optional labels (joint_names default to "theta1", "theta2", ...).
    """

    def __init__(self, M_list, G_list, S_list, gravity=DEFAULT_GRAVITY, actuators=None, name="chain",
                 joint_names=None):
        S = _checks.as_array("S_list", S_list)
        if S.ndim != 2 or S.shape[0] != 6:
            hint = ""
            if S.ndim == 2 and S.shape[1] == 6:
                hint = f"; it looks transposed: pass S_list.T, the screw axes as columns (6, {S.shape[0]})"
            raise ValueError(f"S_list has shape {_checks._shape_str(S.shape)}, expected (6, n){hint}")
        n = S.shape[1]
        if n < 1:
            raise ValueError("S_list has no columns: a chain needs at least one joint")
        _checks.finite("S_list", S)
        M = _checks.as_array("M_list", M_list)
        if M.shape != (n + 1, 4, 4):
            hint = ""
            if M.shape == (n, 4, 4):
                hint = (f"; it has one frame per link but no end-effector frame M_{{{n},{n + 1}}} "
                        "(use the identity if the end effector is at the last link's frame)")
            raise ValueError(f"M_list has shape {_checks._shape_str(M.shape)}, expected ({n + 1}, 4, 4) "
                             f"for {n} joints (n + 1 frames){hint}")
        _checks.finite("M_list", M)
        G = _checks.as_array("G_list", G_list)
        if G.shape != (n, 6, 6):
            raise ValueError(f"G_list has shape {_checks._shape_str(G.shape)}, expected ({n}, 6, 6), "
                             "one spatial inertia per link")
        _checks.finite("G_list", G)
        for i in range(n + 1):
            _check_rigid(M[i], f"M_list[{i}]")
        self.n = n
        self.joint_types = tuple(_check_screw(S[:, i], i) for i in range(n))
        self.mass = np.empty(n)
        self.com = np.empty((n, 3))  # centre of mass of link i in frame {i} (zero for MR's CoM frames)
        for i in range(n):
            self.mass[i], self.com[i] = _check_spatial_inertia(G[i], f"G_list[{i}]")
        self.M_list = M.copy()
        self.G_list = 0.5 * (G + np.swapaxes(G, -1, -2))
        self.S_list = S.copy()
        self.gravity = _checks.fixed("gravity", gravity, (3,))
        self.name = str(name)
        if joint_names is None:
            joint_names = tuple(f"theta{i + 1}" for i in range(n))
        if len(joint_names) != n:
            raise ValueError(f"joint_names has {len(joint_names)} names, expected {n}")
        self.joint_names = tuple(joint_names)
        if actuators is not None and not isinstance(actuators, Actuators):
            raise ValueError("actuators must be an Actuators instance (see Actuators.make) or None")
        if actuators is not None and actuators.gear_ratio.shape != (n,):
            raise ValueError(f"actuators are given for {actuators.gear_ratio.shape[0]} joints, expected {n}")
        self.actuators = actuators
        self._com_offset = bool(np.any(self.com != 0))
        self._precompute()
        for a in (self.M_list, self.G_list, self.S_list, self.gravity, self.mass, self.com):
            a.setflags(write=False)

    def _precompute(self):
        n = self.n
        M_home = np.empty((n + 2, 4, 4))
        M_home[0] = np.eye(4)
        for i in range(n + 1):
            M_home[i + 1] = M_home[i] @ self.M_list[i]
        self.M_home = M_home
        A = np.empty((n, 6))
        for i in range(n):
            A[i] = _Ad(_trans_inv(M_home[i + 1])) @ self.S_list[:, i]
        self.A = A
        # T_{i,i-1} at home: M_{i-1,i}^-1, for i = 1..n+1
        Minv = _trans_inv(self.M_list)
        self._Minv_R = Minv[:, :3, :3].copy()
        self._Minv_p = Minv[:, :3, 3].copy()
        self._Ad_tip = _Ad(Minv[n])  # Ad_{T_{n+1,n}}, constant: the end effector is fixed to link n
        self._adA = _ad(A)
        self._L = np.tril(np.ones((n, n)))
        self._exp_A = _ExpTable(A)
        self._exp_S = _ExpTable(self.S_list.T)
        self._exp_S_basis_T = np.ascontiguousarray(np.swapaxes(self._exp_S.basis, 1, 2))  # (n, 16, 6)
        self._M_home4 = M_home[1:].copy()  # home poses M_1 .. M_{n+1}

    # ---------------------------------------------------------------- kinematics used by every algorithm
    def _link_transforms(self, theta: np.ndarray):
        """R, p of T_{i,i-1} = exp(-[A_i] theta_i) M_{i-1,i}^-1 for i = 1..n; theta (B, n) -> (B, n, 3, 3), (B, n, 3)."""
        E = self._exp_A(-theta)
        Re, pe = E[..., :3, :3], E[..., :3, 3]
        R = Re @ self._Minv_R[: self.n]
        p = (Re @ self._Minv_p[: self.n, :, None])[..., 0] + pe
        return R, p

    def _link_adjoints(self, theta: np.ndarray):
        """[Ad_{T_{i,i-1}}] for i = 1..n, with the transforms: (B, n, 6, 6), R, p."""
        R, p = self._link_transforms(theta)
        return _adjoints(R, p)[0], R, p

    def with_actuators(self, actuators):
        """A copy of this chain carrying other actuator data (None removes it)."""
        return OpenChain(self.M_list, self.G_list, self.S_list, self.gravity, actuators, self.name,
                         self.joint_names)

    def with_gravity(self, gravity):
        """A copy of this chain with another gravity vector."""
        return OpenChain(self.M_list, self.G_list, self.S_list, gravity, self.actuators, self.name,
                         self.joint_names)

    def __repr__(self):
        joints = "".join(self.joint_types)
        act = ", with actuators" if self.actuators is not None else ""
        gravity = ", ".join(f"{x:g}" for x in self.gravity)
        return f"OpenChain({self.name!r}, {self.n} joints {joints}, gravity=({gravity}){act})"


def _check_rigid(T: np.ndarray, name: str) -> None:
    R = T[:3, :3]
    if np.max(np.abs(T[3] - (0, 0, 0, 1))) > _checks.RIGID_TOL:
        raise ValueError(f"{name} is not a homogeneous transform: its last row must be [0, 0, 0, 1]")
    if np.max(np.abs(R.T @ R - np.eye(3))) > _checks.RIGID_TOL or np.linalg.det(R) < 0:
        raise ValueError(f"{name} is not a rigid transform: its rotation part must be orthonormal with det +1")


def _check_screw(S: np.ndarray, i: int) -> str:
    w, v = S[:3], S[3:]
    wn, vn = np.linalg.norm(w), np.linalg.norm(v)
    if wn > _checks.SCREW_TOL:
        if abs(w @ v) > 1e-6 * max(1.0, wn * vn):
            raise ValueError(
                f"S_list[:, {i}] = {S.tolist()} is neither revolute nor prismatic: a revolute axis needs "
                f"w . v = 0 (here {w @ v:.3g}); a helical joint is not supported"
            )
        return "R"
    if vn > _checks.SCREW_TOL:
        return "P"
    raise ValueError(f"S_list[:, {i}] is zero: a screw axis needs w != 0 (revolute) or v != 0 (prismatic)")


def _check_spatial_inertia(G: np.ndarray, name: str):
    """Mass and centre of mass (in the link frame) of a spatial inertia; ValueError if it is not physical.

    A spatial inertia in a frame displaced from the centre of mass has the form
    [[I_c + m [c]^T [c], m [c]], [m [c]^T, m I]] (MR eq. 8.42 with the frame offset c); the common MR case is c = 0.
    """
    if np.max(np.abs(G - G.T)) > _checks.INERTIA_TOL * max(1.0, float(np.max(np.abs(G)))):
        raise ValueError(f"{name} is not symmetric: a spatial inertia must equal its transpose")
    lower = G[3:, 3:]
    m = float(lower[0, 0])
    check_mass(m, f"the mass in {name} (its lower-right block m I)")
    if np.max(np.abs(lower - m * np.eye(3))) > _checks.INERTIA_TOL * max(1.0, m):
        raise ValueError(f"{name} lower-right block must be m I (the same mass on its diagonal, zeros elsewhere)")
    B = G[:3, 3:] / m  # = [c]
    if np.max(np.abs(B + B.T)) > 1e-9 * max(1.0, float(np.max(np.abs(B)))):
        raise ValueError(f"{name} off-diagonal block must be m [c] (skew-symmetric) for a rigid body")
    c = np.array([B[2, 1], B[0, 2], B[1, 0]])
    C = _skew(c)
    I_c = G[:3, :3] - m * C.T @ C
    check_rotational_inertia(I_c, f"the rotational inertia in {name}")
    return m, c
