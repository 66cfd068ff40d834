"""CI shards: the assignment of specs to shards, and merging the shards' manifests into the
manifest of the unsharded build."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import pytest
from conftest import SPEC, make_project
from test_cache import configure

from tactilemake.cli import main
from tactilemake.core.errors import TactileError
from tactilemake.engine.shard import assign, merge, parse_shard


def test_without_timings_a_stable_hash_decides():
    specs = [f"specs/{n}.yaml" for n in "abcdefgh"]
    where = assign(specs, {}, 3)
    assert where == {
        "specs/a.yaml": 2,
        "specs/b.yaml": 2,
        "specs/c.yaml": 2,
        "specs/d.yaml": 1,
        "specs/e.yaml": 1,
        "specs/f.yaml": 3,
        "specs/g.yaml": 1,
        "specs/h.yaml": 3,
    }
    assert all(where[s] == int(hashlib.sha256(s.encode()).hexdigest(), 16) % 3 + 1 for s in specs)
    # a new spec leaves the others where they were
    assert {
        k: v for k, v in assign([*specs, "specs/new.yaml"], {}, 3).items() if k != "specs/new.yaml"
    } == where


def test_recorded_seconds_balance_longest_first():
    seconds = {"a": 60.0, "b": 50.0, "c": 40.0, "d": 30.0, "e": 20.0, "f": 10.0}
    where = assign(list(seconds), seconds, 2)
    assert where == {"a": 1, "b": 2, "c": 2, "d": 1, "e": 1, "f": 2}
    loads = [sum(s for k, s in seconds.items() if where[k] == i) for i in (1, 2)]
    assert loads == [110.0, 100.0]
    # a spec without a record counts as the mean of the others (35 s): it comes after a, b and c,
    # when the shards hold 60 and 90 s
    assert assign([*seconds, "new"], seconds, 2)["new"] == 1


def test_shard_arguments():
    assert parse_shard("2/4") == (2, 4)
    for bad in ("0/2", "3/2", "2", "a/b", "1/0"):
        with pytest.raises(TactileError) as err:
            parse_shard(bad)
        assert str(err.value) == f"--shard {bad}: write i/N with 1 <= i <= N, e.g. --shard 1/4"


def shard_manifest(index: int, count: int, exhibits: dict, assignment: str = "x", specs=None) -> dict:
    shard = {"index": index, "count": count, "assignment": assignment, "specs": specs or ["a", "b"]}
    return {"schema": 1, "shard": shard, "exhibits": exhibits}


@pytest.mark.parametrize(
    ("manifests", "message"),
    [
        (
            [("1.json", shard_manifest(1, 2, {"a": {}})), ("2.json", shard_manifest(2, 2, {"b": {}}, "y"))],
            "2.json: shard 2/2 was assigned its exhibits from other timing records than the first shard (the "
            "shared cache changed while the shards started); run the shards again",
        ),
        ([("1.json", shard_manifest(1, 2, {"a": {}}))], "manifest merge: no manifest of shard 2/2"),
        (
            [("1.json", shard_manifest(1, 2, {"a": {}})), ("2.json", shard_manifest(2, 2, {"a": {}}))],
            "2.json: specs a was built by two shards".replace("specs a", "a"),
        ),
        (
            [("1.json", shard_manifest(1, 2, {"a": {}})), ("2.json", shard_manifest(2, 2, {}))],
            "manifest merge: no shard built b",
        ),
        ([("x.json", {"tasks": []})], "x.json: not a tactilemake build manifest (schema 1)"),
    ],
)
def test_merge_refuses_shards_that_do_not_add_up(manifests, message):
    with pytest.raises(TactileError) as err:
        merge(manifests)
    assert str(err.value) == message


def museum(root: Path, cache: Path, *, write: bool = True) -> Path:
    make_project(root)
    for name, title in (("u", "Other"),):
        (root / "specs" / f"{name}.yaml").write_text(SPEC.replace("title: Test", f"title: {title}"))
    configure(root, cache, write=write)
    return root


@pytest.mark.slow
def test_two_shards_merge_into_the_unsharded_manifest(tmp_path, capsys):
    cache = tmp_path / "cache"
    whole = museum(tmp_path / "whole", cache)
    assert main(["-C", str(whole), "build", "--manifest", str(tmp_path / "whole.json")]) == 0
    times = sorted(p.name for p in (cache / "times" / "specs").iterdir())
    assert times == ["t.yaml.json", "u.yaml.json"]  # what the shards balance by
    for i in (1, 2):  # each shard on a fresh machine
        root = museum(tmp_path / f"shard{i}", cache, write=False)
        assert (
            main(["-C", str(root), "build", "--shard", f"{i}/2", "--manifest", str(tmp_path / f"{i}.json")])
            == 0
        )
    out = capsys.readouterr().out
    assert out.count("shard 1/2: ") == 1 and out.count("shard 2/2: ") == 1
    sizes = [len(json.loads((tmp_path / f"{i}.json").read_text())["exhibits"]) for i in (1, 2)]
    assert sizes == [1, 1]  # balanced by the recorded seconds (the hash alone would put both on shard 2)
    merged = tmp_path / "merged.json"
    assert (
        main(["manifest", "merge", str(tmp_path / "1.json"), str(tmp_path / "2.json"), "-o", str(merged)])
        == 0
    )
    assert merged.read_bytes() == (tmp_path / "whole.json").read_bytes()
    whole_data = json.loads(merged.read_text())
    assert sorted(whole_data["exhibits"]) == ["specs/t.yaml", "specs/u.yaml"]
    files = whole_data["exhibits"]["specs/t.yaml"]["files"]
    assert "out/t/layered-depth-diagram/manifest.json" in files and all(len(s) == 64 for s in files.values())
