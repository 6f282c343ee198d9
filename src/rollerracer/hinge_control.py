"""Hinge torque controls (kept for older imports: they live in :mod:`rollerracer.controls`)."""

from __future__ import annotations

from .controls import (
    SERVO_KEYS,
    TORQUE_KEYS,
    FourierTorque,
    HarmonicTorque,
    Servo,
    TabulatedTorque,
    TorqueControl,
    flat_control_keys,
    is_torque_control,
    override_control,
)
from .controls import control_from_mapping as any_control_from_mapping

__all__ = [
    "TorqueControl",
    "HarmonicTorque",
    "FourierTorque",
    "TabulatedTorque",
    "Servo",
    "TORQUE_KEYS",
    "SERVO_KEYS",
    "any_control_from_mapping",
    "is_torque_control",
    "flat_control_keys",
    "override_control",
]
