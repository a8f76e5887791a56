"""Moving gears in the lumped simulator: the four journals as states of the same ODE as the
pressures (Sections 5.7-5.8.4, Eqs 239-247, 250-252).

Sub-model of :mod:`gearmodel.simulation` chosen by ``MechanicsSettings(micromotion=True)``;
without it the gears stay at their nominal centres. Per right-hand-side call, for every column
of states:

1. the radial-surface pressure forces and moments (Eq 213) and the drive-flank contact that
   carries the driven gear's torque (Eqs 225-238) as bearing loads (Eq 245): one precomputed
   matrix per grid step times the chamber pressures (:meth:`MicroMotion.loads`);
2. the dual-flank correction springs (Eq 239, Figure 126) from the centre distance at both
   faces, and the rigid casing's contact at the tooth tips that reach it;
3. Booker's mobility (Eqs 240-242) for the velocity of each journal;
4. the tip gaps of every tooth at every axial section from the gear axis through its two
   journals (Eq 247, Figure 109), which set the radial-leakage conductances
   (:meth:`MicroMotion.conductances`).

The chamber geometry, openings and force groups follow the centre distance of the two axes at
mid-face, blended between tables built at a few centre distances
(:mod:`gearmodel.mechanics.centre`); below the dual-flank distance (the correction springs
compressed) they are the dual-flank table's.

A CCHGP (Section 2.2.1) moves the same way, with three differences: its force groups carry the
lower DCs ``V3``, ``V4`` (:func:`gearmodel.chambers.forces.cchgp_groups`); its rounded tips
leak through the modified orifices of Table 8, whose areas ``h w`` and hydraulic diameters
``2 h`` take each tip's mean sealed gap over the axial sections (:meth:`MicroMotion.orifice_gaps`);
and its chamber geometry stays at the nominal centre distance, which is the closest the gears
come (the correction springs of Eq 239 act below it), since the circular-arc profile is
conjugate at that distance only. The contact mode is read from the instantaneous
centre distance: dual flank while a correction spring is compressed, single flank otherwise. State layout: ``(x, y)`` [m] of the journals ``driver_bottom, driver_top,
driven_bottom, driven_top`` (:data:`gearmodel.mechanics.gear_loads.BEARINGS`), each relative to
its bearing centre.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gearmodel.chambers.table import tip_angles, tip_sealing
from gearmodel.errors import InputError
from gearmodel.mechanics.bearings import journal_velocity
from gearmodel.mechanics.casing import CasingProfile, sealing_angle, section_positions
from gearmodel.mechanics.centre import CentreBlend
from gearmodel.mechanics.contact import (
    DEFAULT_SINGLE_STIFFNESS,
    correction_force,
    correction_loads,
)
from gearmodel.mechanics.gear_loads import BEARINGS, unit_contact
from gearmodel.mechanics.loads import bearing_loads
from gearmodel.meshing.contact import dual_flank_pitch_radius
from gearmodel.network.leakage import tip_gap_law, tip_land

__all__ = ["JOURNAL_STATES", "MechanicsSettings", "MicroMotion"]

#: the journal states in order
JOURNAL_STATES = tuple(f"{b}_{c}" for b in BEARINGS for c in "xy")


@dataclass(frozen=True)
class MechanicsSettings:
    """Inputs of the moving-gear sub-model (SI).

    Attributes
    ----------
    micromotion : bool
        False (default) keeps the gears at their nominal centres.
    journal_radius : float, optional
        ``R`` [m]; default the leakage model's shaft radius (``0.6 r_f``).
    journal_length : float, optional
        Bearing length ``L`` [m] (Eq 246: the load acts ``L/2`` from the gear face), at most
        the face width (the bushing that holds it is no longer than the gear); default
        ``min(2 R, H)``.
    clearance : float
        Radial clearance ``C`` [m] of the four bearings (Ref 2, Ref 3: 50 um).
    mesh_stiffness : float
        Meshing stiffness per face width [N/m^2] of the dual-flank correction (Eq 239);
        default ISO 6336-1's ``c' = 14 N/(mm um)``.
    casing_stiffness : float
        Contact stiffness of a tooth tip on the rigid casing per face width [N/m^2]; default
        the same ``c'`` (the tooth's own bending compliance dominates a tip contact as it does
        a flank contact).
    sections : int
        Axial sections of the tip gaps and the casing wear (>= 20 with ``wear``).
    wear : bool
        Break-in run: the tips cut the casing instead of meeting it; the bore keeps the
        envelope of the cuts (:class:`gearmodel.mechanics.casing.CasingProfile`).
    casing : CasingProfile, optional
        A worn casing (a wear run's ``casing.npz``) to start from.
    center_distances : int
        Geometry tables over the centre distances the journals allow
        (:func:`gearmodel.mechanics.centre.centre_distances`; 2: the nearest and the farthest,
        blended linearly); 1 keeps the chamber geometry of the nominal centre distance.
    metal_contact : float
        Eccentricity ratio at which a journal counts as on its bearing wall and the run stops
        (Booker's film keeps ``e/C < 1`` exactly: within ``1e-3 C`` of the wall, 0.05 um at
        50 um, no film is left that a surface finish would carry).
    """

    micromotion: bool = False
    journal_radius: float | None = None
    journal_length: float | None = None
    clearance: float = 50e-6
    mesh_stiffness: float = DEFAULT_SINGLE_STIFFNESS
    casing_stiffness: float = DEFAULT_SINGLE_STIFFNESS
    sections: int = 20
    wear: bool = False
    casing: CasingProfile | None = None
    center_distances: int = 2
    metal_contact: float = 0.999

    def __post_init__(self):
        # the fields as the simulation file names them, with their edge units
        checks = (("journal.clearance_um", self.clearance, 1e6),
                  ("journal.radius_mm", self.journal_radius, 1e3),
                  ("journal.length_mm", self.journal_length, 1e3),
                  ("mesh_stiffness_N_per_mm_um", self.mesh_stiffness, 1e-9),
                  ("casing_stiffness_N_per_mm_um", self.casing_stiffness, 1e-9))
        for name, v, unit in checks:
            if v is not None and not (np.isfinite(v) and v > 0.0):
                raise InputError(f"mechanics.{name} = {v * unit:g}: allowed > 0")
        if not (isinstance(self.sections, (int, np.integer)) and 1 <= self.sections <= 200):
            raise InputError(f"mechanics.sections = {self.sections}: allowed an integer in "
                             "[1, 200]")
        if self.wear and self.sections < 20:
            raise InputError(f"mechanics.sections = {self.sections}: a wear run records the "
                             "casing at >= 20 axial sections (allowed [20, 200])")
        if not (isinstance(self.center_distances, (int, np.integer))
                and 1 <= self.center_distances <= 9):
            raise InputError(f"mechanics.center_distances = {self.center_distances}: allowed an "
                             "integer in [1, 9]")
        if not 0.5 <= self.metal_contact < 1.0:
            raise InputError(f"mechanics.metal_contact = {self.metal_contact}: allowed [0.5, 1)")

    def geometry(self, table, shaft_radius=None):
        """``(R, L)`` [m] resolved against the pump of ``table`` (refused when they do not fit:
        the journal inside the root circle, the bearing no longer than the face)."""
        rr, H = table.root_radius, table.width
        R = self.journal_radius or shaft_radius or 0.6 * rr
        if not R < rr:
            raise InputError(f"mechanics.journal.radius_mm = {R * 1e3:.4g}: allowed (0, "
                             f"{rr * 1e3:.4g}) mm (below the root radius)")
        L = self.journal_length or min(2.0 * R, H)
        if not L <= H * (1.0 + 1e-12):
            raise InputError(f"mechanics.journal.length_mm = {L * 1e3:.4g}: allowed (0, "
                             f"{H * 1e3:.4g}] mm (the bushing is no longer than the face width)")
        return R, L


def _lerp_weights(phi, n):
    x = np.mod(np.asarray(phi, dtype=float), 2.0 * np.pi) * (n / (2.0 * np.pi))
    i0 = np.floor(x).astype(int) % n
    return i0, (i0 + 1) % n, x - np.floor(x)


def _check_inputs(table, leakage, others):
    """Refuse a table, leakage model or set of tables the moving-gear model cannot take."""
    if table.family not in ("involute", "cchgp"):
        raise InputError("mechanics.micromotion: built for involute pumps (spur, helical) "
                         f"and the CCHGP; this table is {table.family}")
    if table.family == "cchgp" and others:
        raise InputError("mechanics.center_distances: a CCHGP keeps the chamber geometry "
                         "of its nominal centre distance (allowed 1)")
    if not table.forces:
        raise InputError("mechanics.micromotion: the geometry table has no force groups "
                         "(rebuild it with this version)")
    if any(tuple(e) != (0.0, 0.0) for e in (leakage.eccentricity1, leakage.eccentricity2)):
        raise InputError("leakage.eccentricity1_um / eccentricity2_um: not allowed with "
                         "mechanics.micromotion (the gear positions are states)")


class MicroMotion:
    """The moving-gear sub-model of one pump and operating point (module docstring).

    Parameters
    ----------
    table : GeometryTable
        Involute pump or CCHGP with force groups.
    net : Network
        Its network (the radial-leakage gaps ``RL_V1_k``, ``RL_V2_k``, or the CCHGP's tip
        orifices ``RL_V1_k_j``, ``RL_V2_k_j``, are re-evaluated).
    settings : MechanicsSettings
    pair : GearPair or None
        ``None`` for a CCHGP.
    omega : float
        Driver speed [rad/s].
    viscosity : float
        Dynamic viscosity of the bearing films [Pa s] (the fluid at the drain, inlet pressure).
    leakage : LeakageSettings
        Of the run (nominal clearance, Couette term, shaft radius).
    others : sequence of (GeometryTable, Network)
        Tables of the same pump at other centre distances (:mod:`gearmodel.mechanics.centre`):
        the chamber geometry, openings and force groups are then blended at the journals'
        centre distance; without them they are the table's.
    """

    def __init__(self, table, net, settings, pair, omega, viscosity, leakage, others=()):
        _check_inputs(table, leakage, others)
        self.cchgp = table.family == "cchgp"
        s = settings
        self.settings, self.table, self.omega, self.mu = s, table, float(omega), float(viscosity)
        nominal, nsec = self._init_dimensions(table, s, pair, leakage)
        self._init_loads(table, net, pair, others)
        self._init_tip_leakage(table, net, leakage, nominal)
        self._init_tip_sealing(table)
        self.k_mesh = s.mesh_stiffness
        self.k_sec = s.casing_stiffness * table.width / nsec
        self.rigid = not s.wear

    def _init_dimensions(self, table, s, pair, leakage):
        """Journals (``R``, ``L``, ``C``), face width, centre distance (refused below dual
        flank), tip and bore radii, the casing and the axial sections; returns the nominal
        tip clearance [m] and the number of sections."""
        self.R, self.L = s.geometry(table, leakage.shaft_radius)
        self.C = s.clearance
        H = table.width
        self.H, self.ljb, self.a = H, 0.5 * self.L, table.center_distance
        self.dual_flank = dual_flank_distance(pair, table)
        if self.a < self.dual_flank * (1.0 - 1e-9):
            raise InputError(f"geometry.center_distance_mm = {self.a * 1e3:.5g}: allowed >= the "
                             f"dual-flank distance {self.dual_flank * 1e3:.5g} mm with micro-motion")
        self.ra = table.outer_radius
        nominal = (leakage.radial_clearance if leakage.radial_clearance is not None
                   else table.casing_radius - self.ra)
        self.rc = self.ra + nominal
        self.casing = s.casing
        if self.casing is not None:
            self.casing.check(table)
        if s.wear and self.casing is None:
            self.casing = CasingProfile.new(table, s.sections)
        nsec = len(self.casing.z) if self.casing is not None else s.sections
        self.z_sec = section_positions(H, nsec)
        return nominal, nsec

    def _init_loads(self, table, net, pair, others):
        """Bearing loads (Eq 245) per unit chamber pressure and per unit driven torque of the
        table and of the ``others`` (one array over the centre distances, with their
        :class:`gearmodel.mechanics.centre.CentreBlend`)."""
        # control-area pressures from the node pressures in the force groups' order: V1_k,
        # V2_k (and the CCHGP's V3_k, V4_k), inlet, outlet
        names = ("V1", "V2", "V3", "V4") if self.cchgp else ("V1", "V2")
        self.ctrl = np.concatenate([np.arange(net.dc_slices[n].start, net.dc_slices[n].stop)
                                    for n in names] + [[0, 1]])
        # bearing loads per unit chamber pressure and per unit driven torque, per table
        self._B = self._bearing_map()
        tables = sorted([(table, net), *others], key=lambda tn: tn[0].center_distance)
        lp, tq, lc = [], [], []
        for t, _ in tables:
            if t.n_steps != table.n_steps or not t.forces:
                raise InputError("mechanics.center_distances: the tables need the same grid "
                                 "and their force groups")
            A, IM = t.forces["A"], t.forces["IM"]                     # (n, 2, C, 3)
            FM = np.concatenate([A[..., :2], IM[..., :2]], axis=-1)   # Fx, Fy, Mx, My
            lp.append(np.einsum("rk,ngck->ngrc", self._B, FM).reshape(t.n_steps, 8, -1))
            tq.append(-IM[:, 1, :, 2])                                # driven load torque
            uf, um = unit_contact(t, pair, t.phi)                     # (n, 2, 3)
            ufm = np.concatenate([uf[..., :2], um[..., :2]], axis=-1)
            lc.append(np.einsum("rk,ngk->ngr", self._B, ufm).reshape(t.n_steps, 8))
        # one array (K, n, 8 C + C + 8) so that a call interpolates them all at once
        self._nc = tq[0].shape[1]
        self._loads = np.concatenate([np.stack(lp).reshape(len(tables), table.n_steps, -1),
                                      np.stack(tq), np.stack(lc)], axis=2)
        self.blend = None
        if others:
            self.blend = CentreBlend([t.center_distance for t, _ in tables],
                                     [n for _, n in tables])

    def _init_tip_leakage(self, table, net, leakage, nominal):
        """The network's radial-leakage connections this model re-evaluates and their factors:
        the tip-gap law of the tooth's outline (:func:`gearmodel.network.leakage.tip_gap_law`),
        or Table 6's ``H / (12 L cos(beta_a))`` and the Couette term, or the CCHGP's Table 8
        orifices (``leakage.radial_law: table6``)."""
        # radial-leakage gaps (involute tips; the four upper/lower parts of every CCHGP tooth
        # with the outline law) or the rounded tips' orifices (CCHGP, Table 8), with the
        # tooth (g N + k) of each CCHGP part
        z, H = table.teeth, table.width
        self.rl = self.rl_orifices = self.rl_tooth = None
        self.h_nominal = nominal
        self.law = tip_gap_law(table, leakage)
        try:
            if self.cchgp:
                names = [f"RL_{n}_{k}_{j}" for n in ("V1", "V2") for k in range(z)
                         for j in range(4)]
                if self.law is None:
                    self.rl_orifices = np.array([net.o_names.index(n) for n in names])
                else:
                    self.rl = np.array([net.g_names.index(n) for n in names])
                self.rl_tooth = np.repeat(np.arange(2 * z), 4)
                if not nominal > 0.0:
                    raise InputError(f"leakage.radial_clearance_um = {nominal * 1e6:g}: allowed "
                                     "> 0 with mechanics.micromotion for a CCHGP")
            else:
                self.rl = np.array([[net.g_names.index(f"RL_{name}_{k}") for k in range(z)]
                                    for name in ("V1", "V2")])
        except ValueError:
            raise InputError("mechanics.micromotion: needs the radial leakage at the tips "
                             "(leakage.enabled: true; an involute design with tip lands)") from None
        tip_len, cos_b = tip_land(table)
        self.cos_b = cos_b
        self.g_factor = H / cos_b / (12.0 * tip_len) if tip_len > 0.0 else 0.0
        self.c_factor = (1.0 if leakage.couette else 0.0) * 0.5 * self.ra * H / cos_b

    def _init_tip_sealing(self, table):
        """Tip directions (for the angle-addition formulas of :meth:`state`), the axis map of
        the sections, faces and mid-face, and the sealed fraction of every tip land per grid
        step, gear, section and tooth (n, 2, s, N)."""
        z, H = table.teeth, table.width
        self.phase = table.inputs.get("gear2_phase_rad", 0.0)
        self._twist = table.rotation * (0.5 - self.z_sec / H)
        b = (2.0 * np.arange(z) + 1.0) * np.pi / z
        b = np.stack([b, b + self.phase])[:, None, None, :]      # (2, 1, 1, N)
        sign = np.array([1.0, -1.0])[:, None, None, None]        # gear 2 is turned by pi
        self._tip_trig = (np.cos(b), np.sin(b), sign * np.cos(b), sign * np.sin(b))
        self._z_all = np.concatenate([self.z_sec, [0.0, H, 0.5 * H]])
        self._E_all = self._axis_map(self._z_all)
        # sealed fraction of every tip land per grid step, gear, section (n, 2, s, N)
        th1, th2 = tip_angles(table.phi[:, None] + self._twist, z, self.phase)
        seal = np.stack([tip_sealing(sealing_angle(th, g), table.tip_half_angle,
                                     table.opening_angle) for g, th in enumerate((th1, th2))],
                        axis=1)
        self._seal = np.where(seal > 1e-9, seal, 0.0)

    # ------------------------------------------------------------------------------------
    def _bearing_map(self):
        """The 4 x 4 matrix of Eq 245 (:func:`gearmodel.mechanics.loads.bearing_loads`):
        bottom x, y and top x, y loads of one gear from its ``(F_x, F_y, M_x, M_y)``."""
        cols = []
        for k in range(4):
            e = np.zeros(4)
            e[k] = 1.0
            bottom, top = bearing_loads((e[0], e[1], 0.0), (e[2], e[3], 0.0), self.H, self.ljb,
                                        self.ljb)
            cols.append([bottom[0], bottom[1], top[0], top[1]])
        return np.array(cols, dtype=float).T

    def _bearing_rows(self, F, M):
        """Bearing loads (4 rows: bottom x, y, top x, y) of forces ``F`` and moments ``M``
        (sequences of at least two components) on one gear (Eq 245)."""
        return self._B @ np.stack([F[0], F[1], M[0], M[1]])

    def axes(self, J, z):
        """Axis offsets ``(x, y)`` of both gears at axial positions ``z`` (1-D): arrays of
        shape ``(2, m, len(z))`` from journal states ``J`` (8, m): the straight axis through
        the two journals (:func:`gearmodel.mechanics.loads.eccentric_position`)."""
        z = np.atleast_1d(np.asarray(z, dtype=float))
        J = np.asarray(J, dtype=float)
        E = self._axis_map(z) if z is not self._z_all else self._E_all
        XY = (E @ J.reshape(8, -1)).reshape(2, 2, len(z), -1)    # (x|y, gear, z, m)
        return XY[0].transpose(0, 2, 1), XY[1].transpose(0, 2, 1)

    def _axis_map(self, z):
        """The linear map (2 x 2 x len(z), 8) from the journal states to the axis offsets
        ``x, y`` of both gears at ``z``: ``(1 - t) e_bottom + t e_top`` with ``t`` the
        position between the journals."""
        t = (z + self.ljb) / (self.H + 2.0 * self.ljb)            # 0 at the bottom journal
        E = np.zeros((2, 2, len(z), 8))
        for c in (0, 1):
            for g in (0, 1):
                E[c, g, :, 4 * g + c] = 1.0 - t
                E[c, g, :, 4 * g + 2 + c] = t
        return E.reshape(-1, 8)

    def geometry(self, phi, st):
        """The network's angle tables at the centre distance of the state ``st``
        (:meth:`state`; ``Network.at`` blended, :class:`gearmodel.mechanics.centre.CentreBlend`)
        and ``dV/da`` (m, S) inside the tables' range (zero outside), for
        :meth:`volume_rate`."""
        return self.blend.at(phi, st["distance"][:, 2], st["blend"])

    def mid_distance(self, J):
        """Centre distance [m] at mid-face (m,) of journal states ``J`` (8, m): the one
        :meth:`geometry` blends the tables at (``state(...)["distance"][:, 2]`` without the
        tip gaps)."""
        X, Y = self.axes(J, [0.5 * self.H])                     # (2, m, 1)
        return np.hypot(self.a + X[1, :, 0] - X[0, :, 0], Y[1, :, 0] - Y[0, :, 0])

    def volume_rate(self, geo, dvda, st, J_rate):
        """``geo`` with the volume rates [m^3/rad] of the centre distance's motion added:
        ``dV/da da/dt / omega`` with ``da/dt`` from the journal rates ``J_rate`` (8, m)."""
        vx, vy = self.axes(J_rate, [0.5 * self.H])
        dx, dy, a = st["dx"][:, 2], st["dy"][:, 2], st["distance"][:, 2]
        a_rate = (dx * (vx[1, :, 0] - vx[0, :, 0]) + dy * (vy[1, :, 0] - vy[0, :, 0])) / a
        geo = list(geo)
        geo[1] = geo[1] + dvda * (a_rate / self.omega)[:, None]
        return tuple(geo)

    def state(self, phi, J, angles=False):
        """Tip gaps and everything else that depends on the positions only, for journal
        states ``J`` (8, m) at driver angles ``phi`` (m,); ``angles`` adds the tips' pump
        angles ``theta`` (two arrays (m, s, N)) for the outputs.

        The tip directions come from the section angles by the angle-addition formulas
        (:func:`gearmodel.chambers.table.tip_angles`: ``theta1 = -(phi_z + b_k)``,
        ``theta2 = pi + phi_z + phase + b_k`` with ``b_k = (2 k + 1) pi / N``), the sealed
        fractions by linear interpolation of their grid values (exact on the grid).

        The gap of a tip is ``R_c + w(theta_c) - |e + r_a n(theta)|``: the radial distance at
        the bore centre from the tip point to the (worn) bore, positive a clearance, negative
        the depth a tip would cut into a rigid casing. Exact for a circular bore; to first
        order the ``c - e . n`` of Figure 109 (:func:`gearmodel.hydraulics.openings.radial_tip_gap`
        measures along the gear's ray and clips at 0; the two differ by ``|e_t|^2 / (2 r_a)``,
        0.07 um at 50 um).
        """
        J = np.asarray(J, dtype=float)
        phi = np.broadcast_to(np.asarray(phi, dtype=float), J.shape[1:])
        ns = len(self.z_sec)
        # the axes at the sections, the two faces and mid-face in one linear map
        X, Y = self.axes(J, self._z_all)                         # (2, m, s + 3)
        ax, ay = X[..., :ns], Y[..., :ns]
        a = phi[:, None] + self._twist                           # (m, s) section angles
        ca, sa = np.cos(a)[None, ..., None], np.sin(a)[None, ..., None]
        Cb, Sb, Cc, Sc = self._tip_trig                          # (2, 1, 1, N) each
        cos = ca * Cc - sa * Sc                                  # (2, m, s, N)
        sin = -(sa * Cb + ca * Sb)
        px = ax[..., None] + self.ra * cos
        py = ay[..., None] + self.ra * sin
        r = np.sqrt(px * px + py * py)
        gap = self.rc - r
        bore = None
        if self.casing is not None:
            bore = np.arctan2(py, px)
            sec = np.arange(ns)[None, :, None]
            gap = gap + np.stack([self.casing.depth_at(g, bore[g], sec) for g in (0, 1)])
        dx = self.a + X[1, :, ns:] - X[0, :, ns:]                # (m, 3): bottom, top, mid
        dy = Y[1, :, ns:] - Y[0, :, ns:]
        i0, i1, w = _lerp_weights(phi, self.table.n_steps)
        w = w[:, None, None, None]
        seal = (self._seal[i0] * (1.0 - w) + self._seal[i1] * w).transpose(1, 0, 2, 3)
        seal = np.where(seal > 1e-9, seal, 0.0)      # no round-off slivers of a sealed land
        dist = np.hypot(dx, dy)
        st = {"phi": phi, "J": J, "gap": gap, "bore": bore, "seal": seal,
              "direction": (px / r, py / r), "dx": dx, "dy": dy, "distance": dist,
              "blend": self.blend.weights(dist[:, 2]) if self.blend is not None else None}
        if angles:
            st["theta"] = tip_angles(a, self.table.teeth, self.phase)
        return st

    def conductances(self, st, G=None, Cou=None):
        """Radial-leakage conductances [m^4], Couette flows per rad/s [m^3] and inertia
        factors [m^2] (``None`` for Table 6's laminar law) of the gaps ``self.rl``, shape
        (m, 2 N) (CCHGP: (m, 8 N)).

        Involute tips: the gap of every axial section with ``w_s`` the tip's sealed fraction
        in section ``s``: ``H / cos(beta_a) mean_s(w_s G(h_s))`` and ``u H mean_s(w_s H_c(h_s))
        / 2`` with the tooth's tip-gap law (:class:`gearmodel.hydraulics.tip_gap.TipGapLaw`:
        ``G``, ``H_c`` per unit width), the inertia factor at the tip's mean sealed gap; Table 6
        (``radial_law: table6``): ``H / (12 L_tip cos(beta_a)) mean_s(w_s h_s^3)`` (Eq 180 with
        the gap of every section). CCHGP tips: the network's values ``G``, ``Cou`` of the
        nominal centres (which carry the upper/lower split of every tooth) scaled by the law's
        ratio at the tip's mean sealed gap to that at the nominal clearance. A tip on a rigid
        casing (``h <= 0``) seals."""
        h = np.maximum(st["gap"], 0.0)                          # (2, m, s, N)
        w = st["seal"]
        m = h.shape[1]

        def flat(a):                                            # (2, m, N) -> (m, 2 N)
            return a.transpose(1, 0, 2).reshape(m, -1)

        if self.law is None:
            Gs = self.g_factor * np.mean(w * h ** 3, axis=2)     # (2, m, N)
            Cu = self.c_factor * np.mean(w * h, axis=2)
            return flat(Gs), flat(Cu), None
        ws = np.sum(w, axis=2)
        he = np.where(ws > 0.0, np.sum(w * h, axis=2) / np.where(ws > 0.0, ws, 1.0),
                      self.h_nominal)                           # (2, m, N) mean sealed gap
        if self.cchgp:
            g1, c1, X = self.law.coefficients(flat(he)[:, self.rl_tooth])
            g0, c0, _ = self.law.coefficients(self.h_nominal)
            return G * (g1 / g0), Cou * (c1 / c0), X
        _, _, X = self.law.coefficients(he)
        gu, hc, _ = self.law.coefficients(h)
        Gs = (self.H / self.cos_b) * np.mean(w * gu, axis=2)
        Cu = (self.c_factor * self.cos_b) * np.mean(w * hc, axis=2)   # u H / 2 per rad/s
        return flat(Gs), flat(Cu), flat(X)

    def orifice_gaps(self, st):
        """CCHGP tip orifices: the factor on the network's orifice areas and the hydraulic
        diameters [m] of ``self.rl_orifices``, shape (m, 8 N) each.

        A tip's gap is its mean over the sealed sections, ``h = sum_s(w_s h_s) / sum_s(w_s)``
        (the nominal clearance where no section seals); the orifice of Table 8 is ``h`` times
        its sealed width, which the network holds for the nominal clearance ``h_0``, so its
        area scales by ``h / h_0`` and its hydraulic diameter is ``2 h`` (the network's at
        ``h = h_0``: a centred gear leaks exactly as the fixed one). A tip on a rigid casing
        (``h <= 0``) seals."""
        h = np.maximum(st["gap"], 0.0)                          # (2, m, s, N)
        w = st["seal"]
        ws = np.sum(w, axis=2)
        he = np.where(ws > 0.0, np.sum(w * h, axis=2) / np.where(ws > 0.0, ws, 1.0),
                      self.h_nominal)                           # (2, m, N)
        m = he.shape[1]
        he = he.transpose(1, 0, 2).reshape(m, -1)[:, self.rl_tooth]
        return he / self.h_nominal, 2.0 * he

    def loads(self, st, P):
        """Bearing loads (8, m) [N] by part: ``pressure``, ``contact``, ``correction``,
        ``casing``, and the quantities the outputs report (centre distances, spring forces,
        casing contact force per gear)."""
        phi = st["phi"]
        i0, i1, w = _lerp_weights(phi, self.table.n_steps)
        p = np.asarray(P, dtype=float)[self.ctrl]                # (C, m)
        wp = w[:, None]
        L = self._loads[:, i0] * (1.0 - wp) + self._loads[:, i1] * wp     # (K, m, .)
        L = self.blend.matrices(L, st["blend"]) if self.blend is not None else L[0]
        C = self._nc
        Lp, Tq, Lc = L[:, :8 * C].reshape(-1, 8, C), L[:, 8 * C:9 * C], L[:, 9 * C:]
        press = np.einsum("mbc,cm->bm", Lp, p)
        T = np.maximum(np.einsum("mc,cm->m", Tq, p), 0.0)
        contact = Lc.T * T
        # dual-flank correction springs at both faces (Eq 239, Figure 126)
        dist = st["distance"][:, :2]                             # (m, 2): bottom, top
        fb, ft = correction_force(dist[:, 1], dist[:, 0], self.dual_flank, self.k_mesh, self.H)[::-1]
        mid = st["distance"][:, 2]
        nx, ny = st["dx"][:, 2] / mid, st["dy"][:, 2] / mid
        f1, m1, _, _ = correction_loads(ft, fb, nx, ny, self.H)
        rows = self._bearing_rows(f1, m1)           # the driven gear's are their negatives
        corr = np.concatenate([rows, -rows])
        out = {"pressure": press, "contact": contact, "correction": corr,
               "center_distance": dist, "correction_force": np.stack([fb, ft], axis=1),
               "driven_torque": T}
        if self.rigid and np.any(st["gap"] < 0.0):
            cut = np.maximum(-st["gap"], 0.0) * st["seal"]        # (2, m, s, N)
            f = -self.k_sec * cut
            cb, sb = st["direction"]
            fx, fy = np.sum(f * cb, axis=3), np.sum(f * sb, axis=3)   # (2, m, s)
            zc = self.z_sec - 0.5 * self.H
            Fx, Fy = fx.sum(axis=2), fy.sum(axis=2)                  # (2, m)
            Mx, My = -(fy * zc).sum(axis=2), (fx * zc).sum(axis=2)
            out["casing"] = np.einsum("rk,kgm->grm", self._B,
                                      np.stack([Fx, Fy, Mx, My])).reshape(8, -1)
            out["casing_force"] = np.hypot(Fx, Fy).T
        else:
            out["casing"] = np.zeros_like(press)
            out["casing_force"] = np.zeros((len(phi), 2))
        out["total"] = press + contact + corr + out["casing"]
        return out

    def rates(self, st, P):
        """Journal velocities (8, m) [m/s] (Eqs 240-242) under the loads of :meth:`loads`."""
        J = st["J"]
        load = self.loads(st, P)["total"]
        w = np.repeat(np.array([-self.omega, self.omega]), 2)[:, None]   # gear 1 clockwise
        vx, vy = journal_velocity(J[0::2], J[1::2], load[0::2], load[1::2], w, 0.0, self.mu,
                                  self.R, self.L, self.C)
        out = np.empty_like(J)
        out[0::2], out[1::2] = vx, vy
        return out

    def eccentricity_ratio(self, J):
        """``|e| / C`` of the four journals, (4, m)."""
        J = np.asarray(J, dtype=float)
        J = J if J.ndim == 2 else J[:, None]
        return np.hypot(J[0::2], J[1::2]) / self.C

    def record_wear(self, phi, J):
        """Deepen the casing to every cut of the sampled revolution (``phi`` (m,), ``J``
        (8, m)); returns the largest deepening [m]."""
        st = self.state(phi, J)
        before = self.casing.depth.copy()
        st["bore"] = np.arctan2(*st["direction"][::-1])
        sec = np.broadcast_to(np.arange(len(self.z_sec))[None, :, None], st["gap"].shape[1:])
        for g in (0, 1):
            # the tip's reach past the unworn bore: the gap to the worn bore less its depth
            reach = self.casing.depth_at(g, st["bore"][g], sec) - st["gap"][g]
            self.casing.record(g, st["bore"][g], sec, np.where(st["seal"][g] > 0.0, reach, 0.0))
        return float(np.max(self.casing.depth - before))


def dual_flank_distance(pair, table):
    """Dual-flank centre distance [m] of the pair (Eqs 68-70); the table's own where the
    design has none or ``pair`` is ``None`` (a CCHGP): its nominal centre distance is then the
    closest the gears come."""
    if pair is None:                                  # a CCHGP: no dual-flank design
        return table.center_distance
    rw, exists, _ = dual_flank_pitch_radius(pair.teeth, pair.profile_shift, pair.alpha_d,
                                            pair.alpha_c)
    if not bool(np.all(exists)):
        return table.center_distance
    return float(2.0 * np.asarray(rw).ravel()[0] * pair.module)
