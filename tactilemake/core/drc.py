"""Design-rule checks: what a ``drc-*`` stage found, where, and how it is reported.

Every output kind has a design-rule stage (``drc-paper``, ``drc-relief``, ``drc-laser``,
``drc-cnc``, ...) that measures its outputs against the tactile guidelines and the machine's
limits, with the numbers from the recipe. A stage returns :class:`Violation` records and the
figures it measured; ``tasks.drc_common.finish`` turns them into the output folder's
``<stage>.json`` (``drc-paper.json``, ``drc-relief.json``...: read by the build report
``out/index.html``), a warning per warning, and a failed task when there is an error.

Places are millimetres in the output's own frame, x right and y down from the top-left corner
of the page, picture or sheet the ``frame`` names (``"page"``, ``"picture"``, ``"sheet 2"``...),
the frame the overlay PNG is drawn in. Standard library only.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field
from typing import Any, Literal

Severity = Literal["error", "warning"]

#: The report's format version (raise it when a field changes meaning).
FORMAT = 1


@dataclass(frozen=True)
class Violation:
    """One place where an output breaks a rule."""

    rule: str  # kebab-case rule name: "line-width", "label-clearance", "concave-radius"...
    severity: Severity
    message: str  # one sentence a designer can act on, with the numbers
    at_mm: tuple[float, float]  # (x, y) mm in ``frame``, x right, y down
    frame: str = "picture"
    value: float | None = None  # what was measured (mm, count...), when it is a number
    limit: float | None = None  # the rule's number
    where: str = ""  # the area, part, piece or page it is in, when known

    def line(self) -> str:
        """As a warning or error text: ``line-width at (12.3, 45.6) mm on page: ...``."""
        place = f"({self.at_mm[0]:.1f}, {self.at_mm[1]:.1f}) mm on the {self.frame}"
        inside = f" in {self.where}" if self.where else ""
        return f"{self.rule} at {place}{inside}: {self.message}"


@dataclass(frozen=True)
class Rule:
    """A rule that was checked: its name, number and unit, and how many places broke it."""

    rule: str
    limit: float
    unit: str  # "mm", "mm²", "deg", "textures"...
    severity: Severity
    violations: int = 0


@dataclass(frozen=True)
class Result:
    """What one design-rule stage checked and found."""

    medium: str  # "swell-paper", "relief", "laser", "cnc", "line-drawing"
    rules: tuple[Rule, ...]
    violations: tuple[Violation, ...]
    #: Figures measured on the output whatever the rules say ("thinnest_line_mm": 0.98, ...).
    measured: dict[str, float] = field(default_factory=dict)

    @property
    def errors(self) -> tuple[Violation, ...]:
        return tuple(v for v in self.violations if v.severity == "error")

    @property
    def warnings(self) -> tuple[Violation, ...]:
        return tuple(v for v in self.violations if v.severity == "warning")

    def to_json(self) -> dict[str, Any]:
        counts: dict[str, int] = {}
        for v in self.violations:
            counts[v.rule] = counts.get(v.rule, 0) + 1
        return {
            "format": FORMAT,
            "medium": self.medium,
            "passed": not self.errors,
            "errors": len(self.errors),
            "warnings": len(self.warnings),
            "rules": [asdict(r) | {"violations": counts.get(r.rule, 0)} for r in self.rules],
            "measured": {k: round(float(v), 4) for k, v in sorted(self.measured.items())},
            "violations": [
                asdict(v) | {"at_mm": [round(v.at_mm[0], 3), round(v.at_mm[1], 3)]} for v in self.violations
            ],
        }


def dumps(result: Result) -> str:
    """The report's text: sorted keys, fixed rounding, so equal results give equal bytes."""
    return json.dumps(result.to_json(), indent=1, sort_keys=True, ensure_ascii=False) + "\n"


#: At most this many places are named one by one in the build's warnings and errors.
SHOWN = 10


def summary(result: Result) -> list[str]:
    """The lines a build prints for ``result``: the first :data:`SHOWN` violations, then a count."""
    lines = [v.line() for v in result.violations[:SHOWN]]
    if len(result.violations) > SHOWN:
        more = len(result.violations) - SHOWN
        lines.append(f"... and {more} more places (the stage's JSON report lists them all)")
    return lines
