"""The shared cache in an S3 bucket: a threaded moto server on 127.0.0.1 (a random port) stands in
for it; credentials and the endpoint travel in ``storage_options``."""

from __future__ import annotations

import io
import json

import pytest
from conftest import TASKS, tree_bytes
from test_cache import build, clone, race

pytest.importorskip("s3fs")
moto_server = pytest.importorskip("moto.server")


@pytest.fixture(scope="module")
def bucket():
    """s3://museum on a moto server; its storage options as a TOML table."""
    import boto3

    server = moto_server.ThreadedMotoServer(ip_address="127.0.0.1", port=0, verbose=False)
    server.start()
    host, port = server.get_host_and_port()
    endpoint = f"http://{host}:{port}"
    boto3.client(
        "s3",
        endpoint_url=endpoint,
        aws_access_key_id="test",
        aws_secret_access_key="test",
        region_name="us-east-1",
    ).create_bucket(Bucket="museum")
    options = {
        "endpoint_url": endpoint,
        "key": "test",
        "secret": "test",
        "client_kwargs": {"region_name": "us-east-1"},
    }
    yield endpoint, options
    server.stop()


def s3_table(endpoint: str) -> str:
    return (
        "[cache.storage_options]\n"
        f'endpoint_url = "{endpoint}"\nkey = "test"\nsecret = "test"\n'
        '[cache.storage_options.client_kwargs]\nregion_name = "us-east-1"\n'
    )


def test_a_fresh_clone_builds_from_the_bucket(bucket, tmp_path):
    endpoint, _ = bucket
    """The first three stages (the rest are the same calls): main writes, a pull request reads."""
    first = clone(tmp_path / "main", "s3://museum/one", extra=s3_table(endpoint))
    assert set(build(first, targets=["t:relief"]).values()) == {"run"}
    second = clone(tmp_path / "pr", "s3://museum/one", write=False, extra=s3_table(endpoint))
    assert build(second, targets=["t:relief"]) == dict.fromkeys(TASKS[:3], "cached")
    assert tree_bytes(second / "out" / "t") == tree_bytes(first / "out" / "t")


def test_two_processes_racing_on_the_bucket_agree(bucket, tmp_path):
    """S3 create-only puts (If-None-Match: *) decide: one entry per key, the same for both."""
    from tactilemake.engine.cache import StageCache
    from tactilemake.engine.config import CacheConfig

    _, options = bucket
    won = race(tmp_path, "s3://museum/race", options, count=6)
    cache = StageCache(CacheConfig("s3://museum/race", storage_options=options))
    for i, sha in enumerate(won):
        entry = cache.entry(f"{i:064x}")
        assert entry is not None and entry.files[0][1] == sha
    assert len(won) == 6
    assert {json.loads(cache.store.get(f"cas/{sha}") or b"{}")["from"] for sha in won} <= {"a", "b"}


def test_an_unreachable_bucket_is_said_and_the_build_goes_on(tmp_path):
    """A cache that cannot be read never fails a build: each task runs and says why."""
    root = clone(
        tmp_path / "p",
        "s3://museum/x",
        write=False,
        extra=s3_table("http://127.0.0.1:9") + "connect_timeout = 1\n",
    )
    from tactilemake import api

    report = api.build(root, targets=["t:areas"], stream=io.StringIO())
    assert report.ok and [t.status for t in report.tasks] == ["run"]
    said = [r.text for r in report.remarks]
    assert len(said) == 1 and said[0].startswith("the shared cache could not be read (")
