"""What a simulation is run on: the pump, the conditions it runs in and the physics options.

:func:`gearmodel.simulation.solver.simulate` takes them as
``simulate(pump, conditions, physics, options)``, with :class:`SimulationOptions` the solver
options; the objects only hold their inputs, which ``simulate`` checks and resolves
(defaults taken from the table, fluid names looked up).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

__all__ = ["Conditions", "Physics", "Pump"]


@dataclass(frozen=True, eq=False)
class Pump:
    """The pump: its chamber geometry and the openings and design data that go with it.

    Attributes
    ----------
    table : GeometryTable
        Chamber geometry (:func:`gearmodel.chambers.table.involute_table` or ``cchgp_table``).
    grooves : dict of ndarray (n, N), optional
        Relief-groove openings ``HG1, LG1, HG2, LG2`` [m^2] on the table's grid (Eq 191).
    pair : GearPair, optional
        The design of ``table`` (needed with micro-motion: contact lines, dual-flank
        distance; and for the Reynolds films of an involute pump).
    center_tables : sequence of (GeometryTable, grooves), optional
        With micro-motion, tables of the same pump on the same grid at other centre
        distances with their groove openings (:func:`gearmodel.mechanics.centre.centre_distances`):
        the geometry then follows the journals' centre distance (blended linearly).
    vl_area : float or (float, float), optional
        CCHGP axial leakage areas [m^2] overriding the table's (Section 5.5).
    """

    table: Any
    grooves: Any = None
    pair: Any = None
    center_tables: Any = ()
    vl_area: Any = None


@dataclass(frozen=True)
class Conditions:
    """The operating point and the circuit the pump runs in.

    Attributes
    ----------
    operating_point : OperatingPoint
        Shaft speed and port pressures.
    circuit : {"VT", "RT"}
        Volume or restriction termination (Figure 44), case-insensitive.
    fluid : str or gearmodel.fluid.parameters.Fluid
        A named fluid of :data:`gearmodel.fluid.parameters.FLUIDS` or a fluid object.
    ports : PortSettings, optional
        Port and circuit volumes and areas; default from the table.
    """

    operating_point: Any
    circuit: str = "VT"
    fluid: Any = "iso-vg46-table11"
    ports: Any = None


@dataclass(frozen=True)
class Physics:
    """The physics options: leakage, moving gears and lateral films.

    Attributes
    ----------
    leakage : LeakageSettings, optional
        ``LeakageSettings(enabled=False)`` removes RL, LL and DL.
    mechanics : MechanicsSettings, optional
        ``micromotion=True`` integrates the four journals with the pressures
        (:mod:`gearmodel.mechanics.micromotion`; needs ``Pump.pair``); default: gears at their
        nominal centres.
    lateral : LateralSettings, optional
        ``model="reynolds"`` replaces the fixed lateral gaps (LL, DL) by the four Reynolds
        films and, with ``axial="dynamic"``, lets the gears float on them
        (:mod:`gearmodel.lubrication.films`, :mod:`gearmodel.simulation.lateral`); needs
        ``Pump.pair`` for an involute pump. The result then has ``lateral``
        (:func:`gearmodel.simulation.lateral.lateral_samples`) and the summary block
        ``metrics["lateral"]``.
    """

    leakage: Any = None
    mechanics: Any = None
    lateral: Any = None
