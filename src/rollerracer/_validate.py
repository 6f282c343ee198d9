"""The one place where input values and keys are validated.

Every frozen input object (parameters, controls, the initial state, engine options, study
files) calls these helpers, so a rule and its message exist once:

* :func:`finite_float` -- a real, finite number, or an :class:`InvalidParameterError` that
  quotes the value;
* :func:`positive`, :func:`non_negative` -- range checks with the same style of message;
* :func:`check_keys` -- unknown keys are a :class:`ConfigError` that lists the allowed ones.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Any

from .errors import ConfigError, InvalidParameterError

__all__ = ["finite_float", "positive", "non_negative", "check_keys", "integer_at_least",
           "one_of"]


def finite_float(name: str, value: Any) -> float:
    """Coerce ``value`` to a finite float or raise InvalidParameterError quoting it."""
    if isinstance(value, bool):
        raise InvalidParameterError(f"{name} must be a real number, got {value!r}")
    try:
        x = float(value)
    except (TypeError, ValueError, OverflowError):
        raise InvalidParameterError(f"{name} must be a real number, got {value!r}") from None
    if not math.isfinite(x):
        raise InvalidParameterError(f"{name} must be finite, got {x!r}")
    return x


def positive(name: str, value: Any) -> float:
    """A finite float > 0 (``name`` is quoted in the error)."""
    x = finite_float(name, value)
    if not x > 0:
        raise InvalidParameterError(f"{name} must be > 0, got {x!r}")
    return x


def non_negative(name: str, value: Any) -> float:
    """A finite float >= 0 (``name`` is quoted in the error)."""
    x = finite_float(name, value)
    if not x >= 0:
        raise InvalidParameterError(f"{name} must be >= 0, got {x!r}")
    return x


def check_keys(keys: Iterable[str], allowed: Iterable[str], what: str, where: str = "") -> None:
    """Raise ConfigError naming every key of ``keys`` not in ``allowed``, and the allowed ones.

    ``what`` says what the keys are ("parameter key(s)", "key(s) in [params]", ...), ``where``
    (optional) where they came from, e.g. a file name.
    """
    allowed = tuple(allowed)
    unknown = [k for k in keys if k not in allowed]
    if unknown:
        prefix = f"{where}: " if where else ""
        raise ConfigError(
            f"{prefix}unknown {what} {', '.join(map(repr, unknown))}; "
            f"allowed keys: {', '.join(allowed)}"
        )


def integer_at_least(name: str, value: Any, minimum: int,
                     error: type[Exception] = InvalidParameterError) -> int:
    """``value`` as an int if it is an integer (not a bool) >= ``minimum``; else ``error``
    (InvalidParameterError, or ConfigError for a file's key) quoting it."""
    import numbers

    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < minimum:
        raise error(f"{name} must be an integer >= {minimum}, got {value!r}")
    return int(value)


def one_of(name: str, value: Any, choices: Iterable[str],
           error: type[Exception] = InvalidParameterError) -> str:
    """``value`` if it is one of the strings ``choices``; else ``error`` quoting it and them."""
    choices = tuple(choices)
    if not isinstance(value, str) or value not in choices:
        raise error(f"{name} must be one of {', '.join(map(repr, choices))}, got {value!r}")
    return value
