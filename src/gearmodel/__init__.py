"""gearmodel: gear profiles, meshing, kinematic flow and the optimisation model of external
gear pumps, after the dissertation shipped as the project reference ([1] in docstrings).

The modules follow the pipeline: :mod:`involute`, :mod:`rack`, :mod:`fillet`,
:mod:`undercut` (profile) -> :mod:`meshing`, :mod:`helical` -> :mod:`kinematic_flow` ->
:mod:`constraints`, :mod:`objectives` -> :mod:`evaluation` (populations of one tooth count)
and :mod:`pump` (pairs with module, width and centre distance).
"""

from .constraints import ConstraintSettings
from .evaluation import VARIABLES, InvoluteEvaluation, evaluate
from .pump import GearPair, evaluate_pairs

__all__ = ["ConstraintSettings", "VARIABLES", "InvoluteEvaluation", "evaluate", "GearPair",
           "evaluate_pairs"]
__version__ = "0.1.0"
