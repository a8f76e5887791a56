"""The four lateral lubricating films of a pump in the lumped simulator, and the gears' axial
motion (Sections 5.7.2, 5.8.3, 5.9; Eqs 215-222, 248-249).

Sub-model of :mod:`gearmodel.simulation` chosen by ``LateralSettings(model="reynolds")``; the
default ``"fixed"`` keeps the fixed-height lateral gap connections LL and DL of the network.

Per film step (``steps`` per revolution, at fixed times) the Reynolds equation of every face
is solved as an affine map (:class:`gearmodel.lubrication.reynolds.FilmMap`) of the
pressures of its boundary control areas: every outline node takes the pressure of the tooth
space it borders (for the CCHGP the upper or the lower DC of the space, by where the face's
section is against the space's sealing phase, :meth:`LateralFilms.face_maps`), the nodes of a
tooth tip are a wall (the tip faces the casing; the radial gap is the network's RL
connection, :func:`tip_wall`) and the bore nodes the shaft drain, which is the inlet volume
as for DL. The map carries the film's state of that step: the gap heights of Eq 218 from the
gear's axial position and the tilt of its axis (the journals, with moving gears), the squeeze
from their rates, and the density and viscosity of the fluid model's gas-free liquid at the
film's pressure field of the step before (one pass per step, the rotation flux's density
linearised about that field, :meth:`LateralFilms.film_properties`). Between film
steps the lumped model's right-hand side evaluates the maps at its own chamber pressures, so
the films' flows, forces and torques follow the pressures continuously and implicitly (the
BDF integrator sees them in its Jacobian): Section 5.9 solves the films at fixed steps and
advances them with RK2, holding their flows between steps.

Axial motion (``axial``):

- ``"static"``: the gears are held at equal mean gaps (``w = 0``); the thrust the axial
  balance must supply is reported.
- ``"dynamic"``: each gear's axial position is a state; its velocity is the root of the
  axial force balance Eq 248, which is linear in ``w`` (the squeeze term), with the
  radial-surface pressure force and the contact force of the force groups (Eqs 213, 226-238),
  the films and an optional balancing piston (Figure 156) at the delivery pressure. The
  squeeze coefficient of each face is scaled by ``(h_step / h)^3`` between film steps (exact
  for a uniform gap), so that a gear approaching a bushing within a step is braked as the gap
  closes. A film below ``min_film`` stops the run: the balance failed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gearmodel.errors import InputError
from gearmodel.fluid.static import effective_pressure, liquid_state
from gearmodel.lubrication.mesh import face_mesh, triangle_count
from gearmodel.lubrication.reynolds import FilmSolver
from gearmodel.mechanics.gear_loads import periodic_linear, unit_contact
from gearmodel.profiles import cchgp
from gearmodel.profiles.outline import gear_outline
from gearmodel.profiles.planar import rotate

__all__ = ["FACES", "LateralFilms", "LateralSettings", "face_outline", "tip_wall"]

#: the four films: (gear, face, delta of Eq 219)
FACES = (("driver", "top", -1.0), ("driver", "bottom", 1.0),
         ("driven", "top", -1.0), ("driven", "bottom", 1.0))
MODELS = ("fixed", "reynolds")
AXIAL = ("static", "dynamic")


@dataclass(frozen=True)
class LateralSettings:
    """Inputs of the lateral-film sub-model (SI).

    Attributes
    ----------
    model : {"fixed", "reynolds"}
        ``"fixed"`` keeps the network's LL/DL gap connections; ``"reynolds"`` replaces them by
        the four films.
    mesh : str or int
        ``coarse``, ``medium``, ``fine`` (600, 2400, 9600 triangles per face) or a triangle
        count.
    gap : float
        Mean gap of every face at the centred gear [m].
    axial : {"static", "dynamic"}
    pistons : (float, float)
        Balancing-piston diameters [m] of driver and driven gear (0: none), at the delivery
        pressure, under the bottom shaft end pushing up (Figure 156), or on top when the
        gear's mean radial-surface and contact load pushes it up.
    steps : int
        Film solves per revolution (>= 12).
    min_film : float
        Smallest film [m] counted as a full film (``film_ok``); below it the dynamic balance
        has failed (default 1 um: the combined roughness of lapped faces).
    wedge : bool
        The rotation (Couette) term of Eq 215; False leaves pure pressure flow and squeeze.
    shaft_radius : float, optional
        Bore of the face mesh [m]; default the leakage model's shaft radius (0.6 r_f).
    """

    model: str = "fixed"
    mesh: object = "medium"
    gap: float = 20e-6
    axial: str = "static"
    pistons: tuple = (0.0, 0.0)
    steps: int = 90
    min_film: float = 1e-6
    wedge: bool = True
    shaft_radius: float | None = None

    def __post_init__(self):
        if self.model not in MODELS:
            raise InputError(f"lateral.model = {self.model!r}: allowed {', '.join(MODELS)}")
        if self.axial not in AXIAL:
            raise InputError(f"lateral.axial = {self.axial!r}: allowed {', '.join(AXIAL)}")
        triangle_count(self.mesh)
        if not (np.isfinite(self.gap) and 0.5e-6 <= self.gap <= 500e-6):
            raise InputError(f"lateral.gap_um = {self.gap * 1e6:g}: allowed [0.5, 500] um")
        if not (np.isfinite(self.min_film) and 0.0 < self.min_film < self.gap):
            raise InputError(f"lateral.min_film_um = {self.min_film * 1e6:g}: allowed (0, "
                             f"gap_um = {self.gap * 1e6:g}) um")
        if len(self.pistons) != 2 or not all(np.isfinite(d) and 0.0 <= d <= 0.2
                                             for d in self.pistons):
            raise InputError(f"lateral.pistons_mm = {list(self.pistons)}: allowed two diameters "
                             "in [0, 200] mm (driver, driven)")
        if not (isinstance(self.steps, (int, np.integer)) and 12 <= self.steps <= 3600):
            raise InputError(f"lateral.steps = {self.steps!r}: allowed an integer in [12, 3600]")

    @property
    def on(self):
        return self.model == "reynolds"


def face_outline(pair, table):
    """Transverse outline [m] of gear 1 in its frame at ``phi = 0`` (space 0 centred on +x,
    tooth ``k`` at ``-(2k + 1) pi / N``, as :func:`gearmodel.chambers.table.tip_angles`):
    the involute design's (``pair``) or, for a CCHGP table, the involute/circular-arc outline
    of :func:`gearmodel.profiles.cchgp.gear_outline` (``pair`` unused)."""
    if table.family == "cchgp":
        z = table.teeth
        ring = cchgp.gear_outline(0.5 * z, z, float(table.inputs["pressure_angle_rad"]))
    elif getattr(pair, "family", "involute") in ("involute", None):
        ring = gear_outline(pair.teeth, pair.profile_shift, pair.addendum, pair.dedendum,
                            pair.alpha_d, pair.alpha_c, pair.rho_d, pair.rho_c)
    else:
        raise InputError("lateral.model = reynolds: the face mesh is built for involute and "
                         f"CCHGP designs (this design is {pair.family!r})")
    # tooth 0 is centred on +y: turn it to +pi/N (tooth -1 of the tables, space 0 on +x)
    return rotate(ring, np.pi / table.teeth - 0.5 * np.pi) * table.module


def tip_wall(table, ring):
    """Radius [m] above which an outline node is on the tooth tip that faces the casing (a
    wall of the film), and the tip land's angular half width [rad] (``None``: no limit).

    Involute tips have a land at the tip radius (the table's ``tip_half_angle``). The CCHGP's
    tip is a circular arc (Eq 35) that touches the casing bore at one line: its wall is the
    arc where the radial gap is at most twice the smallest, ``r >= r_a - (R_c - r_a)``, which
    holds the cubic-law resistance of the rounded radial gap (the pressure of the space on
    either side holds up to it).
    """
    tip_r = float(np.max(np.hypot(ring[:, 0], ring[:, 1])))
    if table.family == "cchgp":
        clearance = max(float(table.casing_radius) - tip_r, 1e-6 * tip_r)
        return tip_r - clearance, None
    return tip_r * (1.0 - 1e-6), float(table.tip_half_angle)


def _rot(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s], [s, c]])


def _boundary_weights(mesh, teeth, wall_radius, tip_half_angle, sign):
    """(N_b, N + 1) weights of the tooth spaces and the drain (last) for the boundary nodes.

    The space index of an outline node at angle ``theta`` is the integer nearest to ``sign
    theta N / 2 pi`` (spaces at integers, teeth at half-integers). The nodes of a tooth tip
    (radius at least ``wall_radius``, inside the tip's half angle when one is given,
    :func:`tip_wall`) get no weights: the tip faces the casing bore, a wall for the lateral
    film (the radial gap between them is the network's RL connection). With the tip at the
    pressures of the spaces beside it instead (blended linearly across the land), the film's
    conductance between neighbouring spaces of Ref 2 fell with the mesh (2.09, 1.80,
    1.71e-15 m^4 at 560, 2290, 9350 triangles) where with the wall it rises (1.29, 1.45,
    1.57e-15): both tend to the same limit, and the wall needs no assumption on the radial
    gap's pressure profile.
    """
    z = int(teeth)
    P = mesh.points[mesh.outer]
    theta = np.arctan2(P[:, 1], P[:, 0])
    r = np.hypot(P[:, 0], P[:, 1])
    s = sign * theta * z / (2.0 * np.pi)
    near = np.rint(s).astype(int) % z
    tip = r >= wall_radius
    if tip_half_angle is not None:
        u = (s - (np.floor(s) + 0.5)) / (tip_half_angle * z / (2.0 * np.pi))  # -1..1 on land
        tip &= np.abs(u) <= 1.0 + 1e-9
    W = np.zeros((len(mesh.outer) + len(mesh.inner), z + 1))
    rows = np.flatnonzero(~tip)
    W[rows, near[rows]] = 1.0
    W[len(P):, z] = 1.0
    return W


class LateralFilms:
    """The four films of a pump and the gears' axial motion.

    Parameters
    ----------
    table : GeometryTable
    net : Network
        The network built without LL/DL (``LeakageSettings(lateral_gap=0)``).
    settings : LateralSettings
    pair : GearPair or None
        The involute design (``None`` for a CCHGP table).
    op : OperatingPoint
    props : TabulatedFluid
    shaft_radius : float
        Default bore radius [m] (the leakage model's shaft).
    assembly : {"direct", "skfem"}
        The film solvers' assembly (:class:`gearmodel.lubrication.reynolds.FilmSolver`).
    """

    def __init__(self, table, net, settings, pair, op, props, shaft_radius, assembly="direct"):
        self.s = settings
        self.table, self.net, self.op, self.props = table, net, op, props
        z = table.teeth
        self.z = z
        ring = face_outline(pair, table)
        rb = settings.shaft_radius if settings.shaft_radius is not None else shaft_radius
        self.mesh = face_mesh(ring, rb, triangle_count(settings.mesh))
        wall, th = tip_wall(table, ring)
        # gear 1's mesh frame is its own; gear 2's is gear 1's turned by pi + phase (the
        # chamber model's point reflection), where its space k sits at s = +theta N / 2 pi
        first = FilmSolver(self.mesh, _boundary_weights(self.mesh, z, wall, th, -1.0),
                           assembly=assembly)
        self.solvers = (first, FilmSolver(self.mesh, _boundary_weights(self.mesh, z, wall, th,
                                                                       1.0), like=first,
                                          assembly=assembly))
        self.phase2 = float(table.inputs.get("gear2_phase_rad", 0.0))
        theta = float(table.rotation)
        # helix: the section at z is the transverse pair at phi + Theta (1/2 - z/H)
        self.face_offset = {"top": -0.5 * theta, "bottom": 0.5 * theta}
        # group -> network node: the spaces of each gear; the drain (last group) is the inlet
        # source as for DL, a boundary pressure ``gb`` whose flow leaves the pump
        S = net.n_states
        self.S = S
        self.split = table.family == "cchgp"
        self._node_maps = {}
        self.Wn = [self._node_map(("V1", "V2")[g]) for g in range(2)]
        self.Wf = [self.Wn[0], self.Wn[0], self.Wn[1], self.Wn[1]]    # per face (FACES)
        self.gb = np.zeros(z + 1)
        self.gb[z] = op.inlet_pressure
        self.dynamic = settings.axial == "dynamic"
        self.n_axial = 2 if self.dynamic else 0
        self.piston_area = np.pi * np.asarray(settings.pistons, dtype=float) ** 2 / 4.0
        self._external_axial(table, pair)
        # the piston sits under the bottom shaft end and pushes up (+z, Figure 156), unless
        # the gear's mean radial-surface and contact load at the nominal pressures pushes it
        # up (then it sits on top); a load below 1e-6 of dp pi r_a^2 counts as none (the
        # driven gear's, Eq 259), and the films' load then decides in the run
        tol = 1e-6 * op.delta_p * np.pi * table.outer_radius ** 2
        self.piston_sign = np.where(self._fz_nominal > tol, -1.0, 1.0)
        self.omega = op.omega
        self.maps = None
        self.fields = None

        self.record = []

    def _node_map(self, name, lower=()):
        """(N + 1, S) map of the network's node pressures to a face's boundary groups: space
        ``k`` of the DC cluster ``name``, or of ``lower`` for the spaces flagged there."""
        key = (name, tuple(np.flatnonzero(lower)))
        if key not in self._node_maps:
            W = np.zeros((self.z + 1, self.S))
            k = np.arange(self.z)
            cols = np.full(self.z, self.net.dc_slices[name].start) + k
            if len(lower):
                low = self.net.dc_slices[{"V1": "V3", "V2": "V4"}[name]].start + k
                cols = np.where(lower, low, cols)
            W[k, cols] = 1.0
            self._node_maps[key] = W
        return self._node_maps[key]

    def face_maps(self, phi):
        """Per face (:data:`FACES`) the node map of its boundary groups at the driver angle
        ``phi``: the tooth spaces of each gear (involute); for the CCHGP the upper DC of a
        space where the face's section comes before the space's sealing phase and the lower
        DC after it (Table 9: the top face is in the upper DC while the sealing surface is on
        the face or not yet on it, ``up > 0``; the bottom face only while it is not yet,
        ``up = 1``)."""
        if not self.split:
            return self.Wf
        up = [periodic_linear(self.table.phi, self.table.fractions[f"up{g + 1}"],
                              np.atleast_1d(phi))[0] for g in (0, 1)]
        out = []
        for gname, face, _ in FACES:
            g = 0 if gname == "driver" else 1
            lower = up[g] <= 0.0 if face == "top" else up[g] < 1.0
            out.append(self._node_map(("V1", "V2")[g], lower))
        return out

    # -- external axial load (force groups and contact), per grid step ------------------
    def _external_axial(self, table, pair):
        """Per-step maps of the radial-surface and contact axial forces on each gear from the
        network node pressures: ``Fz_g = A[g] p + uc[g] max(-IM p, 0)``."""
        n, S, z = table.n_steps, self.S, self.z
        if not table.forces:
            raise InputError("lateral.model = reynolds: the geometry table has no force groups "
                             "(rebuild it)")
        A = np.asarray(table.forces["A"])[..., 2]            # (n, 2, C)
        IM = np.asarray(table.forces["IM"])[:, 1, :, 2]      # driven gear's z-moment
        names = ("V1", "V2", "V3", "V4") if self.split else ("V1", "V2")
        C = len(names) * z + 2
        cols = np.zeros((C, S))
        for g, name in enumerate(names):
            sl = self.net.dc_slices[name]
            cols[g * z + np.arange(z), sl.start + np.arange(z)] = 1.0
        cols[C - 2, 0] = cols[C - 1, 1] = 1.0                 # in, out
        self.A_ext = A @ cols                                  # (n, 2, S)
        self.IM_ext = IM @ cols                                # (n, S)
        uf, _ = unit_contact(table, pair, table.phi)
        self.uc_ext = uf[:, :, 2]                              # (n, 2)
        p0 = np.full(S, self.op.inlet_pressure)
        p0[1] = self.op.outlet_pressure
        self._fz_nominal = np.mean(self.external_force(table.phi, p0[:, None] * np.ones(n)), axis=1)

    def external_force(self, phi, p):
        """Axial force [N] (2, m) of the radial surfaces and the contact at driver angles
        ``phi`` (m,) for node pressures ``p`` (S, m)."""
        # linear in the angle between the grid steps, as the force groups of gear_loads
        grid = self.table.phi
        A, IM, uc = (periodic_linear(grid, v, phi)
                     for v in (self.A_ext, self.IM_ext, self.uc_ext))
        fp = np.einsum("mgs,sm->gm", A, p)
        driven = np.maximum(-np.einsum("ms,sm->m", IM, p), 0.0)
        return fp + uc.T * driven[None, :]

    def piston_force(self, p):
        """Balancing-piston forces [N] (2, m) at the delivery pressure ``p[1]``."""
        return self.piston_sign[:, None] * self.piston_area[:, None] * (p[1] - self.op.inlet_pressure)[None, :]

    # -- film states -----------------------------------------------------------------
    def mean_gaps(self, zpos):
        """Mean gaps (4,) [m] of :data:`FACES` at axial positions ``zpos`` (2,) [m] (up +)."""
        zp = np.asarray(zpos, dtype=float)
        return np.array([self.s.gap - zp[0], self.s.gap + zp[0],
                         self.s.gap - zp[1], self.s.gap + zp[1]])

    def frame_angle(self, gear, face, phi):
        """Angle [rad] of the rotation of the mesh frame of ``gear`` (0, 1) into the pump frame
        (about the gear's centre) at the driver angle ``phi``, for the ``face``'s section."""
        pf = phi + self.face_offset[face]
        return -pf if gear == 0 else np.pi + self.phase2 + pf

    def _frame(self, gear, face, phi):
        """Rotation (2, 2) of the mesh frame into the pump frame and the gear's signed speed
        (the driver turns clockwise)."""
        return _rot(self.frame_angle(gear, face, phi)), (-self.omega if gear == 0 else self.omega)

    def film_properties(self, p):
        """Density [kg/m^3], bulk modulus [Pa] and dynamic viscosity [Pa s] of the film at the
        nodal pressures ``p`` [Pa]: the gas-free liquid of the fluid model (Eq 269) with its
        viscosity.

        The films carry no gas (Reynolds, not a cavitation model): at the inlet pressure the
        fluid model releases air (Table 11: the bulk modulus falls from 1.4e9 Pa to 4e6 Pa at
        1 bar), and that mixture's ``d rho / d p``, 370 times the liquid's, fed through the
        rotation flux of a 2 um film, made the film passes diverge (Ref 3, bottom faces).
        """
        bulk, rho = liquid_state(self.props.fluid, effective_pressure(p))
        return rho, bulk, rho * self.props.kinematic_viscosity(p)

    def update(self, t, p, zpos=(0.0, 0.0), tilt=None):
        """Solve the four films at time ``t`` for node pressures ``p`` (S,), axial positions
        ``zpos`` (2,) [m] and ``tilt`` (2, 4) ``(dtheta_x, dtheta_y, omega_x, omega_y)`` of
        each gear's axis (zero without moving gears)."""
        phi = self.omega * t
        tilt = np.zeros((2, 4)) if tilt is None else np.asarray(tilt, dtype=float)
        hbar = self.mean_gaps(zpos)
        maps, fields, gaps = [], [], []
        pts = self.mesh.points
        self.W_step = self.face_maps(phi)
        for f, (gname, face, delta) in enumerate(FACES):
            g = 0 if gname == "driver" else 1
            R, om = self._frame(g, face, phi)
            X = pts @ R.T
            tx, ty, wx, wy = tilt[g]
            h = hbar[f] + delta * (tx * X[:, 1] - ty * X[:, 0])
            hdot = delta * (wx * X[:, 1] - wy * X[:, 0])
            gp = self.W_step[f] @ p + self.gb
            # density and viscosity at the film's field of the step before, within the range
            # of its boundary pressures (first step: their mean); the rotation flux's density
            # linearised about it (FilmSolver.solve)
            pf = self.fields[f] if self.fields is not None else np.full(len(pts), gp.mean())
            pf = np.clip(pf, gp.min(), gp.max())
            rho, bulk, mu = self.film_properties(pf)
            if np.min(h) <= 0.0:
                raise FilmClosed(gname, face, float(np.min(h)))
            fm = self.solvers[g].solve(h, hdot, rho, mu, om, wedge=self.s.wedge,
                                       drho=rho / bulk, p_lin=pf)
            maps.append(fm)
            fields.append(fm.field(gp))
            gaps.append(h)
        self.maps, self.fields, self.gaps, self.hbar_step = maps, fields, gaps, hbar
        self._assemble()

    def _assemble(self):
        """Network-space matrices of the current maps: flows ``Q = -(L p + q0 + qw w)``,
        film forces ``F_g = a_g p + b_g + c_g w_g``."""
        S = self.S
        self.L = np.zeros((S, S))
        self.q0 = np.zeros(S)
        self.qw = np.zeros((S, 2))
        self.fa = np.zeros((2, S))
        self.fb = np.zeros(2)
        self.fc = np.zeros(4)                 # per face: d F_z / d w (negative)
        dl, d0, dw = np.zeros(S), 0.0, np.zeros(2)
        for f, (gname, face, delta) in enumerate(FACES):
            g = 0 if gname == "driver" else 1
            fm, W, gb = self.maps[f], self.W_step[f], self.gb
            # g = W p + gb (the drain at the inlet source pressure)
            self.L += W.T @ fm.L @ W
            self.q0 += W.T @ (fm.q0 + fm.L @ gb)
            self.qw[:, g] += delta * (W.T @ fm.qw)
            self.fa[g] += delta * (fm.force @ W)
            self.fb[g] += delta * (fm.force @ gb + fm.force0)
            self.fc[f] = fm.force_w                    # delta * delta
            dl += fm.L[-1] @ W
            d0 += fm.q0[-1] + fm.L[-1] @ gb
            dw[g] += delta * fm.qw[-1]
        self.drain = (dl, d0, dw)

    def axial_velocity(self, t, p, zpos):
        """Eq 248 solved for ``w`` (2, m) at node pressures ``p`` (S, m) and axial positions
        ``zpos`` (2, m)."""
        phi = self.omega * np.broadcast_to(np.atleast_1d(t), (p.shape[1],))
        ext = self.external_force(phi, p) + self.piston_force(p)
        film = self.fa @ p + self.fb[:, None]
        hb = self.mean_gaps(zpos)                                      # (4, m)
        scale = (self.hbar_step[:, None] / np.maximum(hb, 1e-9)) ** 3
        c = self.fc[:, None] * scale
        cg = np.vstack([c[0] + c[1], c[2] + c[3]])
        return -(ext + film) / cg

    def flows(self, p, w=None):
        """Film mass flows into the network nodes (S, m) and into the drain (m,)."""
        Q = -(self.L @ p + self.q0[:, None])
        dl, d0, dw = self.drain
        qd = -(dl @ p + d0)
        if w is not None:
            Q = Q - self.qw @ w
            qd = qd - dw @ w
        return Q, qd

    def min_gap(self, zpos):
        """Smallest gap (4, m) of every face at axial positions ``zpos`` (2, m), the tilt of
        the last film step kept."""
        hb = self.mean_gaps(zpos)
        spread = np.array([fm.h_min for fm in self.maps]) - self.hbar_step
        return hb + spread[:, None]


class FilmClosed(RuntimeError):
    """A film's gap reached zero on the face during a film step."""

    def __init__(self, gear, face, h):
        super().__init__(f"the {gear} {face} film closed ({h * 1e6:.3g} um)")
        self.gear, self.face, self.h = gear, face, h
