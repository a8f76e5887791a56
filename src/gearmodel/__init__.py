"""gearmodel: gear profiles, meshing, kinematic flow, chambers and the lumped-parameter
simulator of external gear pumps, after the dissertation shipped as the project reference
([1] in docstrings: X. Zhao, *Kinematic Analysis, Numerical Modeling, and Design Optimization
of Helical External Gear Machines*, PhD dissertation, Purdue University, 2018).

The sub-packages are layers, bottom to top, each importing only those before it:
:mod:`~gearmodel.profiles`, :mod:`~gearmodel.meshing`, :mod:`~gearmodel.kinematics`,
:mod:`~gearmodel.design` (constraints, objectives, populations of designs),
:mod:`~gearmodel.grooves`, :mod:`~gearmodel.hydraulics`, :mod:`~gearmodel.chambers` (Chapter 3,
the geometry table), :mod:`~gearmodel.fluid`, :mod:`~gearmodel.network`,
:mod:`~gearmodel.mechanics`, :mod:`~gearmodel.lubrication`, :mod:`~gearmodel.ripple` (Chapter
7), :mod:`~gearmodel.simulation` (Chapter 5) and :mod:`~gearmodel.data` (the shipped designs and
groove layouts). Typed errors are in :mod:`gearmodel.errors`. Every package face imports its
modules on first use (:mod:`gearmodel._exports`).
"""

from typing import TYPE_CHECKING

from gearmodel._exports import lazy_exports

if TYPE_CHECKING:
    from gearmodel.design.constraints import ConstraintSettings
    from gearmodel.design.evaluation import VARIABLES, InvoluteEvaluation, evaluate
    from gearmodel.design.pair import GearPair, evaluate_pairs

__getattr__, __dir__, __all__ = lazy_exports(__name__, __file__)
__version__ = "0.1.0"
