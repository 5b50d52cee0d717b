"""The one safe YAML reader of pss: every input file (airplanes, campaigns) is read through :func:`load_yaml`.

On top of ``yaml.SafeLoader`` (no object construction), it rejects, with one message naming the file
(and the line where that applies):

- files larger than :data:`MAX_BYTES`, and text that is not UTF-8 (a UTF-16 or Latin-1 file says so);
- aliases (``*name``) and merge keys: an input file never needs them, and nine lines of nested aliases
  (the "billion laughs") would expand to gigabytes in any code that walks the value;
- nesting deeper than :data:`MAX_DEPTH` and more than :data:`MAX_NODES` values;
- duplicate keys in a mapping (YAML would silently keep the last one);
- syntax errors (``line L, column C``).

Numbers: besides YAML 1.1's forms, ``1e3`` and ``-2E-4`` (YAML 1.2 floats without a dot) are read as
numbers, so that a schema that refuses strings for numbers does not refuse them.

:func:`excerpt` gives a bounded text of any value for error messages.
"""

from __future__ import annotations

import re
import reprlib
from pathlib import Path
from typing import Any

import yaml
from yaml.events import AliasEvent

from .core.errors import PssError

MAX_BYTES = 1_000_000   # the largest shipped input file is a few kB
MAX_DEPTH = 32          # mappings and lists nested deeper than this are refused
MAX_NODES = 200_000     # scalars + collections in one file


class YamlError(PssError, ValueError):
    """An input file that cannot be read as YAML; the message names the file."""


def excerpt(value: Any, limit: int = 80) -> str:
    """``repr`` of ``value`` cut to about ``limit`` characters (nested containers abbreviated)."""
    r = reprlib.Repr()
    r.maxstring = r.maxother = limit
    r.maxlist = r.maxtuple = r.maxdict = r.maxset = 8
    r.maxlevel = 3
    try:
        text = r.repr(value)
    except Exception:  # a hostile __repr__ must not break an error message
        text = f"<{type(value).__name__}>"
    return text if len(text) <= limit else text[:limit - 3] + "..."


def _where(mark) -> str:
    return "" if mark is None else f" at line {mark.line + 1}, column {mark.column + 1}"


class _Refused(yaml.YAMLError):
    def __init__(self, message: str, mark=None):
        super().__init__(message)
        self.message, self.mark = message, mark


class _SafeLoader(yaml.SafeLoader):
    """SafeLoader without aliases, duplicate keys, deep nesting or huge node counts."""

    def __init__(self, stream):
        super().__init__(stream)
        self._depth = 0
        self._nodes = 0

    def compose_node(self, parent, index):
        if self.check_event(AliasEvent):
            ev = self.peek_event()
            raise _Refused(f"aliases (*{ev.anchor}) are not allowed in pss input files", ev.start_mark)
        self._nodes += 1
        if self._nodes > MAX_NODES:
            raise _Refused(f"more than {MAX_NODES} values", self.peek_event().start_mark)
        self._depth += 1
        if self._depth > MAX_DEPTH:
            raise _Refused(f"nested deeper than {MAX_DEPTH} levels", self.peek_event().start_mark)
        try:
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1

    def construct_mapping(self, node, deep=False):
        if not isinstance(node, yaml.MappingNode):
            return super().construct_mapping(node, deep)
        seen: dict = {}
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                raise _Refused("merge keys (<<) are not allowed in pss input files", key_node.start_mark)
            key = self.construct_object(key_node, deep=True)
            try:
                hash(key)
            except TypeError:
                raise _Refused("a mapping key must be a plain value", key_node.start_mark) from None
            if key in seen:
                raise _Refused(f"duplicate key {excerpt(key, 60)} (first at line {seen[key] + 1})",
                               key_node.start_mark)
            seen[key] = key_node.start_mark.line
        return super().construct_mapping(node, deep)


_SafeLoader.add_constructor("tag:yaml.org,2002:map", _SafeLoader.construct_yaml_map)
# YAML 1.2 floats without a dot (1e3, -2E-4), which YAML 1.1 reads as strings
_SafeLoader.add_implicit_resolver("tag:yaml.org,2002:float",
                                  re.compile(r"^[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)[eE][-+]?[0-9]+$"),
                                  list("-+0123456789."))


def _decode(data: bytes, name: str, error: type[Exception]) -> str:
    if data.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise error(f"{name}: the file is UTF-16; save it as UTF-8")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as err:
        line = data[:err.start].count(b"\n") + 1
        raise error(f"{name}: not UTF-8 text (byte {data[err.start]:#04x} on line {line}); "
                    "save the file as UTF-8") from None


def loads_yaml(text: str, name: str = "<string>", *, error: type[Exception] = YamlError) -> Any:
    """Parse YAML text with the rules of the module docstring; errors name ``name``."""
    if "\x00" in text:
        raise error(f"{name}: not a text file (it contains NUL bytes)")
    loader = _SafeLoader(text)
    try:
        return loader.get_single_data()
    except _Refused as err:
        raise error(f"{name}: {err.message}{_where(err.mark)}") from None
    except yaml.MarkedYAMLError as err:
        what = " ".join(x for x in (err.context, err.problem) if x) or "syntax error"
        raise error(f"{name}: not valid YAML{_where(err.problem_mark)}: {what}") from None
    except yaml.YAMLError as err:
        raise error(f"{name}: not valid YAML: {excerpt(str(err), 200)}") from None
    except RecursionError:  # belt and braces: MAX_DEPTH stops far earlier
        raise error(f"{name}: nested too deeply") from None
    finally:
        loader.dispose()


def load_yaml(path: str | Path, *, what: str = "airplane file", error: type[Exception] = YamlError) -> Any:
    """Read one YAML input file safely (module docstring). ``what`` names the kind of file in messages;
    ``error`` is the exception class raised (default :class:`YamlError`, a ``ValueError``)."""
    path = Path(path)
    try:
        with open(path, "rb") as fh:
            data = fh.read(MAX_BYTES + 1)
    except IsADirectoryError:
        raise error(f"{path}: is a folder, not a {what}") from None
    except OSError as err:
        raise error(f"{path}: cannot read {what}: {err.strerror or err}") from None
    if len(data) > MAX_BYTES:
        raise error(f"{path}: larger than the {MAX_BYTES // 1000} kB allowed for an input file")
    return loads_yaml(_decode(data, str(path), error), str(path), error=error)
