"""The result of a simulation: a frozen table of named columns with its metadata.

Columns (all 1-D numpy arrays of equal length, read-only):

==========  ==================================================================================
t           time
phi, dphi   hinge angle φ(t) and its rate φ'(t) (the control)
v1, v2      velocity of the hinge P in the axes of platform 1 (v2 = -c1 ω from the constraints)
omega       angular velocity ψ' of platform 1
psi         heading of platform 1 (angle from Ox to C1x1)
x, y        position of the hinge P
lambda1/2   multipliers of (2.3) for the constraints (2.4); λ1 is the lateral force on wheel
            pair 1 along n1, the force on pair 2 is -λ2 n2
phi11 ...   wheel rotation angles φ11, φ12, φ21, φ22 of (2.2), present only when the wheel radii
            are known
==========  ==================================================================================

Besides the columns a trajectory carries what happened during the run and what it cost:
:attr:`Trajectory.events` (a tuple of :class:`Event`: skidding switches, the slip onset, ...;
:data:`EVENT_KINDS`) and :attr:`Trajectory.stats` (engine, method, tolerances, steps, nfev,
the budget that applied and its estimate).  The class is a passive container: the engines
compute the columns (the physics of the kinematic columns is in
:mod:`rollerracer.engines.columns`).

Files: :meth:`Trajectory.to_csv` and :meth:`Trajectory.to_netcdf` (NetCDF 3 through xarray's
scipy engine, so no extra dependency), both written atomically, both describing themselves:

* every variable has ``units`` (from the column registry: the paper's quantities are
  dimensionless, written "1"; angles "rad"; rates per unit of the dimensionless time "rad/1")
  and a ``long_name``;
* the metadata (:meth:`Trajectory.metadata`) give the parameters with their units, the
  control, the initial state (the first row: t_0, v1_0, psi_0, x_0, y_0, phi_0, dphi_0), the
  engine and tolerances, the ``stats`` and the ``events`` (both as JSON), and a ``provenance``
  label: "preset fig3" only for an unchanged
  preset, "custom, from fig3 with alpha=0.5, k1=0.1" otherwise (see
  :func:`rollerracer.presets.provenance` and :meth:`Trajectory.with_provenance`);
* NetCDF: global attributes and per-variable attributes; CSV: the same as ``# key: value``
  lines (values in JSON) before the line of column names, so ``pandas.read_csv(path,
  comment="#")`` reads the table and :func:`load_csv` / :func:`csv_metadata` read both.
"""

from __future__ import annotations

import json
import os
import types
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ._version import __version__
from .control import Control
from .errors import ConfigError, InvalidParameterError, OutputError
from .geometry import points as racer_points
from .io import atomic_path
from .params import ReducedParams
from .presets import Preset, provenance
from .units import quantity_unit, unit

if TYPE_CHECKING:
    import xarray

    from .geometry import RacerPoints

__all__ = [
    "Trajectory",
    "Event",
    "EVENT_KINDS",
    "DeferredColumns",
    "load_csv",
    "csv_metadata",
    "UNITS_NOTE",
    "Column",
    "register_column",
    "COLUMNS",
    "REQUIRED_COLUMNS",
    "WHEEL_COLUMNS",
    "COLUMN_DESCRIPTIONS",
]


@dataclass(frozen=True)
class Column:
    """A column a trajectory may carry: its name, one-line description, dimension and group.

    Optional columns of one ``group`` (e.g. the four wheel angles) are present all or none.
    The unit follows from the dimension in the run's unit system (:mod:`rollerracer.units`):
    :meth:`Trajectory.column_units`.
    """

    name: str
    description: str
    dimension: str = "1"
    required: bool = False
    group: str | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "dimension", _LEGACY_UNITS.get(self.dimension, self.dimension))
        unit(self.dimension)  # an unknown dimension is an error

    @property
    def units(self) -> str:
        """The unit in the dimensionless system (the paper's)."""
        return unit(self.dimension)


#: unit strings of older column declarations, read as dimensions
_LEGACY_UNITS = {"rad": "angle", "rad/1": "angular_rate"}

#: Every known column by name, required ones first; engines register their own optional columns.
COLUMNS: dict[str, Column] = {}


def register_column(
    name: str, description: str, dimension: str = "1", *, group: str | None = None
) -> Column:
    """Declare an optional column of a ``dimension`` of :data:`rollerracer.units.DIMENSIONS`
    (idempotent for an identical declaration)."""
    column = Column(name, description, dimension, required=False, group=group or name)
    known = COLUMNS.get(name)
    if known is not None and known != column:
        raise ValueError(f"column {name!r} is already registered as {known!r}")
    COLUMNS[name] = column
    return column


for _column in (
    Column("t", "time", "time", True),
    Column("phi", "hinge angle phi between C1x1 and C2x2", "angle", True),
    Column("dphi", "hinge angle rate dphi/dt", "angular_rate", True),
    Column("v1", "velocity of the hinge P along C1x1", "speed", True),
    Column("v2", "velocity of the hinge P along C1y1", "speed", True),
    Column("omega", "angular velocity of platform 1, dpsi/dt", "angular_rate", True),
    Column("psi", "heading of platform 1 (angle from Ox to C1x1)", "angle", True),
    Column("x", "x coordinate of the hinge P", "length", True),
    Column("y", "y coordinate of the hinge P", "length", True),
    Column("lambda1", "multiplier of constraint f1: lateral force on wheel pair 1 along n1",
           "force", True),
    Column("lambda2", "multiplier of constraint f2: the force on wheel pair 2 is -lambda2 n2",
           "force", True),
):
    COLUMNS[_column.name] = _column
for _name, _text in (
    ("phi11", "rotation angle of wheel 1 of pair 1"),
    ("phi12", "rotation angle of wheel 2 of pair 1"),
    ("phi21", "rotation angle of wheel 1 of pair 2"),
    ("phi22", "rotation angle of wheel 2 of pair 2"),
):
    register_column(_name, _text, "angle", group="wheels")
for _name, _text, _dimension in (
    ("torque", "hinge torque tau on platform 2 about the hinge axis (-tau on platform 1)",
     "torque"),
    ("power", "power of the hinge torque, tau dphi/dt", "power"),
    ("work", "work of the hinge torque since t[0], integral of tau dphi/dt", "energy"),
    ("dissipated", "energy dissipated by viscous friction since t[0], integral of 2R", "energy"),
):
    register_column(_name, _text, _dimension, group="energy")
register_column("kinetic_energy", "kinetic energy T of the two platforms", "energy")

#: Columns every trajectory has, in order.
REQUIRED_COLUMNS: tuple[str, ...] = tuple(c.name for c in COLUMNS.values() if c.required)
#: Wheel-angle columns, present when the wheel radii are known.
WHEEL_COLUMNS: tuple[str, ...] = ("phi11", "phi12", "phi21", "phi22")


class _Descriptions(Mapping):
    """name -> description of every registered column (a live view of :data:`COLUMNS`)."""

    def __getitem__(self, name: str) -> str:
        return COLUMNS[name].description

    def __iter__(self):
        return iter(COLUMNS)

    def __len__(self) -> int:
        return len(COLUMNS)


#: One-line description of every column (also written as NetCDF ``long_name``).
COLUMN_DESCRIPTIONS: Mapping[str, str] = _Descriptions()

#: How units are written (NetCDF attribute ``units_note``, CSV line ``# units_note``), by
#: unit system.
UNITS_NOTES = {
    "dimensionless": (
        "The paper's quantities are dimensionless (its reduced units): units '1'. Angles are "
        "in 'rad'; time is dimensionless, so a rate such as omega is in 'rad/1' (per unit "
        "time). The parameters J1 J2 M c1 c2 delta eps k1 k2 b1 b2 and the initial speeds and "
        "positions are '1'; control angles (alpha, beta, a0, cos, sin) and psi_0, phi_0 are "
        "'rad'; Omega and dphi_0 are 'rad/1'."
    ),
    "SI": (
        "SI units: lengths in m, time in s, angles in rad, speeds in m/s, rates in rad/s, "
        "forces in N, torques in N m, power in W, energy in J, masses in kg, moments of "
        "inertia in kg m^2; each column's and each parameter's unit is given with it."
    ),
}
#: the note of the paper's dimensionless runs (kept for older imports)
UNITS_NOTE = UNITS_NOTES["dimensionless"]
#: Provenance of a run that was not labelled (parameters given directly).
UNLABELLED = "custom (parameters given directly, no preset recorded)"
#: First line of a CSV file written by :meth:`Trajectory.to_csv`.
CSV_SIGNATURE = "# rollerracer trajectory"

_META_FIELDS = ("params", "control", "stats", "events", "info", "sensitivities")
#: the entries of :attr:`Trajectory.stats` that are also attributes of the trajectory
_STAT_ATTRIBUTES = ("engine", "method", "rtol", "atol", "nfev")

#: The kinds of :class:`Event` a trajectory may carry, and what their ``detail`` holds.
EVENT_KINDS: Mapping[str, str] = types.MappingProxyType({
    "skid_start": "a wheel pair starts to slip sideways (detail: pair, direction, mode)",
    "skid_stop": "a slipping wheel pair sticks again (detail: pair, mode)",
    "skid_reverse": "a slipping pair comes to rest sideways and slips the other way "
                    "(detail: pair, direction, mode)",
    "slip_onset": "the first time a wheel pair slips (detail: pair)",
    "turn": "the direction of travel along the motion's axis reverses (detail: axis, the "
            "angle of that axis; period, the gait's; see rollerracer.model.turns)",
    "singular_stop": "the run ended early at a singular configuration, S1 = 0 or m(phi) = 0 "
                     "(detail: phi, why; the torque engine)",
    "decision": "a decision of a feedback control (detail: the control's)",
})


def _json_ready(value: Any) -> Any:
    """``value`` with numpy scalars and tuples made plain JSON values (for the metadata)."""
    if isinstance(value, Mapping):
        return {str(k): _json_ready(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_json_ready(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    return value


@dataclass(frozen=True)
class Event:
    """Something that happened at one instant of a run.

    Attributes:
        t: the time.
        kind: one of :data:`EVENT_KINDS` (``"skid_start"``, ``"slip_onset"``, ...).
        detail: what further describes it (read-only; JSON-ready values), e.g. the wheel pair.
    """

    t: float
    kind: str
    detail: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.kind not in EVENT_KINDS:
            raise InvalidParameterError(
                f"event kind must be one of {', '.join(EVENT_KINDS)}, got {self.kind!r}")
        object.__setattr__(self, "t", float(self.t))
        object.__setattr__(self, "detail", types.MappingProxyType(_json_ready(self.detail)))

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready ``{"t", "kind", "detail"}``."""
        return {"t": self.t, "kind": self.kind, "detail": dict(self.detail)}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Event:
        """The event of :meth:`as_dict` (e.g. read back from a file's metadata)."""
        return cls(t=data["t"], kind=data["kind"], detail=data.get("detail", {}))


def _column_array(name: str, value: Any, n: int | None) -> np.ndarray:
    arr = np.array(value, dtype=float)
    if arr.ndim != 1:
        raise InvalidParameterError(
            f"column {name} must be 1-D, got an array of shape {arr.shape}"
        )
    if n is not None and arr.shape[0] != n:
        raise InvalidParameterError(
            f"column {name} has {arr.shape[0]} values, expected {n} (the length of t)"
        )
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True)
class DeferredColumns:
    """A group of optional columns computed on first access (costly, often unused).

    ``compute()`` returns ``(columns, note)``: the arrays by name (exactly ``names``) and a
    note for :attr:`Trajectory.info` (None when there is nothing to say), e.g. why the columns
    are NaN.
    """

    names: tuple[str, ...]
    compute: Callable[[], tuple[Mapping[str, Any], tuple[str, str] | None]]


class _OptionalColumns(Mapping):
    """The optional columns of a trajectory: arrays, and deferred groups computed (once) on
    the first access of one of their names."""

    def __init__(self, ready: dict[str, np.ndarray], deferred: list[DeferredColumns],
                 n: int | None, info: dict[str, Any]) -> None:
        self._ready = ready
        self._deferred = {name: group for group in deferred for name in group.names}
        order = {**dict.fromkeys(ready), **dict.fromkeys(self._deferred)}
        self._order = [name for name in COLUMNS if name in order]
        self._n = n
        self._info = info

    def __getitem__(self, name: str) -> np.ndarray:
        if name not in self._ready and name in self._deferred:
            self._resolve(self._deferred[name])
        return self._ready[name]

    def _resolve(self, group: DeferredColumns) -> None:
        columns, note = group.compute()
        for name in group.names:
            self._ready[name] = _column_array(name, columns[name], self._n)
            del self._deferred[name]
        if note is not None:
            self._info[note[0]] = note[1]

    def resolve_all(self) -> None:
        """Compute every deferred group (before the metadata is written)."""
        for name in list(self._deferred):
            if name in self._deferred:
                self._resolve(self._deferred[name])

    def pending(self) -> list[DeferredColumns]:
        """The deferred groups not computed yet."""
        return list({id(g): g for g in self._deferred.values()}.values())

    def __iter__(self):
        return iter(self._order)

    def __len__(self) -> int:
        return len(self._order)

    def __contains__(self, name: object) -> bool:
        return name in self._ready or name in self._deferred


@dataclass(frozen=True, eq=False, init=False)
class Trajectory:
    """A simulated run: named columns (read-only arrays) and how they were computed.

    Construct with keywords only: the required columns (:data:`REQUIRED_COLUMNS`), any
    registered optional columns (``phi11=...``, ``torque=...``; see :func:`register_column`),
    and the metadata below. Arrays are copied to float arrays and made read-only; all must be
    1-D with the same length. An optional column reads as ``traj.name`` (None when absent) or
    ``traj["name"]``.

    The required columns are the attributes t, phi, dphi, v1, v2, omega, psi, x, y, lambda1,
    lambda2 (module doc).

    Attributes
    ----------
    extra
        the optional columns present, by name.
    params
        the reduced parameters of the run.
    control
        the control of the run.
    stats
        what the run cost and how it was computed (read-only): ``engine``,
        ``method``, ``rtol``, ``atol``, ``nfev`` always; the engines add ``steps``,
        ``njev`` where known, ``budget`` (the budget that applied, by option name) and
        ``estimate`` (the budget's estimate of the work, in the budget's units).
    events
        what happened, in time order (:class:`Event`).
    engine
        read from ``stats`` as the next four: the integration engine.
    method
        the method of the engine.
    rtol
        the relative tolerance asked for.
    atol
        the absolute tolerance asked for.
    nfev
        right-hand-side or integrand evaluations.
    info
        further scalar metadata of the run (str, float or int values), e.g. which
        assumed parameters a column depends on.
    sensitivities
        the derivatives of columns with respect to parameters, keyed
        ``"d(column)/d(parameter)"`` (read-only arrays of the columns' length; empty unless
        the run was asked for them: ``simulate(..., sensitivities=[...])``); read one with
        :meth:`sensitivity`.  They are not written to CSV or NetCDF files.
    """

    t: np.ndarray
    phi: np.ndarray
    dphi: np.ndarray
    v1: np.ndarray
    v2: np.ndarray
    omega: np.ndarray
    psi: np.ndarray
    x: np.ndarray
    y: np.ndarray
    lambda1: np.ndarray
    lambda2: np.ndarray
    extra: Mapping[str, np.ndarray]
    params: ReducedParams
    control: Control
    stats: Mapping[str, Any]
    events: tuple[Event, ...]
    info: Mapping[str, Any]
    sensitivities: Mapping[str, np.ndarray]

    def __init__(
        self,
        *,
        params: ReducedParams,
        control: Control,
        engine: str | None = None,
        method: str | None = None,
        rtol: float | None = None,
        atol: float | None = None,
        nfev: int | None = None,
        stats: Mapping[str, Any] | None = None,
        events: tuple[Event, ...] | list[Event] = (),
        extra: Mapping[str, Any] | None = None,
        info: Mapping[str, Any] | None = None,
        deferred: tuple[DeferredColumns, ...] | list[DeferredColumns] = (),
        sensitivities: Mapping[str, Any] | None = None,
        **columns: Any,
    ) -> None:
        optional = dict(extra or {})
        for name in list(columns):
            if name not in REQUIRED_COLUMNS:
                optional[name] = columns.pop(name)
        missing = [name for name in REQUIRED_COLUMNS if name not in columns]
        if missing:
            raise InvalidParameterError(f"missing column(s) {', '.join(missing)}")
        optional = {k: v for k, v in optional.items() if v is not None}
        deferred = list(deferred)
        later = [name for group in deferred for name in group.names]
        unknown = [name for name in [*optional, *later] if name not in COLUMNS]
        if unknown:
            raise InvalidParameterError(
                f"unknown column(s) {', '.join(map(repr, unknown))}; known: {', '.join(COLUMNS)}"
            )
        groups: dict[str, list[str]] = {}
        for name in COLUMNS:
            column = COLUMNS[name]
            if not column.required:
                groups.setdefault(column.group or name, []).append(name)
        for members in groups.values():
            present = [m for m in members if m in optional or m in later]
            if present and len(present) != len(members):
                raise InvalidParameterError(
                    f"columns {', '.join(members)} must be given all or none, "
                    f"got only {', '.join(present)}"
                )
        n = None
        for name in REQUIRED_COLUMNS:
            arr = _column_array(name, columns[name], n)
            n = arr.shape[0]
            object.__setattr__(self, name, arr)
        ordered = {name: _column_array(name, optional[name], n) for name in COLUMNS
                   if name in optional}
        info_dict = dict(info or {})
        object.__setattr__(self, "extra", _OptionalColumns(ordered, deferred, n, info_dict))
        object.__setattr__(self, "params", params)
        object.__setattr__(self, "control", control)
        object.__setattr__(self, "stats", _stats(stats, engine=engine, method=method,
                                                  rtol=rtol, atol=atol, nfev=nfev))
        object.__setattr__(self, "events", _events(events))
        # a live read-only view: a deferred group may add its note when it is computed
        object.__setattr__(self, "info", types.MappingProxyType(info_dict))
        object.__setattr__(self, "sensitivities", types.MappingProxyType(
            {key: _column_array(key, value, n) for key, value in (sensitivities or {}).items()}))

    def __getattr__(self, name: str) -> Any:
        # only called when normal lookup fails: optional columns
        if name in COLUMNS and not name.startswith("_"):
            return self.__dict__.get("extra", {}).get(name)
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")

    def __getitem__(self, name: str) -> np.ndarray:
        """The column ``name`` (KeyError listing the columns present when it is absent)."""
        if name in REQUIRED_COLUMNS:
            return getattr(self, name)
        if name in self.extra:
            return self.extra[name]
        raise KeyError(f"no column {name!r}; present: {', '.join(self.columns)}")

    def sensitivity(self, column: str, parameter: str) -> np.ndarray:
        """d(column)/d(parameter) at every sample (a run with ``sensitivities=[...]``).

        Raises
        ------
        KeyError
            the run has no such sensitivity (the message lists the parameters it has).
        """
        key = f"d({column})/d({parameter})"
        if key not in self.sensitivities:
            have = sorted({k.split("/d(", 1)[1][:-1] for k in self.sensitivities})
            columns = sorted({k[2:].split(")/d(", 1)[0] for k in self.sensitivities})
            raise KeyError(
                f"no sensitivity {key!r}; this run has the columns {', '.join(columns) or '-'}"
                f" by the parameters {', '.join(have) or '(none: simulate(..., '}"
                f"{'' if have else 'sensitivities=[...]))'}"
            )
        return self.sensitivities[key]

    @property
    def engine(self) -> str:
        """The integration engine (``stats["engine"]``)."""
        return self.stats["engine"]

    @property
    def method(self) -> str:
        """The integration method (``stats["method"]``)."""
        return self.stats["method"]

    @property
    def rtol(self) -> float:
        """The relative tolerance asked for (``stats["rtol"]``)."""
        return self.stats["rtol"]

    @property
    def atol(self) -> float:
        """The absolute tolerance asked for (``stats["atol"]``; NaN where none applies)."""
        return self.stats["atol"]

    @property
    def nfev(self) -> int:
        """Right-hand-side (or integrand) evaluations (``stats["nfev"]``)."""
        return self.stats["nfev"]

    def events_of(self, *kinds: str) -> tuple[Event, ...]:
        """The events of the given kinds, in time order."""
        return tuple(e for e in self.events if e.kind in kinds)

    def __len__(self) -> int:
        return int(self.t.shape[0])

    @property
    def columns(self) -> tuple[str, ...]:
        """Names of the columns present, in order (required first, then optional ones)."""
        return (*REQUIRED_COLUMNS, *self.extra)

    def as_array(self) -> np.ndarray:
        """The columns stacked as an ``(n, len(columns))`` array."""
        return np.column_stack([self[c] for c in self.columns])

    def metadata(self) -> dict[str, Any]:
        """Scalar metadata: provenance, parameters, control (prefixed ``control_``), initial
        state (the first row, suffixed ``_0``), engine, tolerances and a units note.

        Lists (Fourier coefficients) and tables (a servo's reference) are given as JSON
        strings so every value is a scalar (NetCDF attributes take no dicts).
        ``provenance`` comes from ``info`` (:meth:`with_provenance`), else says the run
        was not labelled.
        """
        self.extra.resolve_all()  # a deferred group may add a note to info
        meta: dict[str, Any] = {"provenance": UNLABELLED}
        meta.update(self.params.as_dict())
        for key, value in self.control.as_dict().items():
            meta[f"control_{key}"] = json.dumps(value) if isinstance(value, list | dict) else value
        if len(self):
            for name in ("t", "v1", "psi", "x", "y", "phi", "dphi"):
                meta[f"{name}_0"] = float(self[name][0])
        meta.update(self.info)
        meta.update(
            engine=self.engine,
            method=self.method,
            rtol=self.rtol,
            atol=self.atol,
            nfev=self.nfev,
            stats=json.dumps(_json_ready(dict(self.stats))),
            events=json.dumps([e.as_dict() for e in self.events]),
            rollerracer_version=__version__,
            unit_system=self.units,
            units_note=UNITS_NOTES[self.units],
            parameter_units=json.dumps(self.metadata_units()),
        )
        return meta

    def metadata_units(self) -> dict[str, str]:
        """Units of the numeric metadata entries (parameters, control, initial state)."""
        names = [*self.params.as_dict(), *(f"control_{k}" for k in self.control.as_dict()
                                           if k != "kind"),
                 "t_0", "v1_0", "psi_0", "x_0", "y_0", "phi_0", "dphi_0"]  # fmt: skip
        return {name: quantity_unit(name.removeprefix("control_"), self.units) for name in names}

    @property
    def units(self) -> str:
        """The unit system of the run: "SI" or "dimensionless" (the paper's)."""
        return str(self.info.get("unit_system", "dimensionless"))

    def column_units(self, name: str) -> str:
        """The unit of the column ``name`` in this run's unit system."""
        return unit(COLUMNS[name].dimension, self.units)

    def with_provenance(self, source: Any) -> Trajectory:
        """A copy labelled with where the run came from: a :class:`~rollerracer.presets.Preset`
        (labelled by :func:`rollerracer.presets.provenance`) or a label string."""

        label = provenance(source) if isinstance(source, Preset) else str(source)
        return self.replace(info={**self.info, "provenance": label})

    def points(self, a1: float | None = None, a2: float | None = None) -> RacerPoints:
        """Positions of the hinge, wheel-pair centres, wheel contacts (and A1, A2 if a1, a2)."""

        p = self.params
        return racer_points(self.x, self.y, self.psi, self.phi, p.c1, p.c2, p.b1, p.b2, a1, a2)

    def _variable_attrs(self, name: str) -> dict[str, str]:
        column = COLUMNS[name]
        return {"long_name": column.description, "units": self.column_units(name)}

    def to_xarray(self) -> xarray.Dataset:
        """An :class:`xarray.Dataset` on the coordinate ``t``: every column with ``long_name``
        and ``units``, :meth:`metadata` as attrs."""
        import xarray as xr

        data_vars = {
            name: ("t", np.asarray(self[name]), self._variable_attrs(name))
            for name in self.columns
            if name != "t"
        }
        coords = {"t": ("t", np.asarray(self.t), self._variable_attrs("t"))}
        return xr.Dataset(data_vars, coords=coords, attrs=self.metadata())

    def csv_header(self) -> list[str]:
        """The ``#`` lines that open :meth:`to_csv`: the metadata and the column units."""
        lines = [f"{CSV_SIGNATURE}: metadata as '# key: JSON value', then the column names"]
        lines += [f"# {key}: {json.dumps(value)}" for key, value in self.metadata().items()]
        lines.append(f"# units: {json.dumps({c: self.column_units(c) for c in self.columns})}")
        lines.append("# long_names: "
                     + json.dumps({c: COLUMNS[c].description for c in self.columns}))
        return lines

    def to_csv(self, path: str | os.PathLike[str]) -> Path:
        """Write the columns as CSV, atomically: the ``#`` lines of :meth:`csv_header`, a line
        of column names, then the rows (``%.17g``, exact round trip)."""
        with atomic_path(path) as tmp:
            np.savetxt(
                tmp, self.as_array(), fmt="%.17g", delimiter=",",
                header="\n".join([*self.csv_header(), ",".join(self.columns)]), comments="",
            )  # fmt: skip
        return Path(path)

    def to_netcdf(self, path: str | os.PathLike[str]) -> Path:
        """Write :meth:`to_xarray` as NetCDF 3 (xarray's scipy engine), atomically."""
        dataset = self.to_xarray()
        with atomic_path(path) as tmp:
            dataset.to_netcdf(tmp, engine="scipy")
        return Path(path)

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write to ``path``, choosing the format by suffix: ``.csv`` or ``.nc``.

        Raises:
            OutputError: another suffix (quoted in the message) or the path cannot be written.
        """
        suffix = Path(path).suffix.lower()
        if suffix == ".csv":
            return self.to_csv(path)
        if suffix == ".nc":
            return self.to_netcdf(path)
        raise OutputError(
            f"cannot write {str(path)!r}: unknown file type {suffix or '(none)'!r}; use .csv or .nc"
        )

    def replace(self, **changes: Any) -> Trajectory:
        """A copy with some fields or columns changed (validated again)."""
        fields = {name: getattr(self, name) for name in (*REQUIRED_COLUMNS, *_META_FIELDS)}
        pending = self.extra.pending()
        later = {name for group in pending for name in group.names}
        extra = {name: self.extra[name] for name in self.extra if name not in later}
        extra.update(changes.pop("extra", {}) or {})
        stat_changes = {name: changes.pop(name) for name in _STAT_ATTRIBUTES if name in changes}
        if stat_changes:
            fields["stats"] = {**fields["stats"], **changes.pop("stats", {}), **stat_changes}
        for name in list(changes):
            if name not in fields:
                extra[name] = changes.pop(name)
        if any(name in later for name in extra) or any(
                name in changes for name in REQUIRED_COLUMNS):
            # the deferred columns depend on the columns changed: compute them now
            extra = {**{name: self.extra[name] for name in later if name not in extra}, **extra}
            pending = []
        fields.update(changes)
        return Trajectory(**fields, extra=extra, deferred=pending)


def _stats(stats: Mapping[str, Any] | None, **given: Any) -> Mapping[str, Any]:
    """The read-only stats of a run: ``stats`` with the keywords given (not None) on top;
    engine and method are required, rtol and atol default to NaN, nfev to 0."""
    merged = dict(stats or {})
    merged.update({k: v for k, v in given.items() if v is not None})
    for name in ("engine", "method"):
        if name not in merged:
            raise InvalidParameterError(f"a trajectory needs its {name} (keyword or stats)")
        merged[name] = str(merged[name])
    for name in ("rtol", "atol"):
        merged[name] = float(merged.get(name, float("nan")))
    merged["nfev"] = int(merged.get("nfev", 0))
    return types.MappingProxyType(_json_ready(merged))


def _events(events: Any) -> tuple[Event, ...]:
    """The events as a tuple of :class:`Event` sorted by time (stable)."""
    events = tuple(events)
    bad = [e for e in events if not isinstance(e, Event)]
    if bad:
        raise InvalidParameterError(f"events must be Event objects, got {bad[0]!r}")
    return tuple(sorted(events, key=lambda e: e.t))


def _read_csv(path: Path) -> tuple[list[str], str, np.ndarray]:
    """(``#`` lines, line of column names, rows) of a trajectory CSV."""
    comments = []
    try:
        with open(path, encoding="utf-8") as fh:
            line = fh.readline()
            while line.startswith("#"):
                comments.append(line.rstrip("\n"))
                line = fh.readline()
            header = line.strip()
            data = np.loadtxt(fh, delimiter=",", ndmin=2)
    except (OSError, ValueError) as exc:
        raise ConfigError(f"cannot read trajectory CSV {str(path)!r}: {exc}") from None
    return comments, header, data


def load_csv(path: str | os.PathLike[str]) -> dict[str, np.ndarray]:
    """Read a CSV written by :meth:`Trajectory.to_csv` into ``{column: array}``.

    The ``#`` lines are skipped (:func:`csv_metadata` reads them); files without them (older
    versions) are read too.

    Raises:
        ConfigError: the file cannot be read or is not such a CSV.
    """
    path = Path(path)
    _, header, data = _read_csv(path)
    names = header.split(",")
    if not header or (data.size and data.shape[1] != len(names)):
        raise ConfigError(
            f"trajectory CSV {str(path)!r}: header has {len(names)} names but the rows have "
            f"{data.shape[1]} values"
        )
    if data.size == 0:
        return {name: np.empty(0) for name in names}
    return {name: data[:, i].copy() for i, name in enumerate(names)}


def csv_metadata(path: str | os.PathLike[str]) -> dict[str, Any]:
    """The metadata of a CSV written by :meth:`Trajectory.to_csv`: ``{key: value}`` from its
    ``# key: JSON value`` lines (with ``units`` and ``long_names`` as dicts by column).

    Raises:
        ConfigError: the file cannot be read or a ``#`` line is not ``key: JSON value``.
    """
    path = Path(path)
    comments, _, _ = _read_csv(path)
    meta: dict[str, Any] = {}
    for line in comments:
        if line.startswith(CSV_SIGNATURE):
            continue
        key, sep, value = line[1:].strip().partition(": ")
        try:
            if not sep:
                raise ValueError("no ': '")
            meta[key] = json.loads(value)
        except ValueError as exc:
            raise ConfigError(
                f"trajectory CSV {str(path)!r}: bad metadata line {line!r} ({exc})"
            ) from None
    return meta
