"""Stage ``braille-relief-parts``: ``braille-relief`` for a bas-relief of an object, the labels
placed on the parts the depth view sees (``DepthView.part``, on the relief's own grid)."""

from __future__ import annotations

from tactilemake.core.depthview import DepthView
from tactilemake.core.labelledsurface import LabelledSurface
from tactilemake.core.labelset import LabelSet
from tactilemake.core.surface import ReliefSurface
from tactilemake.tasks.base import TaskContext
from tactilemake.tasks.braille_relief import Params, label_relief

NAME = "braille-relief-parts"
DOC = "relief surface + labels + depth view -> domed braille labels on the parts seen, keys with lead lines"
READS = (ReliefSurface, LabelSet, DepthView)
MAKES = LabelledSurface

__all__ = ["DOC", "MAKES", "NAME", "READS", "Params", "run"]


def run(
    ctx: TaskContext, params: Params, surface: ReliefSurface, labels: LabelSet, view: DepthView
) -> LabelledSurface:
    import numpy as np

    regions = np.asarray(view.part, dtype=np.int32) + 1  # 0 on the background
    names = {k: name for k, name in enumerate(view.names, start=1)}
    return label_relief(ctx, params, surface, labels, regions, names)
