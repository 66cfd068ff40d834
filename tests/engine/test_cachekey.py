"""The shared-cache key: pinned by golden values, changed by each of its parts, and the same for
a clone of the project elsewhere."""

from __future__ import annotations

import dataclasses

import pytest

from tactilemake.engine.cachekey import SCHEMA, KeyParts, cache_key, library_versions

PARTS = KeyParts(
    stage="heights",
    task="madonna:heights",
    code="c" * 64,
    version="0.1.0",
    libraries={"numpy": "2.0.0", "scipy": "1.14.0"},
    params={},
    config="f" * 64,
    inputs={"specs/madonna/edges.svg": "e" * 64},
    upstream=[["AreaMap", {"areas.json": "a" * 64, "cut_bits.npy": "b" * 64, "labels.npy": "d" * 64}]],
    outputs=["heights.json"],
    salt="",
)
#: Change these only together with cachekey.SCHEMA: every key in every cache changes with them.
GOLDEN = "f6abca44e693aa26f6ffd73eadc486b8b41e68cf181bff8e23c69b2f5c496980"
GOLDEN_SALTED = "302501df3026e5a9222ba730c3690de9b5a50b6f05d47435b34ce952e90b4eb6"
#: The text GOLDEN hashes: sorted keys, no spaces.
CANONICAL = (
    '{"code":"'
    + "c" * 64
    + '","config":"'
    + "f" * 64
    + '","inputs":{"specs/madonna/edges.svg":"'
    + "e" * 64
    + '"},"libraries":{"numpy":"2.0.0","scipy":"1.14.0"},"outputs":["heights.json"],"params":{},"salt":"",'
    '"schema":1,"stage":"heights","task":"madonna:heights","upstream":[["AreaMap",{"areas.json":"'
    + "a" * 64
    + '","cut_bits.npy":"'
    + "b" * 64
    + '","labels.npy":"'
    + "d" * 64
    + '"}]],"version":"0.1.0"}'
)


def test_schema_is_pinned():
    assert SCHEMA == 1


def test_golden_keys():
    import hashlib

    assert hashlib.sha256(CANONICAL.encode()).hexdigest() == GOLDEN
    assert cache_key(PARTS) == GOLDEN
    assert cache_key(dataclasses.replace(PARTS, salt="2026-12 poisoned")) == GOLDEN_SALTED


@pytest.mark.parametrize(
    "change",
    [
        {"stage": "relief"},
        {"task": "madonna:heights@x"},
        {"code": "0" * 64},
        {"version": "0.2.0"},
        {"libraries": {"numpy": "2.0.1", "scipy": "1.14.0"}},
        {"params": {"kerf_mm": 0.2}},
        {"config": "0" * 64},
        {"inputs": {"specs/madonna/edges.svg": "0" * 64}},
        {
            "upstream": [
                ["AreaMap", {"areas.json": "0" * 64, "cut_bits.npy": "b" * 64, "labels.npy": "d" * 64}]
            ]
        },
        {"outputs": ["heights.json", "extra.json"]},
        {"salt": "x"},
        {"schema": 2},
    ],
    ids=lambda c: next(iter(c)),
)
def test_every_part_changes_the_key(change):
    assert cache_key(dataclasses.replace(PARTS, **change)) != GOLDEN


def test_float_sensitive_libraries_of_a_stage():
    from importlib.metadata import version

    libraries = dict(library_versions("tactilemake.tasks.areas"))
    assert libraries["numpy"] == version("numpy")
    assert libraries["scipy"] == version("scipy")
    assert libraries["pillow"] == version("pillow")  # reads the edge PNG
    assert libraries["svgelements"] == version("svgelements")  # and edge SVGs
    # heights solves with numpy and networkx: a new scipy leaves its results valid
    heights = dict(library_versions("tactilemake.tasks.heights"))
    assert "numpy" in heights and "networkx" in heights and "scipy" not in heights


def test_a_clone_elsewhere_has_the_same_keys(tmp_path):
    """Keys hold project-relative paths only: a CI machine's clone finds the entries of another's."""
    from conftest import make_project

    from tactilemake import api
    from tactilemake.engine import receipts
    from tactilemake.engine.execute import task_cache_key
    from tactilemake.tasks.catalog import catalog

    keys = []
    for where in ("one", "two/deeper"):
        project = make_project(tmp_path / where)
        tasks = api.plan(*api.load(project.root))
        areas = next(t for t in tasks if t.name == "t:areas")
        read = receipts.input_digests(project.root, areas.job.reads)
        keys.append(task_cache_key(areas.job, catalog()["areas"], read))
    assert keys[0] == keys[1]
