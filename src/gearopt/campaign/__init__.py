"""Campaign runs: the runner, the run store, evaluation records, execution backends, progress
and atomic writes."""
