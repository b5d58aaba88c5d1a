from __future__ import annotations

import shutil
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING

import pytest
from clirun import run_main
from hypothesis import settings
from videotools import build_block_font

if TYPE_CHECKING:
    from playwright.sync_api import Browser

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
def browser() -> Iterator[Browser]:
    """Debian's chromium through Playwright, one for the test process: the browser pages'
    tests (tests/web) and the studio's (tests/studio) share it, since Playwright's sync API
    runs one instance a thread."""
    from playwright.sync_api import sync_playwright

    executable = shutil.which("chromium")
    if executable is None:
        pytest.fail("the browser tests need Debian's chromium: apt-get install chromium")
    with sync_playwright() as playwright:
        # No traffic but the tests' own: no background requests to anyone's servers.
        arguments = ["--no-sandbox", "--disable-gpu", "--disable-background-networking"]
        launched = playwright.chromium.launch(executable_path=executable, args=arguments)
        yield launched
        launched.close()
