"""The texture of every area of a texturised pattern, chosen once and read by its relief and paper."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from tactilemake.core.artifact import Artifact


@dataclass(frozen=True)
class TextureMap(Artifact):
    """``textures[k - 1]`` is the texture (a name of the texture library) of area label k."""

    name = "textures"

    textures: tuple[str, ...]

    def to_json(self) -> dict[str, Any]:
        return {"textures": list(self.textures)}

    @classmethod
    def from_json(cls, data: dict[str, Any], arrays: dict[str, Any]) -> TextureMap:
        return cls(tuple(data["textures"]))
