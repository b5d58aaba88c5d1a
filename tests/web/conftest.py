"""Pages in the one Chromium of the test session (Debian's, through Playwright: tests/conftest.py).

Pages are opened with bypass_csp: the pages forbid every script but their own inline ones
(their promise of no network access), which would also forbid Playwright's evaluated
expressions. What the pages fetch is checked by watching their requests instead.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest
from chromium import CHROMIUM_FLAGS, chromium_executable
from pages_helpers import OpenPage
from playwright.sync_api import Browser, Page, Playwright

# WebGL without a GPU: ANGLE on SwiftShader, Chromium's software renderer, which it enables
# only when asked (the three.js scene and the xr page draw with WebGL); module scripts (three.js
# as npm ships it) from files.
WEBGL_FLAGS = ["--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist"]
WEBGL_FLAGS += ["--allow-file-access-from-files"]


@pytest.fixture(scope="session")
def gl_browser(playwright: Playwright) -> Iterator[Browser]:
    """A Chromium that draws WebGL on SwiftShader."""
    arguments = [*CHROMIUM_FLAGS, *WEBGL_FLAGS]
    launched = playwright.chromium.launch(executable_path=chromium_executable(), args=arguments)
    yield launched
    launched.close()


@pytest.fixture
def open_page(browser: Browser) -> Iterator[OpenPage]:
    """open_page(path, dpr=1, size=(1000, 760), csp=False) -> a page that has loaded
    `path`, its requests in page.requests_made and its script errors in page.errors;
    csp=True keeps the page's own policy (wait on selectors then, not expressions)."""
    contexts = []

    def open_(
        path: Path, dpr: float = 1, size: tuple[int, int] = (1000, 760), csp: bool = False
    ) -> Page:
        context = browser.new_context(
            bypass_csp=not csp,
            device_scale_factor=dpr,
            viewport={"width": size[0], "height": size[1]},
            accept_downloads=True,
        )
        contexts.append(context)
        page = context.new_page()
        requests: list[str] = []
        errors: list[str] = []
        page.on("request", lambda request: requests.append(request.url))
        page.on("pageerror", lambda error: errors.append(str(error)))
        page.requests_made = requests  # type: ignore[attr-defined]
        page.errors = errors  # type: ignore[attr-defined]
        page.goto(path.as_uri())
        return page

    yield open_
    for context in contexts:
        context.close()
