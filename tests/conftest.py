from __future__ import annotations

from pathlib import Path

import pytest
from clirun import run_main
from hypothesis import settings
from videotools import build_block_font

# Property tests have no deadline: on a busy machine (CI, parallel workers) one example
# can take longer than hypothesis' default 200 ms, which would fail a correct test.
settings.register_profile("afterimage", deadline=None)
settings.load_profile("afterimage")


@pytest.fixture
def run_cli(capsys: pytest.CaptureFixture[str]):  # type: ignore[no-untyped-def]
    """Run the CLI in-process; returns (exit status, stdout, stderr)."""

    def run(*argv: str | Path) -> tuple[int, str, str]:
        return run_main(argv, capsys)

    return run


@pytest.fixture(scope="session")
def block_font(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A tiny TTF of block letters, so video tests need no installed font."""
    return build_block_font(tmp_path_factory.mktemp("font") / "blocks.ttf")
