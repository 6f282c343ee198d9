"""Runs of a wheeled chain (issue 19): :func:`simulate_chain`, scipy's solver on the chain's state.

State.  The non-prescribed coordinates (x, y, theta_1, the angles of the passive, torque and
servo joints, the angles of the torque-driven rotors), the free velocities u of
:mod:`rollerracer.model.chain` ((v1, omega)[:2 - p] and the rotors' rates), and two
quadratures: the work of the motors and the energy dissipated.  The prescribed angles are taken
from their controls, never integrated; every other rate follows from the wheel constraints at
each evaluation (:meth:`~rollerracer.model.chain.ChainModel.velocity`), so the constraints hold
to rounding along the whole run; u' comes from the KKT solve of the accelerations.  A chain
with two prescribed joints is kinematic: u is empty, the state moves with the shape change
alone (q' = -A(phi) phi', the local connection, solved from the constraints).

Columns of :class:`ChainRun`: ``t, x, y, psi, phi1 .. phi(N-1), dphi1 .., chi1 .., dchi1 ..,
v1, v2, omega, lambda1 .. lambdaN`` (v1, v2: the velocity of the point s = 0 of platform 1 in
the axes of platform 1; lambda_i: the lateral force on wheel pair i along n_i), ``torque1 ..``
(the torque in each joint: the prescribed joint's motor, or motor + spring + damper),
``rotor_torque1 ..``, ``kinetic_energy, potential_energy`` (the springs), ``work`` (of every
motor: prescribed and driven joints and rotors) and ``dissipated`` (wheels and dampers), both
from 0; along the exact motion kinetic + potential energy - its start = work - dissipated.
SI units, as every chain is physical.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np
from scipy.integrate import BDF, DOP853, LSODA, RK23, RK45, Radau

from .._validate import finite_float, integer_at_least
from .._version import __version__
from ..chain import Chain
from ..errors import IntegrationError, InvalidParameterError, OutputError, SingularControlError
from ..io import atomic_path, dumps_config
from ..model.chain import ChainModel
from ..trajectory import CSV_SIGNATURE
from ..units import chain_column_unit
from .driver import DEFAULT_MAX_STEPS, StepBudget, sample_dense
from .ode import check_tolerances

__all__ = ["ChainRun", "simulate_chain", "DEFAULT_CHAIN_SAMPLES"]

_SOLVERS = {"DOP853": DOP853, "RK45": RK45, "RK23": RK23, "Radau": Radau, "BDF": BDF,
            "LSODA": LSODA}
#: output samples when neither ``samples`` nor ``t_eval`` is given
DEFAULT_CHAIN_SAMPLES = 1001
#: the most output samples a run evaluates
MAX_CHAIN_SAMPLES = 2_000_000


@dataclass(frozen=True, eq=False)
class ChainRun:
    """The result of :func:`simulate_chain`: read-only columns (see the module), the chain
    and the solver's statistics.  ``run["x"]`` is a column; :attr:`names` lists them.

    ``info`` holds what :func:`rollerracer.simulate` records of a scenario's run
    (``provenance``, ``unit_system``, ``scenario``: its TOML); :meth:`save` writes the columns
    and ``energy_residual`` with their units and that metadata, the vehicle file whole
    included, as a :class:`~rollerracer.trajectory.Trajectory` writes its own (the same
    ``#`` header, so :func:`rollerracer.trajectory.csv_metadata` reads it).
    """

    chain: Chain
    columns: Mapping[str, np.ndarray]
    stats: Mapping[str, Any] = field(default_factory=dict)
    info: Mapping[str, Any] = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.columns[name]
        except KeyError:
            raise KeyError(f"no column {name!r}; columns: {', '.join(self.columns)}") from None

    @property
    def names(self) -> tuple[str, ...]:
        """The column names, in order."""
        return tuple(self.columns)

    @property
    def energy_residual(self) -> np.ndarray:
        """(T + V) - (T + V)(0) - (work - dissipated): zero along the exact motion."""
        energy = self["kinetic_energy"] + self["potential_energy"]
        return energy - energy[0] - (self["work"] - self["dissipated"])

    @property
    def t(self) -> np.ndarray:
        """The output times."""
        return self["t"]

    def __len__(self) -> int:
        return int(self["t"].size)

    @property
    def units(self) -> str:
        """The unit system of the run ("SI" unless ``info`` says otherwise)."""
        return str(self.info.get("unit_system", "SI"))

    def column_units(self, name: str) -> str:
        """The unit of the column ``name`` (``energy_residual`` included) in :attr:`units`."""
        return chain_column_unit(name, self.units)

    def with_info(self, info: Mapping[str, Any]) -> ChainRun:
        """A copy with ``info`` added to its metadata (provenance, unit system, scenario)."""
        return replace(self, info=MappingProxyType({**self.info, **info}))

    def output_columns(self) -> dict[str, np.ndarray]:
        """The columns a file holds: every column, then ``energy_residual``."""
        return {**self.columns, "energy_residual": self.energy_residual}

    def metadata(self) -> dict[str, Any]:
        """Scalar metadata of a file: ``info``, the vehicle file (TOML text), the engine's
        statistics (JSON), the version and the unit system."""
        meta: dict[str, Any] = {"provenance": self.info.get("provenance", "custom")}
        meta.update({k: v for k, v in self.info.items() if k != "provenance"})
        meta.update(vehicle=dumps_config(self.chain.as_dict()),
                    n_platforms=self.chain.n_platforms, engine="chain",
                    stats=json.dumps({k: v if isinstance(v, str | int | float) else str(v)
                                      for k, v in self.stats.items()}),
                    rollerracer_version=__version__, unit_system=self.units)
        return meta

    def to_csv(self, path: str | os.PathLike[str]) -> Path:
        """Write the columns as CSV, atomically: ``#`` metadata lines (as a trajectory's,
        with ``units`` by column), a line of column names, the rows (``%.17g``)."""
        cols = self.output_columns()
        lines = [f"{CSV_SIGNATURE}: metadata as '# key: JSON value', then the column names"]
        lines += [f"# {k}: {json.dumps(v)}" for k, v in self.metadata().items()]
        lines.append(f"# units: {json.dumps({c: self.column_units(c) for c in cols})}")
        with atomic_path(path) as tmp:
            np.savetxt(tmp, np.column_stack(list(cols.values())), fmt="%.17g", delimiter=",",
                       header="\n".join([*lines, ",".join(cols)]), comments="")
        return Path(path)

    def to_netcdf(self, path: str | os.PathLike[str]) -> Path:
        """Write the columns (with ``units``) and :meth:`metadata` as NetCDF 3, atomically."""
        import xarray as xr

        cols = self.output_columns()
        data = {name: ("t", np.asarray(v), {"units": self.column_units(name)})
                for name, v in cols.items() if name != "t"}
        coords = {"t": ("t", np.asarray(self.t), {"units": self.column_units("t")})}
        dataset = xr.Dataset(data, coords=coords, attrs=self.metadata())
        with atomic_path(path) as tmp:
            dataset.to_netcdf(tmp, engine="scipy")
        return Path(path)

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write to ``path`` by its suffix, ``.csv`` or ``.nc``.

        Raises
        ------
        OutputError
            Another suffix (quoted), or the path cannot be written.
        """
        suffix = Path(path).suffix.lower()
        if suffix == ".csv":
            return self.to_csv(path)
        if suffix == ".nc":
            return self.to_netcdf(path)
        raise OutputError(f"cannot write {str(path)!r}: unknown file type "
                          f"{suffix or '(none)'!r}; use .csv or .nc")


def _times(t_end: float, samples: int | None, t_eval) -> np.ndarray:
    if t_eval is not None:
        times = np.asarray(t_eval, dtype=float).ravel()
        if times.size == 0 or not np.all(np.isfinite(times)) or np.any(np.diff(times) < 0) \
                or times[0] < 0 or times[-1] > t_end:
            raise InvalidParameterError(
                f"t_eval must be finite, increasing and within [0, {t_end!r}], got "
                f"{np.array2string(times, threshold=6)}")
        if times.size > MAX_CHAIN_SAMPLES:
            raise InvalidParameterError(
                f"t_eval may have at most {MAX_CHAIN_SAMPLES} times, got {times.size}")
        return times
    samples = integer_at_least("samples", DEFAULT_CHAIN_SAMPLES if samples is None
                               else samples, 2)
    if samples > MAX_CHAIN_SAMPLES:
        raise InvalidParameterError(
            f"samples must be at most {MAX_CHAIN_SAMPLES}, got {samples!r}")
    return np.linspace(0.0, t_end, samples)


def _initial(model: ChainModel, v1, omega, psi, x, y, phi, chi, dchi):
    """(q_free, u) at t = 0 from the initial values (validated)."""
    chain = model.chain
    n = chain.n_platforms
    q = np.zeros(model.size)
    q[0], q[1], q[2] = finite_float("x_0", x), finite_float("y_0", y), \
        finite_float("psi_0", psi)
    phi = dict(phi or {})
    for j, joint in enumerate(chain.joints, start=1):  # a servo starts on its reference
        if joint.kind == "servo" and j not in phi:
            phi[j] = joint.control.initial()[0]
    for j, value in phi.items():
        if not (isinstance(j, int) and 1 <= j <= n - 1):
            raise InvalidParameterError(f"phi_0 is given for joint {j!r}; the joints are 1 to "
                                        f"{n - 1}")
        if chain.joints[j - 1].prescribed:
            raise InvalidParameterError(
                f"phi_0 of joint {j} = {value!r}: a prescribed joint starts where its control "
                "is at t = 0")
        q[2 + j] = finite_float(f"phi{j}_0", value)
    chi, dchi = dict(chi or {}), dict(dchi or {})
    free_rotors = [r for r, rot in enumerate(chain.rotors, start=1) if not rot.prescribed]
    for name, values in (("chi_0", chi), ("dchi_0", dchi)):
        for r in values:
            if r not in free_rotors:
                raise InvalidParameterError(
                    f"{name} is given for rotor {r!r}; torque-driven rotors: {free_rotors}")
    for r in free_rotors:
        q[2 + n + r - 1] = finite_float(f"chi{r}_0", chi.get(r, 0.0))
    v1 = finite_float("v1_0", v1)
    omega = finite_float("omega_0", omega)
    if model.vehicle_free < 2 and omega != 0.0:
        raise InvalidParameterError(
            f"omega_0 = {omega!r} is not free: with {len(chain.prescribed_joints)} prescribed "
            "joint(s) the constraints give it")
    if model.vehicle_free < 1 and v1 != 0.0:
        raise InvalidParameterError(
            f"v1_0 = {v1!r} is not free: a chain with two prescribed joints is kinematic")
    u = [v1, omega][:model.vehicle_free] + [finite_float(f"dchi{r}_0", dchi.get(r, 0.0))
                                            for r in free_rotors]
    q_full = model.full_coordinates(0.0, q[model.free_index])
    return q_full[model.free_index], np.array(u, dtype=float)


def simulate_chain(
    chain: Chain,
    t_end: float,
    *,
    v1: float = 0.0,
    omega: float = 0.0,
    psi: float = 0.0,
    x: float = 0.0,
    y: float = 0.0,
    phi: Mapping[int, float] | None = None,
    chi: Mapping[int, float] | None = None,
    dchi: Mapping[int, float] | None = None,
    samples: int | None = None,
    t_eval=None,
    method: str = "DOP853",
    rtol: float = 1e-10,
    atol: float = 1e-12,
    max_steps: int = DEFAULT_MAX_STEPS,
    model: ChainModel | None = None,
) -> ChainRun:
    """Integrate ``chain`` over [0, t_end] (see the module for the state and the columns).

    The initial state: ``v1`` (speed of the point s = 0 of platform 1 along platform 1),
    ``omega`` (theta_1', only when no joint is prescribed), the heading ``psi`` and position
    ``x, y``, the angles ``phi = {joint: angle}`` of non-prescribed joints (default 0; a
    servo's: its reference at t = 0), the angles and rates ``chi``, ``dchi = {rotor: value}``
    of torque-driven rotors.  ``model``: a :class:`ChainModel` of ``chain`` to reuse.

    Raises
    ------
    SingularControlError
        The constraints degenerate (before the run, for a chain whose joints are all
        prescribed, or at the step where it happens).
    InvalidParameterError
        A bad option or initial value (quoted).
    BudgetError
        More than ``max_steps`` solver steps.
    """
    t_end = finite_float("t_end", t_end)
    if not t_end > 0:
        raise InvalidParameterError(f"t_end must be > 0, got {t_end!r}")
    if method not in _SOLVERS:
        raise InvalidParameterError(
            f"method must be one of {', '.join(_SOLVERS)}, got {method!r}")
    rtol, atol = check_tolerances(rtol, atol)
    max_steps = integer_at_least("max_steps", max_steps, 1)
    times = _times(t_end, samples, t_eval)
    model = model or ChainModel(chain)
    if model.chain != chain:
        raise InvalidParameterError("the model given is that of another chain")
    model.check_shape_path(t_end)
    q0, u0 = _initial(model, v1, omega, psi, x, y, phi, chi, dchi)
    nq, nu = q0.size, u0.size
    free = model.free_index

    def rhs(t, state):
        e = model.state(t, state[:nq], state[nq:nq + nu])
        du = model.free_accelerations(e.q, e.dq, e.ddq)
        return np.concatenate([e.dq[free], du, [e.motor_power, e.dissipation]])

    y0 = np.concatenate([q0, u0, [0.0, 0.0]])
    budget = StepBudget(max_steps, t_end, 0.0, samples=times.size,
                        what=f"steps of {method} (chain)")
    with np.errstate(all="ignore"):
        solver = _SOLVERS[method](rhs, 0.0, y0, t_end, rtol=rtol, atol=atol)
        out = np.empty((y0.size, times.size))
        k = int(np.searchsorted(times, 0.0, side="right"))
        out[:, :k] = y0[:, None]
        sign = model.orientation(0.0, q0)
        for t_old, t, dense in budget.steps_of(solver):
            now = model.orientation(t, solver.y[:nq])
            if now != sign:
                raise SingularControlError(
                    f"the chain passes through a singular configuration between t = "
                    f"{t_old:.6g} and t = {t:.6g} (the wheel constraints degenerate there: "
                    f"{_where(model, t, solver.y[:nq])})")
            k = sample_dense(out, times, k, t, dense)
        out[:, k:] = solver.y[:, None]
        budget.absorb(solver)
    columns = _columns(model, times, out, nq, nu)
    stats = {"engine": "chain", "method": method, "rtol": rtol, "atol": atol,
             "nfev": budget.nfev, **budget.stats()}
    return ChainRun(chain, MappingProxyType(columns), MappingProxyType(stats))


def _where(model: ChainModel, t: float, q_free: np.ndarray) -> str:
    q = model.full_coordinates(t, q_free)
    n = model.chain.n_platforms
    return "joint angles (" + ", ".join(f"{v:.6g}" for v in q[3:2 + n]) + ")"


def _columns(model: ChainModel, times: np.ndarray, out: np.ndarray, nq: int, nu: int):
    chain = model.chain
    n, r = chain.n_platforms, len(chain.rotors)
    ev = [model.state(float(t), out[:nq, i], out[nq:nq + nu, i]) for i, t in enumerate(times)]
    Q = np.array([e.q for e in ev])
    dQ = np.array([e.dq for e in ev])
    cols: dict[str, np.ndarray] = {"t": times.copy(), "x": Q[:, 0], "y": Q[:, 1],
                                   "psi": Q[:, 2]}
    for j in range(1, n):
        cols[f"phi{j}"] = Q[:, 2 + j]
    for j in range(1, n):
        cols[f"dphi{j}"] = dQ[:, 2 + j]
    for j in range(1, r + 1):
        cols[f"chi{j}"] = Q[:, 2 + n + j - 1]
        cols[f"dchi{j}"] = dQ[:, 2 + n + j - 1]
    c, s = np.cos(Q[:, 2]), np.sin(Q[:, 2])
    cols["v1"] = c * dQ[:, 0] + s * dQ[:, 1]
    cols["v2"] = -s * dQ[:, 0] + c * dQ[:, 1]
    cols["omega"] = dQ[:, 2]
    lambdas = np.array([e.lambdas for e in ev])
    for i in range(n):
        cols[f"lambda{i + 1}"] = lambdas[:, i]
    position = {index: k for k, index in enumerate(model.prescribed_index)}
    for j in range(1, n):
        index = 2 + j
        cols[f"torque{j}"] = np.array([e.mu[position[index]] if index in position
                                       else e.applied[index] for e in ev])
    for j in range(1, r + 1):
        index = 2 + n + j - 1
        cols[f"rotor_torque{j}"] = np.array([e.mu[position[index]] if index in position
                                             else e.applied[index] for e in ev])
    cols["kinetic_energy"] = np.array([e.kinetic_energy for e in ev])
    cols["potential_energy"] = np.array([e.potential_energy for e in ev])
    cols["work"] = out[nq + nu].copy()
    cols["dissipated"] = out[nq + nu + 1].copy()
    for values in cols.values():
        values.setflags(write=False)
    if not all(np.all(np.isfinite(v)) for v in cols.values()):
        bad = [k for k, v in cols.items() if not np.all(np.isfinite(v))]
        raise IntegrationError(f"the run produced non-finite values in {bad}")
    return cols

