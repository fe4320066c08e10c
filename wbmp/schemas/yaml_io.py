"""Reading problem YAML: a safe loader that reads ``1e-3`` as a number, refuses duplicate
keys and turns every parse failure into one :class:`~wbmp.errors.InputError` line."""

from __future__ import annotations

import re
from collections.abc import Mapping
from pathlib import Path

import yaml

from wbmp.errors import InputError, describe


class _Loader(yaml.SafeLoader):
    """Safe YAML loader that reads ``1e-3`` as a number and rejects duplicate keys."""


class _FastLoader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):
    """:class:`_Loader` on libyaml's parser (~8x faster) when PyYAML has it; a document it
    refuses is read again by :class:`_Loader`, whose messages are the ones users see."""


def _construct_map(loader, node):
    seen = set()
    for key_node, _ in node.value:
        if isinstance(key_node, yaml.ScalarNode) and key_node.value != "<<":
            if key_node.value in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f"duplicate key {key_node.value!r}", key_node.start_mark
                )
            seen.add(key_node.value)
    yield from yaml.SafeLoader.construct_yaml_map(loader, node)


for _cls in (_Loader, _FastLoader):
    _cls.add_implicit_resolver(
        "tag:yaml.org,2002:float",
        re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
        list("-+0123456789"),
    )
    _cls.add_constructor("tag:yaml.org,2002:map", _construct_map)


def read_yaml(path: Path, what: str = "problem") -> dict:
    """Parse a YAML file whose top level must be a mapping (InputError otherwise)."""
    try:
        raw = Path(path).read_bytes()
    except OSError as exc:
        raise InputError(f"cannot read the {what} file: {exc.strerror}", file=path) from None
    return parse_yaml_bytes(raw, what, path)


def parse_yaml_bytes(raw: bytes, what: str = "problem", path=None) -> dict:
    """Parse YAML bytes (safe loader) whose top level must be a mapping.

    ``path`` (optional) is the file named in errors; ``None`` for data without a file.
    """
    if not raw.strip():
        raise InputError(
            f"the file is empty; expected a {what} mapping (key: value lines)", file=path
        )
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(
            f"not a text file (invalid UTF-8 at byte {exc.start}); expected a {what} YAML",
            file=path,
        ) from None
    if "\x00" in text:
        raise InputError(f"binary data (NUL bytes); expected a {what} YAML", file=path)
    data = _parse(text, path)
    if not isinstance(data, Mapping):
        raise InputError(
            f"expected a mapping (key: value lines) at the top level, got {describe(data)}",
            file=path,
        )
    return data


def _parse(text, path):
    try:
        return yaml.load(text, Loader=_FastLoader)  # noqa: S506 (a SafeLoader subclass)
    except (yaml.YAMLError, RecursionError, ValueError, OverflowError):
        pass  # read again below: the pure-Python parser's message names the mistake
    try:
        return yaml.load(text, Loader=_Loader)  # noqa: S506 (a SafeLoader subclass)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        what = exc.problem or exc.context or "invalid YAML"
        bad_tag = isinstance(exc, yaml.constructor.ConstructorError)
        kind = "invalid YAML" if bad_tag else "YAML syntax error"
        raise InputError(f"{kind}{where}: {what}", file=path) from None
    except (yaml.YAMLError, RecursionError, ValueError, OverflowError) as exc:
        raise InputError(
            f"YAML syntax error: {str(exc).splitlines()[0][:120]}", file=path
        ) from None
