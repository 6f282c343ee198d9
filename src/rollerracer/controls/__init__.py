"""Controls of the hinge: prescribed angles, torques, servos, schedules and feedback.

One plug point (:mod:`.base`): every control is a registered class with a ``kind``, its flat
parameters, its TOML table and its validation; :func:`control_from_mapping` is the one
dispatch on ``kind``. See :mod:`.base` for the contract of a new control.
"""

from .base import (
    AngleControl,
    ControlBase,
    PeriodicControl,
    TorqueControl,
    as_fourier,
    check_control_table,
    control_class,
    control_from_mapping,
    control_kinds,
    flat_control_keys,
    is_angle_control,
    is_torque_control,
    override_control,
    register_control,
)
from .feedback import Decision, Feedback, Measurement
from .periodic import Fourier, Harmonic, Hold
from .schedule import Schedule, Segment, TorqueSchedule, TorqueSegment
from .servo import SERVO_KEYS, Servo
from .shift import shift_control
from .torque import TORQUE_KEYS, FourierTorque, HarmonicTorque, TabulatedTorque

__all__ = [
    "ControlBase",
    "AngleControl",
    "PeriodicControl",
    "TorqueControl",
    "register_control",
    "control_kinds",
    "control_class",
    "control_from_mapping",
    "check_control_table",
    "flat_control_keys",
    "override_control",
    "is_angle_control",
    "is_torque_control",
    "as_fourier",
    "shift_control",
    "Harmonic",
    "Fourier",
    "Hold",
    "Segment",
    "Schedule",
    "TorqueSegment",
    "TorqueSchedule",
    "HarmonicTorque",
    "FourierTorque",
    "TabulatedTorque",
    "Servo",
    "TORQUE_KEYS",
    "SERVO_KEYS",
    "Feedback",
    "Measurement",
    "Decision",
]
