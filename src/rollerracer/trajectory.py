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

Files: :meth:`Trajectory.to_csv` (header line of column names, ``%.17g``) and
:meth:`Trajectory.to_netcdf` (NetCDF 3 through xarray's scipy engine, so no extra dependency),
both written atomically; :func:`load_csv` reads a CSV back.
"""

from __future__ import annotations

import dataclasses
import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .control import Control
from .errors import ConfigError, InvalidParameterError, OutputError
from .io import atomic_path
from .params import ReducedParams

if TYPE_CHECKING:
    import xarray

    from .geometry import RacerPoints

__all__ = ["Trajectory", "load_csv", "REQUIRED_COLUMNS", "WHEEL_COLUMNS", "COLUMN_DESCRIPTIONS"]

#: Columns every trajectory has, in order.
REQUIRED_COLUMNS: tuple[str, ...] = (
    "t", "phi", "dphi", "v1", "v2", "omega", "psi", "x", "y", "lambda1", "lambda2",
)  # fmt: skip
#: Wheel-angle columns, present when the wheel radii are known.
WHEEL_COLUMNS: tuple[str, ...] = ("phi11", "phi12", "phi21", "phi22")

#: One-line description of every column (also written as NetCDF ``long_name``).
COLUMN_DESCRIPTIONS: dict[str, str] = {
    "t": "time",
    "phi": "hinge angle phi between C1x1 and C2x2",
    "dphi": "hinge angle rate dphi/dt",
    "v1": "velocity of the hinge P along C1x1",
    "v2": "velocity of the hinge P along C1y1",
    "omega": "angular velocity of platform 1, dpsi/dt",
    "psi": "heading of platform 1 (angle from Ox to C1x1)",
    "x": "x coordinate of the hinge P",
    "y": "y coordinate of the hinge P",
    "lambda1": "multiplier of constraint f1: lateral force on wheel pair 1 along n1",
    "lambda2": "multiplier of constraint f2: the force on wheel pair 2 is -lambda2 n2",
    "phi11": "rotation angle of wheel 1 of pair 1",
    "phi12": "rotation angle of wheel 2 of pair 1",
    "phi21": "rotation angle of wheel 1 of pair 2",
    "phi22": "rotation angle of wheel 2 of pair 2",
}


@dataclass(frozen=True, eq=False, kw_only=True)
class Trajectory:
    """A simulated run: named columns (read-only arrays) and how they were computed.

    Construct with keywords only. Arrays are copied to float arrays and made read-only; all
    must be 1-D with the same length.

    Attributes:
        t, phi, dphi, v1, v2, omega, psi, x, y, lambda1, lambda2: the columns (module doc).
        phi11, phi12, phi21, phi22: wheel angles, or None when the wheel radii are unknown.
        params: the reduced parameters of the run.
        control: the control φ(t) of the run.
        engine: integration engine (``"ode"``, ``"periodic"``, ...).
        method: integration method (e.g. ``"DOP853"``).
        rtol, atol: the tolerances asked for.
        nfev: number of right-hand-side evaluations.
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
    phi11: np.ndarray | None = None
    phi12: np.ndarray | None = None
    phi21: np.ndarray | None = None
    phi22: np.ndarray | None = None
    params: ReducedParams
    control: Control
    engine: str
    method: str
    rtol: float
    atol: float
    nfev: int

    def __post_init__(self) -> None:
        present = [name for name in WHEEL_COLUMNS if getattr(self, name) is not None]
        if present and len(present) != len(WHEEL_COLUMNS):
            raise InvalidParameterError(
                f"wheel angles must be given all or none, got only {', '.join(present)}"
            )
        n = None
        for name in (*REQUIRED_COLUMNS, *present):
            arr = np.array(getattr(self, name), dtype=float)
            if arr.ndim != 1:
                raise InvalidParameterError(
                    f"column {name} must be 1-D, got an array of shape {arr.shape}"
                )
            if n is None:
                n = arr.shape[0]
            elif arr.shape[0] != n:
                raise InvalidParameterError(
                    f"column {name} has {arr.shape[0]} values, expected {n} (the length of t)"
                )
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        object.__setattr__(self, "rtol", float(self.rtol))
        object.__setattr__(self, "atol", float(self.atol))
        object.__setattr__(self, "nfev", int(self.nfev))

    def __len__(self) -> int:
        return int(self.t.shape[0])

    @property
    def columns(self) -> tuple[str, ...]:
        """Names of the columns present, in order (t first; wheel angles last, if any)."""
        wheels = WHEEL_COLUMNS if self.phi11 is not None else ()
        return (*REQUIRED_COLUMNS, *wheels)

    def as_array(self) -> np.ndarray:
        """The columns stacked as an ``(n, len(columns))`` array."""
        return np.column_stack([getattr(self, c) for c in self.columns])

    def metadata(self) -> dict[str, Any]:
        """Scalar metadata: parameters, control (prefixed ``control_``), engine and tolerances.

        Lists (Fourier coefficients) are given as JSON strings so every value is a scalar.
        """
        from . import __version__

        meta: dict[str, Any] = dict(self.params.as_dict())
        for key, value in self.control.as_dict().items():
            meta[f"control_{key}"] = json.dumps(value) if isinstance(value, list) else value
        meta.update(
            engine=self.engine,
            method=self.method,
            rtol=self.rtol,
            atol=self.atol,
            nfev=self.nfev,
            rollerracer_version=__version__,
        )
        return meta

    def points(self, a1: float | None = None, a2: float | None = None) -> RacerPoints:
        """Positions of the hinge, wheel-pair centres, wheel contacts (and A1, A2 if a1, a2)."""
        from .geometry import points

        p = self.params
        return points(self.x, self.y, self.psi, self.phi, p.c1, p.c2, p.b1, p.b2, a1, a2)

    def to_xarray(self) -> xarray.Dataset:
        """An :class:`xarray.Dataset` on the coordinate ``t`` with :meth:`metadata` as attrs."""
        import xarray as xr

        data_vars = {
            name: ("t", np.asarray(getattr(self, name)), {"long_name": COLUMN_DESCRIPTIONS[name]})
            for name in self.columns
            if name != "t"
        }
        coords = {"t": ("t", np.asarray(self.t), {"long_name": COLUMN_DESCRIPTIONS["t"]})}
        return xr.Dataset(data_vars, coords=coords, attrs=self.metadata())

    def to_csv(self, path: str | os.PathLike[str]) -> Path:
        """Write the columns as CSV (header = column names, ``%.17g``), atomically."""
        with atomic_path(path) as tmp:
            np.savetxt(
                tmp, self.as_array(), fmt="%.17g", delimiter=",",
                header=",".join(self.columns), comments="",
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
        """A copy with some fields changed (validated again)."""
        return dataclasses.replace(self, **changes)


def load_csv(path: str | os.PathLike[str]) -> dict[str, np.ndarray]:
    """Read a CSV written by :meth:`Trajectory.to_csv` into ``{column: array}``.

    Raises:
        ConfigError: the file cannot be read or is not such a CSV.
    """
    path = Path(path)
    try:
        with open(path, encoding="utf-8") as fh:
            header = fh.readline().strip()
            data = np.loadtxt(fh, delimiter=",", ndmin=2)
    except (OSError, ValueError) as exc:
        raise ConfigError(f"cannot read trajectory CSV {str(path)!r}: {exc}") from None
    names = header.split(",")
    if not header or (data.size and data.shape[1] != len(names)):
        raise ConfigError(
            f"trajectory CSV {str(path)!r}: header has {len(names)} names but the rows have "
            f"{data.shape[1]} values"
        )
    if data.size == 0:
        return {name: np.empty(0) for name in names}
    return {name: data[:, i].copy() for i, name in enumerate(names)}
