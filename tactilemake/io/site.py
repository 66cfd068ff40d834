"""The build report ``out/index.html``: every exhibit, its outputs' previews, downloads,
design-rule results, build times and provenance, as one static HTML page.

Written for a screen reader first: one ``h1``, an ``h2`` per exhibit and an ``h3`` per output,
``<main>`` and a ``<nav>`` table of contents, ``lang``, a text alternative on every image,
every status said in words (never colour alone), relative links, no JavaScript. The same data
gives the same bytes: nothing here reads a clock. Standard library only.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from html import escape
from typing import Any
from urllib.parse import quote

#: What the standard preview pictures show, for the ones whose PNG carries no description.
SHOWS: dict[str, str] = {
    "preview.png": "height map of the layers, one grey level per layer, lighter is nearer",
    "shaded.png": "the relief shaded as if lit from the upper left",
    "carve.png": "the block as the G-code would carve it",
    "segments.png": "the painting with the number of each automatic area printed over it",
    "contours.png": "the contours of the automatic areas as an edge drawing",
    "labels.png": "the label image of the automatic areas, one grey level per area",
    "drc.png": "the design-rule check: the places that break a rule, marked on the output",
}

#: Violations listed one by one per output; the rest are counted (drc.json lists them all).
SHOWN_VIOLATIONS = 50


@dataclass(frozen=True)
class FileEntry:
    """One file of an output: ``href`` relative to out/, ``name`` relative to the output folder."""

    href: str
    name: str
    size: int
    sha256: str


@dataclass(frozen=True)
class Preview:
    href: str
    name: str
    alt: str


@dataclass(frozen=True)
class TaskEntry:
    """A task that made an output (the output's writers and the tasks upstream of them)."""

    name: str  # "madonna:areas"
    key: str  # its inputs-sha256
    seconds: float | None  # what its last run took, None when no build recorded it


@dataclass(frozen=True)
class OutputPage:
    folder: str
    kind: str
    built: bool
    about: str = ""  # what the output is (from its description.md), "" without one
    previews: tuple[Preview, ...] = ()
    files: tuple[FileEntry, ...] = ()
    drc: dict[str, Any] | None = None  # drc.json (tactilemake.core.drc), None: not checked
    tasks: tuple[TaskEntry, ...] = ()


@dataclass(frozen=True)
class ExhibitPage:
    name: str
    title: str
    artist: str | None
    year: int | str | None
    spec: str  # the spec file, project-relative
    outputs: tuple[OutputPage, ...] = field(default_factory=tuple)


def size_words(size: int) -> str:
    """A file size for people: ``812 bytes``, ``12.3 kB``, ``4.1 MB`` (powers of 1000)."""
    if size < 1000:
        return f"{size} {'byte' if size == 1 else 'bytes'}"
    for unit, scale in (("kB", 1e3), ("MB", 1e6), ("GB", 1e9)):
        if size < scale * 1000 or unit == "GB":
            return f"{size / scale:.1f} {unit}"
    raise AssertionError("unreachable")


def drc_status(drc: dict[str, Any] | None) -> str:
    """The design-rule verdict in words: ``not checked``, ``passed``, ``passed, 2 warnings``,
    ``failed: 1 error, 3 warnings``."""
    if drc is None:
        return "not checked"
    errors, warnings = int(drc.get("errors", 0)), int(drc.get("warnings", 0))
    counts = []
    if errors:
        counts.append(f"{errors} {'error' if errors == 1 else 'errors'}")
    if warnings:
        counts.append(f"{warnings} {'warning' if warnings == 1 else 'warnings'}")
    if errors or not drc.get("passed", False):
        return "failed: " + (", ".join(counts) or "see drc.json")
    return "passed" + (", " + ", ".join(counts) if counts else "")


def _seconds(value: float | None) -> str:
    return "not recorded" if value is None else f"{value:.2f} s"


def _a(href: str, text: str) -> str:
    return f'<a href="{escape(quote(href, safe="/#"), quote=True)}">{escape(text)}</a>'


def _identity(e: ExhibitPage) -> str:
    said = [
        f"Artist: {escape(e.artist)}" if e.artist else "",
        f"Year: {escape(str(e.year))}" if e.year else "",
    ]
    said.append(f"Spec: <code>{escape(e.spec)}</code>")
    return "<p>" + ". ".join(s for s in said if s) + ".</p>"


def _drc_html(drc: dict[str, Any] | None) -> list[str]:
    out = [f"<p>Design-rule check: <strong>{escape(drc_status(drc))}</strong>.</p>"]
    if drc is None:
        return out
    rules = drc.get("rules", [])
    if rules:
        out.append("<p>Rules checked:</p>")
        out.append("<ul>")
        for r in rules:
            broke = int(r.get("violations", 0))
            verdict = "kept" if broke == 0 else f"broken at {broke} {'place' if broke == 1 else 'places'}"
            out.append(
                f"<li>{escape(str(r.get('rule', '?')))} ({escape(str(r.get('severity', '')))}, limit "
                f"{escape(str(r.get('limit', '')))} {escape(str(r.get('unit', '')))}): {verdict}</li>"
            )
        out.append("</ul>")
    violations = drc.get("violations", [])
    if violations:
        out.append("<p>Violations:</p>")
        out.append("<ol>")
        for v in violations[:SHOWN_VIOLATIONS]:
            x, y = (float(c) for c in v.get("at_mm", (0.0, 0.0)))
            inside = f" in {v['where']}" if v.get("where") else ""
            out.append(
                f"<li>{escape(str(v.get('severity', '')))}: {escape(str(v.get('rule', '')))} at "
                f"({x:.1f}, {y:.1f}) mm on the {escape(str(v.get('frame', 'picture')))}{escape(inside)}: "
                f"{escape(str(v.get('message', '')))}</li>"
            )
        out.append("</ol>")
        if len(violations) > SHOWN_VIOLATIONS:
            more = len(violations) - SHOWN_VIOLATIONS
            out.append(f"<p>... and {more} more (drc.json lists them all).</p>")
    return out


def _output_html(e: ExhibitPage, o: OutputPage) -> list[str]:
    anchor = f"{e.name}--{o.folder}"
    out = [f'<section aria-labelledby="{escape(anchor)}">']
    named = o.folder if o.folder == o.kind else f"{o.folder} ({o.kind})"
    out.append(f'<h3 id="{escape(anchor)}">{escape(named)}</h3>')
    if not o.built:
        out += ["<p>Not built yet: run <code>tactilemake build</code>.</p>", "</section>"]
        return out
    if o.about:
        out.append(f"<p>{escape(o.about)}</p>")
    out.append("<h4>Previews</h4>")
    if o.previews:
        out.append('<ul class="previews">')
        for p in o.previews:
            out.append(
                f'<li><figure><img src="{escape(quote(p.href), quote=True)}" '
                f'alt="{escape(p.alt, quote=True)}" loading="lazy">'
                f"<figcaption>{escape(p.name)}</figcaption></figure></li>"
            )
        out.append("</ul>")
    else:
        out.append("<p>This output has no preview picture.</p>")
    out.append("<h4>Downloads</h4>")
    out.append("<ul>")
    for f in o.files:
        out.append(
            f"<li>{_a(f.href, f.name)}: {size_words(f.size)}, sha256 <code>{f.sha256[:12]}</code></li>"
        )
    out.append("</ul>")
    out.append("<h4>Design rules</h4>")
    out += _drc_html(o.drc)
    out.append("<h4>Build</h4>")
    if o.tasks:
        timed = [t.seconds for t in o.tasks if t.seconds is not None]
        total = f"{sum(timed):.2f} s" if timed else "not recorded"
        out.append(f"<p>Made by {len(o.tasks)} tasks, their last runs {total} in all:</p>")
        out.append("<ul>")
        for t in o.tasks:
            out.append(
                f"<li>{escape(t.name)}: {_seconds(t.seconds)}, "
                f"inputs-sha256 <code>{escape(t.key[:16])}</code></li>"
            )
        out.append("</ul>")
    else:
        out.append("<p>No task receipts for this output.</p>")
    out.append("</section>")
    return out


CSS = """
body { font-family: system-ui, sans-serif; line-height: 1.5; margin: 0 auto; max-width: 70rem; }
body { padding: 1rem; }
nav ul ul { margin-top: 0; }
ul.previews { list-style: none; padding: 0; display: flex; flex-wrap: wrap; gap: 1rem; }
figure { margin: 0; }
img { max-width: 22rem; max-height: 22rem; border: 1px solid #555; background: #fff; }
code { font-size: 0.9em; }
section { margin-bottom: 1.5rem; }
"""


def render_site(exhibits: Sequence[ExhibitPage], *, version: str, commit: str | None, project: str) -> str:
    """The whole page. ``commit``: the project's git commit, None outside a git repository."""
    lines = [
        "<!DOCTYPE html>",
        '<html lang="en">',
        "<head>",
        '<meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>Build report: {escape(project)}</title>",
        f"<style>{CSS}</style>",
        "</head>",
        "<body>",
        "<header>",
        f"<h1>Build report: {escape(project)}</h1>",
        f"<p>{len(exhibits)} {'exhibit' if len(exhibits) == 1 else 'exhibits'}, built by tactilemake "
        f"{escape(version)}"
        + (
            f" from git commit <code>{escape(commit)}</code>"
            if commit
            else " (the project is not a git repository)"
        )
        + ".</p>",
        "</header>",
        '<nav aria-label="Table of contents">',
        "<ul>",
    ]
    for e in exhibits:
        lines.append(f"<li>{_a('#' + e.name, e.title)}")
        if e.outputs:
            lines.append("<ul>")
            lines += [f"<li>{_a(f'#{e.name}--{o.folder}', o.folder)}</li>" for o in e.outputs]
            lines.append("</ul>")
        lines.append("</li>")
    lines += ["</ul>", "</nav>", "<main>"]
    if not exhibits:
        lines.append("<p>Nothing has been built yet.</p>")
    for e in exhibits:
        lines.append(f'<section aria-labelledby="{escape(e.name)}">')
        lines.append(f'<h2 id="{escape(e.name)}">{escape(e.title)}</h2>')
        lines.append(_identity(e))
        statuses = [f"{o.folder}: {drc_status(o.drc) if o.built else 'not built'}" for o in e.outputs]
        if statuses:
            lines.append("<p>Design rules by output: " + escape("; ".join(statuses)) + ".</p>")
        for o in e.outputs:
            lines += _output_html(e, o)
        lines.append("</section>")
    lines += ["</main>", "</body>", "</html>"]
    return "\n".join(lines) + "\n"
