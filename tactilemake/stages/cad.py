"""Build a CAD scene of named parts with build123d's algebra mode and tessellate each part.

The scene arrives as plain data (the ``cad`` source's values: part name -> fields as written,
defaults left out), already checked by ``speclang.sources.cad``: one shape or a union per part,
references to known parts, no loops. build123d (OCP) takes about 2 s to import, so it is
imported here, inside the function, and only the ``parts`` stage reaches it.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from tactilemake.core.errors import DrawingProblem
from tactilemake.stages.meshes import is_closed, weld


def build_scene(
    scene: dict[str, dict[str, Any]], *, tolerance_mm: float, angular_tolerance_deg: float
) -> list[tuple[str, np.ndarray, np.ndarray, bool]]:
    """Every part that is not a tool, as a welded triangle mesh.

    Parameters
    ----------
    scene : part name -> part fields (see ``docs/objects.md``), in scene order
    tolerance_mm : largest distance of the triangles from the true surface
    angular_tolerance_deg : largest angle between neighbouring triangles on a curved face

    Returns
    -------
    [(name, (n, 3) float64 vertices mm, (m, 3) int64 faces, closed)], in scene order.

    Raises
    ------
    DrawingProblem
        If the kernel fails on a part (a fillet too large, a boolean leaving nothing), naming it.
    """
    import math

    import build123d as bd

    built: dict[str, Any] = {}

    def fail(name: str, what: str) -> DrawingProblem:
        return DrawingProblem(f"part {name!r}: {what}")

    for name in _order(scene):
        part = scene[name]
        shape = None
        for key in ("box", "cylinder", "cone", "sphere", "torus", "extrude", "revolve", "loft"):
            if key in part:
                try:
                    shape = _primitive(bd, key, part[key])
                except (ValueError, RuntimeError) as exc:
                    raise fail(name, f"the {key} cannot be built ({exc})") from None
                rx, ry, rz = part.get("rotate_deg", (0.0, 0.0, 0.0))
                shape = bd.Pos(*part.get("at_mm", (0.0, 0.0, 0.0))) * (
                    bd.Rot(Z=rz) * bd.Rot(Y=ry) * bd.Rot(X=rx) * shape
                )
                break
        for other in part.get("union", []):
            shape = built[other] if shape is None else shape + built[other]
        for other in part.get("subtract", []):
            shape = shape - built[other]
        if shape is None or not shape.solids() or shape.volume <= 0:
            raise fail(name, "nothing is left after its booleans; check union, subtract and the placements")
        if "fillet_mm" in part:
            edges = shape.edges()
            if edges:
                try:
                    shape = bd.fillet(edges, part["fillet_mm"])
                except (ValueError, RuntimeError):
                    raise fail(
                        name,
                        f"fillet_mm {part['fillet_mm']:g} is too large for its edges; give a smaller radius",
                    ) from None
        built[name] = shape
    out = []
    for name in scene:
        if scene[name].get("tool"):
            continue
        verts, tris = built[name].tessellate(tolerance_mm, math.radians(angular_tolerance_deg))
        v = np.array([(p.X, p.Y, p.Z) for p in verts], dtype=np.float64).reshape(-1, 3)
        f = np.asarray(tris, dtype=np.int64).reshape(-1, 3)
        v, f = weld(v, f, tolerance_mm=1e-6)
        if len(f) == 0:
            raise fail(name, "tessellates to no triangles")
        out.append((name, v, f, is_closed(f)))
    return out


def _primitive(bd: Any, key: str, p: dict[str, Any]) -> Any:
    """One build123d solid, centred as ``docs/objects.md`` says."""
    if key == "box":
        return bd.Box(*p["size_mm"])
    if key == "cylinder":
        return bd.Cylinder(p["radius_mm"], p["height_mm"])
    if key == "cone":
        return bd.Cone(p["bottom_radius_mm"], p["top_radius_mm"], p["height_mm"])
    if key == "sphere":
        return bd.Sphere(p["radius_mm"])
    if key == "torus":
        return bd.Torus(p["major_radius_mm"], p["minor_radius_mm"])
    if key == "extrude":
        return bd.extrude(bd.Polygon(*map(tuple, p["polygon_mm"]), align=None), amount=p["height_mm"])
    if key == "revolve":
        profile = bd.Plane.XZ * bd.Polygon(*map(tuple, p["profile_mm"]), align=None)
        return bd.revolve(profile, bd.Axis.Z, p.get("angle_deg", 360.0))
    if key == "loft":
        faces = []
        for s in p["sections"]:
            if "circle_mm" in s:
                outline = bd.Circle(s["circle_mm"])
            elif "rect_mm" in s:
                outline = bd.Rectangle(*s["rect_mm"])
            else:
                outline = bd.Polygon(*map(tuple, s["polygon_mm"]), align=None)
            faces.append(bd.Plane.XY.offset(s["z_mm"]) * outline)
        return bd.loft(faces, ruled=bool(p.get("ruled", False)))
    raise ValueError(f"unknown shape {key!r}")


def _order(scene: dict[str, dict[str, Any]]) -> list[str]:
    """Every part after the parts it joins or cuts."""
    done: list[str] = []

    def visit(n: str) -> None:
        if n in done:
            return
        for m in (*scene[n].get("union", []), *scene[n].get("subtract", [])):
            visit(m)
        done.append(n)

    for n in scene:
        visit(n)
    return done
