"""Read YAML safely and remember the line of every key and list item."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from tactilemake.core.errors import SpecError

Loc = tuple[str | int, ...]
#: libyaml's parser where it is installed (about 10x faster), else the pure-Python one.
_Loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


@dataclass(frozen=True)
class YamlDoc:
    """A parsed YAML document and the 1-based line of each location in it."""

    path: str
    data: Any
    lines: dict[Loc, int] = field(default_factory=dict)

    def line(self, loc: Loc) -> int | None:
        """The line of ``loc`` or of its nearest enclosing location."""
        loc = tuple(loc)
        while loc:
            if loc in self.lines:
                return self.lines[loc]
            loc = loc[:-1]
        return self.lines.get((), None)


def format_loc(loc: Loc) -> str:
    """``('depth', 3)`` -> ``depth[3]``; ``('areas', 'sky')`` -> ``areas.sky``."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else str(part)
    return out


def nearest_line(lines: dict[str, int], field: str) -> int | None:
    """Line of ``field`` (``depth[3]``, ``areas.sky``) or of the nearest enclosing field."""
    while field:
        if field in lines:
            return lines[field]
        cut = max(field.rfind("."), field.rfind("["))
        field = field[:cut] if cut > 0 else ""
    return None


def _record(node: yaml.Node, loc: Loc, lines: dict[Loc, int], twice: list) -> None:
    if isinstance(node, yaml.MappingNode):
        for key, value in node.value:
            child = (*loc, key.value)
            line = key.start_mark.line + 1
            if child in lines:  # YAML would silently keep the last one
                twice.append((line, format_loc(child), f"duplicate key (first given at line {lines[child]})"))
                continue
            lines[child] = line
            _record(value, child, lines, twice)
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            lines[(*loc, i)] = item.start_mark.line + 1
            _record(item, (*loc, i), lines, twice)


def read_yaml(path: Path, shown: str) -> YamlDoc:
    """Parse ``path``; errors name ``shown`` (the path as the user typed it)."""
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise SpecError(shown, [(None, "", "file not found")]) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise SpecError(shown, [(None, "", f"cannot read the file ({exc})")]) from None
    loader = _Loader(text)
    try:
        node = loader.get_single_node()  # one parse gives both the data and the line numbers
        data = loader.construct_document(node) if node is not None else None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark
        line = mark.line + 1 if mark else None
        problem = exc.problem or "invalid YAML"
        raise SpecError(shown, [(line, "", f"invalid YAML: {problem}")]) from None
    except yaml.YAMLError as exc:
        raise SpecError(shown, [(None, "", f"invalid YAML: {exc}")]) from None
    finally:
        loader.dispose()
    lines: dict[Loc, int] = {(): 1}
    twice: list[tuple[int | None, str, str]] = []
    if node is not None:
        lines[()] = node.start_mark.line + 1
        _record(node, (), lines, twice)
    if twice:
        raise SpecError(shown, twice)
    return YamlDoc(shown, data, lines)
