"""CI shards: which exhibits shard i of N builds, and the build manifests the shards join.

``build --shard i/N`` builds the specs assigned to shard i. With seconds recorded in the shared
cache for the specs (``times/``, written by builds that may write), the specs go longest first,
each to the shard with the fewest seconds so far (a spec with no record counts as the mean of
those with one); with no seconds at all each spec goes to shard ``sha256(path) mod N + 1``, which
leaves every spec where it was when others are added. Every shard computes the same assignment
from the same records; the assignment's digest is in each shard's manifest, and
``manifest merge`` refuses shards that disagree (records that changed between their starts).

A **build manifest** (``build --manifest FILE``) lists, per spec file, the output files its
build wrote with their sha256: ``{"schema": 1, "shard": null | {...}, "exhibits": {...}}``.
Merging the manifests of all N shards gives the manifest of the unsharded build, byte for byte.
Standard library only.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

from tactilemake.core.digest import digest
from tactilemake.core.errors import TactileError

SCHEMA = 1


def parse_shard(text: str) -> tuple[int, int]:
    """``"2/4"`` -> (2, 4); a TactileError that says how to write it otherwise."""
    index, sep, count = text.partition("/")
    if sep and index.isdigit() and count.isdigit() and 1 <= int(index) <= int(count):
        return int(index), int(count)
    raise TactileError(f"--shard {text}: write i/N with 1 <= i <= N, e.g. --shard 1/4")


def _hash(name: str) -> int:
    return int(hashlib.sha256(name.encode()).hexdigest(), 16)


def assign(specs: list[str], seconds: dict[str, float], count: int) -> dict[str, int]:
    """Spec -> shard (1..count); see the module docstring."""
    if not seconds:
        return {s: _hash(s) % count + 1 for s in specs}
    mean = sum(seconds.values()) / len(seconds)
    cost = {s: seconds.get(s, mean) for s in specs}
    load = [0.0] * count
    out = {}
    for spec in sorted(specs, key=lambda s: (-cost[s], _hash(s), s)):
        shard = min(range(count), key=lambda i: (load[i], i))
        load[shard] += cost[spec]
        out[spec] = shard + 1
    return out


def assignment_digest(specs: list[str], seconds: dict[str, float], count: int) -> str:
    return digest([count, sorted(specs), {s: seconds[s] for s in sorted(seconds) if s in specs}])


def manifest(
    project: Path, exhibits: dict[str, dict[str, Any]], shard: dict[str, Any] | None = None
) -> dict[str, Any]:
    """A build manifest from ``exhibits`` (spec path -> {"name", "files"})."""
    return {"schema": SCHEMA, "shard": shard, "exhibits": {k: exhibits[k] for k in sorted(exhibits)}}


def dumps(data: dict[str, Any]) -> str:
    return json.dumps(data, indent=1, sort_keys=True) + "\n"


def merge(manifests: list[tuple[str, dict[str, Any]]]) -> dict[str, Any]:
    """The manifest of the whole build from the manifests of its shards ((file, data) pairs)."""
    if not manifests:
        raise TactileError("manifest merge: give the manifest files of the shards")
    exhibits: dict[str, Any] = {}
    first: dict[str, Any] | None = None
    seen: dict[int, str] = {}
    for name, data in manifests:
        if (
            not isinstance(data, dict)
            or data.get("schema") != SCHEMA
            or not isinstance(data.get("exhibits"), dict)
        ):
            raise TactileError(f"{name}: not a tactilemake build manifest (schema {SCHEMA})")
        shard = data.get("shard")
        if shard is not None:
            if first is None:
                first = shard
            elif (shard.get("count"), shard.get("assignment")) != (
                first.get("count"),
                first.get("assignment"),
            ):
                raise TactileError(
                    f"{name}: shard {shard.get('index')}/{shard.get('count')} was assigned its exhibits from "
                    "other timing records than the first shard (the shared cache changed while the shards "
                    "started); run the shards again"
                )
            index = shard.get("index")
            if index in seen:
                raise TactileError(f"{name}: shard {index} is given twice (also {seen[index]})")
            seen[index] = name
        for spec, entry in data["exhibits"].items():
            if spec in exhibits:
                raise TactileError(f"{name}: {spec} was built by two shards")
            exhibits[spec] = entry
    if first is not None:
        missing = sorted(set(range(1, int(first["count"]) + 1)) - set(seen))
        if missing:
            raise TactileError(
                f"manifest merge: no manifest of shard {', '.join(map(str, missing))}/{first['count']}"
            )
        lost = sorted(set(first.get("specs", [])) - set(exhibits))
        if lost:
            raise TactileError(f"manifest merge: no shard built {', '.join(lost)}")
    return {"schema": SCHEMA, "shard": None, "exhibits": {k: exhibits[k] for k in sorted(exhibits)}}
