"""Mechanics of the gears (Sections 5.7.3, 5.8): contact forces, journal bearings, load allocation, rigid-body micro-motion (in the simulator's ODE: :mod:`.micromotion`), tip gaps and casing wear (:mod:`.casing`), geometry at the instantaneous centre distance (:mod:`.centre`)."""

from typing import TYPE_CHECKING

from gearmodel._exports import lazy_exports

if TYPE_CHECKING:  # the face's names, imported on first use (gearmodel._exports)
    from gearmodel.mechanics.bearings import (
        journal_velocity,
        mean_film_speed,
        ocvirk_equilibrium,
        ocvirk_load,
        short_bearing_mobility,
    )
    from gearmodel.mechanics.casing import (
        CasingProfile,
        sealing_angle,
        section_positions,
    )
    from gearmodel.mechanics.centre import CentreBlend, centre_distances, stack_networks
    from gearmodel.mechanics.contact import (
        DEFAULT_SINGLE_STIFFNESS,
        ContactForce,
        ContactLines,
        contact_force,
        contact_lines,
        correction_force,
        correction_loads,
        working_geometry,
    )
    from gearmodel.mechanics.gear_loads import (
        BEARINGS,
        GearLoads,
        cchgp_contact_geometry,
        mechanics_summary,
        mesh_delta_pair,
        pressure_vector,
        unit_contact,
    )
    from gearmodel.mechanics.loads import (
        bearing_loads,
        bearing_span,
        eccentric_position,
        rigid_body_motion,
    )
    from gearmodel.mechanics.micromotion import (
        JOURNAL_STATES,
        MechanicsSettings,
        MicroMotion,
    )

__getattr__, __dir__, __all__ = lazy_exports(__name__, __file__)
