"""Analysis of the Roller Racer over all time: period map, asymptotics, planar motion."""

from .frictionless import FrictionlessAnalysis, P_closed_form, discriminant, frictionless
from .grid import GridResult, grid_quantities
from .period_map import PeriodMap, period_map
from .planar import (
    PeriodicMotion,
    TurningLaw,
    asymptotic_circle_centre,
    period_displacements,
    periodic_motion,
    predict_turn_times,
    turn_times,
    turn_times_from_positions,
    turning_law,
)
from .summary import AnalysisResult, analyze
from .viscous import ViscousAnalysis, viscous

__all__ = [
    "PeriodMap",
    "period_map",
    "FrictionlessAnalysis",
    "frictionless",
    "P_closed_form",
    "discriminant",
    "ViscousAnalysis",
    "viscous",
    "PeriodicMotion",
    "periodic_motion",
    "asymptotic_circle_centre",
    "period_displacements",
    "turn_times",
    "turn_times_from_positions",
    "predict_turn_times",
    "TurningLaw",
    "turning_law",
    "AnalysisResult",
    "analyze",
    "GridResult",
    "grid_quantities",
]
