"""The shared stage cache on a local folder: a fresh clone takes every task from it, byte for
byte; an edit recomputes only what it affects; read-only builds write nothing; evicted, damaged
and raced objects heal; what is published is checked first."""

from __future__ import annotations

import io
import json
import multiprocessing
import shutil
from pathlib import Path
from typing import Any

import pytest
from conftest import CHANGED, TASKS, make_project, tree_bytes

from tactilemake import api
from tactilemake.cli import main
from tactilemake.core.errors import TactileError
from tactilemake.engine.cache import Entry, StageCache, output_problem, sha256
from tactilemake.engine.config import CacheConfig, load_config


def configure(root: Path, url: Path | str, *, write: bool = True, extra: str = "") -> None:
    (root / "tactilemake.toml").write_text(
        f'[cache]\nurl = "{url}"\nwrite = {str(write).lower()}\n{extra}', encoding="utf-8"
    )


def build(root: Path, targets: list[str] | None = None, **options) -> dict[str, str]:
    report = api.build(root, targets or [], stream=io.StringIO(), **options)
    assert report.ok, [t.message for t in report.tasks if t.message]
    return {t.name: t.status for t in report.tasks}


def clone(where: Path, cache: Path, **options) -> Path:
    """A fresh clone of the tiny project (no out/, no doit state) using ``cache``."""
    project = make_project(where)
    configure(project.root, cache, **options)
    return project.root


@pytest.fixture(scope="module")
def warm(tmp_path_factory) -> tuple[Path, Path]:
    """The tiny project built once into a fresh cache: (its folder, the cache folder)."""
    top = tmp_path_factory.mktemp("warm")
    root = clone(top / "first", top / "cache")
    assert set(build(root).values()) == {"run"}
    return root, top / "cache"


def copy_cache(warm: tuple[Path, Path], tmp_path: Path) -> Path:
    cache = tmp_path / "cache"
    shutil.copytree(warm[1], cache)
    return cache


def entry_of(cache: Path, task: str) -> tuple[Path, dict]:
    for path in sorted((cache / "ac").glob("*.json")):
        data = json.loads(path.read_text())
        if data["task"] == task:
            return path, data
    raise AssertionError(f"no entry for {task}")


def test_a_fresh_clone_takes_every_task_from_the_cache_byte_for_byte(warm, tmp_path):
    root = clone(tmp_path / "clone", warm[1], write=False)
    assert build(root) == dict.fromkeys(TASKS, "cached")
    assert tree_bytes(root / "out" / "t") == tree_bytes(warm[0] / "out" / "t")  # receipts included
    assert set(build(root).values()) == {"up-to-date"}  # and then up to date by its own receipts


def test_one_edit_recomputes_only_the_stages_it_affects(warm, tmp_path):
    cache = copy_cache(warm, tmp_path)
    root = clone(tmp_path / "clone", cache)
    spec = root / "specs" / "t.yaml"
    spec.write_text(spec.read_text().replace('"box >2 bg"', '"box >3 bg"'))
    statuses = build(root)
    assert statuses["t:areas"] == "cached"  # it reads the drawing only
    assert {n for n, s in statuses.items() if s == "run"} == set(CHANGED)
    # another clone with the same edit now finds all of it
    again = clone(tmp_path / "again", cache, write=False)
    (again / "specs" / "t.yaml").write_text(spec.read_text())
    assert build(again) == dict.fromkeys(TASKS, "cached")
    assert tree_bytes(again / "out" / "t") == tree_bytes(root / "out" / "t")


def test_read_only_builds_write_nothing(tmp_path, monkeypatch):
    cache = tmp_path / "cache"
    root = clone(tmp_path / "pr", cache, write=False)
    assert set(build(root).values()) == {"run"}
    assert not cache.exists()
    # the environment overrides the file: a pull-request job of a project whose file says write
    other = clone(tmp_path / "pr2", cache, write=True)
    monkeypatch.setenv("TACTILEMAKE_CACHE_WRITE", "false")
    assert set(build(other).values()) == {"run"}
    assert not cache.exists()


def test_no_cache_leaves_it_alone(warm, tmp_path):
    root = clone(tmp_path / "clone", warm[1])
    assert set(build(root, cache=False).values()) == {"run"}


@pytest.mark.parametrize("damage", ["evicted", "corrupt", "truncated"])
def test_a_missing_or_damaged_blob_is_a_miss_that_heals(warm, tmp_path, damage):
    cache = copy_cache(warm, tmp_path)
    _, entry = entry_of(cache, "t:areas")
    labels = next(f for f in entry["files"] if f["name"] == "labels.npy")
    blob = cache / "cas" / labels["sha256"]
    good = blob.read_bytes()
    if damage == "evicted":
        blob.unlink()
    elif damage == "corrupt":
        blob.write_bytes(good[:-1] + bytes([good[-1] ^ 1]))
    else:
        blob.write_bytes(good[: len(good) // 2])
    root = clone(tmp_path / "clone", cache)
    statuses = build(root)
    assert statuses["t:areas"] == "run"  # the same bytes again: everything after it is a hit
    assert {n for n, s in statuses.items() if s == "cached"} == set(TASKS) - {"t:areas"}
    assert blob.read_bytes() == good  # published again
    assert build(clone(tmp_path / "next", cache)) == dict.fromkeys(TASKS, "cached")


def test_a_damaged_entry_is_a_miss_and_is_replaced(warm, tmp_path):
    cache = copy_cache(warm, tmp_path)
    path, good = entry_of(cache, "t:heights")
    path.write_text('{"schema": 1, "key": "')
    statuses = build(clone(tmp_path / "clone", cache))
    assert statuses["t:heights"] == "run" and statuses["t:areas"] == "cached"
    assert json.loads(path.read_text())["files"] == good["files"]


def test_other_bytes_for_a_key_are_reported_and_the_cached_ones_taken(warm, tmp_path, monkeypatch):
    """A stage that is not deterministic, racing another machine: the first entry wins everywhere."""
    from PIL import Image

    cache = copy_cache(warm, tmp_path)
    path, entry = entry_of(cache, "t:preview")
    other = io.BytesIO()
    Image.new("L", (4, 4), 128).save(other, format="PNG")
    data = other.getvalue()
    (cache / "cas" / sha256(data)).write_bytes(data)
    entry["files"] = [{"name": entry["files"][0]["name"], "sha256": sha256(data), "size": len(data)}]
    path.write_text(json.dumps(entry))
    real_lookup = StageCache.lookup
    monkeypatch.setattr(  # the entry appears while this build computes the preview
        StageCache, "lookup", lambda self, key: None if key == path.stem else real_lookup(self, key)
    )
    root = clone(tmp_path / "clone", cache)
    report = api.build(root, stream=io.StringIO())
    assert {t.name: t.status for t in report.tasks}["t:preview"] == "run"
    preview = root / "out" / "t" / "layered-depth-diagram" / entry["files"][0]["name"]
    assert preview.read_bytes() == data
    said = [r.text for r in report.remarks if r.task == "t:preview"]
    assert said == [
        f"t:preview made other bytes than the shared cache holds for the same key {path.stem[:12]}: the "
        "stage is not deterministic; this build takes the cached files, as every machine does (run "
        "tactilemake verify-determinism)"
    ]
    assert len(list((cache / "nondeterministic" / path.stem).glob("*.json"))) == 1
    assert json.loads(path.read_text())["files"] == entry["files"]  # the first writer's entry stays


def _race_child(url: str, data: bytes, barrier: Any, out: Path, options: dict | None, count: int) -> None:
    """Publish ``count`` keys, each at the moment the other process publishes it, with other bytes."""
    cache = StageCache(CacheConfig(url, storage_options=options or {}))
    got = []
    for i in range(count):
        barrier.wait()
        entry = cache.publish(f"{i:064x}", "stage", "t:stage", [("x.json", data)], [], 0.0)
        got.append(entry.files[0][1])
    out.write_text(json.dumps(got))


_RACE = {"a": b'{"from": "a"}', "b": b'{"from": "b"}'}


def race(
    tmp_path: Path, url: str, options: dict | None = None, method: str = "fork", count: int = 20
) -> list[str]:
    """Two processes publish the same ``count`` keys at once, with other bytes; the sha256s that won."""
    ctx = multiprocessing.get_context(method)
    barrier = ctx.Barrier(2)
    procs = [
        ctx.Process(target=_race_child, args=(url, _RACE[n], barrier, tmp_path / f"{n}.json", options, count))
        for n in "ab"
    ]
    for p in procs:
        p.start()
    for p in procs:
        p.join(120)
        assert p.exitcode == 0
    seen_a = json.loads((tmp_path / "a.json").read_text())
    seen_b = json.loads((tmp_path / "b.json").read_text())
    assert seen_a == seen_b  # every key: both processes hold the one entry that won
    return seen_a


def test_two_processes_publishing_one_key_agree_on_the_first(tmp_path):
    seen_a = race(tmp_path, str(tmp_path / "cache"))
    for i, sha in enumerate(seen_a):
        entry = Entry.parse((tmp_path / "cache" / "ac" / f"{i:064x}.json").read_bytes(), f"{i:064x}")
        assert entry is not None and entry.files[0][1] == sha
    assert not list((tmp_path / "cache").rglob("*.tmp"))


def test_published_files_are_checked():
    assert output_problem("x.json", b"") == "x.json is empty"
    assert output_problem("x.svg", b"<svg").startswith("x.svg is not well-formed XML")
    assert output_problem("x.npy", b"\x93NUMPY\x01\x00v\x00{'descr'").startswith(
        "x.npy is not a readable .npy"
    )
    # STL and 3MF through io.verify, as when a stage writes them
    header, triangle = b"\0" * 80 + (2).to_bytes(4, "little"), b"\0" * 50
    assert output_problem("x.stl", header + triangle) == "x.stl: 2 triangles announced, 50 bytes of them"
    assert output_problem("x.stl", header + triangle * 2) == ""


def test_compressed_blobs_hold_the_digest_of_their_bytes(tmp_path):
    cache = StageCache(CacheConfig(str(tmp_path), compression="zstd"))
    data = b'{"values": [' + b"0, " * 1000 + b"0]}"
    cache.publish("k" * 64, "s", "t:s", [("a.json", data)], [("note", "hi")], 1.5)
    blob = (tmp_path / "cas" / sha256(data)).read_bytes()
    assert len(blob) < len(data) / 10 and blob.startswith(b"\x28\xb5\x2f\xfd")
    entry, files = cache.lookup("k" * 64)
    assert files == [("a.json", data)] and entry.remarks == (("note", "hi"),) and entry.seconds == 1.5


@pytest.mark.parametrize(
    ("text", "env", "message"),
    [
        (
            '[cache]\nurl = "c"\nwrte = false\n',
            {},
            "tactilemake.toml [cache]: wrte: unknown key; the keys are "
            "url, write, salt, compression, storage_options",
        ),
        (
            '[cache]\nurl = "c"\nwrite = "no"\n',
            {},
            "tactilemake.toml [cache]: write: expected true or false, got 'no'",
        ),
        (
            '[cache]\nurl = "c"\ncompression = "gzip"\n',
            {},
            "tactilemake.toml [cache]: compression: expected one of none, zstd, got 'gzip'",
        ),
        (
            '[cache]\nurl = "c"\n',
            {"TACTILEMAKE_CACHE_WRITE": "maybe"},
            "TACTILEMAKE_CACHE_WRITE: write: expected true or false, got 'maybe'",
        ),
        (
            "[cache\n",
            {},
            "tactilemake.toml: not valid TOML (Expected ']' at the end of a table declaration (at line 1, "
            "column 7))",
        ),
        (
            '[dask]\nmemory_per_exhibit = "lots"\n',
            {},
            "tactilemake.toml [dask]: memory_per_exhibit: 'lots' is not "
            "a size; write it like 10G, 500MB or 2GiB",
        ),
    ],
)
def test_configuration_mistakes_name_the_file_and_key(tmp_path, text, env, message):
    (tmp_path / "tactilemake.toml").write_text(text)
    with pytest.raises(TactileError) as err:
        load_config(tmp_path, env)
    assert str(err.value) == message


def test_configuration_in_pyproject(tmp_path):
    (tmp_path / "pyproject.toml").write_text(
        '[project]\nname = "museum"\n[tool.tactilemake.cache]\nurl = "s3://bucket/tm"\nsalt = "2"\n'
        '[tool.tactilemake.cache.storage_options]\nendpoint_url = "http://127.0.0.1:9000"\n'
    )
    config = load_config(tmp_path, {})
    assert config.cache == CacheConfig(
        "s3://bucket/tm", True, "2", "none", {"endpoint_url": "http://127.0.0.1:9000"}
    )
    assert load_config(tmp_path, {"TACTILEMAKE_CACHE_URL": "off"}).cache is None
    assert load_config(tmp_path / "none", {}).cache is None  # no file, no cache: the default


def test_an_unknown_scheme_stops_the_build_before_any_task(tmp_path, capsys):
    project = make_project(tmp_path / "p")
    configure(project.root, "nosuchscheme://bucket")
    assert main(["-C", str(project.root), "build"]) == 1
    err = capsys.readouterr().err
    assert err.startswith(
        "the cache at nosuchscheme://bucket cannot be opened (Protocol not known: nosuchscheme)"
    )
    assert not (project.root / "out").exists()


def test_gc_keeps_the_most_recently_used(warm, tmp_path, capsys):
    import os

    cache = copy_cache(warm, tmp_path)
    files = sorted(p for folder in ("ac", "cas") for p in (cache / folder).iterdir())
    for age, path in enumerate(files):  # the last in this order was used last
        os.utime(path, (1_000_000 + age, 1_000_000 + age))
    sizes = [p.stat().st_size for p in files]
    keep, total = sum(sizes[-3:]), sum(sizes)
    root = clone(tmp_path / "p", cache)
    assert main(["-C", str(root), "cache", "gc", "--max-size", str(keep)]) == 0
    assert sorted(p for folder in ("ac", "cas") for p in (cache / folder).iterdir()) == files[-3:]
    assert capsys.readouterr().out == (
        f"deleted {len(files) - 3} objects ({total - keep} bytes); the cache holds {keep} bytes\n"
    )
    assert (cache / "times").is_dir()  # only blobs and entries are collected
    assert main(["-C", str(root), "cache", "gc", "--max-size", "ten"]) == 1
    assert capsys.readouterr().err == "--max-size: 'ten' is not a size; write it like 10G, 500MB or 2GiB\n"
