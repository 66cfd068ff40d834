"""The project's own configuration of the shared stage cache and the cluster executor.

Read from ``tactilemake.toml`` (tables ``[cache]`` and ``[dask]``) if the project has one, else
from ``pyproject.toml`` (``[tool.tactilemake.cache]`` and ``[tool.tactilemake.dask]``). No
table, no cache: the default build is local doit and local files, as before. Two environment
variables override the file, so one CI template serves the trusted main-branch build and the
read-only pull-request builds: ``TACTILEMAKE_CACHE_URL`` and ``TACTILEMAKE_CACHE_WRITE``
(``true``/``false``). docs/cache.md lists every key. Standard library only.
"""

from __future__ import annotations

import os
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from tactilemake.core.errors import TactileError

URL_ENV = "TACTILEMAKE_CACHE_URL"
#: The whole cache configuration as JSON, set by the exhibit builds of ``build --executor``
#: for the build they run in a scratch folder (it wins over the files and the other variables).
CONFIG_ENV = "TACTILEMAKE_CACHE_CONFIG"
WRITE_ENV = "TACTILEMAKE_CACHE_WRITE"
COMPRESSIONS = ("none", "zstd")


@dataclass(frozen=True)
class CacheConfig:
    """Where the shared cache lives and how a build uses it (plain, picklable data)."""

    url: str  # a local folder (absolute) or an fsspec URL: s3://bucket/prefix, gs://...
    write: bool = True  # False: read only (pull requests, laptops)
    salt: str = ""  # change it to start a new generation of keys (a poisoned cache)
    compression: str = "none"  # "zstd": blobs compressed, digests over the uncompressed bytes
    storage_options: dict[str, Any] = field(default_factory=dict)  # passed to fsspec

    @property
    def local(self) -> bool:
        return "://" not in self.url


@dataclass(frozen=True)
class DaskConfig:
    """How ``build --executor dask`` finds or starts its cluster."""

    address: str = ""  # tcp://scheduler:8786; "" starts a LocalCluster (or ``cluster``)
    workers: int = 0  # workers of a LocalCluster (0: one per processor)
    memory_per_exhibit: int = 0  # bytes of the MEMORY resource one exhibit takes (0: none asked)
    cluster: str = ""  # "dask_jobqueue.SLURMCluster", "dask_kubernetes.operator.KubeCluster", ...
    cluster_options: dict[str, Any] = field(default_factory=dict)  # keyword arguments of ``cluster``
    scale: int = 0  # jobs or pods to ask ``cluster`` for


@dataclass(frozen=True)
class ProjectConfig:
    cache: CacheConfig | None = None
    dask: DaskConfig = DaskConfig()
    source: str = ""  # the file the settings came from, as shown in messages


def _table(data: dict[str, Any], keys: tuple[str, ...]) -> dict[str, Any] | None:
    for key in keys:
        if not isinstance(data, dict) or key not in data:
            return None
        data = data[key]
    return data


def _problem(where: str, key: str, message: str) -> TactileError:
    return TactileError(f"{where}: {key}: {message}")


def _bool(where: str, key: str, value: Any) -> bool:
    if not isinstance(value, bool):
        raise _problem(where, key, f"expected true or false, got {value!r}")
    return value


def _str(where: str, key: str, value: Any) -> str:
    if not isinstance(value, str):
        raise _problem(where, key, f"expected a string, got {value!r}")
    return value


UNITS = {"": 1, "B": 1, "KB": 10**3, "MB": 10**6, "GB": 10**9, "TB": 10**12}
UNITS |= {"K": 2**10, "M": 2**20, "G": 2**30, "T": 2**40, "KIB": 2**10, "MIB": 2**20, "GIB": 2**30}
UNITS |= {"TIB": 2**40}


def parse_size(text: str | int) -> int:
    """``"10G"``, ``"500 MB"``, ``"2GiB"`` or a number of bytes -> bytes; ValueError if unreadable."""
    if isinstance(text, int) and not isinstance(text, bool) and text >= 0:
        return text
    if not isinstance(text, str):
        raise ValueError(f"{text!r} is not a size")
    s = text.strip().upper().replace(" ", "")
    number = s.rstrip("KMGTIB")
    unit = s[len(number) :]
    if unit not in UNITS or not number:
        raise ValueError(f"{text!r} is not a size; write it like 10G, 500MB or 2GiB")
    try:
        value = float(number)
    except ValueError:
        raise ValueError(f"{text!r} is not a size; write it like 10G, 500MB or 2GiB") from None
    if not value >= 0 or value == float("inf"):
        raise ValueError(f"{text!r} is not a size")
    return int(value * UNITS[unit])


CACHE_KEYS = ("url", "write", "salt", "compression", "storage_options")
DASK_KEYS = ("address", "workers", "memory_per_exhibit", "cluster", "cluster_options", "scale")


def _cache(project: Path, where: str, table: dict[str, Any], env: dict[str, str]) -> CacheConfig | None:
    unknown = sorted(set(table) - set(CACHE_KEYS))
    if unknown:
        raise _problem(where, unknown[0], f"unknown key; the keys are {', '.join(CACHE_KEYS)}")
    url = env.get(URL_ENV, table.get("url", ""))
    url = _str(where if URL_ENV not in env else URL_ENV, "url", url).strip()
    if not url or url.lower() in ("off", "none"):
        return None
    if url.startswith("file://"):
        url = url.removeprefix("file://")
    if "://" not in url:
        url = str((project / url).resolve())  # a relative folder is relative to the project
    write = _bool(where, "write", table.get("write", True))
    if WRITE_ENV in env:
        word = env[WRITE_ENV].strip().lower()
        if word not in ("true", "false", "1", "0", "yes", "no"):
            raise _problem(WRITE_ENV, "write", f"expected true or false, got {env[WRITE_ENV]!r}")
        write = word in ("true", "1", "yes")
    compression = _str(where, "compression", table.get("compression", "none"))
    if compression not in COMPRESSIONS:
        raise _problem(
            where, "compression", f"expected one of {', '.join(COMPRESSIONS)}, got {compression!r}"
        )
    options = table.get("storage_options", {})
    if not isinstance(options, dict):
        raise _problem(where, "storage_options", f"expected a table, got {options!r}")
    return CacheConfig(url, write, _str(where, "salt", table.get("salt", "")), compression, dict(options))


def _dask(where: str, table: dict[str, Any]) -> DaskConfig:
    unknown = sorted(set(table) - set(DASK_KEYS))
    if unknown:
        raise _problem(where, unknown[0], f"unknown key; the keys are {', '.join(DASK_KEYS)}")
    ints = {}
    for key in ("workers", "scale"):
        value = table.get(key, 0)
        if not isinstance(value, int) or isinstance(value, bool) or value < 0:
            raise _problem(where, key, f"expected a whole number >= 0, got {value!r}")
        ints[key] = value
    try:
        memory = parse_size(table.get("memory_per_exhibit", 0))
    except ValueError as exc:
        raise _problem(where, "memory_per_exhibit", str(exc)) from None
    options = table.get("cluster_options", {})
    if not isinstance(options, dict):
        raise _problem(where, "cluster_options", f"expected a table, got {options!r}")
    return DaskConfig(
        address=_str(where, "address", table.get("address", "")),
        workers=ints["workers"],
        memory_per_exhibit=memory,
        cluster=_str(where, "cluster", table.get("cluster", "")),
        cluster_options=dict(options),
        scale=ints["scale"],
    )


def load_config(project: Path, env: dict[str, str] | None = None) -> ProjectConfig:
    """The project's cache and cluster settings (see the module docstring)."""
    env = dict(os.environ if env is None else env)
    if env.get(CONFIG_ENV):
        import json

        return ProjectConfig(cache=CacheConfig(**json.loads(env[CONFIG_ENV])), source=CONFIG_ENV)
    own = project / "tactilemake.toml"
    prefix: tuple[str, ...]
    if own.is_file():
        path, prefix = own, ()
    else:
        path, prefix = project / "pyproject.toml", ("tool", "tactilemake")
    data: dict[str, Any] = {}
    if path.is_file():
        try:
            data = tomllib.loads(path.read_text(encoding="utf-8"))
        except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
            raise TactileError(f"{path.name}: not valid TOML ({exc})") from None
    shown = "[" + ".".join((*prefix, "{}")) + "]"
    cache_table = _table(data, (*prefix, "cache"))
    dask_table = _table(data, (*prefix, "dask"))
    for table, name in ((cache_table, "cache"), (dask_table, "dask")):
        if table is not None and not isinstance(table, dict):
            raise TactileError(f"{path.name}: {shown.format(name)} must be a table")
    where_cache = f"{path.name} {shown.format('cache')}"
    cache = _cache(project, where_cache, cache_table or {}, env)
    dask = _dask(f"{path.name} {shown.format('dask')}", dask_table or {})
    return ProjectConfig(cache=cache, dask=dask, source=path.name)
