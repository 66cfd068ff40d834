"""out/index.html in a real browser: headless chromium renders a page that is not blank and
whose DOM has the headings and landmarks. Skipped where chromium is not installed."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from tests.io.test_site import outline

CHROMIUM = next((p for p in (shutil.which("chromium"), shutil.which("chromium-browser")) if p), None)

pytestmark = [
    pytest.mark.slow,  # a browser start of a few seconds
    pytest.mark.skipif(
        CHROMIUM is None, reason="chromium is not installed (Debian: apt-get install chromium)"
    ),
]


def chromium(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    assert CHROMIUM is not None
    sandbox = ["--no-sandbox"] if os.geteuid() == 0 else []  # root: chromium refuses its sandbox
    cmd = [CHROMIUM, "--headless", "--disable-gpu", *sandbox, f"--user-data-dir={cwd / 'profile'}", *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=180, cwd=cwd, check=True)


def test_the_page_renders_with_its_structure(built, tmp_path: Path) -> None:
    from PIL import Image

    url = (built.root / "out" / "index.html").resolve().as_uri()
    dom = outline(chromium("--dump-dom", url, cwd=tmp_path).stdout)
    assert [h for h in dom.headings if h[0] in ("h1", "h2", "h3")] == [
        ("h1", f"Build report: {built.root.name}"),
        ("h2", "Test"),
        ("h3", "layered-depth-diagram"),
    ]
    assert {"main", "nav", "header", "img"} <= set(dom.tags) and dom.lang == "en"
    assert all(img.get("alt") for img in dom.imgs)
    shot = tmp_path / "shot.png"
    chromium(f"--screenshot={shot}", "--window-size=1200,2000", url, cwd=tmp_path)
    grey = np.asarray(Image.open(shot).convert("L"), dtype=np.float64)
    assert grey.shape == (2000, 1200)
    dark = grey < 100  # text and the preview's dark layers
    assert dark.mean() > 0.005, "the screenshot is blank"
    assert dark[:, :600].mean() > dark[:, 900:].mean()  # text runs from the left margin
