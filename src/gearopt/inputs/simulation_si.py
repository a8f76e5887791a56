"""Resolution of a validated simulation file into SI objects (:class:`Prepared`): the design
(a :class:`gearmodel.GearPair` or a CCHGP design), the operating point, leakage, ports, solver
options and geometry, checked against what the gears can run at before any work; a saved
geometry table adopted with its inputs; and the way back (:func:`resolved_dict`, the fully
resolved file written to a run's ``simulation.yaml``)."""


from __future__ import annotations

import dataclasses
import math
import zipfile
from pathlib import Path
from typing import NamedTuple

from gearmodel.chambers.table import GeometryTable, simulation_steps
from gearmodel.data.design_files import DesignFile, parameter_set_names, read_design
from gearmodel.data.families import CchgpDesign
from gearmodel.data.validation import (
    check_keys,
    validate_model,
)
from gearmodel.design.pair import check_operating_geometry, check_outline
from gearmodel.data.groove_files import load_groove_layout
from gearmodel.grooves.layouts import get_groove_layout
from gearmodel.grooves.placement import helical_section44_layout, section44_layout
from gearmodel.lubrication.films import LateralSettings
from gearmodel.mechanics.casing import CasingProfile
from gearmodel.mechanics.micromotion import MechanicsSettings
from gearmodel.meshing.contact import dual_flank_pitch_radius
from gearmodel.network.settings import LeakageSettings, PortSettings
from gearmodel.profiles import cchgp as cchgp_profile
from gearmodel.profiles.helical import helix_rotation
from gearmodel.simulation.lateral import CCHGP_FILMS_ON_JOURNALS
from gearmodel.simulation.options import OperatingPoint, SimulationOptions
from gearmodel.units import BAR, MM, UM
from gearopt.errors import InputError
from gearopt.inputs.limits import MAX_STEPS
from gearopt.inputs.table_record import check_table, cchgp_design_record, involute_design_record
from gearopt.inputs.simulation import (
    MIN_STEPS,
    PORTING_OVERLAP_DEG,
    GeometrySpec,
    SimulationFile,
    groove_choices,
)


# ----------------------------------------------------------------------------------------
# resolution into SI objects
# ----------------------------------------------------------------------------------------
@dataclasses.dataclass
class Prepared:
    """A validated simulation resolved against its design, ready to run (SI units).

    ``spec`` is the :class:`SimulationFile` with every default filled in and the design
    inline (what ``simulation.yaml`` holds); ``pair`` the involute :class:`gearmodel.GearPair`
    (at the operating centre distance) or ``cchgp`` the :class:`gearmodel.data.families.CchgpDesign`.
    """

    spec: SimulationFile
    where: str
    family: str                      # "involute" | "cchgp"
    design_name: str
    teeth: int
    pair: object = None
    cchgp: object = None
    steps: int = 0
    center_distance: float | None = None     # [m]
    casing_radius: float | None = None       # [m]
    opening_angle: float = math.pi / 3       # [rad]
    geometry_file: Path | None = None
    operating_point: object = None
    options: object = None
    leakage: object = None
    ports: object = None
    vl_area: object = None
    #: :class:`gearmodel.mechanics.micromotion.MechanicsSettings`
    mechanics: object = None
    #: :class:`gearmodel.lubrication.films.LateralSettings`
    lateral: object = None
    #: notes for the user (e.g. a shipped groove layout rebuilt for another design)
    warnings: list = dataclasses.field(default_factory=list)
    #: the relief grooves (:class:`gearmodel.grooves.shapes.GrooveLayout`), built once for
    #: ``pair``; None for a CCHGP or ``grooves: none``
    layout: object = None
    #: the design as a saved table records it (:mod:`gearopt.inputs.table_record`)
    design_record: dict | None = None

    @property
    def grooves(self):
        return self.spec.grooves

    @property
    def circuit(self):
        return self.spec.circuit

    @property
    def fluid(self):
        return self.spec.fluid


def _design_mapping(design, base_dir, where):
    """``(mapping, where)`` of the ``design`` value: a name, a path or an inline mapping."""
    if isinstance(design, dict):
        data = dict(design)
        check_keys(data, f"{where}: design")
        return data, f"{where}: design"
    text = str(design)
    if text not in parameter_set_names() and base_dir is not None and not Path(text).is_absolute():
        cand = Path(base_dir) / text
        if cand.exists():
            text = str(cand)
    return read_design(text)


def _involute_pair(data, where):
    if data.get("family") in ("cosine",):
        raise InputError(f"{where}: family 'cosine' has no chamber model for the simulator "
                         "(allowed families: involute-asymmetric, involute-symmetric, cchgp)")
    return validate_model(DesignFile, data, where).to_pair(where)


def _cchgp_design(data, where):
    return validate_model(CchgpDesign, data, where).check(where)


def prepare(spec, where="simulation", base_dir=None, geometry_table=None):
    """Resolve ``spec`` against its design: SI objects and the fully resolved spec.

    ``geometry_table`` (a :class:`gearmodel.chambers.table.GeometryTable`) or
    ``spec.geometry.file`` give a saved table; its steps, centre distance, casing radius and
    opening angle are then used (explicit different values are an error).
    """
    data, dwhere = _design_mapping(spec.design, base_dir, where)
    cchgp = data.get("family") == "cchgp"
    prep = Prepared(spec=spec, where=where, family="cchgp" if cchgp else "involute",
                    design_name="", teeth=0)
    geo = (_cchgp_geometry(prep, data, dwhere) if cchgp
           else _involute_geometry(prep, data, dwhere, base_dir))
    _set_geometry(prep, geo, data.get("family", "involute"), base_dir, geometry_table)
    gap_um, mech_spec = _set_settings(prep, geo.gap_um, base_dir)
    _set_axial_leakage(prep, spec.leakage)
    prep.spec = _resolved_spec(prep, data, geo.grooves, gap_um, mech_spec)
    prep.layout = _groove_layout(prep)
    return prep


class _Geometry(NamedTuple):
    """What the design gives :func:`prepare`: the ``grooves`` value of ``simulation.yaml``,
    the module [mm], the centre distance [m], the casing radius [mm] and opening angle [deg]
    (given or the design's; the radius may be None) and the default lateral gap [um]."""

    grooves: str
    module_mm: float
    center_distance: float
    casing_radius_mm: float | None
    opening_angle_deg: float
    gap_um: float


def _cchgp_geometry(prep, data, dwhere):
    """Set the CCHGP design of ``prep``; its :class:`_Geometry` (no grooves, the pitch centre
    distance, the casing of the design file unless the geometry section gives one)."""
    spec, where, g = prep.spec, prep.where, prep.spec.geometry
    d = _cchgp_design(data, dwhere)
    prep.cchgp, prep.teeth, prep.design_name = d, d.teeth, d.name or str(spec.design)
    prep.design_record = cchgp_design_record(d)
    if g.center_distance_mm is not None:
        raise InputError(f"{where}: geometry.center_distance_mm: not available for family "
                         "cchgp (the pitch centre distance m_t N is used; open the axial "
                         "leakage with leakage.axial_leakage_area_mm2)")
    if spec.grooves not in (None, "none"):
        raise InputError(f"{where}: grooves: '{spec.grooves}': the cchgp family takes no "
                         "relief grooves (allowed: none)")
    rc = (g.casing_radius_mm if g.casing_radius_mm is not None else d.casing_radius_mm)
    oa = (g.opening_angle_deg if g.opening_angle_deg is not None
          else d.casing_opening_start_deg if d.casing_opening_start_deg is not None else 60.0)
    gap_default = (d.axial_gap_each_side_mm * 1e3 if d.axial_gap_each_side_mm is not None
                   else 20.0)
    ra_mm = d.addendum_radius_mm
    if ra_mm is None:
        ra_mm = float(cchgp_profile.tip_radius(d.transverse_module_mm * d.teeth / 2.0, d.teeth,
                                               math.radians(d.transverse_pressure_angle_deg)))
    if rc is not None and not rc > ra_mm:
        raise InputError(f"{where}: geometry.casing_radius_mm = {rc:g}: allowed above the "
                         f"tip radius {ra_mm:g} mm")
    return _Geometry("none", d.transverse_module_mm, to_si(d.transverse_module_mm * d.teeth, MM),
                     rc, oa, gap_default)


def _involute_geometry(prep, data, dwhere, base_dir):
    """Set the involute pair of ``prep`` (at the given, else the dual-flank centre distance,
    checked to run in its casing); its :class:`_Geometry`."""
    spec, where, g = prep.spec, prep.where, prep.spec.geometry
    pair = _involute_pair(data, dwhere)
    prep.design_record = involute_design_record(pair)
    if pair.module is None or pair.width is None:
        raise InputError(f"{dwhere}: the simulator needs 'module_mm' and 'width_mm'")
    module_mm = pair.module * 1e3
    if g.center_distance_mm is not None:
        pair = dataclasses.replace(pair, center_distance=to_si(g.center_distance_mm, MM))
    prep.pair, prep.teeth = pair, pair.teeth
    prep.design_name = pair.name or str(spec.design)
    grooves = _involute_grooves(spec.grooves, pair, where, base_dir)
    pair = prep.pair = _with_center_distance(pair, dwhere)
    rc, oa = g.casing_radius_mm, (g.opening_angle_deg if g.opening_angle_deg is not None
                                  else 60.0)
    # refuse a centre distance or casing the gears cannot run in before any work
    check_operating_geometry(pair, pair.center_distance, to_si(rc, MM), where=f"{where}: geometry")
    check_outline(pair, where=dwhere, chambers=True)
    return _Geometry(grooves, module_mm, pair.center_distance, rc, oa, 20.0)


def _involute_grooves(grooves, pair, where, base_dir):
    """The ``grooves`` value of an involute simulation (default ``section4.4``); a
    groove-layout file is made absolute (so that ``simulation.yaml`` reruns anywhere). Its
    layout is built once, by :func:`_groove_layout`."""
    grooves = grooves or "section4.4"
    if not grooves.lower().endswith((".yaml", ".yml")):
        return grooves
    gp = Path(grooves)
    if base_dir is not None and not gp.is_absolute():
        gp = Path(base_dir) / gp
    if not gp.is_file():
        raise InputError(f"{where}: grooves: groove-layout file '{grooves}' not found "
                         f"(allowed: {', '.join(groove_choices())}, or a .yaml file)")
    return str(gp.resolve())


def _groove_layout(prep):
    """The relief-groove layout of ``prep.grooves`` for its operating pair (None for a CCHGP or
    ``none``), built here once, before any work, so that a bad layout file or a layout that
    cannot be placed on the pair is refused in one line."""
    name, pair = prep.grooves, prep.pair
    if prep.family == "cchgp" or name in (None, "none"):
        return None
    try:
        if name in ("section4.4", "section4.4-overlap"):
            extra = ({"overlap": math.radians(PORTING_OVERLAP_DEG)}
                     if name == "section4.4-overlap" else {})
            if pair.helix_angle:
                # helical faces need different plates (Figure 102): see the layout docstring
                rot = float(helix_rotation(pair.width, pair.helix_angle, pair.teeth, pair.module))
                return helical_section44_layout(pair, rot, eta=0.0, name=name, **extra)
            return section44_layout(pair, eta=0.0, name=name, **extra)
        if name.lower().endswith((".yaml", ".yml")):
            layout = load_groove_layout(name, pair)
        else:
            layout = get_groove_layout(name, pair)
    except InputError as exc:                   # the file itself: named by the reader
        raise InputError(f"{prep.where}: grooves: {exc}") from None
    except (ValueError, KeyError, TypeError) as exc:
        raise InputError(f"{prep.where}: grooves: '{name}': {first_line(exc)}") from None
    made_for = layout.parameters.get("design")
    if made_for and made_for != pair.name:
        prep.warnings.append(f"groove layout '{name}' was made for '{made_for}'; it is rebuilt "
                             f"by the same rule for '{prep.design_name}'")
    return layout


def _with_center_distance(pair, dwhere):
    """``pair`` with its centre distance, by default the chamber model's: the dual-flank
    centre distance (Eq 68)."""
    if pair.center_distance is not None:
        return pair
    rw, exists, _ = dual_flank_pitch_radius(pair.teeth, pair.profile_shift, pair.alpha_d,
                                            pair.alpha_c)
    if not bool(exists):
        raise InputError(f"{dwhere}: the pair has no dual-flank centre distance (Eq 68); "
                         "give center_distance_mm")
    return dataclasses.replace(pair, center_distance=2.0 * float(rw) * pair.module)


def _set_geometry(prep, geo, family, base_dir, geometry_table):
    """Set the steps, centre distance, casing radius and opening angle of ``prep``; a saved
    table (``geometry_table`` or ``geometry.file``) fixes them."""
    g, z, where = prep.spec.geometry, prep.teeth, prep.where
    steps = g.steps
    if steps is not None and steps % (2 * z):
        raise InputError(f"{where}: geometry.steps = {steps}: must be a multiple of 2N = {2 * z} "
                         f"(allowed: {MIN_STEPS} .. {MAX_STEPS} in multiples of {2 * z}, e.g. "
                         f"{simulation_steps(z, family)})")
    prep.steps = simulation_steps(z, family) if steps is None else int(steps)
    prep.center_distance = geo.center_distance
    prep.casing_radius = to_si(geo.casing_radius_mm, MM)
    prep.opening_angle = math.radians(geo.opening_angle_deg)
    gfile = g.file
    if geometry_table is None and gfile is not None:
        p = Path(gfile)
        if base_dir is not None and not p.is_absolute():
            p = Path(base_dir) / p
        prep.geometry_file = p
        geometry_table = load_table(p, "geometry.file")
    if geometry_table is not None:
        _adopt_table(prep, geometry_table, g, geo.module_mm)


def _set_settings(prep, gap_default, base_dir):
    """Set the operating point, leakage, ports, solver options, mechanics and lateral films
    of ``prep``; ``(lateral gap [um], mechanics section as resolved)``."""
    spec, cchgp = prep.spec, prep.family == "cchgp"
    lk = spec.leakage
    gap_um = lk.lateral_gap_um if lk.lateral_gap_um is not None else gap_default
    try:
        prep.operating_point = OperatingPoint.from_delta_p(
            spec.operating_point.speed_rpm, spec.operating_point.delta_p_bar,
            spec.operating_point.inlet_bar)
        prep.leakage = _leakage(lk, gap_um)
        prep.ports = _ports(spec.ports)
        prep.options = _options(spec.solver)
        prep.mechanics, mech_spec = _mechanics(spec.mechanics, cchgp, base_dir)
        prep.lateral = _lateral(spec.lateral)
    except ValueError as exc:
        raise InputError(f"{prep.where}: {first_line(exc)}") from None
    if cchgp and prep.lateral.on and prep.mechanics.micromotion:
        raise InputError(CCHGP_FILMS_ON_JOURNALS.format(where=prep.where))
    return gap_um, mech_spec


def _leakage(lk, gap_um):
    """:class:`LeakageSettings` of the ``leakage`` section with the lateral gap ``gap_um``."""
    return LeakageSettings(
        enabled=lk.enabled, radial_clearance=to_si(lk.radial_clearance_um, UM),
        lateral_gap=to_si(gap_um, UM), shaft_radius=to_si(lk.shaft_radius_mm, MM),
        eccentricity1=tuple(to_si(x, UM) for x in lk.eccentricity1_um),
        eccentricity2=tuple(to_si(x, UM) for x in lk.eccentricity2_um),
        journal_drain=lk.journal_drain, couette=lk.couette, radial_law=lk.radial_law,
        tip_loss=lk.tip_loss_coefficient)


def _ports(pt):
    """:class:`PortSettings` of the ``ports`` section."""
    cc = mm2 = 1e-6
    return PortSettings(
        inlet_volume=to_si(pt.inlet_volume_cm3, cc), outlet_volume=to_si(pt.outlet_volume_cm3, cc),
        inlet_area=to_si(pt.inlet_area_mm2, mm2), outlet_area=to_si(pt.outlet_area_mm2, mm2),
        line_volume=to_si(pt.line_volume_cm3, cc))


def _options(s):
    """:class:`SimulationOptions` of the ``solver`` section."""
    return SimulationOptions(
        cq_max=s.cq_max, lambda_crit=s.lambda_crit, choking=s.choking, method=s.method,
        rtol=s.rtol, atol=to_si(s.atol_bar, BAR), max_revolutions=s.max_revolutions,
        min_revolutions=s.min_revolutions, periodic_tol=s.periodic_tol,
        samples_per_revolution=s.samples_per_revolution,
        restriction_iterations=s.restriction_iterations, states=s.states,
        max_evaluations=s.max_evaluations, kernel=s.kernel)


def _set_axial_leakage(prep, lk):
    """Set the axial leakage area of a CCHGP (``leakage.axial_leakage_area_mm2``) [m^2]."""
    if lk.axial_leakage_area_mm2 is None:
        return
    if prep.family != "cchgp":
        raise InputError(f"{prep.where}: leakage.axial_leakage_area_mm2: only for family cchgp "
                         "(allowed: null for involute pumps)")
    v = lk.axial_leakage_area_mm2
    vals = v if isinstance(v, list) else [v]
    prep.vl_area = (tuple(to_si(a, 1e-6) for a in vals) if len(vals) > 1
                    else to_si(vals[0], 1e-6))


def _resolved_spec(prep, data, grooves, gap_um, mech_spec):
    """The fully resolved spec (what ``simulation.yaml`` holds): the design inline, every
    default filled in."""
    spec = prep.spec
    geo = {"steps": prep.steps,
           "center_distance_mm": (None if prep.family == "cchgp"
                                  else _round(prep.center_distance / MM)),
           "casing_radius_mm": None if prep.casing_radius is None else _round(prep.casing_radius / MM),
           "opening_angle_deg": _round(math.degrees(prep.opening_angle)), "file": None}
    inline = {k: v for k, v in data.items()}
    return spec.model_copy(update={
        "design": inline, "grooves": grooves,
        "name": spec.name or prep.design_name,
        "geometry": GeometrySpec(**geo),
        "leakage": spec.leakage.model_copy(update={"lateral_gap_um": gap_um}),
        "mechanics": mech_spec})


def _mechanics(ms, cchgp, base_dir):
    """``(MechanicsSettings, spec with the casing file's absolute path)`` of the ``mechanics``
    section."""
    n_centre = ms.center_distances if ms.center_distances is not None else (1 if cchgp else 2)
    if ms.micromotion and cchgp and n_centre != 1:
        raise InputError(f"mechanics.center_distances = {n_centre}: a CCHGP keeps the chamber "
                         "geometry of its nominal centre distance (allowed 1)")
    profile = None
    spec = ms.model_copy(update={"center_distances": n_centre})
    if ms.casing.profile:
        path = Path(ms.casing.profile)
        if base_dir is not None and not path.is_absolute():
            path = Path(base_dir) / path
        if not path.is_file():
            raise InputError(f"mechanics.casing.profile = '{ms.casing.profile}': no such file "
                             "(allowed: a casing.npz written by a wear run)")
        profile = CasingProfile.load(path)
        spec = spec.model_copy(update={"casing": ms.casing.model_copy(
            update={"profile": str(path.resolve())})})
    j = ms.journal
    stiff = 1e9                                   # N/(mm um) -> N/m^2
    settings = MechanicsSettings(
        micromotion=ms.micromotion, journal_radius=to_si(j.radius_mm, MM),
        journal_length=to_si(j.length_mm, MM), clearance=to_si(j.clearance_um, UM),
        mesh_stiffness=ms.mesh_stiffness_N_per_mm_um * stiff,
        casing_stiffness=ms.casing_stiffness_N_per_mm_um * stiff,
        sections=ms.sections if profile is None else len(profile.z),
        wear=ms.casing.wear == "record", casing=profile, metal_contact=ms.metal_contact,
        center_distances=n_centre)
    return settings, spec


def _lateral(ls):
    """:class:`LateralSettings` of the ``lateral`` section."""
    return LateralSettings(model=ls.model, mesh=ls.mesh, gap=ls.gap_um * UM, axial=ls.axial,
                           pistons=tuple(d * MM for d in ls.pistons_mm), steps=ls.steps,
                           min_film=ls.min_film_um * UM, wedge=ls.wedge)


def to_si(value, factor):
    """``value * factor`` rounded to 15 significant digits: edge units to SI without the
    representation noise of the product (``20 um`` is ``2e-05 m``, not ``1.9999999999999998e-05``)."""
    return None if value is None else float(f"{value * factor:.15g}")


def _round(x, digits=12):
    return float(f"{x:.{digits}g}")


def first_line(exc):
    return str(exc).splitlines()[0] if str(exc) else type(exc).__name__


def load_table(path, what="--geometry"):
    """A saved :class:`GeometryTable`; a missing or unreadable file is an :class:`InputError`."""
    p = Path(path)
    if not p.is_file():
        raise InputError(f"{what} {p}: geometry file not found (a geometry.npz written by "
                         "gearopt simulate or gearopt geometry)")
    if not zipfile.is_zipfile(p):
        raise InputError(f"{what} {p}: not a GearOpt geometry table (not an NPZ file; expected "
                         "a geometry.npz written by gearopt simulate or gearopt geometry)")
    try:
        return GeometryTable.load(p)
    except (OSError, EOFError, ValueError, KeyError, TypeError, zipfile.BadZipFile) as exc:
        raise InputError(f"{what} {p}: not a readable GearOpt geometry table "
                         f"({type(exc).__name__}: {first_line(exc)})") from None


def _close(a, b, rel=1e-6):
    return abs(a - b) <= rel * max(abs(a), abs(b), 1e-30)


def _adopt_table(prep, table, g, module_mm):
    """Check a saved table against the design and take its geometry inputs."""
    where = f"{prep.where}: geometry table"
    if table.family != prep.family:
        raise InputError(f"{where}: family '{table.family}' does not match the design "
                         f"({prep.family})")
    if table.teeth != prep.teeth:
        raise InputError(f"{where}: {table.teeth} teeth, the design has {prep.teeth}")
    width = prep.pair.width if prep.pair is not None else to_si(prep.cchgp.width_mm, MM)
    helix = (prep.pair.helix_angle if prep.pair is not None
             else math.radians(prep.cchgp.helix_angle_deg))
    if not _close(table.module, module_mm * MM) or not _close(table.width, width):
        raise InputError(f"{where}: module {table.module / MM:g} mm and width "
                         f"{table.width / MM:g} mm do not match the design "
                         f"({module_mm:g} mm, {width / MM:g} mm)")
    t_helix = float(table.inputs.get("helix_angle_rad", helix))
    if abs(t_helix - helix) > 1e-9:
        raise InputError(f"{where}: helix angle {math.degrees(t_helix):g} deg does not match "
                         f"the design ({math.degrees(helix):g} deg)")
    checks = (("steps", g.steps, table.n_steps, 1),
              ("center_distance_mm", g.center_distance_mm, table.center_distance / MM, 1e-6),
              ("casing_radius_mm", g.casing_radius_mm, table.casing_radius / MM, 1e-6),
              ("opening_angle_deg", g.opening_angle_deg, math.degrees(table.opening_angle), 1e-6))
    for key, given, have, _ in checks:
        if given is not None and not _close(float(given), float(have)):
            raise InputError(f"{where}: geometry.{key} = {given:g} differs from the saved "
                             f"table's {have:g} (leave it out to use the table)")
    design = prep.design_record
    cd = (None if g.center_distance_mm is None else to_si(g.center_distance_mm, MM))
    rc = (None if g.casing_radius_mm is None else to_si(g.casing_radius_mm, MM))
    oa = (None if g.opening_angle_deg is None else math.radians(g.opening_angle_deg))
    given = {"center_distance_m": cd if cd is not None else design.get("center_distance_m"),
             "casing_radius_m": rc if rc is not None else design.get("casing_radius_m"),
             "opening_angle_rad": oa if oa is not None else design.get("opening_angle_rad"),
             "steps": g.steps}
    check_table(table, design, given, where)
    prep.steps = table.n_steps
    prep.casing_radius = table.casing_radius
    prep.opening_angle = table.opening_angle
    if prep.pair is not None:
        prep.center_distance = table.center_distance
        prep.pair = dataclasses.replace(prep.pair, center_distance=table.center_distance)


def resolved_dict(prep, table=None):
    """The fully resolved simulation (plain data) as written to ``simulation.yaml``.

    With the ``table`` used, the geometry values are the table's (the defaults the chamber
    model picked filled in), so the file reproduces the run without the table.
    """
    d = prep.spec.model_dump(mode="json")
    if table is not None:
        d["geometry"].update({
            "steps": int(table.n_steps),
            "center_distance_mm": (None if prep.family == "cchgp"
                                   else _round(table.center_distance / MM)),
            "casing_radius_mm": _round(table.casing_radius / MM),
            "opening_angle_deg": _round(math.degrees(table.opening_angle)), "file": None})
    return d
