"""Upper bounds shared by several inputs, kept in one place so that every command refuses the
same value with the same range (and light: the command-line parser imports it)."""

from __future__ import annotations

__all__ = ["MAX_MAP_POINTS", "MAX_STEPS", "SECONDS_PER_REVOLUTION"]

#: the most angular steps per revolution (``geometry.steps``; ``--steps`` of simulate, map,
#: verify and geometry) and cutter positions (``profile --generator cutting --steps``): the
#: memory of the chamber model and of the gear generator grows with them
MAX_STEPS = 100000

#: the most points of an operating map (``gearopt map``, ``api.map_design``) unless asked for
#: more (``--max-points N``): every point is a whole simulation (3 to 40 revolutions of one to
#: a few seconds each on one core), so 400 points are already hours on two cores
MAX_MAP_POINTS = 400

#: seconds per revolution of one simulation on one core (the compiled simulator at the
#: default grid: 0.6 to 2.3 s for the shipped designs, fixed gears), and the factor of the
#: sub-models that cost more (README: micro-motion 2-4x, the lateral films 4-7x); the numpy
#: model (a casing profile or wear, floating gears, dynamic cavitation) about 20x
SECONDS_PER_REVOLUTION = {"fixed": 2.0, "micromotion": 4.0, "reynolds": 5.0, "numpy": 20.0}
