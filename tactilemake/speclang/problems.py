"""pydantic's validation errors as (line, field, message) problems that point into a YAML file."""

from __future__ import annotations

import difflib
import types
import typing
from typing import Any

from pydantic import BaseModel, ValidationError

from tactilemake.speclang.yamlfile import Loc, YamlDoc, format_loc

Problem = tuple[int | None, str, str]


def unknown_key(key: object, allowed: list[str] | None) -> str:
    """'unknown key 'x'; did you mean 'y'? (allowed: ...)'."""
    hint = ""
    if allowed:
        close = difflib.get_close_matches(str(key), allowed, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        hint += f" (allowed: {', '.join(allowed)})"
    return f"unknown key {key!r}{hint}"


def _message(err: dict[str, Any], allowed: list[str] | None, known: dict[str, list[str]]) -> str:
    kind, got = err["type"], err.get("input")
    if kind == "extra_forbidden":
        return unknown_key(err["loc"][-1], allowed)
    if kind == "missing":
        return "required field is missing"
    if kind == "output_kind":
        have = got.get("kind") if isinstance(got, dict) else None
        what = f"unknown output kind {have!r}" if have else "an output needs a 'kind'"
        return f"{what} (known: {', '.join(known.get('outputs', []))})"
    if kind == "source_kind":
        return f"source needs one of: {', '.join(known.get('sources', []))}"
    msg = err["msg"]
    msg = msg.removeprefix("Value error, ")
    msg = msg[:1].lower() + msg[1:]
    if kind.startswith("value_error"):
        return msg
    return f"{msg} (got {got!r})"


def _clean_loc(err: dict[str, Any], data: Any) -> Loc:
    """Drop the union tags pydantic puts into locations, and the implicit 'seed' key."""
    loc = tuple(err["loc"])
    if err["type"] in ("output_kind", "source_kind"):
        return loc
    if len(loc) > 1 and loc[0] == "source":
        loc = loc[:1] + loc[2:]
    if len(loc) > 2 and loc[0] == "outputs":
        loc = loc[:2] + loc[3:]
    if len(loc) > 2 and loc[0] == "areas" and loc[2] == "seed":
        try:
            if isinstance(data["areas"][loc[1]], list):
                loc = loc[:2] + loc[3:]
        except (KeyError, TypeError):
            pass
    return loc


def _mapping_model(annotation: Any) -> type[BaseModel] | None:
    """M for a field typed ``dict[str, M]`` (optionally ``| None``), else None."""
    for arg in (annotation, *typing.get_args(annotation)):
        if typing.get_origin(arg) is dict:
            value = typing.get_args(arg)[1]
            value = next((a for a in typing.get_args(value) if isinstance(a, type)), value)
            if isinstance(value, type) and issubclass(value, BaseModel):
                return value
    return None


def _model_at(
    loc: Loc, data: Any, model: type[BaseModel], sources: dict[str, type]
) -> type[BaseModel] | None:
    """The model whose field set applies at ``loc`` (for 'allowed keys' hints)."""
    if len(loc) == 1:
        return model
    try:
        if loc[0] == "source" and len(loc) == 2:
            return next(m for k, m in sources.items() if k in data["source"])
        field = model.model_fields.get(str(loc[0]))
        if field is not None and len(loc) == 3:
            return _mapping_model(field.annotation)
        if loc[0] == "source":  # deeper into a source kind's own models (a CAD part's fields)
            kind = next(m for k, m in sources.items() if k in data["source"])
            return _walk(kind, loc[1:-1])
    except (KeyError, IndexError, TypeError, StopIteration):
        return None
    return None


def _walk(model: Any, loc: Loc) -> type[BaseModel] | None:
    """The model reached from ``model`` along ``loc`` through fields, dict values and items."""
    here: Any = model
    for key in loc:
        if isinstance(here, type) and issubclass(here, BaseModel):
            field = here.model_fields.get(str(key))
            if field is None:
                return None
            here = field.annotation
        else:
            here = _inner(here)
            if here is None:
                return None
        here = _unwrap(here)
    return here if isinstance(here, type) and issubclass(here, BaseModel) else None


def _unwrap(annotation: Any) -> Any:
    """``M`` from ``M | None`` or ``Annotated[M, ...]``; anything else as it is."""
    while True:
        if typing.get_origin(annotation) is typing.Annotated:
            annotation = typing.get_args(annotation)[0]
            continue
        args = [a for a in typing.get_args(annotation) if a is not type(None)]
        if typing.get_origin(annotation) in (typing.Union, types.UnionType) and len(args) == 1:
            annotation = args[0]
            continue
        return annotation


def _inner(annotation: Any) -> Any:
    """The value type of a ``dict[str, V]`` or the item type of a ``list[V]``, else None."""
    origin, args = typing.get_origin(annotation), typing.get_args(annotation)
    if origin is dict and len(args) == 2:
        return args[1]
    if origin in (list, tuple) and args and (origin is list or args[-1] is Ellipsis):
        return args[0]
    return None


def pydantic_problems(
    exc: ValidationError,
    doc: YamlDoc,
    model: type[BaseModel] | None = None,
    sources: dict[str, type] | None = None,
    outputs: list[str] | None = None,
    prefix: Loc = (),
) -> list[Problem]:
    """One (line, field, message) per pydantic error; ``prefix`` is where the data sits in ``doc``."""
    problems = []
    errors = exc.errors()
    known = {"sources": sorted(sources or {}), "outputs": sorted(outputs or [])}
    for err in errors:  # pydantic ErrorDetails: a TypedDict, read as a plain dict here
        # pydantic counts only the valid items of a sequence, so one bad output also reads
        # "should have at least 1 item ... not 0"; the item's own error is the real one.
        n = len(err["loc"])
        if err["type"] == "too_short" and any(
            len(o["loc"]) > n and o["loc"][:n] == err["loc"] for o in errors
        ):
            continue
        loc = (*prefix, *_clean_loc(dict(err), doc.data))
        allowed = None
        if err["type"] == "extra_forbidden" and model is not None:
            at = _model_at(loc, doc.data, model, sources or {}) if not prefix else model
            if at is not None:
                allowed = sorted(at.model_fields)
        problems.append((doc.line(loc), format_loc(loc), _message(dict(err), allowed, known)))
    return problems
