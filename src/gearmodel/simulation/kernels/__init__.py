"""Compiled inner loops of the lumped simulator (numba).

The model stays :class:`gearmodel.simulation.model._Model`: these kernels are the scalar
loops of its named relations (the fluid table, the orifice and gap laws, the network's
angle tables, the node balances) fused into one right-hand side and one sparse Jacobian, so
that a call costs microseconds instead of the numpy overhead of some sixty operations on short
arrays. :class:`CompiledModel` wraps a built model (fixed gears or micro-motion on a rigid
casing, the static fluid model, the network's fixed lateral gaps or the lateral films on gears
held axially, whose film step's flow maps it loads); :func:`supported` says whether a model can
take it (casing wear or profile, floating gears and the dynamic cavitation model run the numpy
model).

numba (BSD-2, wheels for every platform, no compiler at install) compiles them at first use
and caches the machine code beside the sources (``cache=True``), so later processes load it.
"""

from gearmodel.simulation.kernels.compiled import CompiledModel, supported

__all__ = ["CompiledModel", "supported"]
