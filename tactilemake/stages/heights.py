"""Solve area heights from depth relations (Reichinger et al. 2011, section 4.2).

Same-height relations merge areas into one node; push-up and pull-up arrows are
solved in topological order with

    h_i = max(floor_i, max_{push j->i}(h_j + d), min_{pull j->i}(h_j - d)),

so a push-up that asks for more wins over a pull-up, and no height drops below
its floor (0 unless the spec says otherwise). Heights are whole layers (ints) unless a
relation has a fractional step (``dress >0.5 foot``, for textured reliefs).
"""

from __future__ import annotations

import graphlib
from collections.abc import Iterable, Mapping, Sequence

from tactilemake.core.errors import AreaProblem, InputProblem, RelationProblem
from tactilemake.core.relations import DepthEntry, Relation
from tactilemake.core.unionfind import UnionFind


class DepthCycleError(ValueError):
    """The relations contain cycles; ``cycles`` lists the areas on each, in order."""

    def __init__(self, cycles: list[tuple[str, ...]], components: list[tuple[str, ...]]):
        self.cycles = cycles
        self.components = components
        text = "; ".join(", ".join(c) for c in cycles)
        super().__init__(f"depth relations form a cycle through {text}")


def _merge_same(names: Sequence[str], relations: Iterable[Relation]) -> dict[str, str]:
    """Map every area to the first-named area it must share a height with."""
    order = {n: i for i, n in enumerate(names)}
    sets = UnionFind(names, rank=order.__getitem__)
    for rel in relations:
        if rel.kind == "same":
            sets.union(rel.target, rel.source)
    return {n: sets.find(n) for n in names}


def _cycles(
    nodes: Sequence[str], edges: Mapping[str, set[str]], members: Mapping[str, list[str]]
) -> DepthCycleError:
    """Describe every strongly connected component of the relation graph."""
    import networkx as nx  # only on the error path

    graph = nx.DiGraph()
    graph.add_nodes_from(nodes)
    graph.add_edges_from((s, t) for t, sources in edges.items() for s in sources)
    cycles, components = [], []
    for comp in nx.strongly_connected_components(graph):
        if len(comp) == 1 and not graph.has_edge(*(next(iter(comp)),) * 2):
            continue
        sub = graph.subgraph(comp)
        start = min(comp, key=nodes.index)
        path = [edge[0] for edge in nx.find_cycle(sub, source=start)]
        # Edges point from an area to the areas placed relative to it; walk them
        # backwards so each name is followed by the one it was placed against.
        path = path[:1] + path[1:][::-1]
        # Unfold merged nodes so the user sees every area the cycle holds.
        cycles.append(tuple(a for n in path for a in members[n]))
        components.append(tuple(sorted(a for n in comp for a in members[n])))
    order = sorted(range(len(cycles)), key=lambda i: cycles[i])
    return DepthCycleError([cycles[i] for i in order], [components[i] for i in order])


def solve_heights(
    names: Sequence[str],
    relations: Iterable[Relation],
    *,
    floors: Mapping[str, int] | None = None,
) -> dict[str, int | float]:
    """Height (in layers) of every area: an int, or a float where a fractional step reaches.

    Parameters
    ----------
    names : sequence of str
        All area names; every relation must refer to these.
    relations : iterable of Relation
        Push-up, pull-up and same-height relations.
    floors : mapping of str to int, optional
        Lowest layer per area (default 0). Merged areas take the largest floor.

    Returns
    -------
    dict of str to int or float
        Height per area, in the order of ``names``.

    Raises
    ------
    DepthCycleError
        If push-up and pull-up arrows form a cycle (areas on each cycle named).
    ValueError
        If a relation names an unknown area.
    """
    relations = list(relations)
    known = set(names)
    for rel in relations:
        for name in (rel.target, rel.source):
            if name not in known:
                raise ValueError(f"relation '{rel}' names unknown area {name!r}")
    floors = floors or {}
    root = _merge_same(names, relations)
    members: dict[str, list[str]] = {}
    for n in names:
        members.setdefault(root[n], []).append(n)
    nodes = list(members)
    floor = {r: max(floors.get(a, 0) for a in m) for r, m in members.items()}

    push: dict[str, list[tuple[str, int | float]]] = {n: [] for n in nodes}
    pull: dict[str, list[tuple[str, int | float]]] = {n: [] for n in nodes}
    preds: dict[str, set[str]] = {n: set() for n in nodes}
    for rel in relations:
        if rel.kind == "same":
            continue
        t, s = root[rel.target], root[rel.source]
        (push if rel.kind == "push" else pull)[t].append((s, rel.d))
        preds[t].add(s)

    sorter = graphlib.TopologicalSorter(preds)
    try:
        order = list(sorter.static_order())
    except graphlib.CycleError:
        raise _cycles(nodes, preds, members) from None

    height: dict[str, int | float] = {}
    for n in order:
        h: int | float = floor[n]
        if push[n]:
            h = max(h, max(height[s] + d for s, d in push[n]))
        if pull[n]:
            h = max(h, min(height[s] - d for s, d in pull[n]))
        height[n] = h
    return {a: height[root[a]] for a in names}


def bend_problems(
    entries: Sequence[DepthEntry], floors: Mapping[str, int], group_of: Mapping[str, int]
) -> list[InputProblem]:
    """Relations and floors that do not fit the bends found in the drawing.

    Relations join two flat areas or two areas of one bend (whose heights are relative,
    section 4.4), and a bend area has no floor of its own.

    Parameters
    ----------
    entries : sequence of DepthEntry
        The spec's parsed ``depth`` entries, in order (problems name them by index).
    floors : mapping of str to int
        ``min_layer`` per area.
    group_of : mapping of str to int
        Bend group of every area, 0 for flat areas.

    Returns
    -------
    list of RelationProblem and AreaProblem
    """
    problems: list[InputProblem] = []
    for index, entry in enumerate(entries):
        for rel in entry.relations:
            gt, gs = group_of[rel.target], group_of[rel.source]
            if gt == gs:
                continue
            if gt and gs:
                message = (
                    f"relation '{entry.text}' crosses bend groups: {rel.target!r} and "
                    f"{rel.source!r} lie in different bends; relate areas of one bend only"
                )
            else:
                bend, flat = (rel.target, rel.source) if gt else (rel.source, rel.target)
                message = (
                    f"relation '{entry.text}' joins bend area {bend!r} and flat area {flat!r}; "
                    "a bend takes its height from its neighbours, so relate flat areas to "
                    "flat areas and bend areas to areas of the same bend"
                )
            problems.append(RelationProblem(index, message))
    for name, floor in floors.items():
        if group_of[name] and floor:
            problems.append(
                AreaProblem(
                    name,
                    f"{name!r} is a bend area, which takes its height from its neighbours; remove min_layer",
                    part="min_layer",
                )
            )
    return problems
