"""Groove-layout files (YAML) read by the one input reader of :mod:`gearmodel.data.validation`:
text encoding, YAML syntax, a key given twice, a key that is not a name, a boolean or a NaN or
infinity where a number belongs are each refused in one line naming the key."""

from __future__ import annotations

from gearmodel.data.validation import NUMBERS, check_keys, check_values, read_yaml
from gearmodel.errors import InputError
from gearmodel.grooves.layouts import layout_from_mapping

__all__ = ["load_groove_layout", "read_groove_layout"]


def read_groove_layout(path):
    """The checked mapping of a groove-layout YAML file (the schema of
    :func:`gearmodel.grooves.layouts.layout_from_mapping`)."""
    data = read_yaml(path, "groove layout")
    check_keys(data, str(path))
    check_values(data, str(path), NUMBERS)
    if "kind" not in data:
        raise InputError(f"{path}: kind: required (allowed: section4.4, figure212, polygons)")
    return data


def load_groove_layout(path, pair):
    """The :class:`gearmodel.grooves.shapes.GrooveLayout` of a groove-layout file built for
    ``pair``; ``parameters["design"]`` is the file's ``design`` key. A file the reader refuses
    raises :class:`~gearmodel.errors.InputError`, a value the layout cannot be built from
    ``ValueError`` naming the key."""
    data = read_groove_layout(path)
    try:
        layout = layout_from_mapping(data, pair)
    except KeyError as exc:                   # a key its kind needs
        raise ValueError(f"{exc.args[0]}: required by kind {data.get('kind')}") from None
    except TypeError as exc:
        raise ValueError(str(exc).splitlines()[0]) from None
    layout.parameters["design"] = data.get("design")
    return layout
