"""Configuration files, ``--set`` items and atomic writes.

A configuration is a TOML file with the layout of the preset files (``presets/*.toml``)::

    t_end = 100.0
    [params]    # ReducedParams fields: J1, J2, M, c1, c2, delta, eps, k1, k2, b1, b2
    [control]   # kind = "harmonic" (alpha, Omega, beta) or "fourier" (Omega, a0, cos, sin);
                # or a hinge torque: kind = "torque" (amplitude, Omega, bias | Omega, a0, cos,
                # sin) or "servo" (kp, kd, torque_limit and a [control.reference] angle table)
    [initial]   # v1_0, psi_0, x_0, y_0 (phi_0, dphi_0 for a torque-driven hinge)

plus the optional descriptive strings ``name``, ``figure``, ``source`` and ``description``, so
that every preset file is itself a valid configuration. Unknown sections or keys are errors
listing the allowed ones: a misspelt key must never be silently ignored.

Results are written to a temporary file in the destination folder and renamed over the
destination with :func:`os.replace`, so a failed or interrupted write leaves nothing behind.
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import os
import re
import secrets
import tomllib
from collections.abc import Callable, Iterable, Iterator, Mapping
from pathlib import Path
from typing import IO, Any

from ._validate import check_keys
from .chain import CHAIN_KEYS
from .controls import check_control_table
from .errors import ConfigError, OutputError
from .params import PhysicalParams, ReducedParams
from .state import INITIAL_KEYS

__all__ = [
    "SECTIONS",
    "CHAIN_ARRAYS",
    "TEXT_KEYS",
    "INITIAL_KEYS",
    "PARAM_KEYS",
    "PHYSICAL_KEYS",
    "load_config",
    "loads_config",
    "dumps_config",
    "parse_set",
    "atomic_path",
    "atomic_open",
    "atomic_write",
    "check_writable",
]

#: Tables of a configuration file (``[physical]`` replaces ``[params]`` for a real vehicle).
SECTIONS: tuple[str, ...] = ("params", "physical", "control", "initial", "floor")
#: Descriptive top-level strings (used by the preset files).
TEXT_KEYS: tuple[str, ...] = ("name", "figure", "source", "description")
#: Keys of the ``[params]`` table.
PARAM_KEYS: tuple[str, ...] = tuple(f.name for f in dataclasses.fields(ReducedParams))
#: the key of a vehicle table ([params] or [physical]) that declares its unit system
UNITS_KEY = "units"
#: Keys of the ``[physical]`` table (masses, offsets, central moments, wheels, friction).
PHYSICAL_KEYS: tuple[str, ...] = tuple(
    f.name for f in dataclasses.fields(PhysicalParams) if f.name != "formal"
)

#: keys of the ``[floor]`` table (the Coulomb law of the ground)
FLOOR_KEYS: tuple[str, ...] = ("mu", "normal_loads", "gravity")

#: arrays of tables of a chain vehicle (issue 19: ``[[platform]]``, ``[[joint]]``,
#: ``[[rotor]]``, read by :meth:`rollerracer.chain.Chain.from_mapping`)
CHAIN_ARRAYS: tuple[str, ...] = CHAIN_KEYS

_TOP_LEVEL: tuple[str, ...] = (*TEXT_KEYS, "t0", "t_end", *SECTIONS, *CHAIN_ARRAYS)


def validate_config(data: Mapping[str, Any], where: str = "config") -> dict[str, Any]:
    """Check the sections and keys of a parsed configuration and return it as a dict.

    Only the structure is checked here; values are validated when the parameter and control
    objects are built.

    Raises:
        ConfigError: unknown or misplaced sections or keys (the message lists the allowed ones).
    """
    check_keys(data, _TOP_LEVEL, "top-level key(s)", where)
    for section in SECTIONS:
        if section in data and not isinstance(data[section], Mapping):
            raise ConfigError(f"{where}: [{section}] must be a table, got {data[section]!r}")
    for key in TEXT_KEYS:
        if key in data and not isinstance(data[key], str):
            raise ConfigError(f"{where}: {key} must be a string, got {data[key]!r}")
    check_keys(data.get("params", {}), (*PARAM_KEYS, UNITS_KEY), "key(s) in [params]", where)
    check_keys(data.get("physical", {}), (*PHYSICAL_KEYS, UNITS_KEY), "key(s) in [physical]",
               where)  # fmt: skip
    if "params" in data and "physical" in data:
        raise ConfigError(
            f"{where}: give [params] (the reduced parameters) or [physical] (masses, lengths "
            "and central moments, from which they follow), not both"
        )
    chain = [k for k in CHAIN_ARRAYS if k in data]
    if chain and ("params" in data or "physical" in data):
        raise ConfigError(
            f"{where}: give a chain ([[platform]], [[joint]] tables) or [params]/[physical] "
            f"(the racer), not both; got {', '.join(chain)} and "
            f"{'[params]' if 'params' in data else '[physical]'}"
        )
    if chain and "control" in data:
        raise ConfigError(
            f"{where}: a chain has no [control] table: each joint's control is its "
            "[joint.control] (and each rotor's [rotor.control])"
        )
    check_keys(data.get("initial", {}), INITIAL_KEYS, "key(s) in [initial]", where)
    check_keys(data.get("floor", {}), FLOOR_KEYS, "key(s) in [floor]", where)
    if "control" in data:
        check_control_table(data["control"], f"{where} [control]")
    return {k: (dict(v) if isinstance(v, Mapping) else v) for k, v in data.items()}


def loads_config(text: str, where: str = "<string>") -> dict[str, Any]:
    """Parse and check a configuration given as TOML text (``where`` names it in errors)."""
    try:
        data = tomllib.loads(text)
        return validate_config(data, where)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{where}: malformed TOML: {exc}") from None
    except RecursionError:  # the parser and the checks recurse into nested arrays and tables
        raise ConfigError(f"{where}: nested too deeply (arrays or tables within one "
                          "another beyond Python's recursion limit)") from None


def _plain(key: str, value: Any) -> Any:
    """``value`` as TOML-ready data: floats (ints stay ints), strings, lists, tables."""
    if isinstance(value, Mapping):
        return {k: _plain(k, v) for k, v in value.items() if v is not None}
    if isinstance(value, list | tuple):
        return [_plain(key, v) for v in value]
    if isinstance(value, str):
        return value
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ConfigError(f"cannot write {key} = {value!r} to a configuration")
    if isinstance(value, int):
        return value
    value = float(value)
    if math.isnan(value):
        raise ConfigError(f"cannot write {key} = {value!r} to a configuration: not a number")
    return value  # tomli_w writes the shortest text that reads back as the same float


def dumps_config(config: Mapping[str, Any]) -> str:
    """A configuration (the layout :func:`loads_config` reads) as TOML text.

    Numbers are written in their shortest exact form (``inf`` as TOML's inf, e.g. a servo's
    unlimited torque), sub-tables (a servo's reference) and arrays of tables (a schedule's
    segments) as TOML writes them, so ``loads_config(dumps_config(c))`` gives back the same
    values.

    Raises:
        ConfigError: unknown sections or keys, or a value that is not a string, a number that
            is not NaN, a list or a table.
    """
    import tomli_w

    config = validate_config(config)
    ordered = {k: _plain(k, config[k]) for k in _TOP_LEVEL
               if k in config and k not in SECTIONS and k not in CHAIN_ARRAYS}
    ordered.update({k: _plain(k, config[k]) for k in SECTIONS if k in config})
    ordered.update({k: _plain(k, config[k]) for k in CHAIN_ARRAYS if k in config})
    return tomli_w.dumps(ordered)


def load_config(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Read and check a TOML configuration file.

    Returns:
        The parsed file as a dict with the optional keys ``params``, ``control``, ``initial``
        (dicts), ``t_end`` and the descriptive strings.

    Raises:
        ConfigError: the file cannot be read, is not valid TOML (the message names the file and
            quotes tomllib's message) or has unknown sections or keys.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ConfigError(f"cannot read config file {str(path)!r}: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise ConfigError(f"config file {str(path)!r} is not UTF-8 text: {exc}") from None
    return loads_config(text, where=f"config file {str(path)!r}")


def parse_set(items: Iterable[str]) -> dict[str, float]:
    """Parse ``KEY=VALUE`` items (as given to ``--set``) into ``{key: float(value)}``.

    Later items override earlier ones. Whether a key is allowed is decided by the consumer
    (:meth:`rollerracer.presets.Preset.with_overrides`), which lists the allowed keys.

    Raises:
        ConfigError: an item has no ``=``, an empty key, or a value that is not a number; the
            message quotes the item.
    """
    result: dict[str, float] = {}
    for item in items:
        key, sep, value = item.partition("=")
        key = key.strip()
        if not sep or not key:
            raise ConfigError(f"--set expects KEY=VALUE, got {item!r}")
        text = value.strip(" \t")
        if not (_DECIMAL.fullmatch(text) or _NON_FINITE.fullmatch(text)):
            raise ConfigError(
                f"--set {item!r}: value {text!r} is not a number in plain decimal notation "
                "(digits 0-9, an optional sign, point and exponent, e.g. -1.5e-3; or inf, nan)")
        result[key] = float(text)
    return result


#: a number as --set takes it: ASCII digits, sign, point, exponent (no "1_000", no digits of
#: other scripts, which float() would take)
_DECIMAL = re.compile(r"[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?", re.ASCII)
#: inf and nan as float() reads them; whether a key takes them is its consumer's rule
_NON_FINITE = re.compile(r"[+-]?(inf|infinity|nan)", re.ASCII | re.IGNORECASE)


def check_writable(path: str | os.PathLike[str]) -> Path:
    """Fail early, before any long computation, if ``path`` cannot be written.

    Raises:
        OutputError: the folder does not exist, is not a folder or is not writable, or ``path``
            is itself a folder; the message quotes the path.
    """
    path = Path(path)
    folder = path.parent
    try:
        longest = os.pathconf(folder, "PC_NAME_MAX") if folder.is_dir() else _NAME_MAX
    except (OSError, ValueError):
        longest = _NAME_MAX
    # the temporary file of atomic_path is named ".NAME.XXXXXXXX.tmp": it must fit too
    if len(os.fsencode(path.name)) + _TMP_EXTRA > longest:
        raise OutputError(
            f"cannot write {_shown(path)}: its file name is too long ({len(path.name)} "
            f"characters; at most {longest - _TMP_EXTRA} here)")
    try:
        if path.is_dir():
            raise OutputError(f"cannot write {_shown(path)}: it is a folder")
        if not folder.is_dir():
            raise OutputError(f"cannot write {_shown(path)}: folder {_shown(folder)} does "
                              "not exist")  # fmt: skip
    except OSError as exc:  # e.g. a path too long for the system
        if isinstance(exc, OutputError):
            raise
        raise OutputError(f"cannot write {_shown(path)}: {exc.strerror or exc}") from None
    if not os.access(folder, os.W_OK | os.X_OK):
        raise OutputError(f"cannot write {_shown(path)}: folder {_shown(folder)} is not "
                          "writable")  # fmt: skip
    return path


#: the longest file name assumed where the system does not say (most file systems)
_NAME_MAX = 255
#: characters the temporary name adds to the destination's: "." + "." + 8 random + ".tmp"
_TMP_EXTRA = 14
#: paths longer than this are quoted shortened in messages (to their two ends)
_SHOWN_CHARACTERS = 200


def _shown(path: str | os.PathLike[str]) -> str:
    """``path`` quoted for a message; a long one shortened to its two ends."""
    text = str(path)
    if len(text) <= _SHOWN_CHARACTERS:
        return repr(text)
    half = _SHOWN_CHARACTERS // 2
    return f"{text[:half]!r}...{text[-half:]!r}"


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; on success rename it to ``path``.

    On any exception, KeyboardInterrupt included, the temporary file is removed and ``path``
    is left untouched, so no partial file is ever visible under the destination name and no
    temporary is left behind.

    Raises:
        OutputError: the destination cannot be written (quotes the path), including an OSError
            raised while writing.
    """
    path = check_writable(path)
    tmp: Path | None = None
    try:
        fd = None
        for _ in range(100):  # a clash of random names is vanishingly rare
            # the name is known before the file exists, so a Ctrl-C at any instant after it
            # is created finds a name to remove (masking SIGINT would not: another thread
            # of the process may take the signal)
            tmp = path.parent / f".{path.name}.{secrets.token_hex(4)}.tmp"
            try:
                fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
                break
            except FileExistsError:
                continue
            except OSError as exc:
                tmp = None
                raise OutputError(f"cannot write {_shown(path)}: {exc.strerror or exc}") from None
        if fd is None:
            raise OutputError(f"cannot write {_shown(path)}: no free temporary name beside it")
        os.close(fd)
        yield tmp
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException as exc:
        if tmp is not None:
            tmp.unlink(missing_ok=True)
        if isinstance(exc, OSError) and not isinstance(exc, OutputError):
            raise OutputError(f"cannot write {_shown(path)}: {exc.strerror or exc}") from None
        raise


@contextlib.contextmanager
def atomic_open(
    path: str | os.PathLike[str], mode: str = "w", encoding: str | None = "utf-8"
) -> Iterator[IO[Any]]:
    """Open a temporary file beside ``path`` for writing; rename it to ``path`` on success."""
    if "b" in mode:
        encoding = None
    with atomic_path(path) as tmp, open(tmp, mode, encoding=encoding) as fh:
        yield fh


def atomic_write(path: str | os.PathLike[str], writer: Callable[[Path], object]) -> Path:
    """Call ``writer(tmp_path)`` to write a temporary file, then rename it to ``path``.

    Returns:
        ``path`` as a :class:`~pathlib.Path`.
    """
    with atomic_path(path) as tmp:
        writer(tmp)
    return Path(path)
