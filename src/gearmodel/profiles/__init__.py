"""Gear profiles (Chapter 2): the asymmetric rack-cutter involute with fillets and undercut,
the cosine rack, the involute/circular-arc (CCHGP) and Roots profiles, outlines and virtual cutting."""

from typing import TYPE_CHECKING

from gearmodel._exports import lazy_exports

if TYPE_CHECKING:  # the face's names, imported on first use (gearmodel._exports)
    from gearmodel.profiles.cchgp import (
        base_pitch,
        contact_distance,
        displacement,
        flow_extrema,
        flow_fluctuation,
        helix_angle_for_contact_ratio,
        helix_contact_ratio,
        helix_rotation,
        involute_roll_limits,
        kinematic_flow,
        minimum_helix_angle,
        profile_contact_ratio,
        root_arc_points,
        tip_arc_points,
    )
    from gearmodel.profiles.cosine import (
        beta_lower_bound,
        beta_upper_bound,
        contact_distance_sq,
        contact_parameters,
        contact_ratio_condition,
        equivalent_pressure_angle,
        flow_over_pitch,
        flow_peak_to_peak,
        flow_statistics_quadrature,
        gear_points,
        gear_rotation,
        handover_parameter,
        is_admissible,
        meshing_curve,
        meshing_curve_curvature_radius,
        nearest_contact_distance,
        non_uniformity,
        pressure_angle,
        profile_complex,
        profile_curvature_radius,
        profile_points,
        rack_points,
        rack_position,
        singularity_margin,
        tip_curvature_radius,
        tip_parameter,
        tooth_points,
    )
    from gearmodel.profiles.cutting import (
        RACK_PITCH,
        CutGear,
        cut_gear,
        cut_involute_gear,
        generating_range,
        helical_sections,
        involute_deviation,
        profile_deviation,
        thickness_angle,
        undercut_radius_from_cut,
    )
    from gearmodel.profiles.fillet import (
        fillet_points,
        fillet_polar,
        generated_point_polar,
    )
    from gearmodel.profiles.involute import (
        addendum_radius,
        inv,
        inv_of_radius,
        involute_base_angle,
        involute_polar_angle,
        tooth_thickness_angle,
    )
    from gearmodel.profiles.outline import (
        interlock_phase,
        mesh_phase,
        overlap_area,
        pair_outline,
    )
    from gearmodel.profiles.planar import repeat_teeth, rotate, rotation_matrix
    from gearmodel.profiles.rack import (
        cutter_outline,
        fillet_center,
        flank_fillet_tangent_height,
    )
    from gearmodel.profiles.roots import (
        addendum_points,
        admissible_ratio_range,
        arc_end_parameter,
        concave_convex_bound,
        cusp_onset_ratio,
        dedendum_mesh_frame,
        dedendum_points,
        dedendum_speed,
        mesh_transform,
        rotation_angle,
    )
    from gearmodel.profiles.undercut import undercut_radius

__getattr__, __dir__, __all__ = lazy_exports(__name__, __file__)
