"""The search of Section 8.1.3: Sobol feasibility search, island seeding, NSGA-II islands, MCDM
and Pareto fronts."""
