"""Workflows shared by the API and the CLI: the chamber geometry, a simulation and its folder,
the ripple-source model (its linearized circuit, the simulations beside it, the impedance study),
profile export, operating maps, simulated checks of a campaign's picks, one groove candidate
and the curves a campaign report draws."""
