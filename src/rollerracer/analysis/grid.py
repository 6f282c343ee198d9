"""Parameter studies: the period-map quantities over a whole grid of parameter points at once.

For every parameter point the reduced equation (2.6), v1' = a v1 + b with a = A - C,
b = -B + D, is solved over one period on a common periodic time grid t_j = j T / N by FFT
(no Python loop over the points; arrays of shape (points, N) in chunks). The integrands are
smooth and T-periodic, so the trapezoidal rule and the spectral primitives are exact up to
the decay of the Fourier coefficients. Writing

    Ia(t) = a0 t + I~(t),   a0 = <a>,  I~ periodic, I~(0) = 0,   p = exp(-I~)   (periodic),

the fundamental solution is E(t) = exp(Ia) = exp(a0 t) / p, and the particular solution
Ib(t) = int_0^t b exp(-Ia) = int_0^t exp(-a0 t) q, q = b p periodic, has the spectral form

    Ib(t) = q0 (1 - exp(-a0 t)) / a0 + exp(-a0 t) r(t) - r(0),   r_k = q_k / (i k Omega - a0)
    (k != 0, r0 = 0; the first term is q0 t without friction). Over one period:

    multiplier  E(T) = exp(a0 T)              (Floquet multiplier of (2.6); 1 without friction)
    gain        E(T) Ib(T) = u_1 - u_0 from rest; without friction the gain of every period
    K1          K1(T) = int_0^T g E,          g = -sin(phi) / S1
    K2          K2(T) = int_0^T (g E Ib + h), h = -c2 phi' / S1
                (the heading turns by u_n K1(T) + K2(T) over period n, u_n = v1(nT))
    G1_mean     <G1> = gain K1(T) / T^2: without friction G1(t) = (omega(t+T) - omega(t))/T =
                g(t) E(t) gain / T, whose mean is this; NaN with friction (omega(t+T) -
                omega(t) -> 0 on the attractor)
    mean_v1     mean of v1 over a period on the periodic attractor v1*(t) = E(t)(u* + Ib(t)),
                u* = E(T) Ib(T) / (1 - E(T)) (Proposition 2); NaN without friction
    rotation    turn of the heading over one period: on the attractor with friction
                (u* K1(T) + K2(T)); without friction over the first period from rest, K2(T)

Integrals of exp(+-a0 t) times a periodic function use its Fourier coefficients exactly:
int_0^T exp((a0 + i k Omega) t) dt = expm1(a0 T) / (a0 + i k Omega), written so that a0 -> 0
is continuous (no cancellation without friction).

The control may vary from point to point too: alpha, Omega, beta (harmonic) or Omega, a0 and
the Fourier coefficients cos1, sin1, cos2, ... (coefficients of cos(n Omega t), sin(n Omega t)).
Every point is then sampled on the same grid of phases theta_j = 2 pi j / N (t_j = theta_j /
Omega), where phi, phi' = Omega dphi/dtheta and phi'' = Omega^2 d2phi/dtheta2 are finite sums.

Further quantities, all from the same spectral data:

    v1_at_phase0       u* = E(T) Ib(T) / (1 - E(T)): the attractor's speed at the period starts
    mean_acceleration  -k <1/P> = gain <E> / T without friction (E = 1/P periodic; NaN with it)
    G1_scale           the mean of |G1| over a period, |gain| <|g E|> / T^2 without friction

Points where S1 = c1 cos(phi) + c2 vanishes (or changes sign) along the control are singular:
their quantities are NaN and ``valid`` is False there. The test is exact: phi is continuous and
periodic, so it sweeps the interval [min phi, max phi] (closed form for a harmonic control,
4096 samples for a Fourier one, as in ``Model.check_control``) and S1 vanishes iff
cos(phi) = -c2/c1 somewhere on it. ``converged`` is False where 2048 nodes did not resolve the
spectra (near-singular points); their values are less accurate.
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np

from .._validate import integer_at_least
from ..control import Control, Fourier, Harmonic
from ..errors import InvalidParameterError
from ..model import PARAMETER_ORDER, Model, kinematics
from ..model.model import check_period
from ..params import ReducedParams

__all__ = [
    "GridParams",
    "GridControl",
    "GridResult",
    "grid_quantities",
    "QUANTITIES",
    "FRICTIONLESS",
    "control_keys",
    "invalid_points",
]

#: all quantities :func:`grid_quantities` can compute, in order
QUANTITIES = ("multiplier", "gain", "K1", "K2", "G1_mean", "rotation", "mean_v1",
              "v1_at_phase0", "mean_acceleration", "G1_scale")  # fmt: skip
#: the quantities that are meaningful without friction
FRICTIONLESS = ("multiplier", "gain", "K1", "K2", "G1_mean", "rotation")
#: elements (points x nodes) per chunk: keeps the work arrays in cache
_CHUNK_ELEMENTS = 1 << 14
#: the scalar keys of a harmonic control; a Fourier control has Omega, a0, cos<n>, sin<n>
_HARMONIC_KEYS = ("alpha", "Omega", "beta")
_FOURIER_KEY = re.compile(r"^(cos|sin)([1-9][0-9]*)$")
#: value rules of the parameters and the control (the same as ReducedParams and Control)
_POSITIVE = ("M", "J1", "Omega")
_NON_NEGATIVE = ("k1", "k2", "b1", "b2")


def control_keys(control: Control, harmonics: int = 0) -> tuple[str, ...]:
    """The keys of ``control`` that may vary over a grid.

    Harmonic: alpha, Omega, beta, and, with ``harmonics`` > 0, the Fourier keys too (a harmonic
    control is the Fourier series a0 = beta, sin1 = alpha). Fourier: Omega, a0, cos1, sin1, ...
    up to the larger of its length and ``harmonics``.
    """
    if isinstance(control, Harmonic):
        fourier = _fourier_keys(max(1, harmonics)) if harmonics else ()
        return (*_HARMONIC_KEYS, *fourier)
    n = max(len(control.cos), len(control.sin), harmonics)
    return _fourier_keys(n)


def _fourier_keys(n: int) -> tuple[str, ...]:
    return ("Omega", "a0", *(f"{w}{k}" for k in range(1, n + 1) for w in ("cos", "sin")))


def _is_control_key(name: str) -> bool:
    return name in _HARMONIC_KEYS or name == "a0" or bool(_FOURIER_KEY.match(name))


def invalid_points(values: Mapping[str, Any]) -> np.ndarray:
    """Where the broadcast ``values`` (parameter and control keys) break a value rule.

    Non-finite values anywhere; M, J1, Omega <= 0; k1, k2, b1, b2 < 0. Returns a boolean
    array of the broadcast shape (the rules of ReducedParams and the controls).
    """
    arrays = {k: np.asarray(v, dtype=float) for k, v in values.items()}
    shape = np.broadcast_shapes(*(a.shape for a in arrays.values())) if arrays else ()
    bad = np.zeros(shape, dtype=bool)
    for name, arr in arrays.items():
        b = ~np.isfinite(arr)
        if name in _POSITIVE:
            b |= ~(arr > 0)
        elif name in _NON_NEGATIVE:
            b |= ~(arr >= 0)
        bad = bad | b
    return bad


def _check_rules(name: str, arr: np.ndarray) -> None:
    bad = invalid_points({name: arr})
    if bad.any():
        value = arr[bad].flat[0]
        rule = "> 0" if name in _POSITIVE else (">= 0" if name in _NON_NEGATIVE else "finite")
        raise InvalidParameterError(f"{name} must be {rule}, got {value!r}")


@dataclass(frozen=True)
class GridParams:
    """Reduced parameters as broadcast, read-only numpy arrays of one common shape.

    Quacks like :class:`~rollerracer.params.ReducedParams` (same attribute names), so
    :class:`~rollerracer.model.Model` evaluates on it elementwise. Build with
    :meth:`from_mapping`.
    """

    J1: np.ndarray
    J2: np.ndarray
    M: np.ndarray
    c1: np.ndarray
    c2: np.ndarray
    delta: np.ndarray
    eps: np.ndarray
    k1: np.ndarray
    k2: np.ndarray
    b1: np.ndarray
    b2: np.ndarray

    @property
    def shape(self) -> tuple[int, ...]:
        return self.J1.shape

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any], base: ReducedParams | None = None,
                     shape: tuple[int, ...] | None = None) -> GridParams:  # fmt: skip
        """Arrays (or scalars) by parameter name; missing names are taken from ``base``.

        ``shape``, if given, is the shape every array is broadcast to.

        Raises:
            InvalidParameterError: unknown or missing names, non-finite values, M <= 0,
                J1 <= 0 or negative k1, k2, b1, b2 (the message quotes a bad value).
        """
        unknown = [k for k in values if k not in PARAMETER_ORDER]
        if unknown:
            raise InvalidParameterError(
                f"unknown parameter(s) {', '.join(map(repr, unknown))}; "
                f"known: {', '.join(PARAMETER_ORDER)}"
            )
        full: dict[str, Any] = {}
        for name in PARAMETER_ORDER:
            if name in values:
                full[name] = values[name]
            elif base is not None:
                full[name] = getattr(base, name)
            elif name in ("k1", "k2", "b1", "b2"):
                full[name] = 0.0
            else:
                raise InvalidParameterError(
                    f"parameter {name!r} is missing (give it or a base ReducedParams)"
                )
        arrays = _broadcast({n: full[n] for n in PARAMETER_ORDER}, shape)
        for name, arr in arrays.items():
            _check_rules(name, arr)
            arr.setflags(write=False)
        return cls(**arrays)

    def point(self, index) -> ReducedParams:
        """The :class:`ReducedParams` of one point (an index into the grid's shape)."""
        return ReducedParams(**{n: float(getattr(self, n)[index]) for n in PARAMETER_ORDER})

    def take(self, index: np.ndarray) -> GridParams:
        """The points ``index`` of the flattened grid as a column (shape (n, 1))."""
        return dataclasses.replace(
            self, **{n: getattr(self, n).reshape(-1)[index][:, None] for n in PARAMETER_ORDER}
        )


def _broadcast(values: Mapping[str, Any], shape: tuple[int, ...] | None) -> dict[str, np.ndarray]:
    try:
        arrays = [np.asarray(v, dtype=float) for v in values.values()]
    except (TypeError, ValueError) as error:
        raise InvalidParameterError(f"values must be numbers or arrays: {error}") from None
    try:
        if shape is None:
            shape = np.broadcast_shapes(*(a.shape for a in arrays))
        out = {k: np.array(np.broadcast_to(a, shape)) for k, a in zip(values, arrays, strict=True)}
    except ValueError as error:
        shapes = {k: np.shape(a) for k, a in zip(values, arrays, strict=True)}
        raise InvalidParameterError(f"shapes do not broadcast: {shapes}") from error
    return out


@dataclass(frozen=True, eq=False)
class GridControl:
    """A control per grid point in Fourier form, phi = a0 + sum_n (C_n cos nθ + S_n sin nθ).

    ``Omega`` and ``a0`` have the grid's shape, ``cos`` and ``sin`` the grid's shape plus one
    axis of harmonics. A harmonic control alpha sin(Omega t) + beta is a0 = beta, S_1 = alpha.
    Build with :meth:`from_mapping`.
    """

    Omega: np.ndarray
    a0: np.ndarray
    cos: np.ndarray
    sin: np.ndarray

    @property
    def shape(self) -> tuple[int, ...]:
        return self.Omega.shape

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any], base: Control,
                     shape: tuple[int, ...] | None = None) -> GridControl:  # fmt: skip
        """Control arrays by key (see :func:`control_keys`) over the scalar ``base`` control.

        Raises:
            InvalidParameterError: a key ``base`` does not have (alpha, beta with a Fourier
                base; alpha or beta together with Fourier keys), bad values (Omega <= 0,
                non-finite).
        """
        keys = list(values)
        fourier = [k for k in keys if k == "a0" or _FOURIER_KEY.match(k)]
        harmonic = [k for k in keys if k in ("alpha", "beta")]
        unknown = [k for k in keys if not _is_control_key(k)]
        if unknown:
            raise InvalidParameterError(
                f"unknown control key(s) {', '.join(map(repr, unknown))}; known: alpha, "
                "Omega, beta (harmonic) or Omega, a0, cos1, sin1, cos2, ... (Fourier)"
            )
        if harmonic and (fourier or not isinstance(base, Harmonic)):
            raise InvalidParameterError(
                f"control key(s) {', '.join(map(repr, harmonic))} belong to a harmonic control; "
                "with Fourier keys or a Fourier base use a0 and sin1 instead"
            )
        if isinstance(base, Harmonic):
            base_map = {"Omega": base.Omega, "a0": base.beta, "sin1": base.alpha}
            full = {"Omega": values.get("Omega", base.Omega),
                    "a0": values.get("beta", values.get("a0", base.beta)),
                    "sin1": values.get("alpha", values.get("sin1", base.alpha))}  # fmt: skip
        elif isinstance(base, Fourier):
            base_map = {"Omega": base.Omega, "a0": base.a0,
                        **{f"cos{i + 1}": c for i, c in enumerate(base.cos)},
                        **{f"sin{i + 1}": s for i, s in enumerate(base.sin)}}  # fmt: skip
            full = {k: values.get(k, v) for k, v in base_map.items()}
        else:
            raise InvalidParameterError(
                f"a grid of controls needs a Harmonic or Fourier base, got {type(base).__name__}"
            )
        full.update({k: v for k, v in values.items() if k not in ("alpha", "beta")})
        n = max([int(_FOURIER_KEY.match(k).group(2)) for k in full if _FOURIER_KEY.match(k)]
                + [1])  # fmt: skip
        names = ["Omega", "a0", *(f"cos{i}" for i in range(1, n + 1)),
                 *(f"sin{i}" for i in range(1, n + 1))]  # fmt: skip
        arrays = _broadcast({k: full.get(k, 0.0) for k in names}, shape)
        for name, arr in arrays.items():
            _check_rules(name, arr)
        cos = np.stack([arrays[f"cos{i}"] for i in range(1, n + 1)], axis=-1)
        sin = np.stack([arrays[f"sin{i}"] for i in range(1, n + 1)], axis=-1)
        out = cls(Omega=arrays["Omega"], a0=arrays["a0"], cos=cos, sin=sin)
        for arr in (out.Omega, out.a0, out.cos, out.sin):
            arr.setflags(write=False)
        return out

    def point(self, index) -> Fourier:
        """The :class:`~rollerracer.control.Fourier` control of one point."""
        return Fourier(Omega=float(self.Omega[index]), a0=float(self.a0[index]),
                       cos=tuple(self.cos[index]), sin=tuple(self.sin[index]))  # fmt: skip

    def take(self, index: np.ndarray) -> GridControl:
        """The points ``index`` of the flattened grid (Omega, a0 as columns (n, 1))."""
        k = self.cos.shape[-1]
        return GridControl(Omega=self.Omega.reshape(-1)[index][:, None],
                           a0=self.a0.reshape(-1)[index][:, None],
                           cos=self.cos.reshape(-1, k)[index], sin=self.sin.reshape(-1, k)[index])

    def phi_range(self) -> tuple[np.ndarray, np.ndarray]:
        """(min phi, max phi) over a period at each point (flattened rows; see the module)."""
        harmonics = self.cos.shape[-1]
        if harmonics == 1 and not np.any(self.cos):
            amp = np.abs(self.sin[..., 0])
            return self.a0 - amp, self.a0 + amp
        theta = 2.0 * np.pi * np.arange(_RANGE_SAMPLES + 1) / _RANGE_SAMPLES
        lo = np.empty(self.shape)
        hi = np.empty(self.shape)
        flat_lo, flat_hi = lo.reshape(-1), hi.reshape(-1)
        sub = self.take(np.arange(self.Omega.size))
        step = max(1, _CHUNK_ELEMENTS // theta.size)
        for start in range(0, sub.Omega.shape[0], step):
            rows = slice(start, start + step)
            phi = _fourier_values(sub.a0[rows], sub.cos[rows], sub.sin[rows], theta)[0]
            # rigorous, as Fourier.phi_bounds: between two samples phi passes the larger one by
            # at most K h^2 / 8, K = sum k^2 |c_k| bounding |d^2 phi / d theta^2|
            k = np.arange(1, sub.cos.shape[-1] + 1)
            bound = np.hypot(sub.cos[rows], sub.sin[rows]) @ (k**2)
            slack = bound * (2.0 * np.pi / _RANGE_SAMPLES) ** 2 / 8.0
            flat_lo[rows] = phi.min(axis=1) - slack
            flat_hi[rows] = phi.max(axis=1) + slack
        return lo, hi


#: samples of one period for the rigorous range of phi of a Fourier control (as
#: Fourier.phi_bounds)
_RANGE_SAMPLES = 4096


def _fourier_values(a0, cos, sin, theta):
    """phi and its first two theta-derivatives at phases ``theta`` for rows of coefficients."""
    k = np.arange(1, cos.shape[-1] + 1)
    arg = np.multiply.outer(k, theta)  # (K, N)
    ck, sk = np.cos(arg), np.sin(arg)
    phi = a0 + cos @ ck + sin @ sk
    d1 = (sin * k) @ ck - (cos * k) @ sk
    d2 = -((cos * k**2) @ ck + (sin * k**2) @ sk)
    return phi, d1, d2


def _control_phi_range(control: Control) -> tuple[float, float]:
    """(min phi, max phi) of one control: its own rigorous bounds (exact for a harmonic one),
    else the extremes of 4096 samples (a duck-typed control that gives none)."""
    bounds = getattr(control, "phi_bounds", None)
    if bounds is not None and bounds() is not None:
        return bounds()
    t = np.linspace(0.0, float(control.period), _RANGE_SAMPLES + 1)
    phi = control.phi(t)
    return float(phi.min()), float(phi.max())


def _s1_range(c1, c2, lo, hi):
    """(min S1, max S1) of S1 = c1 cos(phi) + c2 over phi in [lo, hi] (elementwise)."""
    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    ends_lo = np.minimum(np.cos(lo), np.cos(hi))
    ends_hi = np.maximum(np.cos(lo), np.cos(hi))
    # the interval holds a multiple of 2 pi (cos = 1) or an odd multiple of pi (cos = -1)
    has_max = np.floor(hi / (2 * np.pi)) >= np.ceil(lo / (2 * np.pi))
    has_min = np.floor((hi - np.pi) / (2 * np.pi)) >= np.ceil((lo - np.pi) / (2 * np.pi))
    cmax = np.where(has_max, 1.0, ends_hi)
    cmin = np.where(has_min, -1.0, ends_lo)
    a, b = c1 * cmin + c2, c1 * cmax + c2
    return np.minimum(a, b), np.maximum(a, b)


@dataclass(frozen=True, eq=False)
class GridResult:
    """The quantities over the grid (arrays of the grid's shape; None if not requested).

    See the module docstring for the definitions. ``valid`` is False at singular points
    (S1 vanishes along the control), where every quantity is NaN; ``nodes`` is the number of
    time nodes used at each point; ``converged`` is False where the largest grid (2048 nodes)
    did not resolve the spectra to ``tol``. ``control`` is the base control; with varying
    control keys ``controls`` holds the control of every point.
    """

    params: GridParams
    control: Control
    nodes: np.ndarray
    valid: np.ndarray
    converged: np.ndarray
    controls: GridControl | None = None
    multiplier: np.ndarray | None = None
    gain: np.ndarray | None = None
    K1: np.ndarray | None = None
    K2: np.ndarray | None = None
    G1_mean: np.ndarray | None = None
    rotation: np.ndarray | None = None
    mean_v1: np.ndarray | None = None
    v1_at_phase0: np.ndarray | None = None
    mean_acceleration: np.ndarray | None = None
    G1_scale: np.ndarray | None = None

    @property
    def quantities(self) -> tuple[str, ...]:
        """Names of the quantities present."""
        return tuple(q for q in QUANTITIES if getattr(self, q) is not None)

    def to_xarray(self, dims: tuple[str, ...] | None = None):
        """An :class:`xarray.Dataset` of the quantities and the parameters (dims dim_0 ...)."""
        import xarray as xr

        shape = self.valid.shape
        dims = tuple(dims) if dims is not None else tuple(f"dim_{i}" for i in range(len(shape)))
        if len(dims) != len(shape):
            raise InvalidParameterError(f"need {len(shape)} dimension names, got {dims!r}")
        data = {q: (dims, getattr(self, q)) for q in self.quantities}
        data["valid"] = (dims, self.valid)
        data["converged"] = (dims, self.converged)
        data["nodes"] = (dims, self.nodes)
        for name in PARAMETER_ORDER:
            data[name] = (dims, getattr(self.params, name))
        if self.controls is not None:
            data["Omega"] = (dims, self.controls.Omega)
            data["a0"] = (dims, self.controls.a0)
            for i in range(self.controls.cos.shape[-1]):
                data[f"cos{i + 1}"] = (dims, self.controls.cos[..., i])
                data[f"sin{i + 1}"] = (dims, self.controls.sin[..., i])
        attrs = {f"control_{k}": (str(v) if isinstance(v, list) else v)
                 for k, v in self.control.as_dict().items()}  # fmt: skip
        return xr.Dataset(data, attrs=attrs)


def grid_quantities(
    params: Mapping[str, Any] | GridParams | ReducedParams,
    control: Control,
    quantities: tuple[str, ...] | list[str] = QUANTITIES,
    *,
    nodes: int | None = None,
    base: ReducedParams | None = None,
    tol: float = 1e-13,
) -> GridResult:
    """Evaluate ``quantities`` (see :data:`QUANTITIES`) at every parameter point at once.

    Parameters
    ----------
    params
        ``{name: array}`` (broadcast together; missing names from ``base``, else k = b = 0),
        a :class:`GridParams`, or a single :class:`ReducedParams`. The names may also be
        control keys (alpha, Omega, beta of a harmonic ``control``; Omega, a0, cos1, sin1,
        ... of a Fourier one, or of a harmonic one read as a Fourier series): the control then
        varies from point to point, ``control`` giving the keys not listed.
    control
        The periodic hinge control shared by all points (the base of varying control keys).
    quantities
        Names from :data:`QUANTITIES` (default: all; :data:`FRICTIONLESS` for the
        frictionless ones).
    nodes
        Points of the periodic time grid over one period (even, >= 16), used for every point.
        By default (None) the grid is adaptive: 64 nodes, doubled (up to 2048) for the points
        whose Fourier coefficients of a, b exp(-Ia) and g exp(Ia) have not decayed below
        ``tol`` (relative) in the top quarter of the spectrum. The error of the trapezoidal
        rule is of the size of those coefficients. ``GridResult.nodes`` gives the count used
        at each point.
    """
    unknown = [q for q in quantities if q not in QUANTITIES]
    if unknown:
        raise InvalidParameterError(
            f"unknown quantity(ies) {', '.join(map(repr, unknown))}; known: {', '.join(QUANTITIES)}"
        )
    adaptive = nodes is None
    if adaptive:
        nodes = _START_NODES
    if integer_at_least("nodes", nodes, 16) % 2:
        raise InvalidParameterError(f"nodes must be an even integer >= 16, got {nodes!r}")
    controls = None
    if isinstance(params, ReducedParams):
        grid = GridParams.from_mapping(params.as_dict())
    elif isinstance(params, GridParams):
        grid = params
    else:
        values = dict(params)
        varying = {k: values.pop(k) for k in list(values)
                   if k not in PARAMETER_ORDER and _is_control_key(k)}  # fmt: skip
        if varying:
            shape = np.broadcast_shapes(*(np.shape(v) for v in (*values.values(),
                                                                *varying.values())))  # fmt: skip
            grid = GridParams.from_mapping(values, base, shape)
            controls = GridControl.from_mapping(varying, control, shape)
        else:
            grid = GridParams.from_mapping(values, base)

    size = int(np.prod(grid.shape, dtype=np.int64))
    wanted = tuple(quantities)
    out = {q: np.full(size, np.nan) for q in wanted}
    used = np.zeros(size, dtype=np.int64)
    converged = np.zeros(size, dtype=bool)
    # singular points, exactly: the range of S1 over the range of phi
    lo, hi = controls.phi_range() if controls is not None else _control_phi_range(control)
    s1_lo, s1_hi = _s1_range(grid.c1, grid.c2, lo, hi)
    scale = np.abs(grid.c1) + np.abs(grid.c2)
    valid = ((s1_lo > 0) | (s1_hi < 0)) & (np.minimum(np.abs(s1_lo), np.abs(s1_hi)) > 1e-9 * scale)
    valid = np.array(np.broadcast_to(valid, grid.shape)).reshape(-1)
    todo = np.flatnonzero(valid)
    n_nodes = int(nodes)
    while todo.size:
        fixed = _ControlOnGrid(control, n_nodes) if controls is None else None
        chunk = max(1, _CHUNK_ELEMENTS // n_nodes)
        again = []
        for start in range(0, todo.size, chunk):
            idx = todo[start:start + chunk]
            sampled = fixed.sample(idx.size) if controls is None else \
                _sample_controls(controls.take(idx), n_nodes)
            values, ok, conv = _chunk(grid.take(idx), sampled, wanted, tol)
            valid[idx] &= ok
            used[idx] = n_nodes
            converged[idx] = conv & ok
            for q in wanted:
                out[q][idx] = np.where(ok, values[q], np.nan)
            if adaptive:
                again.append(idx[ok & ~conv])
        todo = np.concatenate(again) if again else np.zeros(0, dtype=np.int64)
        n_nodes *= 2
        if n_nodes > _MAX_NODES:
            break
    if not adaptive:
        converged[:] = True
    converged &= valid
    shape = grid.shape
    arrays = {q: out[q].reshape(shape) for q in wanted}
    used = used.reshape(shape)
    valid = valid.reshape(shape)
    converged = converged.reshape(shape)
    for arr in (*arrays.values(), valid, used, converged):
        arr.setflags(write=False)
    return GridResult(params=grid, control=control, nodes=used, valid=valid,
                      converged=converged, controls=controls, **arrays)  # fmt: skip


_START_NODES = 64
_MAX_NODES = 2048


class _Sampled(NamedTuple):
    """A block of points' controls on the periodic grid (arrays broadcast against (n, N)).

    ``phi_index`` maps the nodes to ``phi_eval``, the angles where the phi-only factors are
    evaluated (the distinct values of a shared control), or is None (evaluate at ``phi``).
    """

    T: np.ndarray  # (n, 1) or ()
    t: np.ndarray  # (n, N) or (N,)
    phi: np.ndarray
    dphi: np.ndarray
    ddphi: np.ndarray
    w: np.ndarray  # k Omega, k = 1 .. N/2 - 1: (n, K) or (K,)
    nodes: int
    phi_eval: np.ndarray
    phi_index: np.ndarray | None


class _ControlOnGrid:
    """One control shared by all points, on the periodic grid, shared by all chunks.

    The phi-only factors are evaluated at the distinct values of phi on the grid (for the
    harmonic control phi(T/2 - t) = phi(t): about half of the nodes) and gathered.
    """

    def __init__(self, control: Control, nodes: int):
        T = float(control.period)
        check_period(T, control)
        self.T = T
        self.nodes = nodes
        self.t = T * np.arange(nodes) / nodes
        phi = control.phi(self.t)
        self.dphi = control.dphi(self.t)
        self.ddphi = control.ddphi(self.t)
        scale = max(1.0, float(np.max(np.abs(phi))))
        _, first, self.inverse = np.unique(np.round(phi / scale, 13), return_index=True,
                                           return_inverse=True)  # fmt: skip
        self.phi_unique = phi[first]
        self.phi = phi
        k = np.arange(nodes // 2 + 1)
        self.w = (2 * np.pi / T) * k[1:nodes // 2]  # k Omega, k = 1 .. N/2 - 1

    def sample(self, n: int) -> _Sampled:
        return _Sampled(np.asarray(self.T), self.t, self.phi, self.dphi, self.ddphi, self.w,
                        self.nodes, self.phi_unique, self.inverse)  # fmt: skip


def _sample_controls(controls: GridControl, nodes: int) -> _Sampled:
    """Per-point controls (rows of ``controls``) on the common grid of phases."""
    theta = 2.0 * np.pi * np.arange(nodes) / nodes
    omega = controls.Omega  # (n, 1)
    phi, d1, d2 = _fourier_values(controls.a0, controls.cos, controls.sin, theta)
    T = 2.0 * np.pi / omega
    k = np.arange(1, nodes // 2)
    for Omega in np.unique(omega):  # the period rule of Model.check_control, per frequency
        check_period(float(2.0 * np.pi / Omega), f"Omega = {float(Omega)!r}")
    return _Sampled(T, T * (np.arange(nodes) / nodes), phi, omega * d1, omega**2 * d2,
                    omega * k, nodes, phi, None)  # fmt: skip


def _phi1(x):
    """expm1(x) / x, continuous at 0."""
    small = np.abs(x) < 1e-8
    safe = np.where(small, 1.0, x)
    return np.where(small, 1.0 + 0.5 * x, np.expm1(safe) / safe)


def _phi2(x):
    """(expm1(x) - x) / x**2, continuous at 0."""
    small = np.abs(x) < 1e-3
    safe = np.where(small, 1.0, x)
    series = 0.5 + x / 6 + x**2 / 24 + x**3 / 120 + x**4 / 720
    return np.where(small, series, (np.expm1(safe) - safe) / safe**2)


def _chunk(params: GridParams, c: _Sampled, wanted, tol):
    """All quantities for a column of points (params of shape (n, 1)).

    Returns (values, ok, converged): ok is False at singular points, converged is False where
    the spectra have not decayed to ``tol`` in their top quarter.
    """
    N = c.nodes
    Tc = c.T  # (n, 1) or scalar
    T = np.broadcast_to(Tc, params.c1.shape)[:, 0]  # (n,)
    model = Model(params)  # type: ignore[arg-type]  # array-valued parameters broadcast
    pc = model.phi_coefficients(c.phi_eval)
    if c.phi_index is not None:
        inv = c.phi_index
        pc = type(pc)(*(f[:, inv] for f in pc))
    s1 = kinematics.S1(c.phi, params.c1, params.c2)  # (n, N)
    scale = np.abs(params.c1[:, 0]) + np.abs(params.c2[:, 0])
    ok = ((np.min(s1, axis=1) > 0) | (np.max(s1, axis=1) < 0)) & (
        np.min(np.abs(s1), axis=1) > 1e-9 * scale)
    # a = A - C = phi' Abar - C,  b = -B + D = -(phi'' Bdd + phi'^2 Bd2) + phi' Dbar
    dphi, ddphi = c.dphi, c.ddphi
    a = dphi * pc.Abar - pc.C
    b = pc.Dbar * dphi - pc.Bdd * ddphi - pc.Bd2 * dphi**2
    g, h = kinematics.omega_rates(c.phi, dphi, params.c1, params.c2)  # omega = g v1 + h
    hmean = np.mean(np.broadcast_to(h, g.shape), axis=1)  # <h>

    def rfft(f):
        return np.fft.rfft(f, axis=1) * (1.0 / N)

    ahat = rfft(a)
    a0 = ahat[:, :1].real  # (n, 1)
    x = a0 * Tc
    w = c.w  # k Omega, k = 1 .. N/2 - 1 (the Nyquist term is dropped)
    itil_hat = np.zeros_like(ahat)
    itil_hat[:, 1:N // 2] = ahat[:, 1:N // 2] / (1j * w)
    Itil = np.fft.irfft(itil_hat, n=N, axis=1) * N
    p = np.exp(Itil[:, :1] - Itil)  # exp(-Ia) = exp(-a0 t) p, p periodic
    qhat = rfft(b * p)
    q0 = qhat[:, :1].real
    # r' - a0 r = q - q0, r periodic: r_k = q_k / (i w - a0) = -q_k (a0 + i w) / (a0^2 + w^2)
    inv_mod = 1.0 / (a0 * a0 + w * w)  # (n, K)
    qk = qhat[:, 1:N // 2]
    r_re = -(qk.real * a0 - qk.imag * w) * inv_mod
    r_im = -(qk.real * w + qk.imag * a0) * inv_mod
    r0 = 2.0 * r_re.sum(axis=1, keepdims=True)  # r(0)
    gp = g / p  # g E = exp(a0 t) g / p
    gphat = rfft(gp)
    gk = gphat[:, 1:N // 2]
    # sum_k Re(g_k / (a0 + i w)) = sum_k (g_re a0 + g_im w) / (a0^2 + w^2)
    tails = np.einsum("ij,ij->i", gk.real * a0 + gk.imag * w, inv_mod)[:, None]
    phi1 = _phi1(x)
    # K1 = int exp(a0 t) g/p;  int exp(a0 t) e^{ik Omega t} = expm1(a0 T) / (a0 + ik Omega)
    K1 = (gphat[:, :1].real * Tc * phi1 + np.expm1(x) * 2.0 * tails)[:, 0]
    # int (g/p) expm1(a0 t)/a0 (int t g/p without friction)
    m1 = gphat[:, :1].real * Tc**2 * _phi2(x) + Tc * phi1 * 2.0 * tails
    # int (g/p) r by Parseval (both real, r has no k = 0 term)
    gp_r = 2.0 * T * (np.einsum("ij,ij->i", gk.real, r_re) + np.einsum("ij,ij->i", gk.imag, r_im))
    # g E Ib = q0 (g/p) expm1(a0 t)/a0 + (g/p) r - r(0) exp(a0 t) g/p
    K2 = (q0 * m1)[:, 0] + gp_r - r0[:, 0] * K1 + T * hmean
    multiplier = np.exp(x[:, 0])
    IbT = (q0 * Tc * _phi1(-x) + np.expm1(-x) * r0)[:, 0]
    gain = multiplier * IbT
    frictionless = np.abs(x[:, 0]) < 1e-12
    result = {"multiplier": multiplier, "gain": gain, "K1": K1, "K2": K2}
    result["G1_mean"] = np.where(frictionless, gain * K1 / T**2, np.nan)
    result["mean_acceleration"] = np.where(frictionless, gain * np.mean(1.0 / p, axis=1) / T,
                                           np.nan)  # fmt: skip
    result["G1_scale"] = np.where(frictionless,
                                  np.abs(gain) * np.mean(np.abs(gp), axis=1) / T, np.nan)
    with np.errstate(divide="ignore", invalid="ignore"):
        ustar = np.where(frictionless, np.nan, gain / -np.expm1(x[:, 0]))
    result["v1_at_phase0"] = ustar
    result["mean_v1"] = np.full(a.shape[0], np.nan)
    result["rotation"] = K2
    if ("mean_v1" in wanted or "rotation" in wanted) and not frictionless.all():
        rhat = np.zeros_like(qhat)
        rhat[:, 1:N // 2] = r_re + 1j * r_im
        r = np.fft.irfft(rhat, n=N, axis=1) * N
        # attractor v1*(t) = E (u* + Ib),  E Ib = (q0 expm1(a0 t)/a0 + r - r(0) exp(a0 t)) / p
        et = np.exp(a0 * c.t)
        e_ib = (q0 * c.t * _phi1(a0 * c.t) + r - r0 * et) / p
        v1 = (et / p) * ustar[:, None] + e_ib
        result["mean_v1"] = np.mean(v1, axis=1)
        rotation = T * np.mean(g * v1, axis=1) + T * hmean
        result["rotation"] = np.where(frictionless, K2, rotation)
    converged = np.ones(a.shape[0], dtype=bool)
    tail = slice(max(1, (3 * N) // 8), N // 2)
    for spectrum in (ahat, qhat, gphat):
        mag = np.abs(spectrum)  # the modulus without squaring: no overflow at large Omega
        top = np.maximum(mag.max(axis=1), 1e-150)
        converged &= mag[:, tail].max(axis=1) <= tol * top
    return {q: result[q] for q in wanted}, ok, converged
