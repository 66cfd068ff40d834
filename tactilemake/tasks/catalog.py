"""The stages recipes can name: tactilemake's own, and those installed packages add.

A recipe names stages from here only; a spec or a recipe never names code. An installed
package adds stages through the entry-point group ``tactilemake.stages``, each entry naming a
stage module. Importing the catalog imports the stage modules, which import numpy and pydantic
at module level and their algorithms (scipy, skimage, shapely...) only inside ``run``.
"""

from __future__ import annotations

import importlib
from functools import lru_cache
from typing import Any

from tactilemake.core.errors import TactileError
from tactilemake.tasks.base import Stage, complete

#: tactilemake's own stage modules. A new stage is a module in tactilemake/tasks/ and a line here.
MODULES = (
    "tactilemake.tasks.areas",
    "tactilemake.tasks.clusters",
    "tactilemake.tasks.segment",
    "tactilemake.tasks.segment_preview",
    "tactilemake.tasks.heights",
    "tactilemake.tasks.relief",
    "tactilemake.tasks.heightfield",
    "tactilemake.tasks.texture",
    "tactilemake.tasks.layers",
    "tactilemake.tasks.nest",
    "tactilemake.tasks.sheets",
    "tactilemake.tasks.layer_svgs",
    "tactilemake.tasks.guide",
    "tactilemake.tasks.label_tags",
    "tactilemake.tasks.tag_files",
    "tactilemake.tasks.drc_laser",
    "tactilemake.tasks.preview",
    "tactilemake.tasks.mesh",
    "tactilemake.tasks.shade",
    "tactilemake.tasks.manifest",
    "tactilemake.tasks.parts",
    "tactilemake.tasks.view",
    "tactilemake.tasks.bas_relief",
    "tactilemake.tasks.outline_relief",
    "tactilemake.tasks.outline_page",
    "tactilemake.tasks.outline_paper",
    "tactilemake.tasks.textures",
    "tactilemake.tasks.pattern_relief",
    "tactilemake.tasks.pattern_page",
    "tactilemake.tasks.pattern_paper",
    "tactilemake.tasks.planes",
    "tactilemake.tasks.cam",
    "tactilemake.tasks.gcode",
    "tactilemake.tasks.line_drawing",
    "tactilemake.tasks.drawing_paper",
    "tactilemake.tasks.bana_views",
    "tactilemake.tasks.drc_paper",
    "tactilemake.tasks.labels",
    "tactilemake.tasks.drc_relief",
    "tactilemake.tasks.drc_cnc",
    "tactilemake.tasks.braille_relief",
    "tactilemake.tasks.braille_relief_parts",
    "tactilemake.tasks.key_plate",
    "tactilemake.tasks.description",
    "tactilemake.tasks.description_areas",
    "tactilemake.tasks.description_parts",
)
ENTRY_POINTS = "tactilemake.stages"


def _installed() -> list[str]:
    from importlib.metadata import entry_points

    return [ep.value for ep in entry_points(group=ENTRY_POINTS)]


@lru_cache(maxsize=1)
def catalog() -> dict[str, Stage]:
    """Stage name -> stage module."""
    stages: dict[str, Stage] = {}
    for name in (*MODULES, *_installed()):
        module = complete(importlib.import_module(name))
        if module.NAME in stages:
            raise TactileError(
                f"two stage modules are called {module.NAME!r}: {module_name(stages[module.NAME])}, {name}"
            )
        stages[module.NAME] = module
    return stages


def module_name(stage: Stage) -> str:
    """The module a stage lives in (its code key is that module's)."""
    return stage.__name__  # type: ignore[attr-defined]


def spec_fields() -> dict[str, tuple[Any, Any]]:
    """The top-level spec fields the stages declare; two declarations of one name must agree."""
    fields: dict[str, tuple[Any, Any]] = {}
    for stage in catalog().values():
        for name, spec in stage.SPEC_FIELDS.items():
            if name in fields and fields[name] is not spec:
                raise TactileError(f"stage {stage.NAME!r} declares spec field {name!r} differently")
            fields[name] = spec
    return fields
