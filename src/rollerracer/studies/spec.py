"""Study files: what to vary, what to compute, and how the grid is cut into chunks.

A study is a TOML file::

    base = "fig9"                      # a preset name, or the path of a config file
    quantities = ["floquet_multiplier", "v1_mean", "mean_speed"]
    t_end = 100.0                      # default horizon of the trajectory-level quantities
    chunk_size = 64                    # points per task (optional)
    [set]                              # fixed changes to the base (any axis key)
    k1 = 0.2
    [axes]                             # dims of the result, in this order
    alpha = { linspace = [0.1, 1.0, 10] }       # or { linspace = { start, stop, num } }
    Omega = { logspace = [0.5, 2.0, 8] }        # geometric: start and stop are the END VALUES
    beta = [0.0, 1.5707963267948966]            # a list of values
    "k1,k2" = [0.0, 0.1]                        # tied keys: k1 = k2 = the value at a point
    [design]                           # and/or a sampling design: one more dim, "sample"
    method = "sobol"                   # or "lhs" (scipy.stats.qmc), seeded
    n = 256
    seed = 0
    bounds = { J1 = [10.0, 40.0], delta = [-10.0, 10.0] }
    [quantity.mean_speed]              # options of a quantity's computation
    t_end = 200.0
    engine = "ode"

Axis keys: the parameters (J1 J2 M c1 c2 delta eps k1 k2 b1 b2), the control (alpha Omega beta
of a harmonic control; Omega a0 cos1 sin1 cos2 ... of a Fourier one -- Fourier keys turn a
harmonic base into the Fourier series a0 = beta, sin1 = alpha), the initial state (v1_0 psi_0
x_0 y_0), t_end, and the sweepable options of the quantities' groups (mu N1 N2). Unknown keys,
quantities or options are :class:`~rollerracer.errors.ConfigError` naming the allowed ones.
"""

from __future__ import annotations

import json
import math
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

from .._validate import integer_at_least
from ..control import Control, Fourier, Harmonic, control_from_mapping
from ..errors import ConfigError, InvalidParameterError
from ..hinge_control import flat_control_keys, is_torque_control, override_control
from ..io import INITIAL_KEYS, PARAM_KEYS, load_config
from ..presets import Preset, hinge_preset_names, preset, preset_names
from ..state import State
from .catalogue import Point, Quantity, group, groups, quantity, quantity_names

__all__ = ["Study", "Axis", "Design", "QuantitySpec", "load_study", "loads_study",
           "KEY_INFO", "problem_at", "MAX_STUDY_POINTS", "is_geometric"]  # fmt: skip

#: the most points a study may have (axes times design samples): checked from the axis
#: definitions before any coordinate is built. Ten million points are 80 MB per float64
#: variable in the store and in the client's memory when a map loads it; split a larger study.
MAX_STUDY_POINTS = 10_000_000

_TOP = ("base", "quantities", "t_end", "chunk_size", "title", "description", "set", "axes",
        "design", "quantity")  # fmt: skip
_DESIGN_KEYS = ("method", "n", "seed", "bounds")
#: long_name and units of the axis keys (the model is dimensionless; angles in rad)
KEY_INFO: dict[str, tuple[str, str]] = {
    "J1": ("J1, inertia combination of (2.6)", "1"),
    "J2": ("J2, inertia combination of (2.6)", "1"),
    "M": ("M, total mass", "1"),
    "c1": ("c1, distance from the hinge to the wheels of platform 1", "1"),
    "c2": ("c2, distance from the hinge to the wheels of platform 2", "1"),
    "delta": ("delta, mass-geometry combination of (2.6)", "1"),
    "eps": ("eps, mass-geometry combination of (2.6)", "1"),
    "k1": ("k1, viscous friction of wheel pair 1", "1"),
    "k2": ("k2, viscous friction of wheel pair 2", "1"),
    "b1": ("b1, half-track of wheel pair 1", "1"),
    "b2": ("b2, half-track of wheel pair 2", "1"),
    "alpha": ("alpha, amplitude of phi = alpha sin(Omega t) + beta", "rad"),
    "beta": ("beta, mean hinge angle", "rad"),
    "Omega": ("Omega, angular frequency of the control", "1"),
    "a0": ("a0, mean hinge angle of the Fourier control", "rad"),
    "v1_0": ("v1(0), initial speed", "1"),
    "psi_0": ("psi(0), initial heading", "rad"),
    "x_0": ("x(0)", "1"),
    "y_0": ("y(0)", "1"),
    "t_end": ("t_end, horizon", "1"),
    "mu": ("mu, Coulomb coefficient of the wheels", "1"),
    "N1": ("N1, normal load on wheel pair 1", "1"),
    "N2": ("N2, normal load on wheel pair 2", "1"),
}


def _is_fourier_key(key: str) -> bool:
    for prefix in ("cos", "sin"):
        rest = key[len(prefix):]
        if key.startswith(prefix) and rest.isdigit() and not rest.startswith("0"):
            return True
    return False


def key_info(key: str) -> tuple[str, str]:
    """(long_name, units) of an axis key, or of tied keys ``"k1,k2"`` ("k1 = k2 (...)")."""
    if "," in key:
        keys = [k.strip() for k in key.split(",")]
        infos = [key_info(k) for k in keys]
        units = {u for _, u in infos}
        long = "; ".join(n for n, _ in infos)
        return (f"{' = '.join(keys)} ({long})", units.pop() if len(units) == 1 else "mixed")
    if key in KEY_INFO:
        return KEY_INFO[key]
    if _is_fourier_key(key):
        n = key[3:]
        return (f"{key}, coefficient of {key[:3]}({n} Omega t) in phi", "rad")
    return (key, "1")


def _option_keys() -> tuple[str, ...]:
    return tuple(dict.fromkeys(k for g in groups() for k, o in g.options.items() if o.sweepable))


def axis_keys_text(control: Any = None) -> str:
    """The allowed axis keys (for a base with ``control``), for error messages."""
    if control is not None and not isinstance(control, Harmonic | Fourier):
        controls = f"{' '.join(flat_control_keys(control))} (the base's {control.kind} control)"
    else:
        controls = "alpha Omega beta (harmonic) or Omega a0 cos1 sin1 ... (Fourier)"
    return (f"{' '.join(PARAM_KEYS)}, {controls}, {' '.join(INITIAL_KEYS)}, t_end, "
            f"{' '.join(_option_keys())}")


def _control_key(key: str, control: Any) -> bool:
    """Is ``key`` a key of the base's control (harmonic/Fourier keys, which may turn a harmonic
    base into a Fourier series, or the scalar keys of any other registered control)?"""
    if control is not None and not isinstance(control, Harmonic | Fourier):
        return key in flat_control_keys(control)
    return key in ("alpha", "Omega", "beta", "a0") or _is_fourier_key(key)


def _check_key(key: str, where: str, control: Any = None) -> None:
    if key in PARAM_KEYS or key in INITIAL_KEYS or key in ("t_end", *_option_keys()):
        return
    if _control_key(key, control):
        return
    raise ConfigError(f"{where}: unknown key {key!r}; allowed: {axis_keys_text(control)}")


def _number(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ConfigError(f"{where} must be a finite number, got {value!r}")
    return float(value)


def is_geometric(values: Any) -> bool:
    """True for at least three positive values with a constant ratio other than 1 (to 1e-9):
    an axis to draw on a log scale."""
    v = np.asarray(values, dtype=float)
    if v.ndim != 1 or v.size < 3 or not np.all(np.isfinite(v)) or not np.all(v > 0):
        return False
    ratios = v[1:] / v[:-1]
    return bool(abs(ratios[0] - 1) > 1e-9 and np.allclose(ratios, ratios[0], rtol=1e-9, atol=0))


@dataclass(frozen=True, eq=False)
class Axis:
    """One dimension of the study: its name, the keys it sets and its coordinate values.

    An axis named ``"k1,k2"`` ties keys: it sets k1 and k2 to the same value at each point
    (``keys`` = ("k1", "k2")). ``spacing`` is "log" for a logspace axis or a list of values
    with a constant ratio, else "linear" (regime maps draw the axis on that scale).
    """

    name: str
    values: np.ndarray
    keys: tuple[str, ...] = ()
    spacing: str = "linear"

    def __post_init__(self) -> None:
        if not self.keys:
            object.__setattr__(self, "keys", (self.name,))


def axis_keys(name: str, where: str) -> tuple[str, ...]:
    """The keys of an axis name: ``"k1"`` or tied keys ``"k1,k2"`` (each once)."""
    keys = tuple(k.strip() for k in name.split(","))
    if any(not k for k in keys):
        raise ConfigError(f"{where}: an axis name is a key or keys joined by commas "
                          f"(\"k1,k2\"), got {name!r}")  # fmt: skip
    if len(set(keys)) != len(keys):
        raise ConfigError(f"{where}: axis {name!r} names a key twice")
    return keys


def _axis(name: str, spec: Any, where: str):
    """(number of values, a function building the :class:`Axis`): the size is known, and
    checked against :data:`MAX_STUDY_POINTS`, before any value is allocated."""
    keys = axis_keys(name, where)
    name = ",".join(keys)
    if isinstance(spec, list):
        if not spec:
            raise ConfigError(f"{where}: an empty list of values")
        values = np.array([_number(v, f"{where}[{i}]") for i, v in enumerate(spec)])
        spacing = "log" if is_geometric(values) else "linear"
        return values.size, lambda: Axis(name, values, keys, spacing)
    if isinstance(spec, Mapping):
        kinds = [k for k in spec if k in ("linspace", "logspace")]
        extra = [k for k in spec if k not in ("linspace", "logspace")]
        if len(kinds) != 1 or extra:
            raise ConfigError(
                f"{where}: expected a list of values or {{ linspace = [start, stop, num] }} or "
                f"{{ logspace = [start, stop, num] }}, got {dict(spec)!r}"
            )
        kind = kinds[0]
        args = spec[kind]
        if isinstance(args, Mapping):
            unknown = [k for k in args if k not in ("start", "stop", "num")]
            if unknown or len(args) != 3:
                raise ConfigError(f"{where}.{kind}: expected keys start, stop, num, got "
                                  f"{', '.join(map(repr, args))}")  # fmt: skip
            args = [args["start"], args["stop"], args["num"]]
        if not isinstance(args, list) or len(args) != 3:
            raise ConfigError(f"{where}.{kind}: expected [start, stop, num], got {args!r}")
        start = _number(args[0], f"{where}.{kind} start")
        stop = _number(args[1], f"{where}.{kind} stop")
        num = args[2]
        integer_at_least(f"{where}.{kind}: num", num, 1, ConfigError)
        if kind == "logspace":
            if not (start > 0 and stop > 0):
                raise ConfigError(f"{where}.logspace: start and stop must be > 0 (they are the "
                                  f"end values), got {start!r}, {stop!r}")  # fmt: skip
            return num, lambda: Axis(name, np.geomspace(start, stop, num), keys, "log")
        return num, lambda: Axis(name, np.linspace(start, stop, num), keys, "linear")
    raise ConfigError(f"{where}: expected a list of values or a linspace/logspace table, "
                      f"got {spec!r}")  # fmt: skip


@dataclass(frozen=True, eq=False)
class Design:
    """A sampling design over boxes of keys (dim ``sample``): Sobol or Latin hypercube."""

    method: str
    n: int
    seed: int
    bounds: dict[str, tuple[float, float]]

    @cached_property
    def samples(self) -> np.ndarray:
        """The points, shape (n, len(bounds)), scaled to the bounds (seeded, reproducible)."""
        import warnings

        from scipy.stats import qmc

        d = len(self.bounds)
        if self.method == "sobol":
            engine = qmc.Sobol(d, scramble=True, rng=self.seed)
        else:
            engine = qmc.LatinHypercube(d, rng=self.seed)
        with warnings.catch_warnings():  # Sobol warns when n is not a power of 2
            warnings.simplefilter("ignore")
            unit = engine.random(self.n)
        lo = np.array([b[0] for b in self.bounds.values()])
        hi = np.array([b[1] for b in self.bounds.values()])
        return qmc.scale(unit, lo, hi)


def _design(spec: Any, where: str) -> Design:
    if not isinstance(spec, Mapping):
        raise ConfigError(f"{where} must be a table, got {spec!r}")
    unknown = [k for k in spec if k not in _DESIGN_KEYS]
    if unknown:
        raise ConfigError(f"{where}: unknown key(s) {', '.join(map(repr, unknown))}; "
                          f"allowed: {', '.join(_DESIGN_KEYS)}")  # fmt: skip
    method = spec.get("method")
    if method not in ("sobol", "lhs"):
        raise ConfigError(f"{where}.method must be 'sobol' or 'lhs', got {method!r}")
    n = spec.get("n")
    integer_at_least(f"{where}.n", n, 1, ConfigError)
    seed = spec.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ConfigError(f"{where}.seed must be an integer >= 0, got {seed!r}")
    bounds = spec.get("bounds")
    if not isinstance(bounds, Mapping) or not bounds:
        raise ConfigError(f"{where}.bounds must be a table of key = [low, high], got {bounds!r}")
    out = {}
    for key, b in bounds.items():
        if not isinstance(b, list) or len(b) != 2:
            raise ConfigError(f"{where}.bounds.{key} must be [low, high], got {b!r}")
        lo, hi = (_number(v, f"{where}.bounds.{key}") for v in b)
        if not lo < hi:
            raise ConfigError(f"{where}.bounds.{key}: low must be < high, got {b!r}")
        out[key] = (lo, hi)
    return Design(method, n, seed, out)


@dataclass(frozen=True)
class QuantitySpec:
    """A requested quantity with the options of its group (defaults filled in)."""

    name: str
    options: tuple[tuple[str, Any], ...]

    @property
    def quantity(self) -> Quantity:
        return quantity(self.name)

    @property
    def group(self) -> str:
        return self.quantity.group

    def option(self, key: str) -> Any:
        return dict(self.options)[key]

    @property
    def extra_dim(self) -> tuple[str, int] | None:
        """(name, size) of the quantity's extra dimension, the size read from the options."""
        dims = self.quantity.dims
        if dims is None:
            return None
        name, size = dims
        return (name, int(self.option(size)) if isinstance(size, str) else int(size))


def _quantity_specs(names: Any, options: Any, where: str) -> tuple[QuantitySpec, ...]:
    if not isinstance(names, list) or not names or not all(isinstance(n, str) for n in names):
        raise ConfigError(f"{where}: quantities must be a non-empty list of names, got {names!r}")
    if len(set(names)) != len(names):
        raise ConfigError(f"{where}: a quantity is listed twice in {names!r}")
    options = options if options is not None else {}
    if not isinstance(options, Mapping):
        raise ConfigError(f"{where}: [quantity] must hold tables [quantity.NAME], got {options!r}")
    for name in options:
        if name not in names:
            raise ConfigError(f"{where}: [quantity.{name}] is not in quantities {names!r}")
    specs = []
    for name in names:
        q = quantity(name)  # ConfigError for an unknown name
        g = group(q.group)
        given = options.get(name, {})
        if not isinstance(given, Mapping):
            raise ConfigError(f"{where}: [quantity.{name}] must be a table, got {given!r}")
        unknown = [k for k in given if k not in g.options]
        if unknown:
            raise ConfigError(
                f"{where}: unknown option(s) {', '.join(map(repr, unknown))} of {name}; "
                f"allowed: {', '.join(g.options) or '(none)'}"
            )
        resolved = {k: (o.parse(f"{name}.{k}", given[k]) if k in given else o.default)
                    for k, o in g.options.items()}  # fmt: skip
        specs.append(QuantitySpec(name, tuple(sorted(resolved.items()))))
    return tuple(specs)


def _base(spec: Any, folder: Path, where: str) -> Preset:
    if not isinstance(spec, str):
        raise ConfigError(f"{where}: base must be a preset name or a config path, got {spec!r}")
    if spec in preset_names() or spec in hinge_preset_names():
        return preset(spec)
    path = Path(spec)
    if not path.is_absolute():
        path = folder / path
    if not path.exists():
        raise ConfigError(f"{where}: base {spec!r} is neither a preset "
                          f"({', '.join((*preset_names(), *hinge_preset_names()))}) nor an "
                          "existing config file")  # fmt: skip
    return preset("fig3").with_config(load_config(path))


def _fourier_form(control: Control) -> dict[str, Any]:
    return control.fourier().as_dict()


def problem_at(base: Preset, values: Mapping[str, float]) -> tuple[Point, dict[str, float]]:
    """The problem of one point: ``base`` with the flat ``values`` (axis keys) applied.

    Returns the :class:`Point` and the values of option keys (mu, N1, ...).

    Raises:
        InvalidParameterError, ConfigError: a value breaks its rule (M <= 0, Omega <= 0, ...).
    """
    params = {k: v for k, v in values.items() if k in PARAM_KEYS}
    control = base.control
    control_keys = {k: v for k, v in values.items() if _control_key(k, control)}
    initial = {k: float(v) for k, v in values.items() if k in INITIAL_KEYS}
    options = {k: float(v) for k, v in values.items() if k in _option_keys()}
    if control_keys and not isinstance(control, Harmonic | Fourier):
        control = override_control(control, {k: float(v) for k, v in control_keys.items()})
    elif control_keys:
        fourier = [k for k in control_keys if k == "a0" or _is_fourier_key(k)]
        if fourier or isinstance(control, Fourier):
            if any(k in control_keys for k in ("alpha", "beta")):
                raise InvalidParameterError("alpha and beta cannot be mixed with Fourier keys "
                                            "(use a0 and sin1)")  # fmt: skip
            data = _fourier_form(control)
            cos, sin = list(data["cos"]), list(data["sin"])
            for k, v in control_keys.items():
                if _is_fourier_key(k):
                    coeffs = cos if k.startswith("cos") else sin
                    n = int(k[3:])
                    coeffs.extend([0.0] * (n - len(coeffs)))
                    coeffs[n - 1] = v
                else:
                    data[k] = v
            data["cos"], data["sin"] = cos, sin
            control = control_from_mapping(data)
        else:
            control = Harmonic(**{**{k: v for k, v in control.as_dict().items() if k != "kind"},
                                  **control_keys})  # fmt: skip
    scenario = base.scenario
    point = Point(scenario.replace(
        # the base's masses and moments hold only while no reduced parameter is changed
        vehicle=scenario.params.replace(**params) if params else scenario.vehicle,
        control=control,
        state=State.from_initial({**scenario.initial, **initial}),
        t_end=float(values.get("t_end", scenario.t_end)),
    ))
    return point, options


def _torque_quantities(quantities: tuple[QuantitySpec, ...], given: Mapping[str, Any],
                       base: Preset, where: str) -> tuple[QuantitySpec, ...]:
    """The quantities of a study whose base drives the hinge by a torque or a servo.

    Only groups with ``torque_options`` can be computed (the others need a prescribed angle:
    refused, naming the quantity and the preset); their options take the torque defaults
    (the trajectory runs on the ``torque`` engine) and must be among the allowed values.
    """
    kind = base.control.as_dict()["kind"]
    out = []
    for q in quantities:
        g = group(q.group)
        if g.torque_options is None:
            able = [n for n in quantity_names() if group(quantity(n).group).torque_options]
            raise ConfigError(
                f"{where}: quantity {q.name!r} needs a prescribed hinge angle, and base "
                f"{base.name!r} drives the hinge by a {kind} control; with such a base the "
                f"study can compute: {', '.join(able)}")  # fmt: skip
        options = dict(q.options)
        for key, allowed in g.torque_options.items():
            value = (given.get(q.name) or {}).get(key)
            if value is None:
                options[key] = allowed[0]
            elif value not in allowed:
                raise ConfigError(
                    f"{where}: [quantity.{q.name}] {key} = {value!r} cannot run the {kind}-"
                    f"driven hinge of base {base.name!r}; allowed: {', '.join(allowed)}")
        out.append(QuantitySpec(q.name, tuple(sorted(options.items()))))
    return tuple(out)


@dataclass(frozen=True, eq=False)
class Study:
    """A parsed, validated study (see the module docstring)."""

    spec: dict[str, Any]
    base: Preset
    quantities: tuple[QuantitySpec, ...]
    axes: tuple[Axis, ...]
    design: Design | None
    t_end: float
    chunk_size: int
    fixed: dict[str, float]

    # --- layout ----------------------------------------------------------------------------
    @property
    def dims(self) -> tuple[str, ...]:
        return tuple(a.name for a in self.axes) + (("sample",) if self.design else ())

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(a.values.size for a in self.axes) + ((self.design.n,) if self.design else ())

    @property
    def size(self) -> int:
        return int(np.prod(self.shape, dtype=np.int64))

    @cached_property
    def chunk_shape(self) -> tuple[int, ...]:
        """Chunks: whole trailing dims while they fit ``chunk_size``, then a part of one."""
        shape = self.shape
        out = [1] * len(shape)
        room = self.chunk_size
        for i in range(len(shape) - 1, -1, -1):
            take = min(shape[i], max(1, room))
            out[i] = take
            room //= max(1, shape[i])
            if take < shape[i]:
                break
        return tuple(out)

    @cached_property
    def chunk_grid(self) -> tuple[int, ...]:
        return tuple(-(-s // c) for s, c in zip(self.shape, self.chunk_shape, strict=True))

    @property
    def n_chunks(self) -> int:
        return int(np.prod(self.chunk_grid, dtype=np.int64))

    def chunk_slices(self, index: int) -> tuple[slice, ...]:
        """The region of chunk ``index`` (C order over the chunk grid)."""
        pos = np.unravel_index(index, self.chunk_grid)
        sizes = zip(pos, self.chunk_shape, self.shape, strict=True)
        return tuple(slice(int(p) * c, min((int(p) + 1) * c, s)) for p, c, s in sizes)

    def chunk_values(self, index: int) -> dict[str, np.ndarray]:
        """The varying keys at the points of chunk ``index``, flat (C order of the region)."""
        region = self.chunk_slices(index)
        grids = [a.values[s] for a, s in zip(self.axes, region, strict=False)]
        if self.design is not None:
            samples = np.arange(self.design.n)[region[-1]]
            grids.append(samples.astype(float))
        mesh = np.meshgrid(*grids, indexing="ij") if grids else []
        out = {k: m.ravel() for a, m in zip(self.axes, mesh, strict=False) for k in a.keys}
        if self.design is not None:
            rows = mesh[-1].ravel().astype(np.int64)
            for j, key in enumerate(self.design.bounds):
                out[key] = self.design.samples[rows, j]
        return out

    # --- identity --------------------------------------------------------------------------
    @cached_property
    def fingerprint(self) -> str:
        """Canonical JSON of everything that determines the results (spec and base)."""
        return json.dumps({"spec": self.spec, "base": self.base.as_config(),
                           "chunk_shape": self.chunk_shape}, sort_keys=True)  # fmt: skip

    def payload(self) -> dict[str, Any]:
        """A picklable description from which :func:`from_payload` rebuilds this study."""
        return {"spec": self.spec, "base": self.base.as_config()}


def from_payload(payload: Mapping[str, Any]) -> Study:
    """The study of :meth:`Study.payload` (on a worker: no files are read)."""
    import dataclasses

    base = preset("fig3")
    config = dict(payload["base"])
    base = dataclasses.replace(base.with_config(config), name=config["name"])
    return _build(payload["spec"], base, "study")


def loads_study(text: str, folder: str | Path = ".", where: str = "study") -> Study:
    """Parse and validate a study given as TOML text (config paths relative to ``folder``)."""
    try:
        spec = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{where}: malformed TOML: {exc}") from None
    if "base" not in spec:
        raise ConfigError(f"{where}: missing key 'base' (a preset name or a config path)")
    base = _base(spec["base"], Path(folder), where)
    return _build(spec, base, where)


def load_study(path: str | Path) -> Study:
    """Read and validate a study file (see the module docstring)."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ConfigError(f"cannot read study file {str(path)!r}: {exc.strerror or exc}") from None
    return loads_study(text, path.parent, where=f"study {str(path)!r}")


def _build(spec: Mapping[str, Any], base: Preset, where: str) -> Study:
    spec = dict(spec)
    unknown = [k for k in spec if k not in _TOP]
    if unknown:
        raise ConfigError(f"{where}: unknown key(s) {', '.join(map(repr, unknown))}; "
                          f"allowed: {', '.join(_TOP)}")  # fmt: skip
    quantities = _quantity_specs(spec.get("quantities"), spec.get("quantity"), where)
    fixed = spec.get("set", {})
    if not isinstance(fixed, Mapping):
        raise ConfigError(f"{where}: [set] must be a table, got {fixed!r}")
    control = base.control
    for key, value in fixed.items():
        _check_key(key, f"{where} [set]", control)
        _number(value, f"{where} [set] {key}")
    axes_spec = spec.get("axes", {})
    if not isinstance(axes_spec, Mapping):
        raise ConfigError(f"{where}: [axes] must be a table, got {axes_spec!r}")
    sized = []
    for name, value in axes_spec.items():
        for key in axis_keys(name, f"{where} [axes]"):
            _check_key(key, f"{where} [axes] {name!r}", control)
        if "," in name and key_info(name)[1] == "mixed":
            raise ConfigError(f"{where} [axes] {name!r}: tied keys must have the same units, "
                              f"got {', '.join(key_info(k.strip())[1] for k in name.split(','))}")
        sized.append(_axis(name, value, f"{where} axes.{name}"))
    if "design" in spec:
        n = spec["design"].get("n") if isinstance(spec["design"], Mapping) else None
        sized.append((n if isinstance(n, int) and not isinstance(n, bool) else 1, None))
    size = math.prod(n for n, _ in sized)  # Python integers: no overflow
    if size > MAX_STUDY_POINTS:
        shape = " x ".join(str(n) for n, _ in sized)
        raise ConfigError(f"{where}: the study has {size:,} points ({shape}), more than the "
                          f"budget of {MAX_STUDY_POINTS:,} (MAX_STUDY_POINTS); split it into "
                          "smaller studies")  # fmt: skip
    axes = [make() for _, make in sized if make is not None]
    design = _design(spec["design"], f"{where} design") if "design" in spec else None
    if design is not None:
        for key in design.bounds:
            _check_key(key, f"{where} design.bounds", control)
    keys = [k for a in axes for k in a.keys] + (list(design.bounds) if design else [])
    twice = sorted({k for k in keys if keys.count(k) > 1} | (set(keys) & set(fixed)))
    if twice:
        raise ConfigError(f"{where}: key(s) {', '.join(map(repr, twice))} given more than once "
                          "(axes, design bounds, [set])")  # fmt: skip
    if not keys:
        raise ConfigError(f"{where}: nothing varies: give [axes] or [design]")
    if "t_end" in keys and any(dict(q.options).get("t_end") is not None for q in quantities):
        raise ConfigError(f"{where}: t_end is an axis, so no quantity may set its own t_end")
    t_end = spec.get("t_end", base.t_end)
    t_end = _number(t_end, f"{where}: t_end")
    if not t_end > 0:
        raise ConfigError(f"{where}: t_end must be > 0, got {t_end!r}")

    base = base.with_scenario(base.scenario.replace(t_end=t_end))
    if fixed:
        try:
            point, _ = problem_at(base, fixed)
        except InvalidParameterError as exc:
            raise ConfigError(f"{where} [set]: {exc}") from None
        base = base.with_scenario(point.scenario)
    if is_torque_control(base.control):
        quantities = _torque_quantities(quantities, spec.get("quantity") or {}, base, where)
    grid_only = all(q.quantity.grid and q.option("engine") == "grid" for q in quantities)
    chunk_size = spec.get("chunk_size", 65536 if grid_only else 64)
    integer_at_least(f"{where}: chunk_size", chunk_size, 1, ConfigError)
    for key in ("title", "description"):
        if key in spec and not isinstance(spec[key], str):
            raise ConfigError(f"{where}: {key} must be a string, got {spec[key]!r}")
    return Study(spec=spec, base=base, quantities=quantities, axes=tuple(axes), design=design,
                 t_end=t_end, chunk_size=chunk_size, fixed=dict(fixed))  # fmt: skip
