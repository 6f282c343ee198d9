"""Analysis of the Roller Racer over all time: period map, asymptotics, planar motion."""

from .period_map import PeriodMap, period_map

__all__ = ["PeriodMap", "period_map"]
