"""Shipped groove layouts (YAML files in :mod:`gearmodel.data`) and their loader."""

from __future__ import annotations

import math
from importlib import resources

from shapely.ops import unary_union

from gearmodel.grooves.placement import helical_section44_layout, section44_layout
from gearmodel.grooves.shapes import (
    GrooveLayout,
    backflow_sectors,
    figure212_layout,
    polygon_groove,
)
from gearmodel.profiles.helical import helix_rotation

__all__ = ["get_groove_layout", "groove_layout_names", "layout_from_file", "layout_from_mapping"]


# ----------------------------------------------------------------------------------------
# shipped layouts
# ----------------------------------------------------------------------------------------
def _grooves_folder():
    return resources.files("gearmodel") / "data" / "grooves"


def groove_layout_names():
    """Names of the shipped groove layouts (``gear1-section8.3``, ...)."""
    folder = _grooves_folder()
    if not folder.is_dir():
        return []
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".yaml"))


def _number(data, key, default=None):
    """``float(data[key])`` (``default`` when absent or None); a value that is not a number
    raises ``ValueError`` naming the key."""
    v = data.get(key)
    if v is None:
        return default
    try:
        return float(v)
    except (TypeError, ValueError):
        raise ValueError(f"{key}: {v!r} is not a number") from None


def _length(data, key, pair, default=None):
    """Length ``key`` (module units) or ``key_mm`` (needs ``pair.module``)."""
    if key in data and f"{key}_mm" in data:
        raise ValueError(f"give one of '{key}' and '{key}_mm'")
    if f"{key}_mm" in data:
        if pair.module is None:
            raise ValueError(f"'{key}_mm' needs a pair with a module")
        return _number(data, f"{key}_mm") / (pair.module * 1e3)
    return _number(data, key, default)


def layout_from_mapping(data, pair):
    """Build a :class:`GrooveLayout` from a layout mapping (the YAML schema) for ``pair``.

    Keys: ``name``, ``source``, ``design`` (free text), ``kind`` and per kind

    * ``section4.4``: ``eta1`` (``eta``), ``eta2``, ``contact``, ``align``, ``width`` /
      ``width_mm``, ``outer`` / ``outer_mm``, ``overlap_deg`` (:func:`section44_layout` at
      the pair's centre distance);
    * ``figure212``: ``delivery`` and optionally ``suction`` mappings with ``distance``,
      ``offset``, ``width`` (module units or ``*_mm``) and ``tilt_deg``; ``symmetry``;
      ``outer`` / ``outer_mm``;
    * ``polygons``: ``delivery``, ``suction`` (both plates) or ``delivery_top``,
      ``delivery_bottom``, ``suction_top``, ``suction_bottom``, optional ``backflow`` /
      ``backflow_top`` / ``backflow_bottom``: vertex lists in ``units`` (``module`` or
      ``mm``), or lists of vertex lists for a groove of several parts.

    A helical pair gets the ``section4.4`` plates of :func:`helical_section44_layout` (as the
    simulator's ``section4.4`` keyword does). Any kind may add ``backflow_sectors``: a mapping
    ``{edge_deg (60), lead_deg, lag_deg (0), inner / inner_mm, outer / outer_mm}`` of
    :func:`gearmodel.grooves.shapes.backflow_sectors`, the same on both plates.

    ``recorded`` (constructor output kept for reference) is not read.
    """
    layout = _base_layout(data, pair)
    spec = data.get("backflow_sectors")
    if spec is None:
        return layout
    if not isinstance(spec, dict):
        raise TypeError("backflow_sectors needs a mapping (edge_deg, lead_deg, lag_deg, inner, "
                         "outer)")
    unknown = set(spec) - {"edge_deg", "lead_deg", "lag_deg", "inner", "inner_mm", "outer",
                           "outer_mm"}
    if unknown:
        raise ValueError(f"backflow_sectors: unknown key(s) {sorted(unknown)}")
    inner, outer = _length(spec, "inner", pair), _length(spec, "outer", pair)
    if inner is None or outer is None or "lead_deg" not in spec:
        raise ValueError("backflow_sectors needs lead_deg, inner (or inner_mm) and outer "
                         "(or outer_mm)")
    geom = backflow_sectors(pair.center_distance_module_units(),
                            math.radians(_number(spec, "edge_deg", 60.0)),
                            math.radians(_number(spec, "lead_deg")),
                            math.radians(_number(spec, "lag_deg", 0.0)), inner, outer)
    out = layout.with_backflow(geom)
    out.parameters["backflow_sectors"] = dict(spec)
    return out


def _base_layout(data, pair):
    """The delivery and suction grooves of a layout mapping (:func:`layout_from_mapping`)."""
    kind = data.get("kind")
    name, src = str(data.get("name", "")), str(data.get("source", ""))
    if kind == "section4.4":
        eta1 = _number(data, "eta1", _number(data, "eta", 0.0))
        kw = {"name": name, "contact": data.get("contact", "auto"),
              "align": data.get("align", "contacts"), "width": _length(data, "width", pair),
              "outer": _length(data, "outer", pair),
              "overlap": math.radians(_number(data, "overlap_deg", 0.0))}
        eta2 = _number(data, "eta2")
        if pair.helix_angle:
            rot = float(helix_rotation(pair.width, pair.helix_angle, pair.teeth, pair.module))
            return helical_section44_layout(pair, rot, eta1, eta2, source=src or
                                            "Section 4.4 placement for helical faces", **kw)
        return section44_layout(pair, eta1, eta2, source=src, **kw)
    if kind == "figure212":
        a = pair.center_distance_module_units()

        def groove(d):
            if d is None:
                return None
            return {"distance": _length(d, "distance", pair),
                    "offset": _length(d, "offset", pair, 0.0),
                    "width": _length(d, "width", pair, 2.0),
                    "tilt": math.radians(_number(d, "tilt_deg", 0.0))}

        return figure212_layout(a, groove(data["delivery"]), groove(data.get("suction")),
                                data.get("symmetry", "mirror"), _length(data, "outer", pair),
                                name=name, source=src)
    if kind == "polygons":
        units = data.get("units", "module")
        if units not in ("module", "mm"):
            raise ValueError(f"units = {units!r}: allowed 'module' or 'mm'")
        if units == "mm" and pair.module is None:
            raise ValueError("units 'mm' need a pair with a module")
        scale = 1.0 if units == "module" else 1.0 / (pair.module * 1e3)

        def poly(key, fallback):
            v = data.get(key, data.get(fallback))
            if v is None:
                return None
            if len(v) and len(v[0]) and isinstance(v[0][0], (list, tuple)):
                # a list of rings: the groove of several parts (their union)
                return unary_union([polygon_groove(ring, scale) for ring in v])
            return polygon_groove(v, scale)

        return GrooveLayout(poly("delivery_top", "delivery"), poly("delivery_bottom", "delivery"),
                            poly("suction_top", "suction"), poly("suction_bottom", "suction"),
                            poly("backflow_top", "backflow"), poly("backflow_bottom", "backflow"),
                            name=name, source=src, parameters={"kind": "polygons"})
    raise ValueError(f"groove layout kind = {kind!r}: allowed 'section4.4', 'figure212', "
                     "'polygons'")


def layout_from_file(path, pair):
    """The :class:`GrooveLayout` of a groove-layout YAML file (the schema of
    :func:`layout_from_mapping`, as the shipped ``data/grooves`` files) built for ``pair``;
    ``path`` is a path or a package resource. ``parameters["design"]`` is the file's
    ``design`` key (the design the layout was made for).

    Raises
    ------
    ValueError
        The file cannot be read or holds a value out of range.
    TypeError
        The file is not a mapping.
    """
    from pathlib import Path

    import yaml

    path = path if hasattr(path, "read_text") else Path(path)   # a Path or a package resource
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as exc:
        raise ValueError(f"cannot read {path}: {str(exc).splitlines()[0]}") from None
    if not isinstance(data, dict):
        raise TypeError(f"{path}: a mapping with a 'kind' key is needed")
    try:
        layout = layout_from_mapping(data, pair)
    except (KeyError, TypeError) as exc:
        raise ValueError(f"{path}: {exc!r}") from None
    layout.parameters["design"] = data.get("design")
    return layout


def get_groove_layout(name, pair):
    """A shipped groove layout (``data/grooves/<name>.yaml``) built for ``pair``.

    Parameters
    ----------
    name : str
        One of :func:`groove_layout_names`.
    pair : GearPair
        The pair to place the grooves for, normally the layout's design (``design`` key,
        e.g. ``gearmodel.data.design_files.load_design("gear1")``) at its centre distance; another pair
        gets the same construction rule (e.g. the same ``eta``) at its own geometry.

    Returns
    -------
    GrooveLayout
    """
    names = groove_layout_names()
    if name not in names:
        raise ValueError(f"unknown groove layout {name!r} (shipped: {', '.join(names)})")
    return layout_from_file(_grooves_folder() / f"{name}.yaml", pair)
