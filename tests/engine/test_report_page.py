"""out/index.html as a build writes it, and as ``tactilemake report`` writes it again."""

from __future__ import annotations

import json
from pathlib import Path
from urllib.parse import unquote

from tactilemake.engine.site import git_commit
from tests.io.test_site import outline


def page(root: Path) -> str:
    return (root / "out" / "index.html").read_text(encoding="utf-8")


def test_the_build_writes_the_page(built) -> None:
    html = page(built.root)
    o = outline(html)
    assert [h for h in o.headings if h[0] in ("h1", "h2", "h3")] == [
        ("h1", f"Build report: {built.root.name}"),
        ("h2", "Test"),
        ("h3", "layered-depth-diagram"),
    ]
    assert o.imgs and all(img.get("alt") for img in o.imgs)
    # The preview's alt text is what its writer says it shows, in the PNG.
    alts = {img["src"].rsplit("/", 1)[-1]: img["alt"] for img in o.imgs}
    assert alts["preview.png"] == (
        "Test, layered-depth-diagram: height map of the layered depth diagram, one grey level per layer "
        "(lighter is nearer)"
    )
    drc = "Test, layered-depth-diagram: design-rule check (laser): 0 errors, 0 warnings"
    assert alts["drc-laser.png"] == drc
    out = built.root / "out"
    files = [unquote(h) for h in o.links if not h.startswith("#")]
    assert "t/layered-depth-diagram/manifest.json" in files
    assert "t/layered-depth-diagram/description.md" in files
    assert all((out / f).is_file() for f in files)
    written = {
        str(p.relative_to(out)) for p in (out / "t" / "layered-depth-diagram").rglob("*") if p.is_file()
    }
    assert set(files) == written  # every output file is offered, and nothing else
    assert "A layered depth diagram: the picture&#x27;s areas are cut from sheets" in html
    assert "<li>t:areas: " in html and "t:description: " in html
    record = json.loads((out / ".tactilemake-report.json").read_text())
    assert record["exhibits"]["t"]["outputs"] == [["layered-depth-diagram", "layered-depth-diagram"]]


def test_report_writes_the_same_page_and_shows_a_drc(built, cli) -> None:
    before = page(built.root)
    result = cli("-C", str(built.root), "report")
    assert (result.code, result.out) == (0, "wrote out/index.html\n")
    assert page(built.root) == before  # no clock: the same out/ gives the same bytes
    drc = {
        "format": 1, "medium": "laser", "passed": False, "errors": 1, "warnings": 0, "rules": [],
        "violations": [{"rule": "smallest-piece", "severity": "error", "message": "piece 1.2 is 1 mm wide",
                        "at_mm": [3.0, 4.0], "frame": "sheet 1", "where": "1.2"}],
    }  # fmt: skip
    (built.output / "drc.json").write_text(json.dumps(drc))
    assert cli("-C", str(built.root), "report").code == 0
    html = page(built.root)
    assert "Design-rule check: <strong>failed: 1 error</strong>" in html
    assert "<li>error: smallest-piece at (3.0, 4.0) mm on the sheet 1 in 1.2: piece 1 mm wide" not in html
    assert (
        "<li>error: smallest-piece at (3.0, 4.0) mm on the sheet 1 in 1.2: piece 1.2 is 1 mm wide</li>"
        in html
    )


def test_a_deleted_page_is_written_by_the_next_build(built, cli) -> None:
    (built.root / "out" / "index.html").unlink()
    assert cli("-C", str(built.root), "build").code == 0
    assert '<h2 id="t">Test</h2>' in page(built.root)


def test_git_commit_from_head_refs_and_packed_refs(tmp_path: Path) -> None:
    assert git_commit(tmp_path) is None
    git = tmp_path / "repo" / ".git"
    (git / "refs" / "heads").mkdir(parents=True)
    (git / "HEAD").write_text("ref: refs/heads/main\n")
    (git / "packed-refs").write_text(f"# pack-refs with: peeled\n{'b' * 40} refs/heads/main\n")
    project = tmp_path / "repo" / "museum"
    project.mkdir()
    assert git_commit(project) == "b" * 40
    (git / "refs" / "heads" / "main").write_text("c" * 40 + "\n")
    assert git_commit(project) == "c" * 40
    # A worktree: .git is a file naming its folder, whose commondir holds the refs.
    wt = tmp_path / "wt"
    (git / "worktrees" / "wt").mkdir(parents=True)
    (git / "worktrees" / "wt" / "HEAD").write_text("ref: refs/heads/main\n")
    (git / "worktrees" / "wt" / "commondir").write_text("../..\n")
    wt.mkdir()
    (wt / ".git").write_text(f"gitdir: {git / 'worktrees' / 'wt'}\n")
    assert git_commit(wt) == "c" * 40
    (git / "HEAD").write_text("d" * 40 + "\n")  # detached
    assert git_commit(project) == "d" * 40
