"""Input files at the unit edge: design, campaign and simulation schemas, SI resolution, batches."""
