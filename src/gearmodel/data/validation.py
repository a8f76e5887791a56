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


def _allowed(info):
    """'allowed ...' text from a field's bounds and literal choices."""
    if info is None:
        return ""
    lo = hi = None
    for m in info.metadata:
        lo = getattr(m, "ge", getattr(m, "gt", lo))
        hi = getattr(m, "le", getattr(m, "lt", hi))
    choices = getattr(info.annotation, "__args__", None)
    if lo is not None or hi is not None:
        return f" (allowed: {'' if lo is None else lo} .. {'' if hi is None else hi})"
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


def read_yaml(path, what):
    """Parsed YAML mapping of ``path``; missing files and bad YAML raise :class:`InputError`."""
    path = Path(path)
    if not path.is_file():
        raise InputError(f"{what} file not found: {path}")
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(f"{path}: not a text YAML file (byte {exc.start} is not UTF-8)") from None
    except OSError as exc:
        raise InputError(f"{path}: cannot read the {what} file: {exc.strerror or exc}") from None
    try:
        data = yaml.safe_load(text)
    except yaml.reader.ReaderError as exc:     # a control character (NUL, ...) of a binary file
        raise InputError(f"{path}: not a text YAML file (character #x{exc.character:04x} at "
                         f"position {exc.position})") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = str(getattr(exc, "problem", None) or exc).splitlines()[0]
        raise InputError(f"{path}: not valid YAML{where}: {problem}") from None
    if not isinstance(data, dict):
        raise InputError(f"{path}: expected a mapping of keys at the top level")
    return data


def validate_model(model, data, where):
    """``model(**data)`` for a pydantic ``model``; a validation error becomes one
    :class:`InputError` line that names the field and the allowed range."""
    from pydantic import ValidationError

    try:
        return model(**data)
    except ValidationError as err:
        raise InputError(format_validation_error(err, where, model)) from None
