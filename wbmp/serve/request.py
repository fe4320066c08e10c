"""A request body to a :class:`wbmp.problem.Problem`: JSON or YAML, data only.

The body is decoded as UTF-8 and parsed with ``json`` or PyYAML's safe loader
(no Python objects, no tags that build them, no YAML aliases: a few bytes of
aliases can stand for a billion list items). Paths in the problem are confined
to the server's root (:meth:`wbmp.problem.Problem.from_dict` ``root=``) and the
planning time limit is capped. Every mistake is an
:class:`wbmp.errors.InputError` whose text is what ``wbmp solve`` prints for
the same problem in a file (without the file name).
"""

from __future__ import annotations

import json
from collections.abc import Mapping

import yaml

from wbmp.errors import InputError, describe
from wbmp.problem import Problem
from wbmp.schemas.yaml_io import parse_yaml_bytes
from wbmp.serve.limits import cap_time_limit

#: libyaml's event parser when PyYAML has it (the alias scan then costs ~1/10 of the parse)
_FAST_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
_JSON_TYPES = ("application/json", "text/json")
_YAML_TYPES = ("application/yaml", "application/x-yaml", "text/yaml", "text/x-yaml")


def body_format(content_type: str | None, raw: bytes) -> str:
    """``"json"`` or ``"yaml"``: from the Content-Type, else sniffed (``{`` starts JSON)."""
    kind = (content_type or "").split(";")[0].strip().lower()
    if kind in _JSON_TYPES or kind.endswith("+json"):
        return "json"
    if kind in _YAML_TYPES or kind.endswith("+yaml"):
        return "yaml"
    return "json" if raw.lstrip()[:1] == b"{" else "yaml"


def parse_body(raw: bytes, content_type: str | None = None) -> dict:
    """The top-level mapping of a problem body (JSON or YAML bytes).

    Raises
    ------
    InputError
        Not UTF-8 text, a syntax error, a YAML alias, or not a mapping.
    """
    if body_format(content_type, raw) == "json":
        return _parse_json(raw)
    _refuse_aliases(raw)
    return parse_yaml_bytes(raw, "problem")


def _no_duplicates(pairs):
    seen = {}
    for key, value in pairs:
        if key in seen:
            raise InputError(f"invalid JSON: duplicate key {key!r}")
        seen[key] = value
    return seen


def _parse_json(raw: bytes) -> dict:
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(
            f"not a text body (invalid UTF-8 at byte {exc.start}); expected a problem JSON"
        ) from None
    if not text.strip():
        raise InputError("the body is empty; expected a problem (JSON or YAML mapping)")
    try:
        data = json.loads(text, object_pairs_hook=_no_duplicates)
    except json.JSONDecodeError as exc:
        raise InputError(
            f"JSON syntax error at line {exc.lineno}, column {exc.colno}: {exc.msg}"
        ) from None
    except (RecursionError, ValueError) as exc:
        raise InputError(f"invalid JSON: {str(exc)[:120]}") from None
    if not isinstance(data, Mapping):
        raise InputError(f"expected a mapping at the top level, got {describe(data)}")
    return data


def _refuse_aliases(raw: bytes) -> None:
    """InputError on the first YAML alias (``*name``); syntax errors are left to the parser."""
    alias = None
    try:
        for event in yaml.parse(raw.decode("utf-8"), Loader=_FAST_LOADER):
            if isinstance(event, yaml.AliasEvent):
                alias = event
                break
    except (yaml.YAMLError, UnicodeDecodeError, RecursionError, ValueError):
        return
    if alias is not None:
        mark = alias.start_mark
        raise InputError(
            f"YAML aliases (*{alias.anchor}) are not accepted by the server, at line "
            f"{mark.line + 1}, column {mark.column + 1}; write the value out"
        )


def problem_from_body(raw: bytes, content_type: str | None, root, time_limit_cap: float):
    """A validated problem from a request body, its paths inside ``root``, time limit capped.

    Parameters
    ----------
    raw : bytes
        The request body.
    content_type : str or None
        The request's Content-Type (None: sniff).
    root : path-like
        Folder the problem's relative paths resolve in (nothing outside it is read).
    time_limit_cap : float
        Largest ``options.time_limit``, s.

    Returns
    -------
    wbmp.problem.Problem

    Raises
    ------
    InputError
    """

    data = parse_body(raw, content_type)
    return cap_time_limit(Problem.from_dict(data, root=root), time_limit_cap)
