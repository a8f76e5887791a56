"""Input helpers shared by every file format: YAML reading, key checks and one-line validation
errors that name the field and the allowed range."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import yaml
from pydantic import BaseModel

from gearmodel.errors import InputError


def _one_line(text):
    return str(text).replace("\r", "\\r").replace("\n", "\\n")


def _field_at(model, loc):
    """(model class owning the last key of ``loc``, its FieldInfo or None)."""
    owner, info = model, None
    for i, key in enumerate(loc):
        fields = getattr(owner, "model_fields", None)
        if not fields or key not in fields:
            return (owner if i == len(loc) - 1 else None), None
        info = fields[key]
        if i < len(loc) - 1:
            ann = info.annotation
            if isinstance(ann, type) and issubclass(ann, BaseModel):
                owner = ann
            else:
                return None, info
    return owner, info


def _bounds(info):
    """``(lo, lo_included, hi, hi_included)`` of a field's numeric bounds (None: unbounded)."""
    lo = hi = None
    lo_in = hi_in = True
    for m in getattr(info, "metadata", ()):
        if getattr(m, "ge", None) is not None:
            lo, lo_in = m.ge, True
        if getattr(m, "gt", None) is not None:
            lo, lo_in = m.gt, False
        if getattr(m, "le", None) is not None:
            hi, hi_in = m.le, True
        if getattr(m, "lt", None) is not None:
            hi, hi_in = m.lt, False
    return lo, lo_in, hi, hi_in


def field_bounds(model, name):
    """``(lo, lo_included, hi, hi_included)`` of the field ``name`` of a pydantic ``model``."""
    return _bounds(model.model_fields[name])


def range_text(lo, hi, lo_included=True, hi_included=True):
    """``0.0 .. 90.0``, ``0.0 .. below 90.0``, ``above 0.0 .. 1000.0``, ``above 0.0``: a range
    whose excluded ends say so."""
    a = None if lo is None else (f"{lo}" if lo_included else f"above {lo}")
    b = None if hi is None else (f"{hi}" if hi_included else f"below {hi}")
    if a is not None and b is not None:
        return f"{a} .. {b}"
    if a is not None:
        return a if not lo_included else f">= {lo}"
    return b if not hi_included else f"<= {hi}"


def _allowed(info):
    """'allowed ...' text from a field's bounds and literal choices."""
    if info is None:
        return ""
    lo, lo_in, hi, hi_in = _bounds(info)
    choices = getattr(info.annotation, "__args__", None)
    if lo is not None or hi is not None:
        return f" (allowed: {range_text(lo, hi, lo_in, hi_in)})"
    if choices and all(isinstance(c, str) for c in choices):
        return f" (allowed: {', '.join(choices)})"
    return ""


def format_validation_error(err, where, model=None):
    """One line from a pydantic ``ValidationError``: the key path and what is allowed.

    With ``model`` (the validated class) an unknown key lists the keys allowed there and a
    bad value the field's allowed range or choices.
    """
    first = err.errors()[0]
    loc_parts = tuple(p for p in first.get("loc", ()) if p != "__root__")
    loc = _one_line(".".join(str(p) for p in loc_parts))
    msg = _one_line(first.get("msg", "invalid value").removeprefix("Value error, "))
    if model is not None and loc_parts:
        owner, info = _field_at(model, loc_parts)
        if first.get("type") == "extra_forbidden":
            keys = ", ".join(getattr(owner, "model_fields", {})) if owner else ""
            msg = "unknown key" + (f" (allowed keys: {keys})" if keys else "")
        elif first.get("type", "").endswith(("_parsing", "_type")) or "Input should" in msg:
            msg += _allowed(info)
    elif first.get("type") == "extra_forbidden":
        msg = "unknown key"
    more = len(err.errors()) - 1
    tail = f" (+{more} more error{'s' if more > 1 else ''})" if more else ""
    return f"{_one_line(where)}: {loc + ': ' if loc else ''}{msg}{tail}"


def json_ready(record):
    """A dict with numpy scalars turned into Python ones and non-finite floats into None."""
    out = {}
    for k, v in record.items():
        if isinstance(v, (np.floating, float)):
            v = float(v) if np.isfinite(v) else None
        elif isinstance(v, (np.bool_, bool)):
            v = bool(v)
        elif isinstance(v, np.integer):
            v = int(v)
        out[k] = v
    return out


def check_keys(data, where, path=()):
    """Raise :class:`InputError` for a mapping key that is not a string (YAML ``on:``, ``3:``)."""
    if isinstance(data, dict):
        for k, v in data.items():
            if not isinstance(k, str):
                at = ".".join(path + (repr(k),))
                raise InputError(f"{_one_line(where)}: key {_one_line(at)} is not a name "
                                 f"(YAML reads it as {type(k).__name__}; quote it)")
            check_keys(v, where, path + (k,))
    elif isinstance(data, list):
        for v in data:
            check_keys(v, where, path)


class _UniqueKeyLoader(yaml.SafeLoader):
    """PyYAML's safe loader refusing a key given twice in one mapping (the last would win)."""

    def construct_mapping(self, node, deep=False):
        seen = {}
        for key_node, _ in node.value:
            if isinstance(key_node, yaml.ScalarNode):
                key = self.construct_scalar(key_node)
                if key in seen:
                    raise _DuplicateKey(key, seen[key], key_node.start_mark.line + 1)
                seen[key] = key_node.start_mark.line + 1
        return super().construct_mapping(node, deep=deep)


class _DuplicateKey(Exception):
    def __init__(self, key, first, again):
        super().__init__(key)
        self.key, self.first, self.again = key, first, again


def read_yaml(path, what):
    """Parsed YAML mapping of ``path``; a missing file, a folder, a binary file, bad YAML and a
    key given twice raise :class:`InputError`."""
    path = Path(path)
    if path.is_dir():
        raise InputError(f"{what} file '{path}' is a folder (allowed: a YAML file"
                         f"{' or a shipped design name' if 'design' in what else ''})")
    if not path.is_file():
        raise InputError(f"{what} file not found: {path}")
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(f"{path}: not a text YAML file (byte {exc.start} is not UTF-8)") from None
    except OSError as exc:
        raise InputError(f"{path}: cannot read the {what} file: {exc.strerror or exc}") from None
    try:
        data = yaml.load(text, Loader=_UniqueKeyLoader)    # noqa: S506 (a SafeLoader)
    except _DuplicateKey as exc:
        raise InputError(f"{path}: {_one_line(exc.key)}: key given twice (lines {exc.first} "
                         f"and {exc.again}; allowed: each key once)") from None
    except yaml.reader.ReaderError as exc:     # a control character (NUL, ...) of a binary file
        raise InputError(f"{path}: not a text YAML file (character #x{exc.character:04x} at "
                         f"position {exc.position})") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = str(getattr(exc, "problem", None) or exc).splitlines()[0]
        raise InputError(f"{path}: not valid YAML{where}: {problem}") from None
    except RecursionError:
        raise InputError(f"{path}: not valid YAML: nested too deeply") from None
    if not isinstance(data, dict):
        raise InputError(f"{path}: expected a mapping of keys at the top level")
    return data


# ----------------------------------------------------------------------------------------
# values pydantic would coerce: booleans where numbers belong, NaN and infinity
# ----------------------------------------------------------------------------------------
#: the ``model`` of :func:`value_problem` for a file without a schema whose values are all
#: numbers or names (a groove layout): a boolean is refused anywhere
NUMBERS = "numbers"
_NON_FINITE = {"nan", "+nan", "-nan", "inf", "+inf", "-inf", "infinity", "+infinity",
               "-infinity", ".nan", ".inf", "+.inf", "-.inf"}


def _flat(ann):
    """The member types of an annotation (``float | None`` -> ``[float, NoneType]``)."""
    import typing

    origin = typing.get_origin(ann)
    if origin is typing.Annotated:
        return _flat(typing.get_args(ann)[0])
    if origin is typing.Union or type(ann).__name__ == "UnionType":
        return [t for a in typing.get_args(ann) for t in _flat(a)]
    return [ann]


def _numeric(types):
    return any(t in (int, float) for t in types) and bool not in types


def _child(types, value, key):
    """``(annotation or model, FieldInfo or None)`` of ``value[key]`` under ``types``."""
    import typing

    for t in types:
        if isinstance(t, type) and issubclass(t, BaseModel) and isinstance(value, dict):
            info = t.model_fields.get(key)
            return (None, None) if info is None else (info.annotation, info)
        origin, args = typing.get_origin(t), typing.get_args(t)
        if isinstance(value, dict) and origin is dict and len(args) == 2:
            return args[1], None
        if isinstance(value, list) and origin in (list, tuple, set, frozenset) and args:
            if origin is tuple and args[-1] is not Ellipsis:
                return (args[key] if key < len(args) else None), None
            return args[0], None
    return None, None


def value_problem(model, data, loc=(), info=None):
    """``(loc, text)`` of the first value of ``data`` that a pydantic ``model`` (or an
    annotation; None: any) would read wrongly, else None: a YAML boolean where a number
    belongs (``true`` -> 1), a NaN or an infinity (``.nan``, ``.inf``, ``"inf"``); ``text``
    names what was given and the field's allowed range."""
    types = [float] if model is NUMBERS else _flat(model) if model is not None else []
    if isinstance(data, bool):
        if _numeric(types):
            return loc, (f"{str(data).lower()} is a YAML boolean, not a number"
                         f"{_allowed(info) or ' (allowed: a number)'}")
        return None
    if isinstance(data, (int, float)) and types and set(types) <= {bool, type(None)}:
        return loc, f"{data!r} is a number, not a yes/no value (allowed: true, false)"
    if isinstance(data, float) and not np.isfinite(data):
        return loc, (f"{data} is not a finite number"
                     f"{_allowed(info) or ' (allowed: a finite number)'}")
    if isinstance(data, str) and data.strip().lower() in _NON_FINITE and (
            not types or float in types):
        return loc, (f"'{data}' is not a finite number"
                     f"{_allowed(info) or ' (allowed: a finite number)'}")
    items = (data.items() if isinstance(data, dict)
             else enumerate(data) if isinstance(data, (list, tuple)) else ())
    for key, value in items:
        sub, sub_info = (NUMBERS, None) if model is NUMBERS else _child(types, data, key)
        found = value_problem(sub, value, loc + (key,), sub_info)
        if found:
            return found
    return None


def check_values(data, where, model=None):
    """Raise :class:`InputError` for the first value of ``data`` that :func:`value_problem`
    finds (``model``: the pydantic class the data is for; None: numbers everywhere)."""
    found = value_problem(model, data)
    if found:
        loc, text = found
        at = ".".join(str(p) for p in loc)
        raise InputError(f"{_one_line(where)}: {_one_line(at) + ': ' if at else ''}{text}")


def validate_model(model, data, where):
    """``model(**data)`` for a pydantic ``model``; a validation error becomes one
    :class:`InputError` line that names the field and the allowed range."""
    from pydantic import ValidationError

    check_values(data, where, model)
    try:
        return model(**data)
    except ValidationError as err:
        raise InputError(format_validation_error(err, where, model)) from None
