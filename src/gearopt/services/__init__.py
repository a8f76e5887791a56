"""Workflows shared by the API and the CLI: chamber geometry, simulation, profile export."""
