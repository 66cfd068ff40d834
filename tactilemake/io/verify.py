"""A writer's file, checked before it is called built: it must parse as what its name says."""

from __future__ import annotations

import io
import json


def check_file(name: str, data: bytes) -> None:
    """Raise ValueError if ``data`` is not a readable file of the kind ``name`` ends in."""
    suffix = name.rsplit(".", 1)[-1].lower()
    if suffix == "svg":
        import xml.etree.ElementTree as ET

        try:
            root = ET.fromstring(data)
        except ET.ParseError as exc:
            raise ValueError(f"{name} is not well-formed XML ({exc})") from None
        if root.tag != "{http://www.w3.org/2000/svg}svg":
            raise ValueError(f"{name} has no <svg> root")
    elif suffix == "json":
        try:
            json.loads(data)
        except ValueError as exc:
            raise ValueError(f"{name} is not valid JSON ({exc})") from None
    elif suffix == "pdf":
        if not data.startswith(b"%PDF-") or b"%%EOF" not in data[-1024:]:
            raise ValueError(f"{name} is not a complete PDF")
    elif suffix == "png":
        from PIL import Image

        try:
            with Image.open(io.BytesIO(data)) as im:
                im.verify()
        except Exception as exc:  # PIL raises many kinds on a broken image
            raise ValueError(f"{name} is not a readable PNG ({exc})") from None
    elif suffix == "dxf":
        head, tail = data[:64].split(), data[-64:].split()
        if head[:2] != [b"0", b"SECTION"] or tail[-2:] != [b"0", b"EOF"]:
            raise ValueError(f"{name} is not a complete DXF file")
    elif suffix == "md":
        try:
            text = data.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise ValueError(f"{name} is not UTF-8 text ({exc})") from None
        if not text.startswith("# ") or "\0" in text:
            raise ValueError(f"{name} is not a Markdown document (no '# ' title on its first line)")
    elif suffix == "stl":
        _check_stl(name, data)
    elif suffix == "3mf":
        _check_3mf(name, data)

    elif suffix == "md":
        _check_markdown(name, data)
    elif suffix == "wav":
        _check_wav(name, data)
    elif suffix == "nc":
        from tactilemake.io.gcode import parse_gcode

        try:
            parse_gcode(data.decode("ascii"))
        except ValueError as exc:  # GcodeError, or bytes that are not ASCII
            raise ValueError(f"{name} is not a G-code program these tools read ({exc})") from None


def _check_markdown(name: str, data: bytes) -> None:
    """UTF-8 text that opens with a level-1 heading (``# Title``) and ends in a newline."""
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ValueError(f"{name} is not UTF-8 text ({exc})") from None
    if not text.startswith("# ") or not text.endswith("\n"):
        raise ValueError(f"{name} does not open with a '# ' heading and end in a newline")


def _check_wav(name: str, data: bytes) -> None:
    """A RIFF WAVE file the standard library reads, holding whole frames."""
    import wave

    try:
        with wave.open(io.BytesIO(data)) as w:
            frames = w.getnframes()
            got = len(w.readframes(frames)) if frames else 0
            size = w.getsampwidth() * w.getnchannels()
    except (wave.Error, EOFError) as exc:
        raise ValueError(f"{name} is not a readable WAV file ({exc})") from None
    if frames == 0 or got != frames * size:
        raise ValueError(f"{name} holds {got} bytes of sound, not the {frames * size} its header gives")


def _check_stl(name: str, data: bytes) -> None:
    """A binary STL: its triangle count matches its length, and every number is finite."""
    import numpy as np

    if len(data) < 84:
        raise ValueError(f"{name} is too short for a binary STL")
    count = int.from_bytes(data[80:84], "little")
    if count == 0 or len(data) != 84 + 50 * count:
        raise ValueError(f"{name}: {count} triangles announced, {len(data) - 84} bytes of them")
    records = np.frombuffer(data, dtype=[("f", "<f4", 12), ("attr", "<u2")], offset=84)
    if not np.isfinite(records["f"]).all():
        raise ValueError(f"{name} holds a non-finite coordinate")


def _check_3mf(name: str, data: bytes) -> None:
    """A 3MF package: a sound zip whose model part is well-formed XML with a <model> root."""
    import xml.parsers.expat
    import zipfile
    import zlib

    try:
        with zipfile.ZipFile(io.BytesIO(data)) as package:
            parts = {entry: package.read(entry) for entry in package.namelist()}  # checks CRCs
        model = parts["3D/3dmodel.model"]
    except (zipfile.BadZipFile, KeyError, zlib.error) as exc:
        raise ValueError(f"{name} is not a 3MF package ({exc})") from None
    roots: list[str] = []
    parser = xml.parsers.expat.ParserCreate(namespace_separator=" ")

    def root(tag: str, attrs: object) -> None:
        roots.append(tag)
        parser.StartElementHandler = None  # the rest is only checked for well-formedness

    parser.StartElementHandler = root
    try:
        parser.Parse(model, True)
    except xml.parsers.expat.ExpatError as exc:
        raise ValueError(f"{name}: its model is not well-formed XML ({exc})") from None
    if roots != ["http://schemas.microsoft.com/3dmanufacturing/core/2015/02 model"]:
        raise ValueError(f"{name}: its model part has no 3MF <model> root")
