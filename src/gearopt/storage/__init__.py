"""The bottom layer of gearopt: how results reach the disk and how tasks run.

:mod:`~gearopt.storage.atomic` (atomic writes, never-overwriting run folders),
:mod:`~gearopt.storage.store` (the run folder as a store: Parquet parts, checkpoints, the
config hash), :mod:`~gearopt.storage.records` (rows of the evaluation log),
:mod:`~gearopt.storage.execution` (loky or Dask through joblib) and
:mod:`~gearopt.storage.progress` (progress of a campaign's tasks). Nothing here imports
another gearopt sub-package but :mod:`gearopt.errors`.
"""
