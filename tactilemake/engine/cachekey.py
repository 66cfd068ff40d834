"""The key of one task's result in the shared cache: a Merkle key over everything that decides
the bytes it writes.

    key = sha256(canonical JSON of KeyParts)

``KeyParts`` holds the key schema, the project's salt, the stage, the task, the code key of the
stage module (:mod:`tactilemake.engine.codekeys`) and tactilemake's version, the versions of the
float-sensitive libraries the stage's code imports, its normalised parameters, its configuration
key, the digests of the input files the spec names and of every upstream artifact it reads (in
``READS`` order: the digests of that artifact's files, themselves outputs of keyed tasks, so the
keys form a chain), and its declared outputs. Keys are pinned by golden tests
(tests/engine/test_cachekey.py): a change here must bump :data:`SCHEMA`.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from functools import cache
from typing import Any

from tactilemake.core.digest import digest

#: Raise it whenever the meaning of a key or of a cache entry changes.
SCHEMA = 1

#: Libraries whose results can differ in the last bits, or in order, between versions: a new
#: version must not reuse the results of an old one. Import name -> distribution name.
FLOAT_SENSITIVE = {
    "numpy": "numpy",
    "scipy": "scipy",
    "skimage": "scikit-image",
    "shapely": "shapely",
    "networkx": "networkx",
    "PIL": "pillow",
    "trimesh": "trimesh",
    "manifold3d": "manifold3d",
    "pydelatin": "pydelatin",
    "build123d": "build123d",
    "OCP": "cadquery-ocp-novtk",
    "cairosvg": "cairosvg",
    "cairocffi": "cairocffi",
    "ezdxf": "ezdxf",
    "svgelements": "svgelements",
    "lxml": "lxml",
}


@dataclass(frozen=True)
class KeyParts:
    stage: str
    task: str  # <spec>:<stage>[@<output>]: writers record it in their files' metadata
    code: str  # code key of the stage module
    version: str  # tactilemake's version
    libraries: dict[str, str]  # distribution -> version, of the float-sensitive ones it imports
    params: Any  # the stage's Params, as JSON
    config: str  # the task's configuration key (values, format, file names, output folder, kind)
    inputs: dict[str, str]  # files the spec names: project-relative path -> sha256
    upstream: list[list[Any]]  # per artifact read: [type name, {file: sha256}]
    outputs: list[str]  # declared outputs: the artifact's files, or the writer's targets
    salt: str = ""
    schema: int = SCHEMA


def cache_key(parts: KeyParts) -> str:
    """sha256 of the canonical JSON of ``parts``."""
    return digest(asdict(parts))


@cache
def _version(distribution: str) -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version(distribution)
    except PackageNotFoundError:
        return "absent"


@cache
def library_versions(module: str) -> tuple[tuple[str, str], ...]:
    """(distribution, version) of the float-sensitive libraries that ``module`` (a stage) and the
    tactilemake modules it reaches import, anywhere in their files; sorted."""
    from tactilemake.engine.codekeys import closure, imports

    found: set[str] = set()
    for name, path in closure(module):
        found.update(dep.split(".")[0] for dep in imports(name, path))
    return tuple(
        sorted((FLOAT_SENSITIVE[n], _version(FLOAT_SENSITIVE[n])) for n in found & set(FLOAT_SENSITIVE))
    )
