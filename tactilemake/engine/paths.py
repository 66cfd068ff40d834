"""Every path under out/ is spelled here."""

from __future__ import annotations

from pathlib import Path

from tactilemake.core.constants import OUT_DIR


def out_root(project: Path) -> Path:
    return project / OUT_DIR


def spec_dir(project: Path, spec: str) -> Path:
    """out/<spec>/: everything one spec builds."""
    return out_root(project) / spec


def cache_dir(project: Path, spec: str, stage: str, variant: str | None = None) -> Path:
    """out/<spec>/.build/<stage>[@<output>]/: intermediate results of one stage."""
    return spec_dir(project, spec) / ".build" / (stage if variant is None else f"{stage}@{variant}")


def output_dir(project: Path, spec: str, output: str) -> Path:
    """out/<spec>/<output>/: the fabrication files of one output."""
    return spec_dir(project, spec) / output


def state_file(project: Path) -> Path:
    """doit's record of what is up to date."""
    return out_root(project) / ".tactilemake-state.json"
