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

Files: :meth:`Trajectory.to_csv` and :meth:`Trajectory.to_netcdf` (NetCDF 3 through xarray's
scipy engine, so no extra dependency), both written atomically, both describing themselves:

* every variable has ``units`` (from the column registry: the paper's quantities are
  dimensionless, written "1"; angles "rad"; rates per unit of the dimensionless time "rad/1")
  and a ``long_name``;
* the metadata (:meth:`Trajectory.metadata`) give the parameters with their units, the
  control, the initial state (the first row: t_0, v1_0, psi_0, x_0, y_0, phi_0, dphi_0), the
  engine and tolerances, and a ``provenance`` label: "preset fig3" only for an unchanged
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
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ._version import __version__
from .control import Control
from .errors import ConfigError, IntegrationError, InvalidParameterError, OutputError
from .geometry import points as racer_points
from .io import atomic_path
from .model.hinge import ENERGY_COLUMNS, kinematic_energy_columns
from .params import ReducedParams
from .presets import Preset, provenance

if TYPE_CHECKING:
    import xarray

    from .geometry import RacerPoints
    from .model import Model

__all__ = [
    "Trajectory",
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
    """A column a trajectory may carry: its name, one-line description, units and group.

    Optional columns of one ``group`` (e.g. the four wheel angles) are present all or none.
    Units are those of the run's parameters: the paper's numbers are dimensionless, so "1"
    stands for "in the units of the parameters" and angles are in "rad".
    """

    name: str
    description: str
    units: str = "1"
    required: bool = False
    group: str | None = None


#: Every known column by name, required ones first; engines register their own optional columns.
COLUMNS: dict[str, Column] = {}


def register_column(
    name: str, description: str, units: str = "1", *, group: str | None = None
) -> Column:
    """Declare an optional column (idempotent for an identical declaration)."""
    column = Column(name, description, units, required=False, group=group or name)
    known = COLUMNS.get(name)
    if known is not None and known != column:
        raise ValueError(f"column {name!r} is already registered as {known!r}")
    COLUMNS[name] = column
    return column


for _column in (
    Column("t", "time", "1", True),
    Column("phi", "hinge angle phi between C1x1 and C2x2", "rad", True),
    Column("dphi", "hinge angle rate dphi/dt", "rad/1", True),
    Column("v1", "velocity of the hinge P along C1x1", "1", True),
    Column("v2", "velocity of the hinge P along C1y1", "1", True),
    Column("omega", "angular velocity of platform 1, dpsi/dt", "rad/1", True),
    Column("psi", "heading of platform 1 (angle from Ox to C1x1)", "rad", True),
    Column("x", "x coordinate of the hinge P", "1", True),
    Column("y", "y coordinate of the hinge P", "1", True),
    Column("lambda1", "multiplier of constraint f1: lateral force on wheel pair 1 along n1",
           "1", True),
    Column("lambda2", "multiplier of constraint f2: the force on wheel pair 2 is -lambda2 n2",
           "1", True),
):
    COLUMNS[_column.name] = _column
for _name, _text in (
    ("phi11", "rotation angle of wheel 1 of pair 1"),
    ("phi12", "rotation angle of wheel 2 of pair 1"),
    ("phi21", "rotation angle of wheel 1 of pair 2"),
    ("phi22", "rotation angle of wheel 2 of pair 2"),
):
    register_column(_name, _text, "rad", group="wheels")
for _name, _text in (
    ("torque", "hinge torque tau on platform 2 about the hinge axis (-tau on platform 1)"),
    ("power", "power of the hinge torque, tau dphi/dt"),
    ("work", "work of the hinge torque since t[0], integral of tau dphi/dt"),
    ("dissipated", "energy dissipated by viscous friction since t[0], integral of 2R"),
):
    register_column(_name, _text, "1", group="energy")
register_column("kinetic_energy", "kinetic energy T of the two platforms", "1")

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

#: How units are written (NetCDF attribute ``units_note``, CSV line ``# units_note``).
UNITS_NOTE = (
    "The paper's quantities are dimensionless (its reduced units): units '1'. Angles are in "
    "'rad'; time is dimensionless, so a rate such as omega is in 'rad/1' (per unit time). The "
    "parameters J1 J2 M c1 c2 delta eps k1 k2 b1 b2 and the initial speeds and positions are "
    "'1'; control angles (alpha, beta, a0, cos, sin) and psi_0, phi_0 are 'rad'; Omega and "
    "dphi_0 are 'rad/1'."
)
#: Units of the parameters, the control fields and the initial state in the metadata.
_META_UNITS = {
    "control_alpha": "rad", "control_beta": "rad", "control_a0": "rad", "control_cos": "rad",
    "control_sin": "rad", "control_Omega": "rad/1", "psi_0": "rad", "phi_0": "rad",
    "dphi_0": "rad/1",
}  # fmt: skip
#: Provenance of a run that was not labelled (parameters given directly).
UNLABELLED = "custom (parameters given directly, no preset recorded)"
#: First line of a CSV file written by :meth:`Trajectory.to_csv`.
CSV_SIGNATURE = "# rollerracer trajectory"

_META_FIELDS = ("params", "control", "engine", "method", "rtol", "atol", "nfev", "info")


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

    Attributes:
        t, phi, dphi, v1, v2, omega, psi, x, y, lambda1, lambda2: the columns (module doc).
        extra: the optional columns present, by name.
        params: the reduced parameters of the run.
        control: the control of the run.
        engine: integration engine (``"ode"``, ``"periodic"``, ...).
        method: integration method (e.g. ``"DOP853"``).
        rtol, atol: the tolerances asked for.
        nfev: number of right-hand-side (or integrand) evaluations.
        info: further scalar metadata of the run (str, float or int values), e.g. which
            assumed parameters a column depends on.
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
    engine: str
    method: str
    rtol: float
    atol: float
    nfev: int
    info: Mapping[str, Any]

    def __init__(
        self,
        *,
        params: ReducedParams,
        control: Control,
        engine: str,
        method: str,
        rtol: float,
        atol: float,
        nfev: int,
        extra: Mapping[str, Any] | None = None,
        info: Mapping[str, Any] | None = None,
        deferred: tuple[DeferredColumns, ...] | list[DeferredColumns] = (),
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
        object.__setattr__(self, "engine", str(engine))
        object.__setattr__(self, "method", str(method))
        object.__setattr__(self, "rtol", float(rtol))
        object.__setattr__(self, "atol", float(atol))
        object.__setattr__(self, "nfev", int(nfev))
        # a live read-only view: a deferred group may add its note when it is computed
        object.__setattr__(self, "info", types.MappingProxyType(info_dict))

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

    @classmethod
    def from_states(
        cls,
        model: Model,
        control: Control,
        t: np.ndarray,
        states: np.ndarray,
        *,
        engine: str,
        method: str,
        rtol: float,
        atol: float,
        nfev: int,
        extra: Mapping[str, Any] | None = None,
        info: Mapping[str, Any] | None = None,
    ) -> Trajectory:
        """Build from states (v1, psi, x, y[, four wheel angles]) of the kinematic model.

        phi, phi' come from the control; v2, omega and the multipliers from ``model``; the
        energy columns (torque, power, kinetic_energy, work, dissipated) from
        :mod:`rollerracer.model.hinge`, computed on their first access (the cumulative work
        and dissipation are a second integration that most uses of a run never read).
        ``extra`` adds further optional columns computed by the engine.
        """
        phi, dphi, ddphi = control.phi(t), control.dphi(t), control.ddphi(t)
        v1 = states[0]
        lambda1, lambda2 = model.multipliers(phi, dphi, ddphi, v1)
        columns = dict(extra or {})
        deferred = []
        if not any(name in columns for name in ENERGY_COLUMNS):
            deferred.append(_deferred_energy(model, control, t, v1, rtol))
        if states.shape[0] == 8:
            columns.update(zip(WHEEL_COLUMNS, states[4:8], strict=True))
        return cls(
            t=t,
            phi=phi,
            dphi=dphi,
            v1=v1,
            v2=model.v2(phi, dphi, v1),
            omega=model.omega(phi, dphi, v1),
            psi=states[1],
            x=states[2],
            y=states[3],
            lambda1=lambda1,
            lambda2=lambda2,
            extra=columns,
            deferred=deferred,
            params=model.params,
            control=control,
            engine=engine,
            method=method,
            rtol=rtol,
            atol=atol,
            nfev=nfev,
            info=info,
        )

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
        ``provenance`` comes from :attr:`info` (:meth:`with_provenance`), else says the run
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
            rollerracer_version=__version__,
            units_note=UNITS_NOTE,
            parameter_units=json.dumps(self.metadata_units()),
        )
        return meta

    def metadata_units(self) -> dict[str, str]:
        """Units of the numeric metadata entries (parameters, control, initial state)."""
        names = [*self.params.as_dict(), *(f"control_{k}" for k in self.control.as_dict()
                                           if k != "kind"),
                 "t_0", "v1_0", "psi_0", "x_0", "y_0", "phi_0", "dphi_0"]  # fmt: skip
        return {name: _META_UNITS.get(name, "1") for name in names}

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
        return {"long_name": column.description, "units": column.units}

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
        lines.append(f"# units: {json.dumps({c: COLUMNS[c].units for c in self.columns})}")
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


def _deferred_energy(model: Model, control: Control, t: np.ndarray, v1: np.ndarray,
                     rtol: float) -> DeferredColumns:
    """The energy columns of a kinematic run, deferred: the integrals to the run's own rtol
    (no finer than 1e-12); a run whose integrals exceed their budget keeps its motion and
    its torque, power and kinetic energy, with NaN work and dissipated and a note in
    ``info["energy_columns"]`` saying why."""

    def compute():
        try:
            return kinematic_energy_columns(model, control, t, v1,
                                            rtol=max(float(rtol), 1e-12)), None
        except IntegrationError as error:
            pointwise = kinematic_energy_columns(model, control, t, v1, integrate=False)
            return pointwise, ("energy_columns", f"work and dissipated not computed: {error}")

    return DeferredColumns(ENERGY_COLUMNS, compute)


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
