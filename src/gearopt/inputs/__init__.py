"""Input files and options at the unit edge: design, campaign (kinematic and groove), batch,
simulation and profile inputs, their schemas and their SI resolution."""
