"""Loads on the gears over a simulated revolution (Sections 5.7.1, 5.7.3, 5.8.2, 6.1).

From the chamber pressures of a simulation and the force groups of its geometry table
(:attr:`gearmodel.chambers.table.GeometryTable.forces`), per sample: the radial-surface
pressure force and moment on each gear (Eq 213), the drive-flank contact force that carries the
driven gear's pressure torque (Eqs 225-238), the shaft torque, and the loads on the four journal
bearings (Eq 245). The gears are held at their nominal centres (fixed-gear simulator); with
micro-motion the same relations are evaluated at the instantaneous positions.

Frame: gear 1 (driver) at the origin turning clockwise, gear 2 at ``(a, 0)`` counter-clockwise,
``x`` along the line of centres from gear 1 to gear 2, ``y`` towards the outlet, ``z`` along the
axes; moments about each gear's centre at mid-face. SI units.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gearmodel.design.evaluation import evaluate
from gearmodel.mechanics.contact import contact_force, contact_lines
from gearmodel.mechanics.loads import bearing_loads
from gearmodel.meshing.contact import base_pitch, contact_ratio
from gearmodel.profiles.involute import tooth_thickness_angle

__all__ = [
    "BEARINGS",
    "GearLoads",
    "cchgp_contact_geometry",
    "gear_loads",
    "mechanics_summary",
    "mesh_delta_pair",
    "pressure_vector",
    "unit_contact",
]

#: the four journal bearings: (gear index, "bottom" | "top")
BEARINGS = {"driver_bottom": (0, 0), "driver_top": (0, 1), "driven_bottom": (1, 0),
            "driven_top": (1, 1)}


@dataclass
class GearLoads:
    """Loads per sample; arrays ``(m, 2, 3)`` are (sample, gear (driver, driven), x/y/z).

    Attributes
    ----------
    phi : ndarray (m,)
        Driver angle [rad].
    pressure_force, pressure_moment : ndarray (m, 2, 3)
        Radial-surface fluid force [N] and moment [N m] (Eqs 211-213).
    contact_force, contact_moment : ndarray (m, 2, 3)
        Drive-flank contact force and moment (Eqs 226-238).
    shaft_torque : ndarray (m,)
        Torque the shaft puts into the driver [N m] (resisting torque of the fluid on both
        gears, the driven gear's carried through the contact).
    bearing_loads : dict of ndarray (m, 2)
        ``(F_x, F_y)`` [N] each gear puts on each bearing (:data:`BEARINGS`) from the
        pressure and the drive-flank contact.
    motion : dict, optional
        With moving gears, the run's :func:`gearmodel.simulation.motion.motion_samples`
        (bearing loads with the mesh-correction and casing contacts, positions, gaps).
    """

    phi: np.ndarray
    pressure_force: np.ndarray
    pressure_moment: np.ndarray
    contact_force: np.ndarray
    contact_moment: np.ndarray
    shaft_torque: np.ndarray
    bearing_loads: dict
    motion: dict | None = None

    @property
    def force(self):
        """Total force on each gear [N] (Eq 243 without the lateral films)."""
        return self.pressure_force + self.contact_force

    @property
    def moment(self):
        """Total moment on each gear [N m]."""
        return self.pressure_moment + self.contact_moment


def pressure_vector(pressures, teeth):
    """Control-area pressures in the order of the force groups from a
    :class:`gearmodel.simulation.results.SimulationResult`'s ``pressures``: ``(m, 2N + 2)``
    (:func:`gearmodel.chambers.interfaces.control_labels`: ``V1_k``, ``V2_k``, ``in``, ``out``)
    or, with the CCHGP's lower DCs ``V3``, ``V4``, ``(m, 4N + 2)``
    (:func:`gearmodel.chambers.interfaces.cchgp_control_labels`)."""
    names = ("V1", "V2", "V3", "V4") if "V3" in pressures else ("V1", "V2")
    dcs = [np.asarray(pressures[k]) for k in names]
    if any(v.ndim != 2 or v.shape[1] != teeth for v in dcs):
        raise ValueError(f"pressures: {', '.join(names)} need one column per tooth space")
    return np.column_stack(dcs + [pressures["inlet"], pressures["outlet"]])


def periodic_linear(phi_grid, values, phi):
    """Linear interpolation of ``values`` (n, ...) given on one revolution at ``phi``."""
    n = len(phi_grid)
    h = 2.0 * np.pi / n
    s = np.mod(np.asarray(phi, dtype=float) - phi_grid[0], 2.0 * np.pi) / h
    i = np.floor(s).astype(int) % n
    w = (s - np.floor(s)).reshape((-1,) + (1,) * (values.ndim - 1))
    return (1.0 - w) * values[i] + w * values[(i + 1) % n]


def gear_loads(table, phi, pressures, pair, journal_length=None):
    """Loads on both gears at the samples ``phi`` of a simulation.

    Parameters
    ----------
    table : GeometryTable
        With ``forces`` (involute pumps, CCHGP).
    phi : array_like (m,)
        Driver angles of the samples [rad].
    pressures : dict
        ``V1``, ``V2`` (m, N), ``inlet``, ``outlet`` (m,) [Pa].
    pair : GearPair or None
        The involute design (base radius, contact ratio at the operating centre distance);
        ``None`` for a CCHGP.
    journal_length : float, optional
        Bearing length [m] (Eq 246: the load centre is half of it from the gear face); default
        the face width.

    Returns
    -------
    GearLoads
    """
    if not table.forces:
        raise ValueError("gear_loads: the geometry table has no force groups (rebuild it)")
    phi = np.asarray(phi, dtype=float)
    p = pressure_vector(pressures, table.teeth)
    A = periodic_linear(table.phi, table.forces["A"], phi)
    IM = periodic_linear(table.phi, table.forces["IM"], phi)
    fp = np.einsum("mgcx,mc->mgx", A, p)
    mp = np.einsum("mgcx,mc->mgx", IM, p)
    H = table.width
    driven = np.maximum(-mp[:, 1, 2], 0.0)   # the fluid's torque resisting gear 2 (ccw)
    uf, um = unit_contact(table, pair, phi)
    fc, mc = uf * driven[:, None, None], um * driven[:, None, None]
    shaft = mp[:, 0, 2] + mc[:, 0, 2]   # +z components resist the clockwise driver
    ljb = 0.5 * (H if journal_length is None else journal_length)
    loads = {}
    F, M = fp + fc, mp + mc
    for g in (0, 1):
        bottom, top = bearing_loads(F[:, g].T, M[:, g].T, H, ljb, ljb)
        loads[("driver", "driven")[g] + "_bottom"] = np.column_stack(bottom)
        loads[("driver", "driven")[g] + "_top"] = np.column_stack(top)
    return GearLoads(phi, fp, mp, fc, mc, shaft, loads)


def unit_contact(table, pair, phi):
    """Drive-flank contact force and moment on both gears per newton metre of the driven
    gear's load torque, ``(m, 2, 3)`` each, at the driver angles ``phi`` and the table's centre
    distance (Eqs 223-238: the contact force is proportional to that torque while it is
    positive).

    ``pair`` is the involute design (``None`` for a CCHGP table, whose contact comes from the
    table's inputs: :func:`cchgp_contact_geometry`).
    """
    phi = np.asarray(phi, dtype=float)
    H, a = table.width, table.center_distance
    if table.family == "cchgp":
        rb, length, delta = cchgp_contact_geometry(table)
    else:
        m = table.module
        e = evaluate(pair.teeth, pair.variables()[None, :])
        rb = float(e.base_radius_drive[0]) * m
        rw = 0.5 * a / m
        cr = float(contact_ratio(rw, e.base_radius_drive[0], e.r_uc_drive[0], e.outer_radius[0],
                                 pair.alpha_d))
        length = cr * float(base_pitch(pair.alpha_d)) * m                # Eq 223
        delta = mesh_delta_pair(pair, a)
    # the chamber model's helix (gearmodel.chambers.helical): the section at z is the
    # transverse pair at phi + Theta (1/2 - z/H), the top face lagging the bottom one; the
    # contact module counts Theta positive when the driver's top face leads, hence -Theta
    lines = contact_lines(phi, delta, -table.rotation, rb, length, table.teeth, H)
    cf = contact_force(np.ones_like(phi), lines, rb, rb, a, H)
    fc = np.stack([np.column_stack(cf.force_driver), np.column_stack(cf.force_driven)], axis=1)
    mc = np.stack([np.column_stack(cf.moment_driver), np.column_stack(cf.moment_driven)], axis=1)
    return fc, mc


def cchgp_contact_geometry(table):
    """Base radius ``r_b`` [m], drive-flank contact length ``L`` [m] on the line of action and
    meshing angle ``delta`` [rad] of a CCHGP table (Section 2.2.1, Eqs 35-36).

    Notes
    -----
    In a transverse section the contact runs along the drive-flank line of action for
    ``|u| <= r`` (``r = r_b pi / (2N)`` the tip and root arc radius, Eq 35), jumps over the
    coinciding tip and root arcs to the coast flank for ``|u| <= r``, and back
    (:mod:`gearmodel.profiles.cchgp`): the drive-flank segment is ``L = 2 r = p_b / 2``
    (``CR_p = 1/2``), and the sections in coast-flank contact carry no load while the driven
    gear's load torque is positive (contact pushes only). The chamber model places a gear-2
    tooth centred in space 0 of gear 1 at ``phi = 0`` (the arcs coincide at the pitch point,
    :func:`gearmodel.chambers.cchgp.pair_geometry`), so the drive-flank contact crosses the
    pitch point a quarter pitch later, ``delta = pi / (2N)`` (checked on the outline in the
    tests: at ``phi = pi/(2N)`` gear 1 touches gear 2 at the pitch point with its outward
    normal along the drive line of action ``(sin alpha, -cos alpha)``). The centre distance is
    the pitch distance ``2R``, so the working pressure angle is the profile's ``alpha``.
    """
    z = int(table.teeth)
    rb = 0.5 * table.module * z * np.cos(float(table.inputs["pressure_angle_rad"]))
    return rb, np.pi * rb / z, 0.5 * np.pi / z


def mesh_delta_pair(pair, center_distance):
    """:func:`mesh_delta` from the design itself (driver angle [rad] at which a drive-flank
    contact crosses the pitch point on mid-face), at the operating centre distance [m]."""
    rw = 0.5 * center_distance / pair.module
    t_w = float(tooth_thickness_angle(rw, pair.teeth, pair.profile_shift, pair.alpha_d,
                                      pair.alpha_c))
    return 0.5 * (2.0 * np.pi / pair.teeth - t_w)


def mechanics_summary(loads, table, delta_p):
    """The ``mechanics`` block of ``summary.json`` (cycle means over the samples).

    ``eq262_axial_force_N`` is the analytical axial load of the driver, Eq 262:
    ``Delta p V Theta / (2 pi H)``; ``ideal_torque_Nm`` is ``Delta p V / (2 pi)`` (Eq 260).
    """
    V, H, theta = table.displacement, table.width, table.rotation
    mean = lambda x: float(np.mean(x))
    out = {
        "axial_force_driver_N": mean(loads.force[:, 0, 2]),
        "axial_force_driven_N": mean(loads.force[:, 1, 2]),
        "axial_pressure_force_driver_N": mean(loads.pressure_force[:, 0, 2]),
        "axial_contact_force_driver_N": mean(loads.contact_force[:, 0, 2]),
        "axial_pressure_force_driven_N": mean(loads.pressure_force[:, 1, 2]),
        "axial_contact_force_driven_N": mean(loads.contact_force[:, 1, 2]),
        "eq262_axial_force_N": float(delta_p * V * theta / (2.0 * np.pi * H)),
        "shaft_torque_Nm": mean(loads.shaft_torque),
        "ideal_torque_Nm": float(delta_p * V / (2.0 * np.pi)),
        "radial_force_driver_N": [mean(loads.force[:, 0, 0]), mean(loads.force[:, 0, 1])],
        "radial_force_driven_N": [mean(loads.force[:, 1, 0]), mean(loads.force[:, 1, 1])],
    }
    peak, mean_load = {}, {}
    for name, f in loads.bearing_loads.items():
        k = int(np.argmax(np.hypot(f[:, 0], f[:, 1])))
        peak[name] = [float(f[k, 0]), float(f[k, 1])]
        mean_load[name] = [mean(f[:, 0]), mean(f[:, 1])]
    out["bearing_load_max_N"] = peak
    out["bearing_load_mean_N"] = mean_load
    return out
