"""Upper bounds shared by several inputs, kept in one place so that every command refuses the
same value with the same range (and light: the command-line parser imports it)."""

from __future__ import annotations

__all__ = ["MAX_STEPS"]

#: the most angular steps per revolution (``geometry.steps``; ``--steps`` of simulate, map,
#: verify and geometry) and cutter positions (``profile --generator cutting --steps``): the
#: memory of the chamber model and of the gear generator grows with them
MAX_STEPS = 100000
