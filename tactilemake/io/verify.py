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
    elif suffix == "nc":
        from tactilemake.io.gcode import parse_gcode

        try:
            parse_gcode(data.decode("ascii"))
        except ValueError as exc:  # GcodeError, or bytes that are not ASCII
            raise ValueError(f"{name} is not a G-code program these tools read ({exc})") from None
