"""The numeric model of a wheeled chain: the derived structure, cached, and the KKT solve.

Structure.  :func:`structure` returns the compiled ``coefficients(p) -> k`` (the parameter
combinations, evaluated once per chain), ``constraints(q, k) -> A`` and
``dynamics(q, dq, k) -> (M, h, a_bias, D)`` of :mod:`rollerracer.symbolic.chain` for a chain
shape (N, the rotors' platforms).  It is cached in the process, and on disk as the generated
numpy source in the user's cache folder
(``$ROLLERRACER_CACHE_DIR``, else ``$XDG_CACHE_HOME/rollerracer``, else
``~/.cache/rollerracer``; written atomically, keyed by the shape and a hash of the derivation's
source), so that a later run of a known shape does not import SymPy.  An unwritable cache
folder only costs the derivation again.

Coordinates.  The derivation is in absolute coordinates (x, y, theta_1 .. theta_N, chi); the
model works in q = (x, y, theta_1, phi_1 .. phi_(N-1), chi_1 .. chi_R), phi_i = theta_(i+1) -
theta_i, through the constant matrix P with q_abs = P q (M -> P^T M P, h -> P^T h, A -> A P,
D -> P^T D P).

Velocities.  The constraints A q' = 0, the prescribed rates E q' = s'(t) and the free
velocities G(q) q' = u, with u = (v1, omega) for no prescribed joint, (v1) for one, () for two
(the kinematic chain), followed by the rates of the torque-driven rotors, are one square
system :meth:`ChainModel.velocity` (v1 is the speed of the point s = 0 of platform 1 along
platform 1, omega = theta_1').  Where it is singular the constraints degenerate (S1 = 0 for
the racer): refused as a :class:`~rollerracer.errors.SingularControlError`.

Accelerations.  Lagrange's equations with the multipliers of the wheel pairs (lambda_i, the
lateral force on pair i along n_i) and the torques mu of the prescribed joints and rotors,

    M q'' - A^T lambda - E^T mu = Q - h - D q',   A q'' = -a_bias,   E q'' = s''(t),

are solved numerically at every evaluation (:meth:`ChainModel.accelerations`).  Q holds the
torques of the torque, servo and passive joints (motor, -stiffness phi - damping phi') and of
the torque-driven rotors.  Note the sign of pair 2 against the racer's convention:
``lambda_2`` here is the force along n2, the racer's lambda2 the force along -n2.
"""

from __future__ import annotations

import hashlib
import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..chain import Chain
from ..controls import PeriodicControl
from ..errors import InvalidParameterError, SingularControlError
from ..io import atomic_write
from ..symbolic import chain as derivation

__all__ = ["ChainModel", "structure", "cache_folder", "SINGULAR_RATIO"]

#: the velocity system counts as singular below this Hadamard ratio |det K| / prod |rows|
SINGULAR_RATIO = 1e-9

_STRUCTURES: dict[tuple, object] = {}


def cache_folder() -> Path:
    """The folder of the on-disk cache of derived chain structures."""
    explicit = os.environ.get("ROLLERRACER_CACHE_DIR")
    if explicit:
        return Path(explicit) / "chains"
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "rollerracer" / "chains"


def _derivation_hash() -> str:
    source = Path(derivation.__file__).read_bytes()
    return hashlib.sha256(source).hexdigest()[:16]


def _cache_name(shape: tuple) -> str:
    n, rotors = shape
    tail = "_".join(map(str, rotors)) if rotors else "none"
    return f"chain_n{n}_rotors_{tail}_{_derivation_hash()}.py"


def _compile(source: str, name: str):
    namespace: dict = {}
    exec(compile(source, name, "exec"), namespace)  # noqa: S102 - our own generated code
    return namespace["constraints"], namespace["dynamics"], namespace["coefficients"]


def structure(shape: tuple, *, use_disk: bool = True):
    """The compiled ``(constraints, dynamics, coefficients)`` of a shape ``(N, rotor
    platforms)``: from the process cache, else the disk cache, else derived (and then stored
    in both)."""
    shape = (int(shape[0]), tuple(int(r) for r in shape[1]))
    cached = _STRUCTURES.get(shape)
    if cached is not None:
        return cached
    path = cache_folder() / _cache_name(shape)
    evaluate = None
    if use_disk and path.is_file():
        try:
            evaluate = _compile(path.read_text(encoding="utf-8"), str(path))
        except (SyntaxError, KeyError, ValueError, OSError):  # damaged: derive and overwrite
            evaluate = None
    if evaluate is None:
        source = derivation.generate_source(*shape)
        evaluate = _compile(source, f"<chain {shape}>")
        if use_disk:
            try:
                path.parent.mkdir(parents=True, exist_ok=True)
                atomic_write(path, lambda tmp: tmp.write_text(source, encoding="utf-8"))
            except OSError:  # a cache folder that cannot be written: derive again next time
                pass
    _STRUCTURES[shape] = evaluate
    return evaluate


def parameter_vector(chain: Chain) -> np.ndarray:
    """The numbers of the chain in the order of the derivation's parameter symbols."""
    values = []
    for p in chain.platforms:
        by_name = {"m": p.mass, "I": p.inertia, "front": p.front or 0.0, "rear": p.rear or 0.0,
                   "wheel": p.wheel, "com": p.com, "k": p.friction, "b": p.track}
        values += [float(by_name[name]) for name in derivation.PLATFORM_PARAMETERS]
    values += [float(r.inertia) for r in chain.rotors]
    return np.array(values)


@dataclass(frozen=True, eq=False)
class Evaluation:
    """Everything the model knows at one instant (relative coordinates)."""

    t: float
    q: np.ndarray
    dq: np.ndarray
    ddq: np.ndarray
    lambdas: np.ndarray          # lateral force on each wheel pair along n_i
    mu: np.ndarray               # torques of the prescribed joints and rotors (their order)
    applied: np.ndarray          # Q: the torques of the other joints and the torque rotors
    motor_power: float
    dissipation: float
    kinetic_energy: float
    potential_energy: float


@dataclass(frozen=True, eq=False)
class ChainModel:
    """The numeric model of one chain (see the module docstring)."""

    chain: Chain
    evaluate: object = field(default=None, repr=False)

    def __post_init__(self) -> None:
        c = self.chain
        if self.evaluate is None:
            object.__setattr__(self, "evaluate", structure(c.shape))
        n, r = c.n_platforms, len(c.rotors)
        size = n + 2 + r
        P = np.zeros((size, size))
        P[0, 0] = P[1, 1] = 1.0
        for k in range(n):  # theta_(k+1) = theta_1 + phi_1 + ... + phi_k
            P[2 + k, 2] = 1.0
            P[2 + k, 3:3 + k] = 1.0
        for j in range(r):
            P[2 + n + j, 2 + n + j] = 1.0
        prescribed = [(2 + j, joint.control) for j, joint in enumerate(c.joints, start=1)
                      if joint.prescribed]
        prescribed += [(2 + n + j, rot.control) for j, rot in enumerate(c.rotors)
                       if rot.prescribed]
        vehicle_free = 2 - len(c.prescribed_joints)
        free_rotors = [2 + n + j for j, rot in enumerate(c.rotors) if not rot.prescribed]
        scale = max(abs(v) for p in c.platforms for v in (p.wheel, p.com, p.front or 0.0,
                                                           p.rear or 0.0)) or 1.0
        sets = object.__setattr__
        sets(self, "P", P)
        sets(self, "size", size)
        sets(self, "params", parameter_vector(c))
        sets(self, "k", self.evaluate[2](self.params))
        sets(self, "prescribed", tuple(prescribed))
        sets(self, "prescribed_index", np.array([i for i, _ in prescribed], dtype=int))
        sets(self, "vehicle_free", vehicle_free)
        sets(self, "free_rotors", tuple(free_rotors))
        sets(self, "free_index", np.array([i for i in range(size)
                                           if i not in {k for k, _ in prescribed}], dtype=int))
        sets(self, "length", scale)
        sets(self, "PT", P.T.copy())
        E = np.zeros((len(prescribed), size))
        E[np.arange(len(prescribed)), [i for i, _ in prescribed]] = 1.0
        sets(self, "E", E)
        sets(self, "column_scale", np.where(np.arange(size) >= 2, 1.0 / scale, 1.0))
        sets(self, "driven_joints", tuple((j, joint) for j, joint in enumerate(c.joints, 1)
                                          if not joint.prescribed))

    # --- coordinates ------------------------------------------------------------------------
    @property
    def n_free_velocities(self) -> int:
        """The free velocities u: (v1, omega)[:2 - p] and the torque rotors' rates."""
        return self.vehicle_free + len(self.free_rotors)

    def prescribed_values(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(s, s', s'') of the prescribed coordinates at time t."""
        k = len(self.prescribed)
        s, ds, dds = np.empty(k), np.empty(k), np.empty(k)
        for i, (_, c) in enumerate(self.prescribed):
            s[i], ds[i], dds[i] = c.phi(t), c.dphi(t), c.ddphi(t)
        return s, ds, dds

    def full_coordinates(self, t: float, q_free: np.ndarray) -> np.ndarray:
        """q from its non-prescribed part and the controls."""
        q = np.empty(self.size)
        q[self.free_index] = q_free
        q[self.prescribed_index] = self.prescribed_values(t)[0]
        return q

    def constraint_rows(self, q: np.ndarray) -> np.ndarray:
        """A(q) in the relative coordinates: A q' = (n_i . v_Ci)_i."""
        return self.evaluate[0](self.P @ q, self.k) @ self.P

    def _dynamics(self, q: np.ndarray, dq: np.ndarray):
        P = self.P
        M, h, a_bias, D = self.evaluate[1](P @ q, P @ dq, self.k)
        return self.PT @ M @ P, self.PT @ h, a_bias, self.PT @ D @ P

    def _free_rows(self, q: np.ndarray) -> np.ndarray:
        G = np.zeros((self.n_free_velocities, self.size))
        if self.vehicle_free >= 1:
            G[0, 0], G[0, 1] = math.cos(q[2]), math.sin(q[2])
        if self.vehicle_free == 2:
            G[1, 2] = 1.0
        for row, index in enumerate(self.free_rotors, start=self.vehicle_free):
            G[row, index] = 1.0
        return G

    def velocity_matrix(self, q: np.ndarray, A: np.ndarray | None = None) -> np.ndarray:
        """K = [A; E; G]: K q' = (0, s', u) (``A``: the constraint rows, computed unless
        given)."""
        A = self.constraint_rows(q) if A is None else A
        return np.vstack([A, self.E, self._free_rows(q)])

    def _ratio(self, K: np.ndarray) -> float:
        K = K * self.column_scale
        norms = np.sqrt(np.einsum("ij,ij->i", K, K))
        if np.any(norms == 0):
            return 0.0
        return float(abs(np.linalg.det(K)) / np.prod(norms))

    def singularity_ratio(self, q: np.ndarray) -> float:
        """|det K| / prod |rows of K| with the angle columns scaled by the chain's length:
        1 for orthogonal rows, 0 where the constraints degenerate (dimensionless)."""
        return self._ratio(self.velocity_matrix(q))

    def orientation(self, t: float, q_free: np.ndarray) -> float:
        """The sign of det K at a state of a run: it changes only across a singular
        configuration, which a step may jump over (the run checks it after every step)."""
        q = self.full_coordinates(t, q_free)
        return float(np.sign(np.linalg.det(self.velocity_matrix(q) * self.column_scale)))

    def velocity(self, t: float, q: np.ndarray, u: np.ndarray,
                 rates: np.ndarray | None = None, A: np.ndarray | None = None) -> np.ndarray:
        """q' from the constraints, the prescribed rates (``rates``: s'(t), computed unless
        given) and the free velocities u."""
        K = self.velocity_matrix(q, A)
        if rates is None:
            rates = self.prescribed_values(t)[1]
        rhs = np.concatenate([np.zeros(self.chain.n_platforms), rates,
                              np.asarray(u, dtype=float)])
        ratio = self._ratio(K)
        if not ratio > SINGULAR_RATIO:
            raise SingularControlError(
                f"the wheel constraints of the chain degenerate at t = {t:.6g} (joint angles "
                f"{_angles(q, self.chain.n_platforms)}, singularity ratio {ratio:.3g}): the "
                "knife edges cannot all hold there")
        return np.linalg.solve(K, rhs)

    def local_connection(self, angles) -> np.ndarray:
        """A(phi) of a kinematic chain (two prescribed joints, no torque rotor): the body
        velocity (v1, v2, omega) of platform 1 is -A(phi) (phi_a', phi_b') for the rates of the
        two prescribed joints a < b, at the joint angles ``angles`` (all N - 1 of them)."""
        if self.n_free_velocities != 0 or len(self.chain.prescribed_joints) != 2:
            raise InvalidParameterError(
                "the local connection belongs to a kinematic chain (two prescribed joints, "
                f"no torque-driven rotor); this chain has {self.n_free_velocities} free "
                "velocities")
        q = np.zeros(self.size)
        q[3:2 + self.chain.n_platforms] = np.asarray(angles, dtype=float)
        K = self.velocity_matrix(q)
        n = self.chain.n_platforms
        columns = []
        for j in self.chain.prescribed_joints:
            rates = np.zeros(len(self.prescribed))
            rates[[i for i, (index, _) in enumerate(self.prescribed) if index == 2 + j]] = 1.0
            dq = np.linalg.solve(K, np.concatenate([np.zeros(n), rates]))
            columns.append(-dq[:3])  # at theta_1 = 0 the world axes are platform 1's
        return np.column_stack(columns)

    def free_velocities(self, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        """u = G(q) q'."""
        return self._free_rows(q) @ dq

    def free_accelerations(self, q: np.ndarray, dq: np.ndarray, ddq: np.ndarray) -> np.ndarray:
        """u' = G q'' + G' q' (v1' = tau1 . r'' + omega (n1 . r'))."""
        du = self._free_rows(q) @ ddq
        if self.vehicle_free >= 1:
            c, s = math.cos(q[2]), math.sin(q[2])
            du[0] += dq[2] * (-s * dq[0] + c * dq[1])
        return du

    # --- forces and accelerations -----------------------------------------------------------
    def applied_forces(self, t: float, q: np.ndarray, dq: np.ndarray):
        """(Q, motor power of the non-prescribed joints and rotors, damper dissipation,
        spring energy)."""
        c = self.chain
        Q = np.zeros(self.size)
        motor = dissipated = spring = 0.0
        for j, joint in self.driven_joints:
            i = 2 + j
            phi, dphi = q[i], dq[i]
            drive = float(joint.control.torque(t, phi, dphi)) if joint.control is not None \
                else 0.0
            Q[i] = drive - joint.stiffness * phi - joint.damping * dphi
            motor += drive * dphi
            dissipated += joint.damping * dphi**2
            spring += 0.5 * joint.stiffness * phi**2
        for r, rotor in enumerate(c.rotors):
            if rotor.prescribed:
                continue
            i = 2 + c.n_platforms + r
            drive = float(rotor.control.torque(t, q[i], dq[i]))
            Q[i] = drive
            motor += drive * dq[i]
        return Q, motor, dissipated, spring

    def accelerations(self, t: float, q: np.ndarray, dq: np.ndarray,
                      ddprescribed: np.ndarray | None = None,
                      A: np.ndarray | None = None) -> Evaluation:
        """q'', the multipliers and the energy rates at (t, q, q') (see the module);
        ``ddprescribed`` is s''(t) and ``A`` the constraint rows (computed unless given)."""
        M, h, a_bias, D = self._dynamics(q, dq)
        A = self.constraint_rows(q) if A is None else A
        Q, motor, damper, spring = self.applied_forces(t, q, dq)
        n, k, m = self.size, A.shape[0], self.E.shape[0]
        K = np.zeros((n + k + m, n + k + m))
        K[:n, :n] = M
        K[:n, n:n + k] = -A.T
        K[:n, n + k:] = -self.E.T
        K[n:n + k, :n] = A
        K[n + k:, :n] = self.E
        if ddprescribed is None:
            ddprescribed = self.prescribed_values(t)[2]
        rhs = np.concatenate([Q - h - D @ dq, -a_bias, ddprescribed])
        z = np.linalg.solve(K, rhs)
        ddq, lambdas, mu = z[:n], z[n:n + k], z[n + k:]
        motor += float(mu @ dq[self.prescribed_index]) if m else 0.0
        return Evaluation(
            t=t, q=q, dq=dq, ddq=ddq, lambdas=lambdas, mu=mu, applied=Q,
            motor_power=motor, dissipation=float(dq @ D @ dq) + damper,
            kinetic_energy=0.5 * float(dq @ M @ dq), potential_energy=spring)

    def state(self, t: float, q_free: np.ndarray, u: np.ndarray) -> Evaluation:
        """The evaluation at a state of a run (non-prescribed coordinates and u)."""
        s, ds, dds = self.prescribed_values(t)
        q = np.empty(self.size)
        q[self.free_index] = q_free
        q[self.prescribed_index] = s
        A = self.constraint_rows(q)
        dq = self.velocity(t, q, u, ds, A)
        return self.accelerations(t, q, dq, dds, A)

    # --- checks before a run ------------------------------------------------------------------
    def check_shape_path(self, t_end: float, samples_per_period: int = 4096,
                         max_samples: int = 200_000) -> None:
        """When every joint is prescribed, the shape is known in time: refuse a control that
        drives it through a singular shape (SingularControlError naming t and the angles).

        Sampled: one period when every joint control is periodic with one period, else the
        horizon (``samples_per_period`` per longest period, at most ``max_samples``); a
        sign change of det K between two samples counts as a crossing."""
        c = self.chain
        if not c.joints or any(not j.prescribed for j in c.joints):
            return  # no shape, or it follows the run: checked at every step instead
        controls = [j.control for j in c.joints]
        periods = {float(k.period) for k in controls}
        if all(isinstance(k, PeriodicControl) for k in controls) and len(periods) == 1:
            span, period = periods.pop(), None
        else:
            span, period = float(t_end), max(periods)
        count = samples_per_period if period is None else \
            int(min(max_samples, max(samples_per_period, samples_per_period * span / period)))
        previous = None
        for t in np.linspace(0.0, span, count + 1):
            q = self.full_coordinates(float(t), np.zeros(len(self.free_index)))
            K = self.velocity_matrix(q)
            ratio = self._ratio(K)
            sign = np.sign(np.linalg.det(K * self.column_scale))
            if not ratio > SINGULAR_RATIO or (previous is not None and sign != previous):
                raise SingularControlError(
                    f"the joint controls drive the chain through a singular shape at t = "
                    f"{t:.6g} (joint angles {_angles(q, c.n_platforms)}, singularity ratio "
                    f"{ratio:.3g}): the wheel constraints degenerate there")
            previous = sign


def _angles(q: np.ndarray, n: int) -> str:
    return "(" + ", ".join(f"{v:.6g}" for v in q[3:2 + n]) + ")"
