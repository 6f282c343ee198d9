"""Planning a manoeuvre: gait primitives and the planner of ``rollerracer plan`` (issue 20).

:mod:`~rollerracer.planning.primitives` gives the rigid motion of one period of a gait and of
a coast in closed form; :mod:`~rollerracer.planning.planner` searches sequences of them and
refines the best on the full model (docs/planning.md).
"""
