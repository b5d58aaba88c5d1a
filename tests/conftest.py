from __future__ import annotations

import sys
from pathlib import Path

import pytest

from afterimage_video.cli import main

sys.path.insert(0, str(Path(__file__).parent))

from videotools import build_block_font


@pytest.fixture
def run_cli(capsys: pytest.CaptureFixture[str]):  # type: ignore[no-untyped-def]
    """Run the CLI in-process; returns (exit status, stdout, stderr)."""

    def run(*argv: str | Path) -> tuple[int, str, str]:
        try:
            status = main([str(arg) for arg in argv])
        except SystemExit as exit_:
            status = int(exit_.code or 0)
        captured = capsys.readouterr()
        return status, captured.out, captured.err

    return run


@pytest.fixture(scope="session")
def block_font(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A tiny TTF of block letters, so video tests need no installed font."""
    return build_block_font(tmp_path_factory.mktemp("font") / "blocks.ttf")
