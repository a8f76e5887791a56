"""gearopt: optimisation campaigns over :mod:`gearmodel` designs (Section 8.1.3 of [1]).

Layers, bottom to top: :mod:`gearopt.storage` (atomic writes, run store, records, loky/Dask
execution, progress) -> :mod:`gearopt.problems` (one pymoo problem per tooth count) ->
:mod:`gearopt.search` (Sobol feasibility search, island seeding, NSGA-II islands, MCDM, Pareto
fronts) -> :mod:`gearopt.inputs` (campaign, design and simulation files) ->
:mod:`gearopt.reports` -> :mod:`gearopt.services` (the workflows shared by the API and the
CLI) -> :mod:`gearopt.campaign` (the campaign drivers) -> :mod:`gearopt.api` (the Python entry
point; its names are re-exported here lazily so that the command line starts fast) ->
:mod:`gearopt.cli`.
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
