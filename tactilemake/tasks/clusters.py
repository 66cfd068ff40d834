"""Stage ``clusters``: a painting -> its watershed clusters (Furferi et al. 2014, 3.1)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

from tactilemake.core.clusters import Clusters
from tactilemake.speclang.model import Number, StageParams, at_least, at_most
from tactilemake.tasks.base import TaskContext

NAME = "clusters"
DOC = "painting -> clusters: median, opening and closing (disk of eq. 1), Prewitt, marker watershed"
MAKES = Clusters


class Params(StageParams):
    #: Radius of the disk of the opening and closing, as a fraction of the painting's shorter
    #: side (the paper's eq. 1: beta = 0.02 * min(rows, cols)).
    beta_fraction: Annotated[Number, at_least(0.001), at_most(0.5)] = 0.02
    #: Markers of the watershed: pixels whose Prewitt gradient (8-bit grey) is at most this.
    marker_gradient: Annotated[Number, at_least(0.0), at_most(3000.0)] = 20.0
    #: Clusters smaller than this many beta² pixels join the touching cluster with the nearest
    #: centroid (the paper: (beta / 4)² = 0.0625 beta²).
    merge_below_beta2: Annotated[Number, at_least(0.0)] = 0.0625


def values(spec: Any) -> dict[str, Any]:
    return {"image": spec.model.source.image}


def files(spec: Any) -> list[Path]:
    return [spec.resolve(spec.model.source.image)]


def run(ctx: TaskContext, params: Params) -> Clusters:
    from tactilemake.io.painting import read_painting
    from tactilemake.stages.segment import segment_painting

    painting = read_painting(Path(ctx.job.files[0]), ctx.values["image"])
    found = segment_painting(
        painting,
        beta_fraction=params.beta_fraction,
        marker_level=params.marker_gradient,
        merge_below=params.merge_below_beta2,
    )
    return Clusters(found.labels, found.beta_px, found.raw_count)
