"""gearopt: optimisation campaigns over :mod:`gearmodel` designs (Section 8.1.3).

Pipeline: :mod:`gearopt.problem` (pymoo problem per tooth count) -> :mod:`gearopt.sobol`
(feasibility search) -> :mod:`gearopt.seeding` -> NSGA-II (:mod:`gearopt.optimize`) ->
:mod:`gearopt.mcdm` -> :mod:`gearopt.campaign` / :mod:`gearopt.runner` (YAML campaigns, run
folders) -> :mod:`gearopt.report`. :mod:`gearopt.api` is the Python entry point.
"""

__version__ = "0.1.0"

from .api import evaluate_design, evaluate_designs, load_campaign, load_design, run_campaign  # noqa: E402

__all__ = ["evaluate_design", "evaluate_designs", "load_campaign", "load_design", "run_campaign"]
