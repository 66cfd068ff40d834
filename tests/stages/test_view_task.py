"""The view stage on a part-segmented object: parts seen per sample, samples back to object
coordinates, the automatic view's note, and the artifacts' save/load round trips."""

import numpy as np
import pytest

from tactilemake.core.depthview import DepthView
from tactilemake.core.parts import PartedObject
from tactilemake.tasks import view as view_task
from tactilemake.tasks.base import Job, TaskContext


def box(lo, hi):
    import trimesh

    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    b = trimesh.creation.box(extents=hi - lo)
    b.apply_translation((lo + hi) / 2)
    return np.asarray(b.vertices), np.asarray(b.faces)


def two_boxes() -> PartedObject:
    """'block' 40 x 10 x 20 mm, and 'knob' 10 x 5 x 10 mm in front of its left half."""
    return PartedObject.from_parts(
        [("block", *box((0, 0, 0), (40, 10, 20))), ("knob", *box((5, -5, 5), (15, 0, 15)))],
        [True, True],
        source="test",
    )


def context(tmp_path) -> TaskContext:
    job = Job("t:view", "view", "t", "specs/t.yaml", {}, None, None, (), (), str(tmp_path), "key")
    return TaskContext(job, "inputs-key")


def test_front_view_parts_heights_and_points(tmp_path):
    ctx = context(tmp_path)
    dv = view_task.run(ctx, view_task.Params(view="front", pixel_mm=0.5, margin_mm=2), two_boxes())
    assert dv.names == ("block", "knob")
    assert dv.direction == (0.0, 1.0, 0.0) and dv.right == (1.0, 0.0, 0.0) and dv.up == (0.0, 0.0, 1.0)
    assert dv.origin_mm == (-2.0, -2.0) and dv.far_mm == 10.0 and dv.depth_mm == 15.0
    rows, cols = dv.height_mm.shape
    assert (rows, cols) == (49, 89)

    def at(x, z):  # the sample at object (x, z)
        return rows - 1 - round((z + 2) / 0.5), round((x + 2) / 0.5)

    assert dv.part[at(10, 10)] == 1 and dv.height_mm[at(10, 10)] == 15.0  # the knob's face, y = -5
    assert dv.part[at(30, 10)] == 0 and dv.height_mm[at(30, 10)] == 10.0  # the block's face, y = 0
    assert dv.part[at(-1, 10)] == -1 and dv.height_mm[at(-1, 10)] == 0.0
    r, c = np.nonzero(dv.covered)
    p = dv.points_mm(r, c)
    on_knob = dv.part[r, c] == 1
    np.testing.assert_allclose(p[on_knob, 1], -5.0)
    np.testing.assert_allclose(p[~on_knob, 1], 0.0)
    assert p[:, 0].min() == 0.0 and p[:, 0].max() == 40.0 and p[:, 2].max() == 20.0
    assert ctx.remarks == []


def test_auto_view_notes_its_choice(tmp_path):
    ctx = context(tmp_path)
    dv = view_task.run(ctx, view_task.Params(pixel_mm=1.0), two_boxes())
    # The long side faces the front; azimuth 0 and 180 tie, and the first wins.
    assert dv.direction == (0.0, 1.0, 0.0)
    ((level, text),) = ctx.remarks
    assert level == "note" and text.startswith(
        "view auto: azimuth 0 deg, elevation 0 deg, the longest silhouette of 24"
    )


def test_a_zero_direction_is_refused():
    from pydantic import ValidationError

    with pytest.raises(ValidationError, match=r"a view direction \[x, y, z\] must not be \[0, 0, 0\]"):
        view_task.Params(view=(0, 0, 0))


def test_artifacts_round_trip(tmp_path):
    obj = two_boxes()
    obj.save(tmp_path / "parts")
    back = PartedObject.load(tmp_path / "parts")
    assert back.names == obj.names and back.closed == (True, True) and back.source == "test"
    for name in obj.names:
        np.testing.assert_array_equal(back.part(name)[0], obj.part(name)[0])
        np.testing.assert_array_equal(back.part(name)[1], obj.part(name)[1])
    dv = view_task.run(context(tmp_path), view_task.Params(view="top", pixel_mm=1.0), obj)
    dv.save(tmp_path / "view")
    again = DepthView.load(tmp_path / "view")
    np.testing.assert_array_equal(again.height_mm, dv.height_mm)
    np.testing.assert_array_equal(again.part, dv.part)
    assert again.to_json() == dv.to_json()
