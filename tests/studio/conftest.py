"""The studio's tests: one studio a test process (tests/studio_helpers.py), used in the
session's chromium (tests/conftest.py); stopped by the tests' end."""

from __future__ import annotations

from collections.abc import Iterator

import pytest
from playwright.sync_api import Browser, Page
from studio_helpers import READY, START_SECONDS, Studio, start_studio, stop_studio


@pytest.fixture(scope="session")
def studio(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Studio]:
    running = start_studio(tmp_path_factory.mktemp("studio") / "out")
    yield running
    if running.process.poll() is None:
        stop_studio(running)


@pytest.fixture
def page(studio: Studio, browser: Browser) -> Iterator[Page]:
    """The studio's page as the printed address opens it, its first images shown."""
    # bypass_csp: the page allows only its own scripts, which would also forbid the tests'
    # evaluated expressions; the policy itself is checked in test_studio_server.py.
    context = browser.new_context(
        viewport={"width": 1400, "height": 1000}, accept_downloads=True, bypass_csp=True
    )
    opened = context.new_page()
    errors: list[str] = []
    opened.on("pageerror", lambda error: errors.append(str(error)))
    opened.goto(studio.url)
    opened.wait_for_function(READY, timeout=START_SECONDS * 1000)
    yield opened
    context.close()
    assert not errors
