"""Disjoint sets over hashable items, with path halving."""

from __future__ import annotations

from collections.abc import Hashable, Iterable
from typing import Generic, TypeVar

T = TypeVar("T", bound=Hashable)


class UnionFind(Generic[T]):
    """Disjoint sets; an item not seen before is a set of its own.

    ``union(a, b)`` keeps the root of ``a``'s set unless ``keep`` ranks ``b``'s root first, so a
    caller can make the representative deterministic (e.g. the first-named area).
    """

    def __init__(self, items: Iterable[T] = (), *, rank=None):
        self._parent: dict[T, T] = {x: x for x in items}
        self._rank = rank

    def find(self, x: T) -> T:
        parent = self._parent
        parent.setdefault(x, x)
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    def union(self, a: T, b: T) -> T:
        """Join the sets of ``a`` and ``b``; return the root of the joined set."""
        ra, rb = self.find(a), self.find(b)
        if ra == rb:
            return ra
        if self._rank is not None and self._rank(rb) < self._rank(ra):
            ra, rb = rb, ra
        self._parent[rb] = ra
        return ra
