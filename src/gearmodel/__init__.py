"""gearmodel: gear profiles, meshing, kinematic flow, chambers and the lumped-parameter
simulator of external gear pumps, after the dissertation shipped as the project reference
([1] in docstrings).

The sub-packages follow the pipeline: :mod:`gearmodel.profiles` -> :mod:`gearmodel.meshing`
-> :mod:`gearmodel.design` (constraints, objectives, populations of designs) ->
:mod:`gearmodel.kinematics` -> :mod:`gearmodel.chambers` (Chapter 3, the geometry table) ->
:mod:`gearmodel.fluid`, :mod:`gearmodel.hydraulics`, :mod:`gearmodel.grooves` ->
:mod:`gearmodel.network` -> :mod:`gearmodel.simulation` (Chapter 5). Shipped parameter sets
are in :mod:`gearmodel.data`; typed errors in :mod:`gearmodel.errors`.
"""

from gearmodel.design.constraints import ConstraintSettings
from gearmodel.design.evaluation import VARIABLES, InvoluteEvaluation, evaluate
from gearmodel.design.pair import GearPair, evaluate_pairs

__all__ = ["ConstraintSettings", "VARIABLES", "InvoluteEvaluation", "evaluate", "GearPair",
           "evaluate_pairs"]
__version__ = "0.1.0"
