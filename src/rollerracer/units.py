"""Units of the quantities: one table of dimensions, read in a scenario's unit system.

A quantity declares its *dimension* (``"length"``, ``"torque"``, ...), never a unit string;
the unit follows from the unit system of the scenario it belongs to:

* ``"dimensionless"`` -- the paper's reduced scenarios: every quantity is a pure number written
  ``"1"``, angles ``"rad"`` and rates of angles ``"rad/1"`` (per unit of the dimensionless time);
* ``"SI"`` -- a physical racer (the ``toy`` preset, a ``[physical]`` table): metres, seconds,
  kilograms, newtons, and the units built from them.

So a column, a metadata entry, an ``analyze`` field or a plot axis asks :func:`unit` for its
unit and is right in both systems; nothing else in the package writes a unit by hand.
"""

from __future__ import annotations

from .errors import InvalidParameterError

__all__ = [
    "UNIT_SYSTEMS", "DIMENSIONS", "QUANTITIES", "CHAIN_COLUMNS", "unit", "quantity_unit",
    "chain_column_unit", "check_unit_system",
    "label",
]

#: the unit systems a scenario may declare
UNIT_SYSTEMS: tuple[str, ...] = ("SI", "dimensionless")

#: dimension -> (SI unit, unit in the dimensionless system)
DIMENSIONS: dict[str, tuple[str, str]] = {
    "1": ("1", "1"),
    "time": ("s", "1"),
    "length": ("m", "1"),
    "angle": ("rad", "rad"),
    "speed": ("m/s", "1"),
    "acceleration": ("m/s^2", "1"),
    "angular_rate": ("rad/s", "rad/1"),
    "angular_acceleration": ("rad/s^2", "rad/1^2"),
    "frequency": ("rad/s", "rad/1"),
    "mass": ("kg", "1"),
    "mass_length": ("kg m", "1"),
    "moment_of_inertia": ("kg m^2", "1"),
    "force": ("N", "1"),
    "torque": ("N m", "1"),
    "torque_per_angle": ("N m/rad", "1"),
    "torque_time_per_angle": ("N m s/rad", "1"),
    "power": ("W", "1"),
    "energy": ("J", "1"),
    "energy_per_length": ("J/m", "1"),
    "linear_damping": ("N s/m", "1"),
    "rotational_damping": ("N m s", "1"),
    "acceleration_of_gravity": ("m/s^2", "1"),
}


def check_unit_system(system: object) -> str:
    """``system`` if it is one of :data:`UNIT_SYSTEMS`, else InvalidParameterError quoting it."""
    if system not in UNIT_SYSTEMS:
        raise InvalidParameterError(
            f"units must be one of {', '.join(map(repr, UNIT_SYSTEMS))}, got {system!r}"
        )
    return str(system)


def unit(dimension: str, system: str = "dimensionless") -> str:
    """The unit of a quantity of ``dimension`` in the unit ``system``."""
    try:
        si, reduced = DIMENSIONS[dimension]
    except KeyError:
        raise InvalidParameterError(
            f"unknown dimension {dimension!r}; known: {', '.join(DIMENSIONS)}"
        ) from None
    return si if check_unit_system(system) == "SI" else reduced


def label(name: str, dimension: str, system: str = "dimensionless") -> str:
    """An axis label ``"name [unit]"`` (``"name"`` alone for a pure number)."""
    text = unit(dimension, system)
    return name if text == "1" else f"{name} [{text}]"


#: the dimension of every named input quantity: parameters (reduced and physical), control
#: fields and the initial state, as they appear in metadata, configs and ``analyze``
QUANTITIES: dict[str, str] = {
    # reduced parameters of (2.6)
    "J1": "moment_of_inertia", "J2": "moment_of_inertia", "M": "mass",
    "c1": "length", "c2": "length", "delta": "mass_length", "eps": "mass_length",
    "k1": "linear_damping", "k2": "linear_damping", "b1": "length", "b2": "length",
    # physical parameters
    "m1": "mass", "m2": "mass", "a1": "length", "a2": "length",
    "I1": "moment_of_inertia", "I2": "moment_of_inertia", "h1": "length", "h2": "length",
    "kappa1": "rotational_damping", "kappa2": "rotational_damping",
    # controls
    "alpha": "angle", "beta": "angle", "a0": "angle", "cos": "angle", "sin": "angle",
    "Omega": "frequency", "angle": "angle", "amplitude": "torque", "bias": "torque",
    "kp": "torque_per_angle", "kd": "torque_time_per_angle", "torque_limit": "torque",
    "period": "time", "duration": "time", "blend": "time", "periods": "1",
    # initial state and horizon
    "t0": "time", "t_end": "time", "t_0": "time", "v1_0": "speed", "psi_0": "angle",
    "x_0": "length", "y_0": "length", "phi_0": "angle", "dphi_0": "angular_rate",
    # floor
    "mu": "1", "N1": "force", "N2": "force", "normal_loads": "force",
    "gravity": "acceleration_of_gravity",
}  # fmt: skip


def quantity_unit(name: str, system: str = "dimensionless") -> str:
    """The unit of the named input quantity (``"1"`` for a name not in :data:`QUANTITIES`)."""
    return unit(QUANTITIES.get(name, "1"), system)


#: the dimension of each column of a chain's run (issue 19), by its name without the number
#: of its joint, rotor or wheel pair (``phi2`` -> ``phi``, ``rotor_torque1`` -> ``rotor_torque``)
CHAIN_COLUMNS: dict[str, str] = {
    "t": "time", "x": "length", "y": "length", "psi": "angle",
    "phi": "angle", "dphi": "angular_rate", "chi": "angle", "dchi": "angular_rate",
    "v1": "speed", "v2": "speed", "omega": "angular_rate", "lambda": "force",
    "torque": "torque", "rotor_torque": "torque", "kinetic_energy": "energy",
    "potential_energy": "energy", "work": "energy", "dissipated": "energy",
    "energy_residual": "energy",
}  # fmt: skip


def chain_column_unit(name: str, system: str = "SI") -> str:
    """The unit of the column ``name`` of a chain's run in the unit ``system``.

    Parameters
    ----------
    name
        A column name of :class:`rollerracer.engines.chain.ChainRun` (``"phi2"``,
        ``"lambda3"``, ``"v1"`` ...).
    system
        ``"SI"`` (default: a chain is physical) or ``"dimensionless"``.

    Returns
    -------
    str
        The unit, e.g. ``"rad"`` for ``"phi2"`` or ``"N"`` for ``"lambda3"``.

    Raises
    ------
    InvalidParameterError
        A name that is no column of a chain's run.
    """
    stem = name if name in CHAIN_COLUMNS else name.rstrip("0123456789")
    if stem not in CHAIN_COLUMNS or (stem != name and not name[len(stem):].isdigit()):
        raise InvalidParameterError(
            f"no chain column {name!r}; columns: {', '.join(CHAIN_COLUMNS)} (numbered)")
    return unit(CHAIN_COLUMNS[stem], system)
