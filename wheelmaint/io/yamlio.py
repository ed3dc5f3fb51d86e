"""Safe YAML reading that remembers where every key was written.

Only PyYAML's safe loader is used, so tags that would construct Python objects are refused.
Each mapping key's line number is recorded so that validation errors can name
``file:line: field``.
"""

from __future__ import annotations

import os
import re
import stat
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from ..errors import InputError

__all__ = ["YamlDocument", "check_regular_file", "load_yaml", "read_text_file"]

MAX_YAML_BYTES = 5_000_000


class _Loader(yaml.SafeLoader):
    """Safe loader that also reads YAML 1.2 floats such as ``4.05e6`` (YAML 1.1 needs ``4.05e+6``)."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"""^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"""),
    list("-+0123456789"),
)

MAX_YAML_NODES = 2_000_000


class _DuplicateKey(Exception):
    def __init__(self, line: int, key: str, first: int):
        super().__init__(key)
        self.line, self.key, self.first = line, key, first


def check_regular_file(path: Path, *, what: str = "file", max_bytes: int | None = None) -> None:
    """Refuse, in one line, a path that is missing, unreadable, not a regular file, or too large.

    Parameters
    ----------
    path : Path
        The file.
    what : str
        What it is, for the message ("wheelsets workbook").
    max_bytes : int, optional
        The largest size accepted.
    """
    try:
        info = os.stat(path)
    except FileNotFoundError:
        raise InputError(f"{path}: {what} not found") from None
    except OSError as exc:
        raise InputError(f"{path}: cannot read {what}: {exc.strerror or exc}") from None
    if stat.S_ISDIR(info.st_mode):
        raise InputError(f"{path}: is a directory, expected a {what}")
    if not stat.S_ISREG(info.st_mode):
        raise InputError(f"{path}: is not a regular file (a device, FIFO or socket), expected a {what}")
    if max_bytes is not None and info.st_size > max_bytes:
        raise InputError(f"{path}: {what} is {info.st_size} bytes, larger than the {max_bytes}-byte limit")


def read_text_file(path: Path, *, what: str = "file", max_bytes: int | None = None) -> str:
    """Read a UTF-8 text file, turning every OS or decoding problem into one-line InputError.

    Only regular files are opened (not a directory, a device such as /dev/zero, or a FIFO, which
    would hang), and no more than ``max_bytes`` are read.
    """
    path = Path(path)
    check_regular_file(path, what=what, max_bytes=max_bytes)
    try:
        with open(path, "rb") as handle:
            raw = handle.read() if max_bytes is None else handle.read(max_bytes + 1)
    except OSError as exc:
        raise InputError(f"{path}: cannot read {what}: {exc.strerror or exc}") from None
    if max_bytes is not None and len(raw) > max_bytes:
        raise InputError(f"{path}: {what} is larger than the {max_bytes}-byte limit")
    if b"\x00" in raw:
        raise InputError(f"{path}: {what} holds binary data (NUL bytes), expected text")
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputError(f"{path}: {what} is not valid UTF-8 (byte {exc.start})") from None


@dataclass
class YamlDocument:
    """Parsed YAML data plus the 1-based line of every mapping key, by key path."""

    path: Path
    data: Any
    lines: dict[tuple, int] = field(default_factory=dict)

    def line(self, *key_path: Any) -> int | None:
        """Line of the deepest key of ``key_path`` that was recorded."""
        for end in range(len(key_path), 0, -1):
            found = self.lines.get(tuple(key_path[:end]))
            if found is not None:
                return found
        return None

    def where(self, *key_path: Any) -> str:
        """``file:line`` for error messages."""
        line = self.line(*key_path)
        return f"{self.path}:{line}" if line else f"{self.path}"


def _record_lines(node: yaml.Node, prefix: tuple, lines: dict[tuple, int], seen: set[int]) -> None:
    if id(node) in seen:  # aliases point at nodes already walked; do not expand them again
        return
    seen.add(id(node))
    if len(seen) > MAX_YAML_NODES:
        raise InputError("YAML document has too many nodes")
    if isinstance(node, yaml.MappingNode):
        seen_keys: dict[str, int] = {}
        for key_node, value_node in node.value:
            key = key_node.value if isinstance(key_node, yaml.ScalarNode) else str(key_node)
            if key in seen_keys and key != "<<":
                dotted = ".".join(str(p) for p in prefix + (key,))
                raise _DuplicateKey(key_node.start_mark.line + 1, dotted, seen_keys[key])
            seen_keys[key] = key_node.start_mark.line + 1
            lines[prefix + (key,)] = key_node.start_mark.line + 1
            _record_lines(value_node, prefix + (key,), lines, seen)
    elif isinstance(node, yaml.SequenceNode):
        for index, item in enumerate(node.value):
            lines[prefix + (index,)] = item.start_mark.line + 1
            _record_lines(item, prefix + (index,), lines, seen)


def _count_alias_expansion(node: yaml.Node, memo: dict[int, int]) -> int:
    """Size the document would have with every alias expanded (guards 'billion laughs')."""
    key = id(node)
    if key in memo:
        return memo[key]
    memo[key] = 1  # breaks recursive aliases
    if isinstance(node, yaml.MappingNode):
        total = 1 + sum(_count_alias_expansion(k, memo) + _count_alias_expansion(v, memo) for k, v in node.value)
    elif isinstance(node, yaml.SequenceNode):
        total = 1 + sum(_count_alias_expansion(item, memo) for item in node.value)
    else:
        total = 1
    memo[key] = min(total, 10 * MAX_YAML_NODES)
    return memo[key]


_STR_TAG = "tag:yaml.org,2002:str"
_NULL_TAG = "tag:yaml.org,2002:null"

#: Which values (and which mapping keys) are text whatever YAML would make of them: ``is_text(path)``
#: for the key path of a value, ``keys_are_text(path)`` for the key path of a mapping.
TextRule = Callable[[tuple], bool]


def _as_text(node: yaml.Node) -> None:
    """Read a scalar as the exact characters written (``0123`` stays "0123", ``12:30`` stays "12:30");
    a null (``~``, nothing) stays null, i.e. missing."""
    if isinstance(node, yaml.ScalarNode) and node.tag != _NULL_TAG:
        node.tag = _STR_TAG


def _untype(node: yaml.Node, prefix: tuple, is_text: TextRule, keys_are_text: TextRule, seen: set[int]) -> None:
    if id(node) in seen:
        return
    seen.add(id(node))
    if isinstance(node, yaml.MappingNode):
        text_keys = keys_are_text(prefix)
        for key_node, value_node in node.value:
            if text_keys:
                _as_text(key_node)
            key = key_node.value if isinstance(key_node, yaml.ScalarNode) else str(key_node)
            if is_text(prefix + (key,)):
                _as_text(value_node)
            _untype(value_node, prefix + (key,), is_text, keys_are_text, seen)
    elif isinstance(node, yaml.SequenceNode):
        for index, item in enumerate(node.value):
            _untype(item, prefix + (index,), is_text, keys_are_text, seen)


def _never(path: tuple) -> bool:
    return False


def load_yaml(
    path: Path, *, what: str = "YAML file", is_text: TextRule = _never, keys_are_text: TextRule = _never
) -> YamlDocument:
    """Load one YAML document safely; every failure is an :class:`InputError` naming the file.

    ``is_text(key_path)`` names the values read as the exact characters written, untyped (ids:
    ``0123``, ``12:30``, ``1_000``, ``0x1F``, ``+12``, ``yes`` are kept verbatim, not turned into
    numbers or booleans); ``keys_are_text(key_path)`` the mappings whose keys are read so.
    """
    path = Path(path)
    text = read_text_file(path, what=what, max_bytes=MAX_YAML_BYTES)
    loader = None
    try:
        loader = _Loader(text)  # the reader rejects control characters already here
        node = loader.get_single_node()
        if node is None:
            raise InputError(f"{path}: {what} is empty")
        if _count_alias_expansion(node, {}) > MAX_YAML_NODES:
            raise InputError(f"{path}: YAML aliases expand to too many nodes (alias bomb?)")
        _untype(node, (), is_text, keys_are_text, set())
        data = loader.construct_document(node)
    except InputError:
        raise
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = f":{mark.line + 1}" if mark else ""
        problem = (exc.problem or exc.context or "syntax error").strip()
        raise InputError(f"{path}{line}: invalid YAML: {problem}") from None
    except yaml.YAMLError as exc:
        raise InputError(f"{path}: invalid YAML: {str(exc).splitlines()[0]}") from None
    except RecursionError:
        raise InputError(f"{path}: YAML nesting is too deep") from None
    except (ValueError, KeyError, TypeError, AttributeError, OverflowError) as exc:
        # PyYAML's scalar constructors raise plain errors for e.g. 2024-02-30 or !!int x
        raise InputError(f"{path}: invalid YAML value: {exc}") from None
    finally:
        if loader is not None:
            loader.dispose()
    lines: dict[tuple, int] = {}
    try:
        _record_lines(node, (), lines, set())
    except _DuplicateKey as dup:
        raise InputError(f"{path}:{dup.line}: key '{dup.key}' is given twice (first on line {dup.first})") from None
    return YamlDocument(path=path, data=data, lines=lines)
