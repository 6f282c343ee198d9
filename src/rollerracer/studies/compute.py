"""One chunk of a study: the quantities at its points, a NaN and an error code where they fail.

:func:`compute_chunk` is the task a sweep sends to a worker: a pure function of the study's
payload and the chunk index, so a chunk computed again (after a crash) gives the same values.
The quantities of a group that has a vectorised path (the analysis group, see
:func:`~rollerracer.studies.quantities.analysis_grid`) are computed for the whole chunk at
once; every other quantity point by point. No exception escapes a point: it becomes NaN and
the code of :data:`~rollerracer.studies.catalogue.ERROR_CODES` in ``error``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ..analysis.grid import invalid_points
from ..controls import Fourier, Harmonic
from ..errors import (
    ConfigError,
    IntegrationError,
    InvalidParameterError,
    RollerRacerError,
    SingularControlError,
)
from ..io import PARAM_KEYS
from .catalogue import ERROR_CODES, group
from .spec import Study, _is_fourier_key, from_payload, problem_at

__all__ = ["compute_chunk", "error_code", "study_from"]

_CONTROL = ("alpha", "Omega", "beta", "a0")
_cache: dict[str, Study] = {}


def study_from(payload: Study | Mapping[str, Any]) -> Study:
    """The study of a payload (parsed once per process)."""
    if isinstance(payload, Study):
        return payload
    import json

    key = json.dumps(payload, sort_keys=True, default=str)
    if key not in _cache:
        _cache.clear()
        _cache[key] = from_payload(payload)
    return _cache[key]


def error_code(exc: BaseException) -> int:
    """The error code of an exception raised at a point."""
    if isinstance(exc, SingularControlError):
        return ERROR_CODES["singular_control"]
    if isinstance(exc, InvalidParameterError | ConfigError):
        return ERROR_CODES["invalid_value"]
    if isinstance(exc, IntegrationError):
        return ERROR_CODES["integration_error"]
    if isinstance(exc, RollerRacerError):
        return ERROR_CODES["error"]
    return ERROR_CODES["unexpected"]


def _fit(value: Any, size: int | None) -> Any:
    """A scalar as float, a vector padded with NaN (or cut) to ``size``."""
    if size is None:
        return float(value)
    v = [float(x) for x in value][:size]
    return v + [float("nan")] * (size - len(v))


def compute_chunk(payload: Study | Mapping[str, Any], index: int) -> dict[str, np.ndarray]:
    """The quantities of chunk ``index``: ``{name: array}`` over the chunk's region, plus
    ``error`` (int8 codes, 0 where every quantity was computed or does not apply)."""
    study = study_from(payload)
    region = study.chunk_slices(index)
    shape = tuple(s.stop - s.start for s in region)
    values = study.chunk_values(index)
    n = int(np.prod(shape, dtype=np.int64))
    error = np.zeros(n, dtype=np.int8)
    out: dict[str, np.ndarray] = {}
    for q in study.quantities:
        extra = q.extra_dim
        out[q.name] = np.full((n,) if extra is None else (n, extra[1]), np.nan)

    def fail(i, code):
        if error[i] == 0:
            error[i] = code

    # group the quantities by (group, options): one computation per point and group
    instances: dict[tuple, list] = {}
    for q in study.quantities:
        instances.setdefault((q.group, q.options), []).append(q)
    points: list | None = None
    for (gname, options), specs in instances.items():
        g = group(gname)
        opts = dict(options)
        per_point = list(specs)
        if g.grid is not None and opts.get("engine") == "grid" and _griddable(study, values):
            gridded = [q for q in specs if q.quantity.grid]
            if gridded:
                per_point = [q for q in specs if not q.quantity.grid]
                _grid_group(study, g, opts, gridded, values, out, error)
        if not per_point:
            continue
        if points is None:
            points = []
            for i in range(n):
                try:
                    points.append(problem_at(study.base, {k: float(v[i])
                                                          for k, v in values.items()}))
                except Exception as exc:  # noqa: BLE001 (a point never stops the study)
                    points.append(exc)
        for i in range(n):
            built = points[i]
            if isinstance(built, BaseException):
                fail(i, error_code(built))
                continue
            point, point_options = built
            local = {**opts, **{k: v for k, v in point_options.items() if k in g.options}}
            try:
                result = g.compute(point, local)
                for q in per_point:
                    extra = q.extra_dim
                    out[q.name][i] = _fit(q.quantity.extract(result), extra and extra[1])
            except Exception as exc:  # noqa: BLE001
                fail(i, error_code(exc))
    result = {name: arr.reshape(shape + arr.shape[1:]) for name, arr in out.items()}
    result["error"] = error.reshape(shape)
    return result


def _griddable(study, values: Mapping[str, Any]) -> bool:
    """Whether the grid engine can take the chunk: it varies harmonic and Fourier
    coefficients, so the base's control must be one of those (another control, e.g. one
    registered by a user, is computed point by point)."""
    return isinstance(study.base.control, Harmonic | Fourier)


def _grid_group(study, g, opts, gridded, values, out, error) -> None:
    """The vectorised quantities of group ``g`` over the chunk (invalid points masked)."""

    keys = {k: v for k, v in values.items()
            if k in PARAM_KEYS or k in _CONTROL or _is_fourier_key(k) or k == "t_end"}  # fmt: skip
    n = error.size
    model_keys = {k: v for k, v in keys.items() if k != "t_end"}
    bad = np.zeros(n, dtype=bool)
    if model_keys:
        bad |= np.broadcast_to(invalid_points(model_keys), (n,))
    if "t_end" in keys:
        bad |= ~(np.asarray(keys["t_end"]) > 0) | ~np.isfinite(keys["t_end"])
    base = study.base
    safe = {}
    for k, v in keys.items():
        fallback = _base_value(base, k)
        safe[k] = np.where(bad, fallback, v)
    names = tuple(q.name for q in gridded)
    try:
        if any(k in ("alpha", "beta") for k in safe) and any(
                k == "a0" or _is_fourier_key(k) for k in safe):  # fmt: skip
            raise InvalidParameterError("alpha and beta cannot be mixed with Fourier keys")
        arrays, codes = g.grid(safe, base, opts, names)
    except Exception as exc:  # noqa: BLE001 (the whole chunk: every point fails alike)
        for i in range(n):
            if error[i] == 0:
                error[i] = error_code(exc)
        return
    codes = np.where(bad, ERROR_CODES["invalid_value"], codes)
    for name in names:
        arr = np.where(codes != 0, np.nan, arrays[name])
        out[name][:] = arr
    first = (error == 0) & (codes != 0)
    error[first] = codes[first]


def _base_value(base, key: str) -> float:
    """The base problem's value of an axis key (used in place of an invalid value)."""
    if key in PARAM_KEYS:
        return getattr(base.params, key)
    if key == "t_end":
        return base.t_end
    control = base.control.as_dict()
    if key in control:
        return control[key]
    if key == "a0":
        return control.get("beta", 0.0)
    if _is_fourier_key(key):
        coeffs = control.get(key[:3], [])
        if not coeffs and key == "sin1" and "alpha" in control:
            return control["alpha"]
        n = int(key[3:])
        return coeffs[n - 1] if n <= len(coeffs) else 0.0
    raise KeyError(key)
