"""Which texture each area gets: the spec's choices, the rest by colouring the adjacency graph so
that touching areas never share a texture (Furferi et al. 2014, 3.2), with as few distinct
textures as the graph allows."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass


@dataclass(frozen=True)
class TextureChoice:
    """The outcome: a texture per label and what a person should hear about it."""

    textures: tuple[str, ...]  # textures[k - 1]: texture of label k
    #: Pairs of touching areas (by label) that share a texture; only the spec can cause one.
    clashes: tuple[tuple[int, int], ...]
    #: Textures used beyond ``max_textures`` because the graph needed them.
    extra: tuple[str, ...]


def choose_textures(
    count: int,
    touching: Sequence[tuple[int, int]],
    *,
    given: Mapping[int, str] | None = None,
    palette: Sequence[str],
    max_textures: int,
) -> TextureChoice:
    """Give each of the labels 1..``count`` a texture.

    Parameters
    ----------
    count : int
        Number of areas.
    touching : sequence of (a, b)
        Pairs of labels that share a border.
    given : mapping label -> texture, optional
        Textures the spec chose; they are kept as they are.
    palette : sequence of str
        The textures to hand out, in order of preference.
    max_textures : int
        Hand out only the first this many of ``palette`` (with those ``given``) while the
        graph allows it.

    Returns
    -------
    TextureChoice

    Notes
    -----
    Areas are coloured in DSATUR order (the area with the most differently textured
    neighbours first, ties by more neighbours, then by label), each with the first allowed
    texture no neighbour has. DSATUR colours bipartite graphs, cycles and wheels optimally and
    planar maps in few colours.
    """
    import networkx as nx

    given = dict(given or {})
    if max_textures < 1:
        raise ValueError(f"max_textures must be at least 1, got {max_textures!r}")
    for k in given:
        if not 1 <= k <= count:
            raise ValueError(f"given names label {k}, outside 1..{count}")
    graph = nx.Graph()
    graph.add_nodes_from(range(1, count + 1))
    graph.add_edges_from((a, b) for a, b in touching if a != b)
    chosen: dict[int, str] = dict(given)
    allowed = list(dict.fromkeys([*given.values(), *palette]))
    first = set(given.values())  # the spec's own choices count towards the limit
    for t in palette:
        if len(first) >= max_textures:
            break
        first.add(t)

    def saturation(k: int) -> int:
        return len({chosen[n] for n in graph[k] if n in chosen})

    extra: list[str] = []
    todo = set(range(1, count + 1)) - set(chosen)
    while todo:
        k = min(todo, key=lambda n: (-saturation(n), -graph.degree(n), n))
        near = {chosen[n] for n in graph[k] if n in chosen}
        free = [t for t in allowed if t not in near]
        pick = next((t for t in free if t in first), None)
        if pick is None:
            # The graph needs more textures than allowed: hand out the next one of the palette.
            pick = free[0] if free else allowed[0]
            if pick not in first:
                first.add(pick)
                extra.append(pick)
        chosen[k] = pick
        todo.discard(k)
    clashes = tuple(sorted((min(a, b), max(a, b)) for a, b in graph.edges if chosen[a] == chosen[b]))
    return TextureChoice(tuple(chosen[k] for k in range(1, count + 1)), clashes, tuple(extra))
