"""Source kinds: what a spec's ``source`` can be. One module per kind, each declaring

    KEY          the key that tells the kind apart in YAML (``source: {edges: ...}``)
    Model        its frozen pydantic model (fields, with units in their names)
    FILES        its file fields and the suffixes each accepts
    DRAWING      the file field that problems with "the drawing" point at
    SPEC_FIELDS  top-level spec fields it adds (name -> (type, default)), e.g. pixel sizes
    check(spec)  problems that need the whole spec model: [(location, message)]
    values(spec) the spec values its reader depends on (they enter the reading task's key)

A new kind is a new module here and one line in KINDS.
"""

from __future__ import annotations

from types import ModuleType

from tactilemake.speclang.sources import cad, edges, image, mesh

#: Told apart by the first KEY found in the source mapping: an edge drawing may name its painting
#: with ``image`` too, so ``edges`` comes first.
KINDS: dict[str, ModuleType] = {m.KEY: m for m in (edges, image, mesh, cad)}


def kind_of(source: object) -> ModuleType:
    """The module of a validated source model."""
    return next(m for m in KINDS.values() if isinstance(source, m.Model))
