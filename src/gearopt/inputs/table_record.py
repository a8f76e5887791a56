"""What shaped a saved chamber table, and the check that a table is the one of its input.

A :class:`gearmodel.chambers.table.GeometryTable` written by gearopt (``gearopt geometry``,
``gearopt simulate``, ``gearopt map``, the API) carries in its ``inputs`` the record of
everything that shaped it, ``shaped_by`` (the whole design: every profile variable, the
module, the width, the helix angle and the design's own centre distance or casing; and the
geometry it was built with: the centre distance, the casing radius, the opening angle and the
number of steps), and ``shaped_by_sha256``, the SHA-256 of that record as canonical JSON.

A table reused for a simulation (``--geometry``, ``geometry.file``, ``api.simulate_design(...,
geometry=...)``, a map folder's ``geometry.npz``) is refused, naming what differs, when its
record is missing (a table of an older version, or built outside gearopt: rebuild it), when
the record does not match its hash (the file was altered), when its design is not the input's
(another addendum, pressure angle, fillet, profile shift, ...) or when a geometry value the
input gives (a centre distance, a casing radius, an opening angle, the steps) is not the
table's. Geometry values the input leaves out are the table's (the table fixes them).
"""

from __future__ import annotations

import hashlib
import json
import math

from gearopt.errors import InputError

__all__ = ["RECORD", "RECORD_HASH", "cchgp_design_record", "check_table", "involute_design_record",
           "record_hash", "stamp"]

#: the ``inputs`` keys of the record and of its hash
RECORD, RECORD_HASH = "shaped_by", "shaped_by_sha256"
#: relative tolerance of a design value (a float read twice from the same text is equal) and of
#: a geometry value (as the simulation file's own checks)
_DESIGN_TOL, _GEOMETRY_TOL = 1e-9, 1e-6


def _f(v):
    return None if v is None else float(v)


def involute_design_record(pair):
    """The design part of the record of an involute :class:`gearmodel.GearPair` (module
    units and radians; module, width and the pair's own centre distance in metres, None
    when absent)."""
    return {"family": "involute", "teeth": int(pair.teeth),
            "profile_shift": float(pair.profile_shift), "addendum": float(pair.addendum),
            "dedendum": float(pair.dedendum), "alpha_d_rad": float(pair.alpha_d),
            "alpha_c_rad": float(pair.alpha_c), "rho_d": float(pair.rho_d),
            "rho_c": float(pair.rho_c), "module_m": _f(pair.module), "width_m": _f(pair.width),
            "helix_angle_rad": float(pair.helix_angle),
            "center_distance_m": _f(pair.center_distance)}


def cchgp_design_record(design):
    """The design part of the record of a :class:`gearmodel.data.families.CchgpDesign` (SI
    units; the design's own casing radius and opening angle, None when absent)."""
    mm = 1e-3
    start = design.casing_opening_start_deg
    return {"family": "cchgp", "teeth": int(design.teeth),
            "transverse_module_m": design.transverse_module_mm * mm,
            "pressure_angle_rad": math.radians(design.transverse_pressure_angle_deg),
            "width_m": design.width_mm * mm, "helix_angle_rad": math.radians(design.helix_angle_deg),
            "casing_radius_m": _f(None if design.casing_radius_mm is None
                                  else design.casing_radius_mm * mm),
            "opening_angle_rad": None if start is None else math.radians(start)}


def _geometry(table):
    return {"center_distance_m": float(table.center_distance),
            "casing_radius_m": float(table.casing_radius),
            "opening_angle_rad": float(table.opening_angle), "steps": int(table.n_steps)}


def record_hash(record):
    """SHA-256 (hex) of a record as canonical JSON (sorted keys, exact floats)."""
    text = json.dumps(record, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def stamp(table, design_record):
    """Put the record of what shaped ``table`` (``design_record`` and the table's own
    geometry) and its hash into ``table.inputs``; returns ``table``."""
    record = {"design": dict(design_record), "geometry": _geometry(table)}
    table.inputs[RECORD] = record
    table.inputs[RECORD_HASH] = record_hash(record)
    return table


def _differs(a, b, tol):
    if a is None or b is None:
        return (a is None) != (b is None)
    if isinstance(a, str) or isinstance(b, str):
        return a != b
    return abs(float(a) - float(b)) > tol * max(abs(float(a)), abs(float(b)), 1e-30)


def _show(key, v):
    if v is None:
        return "none"
    if key.endswith("_rad"):
        return f"{math.degrees(v):.6g} deg"
    if key.endswith("_m"):
        return f"{v * 1e3:.6g} mm"
    return f"{v:.6g}" if isinstance(v, float) else str(v)


def _name(key):
    return key.removesuffix("_rad").removesuffix("_m")


def check_table(table, design_record, given, where):
    """Refuse ``table`` unless it was shaped by ``design_record`` and by every geometry value
    of ``given`` (``center_distance_m``, ``casing_radius_m``, ``opening_angle_rad``,
    ``steps``; None: the table's is taken); :class:`InputError` names what differs."""
    rebuild = "rebuild it: leave the saved table out"
    record, stored = table.inputs.get(RECORD), table.inputs.get(RECORD_HASH)
    if not isinstance(record, dict) or not isinstance(stored, str):
        raise InputError(f"{where}: no record of the design and geometry that shaped it (a "
                         f"table of an older gearopt, or built outside gearopt); {rebuild}")
    try:
        intact = record_hash(record) == stored
    except (TypeError, ValueError):
        intact = False
    if not intact or not isinstance(record.get("design"), dict) \
            or not isinstance(record.get("geometry"), dict):
        raise InputError(f"{where}: its record does not match its SHA-256 (the file was "
                         f"altered); {rebuild}")
    saved, geo = record["design"], record["geometry"]
    diff = [f"{_name(k)} {_show(k, saved.get(k))} (table) vs {_show(k, v)} (input)"
            for k, v in design_record.items() if _differs(saved.get(k), v, _DESIGN_TOL)]
    diff += [f"{_name(k)} {_show(k, geo.get(k))} (table) vs {_show(k, v)} (input)"
             for k, v in given.items()
             if v is not None and _differs(geo.get(k), v, 0 if k == "steps" else _GEOMETRY_TOL)]
    if diff:
        more = f" (+{len(diff) - 3} more)" if len(diff) > 3 else ""
        raise InputError(f"{where}: built for another input: {'; '.join(diff[:3])}{more} "
                         f"(allowed: the table of this design and geometry; {rebuild})")
