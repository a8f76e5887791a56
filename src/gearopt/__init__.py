"""gearopt: optimisation campaigns over :mod:`gearmodel` designs (Section 8.1.3).

Pipeline: :mod:`gearopt.problem` (pymoo problem per tooth count) -> :mod:`gearopt.sobol`
(feasibility search) -> :mod:`gearopt.seeding` -> NSGA-II islands (:mod:`gearopt.optimize`)
-> :mod:`gearopt.mcdm` -> :mod:`gearopt.campaign` / :mod:`gearopt.runner` (YAML campaigns,
run folders) -> :mod:`gearopt.report`. :mod:`gearopt.api` is the Python entry point; its
names are re-exported here lazily so that the command line starts fast.
"""

__version__ = "0.1.0"

__all__ = ["evaluate_design", "evaluate_designs", "load_campaign", "load_design", "run_campaign",
           "build_report"]


def __getattr__(name):
    if name in __all__ or name == "api":
        import importlib

        api = importlib.import_module("gearopt.api")
        return api if name == "api" else getattr(api, name)
    raise AttributeError(f"module 'gearopt' has no attribute {name!r}")
