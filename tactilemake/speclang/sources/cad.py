"""Source kind ``cad``: a scene of named parts written in the spec, each a primitive (box, cylinder,
cone, sphere, torus, extruded polygon, revolved profile, loft), placed, joined to or cut by other
parts, and filleted; built with build123d by the ``parts`` stage (``stages/cad.py``).

Everything about the scene that needs no geometry kernel is checked here, once, at load.
"""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import AfterValidator, Field, model_validator

from tactilemake.speclang.model import Flag, Frozen, NonNegativeMM, Number, PositiveMM, Text, at_most

KEY = "cad"
DRAWING = "cad"
FILES: dict[str, tuple[str, ...]] = {}
SPEC_FIELDS: dict[str, tuple[Any, Any]] = {}

#: Largest length in a scene, mm (a museum object, not a building).
MAX_MM = 10_000.0
Length = Annotated[PositiveMM, at_most(MAX_MM)]
Coord = Annotated[Number, Field(ge=-MAX_MM, le=MAX_MM)]
Point2 = tuple[Coord, Coord]
Vec3 = tuple[Coord, Coord, Coord]


def _simple_polygon(points: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """At least 3 distinct corners, a non-zero area and no two edges crossing."""
    pts = list(points)
    if len(pts) > 1 and pts[0] == pts[-1]:
        pts = pts[:-1]  # written closed
    if len(pts) < 3:
        raise ValueError(f"a polygon needs at least 3 corners, got {len(pts)}")
    n = len(pts)
    for i in range(n):
        if pts[i] == pts[(i + 1) % n]:
            raise ValueError(f"corners {i} and {(i + 1) % n} are the same point {list(pts[i])}")

    def cross(o: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    for i in range(n):
        a, b = pts[i], pts[(i + 1) % n]
        for j in range(i + 2, n):
            if i == 0 and j == n - 1:
                continue  # neighbours share a corner
            c, d = pts[j], pts[(j + 1) % n]
            d1, d2, d3, d4 = cross(c, d, a), cross(c, d, b), cross(a, b, c), cross(a, b, d)
            if d1 * d2 < 0 and d3 * d4 < 0:
                raise ValueError(
                    f"edge {i}-{(i + 1) % n} crosses edge {j}-{(j + 1) % n}; an outline must not cross itself"
                )
    area = sum(pts[i][0] * pts[(i + 1) % n][1] - pts[(i + 1) % n][0] * pts[i][1] for i in range(n)) / 2
    if abs(area) < 1e-6:
        raise ValueError("the polygon has no area (its corners lie on a line)")

    return pts


Polygon = Annotated[list[Point2], AfterValidator(_simple_polygon)]


class Box(Frozen):
    """A box centred on the origin."""

    size_mm: tuple[Length, Length, Length]  # (x, y, z)


class Cylinder(Frozen):
    """A cylinder about the z axis, centred on the origin."""

    radius_mm: Length
    height_mm: Length


class Cone(Frozen):
    """A cone or frustum about the z axis, centred on the origin, bottom at -height/2."""

    bottom_radius_mm: Annotated[NonNegativeMM, at_most(MAX_MM)]
    top_radius_mm: Annotated[NonNegativeMM, at_most(MAX_MM)]
    height_mm: Length

    @model_validator(mode="after")
    def _one_radius(self) -> Cone:
        if self.bottom_radius_mm == 0 and self.top_radius_mm == 0:
            raise ValueError("bottom_radius_mm and top_radius_mm are both 0; one must be greater")
        return self


class Sphere(Frozen):
    """A sphere centred on the origin."""

    radius_mm: Length


class Torus(Frozen):
    """A ring about the z axis, centred on the origin."""

    major_radius_mm: Length  # centre to the middle of the tube
    minor_radius_mm: Length  # radius of the tube

    @model_validator(mode="after")
    def _open_ring(self) -> Torus:
        if self.minor_radius_mm >= self.major_radius_mm:
            raise ValueError(
                f"minor_radius_mm {self.minor_radius_mm:g} must be less than major_radius_mm "
                f"{self.major_radius_mm:g} (the ring would have no hole)"
            )
        return self


class Extrude(Frozen):
    """A polygon in the xy plane, extruded from z = 0 up by ``height_mm``."""

    polygon_mm: Polygon
    height_mm: Length


class Revolve(Frozen):
    """A profile in the (r, z) half plane turned about the z axis."""

    profile_mm: Polygon  # (r, z) corners, r >= 0
    angle_deg: Annotated[Number, Field(gt=0, le=360)] = 360.0

    @model_validator(mode="after")
    def _right_half(self) -> Revolve:
        bad = [k for k, (r, _z) in enumerate(self.profile_mm) if r < 0]
        if bad:
            raise ValueError(
                f"profile_mm corner {bad[0]} has r = {self.profile_mm[bad[0]][0]:g} < 0; "
                "the profile must lie at r >= 0 (the axis is r = 0)"
            )
        return self


class Section(Frozen):
    """One section of a loft, in the plane z = ``z_mm``: a circle, a rectangle or a polygon."""

    z_mm: Coord
    circle_mm: Length | None = None  # radius
    rect_mm: tuple[Length, Length] | None = None  # (x, y) sides, centred
    polygon_mm: Polygon | None = None

    @model_validator(mode="after")
    def _one_outline(self) -> Section:
        given = [k for k in ("circle_mm", "rect_mm", "polygon_mm") if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError(
                f"a section needs exactly one of circle_mm, rect_mm, polygon_mm; got {given or 'none'}"
            )
        return self


class Loft(Frozen):
    """A solid through sections at increasing heights."""

    sections: Annotated[list[Section], Field(min_length=2)]
    ruled: Flag = False  # straight faces between sections instead of a smooth skin

    @model_validator(mode="after")
    def _rising(self) -> Loft:
        zs = [s.z_mm for s in self.sections]
        for k in range(1, len(zs)):
            if zs[k] <= zs[k - 1]:
                raise ValueError(
                    f"section {k} is at z_mm {zs[k]:g}, not above section {k - 1} at {zs[k - 1]:g}"
                )
        return self


#: The primitives, by the key that names them in a part.
SHAPES = {
    "box": Box,
    "cylinder": Cylinder,
    "cone": Cone,
    "sphere": Sphere,
    "torus": Torus,
    "extrude": Extrude,
    "revolve": Revolve,
    "loft": Loft,
}

PartName = Annotated[str, Field(pattern=r"^[A-Za-z_][A-Za-z0-9_]*$", max_length=100)]


class Part(Frozen):
    """One named part: a primitive of its own (placed by ``at_mm``, ``rotate_deg``), joined with
    the parts in ``union``, less the parts in ``subtract``, its edges rounded by ``fillet_mm``."""

    box: Box | None = None
    cylinder: Cylinder | None = None
    cone: Cone | None = None
    sphere: Sphere | None = None
    torus: Torus | None = None
    extrude: Extrude | None = None
    revolve: Revolve | None = None
    loft: Loft | None = None
    #: Rotation of the part's own shape about the fixed x, then y, then z axes, degrees.
    rotate_deg: tuple[Number, Number, Number] = (0.0, 0.0, 0.0)
    #: Translation of the part's own shape, after the rotation.
    at_mm: Vec3 = (0.0, 0.0, 0.0)
    union: tuple[PartName, ...] = ()
    subtract: tuple[PartName, ...] = ()
    fillet_mm: Length | None = None
    #: A helper for other parts' booleans, not itself a part of the object.
    tool: Flag = False
    #: What the part is called on the tactile graphic (read by the ``labels`` stage only).
    label: Annotated[Text, Field(min_length=1)] | None = None

    @property
    def shape(self) -> tuple[str, Any] | None:
        """(key, model) of the part's own primitive, or None."""
        for key in SHAPES:
            value = getattr(self, key)
            if value is not None:
                return key, value
        return None


class Model(Frozen):
    """``source: {cad: {seat: {box: {size_mm: [400, 400, 30]}, at_mm: [0, 0, 435]}, ...}}``."""

    cad: Annotated[dict[PartName, Part], Field(min_length=1)]
    #: Scale the built scene so that the longest side of its bounding box is this long (the
    #: scene is written at its real size; a relief of a chair need not be as big as the chair).
    size_mm: Annotated[PositiveMM, at_most(MAX_MM)] | None = None


def check(spec: Any) -> list[tuple[tuple[str | int, ...], str]]:
    """Each part has one shape (or a union), names only parts of the scene, and no part needs
    itself; at least one part is not a tool."""
    scene: dict[str, Part] = spec.source.cad
    names = list(scene)
    problems: list[tuple[tuple[str | int, ...], str]] = []
    for name, part in scene.items():
        at = ("source", "cad", name)
        shapes = [k for k in SHAPES if getattr(part, k) is not None]
        if len(shapes) > 1:
            problems.append(
                (at, f"part {name!r} has {len(shapes)} shapes ({', '.join(shapes)}); give one per part")
            )
        if not shapes and not part.union:
            problems.append(
                (
                    at,
                    f"part {name!r} has no shape; give one of {', '.join(SHAPES)}, or a union of other parts",
                )
            )
        if not shapes and (part.at_mm != (0, 0, 0) or part.rotate_deg != (0, 0, 0)):
            problems.append((at, f"part {name!r} has no shape of its own to place; place the parts it joins"))
        for op in ("union", "subtract"):
            for k, other in enumerate(getattr(part, op)):
                if other == name:
                    problems.append(((*at, op, k), f"part {name!r} cannot {op} itself"))
                elif other not in scene:
                    problems.append(((*at, op, k), f"unknown part {other!r} (parts: {', '.join(names)})"))
    if all(p.tool for p in scene.values()):
        problems.append(
            (("source", "cad"), "every part is a tool; at least one part must be part of the object")
        )
    loop = _cycle(scene)
    if loop and not problems:
        problems.append((("source", "cad", loop[0]), f"parts need each other in a loop: {' -> '.join(loop)}"))
    for name, part in scene.items():
        if part.revolve is not None and all(r == 0 for r, _ in part.revolve.profile_mm):
            problems.append(
                (("source", "cad", name, "revolve"), "the profile lies on the axis (every r is 0)")
            )
    return problems


def _cycle(scene: dict[str, Part]) -> list[str]:
    """A loop of references (``[a, b, a]``), or [] if there is none."""
    state: dict[str, int] = {}
    path: list[str] = []

    def visit(n: str) -> list[str]:
        state[n] = 1
        path.append(n)
        for m in (*scene[n].union, *scene[n].subtract):
            if m not in scene:
                continue
            if state.get(m) == 1:
                return [*path[path.index(m) :], m]
            if m not in state:
                found = visit(m)
                if found:
                    return found
        path.pop()
        state[n] = 2
        return []

    for n in scene:
        if n not in state:
            found = visit(n)
            if found:
                return found
    return []


def values(spec: Any) -> dict[str, Any]:
    return {
        "cad": {
            name: part.model_dump(mode="json", exclude_defaults=True, exclude={"label"})
            for name, part in spec.source.cad.items()
        },
        "size_mm": spec.source.size_mm,
    }
