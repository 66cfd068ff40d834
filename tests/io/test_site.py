"""The build report page, from hand-made data: its headings, landmarks, text alternatives,
statuses in words, and the same bytes for the same data."""

from __future__ import annotations

from html.parser import HTMLParser

from tactilemake.io.site import (
    ExhibitPage,
    FileEntry,
    OutputPage,
    Preview,
    TaskEntry,
    drc_status,
    render_site,
    size_words,
)


class Outline(HTMLParser):
    """The headings, landmarks, images and links of a page."""

    def __init__(self) -> None:
        super().__init__()
        self.headings: list[tuple[str, str]] = []
        self.tags: list[str] = []
        self.imgs: list[dict[str, str | None]] = []
        self.links: list[str] = []
        self.ids: set[str] = set()
        self.lang: str | None = None
        self._in: str | None = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        self.tags.append(tag)
        if tag == "html":
            self.lang = a.get("lang")
        if a.get("id"):
            self.ids.add(str(a["id"]))
        if tag in ("h1", "h2", "h3", "h4"):
            self._in = tag
            self.headings.append((tag, ""))
        elif tag == "img":
            self.imgs.append(a)
        elif tag == "a":
            self.links.append(str(a["href"]))

    def handle_endtag(self, tag):
        if tag == self._in:
            self._in = None

    def handle_data(self, data):
        if self._in:
            tag, text = self.headings[-1]
            self.headings[-1] = (tag, text + data)


def outline(html: str) -> Outline:
    o = Outline()
    o.feed(html)
    return o


DRC = {
    "format": 1,
    "medium": "relief",
    "passed": False,
    "errors": 2,
    "warnings": 1,
    "rules": [{"rule": "height-step", "limit": 0.5, "unit": "mm", "severity": "error", "violations": 2}],
    "violations": [
        {"rule": "height-step", "severity": "error", "message": "a step of 0.2 mm", "at_mm": [12.0, 3.25],
         "frame": "picture", "where": "sky"},
    ],
}  # fmt: skip

EXHIBITS = [
    ExhibitPage(
        "madonna",
        "Madonna <study>",
        "after Raphael",
        1506,
        "specs/madonna.yaml",
        (
            OutputPage(
                "layered-depth-diagram",
                "layered-depth-diagram",
                True,
                about="A layered depth diagram.",
                previews=(
                    Preview(
                        "madonna/layered-depth-diagram/preview.png", "preview.png", "Madonna, height map"
                    ),
                ),
                files=(
                    FileEntry("madonna/layered-depth-diagram/preview.png", "preview.png", 2048, "ab" * 32),
                    FileEntry(
                        "madonna/layered-depth-diagram/sheets/sheet 01.svg",
                        "sheets/sheet 01.svg",
                        12,
                        "cd" * 32,
                    ),
                ),
                drc=DRC,
                tasks=(
                    TaskEntry("madonna:areas", "ef" * 32, 0.5),
                    TaskEntry("madonna:preview", "01" * 32, None),
                ),
            ),
            OutputPage("relief", "textured-relief", False),
        ),
    ),
    ExhibitPage("chair", "Chair", None, None, "specs/chair.yaml", ()),
]


def test_headings_one_h1_an_h2_per_exhibit_an_h3_per_output() -> None:
    page = outline(render_site(EXHIBITS, version="0.1.0", commit="a" * 40, project="museum"))
    assert [h for h in page.headings if h[0] != "h4"] == [
        ("h1", "Build report: museum"),
        ("h2", "Madonna <study>"),
        ("h3", "layered-depth-diagram"),
        ("h3", "relief (textured-relief)"),
        ("h2", "Chair"),
    ]
    assert [h[1] for h in page.headings if h[0] == "h4"] == ["Previews", "Downloads", "Design rules", "Build"]
    assert page.lang == "en"
    assert {"main", "nav", "header"} <= set(page.tags)
    assert "script" not in page.tags
    assert page.imgs and all(img.get("alt") for img in page.imgs)
    assert page.imgs[0]["alt"] == "Madonna, height map"


def test_links_are_relative_and_anchors_exist() -> None:
    page = outline(render_site(EXHIBITS, version="0.1.0", commit=None, project="museum"))
    anchors = [h for h in page.links if h.startswith("#")]
    assert anchors == ["#madonna", "#madonna--layered-depth-diagram", "#madonna--relief", "#chair"]
    assert all(a[1:] in page.ids for a in anchors)
    files = [h for h in page.links if not h.startswith("#")]
    assert files == [
        "madonna/layered-depth-diagram/preview.png",
        "madonna/layered-depth-diagram/sheets/sheet%2001.svg",
    ]


def test_statuses_are_words() -> None:
    html = render_site(EXHIBITS, version="0.1.0", commit="a" * 40, project="museum")
    assert "<p>Design-rule check: <strong>failed: 2 errors, 1 warning</strong>.</p>" in html
    assert (
        "Design rules by output: layered-depth-diagram: failed: 2 errors, 1 warning; relief: not built."
        in html
    )
    assert "<li>error: height-step at (12.0, 3.2) mm on the picture in sky: a step of 0.2 mm</li>" in html
    assert "<li>height-step (error, limit 0.5 mm): broken at 2 places</li>" in html
    assert "<li>madonna:areas: 0.50 s, inputs-sha256 <code>efefefefefefefef</code></li>" in html
    assert "<li>madonna:preview: not recorded, inputs-sha256 <code>0101010101010101</code></li>" in html
    assert "Made by 2 tasks, their last runs 0.50 s in all:" in html
    assert "preview.png</a>: 2.0 kB, sha256 <code>abababababab</code>" in html
    assert f"from git commit <code>{'a' * 40}</code>" in html
    assert "Madonna &lt;study&gt;" in html


def test_the_same_data_gives_the_same_bytes() -> None:
    one = render_site(EXHIBITS, version="0.1.0", commit=None, project="museum")
    assert one == render_site(list(EXHIBITS), version="0.1.0", commit=None, project="museum")
    assert "(the project is not a git repository)" in one


def test_drc_status_and_sizes_in_words() -> None:
    assert drc_status(None) == "not checked"
    assert drc_status({"passed": True, "errors": 0, "warnings": 0}) == "passed"
    assert drc_status({"passed": True, "errors": 0, "warnings": 2}) == "passed, 2 warnings"
    assert drc_status({"passed": False, "errors": 1, "warnings": 0}) == "failed: 1 error"
    assert [size_words(n) for n in (1, 999, 1000, 12_345, 4_100_000, 7_000_000_000)] == [
        "1 byte", "999 bytes", "1.0 kB", "12.3 kB", "4.1 MB", "7.0 GB",
    ]  # fmt: skip
