"""Read YAML safely and remember the line of every key and list item."""

from __future__ import annotations

import os
import re
import stat
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from tactilemake.core.errors import SpecError

Loc = tuple[str | int, ...]
#: Largest spec or recipe file read; a spec is a few kilobytes.
MAX_YAML_BYTES = 4 << 20


class _Loader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):  # type: ignore[misc]
    """libyaml's safe loader where installed (about 10x faster), reading scalars as YAML 1.2 does:
    only true/false are booleans (``no``, ``yes``, ``on`` stay text, so an area may be called
    ``no``), and ``1e-9`` is a number, as every other language reads it."""


_Loader.yaml_implicit_resolvers = {
    first: [(tag, rx) for tag, rx in resolvers if tag != "tag:yaml.org,2002:bool"]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:bool", re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"), list("tTfF")
)
_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"),
)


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


def _record(root: yaml.Node, lines: dict[Loc, int], problems: list) -> None:
    """Line of every key and item; duplicate keys and aliases are problems. Iterative, so deep
    nesting cannot exhaust the stack, and an alias is refused rather than walked: a node reached
    twice is how the "billion laughs" bomb and recursive aliases (``&t [*t]``) work."""
    seen: set[int] = set()
    stack: list[tuple[yaml.Node, Loc]] = [(root, ())]
    while stack:
        node, loc = stack.pop()
        if id(node) in seen:
            problems.append(
                (
                    lines.get(loc, node.start_mark.line + 1),
                    format_loc(loc),
                    "YAML aliases (*name) are not allowed in specs and recipes; write the value out",
                )
            )
            return
        seen.add(id(node))
        children: list[tuple[yaml.Node, Loc]] = []
        if isinstance(node, yaml.MappingNode):
            for key, value in node.value:
                child = (*loc, key.value)
                line = key.start_mark.line + 1
                if child in lines:  # YAML would silently keep the last one
                    problems.append(
                        (line, format_loc(child), f"duplicate key (first given at line {lines[child]})")
                    )
                    continue
                lines[child] = line
                children.append((value, child))
        elif isinstance(node, yaml.SequenceNode):
            for i, item in enumerate(node.value):
                lines[(*loc, i)] = item.start_mark.line + 1
                children.append((item, (*loc, i)))
        stack.extend(reversed(children))


def read_yaml(path: Path, shown: str) -> YamlDoc:
    """Parse ``path``; errors name ``shown`` (the path as the user typed it)."""
    try:
        st = os.stat(path)
        if not stat.S_ISREG(st.st_mode):  # a FIFO would hang the build, /dev/zero fill memory
            raise SpecError(
                shown, [(None, "", "is not a regular file; a spec or recipe must be a plain file")]
            )
        if st.st_size > MAX_YAML_BYTES:
            raise SpecError(
                shown,
                [
                    (
                        None,
                        "",
                        f"is {st.st_size:,} bytes, more than a spec or recipe may be ({MAX_YAML_BYTES:,})",
                    )
                ],
            )
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise SpecError(shown, [(None, "", "file not found")]) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise SpecError(shown, [(None, "", f"cannot read the file ({exc})")]) from None
    loader = _Loader(text)
    lines: dict[Loc, int] = {(): 1}
    problems: list[tuple[int | None, str, str]] = []
    try:
        node = loader.get_single_node()  # one parse gives both the data and the line numbers
        if node is not None:
            lines[()] = node.start_mark.line + 1
            _record(node, lines, problems)
        if problems:
            raise SpecError(shown, problems)
        data = loader.construct_document(node) if node is not None else None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark
        line = mark.line + 1 if mark else None
        problem = exc.problem or "invalid YAML"
        raise SpecError(shown, [(line, "", f"invalid YAML: {problem}")]) from None
    except yaml.YAMLError as exc:
        raise SpecError(shown, [(None, "", f"invalid YAML: {exc}")]) from None
    except RecursionError:
        raise SpecError(shown, [(None, "", "invalid YAML: nested too deeply")]) from None
    finally:
        loader.dispose()
    return YamlDoc(shown, data, lines)
