"""The campaign drivers, above the services: the kinematic campaign's runner (Sobol search,
NSGA-II islands, MCDM, run folder and report) and the groove campaign (relief grooves
optimised by the simulator, Section 8.3) with its outputs."""
