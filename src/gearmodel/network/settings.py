"""Leakage and port settings of the lumped network (Tables 6 and 8): gap heights, eccentric
gears, journal drains, port and circuit volumes and areas."""


from __future__ import annotations

from dataclasses import dataclass

from gearmodel.errors import InputError


@dataclass(frozen=True)
class LeakageSettings:
    """Leakage gaps (Tables 6 and 8) [m].

    Attributes
    ----------
    enabled : bool
        False removes RL, LL and DL (the FG/CL/VL openings stay: they are geometry).
    radial_clearance : float, optional
        Nominal tip clearance; default casing radius minus tip radius of the table.
    lateral_gap : float
        Lateral gap height on each side (Table 11, condition C2: 20 um).
    shaft_radius : float, optional
        Journal radius for the drain length ``r_r - r_shaft``; default ``0.6 r_r`` (not
        printed for the reference pumps).
    eccentricity1, eccentricity2 : tuple of float
        Displacement ``(dx, dy)`` [m] of gear 1 / gear 2 in the casing (Figure 109; negative
        ``dy`` is towards the inlet).
    journal_drain : bool
        Include DL.
    couette : bool
        Include the moving-wall (Couette) term of RL and LL.
    radial_law : {"outline", "table6"}
        The radial tip-gap law: ``"outline"`` (default) the lubrication integral over the
        tooth's real outline with entrance and exit losses
        (:mod:`gearmodel.hydraulics.tip_gap`), valid from a wide land to a pointed or rounded
        tip; ``"table6"`` the dissertation's flat-land law of Table 6 (and Table 8's modified
        orifice for rounded tips), which diverges as the land width goes to zero.
    tip_loss : float
        Entrance plus exit loss coefficient of the tip channel (``"outline"`` law), >= 0.
    """

    enabled: bool = True
    radial_clearance: float | None = None
    lateral_gap: float = 20e-6
    shaft_radius: float | None = None
    eccentricity1: tuple = (0.0, 0.0)
    eccentricity2: tuple = (0.0, 0.0)
    journal_drain: bool = True
    couette: bool = True
    radial_law: str = "outline"
    tip_loss: float = 1.5

    def __post_init__(self):
        if self.radial_law not in ("outline", "table6"):
            raise InputError(f"leakage.radial_law = {self.radial_law!r}: allowed 'outline' or "
                             "'table6'")
        if not 0.0 <= self.tip_loss <= 10.0:
            raise InputError(f"leakage.tip_loss = {self.tip_loss}: allowed 0 .. 10")
        if self.radial_clearance is not None and not self.radial_clearance > 0.0:
            raise InputError(f"leakage.radial_clearance = {self.radial_clearance}: allowed > 0 m")
        if not self.lateral_gap >= 0.0:
            raise InputError(f"leakage.lateral_gap = {self.lateral_gap}: allowed >= 0 m")
        if self.shaft_radius is not None and not self.shaft_radius > 0.0:
            raise InputError(f"leakage.shaft_radius = {self.shaft_radius}: allowed > 0 m")

    def shaft(self, root_radius):
        """The shaft radius [m] of a pump of root radius ``root_radius``: the given one or
        ``0.6 r_r``."""
        return self.shaft_radius if self.shaft_radius is not None else 0.6 * root_radius


@dataclass(frozen=True)
class PortSettings:
    """Port and circuit volumes [m^3] and areas [m^2]; ``None`` picks a default from the table.

    Defaults: port volumes of twice the displacement each; port orifice areas of one radial
    tooth-space opening (``(r_a - r_r) H``) times four; delivery line of ten displacements.
    """

    inlet_volume: float | None = None
    outlet_volume: float | None = None
    inlet_area: float | None = None
    outlet_area: float | None = None
    line_volume: float | None = None

    def resolved(self, table):
        disp = table.displacement
        area = 4.0 * (table.outer_radius - table.root_radius) * table.width
        vals = dict(inlet_volume=self.inlet_volume or 2.0 * disp,
                    outlet_volume=self.outlet_volume or 2.0 * disp,
                    inlet_area=self.inlet_area or area, outlet_area=self.outlet_area or area,
                    line_volume=self.line_volume or 10.0 * disp)
        for k, v in vals.items():
            if not v > 0.0:
                raise InputError(f"ports.{k} = {v}: allowed > 0")
        return vals
