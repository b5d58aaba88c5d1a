from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING

import pytest
from chromium import CHROMIUM_FLAGS, chromium_executable
from clirun import run_main
from hypothesis import settings
from videotools import build_block_font

if TYPE_CHECKING:
    from playwright.sync_api import Browser, Playwright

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


@pytest.fixture(scope="session")
def playwright() -> Iterator[Playwright]:
    """One Playwright for the test process: its sync API runs one instance a thread, and the
    browser pages' tests (tests/web), the studio's (tests/studio) and the WebGL ones share it."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as running:
        yield running


@pytest.fixture(scope="session")
def browser(playwright: Playwright) -> Iterator[Browser]:
    """Debian's chromium through Playwright, one for the test process."""
    arguments = [*CHROMIUM_FLAGS, "--disable-gpu"]
    launched = playwright.chromium.launch(executable_path=chromium_executable(), args=arguments)
    yield launched
    launched.close()
