"""Stage ``heights``: depth relations -> a layer per flat area (Reichinger et al. 2011, 4.2)."""

from __future__ import annotations

import difflib
from typing import Any

from tactilemake.core.artifacts import AreaMap, Heights
from tactilemake.core.constants import MAX_LAYERS
from tactilemake.speclang.areas import DEPTH_FIELD
from tactilemake.speclang.model import StageParams
from tactilemake.tasks.base import TaskContext

NAME = "heights"
DOC = "depth relations -> layer per flat area (fractional where a step is), relative layer per bend area"
READS = (AreaMap,)
MAKES = Heights
SPEC_FIELDS = {"depth": DEPTH_FIELD}
REQUIRES = ("areas",)


class Params(StageParams):
    pass


def values(spec: Any) -> dict[str, Any]:
    m = spec.model
    return {"floors": {name: area.min_layer for name, area in m.areas.items()}, "depth": list(m.depth)}


def check(spec: Any) -> list[tuple[str, str, str]]:
    """Relations naming unknown areas, cycles, and stacks over the layer limit: (field, where, message)."""
    from tactilemake.stages.heights import DepthCycleError, solve_heights

    m = spec.model
    known = list(m.areas)
    problems = []
    for i, entry in enumerate(m.depth):
        for rel in entry.relations:
            for name in (rel.target, rel.source):
                if name not in m.areas:
                    close = difflib.get_close_matches(name, known, n=1)
                    hint = f"did you mean {close[0]!r}? " if close else ""
                    problems.append(
                        (
                            f"depth[{i}]",
                            f"depth[{i}]",
                            f"unknown area {name!r} ({hint}known: {', '.join(known)})",
                        )
                    )
    if problems:
        return problems
    relations = [(i, rel) for i, entry in enumerate(m.depth) for rel in entry.relations]
    try:
        solved = solve_heights(
            known, [r for _, r in relations], floors={n: a.min_layer for n, a in m.areas.items()}
        )
    except DepthCycleError as exc:
        for cycle, comp in zip(exc.cycles, exc.components, strict=True):
            members = set(comp)
            idx = sorted({i for i, r in relations if r.target in members and r.source in members})
            where = ", ".join(f"depth[{i}]" for i in idx)
            extra = f" (all areas caught in it: {', '.join(comp)})" if len(comp) > len(cycle) else ""
            problems.append(
                (
                    "depth",
                    f"depth[{idx[0]}]",
                    f"depth relations form a cycle through {', '.join(cycle)}{extra}; "
                    f"relations {where}; remove or reverse one of them",
                )
            )
        return problems
    top = max(solved.values(), default=0)
    if top >= MAX_LAYERS:
        name = max(solved, key=solved.__getitem__)
        problems.append(
            (
                "depth",
                "depth",
                f"the relations stack {name!r} on layer {top}; "
                f"a diagram may have at most {MAX_LAYERS} layers",
            )
        )
    return problems


def run(ctx: TaskContext, params: Params, areas: AreaMap) -> Heights:
    from tactilemake.stages.heights import bend_problems, solve_heights

    group_of = {a.name: a.group if a.bend else 0 for a in areas.table}
    v = ctx.values
    problems = bend_problems(v["depth"], v["floors"], group_of)
    if problems:
        raise problems[0]
    relations = [rel for entry in v["depth"] for rel in entry.relations]
    floors = {n: f for n, f in v["floors"].items() if not group_of[n]}
    return Heights(solve_heights(list(v["floors"]), relations, floors=floors))
