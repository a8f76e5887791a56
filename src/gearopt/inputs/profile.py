"""The choices of ``gearopt profile`` (:mod:`gearopt.services.profile`): outline generators,
parts, file types and the cutter positions of the cutting generator."""

from __future__ import annotations

__all__ = ["DEFAULT_STEPS", "EXTENSIONS", "GENERATORS", "MIN_STEPS", "PARTS"]

#: analytic involute and fillet, or virtual cutting by the rack cutter
GENERATORS = ("analytic", "cutting")
#: the whole gear (closed outline) or one tooth (open, half pitch to half pitch)
PARTS = ("gear", "tooth")
EXTENSIONS = (".csv", ".dxf")
#: cutter positions of the cutting generator
MIN_STEPS = 10
DEFAULT_STEPS = 400
