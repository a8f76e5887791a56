"""The choices of ``gearopt profile`` (:mod:`gearopt.services.profile`): outline generators,
parts, file types and the cutter positions of the cutting generator."""

from __future__ import annotations

from gearopt.inputs.limits import MAX_STEPS

__all__ = ["DEFAULT_STEPS", "EXTENSIONS", "GENERATORS", "MAX_STEPS", "MIN_STEPS", "PARTS"]

#: analytic involute and fillet, or virtual cutting by the rack cutter
GENERATORS = ("analytic", "cutting")
#: the whole gear (closed outline) or one tooth (open, half pitch to half pitch)
PARTS = ("gear", "tooth")
EXTENSIONS = (".csv", ".dxf")
#: cutter positions of the cutting generator (at most :data:`MAX_STEPS`, simulate's limit)
MIN_STEPS = 10
DEFAULT_STEPS = 400
