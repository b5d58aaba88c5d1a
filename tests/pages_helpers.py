"""Helpers of the browser-page tests: waiting for a page's state, reading its canvas."""

from __future__ import annotations

import io
from collections.abc import Callable

import numpy as np
from PIL import Image
from playwright.sync_api import Page

from afterimage_video.arrays import RGB

OpenPage = Callable[..., Page]


def wait_state(page: Page, state: str, timeout_ms: float = 20000) -> None:
    page.wait_for_function(
        f"window.afterimage && afterimage.state === {state!r}", timeout=timeout_ms
    )


def wait_onset(page: Page, image: str, timeout_ms: float = 20000) -> None:
    """Until `image` is on the canvas (the last onset logged), and one more frame drawn."""
    page.wait_for_function(
        "name => afterimage.log.length && afterimage.log[afterimage.log.length - 1].image === name",
        arg=image,
        timeout=timeout_ms,
    )
    page.evaluate("() => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))")


def canvas_pixels(page: Page) -> RGB:
    """The screenshot's device pixels where the canvas lies, as an RGB array."""
    shot = Image.open(io.BytesIO(page.screenshot())).convert("RGB")
    box = page.evaluate(
        "() => { const r = document.querySelector('canvas').getBoundingClientRect();"
        " const d = devicePixelRatio; return [r.left * d, r.top * d, r.width * d, r.height * d]; }"
    )
    left, top, width, height = (round(v) for v in box)
    return np.asarray(shot)[top : top + height, left : left + width]
