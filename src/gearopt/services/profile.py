"""``gearopt profile DESIGN --out FILE``: the transverse gear (or tooth) outline in millimetres.

The outline comes from the analytic model (:func:`gearmodel.profiles.outline.gear_outline`: involute,
generated fillet and root arc, Sections 2.1.1-2.1.2) or from the numerical gear generator
(:func:`gearmodel.profiles.cutting.cut_involute_gear`: virtual cutting with the rack cutter, Section
2.3). The file type follows the extension: ``.csv`` (columns ``x_mm, y_mm``; a closed outline
repeats its first point at the end) or ``.dxf`` (one LWPOLYLINE per outline, in mm, closed for
the gear). For a helical design the transverse profile is written (``module_mm`` is the
transverse module). Files are written atomically.

Wiring (cli.py): ``profile_cmd.add_parser(sub)``; the parser sets ``func=run``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from gearmodel.data.design_files import load_design, read_design
from gearmodel.data.families import FAMILY_MODELS
from gearmodel.data.validation import validate_model
from gearmodel.design.pair import check_outline
from gearmodel.profiles import cchgp, cosine
from gearmodel.profiles.cutting import cut_involute_gear
from gearmodel.profiles.outline import gear_outline, tooth_outline
from gearopt.errors import InputError
from gearopt.inputs.profile import (
    DEFAULT_STEPS,
    EXTENSIONS,
    GENERATORS,
    MAX_STEPS,
    MIN_STEPS,
    PARTS,
)
from gearopt.storage.atomic import atomic_path, check_writable


def outline_mm(pair, generator="analytic", steps=DEFAULT_STEPS, part="gear"):
    """Outline ``(n, 2)`` of a :class:`gearmodel.GearPair` in mm and whether it is closed.

    Raises :class:`InputError` for a design without a module or bad options.
    """
    if pair.module is None:
        raise InputError("profile: the design has no 'module_mm'; an outline in mm needs it")
    if generator not in GENERATORS:
        raise InputError(f"profile: unknown generator '{generator}' (allowed: {', '.join(GENERATORS)})")
    if part not in PARTS:
        raise InputError(f"profile: unknown part '{part}' (allowed: {', '.join(PARTS)})")
    steps = check_steps(steps)
    args = (pair.teeth, pair.profile_shift, pair.addendum, pair.dedendum, pair.alpha_d,
            pair.alpha_c, pair.rho_d, pair.rho_c)
    if generator == "analytic":
        if part == "gear":
            pts = gear_outline(*args, n_involute=80, n_fillet=60)
        else:
            pts = tooth_outline(*args, n_involute=80, n_fillet=60)
    else:
        cut = cut_involute_gear(*args, steps=steps)
        pts = np.asarray(cut.gear.exterior.coords) if part == "gear" else cut.tooth
    closed = part == "gear"
    return np.asarray(pts, dtype=float) * (pair.module * 1e3), closed


def check_steps(steps):
    """``int(steps)`` if it is a count of cutter positions from :data:`MIN_STEPS` to
    :data:`MAX_STEPS` (simulate's limit); otherwise an :class:`InputError` naming ``--steps``."""
    steps = int(steps)
    if steps < MIN_STEPS:
        raise InputError(f"profile: --steps {steps} is too small (allowed: >= {MIN_STEPS})")
    if steps > MAX_STEPS:
        raise InputError(f"profile: --steps {steps} is too large (allowed: {MIN_STEPS} .. "
                         f"{MAX_STEPS}, as for simulate; the cutting generator's memory grows "
                         "with the steps)")
    return steps


def family_outline_mm(data, where):
    """Closed gear outline in mm of a cosine-rack or CCHGP design file."""

    model = FAMILY_MODELS[data["family"]]
    d = validate_model(model, data, where)
    if d.family == "cosine":
        if d.module_mm is None:
            raise InputError("profile: the design has no 'module_mm'; an outline in mm needs it")
        pts = np.asarray(cosine.gear_points(d.teeth, d.beta)) * d.module_mm
    else:
        d.check(f"profile: {where}")
        R = d.transverse_module_mm * d.teeth / 2.0
        pts = np.asarray(cchgp.gear_outline(R, d.teeth, np.radians(d.transverse_pressure_angle_deg)))
    if not np.allclose(pts[0], pts[-1]):
        pts = np.vstack([pts, pts[:1]])
    return pts, True


def check_out(path, overwrite):
    path = Path(path)
    ext = path.suffix.lower()
    if ext not in EXTENSIONS:
        raise InputError(f"profile: --out '{path}': unknown extension '{path.suffix}' "
                         f"(allowed: {', '.join(EXTENSIONS)})")
    if path.is_dir():
        raise InputError(f"profile: --out '{path}' is a folder (allowed: a .csv or .dxf file)")
    if path.exists() and not overwrite:
        raise InputError(f"profile: --out '{path}' exists (use --overwrite to replace it)")
    return check_writable(path, "profile: --out"), ext


def write_csv(path, pts):
    """``x_mm, y_mm`` rows, written atomically."""
    lines = ["x_mm,y_mm"] + [f"{x:.9f},{y:.9f}" for x, y in pts]
    with atomic_path(path) as tmp:
        tmp.write_text("\n".join(lines) + "\n", encoding="utf-8")


def write_dxf(path, outlines):
    """One LWPOLYLINE per ``(points, closed)`` outline [mm], written atomically with ezdxf.

    A closed outline is written without its repeated end point and flagged closed.
    """
    try:
        import ezdxf
        from ezdxf import units
    except ImportError:                       # pragma: no cover - depends on the install
        raise InputError("profile: DXF output needs the 'ezdxf' package (pip install ezdxf)") from None
    doc = ezdxf.new("R2010")
    doc.units = units.MM
    msp = doc.modelspace()
    for pts, closed in outlines:
        pts = np.asarray(pts, dtype=float)
        if closed and len(pts) > 1 and np.allclose(pts[0], pts[-1]):
            pts = pts[:-1]
        msp.add_lwpolyline([(float(x), float(y)) for x, y in pts], format="xy", close=closed)
    with atomic_path(path) as tmp:
        doc.saveas(tmp)


def write_profile(design, out, generator="analytic", steps=DEFAULT_STEPS, part="gear",
                  overwrite=False):
    """Write the outline of ``design`` in mm to ``out`` (.csv or .dxf, chosen by the
    extension); returns ``(path, points, closed)``. Bad input raises :class:`InputError`."""
    steps = DEFAULT_STEPS if steps is None else steps
    path, ext = check_out(out, overwrite)
    check_steps(steps)
    data, _ = read_design(design)
    if data.get("family") in ("cosine", "cchgp"):
        if generator != "analytic" or part != "gear":
            raise InputError(f"profile: family '{data['family']}': only --generator analytic "
                             "--part gear is available")
        pts, closed = family_outline_mm(data, design)
    else:
        pair = load_design(design)
        check_outline(pair, where=f"profile: {design}")       # before any polygon
        pts, closed = outline_mm(pair, generator, steps, part)
    if ext == ".csv":
        write_csv(path, pts)
    else:
        write_dxf(path, [(pts, closed)])
    return path, pts, closed
